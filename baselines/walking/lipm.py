"""The walking PR-MPC closed loop on the exact LIPM: the check behind the walker's choice of objective, and the
planner's own push capacity, to read the humanoid's pushed-walking rows against.

The plant is the 2-D LIPM of Eq. (3.5) for ``params`` with the COP moving at the planned rate, integrated exactly
over ``sim_dt``; PR-MPC is re-solved every ``sim_dt`` at v_des = (v, 0) with the walker's timing (steps one
``period`` apart, the weight moved at touchdown), and each step lands at its planned time on the latest planned
footstep, the COP clipped into the new stance foot. With ``quick_step_ratio`` > 0 the walker's quick step is
modelled too (:class:`~hpe_baselines.walking.config.WalkingConfig`: before the end of the first
``double_support_time`` of a step the plan that skips the rest of it is taken when it costs less than that ratio
times the current one). What the LIPM leaves out: the double support as a phase of its own (the weight moves at
touchdown), the swing foot's flight, the body's rotation, the force controller's tracking, and the walker's command
ramp and speed bounds (v_des is the command throughout). A push is an instant change of the COM velocity, Δv =
impulse / mass, the 0.1 s pushes of the evaluation taken as impulses.

    python -m hpe_baselines.walking.lipm              # both objectives at 0.2, 0.4, 0.6 m/s
    python -m hpe_baselines.walking.lipm --capacity   # the largest Δv recovered per direction and gait phase
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

import numpy as np

from hpe_baselines.mpc import PRMPC, PRMPCConfig, lipm_state
from hpe_baselines.walking.config import WalkingConfig
from humanoid_push_envs.core.errors import ConfigError, check_range
from humanoid_push_envs.dynamics import lipm
from humanoid_push_envs.models.simple import simple_params

SWINGS = ("left", "right")


class LipmWalk:
    """PR-MPC walking at ``speed`` (m/s, along +x) on the exact LIPM of ``params``, from the COM between the feet
    at ``speed``; :meth:`tick` advances ``sim_dt``. ``weights``: PR-MPC overrides (``w_com``, ``max_stance_width``,
    ...). ``swing`` is the foot swinging now, ``elapsed`` the time into its step (s, from its last touchdown)."""

    def __init__(self, speed: float, objective: str = "com", period: float = 0.35, lookahead: int = 3,
                 params: str = "thesis72", sim_dt: float = 0.01, weights: dict[str, Any] | None = None,
                 quick_step_ratio: float = 0.0, double_support_time: float = 0.1):
        check_range("quick_step_ratio", quick_step_ratio, 0.0, 1.0)
        p = simple_params(params)
        cfg = PRMPCConfig(objective=objective, n_steps=lookahead, step_time=period, shift_time=0.0,
                          **(weights or {}))
        self.mpcs = {s: PRMPC(cfg.replace(first_swing=s), params=p) for s in SWINGS}
        self.sysd = lipm(p).discretize(sim_dt)
        full = self.mpcs["left"].cfg  # the robot's feet filled in
        self.half = np.array([full.foot_half_length, full.foot_half_width])
        self.feet = {"left": np.array([0.0, p.stance_width / 2]), "right": np.array([0.0, -p.stance_width / 2])}
        self.X = lipm_state([0.0, 0.0], [speed, 0.0], [0.0, 0.0])
        self.speed, self.sim_dt, self.quick, self.ds = speed, sim_dt, quick_step_ratio, double_support_time
        self.swing, self.elapsed, self.t = "left", 0.0, 0.0

    def tick(self) -> bool:
        """One ``sim_dt``: plan, move the COP at the planned rate, land the foot at its time. False when the
        plan did not solve (the state is then left as it was)."""
        mpc, v_des = self.mpcs[self.swing], (self.speed, 0.0)
        plan = mpc.plan(self.X, self.feet["left"], self.feet["right"], self.elapsed, desired_velocity=v_des)
        if not plan.ok:
            return False
        if self.quick > 0 and self.elapsed < self.ds - 1e-9:
            alt = mpc.plan(self.X, self.feet["left"], self.feet["right"], self.ds, desired_velocity=v_des)
            if alt.ok and len(alt.footsteps) == len(plan.footsteps) and alt.cost < self.quick * plan.cost:
                plan, self.elapsed = alt, self.ds
        for ax in (0, 1):
            self.X[ax] = self.sysd.A @ self.X[ax] + (self.sysd.B @ np.atleast_1d(plan.cop_rate[0, ax])).ravel()
        self.elapsed += self.sim_dt
        self.t += self.sim_dt
        if self.elapsed >= plan.touchdown_times[0] - 1e-9:
            foot = self.feet[self.swing] = plan.footsteps[0].copy()
            self.X[:, 2] = np.clip(self.X[:, 2], foot - self.half, foot + self.half)
            self.swing, self.elapsed = SWINGS[1 - SWINGS.index(self.swing)], 0.0
        return True


def walker_kwargs(cfg: WalkingConfig | None = None, params: str = "thesis72") -> dict[str, Any]:
    """:class:`LipmWalk` keyword arguments of the walker ``cfg`` (default :class:`WalkingConfig`'s): its PR-MPC
    weights and reach, step period, quick step and double support."""
    c = cfg or WalkingConfig()
    return {"params": params, "period": c.step_time + c.double_support_time, "quick_step_ratio": c.quick_step_ratio,
            "double_support_time": c.double_support_time,
            "weights": {"w_com": c.w_com, "w_vel": c.w_vel, "w_input": c.w_input, "w_step": c.w_step,
                        "max_stance_width": c.max_stance_width}}


def lipm_walk_speed(speed: float, objective: str = "com", period: float = 0.35, lookahead: int = 3,
                    params: str = "thesis72", duration: float = 8.0, sim_dt: float = 0.01,
                    weights: dict[str, Any] | None = None) -> tuple[float, float]:
    """(mean forward, mean lateral) COM velocity (m/s) of PR-MPC walking at ``speed`` on the LIPM over the second
    half of ``duration`` (s); ``weights``: PR-MPC weight overrides (``w_com``, ...)."""
    check_range("duration", duration, 1.0, 100.0)
    w = LipmWalk(speed, objective, period, lookahead, params, sim_dt, weights)
    vel = []
    for _ in range(round(duration / sim_dt)):
        w.tick()
        vel.append(w.X[:, 1].copy())
    v = np.array(vel[len(vel) // 2:])
    return float(v[:, 0].mean()), float(v[:, 1].mean())


def lipm_pushed_walk(dv: float, direction_deg: float, swing: str, elapsed: float, speed: float = 0.4,
                     settle: float = 2.0, duration: float = 4.0, **kwargs) -> bool:
    """Whether the LIPM walk recovers an instant COM velocity change of ``dv`` (m/s) toward ``direction_deg``
    (0 forward, 90 left) given at ``elapsed`` (s) into a step of foot ``swing``, the first such instant after
    ``settle`` s of walking: for ``duration`` s after it every plan solves, and at its end the COM is within
    0.1 m/s of the command and within 0.3 m laterally of the feet's midpoint (a walk that has not run away).
    ``kwargs``: :class:`LipmWalk`'s."""
    if swing not in SWINGS:
        raise ConfigError(f"swing={swing!r} must be one of {SWINGS}")
    w = LipmWalk(speed, **kwargs)
    period = w.mpcs[swing].cfg.step_time
    if not 0.0 <= elapsed < period:
        raise ConfigError(f"elapsed={elapsed!r} s must lie in [0, {period}) s, the step period")
    while not (w.t >= settle and w.swing == swing and abs(w.elapsed - elapsed) < w.sim_dt / 2):
        if not w.tick() or w.t > settle + 10.0:
            raise ConfigError(f"elapsed={elapsed!r} s is not a tick time of a {swing} step of this walk")
    a = math.radians(direction_deg)
    w.X[:, 1] += dv * np.array([math.cos(a), math.sin(a)])
    for _ in range(round(duration / w.sim_dt)):
        if not w.tick():
            return False
    mid = (w.feet["left"][1] + w.feet["right"][1]) / 2
    return bool(np.hypot(w.X[0, 1] - speed, w.X[1, 1]) < 0.1 and abs(w.X[1, 0] - mid) < 0.3)


def lipm_push_capacity(direction_deg: float, swing: str, elapsed: float, resolution: float = 0.01,
                       dv_max: float = 2.0, **kwargs) -> float:
    """The largest Δv (m/s) :func:`lipm_pushed_walk` recovers, by bisection to ``resolution`` over [0, dv_max]
    (success assumed monotone in Δv); 0 when even the smallest fails."""
    lo, hi = 0.0, dv_max
    if lipm_pushed_walk(hi, direction_deg, swing, elapsed, **kwargs):
        return hi
    while hi - lo > resolution:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if lipm_pushed_walk(mid, direction_deg, swing, elapsed, **kwargs) else (lo, mid)
    return lo


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="python -m hpe_baselines.walking.lipm", description=__doc__.split("\n\n")[0])
    ap.add_argument("--capacity", action="store_true", help="Δv capacity per direction (walking at 0.4 m/s)")
    ap.add_argument("--params", default="primus", help="simple-model parameters for --capacity")
    ap.add_argument("--weights", default="{}", help="PR-MPC overrides for --capacity, a JSON object")
    a = ap.parse_args(argv)
    if not a.capacity:
        print("| objective | 0.2 m/s | 0.4 m/s | 0.6 m/s |")
        print("|---|---|---|---|")
        for objective, weights in (("com", {"w_com": 0.1}), ("capture_point", {})):
            cells = [f"{lipm_walk_speed(v, objective, weights=weights)[0]:.3f}" for v in (0.2, 0.4, 0.6)]
            print(f"| {objective} | " + " | ".join(cells) + " |")
        return
    c = WalkingConfig()
    kw = walker_kwargs(c, a.params)
    kw["weights"].update(json.loads(a.weights))
    dirs = range(0, 360, 45)
    print("| Δv (m/s), " + a.params + " | " + " | ".join(f"{d}°" for d in dirs) + " |")
    print("|---|" + "---|" * len(dirs))
    ds, mid_ss = c.double_support_time / 2, c.double_support_time + c.step_time / 2
    for label, elapsed in (("mid double support", ds), ("mid single support", mid_ss)):
        for swing in SWINGS:
            cells = [f"{lipm_push_capacity(d, swing, round(elapsed, 2), **kw):.2f}" for d in dirs]
            print(f"| {label}, {swing} foot swinging | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
