"""The pure-numpy simple-model envs: dynamics, pushes, fall rules, stepping and validation."""

from __future__ import annotations

import numpy as np
import pytest

from hpe_baselines.simple_models.controllers import cop_feedback
from hpe_baselines.simple_models.regions import cmp_margin
from humanoid_push_envs.core.errors import ActionError, ConfigError
from humanoid_push_envs.envs import LIPMEnv, LIPMFlywheelEnv, LIPMStepEnv
from humanoid_push_envs.models import simple_params

p = simple_params("thesis72")


def _forward_push(J, duration=1e-3):
    return {"impulse_range": (J, J), "direction_deg": 0.0, "first_time": 0.05, "duration": duration,
            "max_pushes": 1}


def _ankle_policy(env):
    """Capture-point COP law (target mode, unlimited rate in effect): a = COP target over the support."""
    (xlo, xhi), (ylo, yhi) = env._lim

    def act(obs):
        x, y, vx, vy = obs[0], obs[1], obs[2], obs[3]
        cx = cop_feedback(p, x, vx)
        cy = min(yhi, max(ylo, 3.0 * (y + vy / p.omega)))
        return np.array([2 * (cx - xlo) / (xhi - xlo) - 1, 2 * (cy - ylo) / (yhi - ylo) - 1], np.float32)

    return act


@pytest.mark.parametrize("J,survives", [(22.2, True), (23.0, False)])
def test_lipm_fall_rule_is_the_ankle_bound(J, survives):
    """A near-instantaneous forward push: the capture-point controller survives just below 22.55 N·s, and the
    env ends the episode at once above it (the capture point left the support). The controller sees the push
    one 2 ms step late, which costs a factor e^{-ω dt} (0.6 %) of the bound."""
    env = LIPMEnv(model="thesis72", action_mode="target", control_dt=0.002, max_cop_rate=100.0, push=_forward_push(J))
    obs, _ = env.reset(seed=0)
    act = _ankle_policy(env)
    terminated, steps = False, 0
    while not terminated and steps < 2500:
        obs, _, terminated, _, info = env.step(act(obs))
        steps += 1
    assert terminated is (not survives)
    if not survives:
        assert info["termination"] == "capture_point_outside_support" and steps <= 30
    else:
        assert abs(info["com_vel"][0]) < 1e-2


def test_push_changes_momentum_by_the_impulse():
    """Linear dynamics: the difference between pushed and unpushed runs after a short pulse is Δv = J/m."""
    runs = []
    for J in (0.0, 7.2):
        env = LIPMEnv(model="thesis72", push=_forward_push(J, duration=0.005) if J else {"enabled": False})
        env.reset(seed=0)
        for _ in range(7):
            _, _, _, _, info = env.step(np.zeros(2, np.float32))
        runs.append(info)
    dv = runs[1]["com_vel"][0] - runs[0]["com_vel"][0]
    assert dv == pytest.approx(7.2 / 72.0, rel=2e-3)  # ω²·x·dt corrections during 20 ms are ~1e-3


def test_push_records_in_physical_units():
    env = LIPMEnv(model="thesis72",
                  push={"impulse_range": (10.0, 10.0), "first_time": 0.1, "duration": 0.1, "max_pushes": 1})
    env.reset(seed=3)
    records = []
    for _ in range(40):
        _, _, _, _, info = env.step(np.zeros(2, np.float32))
        if "push_finished" in info:
            records.append(info["push_finished"])
    assert len(records) == 1
    assert records[0]["impulse"] == pytest.approx(10.0, rel=1e-12)
    assert records[0]["delta_v"] == pytest.approx(10.0 / 72.0, rel=1e-12)


def test_cop_stays_in_the_support_and_rate_is_limited():
    env = LIPMEnv(model="thesis72", action_mode="rate", max_cop_rate=1.0, push={"enabled": False})
    env.reset(seed=0)
    prev = env._cop()
    for _ in range(50):
        _, _, term, _, info = env.step(np.array([1.0, -1.0], np.float32))
        cop = info["cop"]
        assert p.foot_back <= cop[0] <= p.foot_front
        assert abs(cop[0] - prev[0]) <= 1.0 * env.control_dt + 1e-12
        prev = cop
        if term:
            break
    assert cop[0] == pytest.approx(p.foot_front)


