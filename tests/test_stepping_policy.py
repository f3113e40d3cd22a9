"""The PR-MPC + DBFC stepping policy: no needless step, the trigger, steps that land on the plan, robustness and
determinism (the contact transitions and the swing's re-targeting: ``test_stepping_transitions.py``)."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

from hpe_baselines.stepping.config import SteppingConfig, held_cop_stepping
from hpe_baselines.stepping.policy import SteppingPolicy
from hpe_baselines.wbc.standing import ankle
from hpe_baselines.wbc.swing import landing_height
from humanoid_push_envs.adapter import adapted
from humanoid_push_envs.core.errors import ConfigError
from tests.helpers.rollouts import assert_same_actions, pushed_stand_env, run_episode


def test_below_the_trigger_it_is_the_standing_policy():
    """A push the ankle strategy holds (10 N·s): no plan, no step; with the feet's corners kept (``corner=2``) and
    the plain COM velocity (``momentum_in_plan=False``) the standing policy's actions exactly; the default (the
    corners cut, the standing phase's COM feedback on the momentum-adjusted velocity) the same phases, no step."""
    e1, e2 = pushed_stand_env(10.0), pushed_stand_env(10.0)
    step, stand = SteppingPolicy(e1, SteppingConfig(corner=2.0, momentum_in_plan=False)), ankle(e2)
    assert_same_actions((e1, e2), (step, stand), seed=3, ticks=800)
    assert step.steps == 0 and step.last["phase"] == "stand"
    env = pushed_stand_env(10.0, seconds=3.0)
    pol = SteppingPolicy(env)
    log, fell, _ = run_episode(env, pol, seed=3)
    assert not fell and pol.steps == 0 and {r["phase"] for r in log} == {"stand"}


@pytest.mark.parametrize(("seed", "direction"), [(3, 67.5), (6, 292.5)])
def test_off_axis_push_keeps_the_loaded_foot_flat_with_the_corners_cut(seed, direction):
    """28 N·s a little off sideways, where the standing phase's COP goes to a corner of the loaded foot: with the
    corners kept the foot rolls onto the corner (one contact point, no torsional friction), turns by more than
    30° (39-40° measured) and the robot falls; with the default cut (``corner=1.6``) it recovers and no foot
    turns by 10°. Both without the stall trigger (``stall_residual=None``), which recovers these pushes with
    either region, and with the weight shift's COP held (:func:`~hpe_baselines.stepping.config.held_cop_stepping`,
    where this was measured: with the default's COP lead the kept corners at seed 3 still turn the foot by 39.7°,
    but the robot recovers)."""
    from hpe_baselines.stepping.landings import foot_turn, foot_yaws

    turns = {}
    for corner in (2.0, 1.6):
        env = pushed_stand_env(28.0, direction, seconds=4.15)
        yaw0 = foot_yaws(env.reset(seed=seed)[1]["foot_quat"])
        turn = [0.0]

        def hook(p, info, turn=turn, yaw0=yaw0):
            turn[0] = max(turn[0], foot_turn(info["foot_quat"], yaw0))

        pol = SteppingPolicy(env, held_cop_stepping(SteppingConfig(corner=corner, stall_residual=None)))
        _, fell, info = run_episode(env, pol, seed=seed, hook=hook)
        turns[corner] = (fell, np.degrees(turn[0]), float(np.hypot(*info["com_vel"][:2])))
    assert turns[2.0][0] and turns[2.0][1] > 30.0, turns
    assert not turns[1.6][0] and turns[1.6][1] < 10.0 and turns[1.6][2] < 0.1, turns


def test_the_swing_foot_lands_at_the_height_of_a_foot_on_the_ground():
    """The stance foot's sole height when its F/T sensor reads contact; a stance foot tipped up on an edge (3.2 cm,
    no contact) gives the swing foot's own height; with neither in contact, the lower sole."""
    z = np.array([0.001, 0.032])
    assert landing_height(z, (True, True), 1) == pytest.approx(0.032)
    assert landing_height(z, (True, False), 1) == pytest.approx(0.001)
    assert landing_height(z, (False, True), 0) == pytest.approx(0.032)
    assert landing_height(z, (False, False), 1) == pytest.approx(0.001)


