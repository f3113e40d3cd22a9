"""The PR-MPC quadratic program of one discretized phase (4.3.1-4.3.4), precomputed.

Decision vector (both axes): z = [Ū_x (N·nu), v_x (K), Ū_y (N·nu), v_y (K)]: COP rates and the K footsteps.
Every cost residual and bound is affine in a parameter vector

    θ = [X_x, X_y, α w̄_x, α w̄_y, a, b, lo, hi, v_des, 1]

(model states, disturbance, the two known feet a and b, their bounding box lo/hi, the desired velocity), so
f = F θ, l = L θ, u = U θ are single products with precomputed matrices ("factoring out X_t", 4.3.4) and H
and most of A never change. The only data that depend on the feet non-linearly are the angled
double-support rows (4.29-4.34), refreshed when the feet move.

**Angled edges.** The double-support polygon of two equal axis-aligned feet is their bounding box cut by the
strip |n·(z − b)| ≤ h, n ⊥ (a − b). The thesis bounds the strip with Δ = centre-to-corner distance; the exact
half-width is the support function h = Δx|n_x| + Δy|n_y| ≤ Δ (equal only when n points at a corner), so
we use h: with Δ the COP could leave the hull near the corners. Eqs. (4.33)-(4.34) also carry sign slips in
the O₀x_R terms; the rows below are derived from (4.31) directly.
"""

from __future__ import annotations

import numpy as np

from hpe_baselines.mpc.config import PRMPCConfig
from hpe_baselines.mpc.prediction import Prediction
from hpe_baselines.mpc.support import double_support_strip
from hpe_baselines.mpc.timeline import Timeline
from hpe_baselines.qp.parametric import ParametricQP
from hpe_baselines.qp.problem import QPProblem
from humanoid_push_envs.core.capture import capture_point


class ThetaLayout:
    """Index ranges of θ."""

    def __init__(self, n: int, N: int):
        self.n, self.N = n, N
        o = 0
        self.X = [slice(o, o + n), slice(o + n, o + 2 * n)]
        o += 2 * n
        self.w = [slice(o, o + N), slice(o + N, o + 2 * N)]
        o += 2 * N
        self.a, self.b, self.lo, self.hi, self.vd = ([o + 2 * j, o + 2 * j + 1] for j in range(5))
        self.one = o + 10
        self.size = o + 11

    def pack(self, X, w, a, b, vd) -> np.ndarray:
        th = np.empty(self.size)
        th[self.X[0]], th[self.X[1]] = X[0], X[1]
        th[self.w[0]], th[self.w[1]] = w[:, 0], w[:, 1]
        th[self.a], th[self.b] = a, b
        th[self.lo], th[self.hi] = np.minimum(a, b), np.maximum(a, b)
        th[self.vd] = vd
        th[self.one] = 1.0
        return th


