"""Base MuJoCo env: simulation plumbing shared by the push tasks.

Tasks subclass :class:`HumanoidPushEnv` and implement small hooks: ``_task_obs_groups``,
``_task_reset``, ``_task_obs``, ``_reward_terms``. Everything else (model generation, action modes,
pushes, sensors, privileged info, falls, divergence, rendering, pickling) lives here.

One control step (``control_dt``, default 0.0025 s, the robot's 400 Hz) runs ``control_dt / physics_dt``
physics steps. Each physics step: push force into ``xfrc_applied`` (lever arm from the current pose),
actuator torques from the current state, then ``mj_step2`` + ``mj_step1`` (bitwise the same trajectory
as ``mj_step``, with the position and velocity quantities left up to date for the observation).
"""

from __future__ import annotations

import abc
import copy
import dataclasses
import math
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np

from humanoid_push_envs.actuators import make_actuator
from humanoid_push_envs.contact import FootContactDetector
from humanoid_push_envs.core.constants import INFO_LEVELS
from humanoid_push_envs.core.errors import (
    ConfigError,
    PhysicsDivergedError,
    ResetNeededError,
    check_choice,
    check_keys,
    check_range,
    merge_weights,
)
from humanoid_push_envs.core.geometry import cross
from humanoid_push_envs.envs.actions import validate_action
from humanoid_push_envs.envs.pickling import PicklableSim
from humanoid_push_envs.gait import GaitTracker
from humanoid_push_envs.model_error import Latency, ModelErrorConfig, apply_com_offset
from humanoid_push_envs.models import describe, resolve_params
from humanoid_push_envs.physics import PhysicsSnapshot, RobotPhysics, StepState
from humanoid_push_envs.pushes import PushConfig, PushScheduler
from humanoid_push_envs.sensors import ObservationLayout, SensorNoise, SensorReader

#: MuJoCo's warnings that mean it reset the data (bad position, velocity, acceleration) or zeroed the controls
#: (bad control): each ends the episode as diverged, also when it fires in the first substep of an episode.
_DIVERGENCE_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQPOS,
                        mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_BADCTRL)


_SENSOR_FLAG = int(mujoco.mjtDisableBit.mjDSBL_SENSOR)


