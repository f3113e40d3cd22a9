"""The PR-MPC walking policy on Walk-v0 (the walking issue): walking, stopping, phase-locked pushes, robustness."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

from hpe_baselines.estimation.feet import IVX, IVY
from hpe_baselines.mpc import PRMPC, PRMPCConfig, lipm_state
from hpe_baselines.stepping.config import SteppingConfig
from hpe_baselines.walking.config import WalkingConfig, walking_stepping
from hpe_baselines.walking.policy import WalkingPolicy, prmpc_walk
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.evaluation.walking import gait_statistics, run_walk

POLICY = "hpe_baselines.walking.policy:prmpc_walk"


@pytest.mark.slow
def test_walks_at_the_commanded_speed_with_alternating_uncrossed_steps():
    r = run_walk(POLICY, "thesis72", 0.4, seed=5, duration=10.0, window=5.0)
    assert not r.fell, r.reason
    assert r.mean_speed == pytest.approx(0.4, abs=0.05)
    assert abs(r.lateral_speed) < 0.05
    assert r.alternating and not r.crossed
    assert r.footholds >= 20  # ~0.35 s per step over 10 s
    assert r.step_length == pytest.approx(0.4 * 0.35, abs=0.03)  # v · step period on a steady walk
    assert 0.15 <= r.step_width <= 0.3


@pytest.mark.slow
def test_a_zero_command_stops_the_walk_and_the_robot_stands():
    env = gym.make("HumanoidPush/Walk-v0", model="thesis72", push={"enabled": False}, episode_length_s=10)
    pol = prmpc_walk(env)
    obs, info = env.reset(seed=4, options={"command_speed": 0.4})
    speeds = []
    for k in range(int(7.0 / 0.0025)):
        if k == int(4.0 / 0.0025):
            assert pol.walking and np.hypot(*info["com_vel"][:2]) > 0.2
            env.unwrapped.set_command_speed(0.0)
        a, _ = pol.predict(obs)
        obs, _, term, _, info = env.step(a)
        assert not term, info.get("termination")
        if k >= int(4.0 / 0.0025):
            speeds.append(float(np.hypot(*info["com_vel"][:2])))
    assert not pol.walking and pol.phase == "balance"
    assert max(speeds[-int(0.5 / 0.0025):]) < 0.05  # at rest within 3 s of the zero command


@pytest.mark.slow
@pytest.mark.parametrize("phase", ["right:0.5", "double:0.5"])
def test_a_phase_locked_push_lands_in_its_phase(phase):
    support, fraction = phase.split(":")
    env = gym.make("HumanoidPush/Walk-v0", model="thesis72", episode_length_s=6, push={
        "impulse_range": (10, 10), "first_time": 2.0, "gait_phase": phase, "max_pushes": 1, "direction_deg": 90})
    pol = prmpc_walk(env)
    obs, info = env.reset(seed=1, options={"command_speed": 0.4})
    seen = None
    for _ in range(int(4.0 / 0.0025)):
        a, _ = pol.predict(obs)
        obs, _, term, _, info = env.step(a)
        assert not term
        if info["push"]["active"] and seen is None:
            seen = dict(info["gait"])
    assert seen is not None, "the push never came"
    T = seen["expected_duration"]
    assert seen["support"] == support and float(fraction) <= seen["phase"] <= float(fraction) + 2.01 * 0.0025 / T
    assert env.unwrapped.push_history[0].start_time >= 2.0


@pytest.mark.slow
def test_ten_thousand_ticks_of_random_pushes_no_nan_and_deterministic():
    def run(ticks: int) -> tuple[np.ndarray, int]:
        env = gym.make("HumanoidPush/Walk-v0", model="thesis72", episode_length_s=15, command_speed_range=(0.0, 0.6),
                       push={"impulse_range": (5, 80), "interval_range": (0.8, 1.5), "first_time": 1.5})
        pol = prmpc_walk(env)
        obs, _ = env.reset(seed=11)
        trace, episodes = [], 1
        for k in range(ticks):
            a, _ = pol.predict(obs)
            assert np.all(np.isfinite(a)) and np.all(np.abs(a) <= 1.0)
            assert np.isfinite(pol.last["timing"]["total"])
            obs, _, term, trunc, info = env.step(a)
            trace.append(info["com_pos"].copy())
            if term or trunc:
                assert not info["physics_diverged"]
                obs, _ = env.reset(seed=11 + episodes)
                pol.reset()
                episodes += 1
        return np.array(trace), episodes

    a, n = run(10_000)
    assert n >= 2  # pushes up to 80 N·s: some episodes end in a fall, cleanly, and the loop goes on
    b, _ = run(1_500)
    np.testing.assert_array_equal(a[:1_500], b)


def test_the_plan_takes_the_commanded_velocity_per_solve():
    """desired_velocity per call = the same config value fixed (it is a parameter of the QP)."""
    X = lipm_state([0.0, 0.0], [0.3, 0.0], [0.0, -0.1])
    kw = dict(objective="com", n_steps=3, step_time=0.35, shift_time=0.0, first_swing="left")
    a = PRMPC(PRMPCConfig(**kw, desired_velocity=(0.4, 0.05))).plan(X, (-0.1, 0.125), (0.0, -0.125))
    b = PRMPC(PRMPCConfig(**kw)).plan(X, (-0.1, 0.125), (0.0, -0.125), desired_velocity=(0.4, 0.05))
    np.testing.assert_allclose(a.footsteps, b.footsteps, atol=1e-9)
    assert a.footsteps[-1, 0] > 0.2  # it walks forward
    with pytest.raises(ConfigError, match="desired_velocity"):
        PRMPC(PRMPCConfig(**kw)).plan(X, (-0.1, 0.125), (0.0, -0.125), desired_velocity=(np.nan, 0.0))


def test_walking_config_errors():
    with pytest.raises(ConfigError, match="multiple of 0.05"):
        WalkingConfig(step_time=0.22, double_support_time=0.1)
    with pytest.raises(ConfigError, match="lookahead"):
        WalkingConfig(lookahead=4)
    with pytest.raises(ConfigError, match="objective"):
        WalkingConfig(objective="zmp")


def test_gait_statistics_flags_crossing_and_repeats():
    ok = [(0.3, "left", 0.1, 0.1), (0.6, "right", 0.2, -0.1), (0.9, "left", 0.3, 0.1)]
    s = gait_statistics(ok, 0.0, 0.0)
    assert s["alternating"] and not s["crossed"] and s["step_length"] == pytest.approx(0.1)
    assert s["step_width"] == pytest.approx(0.2) and s["step_width_std"] == pytest.approx(0.0)
    crossed = [*ok, (1.2, "right", 0.4, 0.15)]
    assert gait_statistics(crossed, 0.0, 0.0)["crossed"]
    assert not gait_statistics([*ok, (1.2, "left", 0.5, 0.1)], 0.0, 0.0)["alternating"]


def test_the_gait_clock_of_the_policy():
    env = gym.make("HumanoidPush/Walk-v0", model="thesis72", push={"enabled": False})
    pol = WalkingPolicy(env, WalkingConfig(speed=0.3))
    obs, _ = env.reset(seed=0, options={"command_speed": 0.0})  # the fixed speed wins over the observation
    assert pol.gait["phase"] is None
    phases = []
    for _ in range(400):
        a, _ = pol.predict(obs)
        obs, *_ = env.step(a)
        phases.append((pol.gait["support"], pol.gait["phase"]))
    assert pol.walking and pol.last["desired_velocity"][0] == pytest.approx(0.3, abs=0.02)
    assert {s for s, _ in phases} >= {"double", "left"} or {s for s, _ in phases} >= {"double", "right"}
    assert all(0.0 <= p < 1.0 for _, p in phases if p is not None)


@pytest.mark.slow
def test_walking_on_the_feet_ekf_estimate():
    """The walker on its own sensors (6.6 feet EKF): it walks, and the estimated COM-to-feet offset, the EKF's COM
    velocity and the fed-back COM velocity (the kinematic one fused with the accelerometer) track the truth (the
    absolute position drifts: leg odometry cannot observe it)."""
    errs = []

    def observer(env, info, pol):
        d = pol.stand.dyn
        rel_est = d.com[:2] - d.foot_pos[:, :2].mean(axis=0)
        rel_true = info["com_pos"][:2] - info["foot_pos"][:, :2].mean(axis=0)
        vel_est = pol.stand.source.estimator.ekf.x[[IVX, IVY]]
        errs.append(np.r_[rel_est - rel_true, vel_est - info["com_vel"][:2], d.com_vel[:2] - info["com_vel"][:2]])

    r = run_walk("hpe_baselines.walking.policy:prmpc_walk_estimated", "thesis72", 0.3, seed=2, duration=6.0,
                 window=3.0, observer=observer)
    assert not r.fell, r.reason
    assert r.mean_speed == pytest.approx(0.3, abs=0.06)
    e = np.array(errs[400:])
    rms = np.sqrt((e ** 2).mean(axis=0))
    # measured: offset 0.7 / 0.1 mm, EKF velocity 0.035 / 0.011 m/s, fed-back velocity 0.0012 / 0.0054 m/s (x / y;
    # the kinematic one alone, the default before: 0.014 / 0.020)
    assert np.all(rms[:2] < 0.005) and np.all(rms[2:4] < 0.06) and np.all(rms[4:] < 0.02), rms


def test_hpe_walk_cli(tmp_path, capsys):
    from humanoid_push_envs.apps.walk import main

    assert main(["table", "--commands", "0.3", "--seeds", "0", "--duration", "1.5", "--window", "0.5",
                 "--workers", "1", "--out", str(tmp_path / "t")]) == 0
    out = capsys.readouterr().out
    assert "| thesis72 | 0.30 | 0 | no |" in out and (tmp_path / "t" / "walks.json").is_file()
    assert main(["plot", "--command", "0.3", "--duration", "2.0", "--push", "5", "--push-time", "1.0",
                 "--gait-phase", "right:0.5", "--out", str(tmp_path / "p")]) == 0
    assert (tmp_path / "p" / "walk.png").stat().st_size > 10_000
    out = capsys.readouterr().out
    assert "pushes: [{'index': 0" in out and "'direction_deg': 90.0" in out  # the push came (phase-locked)
    assert main(["plot", "--gait-phase", "hop:0.5", "--push", "5", "--out", str(tmp_path / "q")]) == 2


def test_the_walking_objective_on_the_exact_lipm():
    """The decision behind ``objective="com"``: on the LIPM, Eq. 4.17's velocity term walks at the command, Eq.
    4.40's capture-point goal (constant within a support phase) far below it."""
    from hpe_baselines.walking.lipm import lipm_walk_speed

    vx, vy = lipm_walk_speed(0.4, "com", weights={"w_com": 0.1}, duration=5.0)
    assert vx == pytest.approx(0.4, abs=0.01) and abs(vy) < 0.01
    assert lipm_walk_speed(0.4, "capture_point", duration=5.0)[0] < 0.2


