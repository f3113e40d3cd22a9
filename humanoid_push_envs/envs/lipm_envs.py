"""``HumanoidPush/LIPM-v0``, ``LIPMFlywheel-v0`` and ``LIPMStep-v0``: fast pure-numpy simple-model envs."""

from __future__ import annotations

import math

import numpy as np

from humanoid_push_envs.core.errors import check_range
from humanoid_push_envs.dynamics import cmp_margin, flywheel_limit_clip, lipm, with_external_acceleration
from humanoid_push_envs.envs.lipm_base import SimpleModelPushEnv


class LIPMEnv(SimpleModelPushEnv):
    """LIPM (Eqs. 3.5-3.7) in 2-D under impulsive pushes; both feet down, side by side.

    Action (2,): the COP command per axis (``action_mode``). Observation: ``com_pos`` (x, y) m, ``com_vel``
    m/s, ``cop`` m. The support is the rectangle covering both feet: x ∈ [δ⁻, δ⁺],
    |y| ≤ W/2 + w/2. The episode ends (a fall) when the capture point leaves it: no COP inside the
    support can then bring the LIPM to rest (Eq. 3.15); with a COP rate limit the true region is a bit
    smaller, so this rule is exact in the limit of an unlimited rate and otherwise late, never early.
    """

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        p = self.params
        self._lim = ((p.foot_back, p.foot_front), (-(p.stance_width + p.foot_width) / 2,
                                                   (p.stance_width + p.foot_width) / 2))
        d = with_external_acceleration(lipm(p)).discretize(self.control_dt)
        # Exact ZOH entries as plain floats: x⁺ = a00 x + a01 ẋ + a02 x_c + b00 u + b01 a_ext, likewise ẋ⁺;
        # the COP row is exactly x_c⁺ = x_c + u dt.
        (self._a00, self._a01, self._a02), (self._a10, self._a11, self._a12) = d.A[0].tolist(), d.A[1].tolist()
        (self._b00, self._b01), (self._b10, self._b11) = d.B[0].tolist(), d.B[1].tolist()
        self._ab = (self._a00, self._a01, self._a02, self._a10, self._a11, self._a12, self._b00, self._b01,
                    self._b10, self._b11)  # one tuple: unpacked once per step
        self._s = [0.0] * 6  # x, ẋ, x_c, y, ẏ, y_c

    def _obs_groups(self):
        return [("com_pos", 2), ("com_vel", 2), ("cop", 2)]

    def _action_size(self) -> int:
        return 2

    def _reset_state(self, rng, options) -> None:
        s = self.reset_noise_scale
        x, y = (rng.uniform(-s, s, 2) if s > 0 else (0.0, 0.0))
        vx, vy = (s * rng.standard_normal(2) if s > 0 else (0.0, 0.0))
        self._s = [float(x), float(vx), 0.0, float(y), float(vy), 0.0]
        if "state" in options:  # (x, y, ẋ, ẏ) after an impulse, for evaluations
            x, y, vx, vy = (float(v) for v in options["state"])
            self._s = [x, vx, 0.0, y, vy, 0.0]

    def _advance(self, a, accel) -> None:
        x, v, c, y, w, e = self._s
        ux, uy = self._cop_rates(a, c, e)
        ax, ay = accel
        a00, a01, a02, a10, a11, a12, b00, b01, b10, b11 = self._ab
        dt = self.control_dt
        (xlo, xhi), (ylo, yhi) = self._lim
        # u already keeps the COP inside the box; the clip (min(hi, max(lo, ·)) as conditionals) absorbs rounding
        c1, e1 = c + ux * dt, e + uy * dt
        self._s = [a00 * x + a01 * v + a02 * c + b00 * ux + b01 * ax, a10 * x + a11 * v + a12 * c + b10 * ux + b11 * ax,
                   xlo if not c1 > xlo else (c1 if c1 < xhi else xhi),
                   a00 * y + a01 * w + a02 * e + b00 * uy + b01 * ay, a10 * y + a11 * w + a12 * e + b10 * uy + b11 * ay,
                   ylo if not e1 > ylo else (e1 if e1 < yhi else yhi)]

    def _observation(self):
        s = self._s
        return [s[0], s[3], s[1], s[4], s[2], s[5]]

    def _com(self):
        s = self._s
        return s[0], s[3], s[1], s[4]

    def _cop(self):
        return self._s[2], self._s[5]

    def _support_centre(self):
        return 0.0, 0.0

    def _fall_reason(self, xi):
        (xlo, xhi), (ylo, yhi) = self._lim
        if not (xlo < xi[0] < xhi and ylo < xi[1] < yhi):
            return "capture_point_outside_support"
        return None


