"""The walker's speed after a push: the momentum-adjusted COM velocity (``SteppingConfig.momentum_in_plan``) and
PR-MPC's desired-speed bounds (``WalkingConfig.max_speed_lead``, ``max_speed_lag``), each on the band of pushes it
was found on."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hpe_baselines.walking.config import WalkingConfig, earlier_walker, walking_stepping
from hpe_baselines.walking.policy import WalkingPolicy
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.evaluation.walking import run_walk

POLICY = "hpe_baselines.walking.policy:prmpc_walk"

#: the stepping settings of the walker the bands below were found on (with ``earlier_walker``): the COP-blind yaw bound
_FOUND_ON = dataclasses.replace(walking_stepping(), torsion="half_size")


@pytest.mark.slow
def test_the_momentum_adjusted_velocity_catches_a_torso_pitching_backward_push():
    """primus, 28.75 N·s backward at mid left single support (a band where the plain-velocity walker falls on seeds
    0 and 1 and recovers 30 and 40 N·s on seed 1): the push pitches the torso back, and the walker planning on the
    momentum-adjusted COM velocity (``momentum_in_plan=True``, as ``prmpc_walk_momentum``) recovers where the plain
    velocity falls (torso tilt). Both with PR-MPC's desired speed unbounded (``max_speed_lead`` and ``max_speed_lag``
    None), the COP-blind yaw bound (``torsion="half_size"``), the free step width (``w_step_width=None``), the
    0.6 m reach and the stepping default's momentum-damping weight 1e-3: the walker this band was found on (with the
    walker's weight 1e-2 the plain velocity recovers it too); the default (the bounds, the contact wrench cone, the
    held width, the 0.7 m reach, the weight 1e-2) recovers it."""
    push = {"impulse_range": (28.75, 28.75), "direction_deg": 180, "max_pushes": 1, "first_time": 3.0,
            "gait_phase": "left:0.5"}

    def walker(momentum: bool):
        stepping = dataclasses.replace(_FOUND_ON, momentum_in_plan=momentum)
        return lambda env: WalkingPolicy(env, earlier_walker(WalkingConfig(stepping=stepping, max_speed_lead=None,
                                                                         max_speed_lag=None)))

    for seed in (0, 1):
        plain = run_walk(walker(False), "primus", 0.4, seed=seed, duration=6.5, window=1.0, push=push)
        assert plain.fell and plain.reason == "torso_tilt"
        r = run_walk(walker(True), "primus", 0.4, seed=seed, duration=6.5, window=1.0, push=push)
        assert not r.fell and len(r.pushes) == 1, r.reason
        bounded = run_walk(POLICY, "primus", 0.4, seed=seed, duration=6.5, window=1.0, push=push)
        assert not bounded.fell, bounded.reason


@pytest.mark.slow
def test_the_bounded_speed_lead_keeps_the_walk_after_a_large_push():
    """primus, 65 N·s at 45° at mid double support, seeds 0 and 2, on the walker the bounds were found with (the
    COP-blind yaw bound ``torsion="half_size"``, the free step width ``w_step_width=None``, the 0.6 m reach, the
    momentum weight 1e-3): with PR-MPC's desired speed unbounded (``max_speed_lead=max_speed_lag=None``) the walker
    brakes toward 0.4 m/s at once and falls (torso tilt); with the default bounds it recovers, and on every walking
    tick the desired velocity is the heading times a speed within 0.2 m/s of the COM's forward speed. The default
    walker (the bounds, the contact wrench cone, the held width, the 0.7 m reach, the weight 1e-2) recovers it too."""
    push = {"impulse_range": (65.0, 65.0), "direction_deg": 45, "max_pushes": 1, "first_time": 3.0,
            "gait_phase": "double:0.5"}

    def unbounded(env):
        return WalkingPolicy(env, earlier_walker(WalkingConfig(stepping=_FOUND_ON, max_speed_lead=None,
                                                               max_speed_lag=None)))

    def bounded(env):
        return WalkingPolicy(env, earlier_walker(WalkingConfig(stepping=_FOUND_ON)))

    gaps = []

    def watch(env, info, pol):
        if pol.walking and pol.tasks.heading is not None:
            h = pol.tasks.heading
            u = info["com_vel"][0] * np.cos(h) + info["com_vel"][1] * np.sin(h)
            vd = pol.last["desired_velocity"]
            assert abs(vd[0] * np.sin(h) - vd[1] * np.cos(h)) < 1e-9  # along the heading
            gaps.append(vd[0] * np.cos(h) + vd[1] * np.sin(h) - u)

    for seed in (0, 2):
        plain = run_walk(unbounded, "primus", 0.4, seed=seed, duration=6.5, window=1.0, push=push)
        assert plain.fell and plain.reason == "torso_tilt"
        gaps.clear()
        r = run_walk(bounded, "primus", 0.4, seed=seed, duration=6.5, window=1.0, push=push, observer=watch)
        assert not r.fell and len(r.pushes) == 1, r.reason
        assert max(np.abs(gaps)) <= 0.2 + 0.02  # the bound holds on the velocity the policy read (one tick earlier)
        assert max(np.abs(gaps)) > 0.15  # and the push made it bind
        assert not run_walk(POLICY, "primus", 0.4, seed=seed, duration=6.5, window=1.0, push=push).fell


@pytest.mark.parametrize("name", ["max_speed_lead", "max_speed_lag"])
def test_speed_bound_errors(name):
    for bad in (0.0, -0.1, 3.0):
        with pytest.raises(ConfigError, match=name):
            WalkingConfig(**{name: bad})
