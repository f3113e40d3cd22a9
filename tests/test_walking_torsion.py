"""The walker's yaw after a push: the contact wrench cone (``SteppingConfig.torsion="cwc"``: the stance foot's yaw
moment within what its sole can carry where the COP is, no yaw moment at a corner, against the COP-blind bound) and
the momentum-damping weight that keeps the pelvis from spinning (``walking_stepping``'s ``weights["ANG"]``)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hpe_baselines.stepping.config import STEP_WEIGHTS, SteppingConfig
from hpe_baselines.walking.config import WalkingConfig, earlier_walker, walking_stepping
from hpe_baselines.walking.policy import WalkingPolicy
from hpe_baselines.wbc.standing import StandingConfig
from humanoid_push_envs.core.errors import ConfigError

NOISE = {"sensor_noise": {"joint_pos": 0.001, "imu_gyro": 0.01, "ft_force": 2.0}}


def _walker(torsion):
    def factory(env):
        stepping = dataclasses.replace(walking_stepping(StandingConfig(state="feet_ekf")), torsion=torsion)
        return WalkingPolicy(env, earlier_walker(WalkingConfig(stepping=stepping)))  # the walker it was found on
    return factory


@pytest.mark.slow
def test_the_wrench_cone_keeps_the_stance_foot_from_spinning_after_a_push():
    """primus on its own sensors (the feet EKF, the README's noise example), 37.5 N·s at 225° at mid left single
    support, seed 1, one trial of ``hpe-eval --config walk_thesis72`` (a pocket of the estimated row before the
    cone, on the free step width ``w_step_width=None`` and the momentum weight 1e-3): with the COP-blind yaw bound
    the force controller asks the stance foot for its full yaw moment with the COP in a corner of the sole, the sole
    pivots on that corner (above 8 rad/s) and the walker falls; with the cone it recovers and no loaded foot turns
    faster than 4 rad/s."""
    from humanoid_push_envs.evaluation.protocol import DEFAULT_RULE, PushScenario, run_trial

    scenario = PushScenario(env_id="HumanoidPush/Walk-v0", settle_time=3.0, gait_phase="left:0.5",
                            env_kwargs={"model": "primus", "command_speed_range": [0.4, 0.4], **NOISE})
    rule = dataclasses.replace(DEFAULT_RULE, criterion="upright", recovery_window=3.0)  # walk_thesis72's
    for torsion, falls in (("half_size", True), ("cwc", False)):
        spin = [0.0]

        def watch(env, info, spin=spin):
            u = env.unwrapped
            forces, _ = u.physics.foot_wrenches()
            for i in range(2):
                if forces[i, 2] > 200.0 and info["time"] > 3.0:  # a loaded foot, after the settle
                    spin[0] = max(spin[0], abs(float(u.data.cvel[u.physics.feet[i]][2])))

        r = run_trial(scenario, _walker(torsion), 37.5, 225.0, 1, rule=rule, observer=watch)
        assert r.success != falls, (torsion, r.reason, r.detail)
        assert (spin[0] > 8.0) if falls else (spin[0] < 4.0), (torsion, spin[0])


@pytest.mark.slow
def test_the_momentum_damping_weight_keeps_a_twisting_push_from_running_the_walk_away():
    """primus, 40 N·s at 135° at mid left single support, seed 2, one trial of ``hpe-eval --config walk_thesis72``
    (the one cell of the 0.7 m-reach rows below the standing ankle policy): on the stepping default's momentum
    weight 1e-3 the pelvis spins, the hip-yaw joints pass their 0.6 rad limit, the walk runs away above 1.2 m/s and
    the walker falls; on the walker's 1e-2 it recovers, the hip yaw stays inside its limit and the COM under 0.8 m/s."""
    from humanoid_push_envs.evaluation.protocol import DEFAULT_RULE, PushScenario, run_trial

    assert walking_stepping().weights["ANG"] == 1e-2
    scenario = PushScenario(env_id="HumanoidPush/Walk-v0", settle_time=3.0, gait_phase="left:0.5",
                            env_kwargs={"model": "primus", "command_speed_range": [0.4, 0.4]})
    rule = dataclasses.replace(DEFAULT_RULE, criterion="upright", recovery_window=3.0)  # walk_thesis72's
    for weight, falls in ((1e-3, True), (1e-2, False)):
        peak = {"hip_yaw": 0.0, "speed": 0.0}

        def watch(env, info, peak=peak):
            m, d = env.unwrapped.physics.model, env.unwrapped.physics.data
            if info["time"] > 3.0:  # after the settle
                hy = [abs(d.qpos[m.jnt_qposadr[i]]) for i in range(m.njnt) if "hip_yaw" in m.joint(i).name]
                peak["hip_yaw"] = max(peak["hip_yaw"], *hy)
                peak["speed"] = max(peak["speed"], float(np.linalg.norm(info["com_vel"][:2])))

        stepping = dataclasses.replace(walking_stepping(), weights={**STEP_WEIGHTS, "ANG": weight})
        r = run_trial(scenario, lambda env, s=stepping: WalkingPolicy(env, WalkingConfig(stepping=s)), 40.0, 135.0, 2,
                      rule=rule, observer=watch)
        assert r.success != falls, (weight, r.reason, r.detail)
        if falls:
            assert peak["hip_yaw"] > 0.6 and peak["speed"] > 1.2, (weight, peak)
        else:
            assert peak["hip_yaw"] < 0.6 and peak["speed"] < 0.8, (weight, peak)


def test_torsion_is_validated_and_reaches_both_phases_contacts():
    with pytest.raises(ConfigError, match="torsion"):
        SteppingConfig(torsion="corner")
    import gymnasium as gym

    env = gym.make("HumanoidPush/Walk-v0", model="thesis72")
    pol = WalkingPolicy(env, WalkingConfig(stepping=dataclasses.replace(walking_stepping(), torsion="cwc")))
    assert pol.stand.cfg.contact.torsion == "cwc"  # the standing phase's contact solve
    assert pol.tasks.wid.cfg.contact.torsion == "cwc"  # the stepping force controller's
    assert np.isfinite(pol.predict(env.reset(seed=0)[0])[0]).all()
