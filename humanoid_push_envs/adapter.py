"""The action adapter: desired joint torques -> hydraulic valve commands (thesis Eqs. 7.15-7.17, 7.19).

For every joint, from the measured angle θ, speed θ̇ and load u (the joint load sensor, u = τ_meas / r(θ)):

* desired torque with low-gain PD (7.17): τ_des = τ_ff + K_p,τ (θ_des − θ) + K_d,τ (θ̇_des − θ̇) (optional);
* desired load with the slow bias integrator (7.16): u_des = Φ(τ_des + K_τ ∫ (τ_des − Φ⁻¹(u)) dt);
* feedforward valve command (7.15, 7.19): v_ff = K_u u_des + K_v Ψ(θ̇) − K_p (θ_des − θ) + K_d θ̇, which cancels
  the robot's local PD of (7.18) and, through K_v Ψ(θ̇), the load lost to piston motion.

:class:`HydraulicAdapter` is standalone and emits a :class:`ValveCommand` record (what a robot interface would
send); :class:`HydraulicActionWrapper` lets any torque-space policy drive a ``action_mode="hydraulic"`` env.

**Any torque-mode policy through the adapter** — a reference policy, a saved SB3 agent, a residual agent:
:func:`adapted` turns its factory into one for the hydraulic env. The inner policy is built on a
:class:`TorqueModeView` of the *same* live env (it reads the same state, the same observations; only
``action_mode`` reads ``"torque"``), and :class:`AdaptedPolicy` turns its torques into valve commands. This
is what ``hpe-eval --adapter hydraulic`` and ``evaluate(..., adapter="hydraulic")`` do.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

from humanoid_push_envs.core.errors import ActionError, ConfigError, check_range
from humanoid_push_envs.hydraulics import HydraulicParams, ValveModel


@dataclass
class ValveCommand:
    """One offboard command. ``valve`` is normalized (valve units, limits ±1); ``clipped`` flags joints whose
    computed command exceeded the limits and was clipped; ``timestamp`` in s; ``joint_names`` the order."""

    timestamp: float
    valve: np.ndarray
    clipped: np.ndarray
    desired_torque: np.ndarray  # N·m
    desired_load: np.ndarray  # N
    joint_names: tuple[str, ...]
    units: str = "valve command, normalized to the valve's full opening (limits -1 .. 1)"
    limits: tuple[float, float] = (-1.0, 1.0)


class HydraulicAdapter:
    """Torques to valve commands for one robot (same :class:`HydraulicParams` as the simulated valves).

    Args:
        desc: the humanoid description (torque limits, joint ranges, home pose = θ_des of the local loop).
        params: hydraulic parameters (must match the robot's).
        integrator_gain: K_τ (1/s) of the bias integrator (7.16); 0 disables it.
        velocity_compensation: include K_v Ψ(θ̇) (7.15).
        dt: command period (s), for the integrator.
    """

    def __init__(self, desc, params=None, integrator_gain: float = 5.0, velocity_compensation: bool = True,
                 dt: float = 0.0025):
        from humanoid_push_envs.core.errors import config_from_value

        self.params = config_from_value(HydraulicParams, params, "params")
        self.model = ValveModel(desc.torque_limits, desc.joint_ranges, desc.home_qpos[7:], self.params)
        self.joint_names = tuple(desc.joint_names)
        self.k_tau = check_range("integrator_gain", integrator_gain, 0.0, 1e3)
        self.velocity_compensation = bool(velocity_compensation)
        self.dt = check_range("dt", dt, 1e-5, 1.0)
        self.integral = np.zeros(len(self.joint_names))
        self.t = 0.0

    def reset(self) -> None:
        self.integral[:] = 0.0
        self.t = 0.0

    def command(self, tau_des, theta, theta_dot, tau_measured) -> ValveCommand:
        """The valve command for desired torques (N·m) given measured angles, speeds and joint torques."""
        tau_des = np.asarray(tau_des, dtype=float)
        for name, arr in (("tau_des", tau_des), ("theta", theta), ("theta_dot", theta_dot),
                          ("tau_measured", tau_measured)):
            a = np.asarray(arr)
            if a.shape != (len(self.joint_names),):
                raise ActionError(f"{name} has shape {a.shape}; expected ({len(self.joint_names)},)")
            if not np.all(np.isfinite(a)):
                raise ActionError(f"{name} contains NaN or inf")
        m = self.model
        r = m.arm(theta)
        self.integral += self.k_tau * (tau_des - tau_measured) * self.dt  # Φ⁻¹(u) is the measured torque
        u_des = (tau_des + self.integral) / r  # Eq. (7.16)
        v = m.K_u * u_des - m.kp * (m.theta_des - theta) + m.kd * theta_dot  # Eq. (7.19)
        if self.velocity_compensation:
            v = v + m.K_v * r * theta_dot
        clipped = np.abs(v) > 1.0
        self.t += self.dt
        return ValveCommand(timestamp=self.t, valve=np.clip(v, -1.0, 1.0), clipped=clipped, desired_torque=tau_des,
                            desired_load=u_des, joint_names=self.joint_names)


    def command_from_observation(self, tau_des, observation, layout) -> ValveCommand:
        """:meth:`command` with θ, θ̇ and the joint loads read from a HumanoidPush observation."""
        o = np.asarray(observation, dtype=float)
        if "joint_vel" not in layout:
            raise ConfigError("the adapter needs joint velocities: make the env with joint_velocity_sensing=True")
        return self.command(tau_des, o[layout["joint_pos"]], o[layout["joint_vel"]], o[layout["joint_torque"]])


class HydraulicActionWrapper(gym.ActionWrapper):
    """Drive a ``action_mode="hydraulic"`` HumanoidPush env with torque-mode actions (a ∈ [-1, 1]^n, τ = a τ_max).

    The adapter reads the latest observation (joint angles, speeds, loads); joint velocity sensing must be on.
    ``info["valve_command"]`` holds the last :class:`ValveCommand`.
    """

    def __init__(self, env: gym.Env, **adapter_options):
        super().__init__(env)
        u: Any = env.unwrapped
        if getattr(u, "action_mode", None) != "hydraulic":
            raise ConfigError("HydraulicActionWrapper needs an env made with action_mode='hydraulic'")
        if "joint_vel" not in u.obs_layout:
            raise ConfigError("HydraulicActionWrapper needs joint_velocity_sensing=True")
        params = getattr(u.actuator, "params", None)
        self.adapter = HydraulicAdapter(u.desc, params, dt=u.control_dt, **adapter_options)
        self.limits = u.desc.torque_limits
        self.layout = u.obs_layout
        self.action_space = gym.spaces.Box(-1.0, 1.0, env.action_space.shape, np.float32)
        self._obs = None
        self.last_command: ValveCommand | None = None

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.adapter.reset()
        self._obs = obs
        return obs, info

    def action(self, action):
        a = np.asarray(action, dtype=np.float64)
        if a.shape != self.action_space.shape or not np.all(np.isfinite(a)):
            raise ActionError(f"torque action must be {self.action_space.shape} finite values")
        cmd = self.adapter.command_from_observation(np.clip(a, -1, 1) * self.limits, self._obs, self.layout)
        self.last_command = cmd
        return cmd.valve

    def step(self, action):
        obs, r, term, trunc, info = self.env.step(self.action(action))
        self._obs = obs
        info["valve_command"] = self.last_command
        return obs, r, term, trunc, info


class TorqueModeView:
    """The same live env as a torque-mode policy should see it: ``action_mode`` is ``"torque"``; every other
    attribute (model description, observation layout, physics, MuJoCo data, spaces) is the env's own.
    ``unwrapped`` is the view itself, so policies that read ``env.unwrapped.*`` see the same."""

    action_mode = "torque"
    #: the actuation behind the view (the env's own ``action_mode``): a torque-mode policy may tune itself to it
    #: (the stepping policy's stall trigger is off through the valves). A plain env has no ``actuation``; its
    #: ``action_mode`` is its actuation.
    actuation = "hydraulic"

    def __init__(self, env: gym.Env):
        self._view_of = env.unwrapped
        self.action_space, self.observation_space = env.action_space, env.observation_space

    @property
    def unwrapped(self) -> TorqueModeView:
        return self

    def __getattr__(self, name: str) -> Any:
        return getattr(self._view_of, name)


class AdaptedPolicy:
    """A torque-space policy driving a ``action_mode="hydraulic"`` env through the action adapter.

    ``torque_policy`` outputs torque-mode actions (a ∈ [-1, 1]^n, τ = a τ_max); ``predict`` returns valve commands.
    """

    def __init__(self, env, torque_policy, **adapter_options):
        from humanoid_push_envs.core.policy import as_policy

        u = env.unwrapped
        if getattr(u, "action_mode", None) != "hydraulic":
            raise ConfigError("the hydraulic adapter needs an env made with action_mode='hydraulic', got "
                              f"{getattr(u, 'action_mode', None)!r}")
        self.policy, self.layout, self.limits = as_policy(torque_policy), u.obs_layout, u.desc.torque_limits
        self.adapter = HydraulicAdapter(u.desc, getattr(u.actuator, "params", None), dt=u.control_dt,
                                        **adapter_options)
        self.last_command: ValveCommand | None = None

    def reset(self) -> None:
        from humanoid_push_envs.core.policy import reset_policy

        self.adapter.reset()
        reset_policy(self.policy)

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        a, state = self.policy.predict(observation, state, episode_start, deterministic)
        cmd = self.adapter.command_from_observation(np.clip(a, -1, 1) * self.limits, observation, self.layout)
        self.last_command = cmd
        return cmd.valve.astype(np.float32), state


def adapted(factory, **adapter_options):
    """``factory(env) -> torque-mode policy`` turned into ``factory(hydraulic env) -> valve-command policy``."""

    def make(env):
        return AdaptedPolicy(env, factory(TorqueModeView(env)), **adapter_options)

    make.__doc__ = f"{getattr(factory, '__name__', factory)!s} through the hydraulic action adapter"
    return make


#: Action adapters by name (``evaluate(..., adapter=NAME)``, ``hpe-eval --adapter NAME``): factory -> factory,
#: and the ``action_mode`` the env must be made with.
ADAPTERS: dict[str, tuple[Any, str]] = {"hydraulic": (adapted, "hydraulic")}
