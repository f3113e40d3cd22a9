"""PR-MPC (thesis 4.3): prediction, phases, QP exactness, constraints, splines, failure path, errors."""

import numpy as np
import pytest

from hpe_baselines.mpc import PRMPC, PlanStatus, PRMPCConfig, lipm_state
from hpe_baselines.mpc.prediction import predict
from hpe_baselines.mpc.support import double_support_strip, signed_distance, support_polygon
from hpe_baselines.mpc.timeline import build_timeline, locate
from hpe_baselines.qp import QPStatus, solve_qp
from humanoid_push_envs.core.errors import ConfigError, NumericalError
from humanoid_push_envs.dynamics import lipm
from humanoid_push_envs.models.simple import simple_params

THESIS72 = simple_params("thesis72")

LEFT, RIGHT = (0.0, 0.125), (0.0, -0.125)


@pytest.mark.parametrize("first_dt", [0.05, 0.02])
def test_condensed_prediction_matches_stepping(first_dt):
    model = lipm(THESIS72)
    pred = predict(model, 0.05, 12, first_dt=first_dt)
    rng = np.random.default_rng(0)
    X0, U, w = rng.normal(size=3), rng.normal(size=12), rng.normal(size=12)
    d1 = model.discretize(first_dt)
    d = model.discretize(0.05)
    X = X0.copy()
    traj = []
    for k in range(12):
        sys = d1 if k == 0 else d
        dt = first_dt if k == 0 else 0.05
        X = sys.A @ X + sys.B[:, 0] * U[k]
        # the disturbance is a constant acceleration over the step: exact ZOH of the velocity channel
        X[0] += w[k] * (np.cosh(THESIS72.omega * dt) - 1) / THESIS72.omega ** 2
        X[1] += w[k] * np.sinh(THESIS72.omega * dt) / THESIS72.omega
        traj.append(X.copy())
    np.testing.assert_allclose(pred.trajectory(X0, U, w)[1:], np.array(traj), atol=1e-10)


def test_phase_layout_one_step():
    cfg = PRMPCConfig(n_steps=1)
    key, swing = locate(cfg, 0.0)
    tl = build_timeline(cfg, key, swing)
    assert (key.remaining_steps, key.in_shift, swing) == (1, True, "right")
    assert tl.knot_region[:2] == ("exact", "exact") and tl.knot_region[2] == "box"
    np.testing.assert_allclose(tl.touchdowns, [0.5])
    stance = [i for i, c in enumerate(tl.knot_center) if c[1] == 1.0]  # single support on the left foot
    assert len(stance) == 8  # 0.4 s of 0.05 s knots
    np.testing.assert_allclose(tl.goal, [0, 0.5, 0.5])  # Eq. (4.18): between stance and new foot
    key2, swing2 = locate(cfg, 0.52)  # after the touchdown: standing on both (known) feet
    assert key2.remaining_steps == 0 and swing2 == "left"
    key3, _ = locate(PRMPCConfig(n_steps=2), 0.23)  # mid-swing of step 1 of 2
    assert (key3.remaining_steps, key3.in_shift) == (2, False)
    assert key3.time_left_bins * cfg.phase_resolution == pytest.approx(0.27)