class LIPMFlywheelEnv(LIPMEnv):
    """LIPM + flywheel (Eqs. 3.10-3.12) per axis: the upper body as a torque-driven flywheel with |θ| ≤ θ_max
    (an inelastic stop at the limit).

    Action (4,): COP command (x, y), then flywheel torque per axis a·τ_max (the torque acting on that axis's
    COM dynamics). Observation adds ``theta`` (rad) and ``theta_rate`` (rad/s). A fall when the capture point
    leaves the support widened by the CMP margin (Eq. 3.26, corrected; see
    :mod:`humanoid_push_envs.dynamics.margins`), the most the flywheel can add from rest: late, never early.

    Integration: with τ held over a step, Eq. (3.10) is the LIPM with an extra constant acceleration
    −τ/(m z0), so LIPM-v0's exact step is reused; the flywheel integrates exactly (θ̈ = τ/I constant).
    """

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._fw = [0.0] * 4  # θ_x, θ_y, θ̇_x, θ̇_y
        self._margin = cmp_margin(self.params)
        p = self.params  # τ_max (N·m), I (kg·m²) and 1/(m z0) (1/(kg·m)), read every step
        self._fw_consts = (p.tau_max, p.flywheel_inertia, 1.0 / (p.mass * p.com_height))

    def _obs_groups(self):
        return [("com_pos", 2), ("com_vel", 2), ("cop", 2), ("theta", 2), ("theta_rate", 2)]

    def _action_size(self) -> int:
        return 4

    def _reset_state(self, rng, options) -> None:
        super()._reset_state(rng, options)
        self._fw = [0.0] * 4

    def _advance(self, a, accel) -> None:
        p, dt, fw = self.params, self.control_dt, self._fw
        tau_max, inertia, k = self._fw_consts
        tx, ty = a[2] * tau_max, a[3] * tau_max
        super()._advance(a, (accel[0] - k * tx, accel[1] - k * ty))
        ax, ay = tx / inertia, ty / inertia
        thx, thdx = fw[0] + fw[2] * dt + 0.5 * ax * dt * dt, fw[2] + ax * dt
        thy, thdy = fw[1] + fw[3] * dt + 0.5 * ay * dt * dt, fw[3] + ay * dt
        limit = p.theta_max
        if not -limit < thx < limit:  # the stop acts only at the limit (the clip leaves anything inside alone)
            thx, thdx = flywheel_limit_clip(p, thx, thdx)
        if not -limit < thy < limit:
            thy, thdy = flywheel_limit_clip(p, thy, thdy)
        self._fw = [thx, thy, thdx, thdy]

    def _observation(self):
        return super()._observation() + self._fw

    def _fall_reason(self, xi):
        (xlo, xhi), (ylo, yhi) = self._lim
        m = self._margin
        if not (xlo - m < xi[0] < xhi + m and ylo - m < xi[1] < yhi + m):
            return "capture_point_beyond_cmp_reach"
        return None


def _hull(points: np.ndarray) -> np.ndarray:
    """Convex hull (counter-clockwise vertices) of a few 2-D points (Andrew's monotone chain)."""
    pts = sorted(set(map(tuple, np.round(points, 12))))
    if len(pts) <= 2:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple] = []
    upper: list[tuple] = []
    for pt in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], pt) <= 0:
            lower.pop()
        lower.append(pt)
    for pt in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], pt) <= 0:
            upper.pop()
        upper.append(pt)
    return np.array(lower[:-1] + upper[:-1])