def test_flywheel_env_extends_the_recoverable_region():
    """A push between the ankle and hip bounds: recoverable only with the flywheel, which stays in range."""
    J = 24.5  # ankle bound 22.55 N·s, hip bound 25.79 N·s
    env = LIPMFlywheelEnv(model="thesis72", action_mode="target", max_cop_rate=100.0, push=_forward_push(J))
    obs, _ = env.reset(seed=0)
    assert LIPMEnv(model="thesis72", push=_forward_push(J))._fall_reason((J / 72 / p.omega + 1e-9, 0.0)) is not None
    from hpe_baselines.simple_models.controllers import BangBangFlywheel

    ctrl, t0 = BangBangFlywheel(p), None
    for k in range(400):
        t = k * env.control_dt
        if t0 is None and obs[2] > 0.1:
            t0 = t
        cop, tau = ctrl(t - t0, obs[0], obs[2]) if t0 is not None else (0.0, 0.0)
        a = np.array([cop / p.foot_front, 0.0, tau / p.tau_max, 0.0], np.float32)
        obs, _, term, _, info = env.step(a)
        assert not term
        assert abs(obs[env.obs_layout["theta"]][0]) <= p.theta_max + 1e-9
    assert abs(info["com_vel"][0]) < 0.05
    assert env._margin == pytest.approx(cmp_margin(p))


def test_step_env_places_the_foot_and_widens_the_support():
    env = LIPMStepEnv(model="thesis72", push={"enabled": False})
    obs, info = env.reset(seed=0)
    lay = env.obs_layout
    a = np.array([0.0, 0.0, 0.6, 0.0, -1.0, -1.0], np.float32)  # right foot 0.3 m forward, 0.2 s
    obs, _, _, _, info = env.step(a)
    assert obs[lay["phase"]][0] == -1.0 and info["swing_foot"] == "right"
    assert 0.18 < obs[lay["time_to_touchdown"]][0] <= 0.2
    hold = np.zeros(6, np.float32)
    for _ in range(25):
        obs, _, term, _, info = env.step(hold)
    assert obs[lay["phase"]][0] == 0.0 and info["swing_foot"] is None
    feet = obs[lay["feet"]].reshape(2, 2)
    assert feet[1, 0] == pytest.approx(0.3, abs=1e-6)
    gap = env.min_width + 0.5 * (env.max_width - env.min_width)
    assert feet[0, 1] - feet[1, 1] == pytest.approx(gap, abs=1e-6)
    assert env._poly[:, 0].max() == pytest.approx(0.3 + p.foot_front)


def test_step_recovers_a_push_beyond_the_hip_bound():
    """40 N·s forward: beyond ankle and hip; a step of the right foot 0.45 m ahead and out to the side (the lateral
    capture step of Eq. 3.34 lands outside the falling side), then capture-point COP
    control over the new double support, brings the COM to rest."""
    env = LIPMStepEnv(model="thesis72", action_mode="target", max_cop_rate=100.0, push=_forward_push(40.0))
    obs, _ = env.reset(seed=0)
    stepped = False
    for _ in range(400):
        lo, hi = env._poly.min(axis=0), env._poly.max(axis=0)
        centre = 0.5 * (lo + hi)
        xi = obs[0:2] + obs[2:4] / p.omega
        cop = np.clip(centre + 3.0 * (xi - centre), lo, hi)
        a = np.zeros(6, np.float32)
        a[:2] = 2 * (cop - lo) / np.maximum(hi - lo, 1e-9) - 1
        if not stepped and obs[2] > 0.3:
            a[2:] = [0.9, 0.25, -1.0, -1.0]  # right foot 0.45 m ahead, 0.35 m from the left (outward), quickest
            stepped = True
        obs, _, term, _, info = env.step(a)
        assert not term, info.get("termination")
    assert stepped and info["feet"][1, 0] == pytest.approx(0.45, abs=1e-6)
    assert abs(info["com_vel"][0]) < 0.02