@pytest.mark.parametrize("M", [0, 1, 2, 3])
def test_qp_exact_and_backends_agree(M):
    cfg = PRMPCConfig(n_steps=M)
    X = lipm_state([0.02, -0.01], [0.45, 0.1], [0.0, 0.0])
    mpc = PRMPC(cfg)
    p = mpc.qp(X, (0.03, 0.12), (-0.02, -0.13), elapsed=0.0)
    assert p.n == 2 * (cfg.horizon_steps + M)  # 2(N + M) variables (4.3.1)
    res = {b: solve_qp(p.H, p.f, p.A, p.l, p.u, backend=b) for b in ("daqp", "osqp")}
    for r in res.values():
        assert r.status is QPStatus.SOLVED
        assert p.kkt_residual(r.x, r.y) <= 1e-6
    assert res["osqp"].objective == pytest.approx(res["daqp"].objective, rel=1e-6, abs=1e-9)
    n_u = cfg.horizon_steps
    for ax in (0, 1):  # footstep variables agree to 0.1 mm
        sl = slice(ax * (n_u + M) + n_u, (ax + 1) * (n_u + M))
        np.testing.assert_allclose(res["osqp"].x[sl], res["daqp"].x[sl], atol=1e-4)
    plan = mpc.plan(X, (0.03, 0.12), (-0.02, -0.13))
    assert plan.ok and plan.footsteps.shape == (M, 2)
    # the reported cost is the full objective Σ w/2 r² of Eq. (4.17), constants included
    pq, swing = mpc.phase_qp(0.0)
    theta, _ = mpc._theta(pq, X, (0.03, 0.12), (-0.02, -0.13), swing, None, 1.0)
    r = pq.G @ res["daqp"].x + pq.P @ theta
    assert plan.cost == pytest.approx(0.5 * np.sum(pq.w * r * r), rel=1e-6)
    assert plan.cost == pytest.approx(res["daqp"].objective + 0.5 * theta @ pq.Q0 @ theta, rel=1e-6)


def test_hessian_is_state_independent_and_cached():
    mpc = PRMPC(PRMPCConfig(n_steps=2))
    p1 = mpc.qp(lipm_state([0, 0], [0.3, 0], [0, 0]), LEFT, RIGHT)
    p2 = mpc.qp(lipm_state([0.1, 0.05], [-0.4, 0.2], [0.02, 0]), LEFT, RIGHT)
    np.testing.assert_array_equal(p1.H, p2.H)
    np.testing.assert_array_equal(p1.A, p2.A)
    assert not np.allclose(p1.f, p2.f)
    n = len(mpc._cache)
    for e in (0.0, 0.001, 0.002):  # the same discretized phase bin
        mpc.plan(lipm_state([0, 0], [0.3, 0], [0, 0]), LEFT, RIGHT, elapsed=e)
    assert len(mpc._cache) == n
    assert mpc.precompute() > n


def test_warm_started_solution_equals_a_cold_one():
    cfg = PRMPCConfig(n_steps=2)
    warm = PRMPC(cfg)
    for v in np.linspace(0.2, 0.6, 9):
        plan_w = warm.plan(lipm_state([0, 0], [v, 0.05], [0, 0]), LEFT, RIGHT)
    plan_c = PRMPC(cfg).plan(lipm_state([0, 0], [0.6, 0.05], [0, 0]), LEFT, RIGHT)
    np.testing.assert_allclose(plan_w.footsteps, plan_c.footsteps, atol=1e-7)
    np.testing.assert_allclose(plan_w.cop, plan_c.cop, atol=1e-7)


def test_double_support_region_is_the_exact_hull():
    rng = np.random.default_rng(3)
    a, b = np.array([0.08, 0.13]), np.array([-0.05, -0.12])
    hull = support_polygon([a, b], 0.1, 0.05)
    n, h = double_support_strip(a, b, 0.1, 0.05)
    lo, hi = np.minimum(a, b) - [0.1, 0.05], np.maximum(a, b) + [0.1, 0.05]
    pts = rng.uniform([-0.3, -0.3], [0.3, 0.3], size=(4000, 2))
    for p in pts:
        sd = signed_distance(hull, p)
        if abs(sd) < 1e-6:
            continue
        inside = np.all(p >= lo) and np.all(p <= hi) and abs(n @ (p - b)) <= h
        assert inside == (sd < 0)
    # the thesis's centre-to-corner half-width would admit points outside the hull
    corner = np.hypot(0.1, 0.05)
    assert corner > h


