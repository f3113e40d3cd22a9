"""Push Recovery Model Predictive Control (thesis 4.3) with its real-time structure (4.3.4).

    mpc = PRMPC(PRMPCConfig(n_steps=2))
    plan = mpc.plan(lipm_state(com, com_vel, cop), left=(0, .125), right=(0, -.125), elapsed=0.0)
    plan.cop_at(t), plan.com_at(t), plan.footsteps, plan.touchdown_times, plan.status

``elapsed`` is the time since the start of the manoeuvre (the start of the shift phase); together with the
fixed timings it says how many footsteps are left and where the phase boundaries fall. Each distinct
discretized phase gets one :class:`~hpe_baselines.mpc.phase_qp.PhaseQP` (H factorized once, X_t-factored f and
bounds, a warm-started persistent DAQP model), built on first use or by :meth:`PRMPC.precompute`.
"""

from __future__ import annotations

import time

import numpy as np

from hpe_baselines.mpc.config import PRMPCConfig
from hpe_baselines.mpc.phase_qp import PhaseQP
from hpe_baselines.mpc.plan import MPCPlan, PlanStatus
from hpe_baselines.mpc.prediction import predict
from hpe_baselines.mpc.timeline import PhaseKey, build_timeline, first_interval, locate
from hpe_baselines.qp.backends import DaqpSolver
from hpe_baselines.qp.problem import QPProblem, QPResult, QPStatus
from humanoid_push_envs.core.errors import ConfigError, NumericalError
from humanoid_push_envs.dynamics import StateSpace, lipm
from humanoid_push_envs.models.simple import SimpleModelParams, simple_params


def lipm_state(com, com_vel, cop) -> np.ndarray:
    """Per-axis LIPM states [[x, ẋ, x_c], [y, ẏ, y_c]] from 2-vectors (m, m/s, m)."""
    X = np.empty((2, 3))
    X[:, 0], X[:, 1], X[:, 2] = com[:2], com_vel[:2], cop[:2]
    return X


