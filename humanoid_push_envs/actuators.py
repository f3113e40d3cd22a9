"""Action modes: how a policy's action becomes joint torques, evaluated at every physics step.

Built in:

* ``"torque"``: action in [-1, 1]^n, torque τ = a ⊙ τ_max (N·m), held over the control step.
* ``"pd"``: action in [-1, 1]^n, joint target q_des = q_home + a ⊙ pd_action_scale (rad, clipped to the joint
  range); τ = clip(Kp (q_des - q) - Kd q̇, ±τ_max), recomputed at every physics step (a joint servo faster than
  the policy).
* ``"hydraulic"``: action = the offboard valve command of each joint's hydraulic actuator
  (:mod:`humanoid_push_envs.hydraulics`); drive it with torques through :mod:`humanoid_push_envs.adapter`.

Extension point: :func:`register_action_mode` adds a mode: a factory ``(desc, **actuator_options)`` returning
an object with the :class:`ActuatorModel` interface.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Protocol

import mujoco
import numpy as np

from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.models.builder import HumanoidDescription


class ActuatorModel(Protocol):
    """Interface of an action mode. Torques are written to ``data.ctrl`` (N·m, actuated joint order).

    ``per_substep``: ``apply`` is called before every physics step when True, else once per control step
    (the torque is then held over the control period).
    """

    per_substep: bool

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        """Clear internal state at an episode start."""

    def set_action(self, action: np.ndarray) -> None:
        """Take a validated, already clipped action in [-1, 1]^n, once per control step."""

    def apply(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Write joint torques into ``data.ctrl`` before one physics step (state in ``data`` is current)."""

    def info(self) -> dict:
        """Mode-specific diagnostics for ``info["actuator"]``."""


class TorqueActuator:
    """``"torque"`` mode: τ = a ⊙ τ_max, held over the control step."""

    per_substep = False

    def __init__(self, desc: HumanoidDescription, **options):
        if options:
            raise ConfigError(f"action_mode='torque' takes no actuator options, got {sorted(options)}")
        self._limits = desc.torque_limits.copy()
        self._tau = np.zeros_like(self._limits)

    def reset(self, model, data, rng) -> None:
        self._tau[:] = 0.0

    def set_action(self, action: np.ndarray) -> None:
        np.multiply(action, self._limits, out=self._tau)

    def apply(self, model, data) -> None:
        data.ctrl[:] = self._tau

    def info(self) -> dict:
        return {}


class PDActuator:
    """``"pd"`` mode: joint targets around the home pose, servoed at every physics step."""

    per_substep = True

    def __init__(self, desc: HumanoidDescription, kp=None, kd=None, pd_action_scale: float | np.ndarray = 0.5):
        n = len(desc.joint_names)
        self._limits = desc.torque_limits.copy()
        self._neg_limits = -self._limits
        self.kp = self._vector("kp", kp, self._limits / 0.15, n)
        self.kd = self._vector("kd", kd, self.kp / 25.0, n)
        self.scale = self._vector("pd_action_scale", pd_action_scale, None, n)
        self._home = desc.home_qpos[7:].copy()
        self._lo, self._hi = desc.joint_ranges[:, 0].copy(), desc.joint_ranges[:, 1].copy()
        self.q_des = self._home.copy()

    @staticmethod
    def _vector(name: str, value, default, n: int) -> np.ndarray:
        if value is None:
            return np.asarray(default, dtype=float).copy()
        v = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy() if np.ndim(value) == 0 else \
            np.asarray(value, dtype=float)
        if v.shape != (n,) or not np.all(np.isfinite(v)) or np.any(v < 0):
            raise ConfigError(f"{name} must be a non-negative finite scalar or length-{n} array, got {value!r}")
        return v

    def reset(self, model, data, rng) -> None:
        self.q_des[:] = self._home

    def set_action(self, action: np.ndarray) -> None:
        # minimum/maximum rather than np.clip: several times faster on 21 numbers.
        np.minimum(np.maximum(self._home + action * self.scale, self._lo), self._hi, out=self.q_des)

    def apply(self, model, data) -> None:
        tau = self.kp * (self.q_des - data.qpos[7:]) - self.kd * data.qvel[6:]
        data.ctrl[:] = np.minimum(np.maximum(tau, self._neg_limits), self._limits)

    def info(self) -> dict:
        return {"q_des": self.q_des.copy()}


def _hydraulic(desc: HumanoidDescription, **options) -> ActuatorModel:
    """``"hydraulic"``, imported on first use (its module builds on this one)."""
    from humanoid_push_envs.hydraulics import HydraulicActuator

    return HydraulicActuator(desc, **options)


ActuatorFactory = Callable[..., ActuatorModel]
_REGISTRY: dict[str, ActuatorFactory] = {"torque": TorqueActuator, "pd": PDActuator, "hydraulic": _hydraulic}


def register_action_mode(name: str, factory: ActuatorFactory, *, overwrite: bool = False) -> None:
    """Register ``factory(desc, **actuator_options) -> ActuatorModel`` under ``name``."""
    if name in _REGISTRY and not overwrite:
        raise ConfigError(f"action_mode {name!r} is already registered")
    _REGISTRY[name] = factory


def action_modes() -> tuple[str, ...]:
    return tuple(_REGISTRY)


def make_actuator(name: str, desc: HumanoidDescription, options: dict | None) -> ActuatorModel:
    if name not in _REGISTRY:
        raise ConfigError(f"action_mode={name!r} is not available; choose one of {list(_REGISTRY)}")
    factory = _REGISTRY[name]
    options = dict(options or {})
    try:  # check the keywords against the factory's signature; a TypeError raised inside it stays a bug
        inspect.signature(factory).bind(desc, **options)
    except TypeError as e:
        allowed = list(inspect.signature(factory).parameters)[1:]
        raise ConfigError(f"actuator_options for action_mode={name!r} are invalid ({e}); allowed keys "
                          f"{allowed}") from None
    return factory(desc, **options)
