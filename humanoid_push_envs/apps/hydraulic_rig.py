"""A one-joint test rig for the hydraulic actuator and the adapter: torque tracking figures (thesis 7.4-7.5).

The joint is a free inertia J (kg·m²) with viscous friction, driven by :class:`ValveModel` (5 kHz valve steps
inside 1.25 ms physics steps) and commanded by :class:`HydraulicAdapter` at 400 Hz — the env's timing.

    python -m humanoid_push_envs.apps.hydraulic_rig      # per joint: step response and 10 Hz lag, with/without K_v Ψ(θ̇)
"""

from __future__ import annotations

import argparse
import math
import sys
from types import SimpleNamespace

import numpy as np

from humanoid_push_envs.adapter import HydraulicAdapter
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.hydraulics import HydraulicParams


def _desc(tau_max: float):
    return SimpleNamespace(torque_limits=np.array([tau_max]), joint_ranges=np.array([[-2.0, 2.0]]),
                           home_qpos=np.zeros(8), joint_names=("rig",))


def simulate(tau_des_fn, duration: float, tau_max: float = 200.0, inertia: float = 0.5, friction: float = 1.0,
             velocity_compensation: bool = True, integrator_gain: float = 5.0, params: HydraulicParams | None = None,
             control_dt: float = 0.0025, physics_dt: float = 0.00125) -> dict:
    """Run the rig; ``tau_des_fn(t)`` gives the desired torque (N·m). Returns time series (SI units)."""
    params = params or HydraulicParams(kp=0.0, kd=0.0)
    desc = _desc(tau_max)
    from humanoid_push_envs.hydraulics import ValveModel

    robot = ValveModel(desc.torque_limits, desc.joint_ranges, np.zeros(1), params)
    adapter = HydraulicAdapter(desc, params, integrator_gain=integrator_gain,
                               velocity_compensation=velocity_compensation, dt=control_dt)
    n_sub = int(round(control_dt / physics_dt))
    theta, theta_dot, tau = np.zeros(1), np.zeros(1), np.zeros(1)
    out: dict[str, list] = {"t": [], "tau": [], "tau_des": [], "theta_dot": []}
    for k in range(int(round(duration / control_dt))):
        t = k * control_dt
        td = np.array([tau_des_fn(t)])
        cmd = adapter.command(td, theta, theta_dot, tau)
        for _ in range(n_sub):
            tau = robot.integrate(cmd.valve, theta, theta_dot, physics_dt)
            acc = (tau - friction * theta_dot) / inertia
            theta = theta + theta_dot * physics_dt
            theta_dot = theta_dot + acc * physics_dt
        out["t"].append(t + control_dt)
        out["tau"].append(float(tau[0]))
        out["tau_des"].append(float(td[0]))
        out["theta_dot"].append(float(theta_dot[0]))
    return {k: np.array(v) for k, v in out.items()}


def rise_time(amplitude: float = 50.0, **kw) -> float:
    """Time (s) for the torque to reach 90 % of a step of ``amplitude`` N·m applied at t = 0."""
    r = simulate(lambda t: amplitude, 0.5, **kw)
    above = np.flatnonzero(r["tau"] >= 0.9 * amplitude)
    return float(r["t"][above[0]]) if above.size else math.inf


def phase_lag(freq: float = 10.0, amplitude: float = 30.0, **kw) -> tuple[float, float]:
    """Phase lag (deg) and gain of the torque against a sinusoidal desired torque, fitted over whole periods."""
    w = 2 * math.pi * freq
    r = simulate(lambda t: amplitude * math.sin(w * t), 1.0 + 5.0 / freq, **kw)
    keep = r["t"] >= 1.0
    t, y = r["t"][keep], r["tau"][keep]
    basis = np.stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)], axis=1)
    (a, b, _), *_ = np.linalg.lstsq(basis, y, rcond=None)
    return float(-math.degrees(math.atan2(b, a))), float(math.hypot(a, b) / amplitude)


def bias_error(bias: float = 0.05, duration: float = 1.0, integrator_gain: float = 5.0) -> float:
    """Relative steady torque error at ``duration`` with a valve bias, the joint held against a wall (θ̇ = 0)."""
    params = HydraulicParams(kp=0.0, kd=0.0, valve_bias=bias)
    r = simulate(lambda t: 50.0, duration, params=params, integrator_gain=integrator_gain, inertia=1e9)
    return float(abs(r["tau"][-1] - 50.0) / 50.0)


def joint_rigs(model: str = "thesis72") -> list[tuple[str, float, float]]:
    """(joint, τ_max, inertia) per joint of one side and the torso: the inertia is the joint's diagonal entry of
    the mass matrix at the home pose (the rest of the body locked)."""
    import pinocchio as pin

    from hpe_baselines.robot_model import RobotModel, mujoco_to_pin_q
    from humanoid_push_envs.models import describe, resolve_params

    desc = describe(resolve_params(model))
    robot = RobotModel(desc)
    M = pin.crba(robot.model, robot.data, mujoco_to_pin_q(desc.home_qpos))
    return [(n, float(desc.torque_limits[i]), float(M[6 + i, 6 + i])) for i, n in enumerate(desc.joint_names)
            if not n.startswith("r_")]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="hpe-hydraulic-rig", description=__doc__.splitlines()[0])
    ap.add_argument("--model", default="thesis72", help="robot preset (primus, thesis72)")
    args = ap.parse_args(argv)
    try:
        rigs = joint_rigs(args.model)
    except ConfigError as e:
        print(f"hpe-hydraulic-rig: error: {e}", file=sys.stderr)
        return 2
    print("| joint | τ_max (N·m) | inertia (kg·m²) | 90 % rise of a 0.25 τ_max step, K_v on / off (ms) | "
          "10 Hz lag on / off (deg) | 10 Hz gain on / off |")
    print("|---|---|---|---|---|---|")
    for name, tau_max, inertia in rigs:
        kw = dict(tau_max=tau_max, inertia=inertia)
        rise = [1e3 * rise_time(0.25 * tau_max, velocity_compensation=c, **kw) for c in (True, False)]
        lag = [phase_lag(10.0, 0.15 * tau_max, velocity_compensation=c, **kw) for c in (True, False)]
        print(f"| {name} | {tau_max:g} | {inertia:.3f} | {rise[0]:.1f} / {rise[1]:.1f} | {lag[0][0]:.1f} / "
              f"{lag[1][0]:.1f} | {lag[0][1]:.2f} / {lag[1][1]:.2f} |")
    print(f"valve bias 0.05: steady error after 1 s {100 * bias_error():.2f} % with the integrator, "
          f"{100 * bias_error(integrator_gain=0.0):.2f} % without")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