def test_a_stalled_ankle_strategy_steps_before_the_capture_point_leaves_the_box():
    """37 N·s at 60°, on the plain COM velocity (``momentum_in_plan=False``, the policy the trigger was found on):
    ξ stops 1 cm behind the toe of the loaded foot, inside the box the unloaded foot carries forward, while the
    ankle strategy's contact solve misses its wrench. Without the triggers inside the support (stall and edge) no
    step is planned until ξ leaves the support (after 1.3 s), and on the box support the robot falls; with the
    stall trigger the step starts within 0.15 s of the push's end and the robot comes to rest. With the edge
    trigger too (the default) that one fires first, as early. The momentum-adjusted velocity without the edge
    trigger does not stall here: its capture point leaves the hull at 1.36 s and two steps recover the push. The
    plain-velocity rows on the weight shift's held COP (:func:`~hpe_baselines.stepping.config.held_cop_stepping`,
    where they were measured; with the default's COP lead the plain velocity with the edge trigger falls after 2
    steps), the default's own rows on the default."""
    plain = {"momentum_in_plan": False}
    for cfg in (held_cop_stepping(SteppingConfig(stall_residual=None, edge_time=None, support_region="box", **plain)),
                held_cop_stepping(SteppingConfig(stall_residual=None, edge_time=None, **plain))):
        env = pushed_stand_env(37.0, 60.0, seconds=4.0)
        log, fell, _ = run_episode(env, SteppingPolicy(env, cfg))
        starts = [r["time"] for r in log if r["phase"] == "shift"]
        assert not starts or starts[0] > 1.3, starts
        assert fell or cfg.support_region == "hull"
    for cfg, trigger in ((held_cop_stepping(SteppingConfig(edge_time=None, **plain)), "stall"),
                         (held_cop_stepping(SteppingConfig(**plain)), "edge"),
                         (SteppingConfig(), "edge"), (SteppingConfig(edge_time=None), "capture_point")):
        env = pushed_stand_env(37.0, 60.0, seconds=4.0)
        pol = SteppingPolicy(env, cfg)
        triggers: list = []
        log, fell, info = run_episode(env, pol, hook=lambda p, _, triggers=triggers: triggers.append(p.trigger))
        start = next(r["time"] for r in log if r["phase"] == "shift")
        first = next(t for t in triggers if t is not None)
        assert not fell and first == trigger and pol.steps >= 1, (first, pol.steps)
        assert start < (1.4 if trigger == "capture_point" else 1.25), start
        assert float(np.hypot(*info["com_vel"][:2])) < 0.1, info["com_vel"]


@pytest.mark.parametrize("direction", [90.0, 270.0])
def test_a_capture_point_held_at_the_edge_of_the_support_steps(direction):
    """35 N·s sideways with at most one step: the ankle strategy holds ξ just inside the loaded foot's outer edge
    while the unloaded foot slides inward. Without the edge trigger (``edge_time=None``) the step waits until ξ
    crosses the edge (~1.7 s), the feet by then close together, and the robot falls; with it (the default,
    0.1 s) the step starts 0.1 s after ξ reached the edge band, the foot nearest ξ swinging, and one step brings
    the robot to rest. The fall without the trigger on the weight shift's held COP
    (:func:`~hpe_baselines.stepping.config.held_cop_stepping`, where it was measured; with the default's COP lead
    the late step at 270° is followed by a second one that recovers)."""
    one = {"strategies": ("NS", "LS1", "RS1")}
    env = pushed_stand_env(35.0, direction)
    log, fell, _ = run_episode(env, SteppingPolicy(env, held_cop_stepping(SteppingConfig(edge_time=None, **one))))
    assert fell and next(r["time"] for r in log if r["phase"] == "shift") > 1.6
    env = pushed_stand_env(35.0, direction)
    pol = SteppingPolicy(env, SteppingConfig(**one))
    log, fell, info = run_episode(env, pol)
    start, strategy = next((r["time"], r["strategy"]) for r in log if r["phase"] == "shift")
    assert not fell and pol.steps == 1 and pol.trigger == "edge" and start < 1.3, (pol.trigger, start)
    assert strategy == ("LS1" if direction == 90.0 else "RS1")  # the loaded foot, nearest ξ, steps out
    assert float(np.hypot(*info["com_vel"][:2])) < 0.1, info["com_vel"]