@pytest.mark.slow
def test_a_push_toward_the_staying_foot_makes_the_other_foot_step():
    """In double support, pushed toward the side of the foot due to stay, the walker swings that foot instead
    (Multi-Strategy PR-MPC inside the walk) and recovers."""
    switching = "hpe_baselines.walking.policy:prmpc_walk_switch_feet"
    pols: list = []
    keep = lambda env, info, pol: pols.append(pol) if len(pols) == n else None
    n = 0
    r = run_walk(switching, "thesis72", 0.4, seed=0, duration=4.0, window=1.0, observer=keep)
    assert not r.fell and pols[0].foot_switches == 0  # unpushed, the feet alternate
    n = 1
    push = {"impulse_range": (25, 25), "direction_deg": 270, "max_pushes": 1, "first_time": 3.0,
            "gait_phase": "double:0.5"}
    r = run_walk(switching, "thesis72", 0.4, seed=0, duration=6.5, window=1.0, push=push, observer=keep)
    assert not r.fell and len(r.pushes) == 1
    assert pols[1].foot_switches >= 1


@pytest.mark.slow
def test_the_pelvis_keeps_facing_the_feet_at_speed():
    """primus at 0.6 m/s, the seed that fell at 3.9 s while the hip-yaw references followed each touchdown: the
    steps' yaw reaction turned the free pelvis until both hip-yaw joints and the waist reached their ±0.6 rad
    limits. With the hip-yaw joints held at home (the walker's ``hip_yaw_weight=10``) it walks and they stay near
    home on average, with only short excursions. (Not their peak: a transient turn of the pelvis
    reaches 0.24 or 0.63 rad on this walk depending on rounding, e.g. one or two BLAS threads, while the mean stays
    0.055-0.080 rad and the time above 0.4 rad 0-3.5 %; seeds 0-7 at most 0.107 and 8.2 %. The free pelvis,
    ``prmpc_walk_free_pelvis``, reads 0.26-0.29 rad and 28-31 % on the same walk.)"""
    yaw = []

    def observer(env, info, pol):
        names = list(pol.stand.desc.joint_names)
        q = env.unwrapped.data.qpos[7:]
        yaw.append([q[names.index(n)] for n in ("l_hip_yaw", "r_hip_yaw", "torso_yaw")])

    r = run_walk(POLICY, "primus", 0.6, seed=1, duration=6.0, window=2.0, observer=observer)
    assert not r.fell, r.reason
    worst = np.abs(np.array(yaw)).max(axis=1)  # the largest of the three yaw joints, each tick (rad)
    assert worst.mean() < 0.15
    assert (worst > 0.4).mean() < 0.1
    assert WalkingConfig().stepping.hip_yaw_weight == 10.0