def _edges(poly: list) -> list[tuple[float, float, float, float, float]]:
    """A convex CCW polygon's edges as (v_x, v_y, e_x, e_y, |e|²): vertex v, edge vector e to the next vertex."""
    out = []
    for (vx, vy), (wx, wy) in zip(poly, poly[1:] + poly[:1]):
        ex, ey = wx - vx, wy - vy
        out.append((vx, vy, ex, ey, ex * ex + ey * ey))
    return out


def _project(px: float, py: float, edges: list) -> tuple[float, float, float]:
    """Closest point of a convex CCW polygon (its :func:`_edges`) to (px, py), and the distance (0 inside).

    Plain floats, and conditional expressions for min/max: on a few vertices several times faster than numpy, and
    it runs every step while the capture point is outside the support."""
    for vx, vy, ex, ey, _ in edges:
        if ex * (py - vy) - ey * (px - vx) < 0:
            break
    else:
        return px, py, 0.0
    best = (0.0, 0.0, math.inf)
    for vx, vy, ex, ey, ee in edges:
        t = ((px - vx) * ex + (py - vy) * ey) / ee
        t = (t if t < 1.0 else 1.0) if t > 0.0 else 0.0  # = min(1, max(0, t))
        cx, cy = vx + t * ex, vy + t * ey
        dx, dy = cx - px, cy - py
        d = math.sqrt(dx * dx + dy * dy)
        if d < best[2]:  # the first of equal distances, as argmin
            best = (cx, cy, d)
    return best