def test_the_edge_trigger_counts_consecutive_ticks_in_the_band():
    """``_stalled`` on a scripted violation sequence (m): "edge" after ``edge_time`` of consecutive standing ticks
    within ``stall_depth`` inside the edge, not before, not after a tick deeper inside, never beyond the
    trigger margin (that is the capture-point trigger's) and never with ``edge_time=None``."""
    env = pushed_stand_env(0.0)
    pol = SteppingPolicy(env)
    n = round(pol.cfg.edge_time / pol.dt)
    assert [pol._stalled(-0.01) for _ in range(n)][-2:] == [None, "edge"]
    pol.reset()
    out = [pol._stalled(v) for v in [-0.01] * (n - 1) + [-0.03] + [-0.005] * (n - 1)]
    assert set(out) == {None}  # the deeper tick restarted the count
    assert pol._stalled(-0.005) == "edge" and pol._stalled(0.01) is None
    off = SteppingPolicy(env, SteppingConfig(edge_time=None))
    assert not off.edge_on and {off._stalled(-0.01) for _ in range(2 * n)} == {None}
    with pytest.raises(ConfigError, match="edge_time"):
        SteppingConfig(edge_time=0.0)


def test_the_trigger_tests_the_capture_point_against_the_hull_of_the_feet():
    """``support_region="hull"``: the violation is the signed distance to the convex hull of the two feet's
    rectangles (exact inside, the same sign outside; ``hpe_baselines.mpc.support`` as the reference) on random
    staggered stances; ``"box"`` is the bounding box's, so a point in a corner the box adds reads inside it."""
    from types import SimpleNamespace

    from hpe_baselines.mpc.support import signed_distance, support_polygon

    env = pushed_stand_env(1.0)
    hull, box = SteppingPolicy(env), SteppingPolicy(env, SteppingConfig(support_region="box"))
    half = hull.foot_half
    rng = np.random.default_rng(7)
    for _ in range(400):
        feet = np.zeros((2, 3))
        feet[:, :2] = rng.uniform(-0.3, 0.3, (2, 2))
        xi = rng.uniform(-0.6, 0.6, 2)
        d = SimpleNamespace(foot_pos=feet)
        v, ref = hull._support_violation(d, xi), signed_distance(support_polygon(feet[:, :2], *half), xi)
        assert np.sign(v) == np.sign(ref) and (ref > 0 or abs(v - ref) < 1e-12), (v, ref)
        assert v <= ref + 1e-12
    d = SimpleNamespace(foot_pos=np.array([[0.2, 0.15, 0.0], [0.0, -0.15, 0.0]]))
    corner = np.array([-half[0] + 0.005, 0.15 + half[1] - 0.005])  # the box's rear-left corner, off both feet
    assert box._support_violation(d, corner) < 0 < hull._support_violation(d, corner)
    with pytest.raises(ConfigError, match="support_region='polygon'"):
        SteppingConfig(support_region="polygon")