class HumanoidPushEnv(PicklableSim, gym.Env, metaclass=abc.ABCMeta):
    """A generated force-controlled humanoid under random pushes.

    Args:
        model: preset name (``"primus"``, ``"thesis72"``), a :class:`HumanoidParams`, or a dict of its fields.
        control_dt: control period (s), in [1e-4, 0.1].
        physics_dt: MuJoCo timestep (s); ``control_dt / physics_dt`` must be a whole number.
        action_mode: ``"torque"``, ``"pd"``, or a mode added with ``register_action_mode``.
        actuator_options: keyword arguments of the action mode (e.g. ``kp``, ``kd``, ``pd_action_scale``).
        push: :class:`PushConfig` or dict of its fields.
        sensor_noise: :class:`SensorNoise` or dict (standard deviations per channel group).
        joint_velocity_sensing: include joint velocities in the observation (the robot had none).
        reset_noise_scale: joint-angle noise at reset, uniform ±scale (rad); joint speeds N(0, scale²) rad/s.
        fall_height_fraction: a fall when the pelvis is below this fraction of its home height, in (0, 1).
        max_tilt: a fall when the torso tilts more than this from vertical (rad), in (0, π/2].
        reward_weights: overrides of the task's reward weights (unknown names rejected).
        model_error: :class:`ModelError` or dict: COM offset of the simulated robot against the nominal model,
            a constant hose force on the pelvis, observation latency (see :mod:`humanoid_push_envs.model_error`).
        info_level: ``"full"`` (default): ``info`` carries the privileged truth of :class:`PhysicsSnapshot`, the
            push, reward terms, actuator and model-error entries (what the evaluation protocol and the
            controllers' diagnostics read); ``"lean"``: only ``time``, ``physics_diverged``, ``action_clipped``
            and, when they happen, ``termination`` and ``push_finished`` (for training loops that never read
            the rest: the step costs less). The physics, observations, rewards and terminations are identical.
        render_mode: ``None``, ``"rgb_array"`` or ``"human"``; ``width``/``height`` in pixels.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}
    DEFAULT_REWARD_WEIGHTS: dict[str, float] = {}
    #: Sensors are evaluated only in the last physics step of a control step (the observation and the
    #: privileged truth read them only then; the trajectory does not depend on them). False: in every one.
    SKIP_SUBSTEP_SENSORS = True
    #: The keys ``reset(options=...)`` accepts (a misspelt one is an error, never ignored).
    RESET_OPTIONS: tuple[str, ...] = ()

    def __init__(self, model: Any = "primus", control_dt: float = 0.0025, physics_dt: float = 0.00125,
                 action_mode: str = "torque", actuator_options: dict | None = None, push: Any = None,
                 sensor_noise: Any = None, joint_velocity_sensing: bool = True, reset_noise_scale: float = 0.01,
                 fall_height_fraction: float = 0.6, max_tilt: float = 1.0, reward_weights: dict | None = None,
                 model_error: Any = None, info_level: str = "full", render_mode: str | None = None, width: int = 640,
                 height: int = 480):
        self._kwargs = {k: v for k, v in locals().items() if k not in ("self", "__class__")}
        self.params = resolve_params(model)
        self.desc = describe(self.params)
        self.control_dt = check_range("control_dt", control_dt, 1e-4, 0.1)
        physics_dt = check_range("physics_dt", physics_dt, 1e-5, self.control_dt)
        n_sub = round(self.control_dt / physics_dt)
        if abs(n_sub * physics_dt - self.control_dt) > 1e-9 * self.control_dt:
            raise ConfigError(f"control_dt={control_dt} must be a whole multiple of physics_dt={physics_dt}")
        self.n_substeps = n_sub
        self.push_config = PushConfig.from_value(push)
        self.sensor_noise = SensorNoise.from_value(sensor_noise)
        self.model_error = ModelErrorConfig.from_value(model_error)
        if not isinstance(joint_velocity_sensing, bool):
            raise ConfigError(f"joint_velocity_sensing must be True or False, got {joint_velocity_sensing!r}")
        self.reset_noise_scale = check_range("reset_noise_scale", reset_noise_scale, 0.0, 0.5)
        self.fall_height_fraction = check_range("fall_height_fraction", fall_height_fraction, 0.0, 1.0,
                                                lo_open=True, hi_open=True)
        self.max_tilt = check_range("max_tilt", max_tilt, 0.0, math.pi / 2, lo_open=True)
        self.reward_weights = merge_weights(self.DEFAULT_REWARD_WEIGHTS, reward_weights)
        self.info_level = check_choice("info_level", info_level, INFO_LEVELS)
        self._full_info = info_level == "full"
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError(f"render_mode={render_mode!r}; choose None or one of {self.metadata['render_modes']}")
        self.render_mode = render_mode
        self._width = int(check_range("width", width, 16, 4096))
        self._height = int(check_range("height", height, 16, 4096))
        self._action_mode = action_mode
        self._actuator_options = actuator_options
        self.joint_names = self.desc.joint_names
        self._build_sim()

        n = len(self.joint_names)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (n,), np.float32)
        self.obs_layout = ObservationLayout(self._sensors.groups + self._task_obs_groups())
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (self.obs_layout.size,), np.float32)
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / max(self.control_dt, 1 / 50)))}
        self.push_history = self._push.history
        self._last_obs = np.zeros(self.obs_layout.size, np.float32)
        self._diverged = False
        self._needs_reset = True

    # --- what controllers may read (public, documented; never the private attributes) ---------------
    @property
    def total_mass(self) -> float:
        """Total mass of the robot (kg)."""
        return self.desc.total_mass

    @property
    def action_mode(self) -> str:
        """The action mode the env was made with (``"torque"``, ``"pd"``, ``"hydraulic"``, or a registered one)."""
        return self._action_mode

    @property
    def actuator(self) -> Any:
        """The action mode's actuator (see :mod:`humanoid_push_envs.actuators`); for ``"hydraulic"`` it carries the
        valve model's ``params`` and ``valve``. Read it; do not drive it (the env calls it every step)."""
        return self._actuator

    @property
    def torque_limits(self) -> np.ndarray:
        """Joint torque limits τ_max (N·m), in ``joint_names`` order (a copy)."""
        return self.desc.torque_limits.copy()

    def set_push_impulse_range(self, impulse_range) -> None:
        """Draw the next pushes' impulses from ``impulse_range`` (low, high) N·s (a training curriculum; checked as
        ``push.impulse_range``); the rest of the push configuration is kept."""
        self.push_config = self._push.with_impulse_range(impulse_range)

    # --- construction ----------------------------------------------------------------------------
    def _build_sim(self) -> None:
        self.model = self.desc.make_model()
        self.model.opt.timestep = self._physics_dt = self.control_dt / self.n_substeps
        apply_com_offset(self.model, self.desc.total_mass, self.model_error.com_offset)
        self.data = mujoco.MjData(self.model)
        self.physics = RobotPhysics(self.model, self.data, self.desc)
        self._actuator = make_actuator(self._action_mode, self.desc, self._actuator_options)
        self._sensors = SensorReader(self.desc.sensor_slices, len(self.desc.joint_names),
                                     self._kwargs["joint_velocity_sensing"], self.sensor_noise)
        self._sensors.offset = self.model_error.offset_vector(self._sensors.layout)
        cfg = self.push_config
        try:
            self._push_body = self.model.body(cfg.body).id
        except KeyError:
            bodies = [self.model.body(i).name for i in range(1, self.model.nbody)]
            raise ConfigError(f"push.body={cfg.body!r} is not a body; choose one of {bodies}") from None
        if cfg.point is not None:
            self._push_local = np.array(cfg.point)
        elif cfg.body == "torso":
            self._push_local = self.model.site("torso_mid").pos.copy()
        else:
            self._push_local = np.zeros(3)
        self._push = PushScheduler(cfg, self.desc.total_mass)
        self._gait = GaitTracker(FootContactDetector(self.desc.sensor_slices, self.desc.total_mass,
                                                     float(self.model.body("l_foot").mass[0])))
        # The push body's wrench when no push acts: the hose force if the pushed body is the pelvis.
        self._hose_body = self.model.body("pelvis").id
        self._rest_wrench = np.zeros(6)
        if self._push_body == self._hose_body:
            self._rest_wrench[:3] = self.model_error.hose_force
        self._latency = Latency(self.model_error.latency)
        self._model_error_info = {**self.model_error.as_dict(), "sensor_noise": dataclasses.asdict(self.sensor_noise)}
        self._xpos, self._xmat = self.data.xpos, self.data.xmat  # views, taken once (see RobotPhysics)
        self._opt = self.model.opt  # the MjOption view, taken once (an attribute access builds a new object)
        self._warning_view = self.data.warning.number  # (mjNWARNING,) counters, a view into MjData
        self._home_pelvis_z = float(self.desc.home_qpos[2])
        self._renderer = None

    # --- task hooks --------------------------------------------------------------------------------
    def _task_obs_groups(self) -> list[tuple[str, int]]:
        return []

    def _task_reset(self, rng: np.random.Generator, options: dict) -> None:
        pass

    def _task_obs(self, out: np.ndarray) -> None:
        pass

    @abc.abstractmethod
    def _reward_terms(self, st: StepState, action: np.ndarray) -> dict[str, float]:
        """Named reward terms (they sum to the reward; keys are those of ``DEFAULT_REWARD_WEIGHTS``) from the state
        after the step, in plain floats, and the validated action (float64, in [-1, 1])."""

    # --- gymnasium API ------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        options = dict(options or {})
        check_keys("reset options", options, self.RESET_OPTIONS)
        self._needs_reset = False
        m, d, rng = self.model, self.data, self.np_random
        mujoco.mj_resetData(m, d)
        d.qpos[:] = self.desc.home_qpos
        s = self.reset_noise_scale
        if s > 0:
            d.qpos[7:] += rng.uniform(-s, s, m.nq - 7)
            d.qvel[6:] = s * rng.standard_normal(m.nv - 6)
        self._push.reset()
        self._xfrc_set = False
        d.xfrc_applied[self._hose_body, :3] = self.model_error.hose_force
        self._actuator.reset(m, d, rng)
        self._task_reset(rng, options)
        mujoco.mj_forward(m, d)
        self._gait.reset(d.sensordata, d.time)
        self._diverged = False
        obs = self._latency.reset(self._observe())
        info = self._info(self.physics.snapshot(), None, {}) if self._full_info else self._lean_info()
        return obs.copy(), info

    def step(self, action):
        if self._diverged:
            raise PhysicsDivergedError("the episode ended because the physics diverged; call reset()")
        if self._needs_reset:
            raise ResetNeededError("step() before reset(): call env.reset() to start an episode")
        a, clipped = validate_action(action, self.action_space.shape, self.joint_names)
        m, d, push, act = self.model, self.data, self._push, self._actuator
        act.set_action(a)
        lock = push.config.gait_phase
        if lock is not None:
            push.gate = self._gait.matches(*lock)
        dt, n = self._physics_dt, self.n_substeps
        t_end = d.time + (n - 0.5) * dt
        warned = self._warning_counts()
        if act.per_substep or push.active or self._xfrc_set or t_end + dt > push.next_start:
            force, finished = self._pushed_substeps(push, act)
        else:  # no push can start or act in this control step and the torques are set once: the substeps alone
            force = finished = None
            act.apply(m, d)
            if n > 1:
                self._physics_steps(n - 1, not self.SKIP_SUBSTEP_SENSORS)
            self._physics_steps(1, True)
        # MuJoCo resets the data (time included) when it meets a non-finite or huge position, velocity or
        # acceleration, and zeroes bad controls: a time that went backwards, or a divergence warning counter
        # that grew during this step (also a reset in the first substep of an episode), signals it.
        now = self._warning_counts()
        if d.time < t_end or (now != warned and any(now[i] > warned[i] for i in _DIVERGENCE_WARNINGS)):
            return self._diverged_step(warned)
        if self._full_info or lock is not None:  # its readers: info["gait"] and phase-locked pushes
            self._gait.update(d.sensordata, d.time)
        obs = self._observe()
        if self._latency.steps:
            obs = self._latency.push(obs).copy()
        st = self.physics.step_state()
        terms = self._reward_terms(st, a)
        reason = self._fall_reason(st)
        info = self._info(self.physics.snapshot(), force, terms) if self._full_info else self._lean_info()
        info["action_clipped"] = clipped
        if finished is not None:
            info["push_finished"] = finished.as_dict()
        if reason is not None:
            info["termination"] = reason
        if self.render_mode == "human":
            self.render()
        return obs, float(sum(terms.values())), reason is not None, False, info

    def _pushed_substeps(self, push: PushScheduler, act) -> tuple[np.ndarray | None, Any]:
        """The control step's physics steps one by one: the push force (lever arm from the current pose) and, for a
        per-substep actuator, the torques before each; returns the last substep's push force and the finished
        push's record (or None)."""
        m, d, dt, body = self.model, self.data, self._physics_dt, self._push_body
        finished = force = None
        last, skip = self.n_substeps - 1, self.SKIP_SUBSTEP_SENSORS
        for i in range(self.n_substeps):
            if push.active or d.time + dt > push.next_start:
                force, done = push.force(d.time, dt, self.physics.heading, self.np_random)
                finished = done or finished
            else:
                force = None
            if force is not None:
                d.xfrc_applied[body, :3] = self._rest_wrench[:3] + force
                d.xfrc_applied[body, 3:] = cross(self._push_point() - d.xipos[body], force)
                self._xfrc_set = True
            elif self._xfrc_set:
                d.xfrc_applied[body] = self._rest_wrench
                self._xfrc_set = False
            if i == 0 or act.per_substep:
                act.apply(m, d)
            self._physics_steps(1, i == last or not skip)  # nobody reads the earlier substeps' sensors
        return force, finished

    def _physics_steps(self, count: int, sensors: bool) -> None:
        """``count`` MuJoCo steps (``mj_step2`` then ``mj_step1`` each, see the module doc), with the sensors
        evaluated only when ``sensors``; the option flags are restored even if MuJoCo raises."""
        m, d, opt = self.model, self.data, self._opt
        flags = opt.disableflags
        if not sensors:
            opt.disableflags = flags | _SENSOR_FLAG
        try:
            for _ in range(count):
                mujoco.mj_step2(m, d)
                mujoco.mj_step1(m, d)
        finally:
            if not sensors:
                opt.disableflags = flags

    def _warning_counts(self) -> list[int]:
        """MuJoCo's warning counters (all of them; a view into MjData read as plain ints: cheap per step)."""
        return self._warning_view.tolist()

    def _diverged_step(self, before: list[int]):
        """End the episode: the last finite observation, and the last finite step's info with the flags set."""
        self._diverged = True
        now = self._warning_counts()
        fired = [mujoco.mjtWarning(i).name for i in _DIVERGENCE_WARNINGS if now[i] > before[i]]
        info = copy.deepcopy(self._last_info)  # never shares containers with the info of the step before
        info.update(physics_diverged=True, termination="physics_diverged", mujoco_warnings=fired,
                    reward_terms={k: 0.0 for k in self.DEFAULT_REWARD_WEIGHTS}, action_clipped=False)
        info.pop("push_finished", None)
        return self._last_obs.copy(), 0.0, True, False, info

    # --- observation and info -----------------------------------------------------------------------
    def _observe(self) -> np.ndarray:
        out = np.empty(self.obs_layout.size, np.float32)
        self._sensors.read(self.data.sensordata, self.np_random, out)
        self._task_obs(out)
        self._last_obs = out
        return out.copy()

    def _push_point(self) -> np.ndarray:
        """World position of the push application point (m): x_body + R_body · p_local."""
        b = self._push_body
        return self._xpos[b] + self._xmat[b].reshape(3, 3) @ self._push_local

    def _info(self, snap: PhysicsSnapshot, force: np.ndarray | None, terms: dict[str, float]) -> dict[str, Any]:
        info = snap.as_info()
        info["time"] = float(self.data.time)
        info["push"] = self._push.state(force, self._push_point())
        info["gait"] = self._gait.info()
        info["reward_terms"] = terms
        info["actuator"] = self._actuator.info()
        me = self._model_error_info  # fresh containers each step: an info never aliases another
        info["model_error"] = {**me, "sensor_noise": dict(me["sensor_noise"]),
                               "sensor_offsets": dict(me["sensor_offsets"])}
        info["physics_diverged"] = False
        self._last_info = info  # the last finite state's info, reused if the next step diverges
        return info

    def _lean_info(self) -> dict[str, Any]:
        info = {"time": float(self.data.time), "physics_diverged": False}
        self._last_info = info
        return info

    def _fall_reason(self, st: StepState) -> str | None:
        """Fall rule: pelvis low, torso tilted, or a non-foot geom on the floor (checked in this order)."""
        if st.pelvis_height < self.fall_height_fraction * self._home_pelvis_z:
            return "pelvis_low"
        if st.torso_tilt > self.max_tilt:
            return "torso_tilt"
        if self.physics.fall_contact():
            return "ground_contact"
        return None

    # --- rendering ------------------------------------------------------------------------------------
    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called with render_mode=None; pass render_mode='rgb_array' or 'human'")
            return None
        if self._renderer is None:
            from gymnasium.envs.mujoco.mujoco_rendering import MujocoRenderer
            self._renderer = MujocoRenderer(self.model, self.data, width=self._width, height=self._height,
                                            camera_name="track")
        return self._renderer.render(self.render_mode)

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