class LIPMStepEnv(LIPMEnv):
    """LIPM with stepping: finite feet that the policy places (thesis 3.4, the model PR-MPC plans with).

    Action (6,) in [-1, 1]: COP command (x, y) over the bounding box of the support; step length
    dx = a·``max_step_length`` from the stance foot; lateral gap from the stance foot ``min_width`` …
    ``max_width`` on the swing foot's side (legs never cross); step duration ``min_step_time`` …
    ``max_step_time``; trigger > 0.5 lifts the left foot, < −0.5 the right one (only in double support). The
    target is fixed at lift-off; the foot lands after the duration. The COP stays in the support polygon: the
    hull of both feet in double support, the stance foot alone while swinging (the COM integration is
    LIPM-v0's, with the COP then projected onto the polygon). Observation adds ``feet`` (left x, y, right x,
    y), ``phase`` (+1 left swinging, −1 right, 0 double support) and ``time_to_touchdown`` (s).

    A fall when the capture point is farther than ``max_step_length`` from the current support: not even an
    instantaneous maximal step could cover it (late, never early).
    """

    def __init__(self, max_step_length: float = 0.5, min_width: float = 0.1, max_width: float = 0.5,
                 min_step_time: float = 0.2, max_step_time: float = 0.8, **kwargs):
        self.max_step_length = check_range("max_step_length", max_step_length, 0.05, 2.0)
        self.min_width = check_range("min_width", min_width, 0.0, 2.0)
        self.max_width = check_range("max_width", max_width, self.min_width, 2.0)
        self.min_step_time = check_range("min_step_time", min_step_time, 0.01, 5.0)
        self.max_step_time = check_range("max_step_time", max_step_time, self.min_step_time, 5.0)
        super().__init__(**kwargs)
        p = self.params
        self._corners = np.array([[p.foot_front, p.foot_width / 2], [p.foot_front, -p.foot_width / 2],
                                  [p.foot_back, p.foot_width / 2], [p.foot_back, -p.foot_width / 2]])

    def _obs_groups(self):
        return [("com_pos", 2), ("com_vel", 2), ("cop", 2), ("feet", 4), ("phase", 1), ("time_to_touchdown", 1)]

    def _action_size(self) -> int:
        return 6

    def _reset_state(self, rng, options) -> None:
        super()._reset_state(rng, options)
        p = self.params
        self.feet = np.array([[0.0, p.stance_width / 2], [0.0, -p.stance_width / 2]])
        self._swing = -1  # index of the swinging foot, -1 in double support
        self._touchdown = 0.0
        self._target = np.zeros(2)
        self._update_support()

    def _update_support(self) -> None:
        down = [0, 1] if self._swing < 0 else [1 - self._swing]
        self._poly = _hull(np.vstack([self.feet[i] + self._corners for i in down]))
        self._vertices = [tuple(v) for v in self._poly.tolist()]
        self._edges = _edges(self._vertices)
        lo, hi = self._poly.min(axis=0), self._poly.max(axis=0)
        self._lim = ((float(lo[0]), float(hi[0])), (float(lo[1]), float(hi[1])))
        self._centre = tuple(self.feet[down].mean(axis=0).tolist())
        self._feet_xy = self.feet.ravel().tolist()  # (left x, y, right x, y) as floats, for the observation
        # The polygon is its bounding box (one foot, or both side by side): the box-limited COP is inside it.
        self._box = len(self._vertices) == 4 and all(x in self._lim[0] and y in self._lim[1] for x, y in self._vertices)
        # Half-planes n·p <= b of the CCW polygon, for a fast inside test in plain floats.
        v, w = self._poly, np.roll(self._poly, -1, axis=0)
        e = w - v
        normals = np.stack([e[:, 1], -e[:, 0]], axis=1)
        self._halfplanes = list(zip(normals.tolist(), np.einsum("ij,ij->i", normals, v).tolist()))

    def _inside(self, x: float, y: float) -> bool:
        for (nx, ny), b in self._halfplanes:  # a plain loop: faster than all() over a generator
            if nx * x + ny * y > b + 1e-12:
                return False
        return True

    def _advance(self, a, accel) -> None:
        if self._swing < 0 and abs(a[5]) > 0.5:
            self._swing = 0 if a[5] > 0 else 1
            stance = self.feet[1 - self._swing]
            side = 1.0 if self._swing == 0 else -1.0
            gap = self.min_width + (a[3] + 1) * 0.5 * (self.max_width - self.min_width)
            self._target = stance + np.array([a[2] * self.max_step_length, side * gap])
            self._touchdown = self._time + self.min_step_time + (a[4] + 1) * 0.5 * (self.max_step_time -
                                                                                    self.min_step_time)
            self._update_support()
            self._clamp_cop(False)  # the support shrank to the stance foot
        super()._advance(a, accel)
        if self._swing >= 0 and self._time + self.control_dt >= self._touchdown - 1e-12:
            self.feet[self._swing] = self._target
            self._swing = -1
            self._update_support()
        self._clamp_cop(True)

    def _clamp_cop(self, box_limited: bool) -> None:
        """Project the COP onto the support polygon; ``box_limited``: the COP is known to lie in the polygon's
        bounding box (after a step of the COP dynamics), which is all there is to check when the polygon is a box."""
        s = self._s
        if not (box_limited and self._box) and not self._inside(s[2], s[5]):
            s[2], s[5], _ = _project(s[2], s[5], self._edges)

    def _observation(self):
        s, swing = self._s, self._swing
        if swing < 0:
            phase = ttd = 0.0
        else:
            phase, ttd = (1.0 if swing == 0 else -1.0), max(0.0, self._touchdown - self._time)
        return [s[0], s[3], s[1], s[4], s[2], s[5], *self._feet_xy, phase, ttd]

    def _support_centre(self):
        return self._centre

    def _fall_reason(self, xi):
        (x, y), (cx, cy), reach = xi, self._centre, self.max_step_length
        if (x - cx) ** 2 + (y - cy) ** 2 <= reach * reach:  # within reach of a point of the support: no fall
            return None  # (the support centre lies strictly inside the polygon, so the rule below agrees)
        if self._inside(x, y):
            return None
        _, _, d = _project(x, y, self._edges)
        if d > self.max_step_length:
            return "capture_point_beyond_step_reach"
        return None

    def _info(self, force, terms, com=None, xi=None) -> dict:
        info = super()._info(force, terms, com, xi)
        info["feet"] = self.feet.copy()
        info["swing_foot"] = ("left", "right")[self._swing] if self._swing >= 0 else None
        return info