def test_a_staggered_stance_steps_again_where_the_box_would_wait():
    """45 N·s at 135°, seed 3: after the first step the feet are staggered and ξ sits in a corner of their
    bounding box outside the hull. Tested against the box the policy waits there and falls (on the weight shift's
    held COP, :func:`~hpe_baselines.stepping.config.held_cop_stepping`, where it was measured; with the default's
    COP lead the box recovers too, with 3 steps); against the hull (the default) it steps again and comes to rest."""
    env = pushed_stand_env(45.0, 135.0)
    _, fell, _ = run_episode(env, SteppingPolicy(env, held_cop_stepping(SteppingConfig(support_region="box"))), seed=3)
    assert fell
    env = pushed_stand_env(45.0, 135.0)
    pol = SteppingPolicy(env)
    _, fell, info = run_episode(env, pol, seed=3)
    assert not fell and pol.steps >= 2 and float(np.hypot(*info["com_vel"][:2])) < 0.1, (pol.steps, info["com_vel"])


def test_through_the_hydraulic_adapter_the_stall_trigger_is_off():
    """32.5 N·s sideways (90°), seed 0: the stall fires in torque mode and its one step recovers; through the valves
    the same stall step falls (its balance phase loses the new stance; on the weight shift's held COP), while the
    ankle strategy alone holds the push. So the default policy is built without the trigger there and recovers. The
    momentum-adjusted velocity is off through the valves too (``momentum_actuations``), on in torque mode."""
    env = pushed_stand_env(32.5, 90.0, seconds=3.0)
    pol = SteppingPolicy(env)
    _, fell, _ = run_episode(env, pol)
    assert pol.stall_on and pol.momentum_on and not fell and pol.trigger == "stall"
    env = pushed_stand_env(32.5, 90.0, seconds=3.0, action_mode="hydraulic")
    made = {}
    policy = adapted(lambda e: made.setdefault("p", SteppingPolicy(e)))(env)
    _, fell, info = run_episode(env, policy)
    step = made["p"]
    assert not step.stall_on and not step.momentum_on and not fell and step.trigger != "stall", step.trigger
    on = adapted(lambda e: SteppingPolicy(e, SteppingConfig(momentum_actuations=("torque", "hydraulic"))))(env)
    assert on.policy.momentum_on
    env = pushed_stand_env(32.5, 90.0, seconds=3.0, action_mode="hydraulic")
    both = held_cop_stepping(SteppingConfig(stall_actuations=("torque", "hydraulic")))  # measured there; with the
    # default's COP lead the forced stall step recovers this push too
    forced = {}
    policy = adapted(lambda e: forced.setdefault("p", SteppingPolicy(e, both)))(env)
    _, fell, _ = run_episode(env, policy)
    assert forced["p"].stall_on and fell  # forced on through the valves: the stall step and a fall
    for field in ("stall_actuations", "momentum_actuations"):
        with pytest.raises(ConfigError, match=f"{field} entry='valves'"):
            SteppingConfig(**{field: ("valves",)})


@pytest.mark.slow
def test_a_push_beyond_the_ankle_strategy_is_recovered_with_a_step_on_the_plan():
    """25 N·s forward: the ankle strategy falls (its maximum is ~20 N·s), the stepping policy steps and comes to
    rest; every foot lands within 3 cm of its planned footstep."""
    env = pushed_stand_env(25.0)
    _, fell, _ = run_episode(env, ankle(env))
    assert fell
    pol = SteppingPolicy(env)
    log, fell, _ = run_episode(env, pol)
    assert not fell and pol.steps >= 1
    assert float(np.hypot(*pol.stand.dyn.com_vel[:2])) < 0.1
    assert {"shift", "swing"} <= {r["phase"] for r in log}
    for planned, landed in pol.landings:
        assert np.linalg.norm(landed - planned) < 0.03


