"""The stepping policy with the legs' posture from the IK of 7.2.1 (``leg_posture="ik"``): it steps onto the plan,
the IK reference follows the planned features, the legs' posture rows take it, and bad settings are refused."""

from __future__ import annotations

import numpy as np
import pytest

from hpe_baselines.stepping.config import SteppingConfig
from hpe_baselines.stepping.policy import SteppingPolicy
from humanoid_push_envs.core.errors import ConfigError
from tests.helpers.rollouts import pushed_stand_env, run_episode


@pytest.mark.slow
def test_ik_posture_steps_onto_the_plan_and_the_ik_follows_the_features():
    """30 N·s forward (beyond the ankle strategy's ~20): recovered with a step that lands within 3 cm of the plan.
    While swinging, the IK's swing sole (forward kinematics of its configuration) stays within 2 cm of the swing
    target and its stance sole within 5 mm of where it touched down; the legs' posture reference is the IK's
    joints, inside the joint ranges."""
    env = pushed_stand_env(30.0)
    pol = SteppingPolicy(env)  # leg_posture='ik' is the default
    tasks = pol.tasks
    swing_err, stance_err, ticks = [], [], []

    def hook(p, info):
        if p.last.get("phase") != "swing" or "ik_posture" not in p.last:
            return
        i = p.swing_foot
        feats = tasks.ik.ik.features()
        sides = ("left", "right")
        swing_err.append(np.linalg.norm(feats[sides[i]].translation - tasks.last_swing_target))
        stance_err.append(np.linalg.norm(feats[sides[1 - i]].translation - tasks.ik._hold[1 - i].position))
        q_ik = p.last["ik_posture"]
        rows = tasks._touchdown_ref
        np.testing.assert_array_equal(tasks.q_ref[rows], q_ik[rows])
        assert np.all(q_ik >= tasks.q_min - 1e-9) and np.all(q_ik <= tasks.q_max + 1e-9)
        ticks.append(p.t)

    _, fell, info = run_episode(env, pol, hook=hook)
    assert not fell, info.get("termination")
    assert pol.steps >= 1 and len(ticks) > 20
    for planned, landed in pol.landings:
        assert np.linalg.norm(landed - planned) < 0.03
    assert max(swing_err) < 0.02, max(swing_err)
    assert max(stance_err) < 0.005, max(stance_err)


def test_leg_posture_choice_is_checked_and_the_walker_holds_touchdown_angles():
    from hpe_baselines.walking.config import WalkingConfig

    with pytest.raises(ConfigError, match="leg_posture"):
        SteppingConfig(leg_posture="mocap")
    assert SteppingConfig().leg_posture == "ik" and WalkingConfig().stepping.leg_posture == "touchdown"