def test_simple_env_validation():
    with pytest.raises(ConfigError, match="action_mode"):
        LIPMEnv(model="thesis72", action_mode="torque")
    with pytest.raises(ConfigError, match="push.body and push.point"):
        LIPMEnv(model="thesis72", push={"body": "pelvis"})
    with pytest.raises(ConfigError, match="max_width"):
        LIPMStepEnv(model="thesis72", min_width=0.4, max_width=0.2)
    with pytest.raises(ConfigError, match="not a preset"):
        LIPMEnv(model="atlas")
    env = LIPMEnv(model="thesis72")
    env.reset(seed=0)
    with pytest.raises(ActionError, match="shape"):
        env.step(np.zeros(3))
    with pytest.raises(ActionError, match="NaN or inf"):
        env.step(np.array([np.nan, 0.0]))
    _, _, _, _, info = env.step(np.array([3.0, 0.0]))
    assert info["action_clipped"]


def test_flywheel_env_matches_the_exact_discretization():
    """The reused LIPM step with −τ/(m z0) equals the exact ZOH of Eqs. (3.10)-(3.12) with the push input."""
    from humanoid_push_envs.dynamics import lipm_flywheel, with_external_acceleration

    env = LIPMFlywheelEnv(model="thesis72", action_mode="rate", max_cop_rate=1.0, push={"enabled": False})
    env.reset(seed=0, options={"state": (0.01, -0.02, 0.1, 0.05)})
    d = with_external_acceleration(lipm_flywheel(p)).discretize(env.control_dt)
    X = np.array([[0.01, 0.1, 0.0, 0.0, 0.0], [-0.02, 0.05, 0.0, 0.0, 0.0]])
    a = np.array([0.3, -0.2, 0.5, -0.1], np.float32)
    for _ in range(20):
        obs, *_ = env.step(a)
        for i in (0, 1):
            X[i] = d.A @ X[i] + d.B @ np.array([float(a[i]) * 1.0, float(a[2 + i]) * p.tau_max, 0.0])
    lay = env.obs_layout
    np.testing.assert_allclose(obs[lay["com_pos"]], X[:, 0], atol=1e-6)
    np.testing.assert_allclose(obs[lay["com_vel"]], X[:, 1], atol=1e-6)
    np.testing.assert_allclose(obs[lay["theta"]], X[:, 3], atol=1e-6)
    np.testing.assert_allclose(obs[lay["theta_rate"]], X[:, 4], atol=1e-5)


def _boundary_distance(px: float, py: float, poly: np.ndarray, n: int = 4000) -> float:
    """Distance from (px, py) to a polygon's boundary, by dense sampling of its edges (the brute-force reference)."""
    t = np.linspace(0.0, 1.0, n)[:, None]
    pts = np.concatenate([v + t * (w - v) for v, w in zip(poly, np.roll(poly, -1, axis=0))])
    return float(np.min(np.hypot(pts[:, 0] - px, pts[:, 1] - py)))


def test_step_env_projection_and_fall_rule_match_brute_force():
    """The plain-float projection onto the support polygon and the fall rule (capture point farther than a step
    from the support) against dense boundary sampling, on a staggered double support (a hexagon) and a single
    foot (a box): the projected point lies at the distance returned, the distance matches to 1e-4 m, and the fall
    decision agrees away from the 1 mm band around the step reach."""
    from humanoid_push_envs.envs.lipm_envs import _project

    env = LIPMStepEnv(model="thesis72", push={"enabled": False})
    env.reset(seed=0)
    env.feet[1] = [0.25, -0.2]  # right foot ahead and out: a hexagon
    env._update_support()
    rng = np.random.default_rng(0)
    for swing in (-1, 0):  # double support, then the left foot swinging (the right foot alone)
        env._swing = swing
        env._update_support()
        assert env._box == (swing == 0) and len(env._vertices) == (4 if swing == 0 else 6)
        for px, py in rng.uniform(-1.2, 1.2, (300, 2)):
            cx, cy, d = _project(px, py, env._edges)
            inside = env._inside(px, py)
            ref = 0.0 if inside else _boundary_distance(px, py, env._poly)
            assert d == pytest.approx(ref, abs=1e-4)
            assert np.hypot(cx - px, cy - py) == pytest.approx(d, abs=1e-12)
            if abs(ref - env.max_step_length) > 1e-3:
                fell = env._fall_reason((px, py)) is not None
                assert fell == (ref > env.max_step_length)