def test_hip_yaw_references_stay_home_at_touchdown():
    import dataclasses

    from hpe_baselines.walking.config import walking_stepping
    from hpe_baselines.walking.policy import prmpc_walk_free_pelvis

    env = gym.make("HumanoidPush/Walk-v0", model="thesis72", push={"enabled": False})
    obs, _ = env.reset(seed=0)
    for pol, held in ((prmpc_walk(env), True), (prmpc_walk_free_pelvis(env), False)):
        pol.predict(obs)
        t, d = pol.tasks, pol.stand.dyn
        q = d.q.copy()
        q[7:][t.hip_yaw] = 0.3  # a turned pelvis
        d.update(q, d.v)
        t.touchdown(d)
        np.testing.assert_allclose(t.q_ref[t.hip_yaw], t.home[t.hip_yaw] if held else 0.3)
        knees = np.array(["knee" in n for n in pol.stand.desc.joint_names])
        np.testing.assert_allclose(t.q_ref[knees], q[7:][knees])  # the other leg joints: the touchdown angles
        assert np.all(t.posture_weights[t.hip_yaw] == (10.0 if held else t.cfg.leg_posture_weight))
    with pytest.raises(ConfigError, match="hip_yaw_weight"):
        dataclasses.replace(walking_stepping(), hip_yaw_weight=-1.0)