def test_plan_cop_stays_in_the_support():
    cfg = PRMPCConfig(n_steps=1)
    a, b = (0.06, 0.14), (-0.04, -0.11)
    plan = PRMPC(cfg).plan(lipm_state([0, 0], [0.35, -0.25], [0, 0]), a, b)
    assert plan.ok
    hull = support_polygon([a, b], 0.1, 0.05)
    stance = support_polygon([a], 0.1, 0.05)  # the right foot swings first: stand on the left
    for t, z in zip(plan.t[1:], plan.cop[1:]):
        if t <= cfg.shift_time + 1e-9:
            assert signed_distance(hull, z) <= 1e-7
        elif t <= plan.touchdown_times[0] + 1e-9:
            assert signed_distance(stance, z) <= 1e-7


def test_quintic_com_spline_is_c2_and_interpolates():
    plan = PRMPC(PRMPCConfig(n_steps=1)).plan(lipm_state([0, 0], [0.4, 0.1], [0, 0]), LEFT, RIGHT)
    for k in (1, 5, 12):
        tk = plan.t[k]
        for q, ref in zip(plan.com_at(tk), (plan.com[k], plan.com_vel[k], plan.com_acc[k])):
            np.testing.assert_allclose(q, ref, atol=1e-9)
        before, after = plan.com_at(tk - 1e-7), plan.com_at(tk + 1e-7)
        for qb, qa in zip(before, after):
            np.testing.assert_allclose(qb, qa, atol=1e-4)
    # the COM acceleration at knots obeys the LIPM, ẍ = ω²(x − x_c)
    np.testing.assert_allclose(plan.com_acc, THESIS72.omega ** 2 * (plan.com - plan.cop), atol=1e-9)
    # between knots: one quintic per interval, velocity and acceleration its derivatives (central differences,
    # error O(h²) times the 3rd/4th derivative), and a quintic's 6th difference vanishes
    h = 1e-4
    for t in np.linspace(plan.t[2] + 0.003, plan.t[3] - 0.003, 5):
        p, v, a = plan.com_at(t)
        pm, vm, _ = plan.com_at(t - h)
        pp, vp, _ = plan.com_at(t + h)
        np.testing.assert_allclose((pp - pm) / (2 * h), v, atol=1e-6)
        np.testing.assert_allclose((vp - vm) / (2 * h), a, atol=1e-4)
    ts = plan.t[4] + np.linspace(0.0, 1.0, 7) * (plan.t[5] - plan.t[4])
    xs = np.array([plan.com_at(t)[0] for t in ts])
    np.testing.assert_allclose(np.diff(xs, 6, axis=0), 0.0, atol=1e-12)


def test_failure_path_softens_then_falls_back_never_nan(monkeypatch):
    cfg = PRMPCConfig(n_steps=1, terminal_capture=True)
    mpc = PRMPC(cfg)
    X_bad = lipm_state([0, 0], [3.0, 0], [0, 0])  # 216 N·s: no single step captures this
    plan = mpc.plan(X_bad, LEFT, RIGHT)
    assert mpc.last_result.status is QPStatus.PRIMAL_INFEASIBLE
    assert plan.status is PlanStatus.SOFTENED
    assert np.all(np.isfinite(plan.cop)) and np.all(np.isfinite(plan.footsteps))
    good = mpc.plan(lipm_state([0, 0], [0.3, 0], [0, 0]), LEFT, RIGHT)
    assert good.status is PlanStatus.OPTIMAL
    monkeypatch.setattr(mpc, "_soften", lambda *a: (None, None))
    prev = mpc.plan(X_bad, LEFT, RIGHT, elapsed=0.01)
    assert prev.status is PlanStatus.PREVIOUS
    np.testing.assert_array_equal(prev.footsteps, good.footsteps)
    fresh = PRMPC(cfg)
    monkeypatch.setattr(fresh, "_soften", lambda *a: (None, None))
    hold = fresh.plan(X_bad, LEFT, RIGHT)
    assert hold.status is PlanStatus.HOLD and np.all(np.isfinite(hold.cop))