@pytest.mark.slow
def test_random_pushes_10000_ticks_never_nan_and_falls_end_cleanly():
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72", episode_length_s=25.0,
                   push={"impulse_range": (10.0, 60.0), "first_time": 0.5, "interval_range": (1.0, 2.0)})
    pol = SteppingPolicy(env)
    obs, _ = env.reset(seed=7)
    falls = ticks = 0
    while ticks < 10_000:
        a, _ = pol.predict(obs)
        assert np.all(np.isfinite(a)) and np.all(np.abs(a) <= 1.0)
        assert pol.last.get("wid_ok", True) or pol.last.get("wid_status")  # a failed QP names its status
        obs, _, term, trunc, info = env.step(a)
        ticks += 1
        if term or trunc:
            falls += bool(term)
            assert not term or info["termination"] in ("torso_tilt", "pelvis_low", "ground_contact",
                                                       "physics_diverged")
            obs, _ = env.reset()
    assert falls >= 1  # pushes up to 60 N·s: some are not recoverable, and those end the episode


def test_same_seed_same_trajectory():
    runs = []
    for _ in range(2):
        env = pushed_stand_env(26.0, seconds=1.8)
        pol = SteppingPolicy(env)
        log, _, info = run_episode(env, pol)
        runs.append((np.array([r["tau"] for r in log]), info["com_pos"] if "com_pos" in info else None))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])


def test_config_errors_name_the_field():
    with pytest.raises(ConfigError, match="strategies"):
        SteppingConfig(strategies=("XS1",))
    with pytest.raises(ConfigError, match=r"unknown keys \['n_step'\]"):
        SteppingConfig(mpc={"n_step": 1})
    with pytest.raises(ConfigError, match="replan"):
        SteppingConfig(replan="sometimes")
    with pytest.raises(ConfigError, match="support_scale"):
        SteppingConfig(support_scale=1.5)
    with pytest.raises(ConfigError, match="corner"):
        SteppingConfig(corner=0.5)
    with pytest.raises(ConfigError, match=r"stall_residual=0.*\(0"):
        SteppingConfig(stall_residual=0.0)
    with pytest.raises(ConfigError, match="stall_depth"):
        SteppingConfig(stall_depth=-0.01)
    with pytest.raises(ConfigError, match="SWNG"):
        SteppingConfig(weights={"SWNG": 1.0})


@pytest.mark.slow
@pytest.mark.parametrize("velocity, impulse, direction", [("fused", 40.0, 90.0), ("fused", 40.0, 180.0),
                                                         ("kinematic", 40.0, 90.0), ("ekf", 30.0, 180.0)])
def test_stepping_on_its_estimated_state_with_sensor_noise(velocity, impulse, direction):
    """The stepping policy on its own noisy sensors (the feet EKF of 6.6) recovers with a step a push beyond the
    privileged ankle policy's maximum, and the fed-back COM velocity tracks the truth. With the default COM velocity
    (the kinematic one fused with the accelerometer): 40 N·s to the left (ankle: 34.06 N·s) and 40 N·s backward
    (ankle: 23.75; 45 N·s here was recovered on the weight shift's held COP, and on the default's COP lead it fells
    seeds 0-2 after 2 steps while 40 and 50 recover: README, stepping); with the kinematic one alone (the policy
    before), 40 N·s to the left, not backward, where a slipping stance foot misleads it (README); with the EKF's
    (``velocity="ekf"``), 30 N·s backward on the earlier stepping policy
    (:func:`~hpe_baselines.stepping.config.earlier_stepping`, where the band was found: on the default, which plans
    on smaller feet, this push fells seed 1)."""
    from hpe_baselines.stepping.config import earlier_stepping
    from hpe_baselines.stepping.policy import SteppingPolicy, prmpc_dbfc_estimated

    env = pushed_stand_env(impulse, direction, sensor_noise={"joint_pos": 0.001, "imu_gyro": 0.01, "ft_force": 2.0})
    pol = prmpc_dbfc_estimated(env)
    if velocity != "fused":
        cfg = pol.cfg if velocity != "ekf" else earlier_stepping(pol.cfg)
        pol = SteppingPolicy(env, dataclasses.replace(cfg, standing=dataclasses.replace(
            cfg.standing, state_options={"velocity": velocity})))
    assert pol.stand.source.name == "feet_ekf" and pol.stand.source.velocity == velocity
    errs = []

    def hook(p, info):  # the velocity fed back: the fused and kinematic ones are the dynamics model's, else the EKF's
        fed = p.stand.dyn.com_vel[:2] if velocity != "ekf" else p.stand.source.estimator.ekf.x[2:4]
        errs.append(fed - info["com_vel"][:2])

    _, fell, info = run_episode(env, pol, seed=1, hook=hook)
    assert not fell, info.get("termination")
    assert pol.steps >= 1
    rms = np.sqrt(np.mean(np.square(errs[400:])))
    assert rms < 0.1, rms  # m/s, against the push's Δv of 0.42-0.56 m/s