class PRMPC:
    """PR-MPC on a continuous linear single-axis model (default: the LIPM of Eq. 3.5 for ``params``).

    ``params``: the robot's simple-model parameters, or anything :func:`simple_params` takes (a preset name);
    they fill the config's robot-derived fields (:meth:`PRMPCConfig.for_robot`) and the default model.
    """

    def __init__(self, cfg: PRMPCConfig | None = None, model: StateSpace | None = None,
                 params: SimpleModelParams | str = "thesis72", b_err: np.ndarray | None = None):
        self.params = simple_params(params)
        self.cfg = (cfg or PRMPCConfig()).for_robot(self.params)
        self.model = model if model is not None else lipm(self.params)
        self.b_err = b_err
        self.pred = predict(self.model, self.cfg.dt, self.cfg.horizon_steps, b_err)
        self._preds = {round(self.cfg.dt / self.cfg.phase_resolution): self.pred}
        self._cache: dict[tuple[PhaseKey, str], PhaseQP] = {}
        self.last_plan: MPCPlan | None = None
        self.last_result: QPResult | None = None
        self.last_timing: dict[str, float] = {}
        self._zero_w = np.zeros((self.cfg.horizon_steps, 2))
        self._vd = np.asarray(self.cfg.desired_velocity, dtype=float)
        self._soft_solver: DaqpSolver | None = None  # the softened retry's solver, made on first need

    # -- the precomputed phases -------------------------------------------------------------------
    def phase_qp(self, elapsed: float) -> tuple[PhaseQP, str]:
        key, swing = locate(self.cfg, elapsed)
        entry = self._cache.get((key, swing))
        if entry is None:
            delta = first_interval(self.cfg, key)
            kb = round(delta / self.cfg.phase_resolution)
            if kb not in self._preds:
                self._preds[kb] = predict(self.model, self.cfg.dt, self.cfg.horizon_steps, self.b_err, delta)
            entry = PhaseQP(self.cfg, self._preds[kb], build_timeline(self.cfg, key, swing))
            self._cache[(key, swing)] = entry
        return entry, swing

    def precompute(self) -> int:
        """Build every phase of the manoeuvre at ``phase_resolution``; returns how many."""
        t, end = 0.0, self.cfg.shift_time + self.cfg.n_steps * self.cfg.step_time
        while t <= end + 1e-12:
            self.phase_qp(t)
            t += self.cfg.phase_resolution
        return len(self._cache)

    def _theta(self, pq: PhaseQP, X, left, right, swing, disturbance, alpha, desired_velocity=None):
        X = np.asarray(X, dtype=float)
        if X.shape != (2, self.pred.n):
            raise ConfigError(f"state X must have shape (2, {self.pred.n}) (per axis {self.model.state_names}), "
                              f"got {X.shape}")
        left, right = np.asarray(left, float)[:2], np.asarray(right, float)[:2]
        N = self.cfg.horizon_steps
        if disturbance is None:
            w = self._zero_w
        else:
            w = alpha * np.asarray(disturbance, dtype=float)
            if w.shape != (N, 2):
                raise ConfigError(f"disturbance must be a ({N}, 2) array of accelerations (m/s²), got {w.shape}")
        a, b = (left, right) if swing == "left" else (right, left)
        vd = self._vd if desired_velocity is None else self._desired(desired_velocity)
        theta = pq.lay.pack(X, w, a, b, vd)
        if not np.isfinite(theta).all():
            bad = [n for n, v in (("X", X), ("left", left), ("right", right), ("disturbance", w))
                   if not np.isfinite(v).all()]
            raise NumericalError(f"PR-MPC input {', '.join(bad)} contains NaN or inf")
        return theta, w

    @staticmethod
    def _desired(v) -> np.ndarray:
        v = np.asarray(v, dtype=float)
        if v.shape != (2,) or not (abs(v[0]) <= 5.0 and abs(v[1]) <= 5.0):  # NaN fails the comparison too
            raise ConfigError(f"desired_velocity={v.tolist()!r} must be a finite (vx, vy) within ±5 m/s")
        return v

    def qp(self, X, left, right, elapsed: float = 0.0, disturbance=None, alpha: float = 1.0,
           desired_velocity=None) -> QPProblem:
        """The QP for this state, as a :class:`QPProblem` (H, f, A, l, u), for inspection."""
        pq, swing = self.phase_qp(elapsed)
        theta, _ = self._theta(pq, X, left, right, swing, disturbance, alpha, desired_velocity)
        return pq.problem(theta)

    # -- solving ----------------------------------------------------------------------------------
    def plan(self, X, left, right, elapsed: float = 0.0, disturbance=None, alpha: float = 1.0,
             desired_velocity=None) -> MPCPlan:
        """Solve PR-MPC from per-axis model state X (2 × n), the feet centres and the manoeuvre time.

        ``disturbance`` (N × 2, m/s², scaled by α) is the known perturbation trajectory of Eq. (4.41).
        ``desired_velocity`` (vx, vy) m/s overrides the config's walking velocity of Eq. (4.40) for this solve
        (it enters the QP's parameter vector: a changing command costs no refactorization).
        Never returns NaN; a failed QP gives a softened, previous or hold plan (see :class:`PlanStatus`).
        """
        t0 = time.perf_counter()
        pq, swing = self.phase_qp(elapsed)
        theta, w = self._theta(pq, X, left, right, swing, disturbance, alpha, desired_velocity)
        f, lo, hi = pq.data(theta)
        res = pq.solver.solve(f, lo, hi)
        t_qp = time.perf_counter()
        self.last_result = res
        status = PlanStatus.OPTIMAL
        z = res.x
        if not res.ok:
            z, status = self._soften(pq, f, lo, hi)
        if z is None:
            plan = self._fallback(np.asarray(X, float), left, right, elapsed, res.status)
        else:
            qp_cost = res.objective if status is PlanStatus.OPTIMAL else None  # ½zᵀHz + fᵀz, from the solver
            plan = self._make_plan(pq, z, theta, f, np.asarray(X, float), elapsed, swing, status, res.status, qp_cost)
        plan.solve_time = time.perf_counter() - t0
        #: seconds: phase lookup + QP update + solve ("reopt"), and the whole call ("plan")
        self.last_timing = {"reopt": t_qp - t0, "plan": plan.solve_time}
        if plan.status is not PlanStatus.HOLD:
            self.last_plan = plan
        return plan

    def reset(self) -> None:
        """Forget the stored plan (a new manoeuvre); the precomputed phases stay."""
        self.last_plan = None
        self.last_result = None

    def update(self, X, left, right, elapsed: float = 0.0, touchdown: bool = False, disturbance=None,
               alpha: float = 1.0) -> MPCPlan:
        """Receding-horizon use (4.3.6). With ``replan="every_tick"`` this re-optimizes on every call; with
        ``"touchdown"`` only on the first call, when ``touchdown`` is true, or when the stored plan no longer
        covers ``elapsed`` (or was a HOLD), and otherwise returns the stored plan unchanged."""
        p = self.last_plan
        if (self.cfg.replan == "every_tick" or touchdown or p is None or p.status is PlanStatus.HOLD
                or not p.t[0] - 1e-12 <= elapsed <= p.t[-1]):
            return self.plan(X, left, right, elapsed, disturbance, alpha)
        return p

    def _soften(self, pq: PhaseQP, f, lo, hi):
        """Retry with every inequality soft (violations cost a large quadratic penalty), through the QP layer."""
        if self._soft_solver is None:
            self._soft_solver = DaqpSolver(soft_inequalities=True, soft_penalty=1e-8)
        res = self._soft_solver.solve(QPProblem.trusted(pq.H, f, pq.solver.A, lo, hi))
        if res.ok:
            return res.x, PlanStatus.SOFTENED
        return None, None

    def _fallback(self, X, left, right, elapsed, qp_status: QPStatus) -> MPCPlan:
        prev = self.last_plan
        if prev is not None and prev.t[0] <= elapsed <= prev.t[-1]:
            return prev.shifted(elapsed)
        N, dt = self.cfg.horizon_steps, self.cfg.dt
        lo = np.minimum(left, right) - [self.cfg.foot_half_length, self.cfg.foot_half_width]
        hi = np.maximum(left, right) + [self.cfg.foot_half_length, self.cfg.foot_half_width]
        cop = np.clip(X[:, self.pred.iz], lo, hi)
        rep = lambda v: np.repeat(np.asarray(v, float)[None], N + 1, axis=0)
        return MPCPlan(elapsed + dt * np.arange(N + 1), rep(X[:, self.pred.ic]), rep(X[:, self.pred.iv]),
                       rep(np.zeros(2)), rep(cop), np.zeros((N, 2)), np.zeros((0, 2)), (), np.zeros(0),
                       PlanStatus.HOLD, qp_status.value, float("inf"))

    def _make_plan(self, pq: PhaseQP, z, theta, f, X, elapsed, swing, status, qp_status,
                   qp_cost: float | None = None) -> MPCPlan:
        pred, N, nu = pq.pred, self.cfg.horizon_steps, self.pred.nu
        out = pq.readout(z, theta)  # (2, 4, N)
        knots = np.empty((2, 4, N + 1))
        knots[:, :3, 0] = X[:, pq.state_idx]
        knots[:, 3, 0] = X @ pred.accel_X + pred.accel_w * theta[pq.lay.w[0].start::N][:2]
        knots[:, :, 1:] = out
        knots = knots.transpose(1, 2, 0)  # (4, N + 1, 2)
        zz = z.reshape(2, pq.nza)  # per axis: Ū (N·nu), then the K footsteps
        rates, steps = zz[:, 0:N * nu:nu].T.copy(), zz[:, N * nu:].T.copy()
        return MPCPlan(elapsed + pq.pred.knot_times, knots[0], knots[1], knots[3], knots[2], rates,
                       steps, pq.footstep_feet(swing), elapsed + pq.tl.touchdowns, status, qp_status.value,
                       pq.cost(z, theta, f, qp_cost))
