"""Hydraulic joint actuators (thesis 7.4-7.5): valve command -> piston load -> joint torque.

Per joint i, a linear piston on a configuration-dependent moment arm r(θ) = r0 (1 + κ cos(θ − θ_mid)):

* Ψ(θ̇) = r(θ) θ̇ is the piston speed, Φ(τ) = τ / r(θ) the load for a torque, τ = r(θ) u the torque of a load;
* the valve command v (normalized, saturating at ±1) with a valve bias b drives the load:
  u̇ = G · sat(v + b) − K_h · Ψ(θ̇), G the valve gain (N/s at full opening), K_h the hydraulic stiffness of
  the chambers (N/m; the coupling with piston speed);
* the robot's local loop (Eq. 7.18), evaluated at every valve step:
  v = v_ff + K_p (θ_des − θ) − K_d θ̇ − K_u u, with v_ff the offboard command (held between 400 Hz updates).

Simulation: the load ODE is integrated inside every MuJoCo step with ``ceil(physics_dt / 0.0002)`` explicit
Euler valve steps (≥ 5 kHz; 7 steps of 0.18 ms at the default 1.25 ms physics step), holding θ and θ̇ of
that physics step; the resulting torque r(θ) u is applied through the torque motors. Loads are limited to
±τ_max / r0 (the supply pressure).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from humanoid_push_envs.core.errors import ConfigError, check_range

VALVE_RATE = 5000.0  # Hz, the robot's local loop


@dataclass(frozen=True)
class HydraulicParams:
    """Actuator constants, scaled per joint by its torque limit τ_max. Every field is a scalar (all joints)
    or a sequence with one value per joint (actuated order).

    Attributes:
        moment_arm: r0 (m).
        arm_variation: κ, relative variation of the moment arm over the joint range.
        load_rate: G / u_max (1/s): a fully open valve drives the load through its range in 1/load_rate s.
        stiffness: K_h r0² / τ_max (1/rad): hydraulic joint stiffness relative to τ_max.
        bandwidth: the local load loop's pole G K_u / 2π (Hz), which sets K_u.
        kp, kd: local position and velocity gains of Eq. (7.18), valve units per rad and per rad/s.
        valve_bias: b, per joint (sequence) or for all (scalar), valve units.
    """

    moment_arm: float | tuple = 0.05
    arm_variation: float | tuple = 0.2
    load_rate: float | tuple = 100.0
    stiffness: float | tuple = 20.0
    bandwidth: float | tuple = 40.0
    kp: float | tuple = 0.02
    kd: float | tuple = 0.002
    valve_bias: float | tuple = 0.0

    RANGES = {"moment_arm": (0.0, 1.0, True), "arm_variation": (0.0, 0.9, False), "load_rate": (0.0, 1e5, True),
              "stiffness": (0.0, 1e4, False), "bandwidth": (0.1, 1000.0, False), "kp": (0.0, 10.0, False),
              "kd": (0.0, 10.0, False), "valve_bias": (-0.5, 0.5, False)}

    def __post_init__(self) -> None:
        for name, (lo, hi, lo_open) in self.RANGES.items():
            value = getattr(self, name)
            for v in np.atleast_1d(np.asarray(value, dtype=float)):
                check_range(f"hydraulic.{name}", v, lo, hi, lo_open=lo_open)
            if np.ndim(value):
                object.__setattr__(self, name, tuple(float(v) for v in value))

    def per_joint(self, name: str, n: int) -> np.ndarray:
        """Field ``name`` as an (n,) array (a scalar broadcast; a sequence must have n values)."""
        v = np.asarray(getattr(self, name), dtype=float)
        if v.ndim == 0:
            return np.full(n, float(v))
        if v.shape != (n,):
            raise ConfigError(f"hydraulic.{name} has {v.size} values; expected 1 or {n} (one per joint)")
        return v.copy()


class ValveModel:
    """The per-joint valve/load dynamics and local loop, vectorized over joints (pure numpy)."""

    def __init__(self, torque_limits: np.ndarray, joint_ranges: np.ndarray, home: np.ndarray,
                 params: HydraulicParams = HydraulicParams()):
        n = torque_limits.shape[0]
        p = params
        self.p = p
        self.r0 = p.per_joint("moment_arm", n)
        self.kappa = p.per_joint("arm_variation", n)
        self.mid = joint_ranges.mean(axis=1)
        self.u_max = torque_limits / self.r0  # N
        self.G = p.per_joint("load_rate", n) * self.u_max  # N/s per valve unit
        self.K_h = p.per_joint("stiffness", n) * torque_limits / self.r0 ** 2  # N/m
        self.K_u = 2 * math.pi * p.per_joint("bandwidth", n) / self.G  # valve units per N
        self.K_v = self.K_h / self.G  # valve units per m/s: cancels the piston-speed coupling (Eq. 7.15)
        self.kp, self.kd = p.per_joint("kp", n), p.per_joint("kd", n)
        self.bias = p.per_joint("valve_bias", n)
        self.theta_des = home.copy()
        self.u = np.zeros(n)

    def arm(self, theta: np.ndarray) -> np.ndarray:
        """Moment arm r(θ) (m)."""
        return self.r0 * (1.0 + self.kappa * np.cos(theta - self.mid))

    def integrate(self, v_ff: np.ndarray, theta: np.ndarray, theta_dot: np.ndarray, dt: float) -> np.ndarray:
        """Advance the loads over ``dt`` at ≥ 5 kHz with θ, θ̇ held; returns the joint torques r(θ) u (N·m)."""
        n_sub = max(1, math.ceil(dt * VALVE_RATE - 1e-9))
        h = dt / n_sub
        r = self.arm(theta)
        psi = r * theta_dot
        local = self.kp * (self.theta_des - theta) - self.kd * theta_dot
        u = self.u
        for _ in range(n_sub):
            v = np.minimum(np.maximum(v_ff + local - self.K_u * u + self.bias, -1.0), 1.0)
            u = u + h * (self.G * v - self.K_h * psi)
            u = np.minimum(np.maximum(u, -self.u_max), self.u_max)
        self.u = u
        return r * u


class HydraulicActuator:
    """``action_mode="hydraulic"``: the action is the offboard feedforward valve command v_ff ∈ [-1, 1]^n (valve
    units), held over the control step; the valve loop and load dynamics run inside every physics step.

    Options (``actuator_options``): ``params`` (:class:`HydraulicParams` or dict of its fields);
    ``valve_loop``: ``"auto"`` (default: the numba-compiled loop of :mod:`humanoid_push_envs.valve_loop` when
    numba is installed, else numpy), ``"numpy"`` (the reference loop, :meth:`ValveModel.integrate`) or
    ``"numba"`` (an error without numba). Both give the same torques (to 1e-12, tested).
    ``info()`` reports the loads (N) and the valve model's gains.
    """

    per_substep = True
    TRANSIENT = ("_bound",)  # attributes the env does not pickle

    def __init__(self, desc, params=None, valve_loop: str = "auto"):
        from humanoid_push_envs.core.errors import config_from_value
        from humanoid_push_envs.valve_loop import choose, pack

        self.params = config_from_value(HydraulicParams, params, "actuator_options.params")
        self.desc = desc
        self.valve = ValveModel(desc.torque_limits, desc.joint_ranges, desc.home_qpos[7:], self.params)
        self._v_ff = np.zeros(len(desc.joint_names))
        self._limits = desc.torque_limits
        self._kernel = choose(valve_loop)
        self.valve_loop = "numpy" if self._kernel is None else "numba"
        self._packed = pack(self.valve, self._limits)
        self._bound: tuple = (None,)  # (MjData, its qpos, qvel, ctrl views, valve step h, valve steps)

    def reset(self, model, data, rng) -> None:
        self.valve.u[:] = 0.0
        self._v_ff[:] = 0.0

    def set_action(self, action: np.ndarray) -> None:
        self._v_ff[:] = action

    def apply(self, model, data) -> None:
        if self._kernel is None:
            tau = self.valve.integrate(self._v_ff, data.qpos[7:], data.qvel[6:], model.opt.timestep)
            data.ctrl[:] = np.minimum(np.maximum(tau, -self._limits), self._limits)
            return
        if data is not self._bound[0]:  # the views and valve steps of this MjData, taken once (the env's
            dt = model.opt.timestep     # timestep is fixed when it builds the model)
            n_sub = max(1, math.ceil(dt * VALVE_RATE - 1e-9))  # as ValveModel.integrate
            self._bound = (data, data.qpos, data.qvel, data.ctrl, dt / n_sub, n_sub)
        _, qpos, qvel, ctrl, h, n_sub = self._bound
        self._kernel(self._packed, self.valve.u, self._v_ff, self.valve.theta_des, qpos, qvel, ctrl, h, n_sub)

    def info(self) -> dict:
        return {"load": self.valve.u.copy(), "v_ff": self._v_ff.copy()}
