"""The walking PR-MPC on the exact LIPM (hpe_baselines.walking.lipm): its walking speed, and its push capacity."""

import pytest

from hpe_baselines.walking.config import WalkingConfig
from hpe_baselines.walking.lipm import lipm_push_capacity, lipm_pushed_walk, lipm_walk_speed, walker_kwargs
from humanoid_push_envs.core.errors import ConfigError

_C = WalkingConfig()
#: the walker's PR-MPC on primus, as `python -m hpe_baselines.walking.lipm --capacity` runs it
KW = walker_kwargs(_C, "primus")
MID_DS = _C.double_support_time / 2


def test_the_velocity_objective_walks_at_the_command():
    # Eq. 4.17's velocity term tracks the command on the exact model (the walker's objective decision)
    forward, lateral = lipm_walk_speed(0.4, "com", weights={"w_com": 0.1})
    assert forward == pytest.approx(0.4, abs=0.01) and abs(lateral) < 0.01


def test_the_capacity_is_a_boundary_and_mirror_symmetric():
    # pushed toward the foot that stays (right foot standing, left swinging, push to the right) and its mirror
    cap = lipm_push_capacity(270.0, "left", MID_DS, resolution=0.02, **KW)
    mirror = lipm_push_capacity(90.0, "right", MID_DS, resolution=0.02, **KW)
    assert 0.3 < cap < 1.5
    assert mirror == pytest.approx(cap, abs=0.021)
    assert lipm_pushed_walk(cap, 270.0, "left", MID_DS, **KW)
    assert not lipm_pushed_walk(cap + 0.05, 270.0, "left", MID_DS, **KW)
    # toward the swinging foot the step itself catches the push: far more is recovered
    assert lipm_push_capacity(90.0, "left", MID_DS, resolution=0.05, **KW) > cap + 0.2


def test_the_quick_step_raises_the_capacity_toward_the_staying_foot():
    # the walker's quick-step decision on the exact model: skipping the rest of the double support lets the
    # catching step (one step later) land before the capture point has run past its reach
    fixed = lipm_push_capacity(270.0, "left", MID_DS, resolution=0.02, **{**KW, "quick_step_ratio": 0.0})
    quick = lipm_push_capacity(270.0, "left", MID_DS, resolution=0.02, **KW)
    assert quick > fixed + 0.05


def test_the_reach_decision_raises_the_capacity_toward_the_staying_foot():
    # the walker's 0.7 m reach (WalkingConfig.max_stance_width) against the 0.6 m before it: the catching step
    # lands at the reach limit, so the planner's capacity toward the foot that stays grows with the reach
    assert _C.max_stance_width == 0.7
    before = walker_kwargs(WalkingConfig(max_stance_width=0.6), "primus")
    old = lipm_push_capacity(270.0, "left", MID_DS, resolution=0.02, **before)
    new = lipm_push_capacity(270.0, "left", MID_DS, resolution=0.02, **KW)
    assert new > old + 0.04


@pytest.mark.parametrize("kwargs, match", [({"swing": "middle"}, "swing="), ({"elapsed": 0.5}, "elapsed=")])
def test_pushed_walk_errors(kwargs, match):
    args = {"dv": 0.1, "direction_deg": 0.0, "swing": "left", "elapsed": MID_DS, **kwargs}
    with pytest.raises(ConfigError, match=match):
        lipm_pushed_walk(**args, **KW)