def test_the_standing_estimator_variant_assumes_both_feet_planted():
    from hpe_baselines.stepping.policy import prmpc_dbfc_standing_estimator

    assert prmpc_dbfc_standing_estimator(pushed_stand_env(0.0)).stand.source.name == "estimated"


@pytest.mark.parametrize("yaw", [0.0, 0.7, -2.5])
def test_lateral_gap_and_foot_yaw_in_the_heading_frame(yaw):
    """The leg-crossing measure of ``landings``: left minus right along the heading's left axis, any heading; the
    foot yaw from its quaternion."""
    from hpe_baselines.stepping.landings import foot_yaws, lateral_gap

    left_axis = np.array([-np.sin(yaw), np.cos(yaw), 0.0])
    forward = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    feet = np.array([0.12 * left_axis + 0.3 * forward, -0.08 * left_axis])
    assert lateral_gap(feet, yaw) == pytest.approx(0.20, abs=1e-12)
    assert lateral_gap(feet[::-1], yaw) == pytest.approx(-0.20, abs=1e-12)  # crossed
    quat = np.array([[np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)], [1.0, 0.0, 0.0, 0.0]])
    np.testing.assert_allclose(foot_yaws(quat), [yaw, 0.0], atol=1e-12)


def test_pr_mpc_plans_on_the_real_or_the_force_controllers_feet():
    """``plan_support_scale`` (decision: None, the force controller's ``support_scale`` of each foot): every
    strategy's PR-MPC has the feet's half-sizes times it, 1.0 gives the real feet (``prmpc_dbfc_real_feet``, the
    walker's and the earlier default's), an explicit ``mpc`` override wins, and a scale outside [0.1, 1] is refused
    with the field's name."""
    from hpe_baselines.stepping.config import earlier_stepping
    from hpe_baselines.stepping.policy import prmpc_dbfc_real_feet
    from hpe_baselines.walking.config import walking_stepping

    env = pushed_stand_env(0.0)
    real = SteppingPolicy(env).foot_half
    np.testing.assert_allclose(real, [0.1, 0.05])
    cases = ((SteppingConfig(), 0.8 * real), (walking_stepping(), real), (earlier_stepping(), real),
             (SteppingConfig(plan_support_scale=0.5), 0.5 * real), (prmpc_dbfc_real_feet(env).cfg, real),
             (SteppingConfig(plan_support_scale=None, support_scale=0.7), 0.7 * real),
             (SteppingConfig(plan_support_scale=0.5, mpc={"foot_half_width": 0.03}), [0.05, 0.03]))
    for cfg, half in cases:
        pol = SteppingPolicy(env, cfg)
        for mpc in pol.mpc.controllers.values():
            np.testing.assert_allclose([mpc.cfg.foot_half_length, mpc.cfg.foot_half_width], half, rtol=1e-12)
        np.testing.assert_allclose(pol.foot_half, real)  # the trigger's support stays the real feet
    for bad in (0.05, 1.5, float("nan")):
        with pytest.raises(ConfigError, match="plan_support_scale"):
            SteppingConfig(plan_support_scale=bad)