def test_foothold_log_counts_steps_not_bounces_or_scuffs():
    from humanoid_push_envs.evaluation.walking import FootholdLog

    log = FootholdLog()
    feet = {"left": [0.0, 0.1], "right": [0.0, -0.1]}
    t = 0.0

    def feed(support, dt=0.1, **moved):
        nonlocal t
        feet.update(moved)
        t += dt
        log.update({"gait": {"support": support}, "time": t,
                    "foot_pos": np.array([[*feet["left"], 0.0], [*feet["right"], 0.0]])})

    feed("double")
    feed("left"), feed("double", right=[0.0, -0.1])   # in place: the right foot lifts and lands where it stood
    feed("right"), feed("double", left=[0.15, 0.1])   # the left steps 0.15 m
    feed("left", dt=0.01), feed("double", dt=0.01, right=[0.005, -0.1])  # a 10-ms scuff after lift-off
    feed("left"), feed("double", right=[0.3, -0.1])   # the right steps
    feed("left", dt=0.02), feed("double", right=[0.31, -0.1])  # it bounces at landing: the same foothold, later
    feed("right"), feed("double", left=[0.45, 0.1])
    assert [f[1] for f in log.footholds] == ["right", "left", "right", "left"]
    assert [round(f[2], 3) for f in log.footholds] == [0.0, 0.15, 0.31, 0.45]
    s = gait_statistics(log.footholds, 0.0, 0.0)
    assert s["alternating"] and s["step_length"] == pytest.approx(0.45 / 3)