def test_bad_inputs_name_the_field():
    mpc = PRMPC(PRMPCConfig())
    with pytest.raises(NumericalError, match="X"):  # a NaN state is a run-time failure, not a configuration
        mpc.plan(lipm_state([np.nan, 0], [0, 0], [0, 0]), LEFT, RIGHT)
    with pytest.raises(ConfigError, match="shape"):
        mpc.plan(np.zeros((2, 4)), LEFT, RIGHT)
    with pytest.raises(ConfigError, match="disturbance"):
        mpc.plan(lipm_state([0, 0], [0, 0], [0, 0]), LEFT, RIGHT, disturbance=np.zeros((3, 2)))
    with pytest.raises(ConfigError, match="n_steps"):
        PRMPCConfig(n_steps=4)
    with pytest.raises(ConfigError, match="shift_time"):
        PRMPCConfig(shift_time=0.07)
    with pytest.raises(ConfigError, match="first_swing"):
        PRMPCConfig(first_swing="middle")
    with pytest.raises(ConfigError, match="w_input"):
        PRMPCConfig(w_input=0.0)


def test_walking_objective_steps_forward():
    cfg = PRMPCConfig(n_steps=3, objective="capture_point", desired_velocity=(0.4, 0.0), first_swing="left")
    plan = PRMPC(cfg).plan(lipm_state([0, 0], [0.4, 0], [0, 0]), LEFT, RIGHT)
    assert plan.ok
    xs = plan.footsteps[:, 0]
    assert np.all(np.diff(np.concatenate([[0.0], xs])) > 0.02)  # every step lands further forward
    assert xs[0] == pytest.approx(0.4 * cfg.step_time, abs=0.05)  # first step ≈ v_des · T_step
    assert plan.footstep_feet == ("left", "right", "left")
    assert np.mean(plan.com_vel[:20, 0]) == pytest.approx(0.4, abs=0.15)


def test_step_width_weight_holds_the_width_and_leaves_the_length():
    """``w_step_width`` weighs only the footsteps' lateral offset from nominal (x and y are separate QP blocks): the
    step lengths equal those of the plan without it, to 1e-9, and every step's width is within 3 cm of the nominal
    0.25 m (the free plan's strays by more than 5 cm); ``w_step`` (both axes) would pull the lengths toward v_des·T
    too."""
    state = lipm_state([0.0, 0.0], [0.25, 0.1], [0.0, 0.0])
    plans = {}
    for name, kw in {"free": {}, "width": {"w_step_width": 10.0}, "both": {"w_step": 10.0}}.items():
        cfg = PRMPCConfig(n_steps=3, desired_velocity=(0.4, 0.0), first_swing="left", step_time=0.35, **kw)
        plans[name] = PRMPC(cfg).plan(state, LEFT, RIGHT)
        assert plans[name].ok
    np.testing.assert_allclose(plans["width"].footsteps[:, 0], plans["free"].footsteps[:, 0], atol=1e-9)
    assert np.max(np.abs(plans["both"].footsteps[:, 0] - plans["free"].footsteps[:, 0])) > 0.02

    def width_error(p):
        ys = np.concatenate([[RIGHT[1]], p.footsteps[:, 1]])  # the first stance foot is the right one
        return np.abs(np.abs(np.diff(ys)) - 0.25)

    assert np.max(width_error(plans["width"])) < 0.03 and np.max(width_error(plans["free"])) > 0.05
    with pytest.raises(ConfigError, match="w_step_width"):
        PRMPCConfig(w_step_width=-1.0)


def test_update_replans_per_the_configured_mode():
    X = lipm_state([0, 0], [0.4, 0], [0, 0])
    td = PRMPC(PRMPCConfig(n_steps=1, replan="touchdown"))
    first = td.update(X, LEFT, RIGHT, elapsed=0.0)
    assert td.update(X * 1.1, LEFT, RIGHT, elapsed=0.02) is first  # between touchdowns: the stored plan
    assert td.update(X, LEFT, RIGHT, elapsed=0.5, touchdown=True) is not first
    td.reset()
    assert td.last_plan is None
    tick = PRMPC(PRMPCConfig(n_steps=1, replan="every_tick"))
    a = tick.update(X, LEFT, RIGHT, elapsed=0.0)
    assert tick.update(X, LEFT, RIGHT, elapsed=0.02) is not a