def test_step_env_cop_moves_onto_the_stance_foot_at_lift_off():
    """A COP under the left foot when the left foot lifts is projected onto the right foot before that step is
    integrated: the COM's lateral acceleration over the step is ω²(y − y_cop) with the COP already on the stance
    foot's edge (a COP still ramping in from the left foot would give 0.01 m/s more lateral speed)."""
    env = LIPMStepEnv(model="thesis72", action_mode="target", push={"enabled": False})
    obs, _ = env.reset(seed=0)
    lay = env.obs_layout
    for _ in range(10):  # the COP to the left edge of the double support
        obs, *_ = env.step(np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0], np.float32))
    assert obs[lay["cop"]][1] > 0.15
    y0, vy0 = float(obs[lay["com_pos"]][1]), float(obs[lay["com_vel"]][1])
    obs, *_ = env.step(np.array([0.0, 1.0, 0.0, 0.0, 0.0, 1.0], np.float32))  # lift the left foot, COP target left
    y1, vy1 = float(obs[lay["com_pos"]][1]), float(obs[lay["com_vel"]][1])
    edge = env.feet[1][1] + p.foot_width / 2  # the stance (right) foot's inner edge
    assert obs[lay["cop"]][1] == pytest.approx(edge, abs=1e-7)  # (float32 observation)
    expected = p.omega ** 2 * (0.5 * (y0 + y1) - edge) * env.control_dt
    assert vy1 - vy0 == pytest.approx(expected, abs=1e-3)


@pytest.mark.parametrize("cls", [LIPMEnv, LIPMFlywheelEnv, LIPMStepEnv])
def test_full_info_vectors_are_the_state_and_independent_of_each_other(cls):
    """``info_level="full"`` (the vectors share one fresh array per step): each entry equals the state it reports
    (COM from the observation at the model's height, the capture point of Eq. 3.13, the push point at the COM, the
    push force summing to the impulse), writing into one changes no other entry, and no later step's info."""
    env = cls(model="thesis72", action_mode="target", push=_forward_push(10.0, duration=0.05))
    obs, _ = env.reset(seed=3)
    lay = env.obs_layout
    infos, impulse = [], 0.0
    for _ in range(12):
        obs, _, _, _, info = env.step(np.zeros(env.action_space.shape, np.float32))
        c, v = obs[lay["com_pos"]], obs[lay["com_vel"]]
        np.testing.assert_allclose(info["com_pos"], [*c, p.com_height], atol=1e-6)
        np.testing.assert_allclose(info["com_vel"], [*v, 0.0], atol=1e-6)
        np.testing.assert_allclose(info["cop"], obs[lay["cop"]], atol=1e-6)
        np.testing.assert_allclose(info["capture_point"], c + v / p.omega, atol=1e-5)
        np.testing.assert_array_equal(info["push"]["point"], info["com_pos"])
        assert info["push"]["force"][1:].tolist() == [0.0, 0.0]
        impulse += info["push"]["force"][0] * env.control_dt
        infos.append(info)
    assert impulse == pytest.approx(10.0, rel=1e-9)  # the push (0.05 s from 0.05 s) lies inside the 12 steps
    first = infos[0]
    kept = {k: first[k].copy() for k in ("com_pos", "com_vel", "cop", "capture_point")}
    force, point = first["push"]["force"].copy(), first["push"]["point"].copy()
    first["com_pos"][:] = 7.0  # a user's in-place edit of one entry
    first["capture_point"][:] = -7.0
    np.testing.assert_array_equal(first["push"]["point"], point)
    np.testing.assert_array_equal(first["push"]["force"], force)
    for k in ("com_vel", "cop"):
        np.testing.assert_array_equal(first[k], kept[k])
    assert not np.shares_memory(first["com_pos"], infos[1]["com_pos"])
    np.testing.assert_array_equal(infos[1]["com_pos"][2], p.com_height)