@pytest.mark.parametrize("period", [1, 4])
def test_the_walking_plan_is_re_optimized_every_replan_period_ticks(period):
    """``SteppingConfig.replan_period``: between re-optimizations the plan object stays the same; it changes only
    on ticks whose manoeuvre tick count is a multiple of the period, or when a new step's plan starts (count 0)."""
    env = gym.make("HumanoidPush/Walk-v0", model="thesis72", push={"enabled": False}, command_speed_range=(0.4, 0.4))
    pol = WalkingPolicy(env, WalkingConfig(stepping=dataclasses.replace(walking_stepping(), replan_period=period)))
    obs, _ = env.reset(seed=0)
    prev, counts = None, {"kept": 0, "reoptimized": 0}
    for _ in range(int(2.0 / 0.0025)):
        a, _ = pol.predict(obs)
        obs, _, term, _, _ = env.step(a)
        assert not term
        if pol.plan_ is not None and prev is not None and pol.phase in ("shift", "swing"):
            k = round((pol.t - pol.dt - pol.t0) / pol.dt)  # this tick's count within its manoeuvre
            if pol.plan_ is prev:
                counts["kept"] += 1
            elif k > 0:
                assert k % period == 0, (k, period)
                counts["reoptimized"] += 1
        prev = pol.plan_
    assert pol.walk_steps >= 3
    assert counts["reoptimized"] > 0
    if period == 1:
        assert counts["kept"] <= 0.02 * counts["reoptimized"]  # a failed re-optimization keeps the plan
    else:
        assert counts["kept"] >= 2 * counts["reoptimized"]  # three of every four ticks keep it


def test_replan_period_errors():
    for bad in (0, 101, 2.0, True):
        with pytest.raises(ConfigError, match=r"replan_period=.* must be an int in \[1, 100\]"):
            SteppingConfig(replan_period=bad)


@pytest.mark.slow
def test_a_push_toward_the_staying_foot_takes_a_quick_step():
    """Pushed left at mid double support before the right foot's swing (32 N·s, beyond the fixed-timing walker
    on this seed), the left foot's catching step lifts at the right foot's touchdown instead of after a 0.1 s
    double support, and the walk goes on; unpushed, no step is quick (the plans cost about the same)."""
    pols: list = []
    keep = lambda env, info, pol: pols.append(pol) if len(pols) == n else None
    n = 0
    r = run_walk(POLICY, "thesis72", 0.4, seed=1, duration=4.0, window=1.0, observer=keep)
    assert not r.fell and pols[0].quick_steps == 0
    push = {"impulse_range": (32, 32), "direction_deg": 90, "max_pushes": 1, "first_time": 3.0,
            "gait_phase": "double:0.5"}
    n = 1
    r = run_walk(POLICY, "thesis72", 0.4, seed=1, duration=6.5, window=1.0, push=push, observer=keep)
    assert not r.fell and len(r.pushes) == 1, r.reason
    assert pols[1].quick_steps >= 1
    fixed = "hpe_baselines.walking.policy:prmpc_walk_fixed_timing"
    assert run_walk(fixed, "thesis72", 0.4, seed=1, duration=6.5, window=1.0, push=push).fell


def test_quick_step_ratio_errors():
    for bad in (-0.1, 1.5):
        with pytest.raises(ConfigError, match="quick_step_ratio"):
            WalkingConfig(quick_step_ratio=bad)