class PhaseQP:
    """Precomputed QP data for one :class:`Timeline`."""

    def __init__(self, cfg: PRMPCConfig, pred: Prediction, tl: Timeline, terminal_capture: bool | None = None):
        self.cfg, self.pred, self.tl = cfg, pred, tl
        N, nu, K = pred.N, pred.nu, tl.K
        self.lay = lay = ThetaLayout(pred.n, N)
        self.nza = N * nu + K
        self.nz = 2 * self.nza
        omega = float(np.sqrt(max(pred.model.A[pred.iv, pred.ic], 1e-12)))
        self.omega = omega
        self.exact = np.array([r == "exact" for r in tl.knot_region])
        self.state_idx = np.array([pred.ic, pred.iv, pred.iz])  # X's columns [c, ċ, z]
        terminal = cfg.terminal_capture if terminal_capture is None else terminal_capture
        Gs, Ps, ws = [], [], []
        rows, lows, ups = [], [], []
        out_G, out_T = [], []
        delta = (cfg.foot_half_length, cfg.foot_half_width)
        for ax in (0, 1):
            z0 = ax * self.nza
            free = {name: self._state_rows(idx, z0, ax) for name, idx in (("c", pred.ic), ("v", pred.iv),
                                                                        ("z", pred.iz))}

            def seq_terms(coef, z0=z0, ax=ax):  # coef (r, K+2) over seq -> (G part on v, P part on θ)
                G = np.zeros((coef.shape[0], self.nz))
                G[:, z0 + N * nu:z0 + self.nza] = coef[:, 2:]
                P = np.zeros((coef.shape[0], lay.size))
                P[:, lay.a[ax]], P[:, lay.b[ax]] = coef[:, 0], coef[:, 1]
                return G, P

            ones = np.ones((N, 1))
            vd = np.zeros((N, lay.size))
            vd[:, lay.vd[ax]] = 1.0
            Gc, Tc = free["c"]
            Gv, Tv = free["v"]
            Gz, Tz = free["z"]
            if cfg.objective == "com":  # Eq. (4.17) with the goal of (4.18)-(4.19)
                Gg, Pg = seq_terms(ones @ tl.goal[None])
                Gs += [Gc - Gg, Gv]
                Ps += [Tc - Pg, Tv - vd]
                ws += [cfg.w_com] * N + [cfg.w_vel] * N
            else:  # Eqs. (4.37)-(4.40): capture point onto the centre of support (+ v_des/ω when walking)
                Gg, Pg = seq_terms(tl.knot_center)
                Gs.append(capture_point(Gc, Gv, omega) - Gg)
                Ps.append(capture_point(Tc, Tv, omega) - Pg - vd / omega)
                ws += [cfg.w_com] * N
            Gu = np.zeros((N * nu, self.nz))
            Gu[:, z0:z0 + N * nu] = np.eye(N * nu)
            Gs.append(Gu)
            Ps.append(np.zeros((N * nu, lay.size)))
            ws += [cfg.w_input] * (N * nu)
            # Footsteps: reference = stance foot + nominal offset (width ± side, length v_des·T_step).
            step_G, step_P = self._step_rel(ax, z0 + N * nu)
            off = np.zeros((K, lay.size))
            off[:, lay.vd[ax]] = cfg.step_time
            if ax == 1:
                off[:, lay.one] = tl.side * cfg.nominal_step_width
            Gs.append(step_G)
            Ps.append(step_P - off)
            ws += [cfg.w_step if ax == 0 or cfg.w_step_width is None else cfg.w_step_width] * K
            # COP regions, Eqs. (4.24)-(4.28) (box knots) and the double-support bounding box (exact knots).
            Gb, Pb = seq_terms(tl.knot_center)
            d = np.zeros((N, lay.size))
            d[:, lay.one] = delta[ax]
            lo_ex, hi_ex = np.zeros((N, lay.size)), np.zeros((N, lay.size))
            lo_ex[:, lay.lo[ax]], hi_ex[:, lay.hi[ax]] = 1.0, 1.0
            ex = self.exact[:, None]
            rows.append(Gz - np.where(ex, 0.0, Gb))
            lows.append(np.where(ex, lo_ex, Pb) - d - Tz)
            ups.append(np.where(ex, hi_ex, Pb) + d - Tz)
            # Footstep reach: |Δx| ≤ W; gap ≤ side·Δy ≤ W (legs never cross).
            W, gap = cfg.max_stance_width, cfg.min_lateral_gap
            one = np.zeros((K, lay.size))
            one[:, lay.one] = 1.0
            rows.append(step_G)
            if ax == 0:
                lows.append(-step_P - W * one)
                ups.append(-step_P + W * one)
            else:
                s = tl.side[:, None]
                lows.append(-step_P + np.where(s > 0, gap, -W) * one)
                ups.append(-step_P + np.where(s > 0, W, -gap) * one)
            if terminal:  # capture point at the horizon end inside the final region (not in the thesis)
                Gt, Pt = seq_terms(tl.knot_center[-1:])
                cap_G = capture_point(Gc, Gv, omega)[-1:] - (0 if self.exact[-1] else Gt)
                cap_T = capture_point(Tc, Tv, omega)[-1:]
                base_lo = lo_ex[-1:] if self.exact[-1] else Pt
                base_hi = hi_ex[-1:] if self.exact[-1] else Pt
                rows.append(cap_G)
                lows.append(base_lo - d[-1:] - cap_T)
                ups.append(base_hi + d[-1:] - cap_T)
            if ax == 0:
                self._Tz_x, self._Gz_x = Tz, Gz
            else:
                self._Tz_y, self._Gz_y = Tz, Gz
            # Read-out of the plan: COM position, velocity, COP and COM acceleration at knots 1..N.
            acc_G, acc_T = np.zeros((N, self.nz)), np.zeros((N, lay.size))
            for i in np.flatnonzero(pred.accel_X).tolist():
                Gi, Ti = self._state_rows(i, z0, ax)
                acc_G += pred.accel_X[i] * Gi
                acc_T += pred.accel_X[i] * Ti
            acc_T[:, lay.w[ax]] += pred.accel_w * np.eye(N)
            out_G += [Gc, Gv, Gz, acc_G]
            out_T += [Tc, Tv, Tz, acc_T]
        self.G = np.vstack(Gs)
        self.P = np.vstack(Ps)
        self.w = np.array(ws)
        self.H = self.G.T @ (self.w[:, None] * self.G)
        self.H = 0.5 * (self.H + self.H.T)
        self.F = self.G.T @ (self.w[:, None] * self.P)
        self.Q0 = self.P.T @ (self.w[:, None] * self.P)  # J0(θ) = ½ θᵀ Q0 θ (Eq. 4.11)
        self.out_G, self.out_T = np.vstack(out_G), np.vstack(out_T)
        self.A_fixed = np.vstack(rows)
        self.L, self.U = np.vstack(lows), np.vstack(ups)
        self.n_strip = int(self.exact.sum())
        self._strip_idx = np.flatnonzero(self.exact)
        k = self._strip_idx
        self._Gs = (self._Gz_x[k], self._Gz_y[k])  # the exact knots' COP rows, per axis (the strip's A, 4.31)
        self._feet: tuple | None = None
        A = np.vstack([self.A_fixed, np.zeros((self.n_strip, self.nz))])
        self.solver = ParametricQP(self.H, A, backend=cfg.backend)
        # θ-side matrices: f, l, u of the fixed rows and the strip's free COP terms stacked, so that one product
        # gives them all; in full and without the disturbance columns (the common case: no known disturbance;
        # 4x less data to stream per solve).
        nf = self.L.shape[0]
        self._cut = np.cumsum([self.nz, nf, nf, self.n_strip])  # S θ = [f, l, u, T_zx θ, T_zy θ]
        S = np.vstack([self.F, self.L, self.U, self._Tz_x[k], self._Tz_y[k]])
        keep = np.ones(lay.size, bool)
        keep[lay.w[0].start:lay.w[1].stop] = False
        self._keep = keep
        self._full = {"S": S, "out_T": self.out_T, "Q0": self.Q0}
        self._compact = {"S": np.ascontiguousarray(S[:, keep]), "out_T": np.ascontiguousarray(self.out_T[:, keep]),
                         "Q0": np.ascontiguousarray(self.Q0[np.ix_(keep, keep)])}

    def footstep_feet(self, swing: str) -> tuple[str, ...]:
        """Which foot places each of the K footsteps, the first by ``swing`` ("left"/"right"), then alternating."""
        other = "right" if swing == "left" else "left"
        return tuple(swing if i % 2 == 0 else other for i in range(self.tl.K))

    def _mats(self, theta: np.ndarray):
        if theta[self.lay.w[0].start:self.lay.w[1].stop].any():
            return self._full, theta
        return self._compact, theta[self._keep]

    def _state_rows(self, i: int, z0: int, ax: int):
        """State i at knots 1..N as (G on z, T on θ) for the axis whose block starts at z0."""
        Phi, Gam, Psi = self.pred.rows(i)
        N, lay = self.pred.N, self.lay
        G = np.zeros((N, self.nz))
        G[:, z0:z0 + N * self.pred.nu] = Gam
        T = np.zeros((N, lay.size))
        T[:, lay.X[ax]], T[:, lay.w[ax]] = Phi, Psi
        return G, T

    def readout(self, z: np.ndarray, theta: np.ndarray) -> np.ndarray:
        """(2 axes, 4 quantities [c, ċ, z, c̈], N) at knots 1..N."""
        m, th = self._mats(theta)
        return (self.out_G @ z + m["out_T"] @ th).reshape(2, 4, self.pred.N)

    def _step_rel(self, ax: int, v0: int):
        """Rows v_i − seq[i] (footstep minus its stance foot) as (G on z, P on θ)."""
        K, lay = self.tl.K, self.lay
        G = np.zeros((K, self.nz))
        P = np.zeros((K, lay.size))
        for i in range(K):
            G[i, v0 + i] = 1.0
            if i == 0:
                P[i, lay.b[ax]] = -1.0
            else:
                G[i, v0 + i - 1] = -1.0
        return G, P

    def _strip(self, theta: np.ndarray, free_x: np.ndarray, free_y: np.ndarray):
        """Angled double-support rows (Eq. 4.31 with the exact half-width) for the current feet: (A, l, u), the
        rows' A None when they are inactive. ``free_x``, ``free_y``: the exact knots' COP terms T_z θ."""
        lay = self.lay
        a, b = theta[lay.a], theta[lay.b]
        hl, hw = self.cfg.foot_half_length, self.cfg.foot_half_width
        assert hl is not None and hw is not None, "PRMPC resolves the config for the robot (PRMPCConfig.for_robot)"
        strip = double_support_strip(a, b, hl, hw)
        if strip is None:  # axis-aligned feet: the box is exact, the rows are inactive
            return None, np.full(self.n_strip, -np.inf), np.full(self.n_strip, np.inf)
        n, h = strip
        n0, n1 = float(n[0]), float(n[1])
        free = n0 * free_x + n1 * free_y
        c = n0 * float(b[0]) + n1 * float(b[1])
        return n, c - h - free, c + h - free

    def data(self, theta: np.ndarray):
        """(f, l, u) for θ; refreshes the angled rows of A when the feet changed."""
        m, th = self._mats(theta)
        v = m["S"] @ th
        c = self._cut
        f, lo, hi = v[:c[0]], v[c[0]:c[1]], v[c[1]:c[2]]
        if not self.n_strip:
            return f, lo, hi
        n, lo_s, hi_s = self._strip(theta, v[c[2]:c[3]], v[c[3]:])
        lay = self.lay
        feet = (theta[lay.a[0]], theta[lay.a[1]], theta[lay.b[0]], theta[lay.b[1]])
        if feet != self._feet:
            rows = np.zeros((self.n_strip, self.nz)) if n is None else n[0] * self._Gs[0] + n[1] * self._Gs[1]
            self.solver.update_rows(self.A_fixed.shape[0], rows)
            self._feet = feet
        return f, np.concatenate([lo, lo_s]), np.concatenate([hi, hi_s])

    def problem(self, theta: np.ndarray) -> QPProblem:
        f, lo, hi = self.data(theta)
        return QPProblem(self.H, f, self.solver.A, lo, hi)

    def cost(self, z: np.ndarray, theta: np.ndarray, f: np.ndarray | None = None,
             qp_cost: float | None = None) -> float:
        """The full objective (4.17)/(4.37) at z, constant terms included (for comparing strategies); ``qp_cost``:
        the QP's own objective ½zᵀHz + fᵀz at z when the solver reported it (then only the constant is added)."""
        m, th = self._mats(theta)
        if qp_cost is None:
            f = self.F @ theta if f is None else f
            qp_cost = float(0.5 * z @ self.H @ z + f @ z)
        return float(qp_cost + 0.5 * th @ m["Q0"] @ th)
