"""The robot's sensors as an observation: a flat float32 vector with a named, queryable layout.

Groups (thesis 1.6, 6.5.1, 7.4: potentiometers, joint load sensors, a pelvis IMU and 6-axis foot
force/torque sensors; the robot had no joint velocity sensors, so ``joint_vel`` is optional):

==============  ====  ====================================================================
group           size  meaning (units, frame)
==============  ====  ====================================================================
joint_pos       n     joint angles (rad), actuated order ``env.joint_names``
joint_vel       n     joint velocities (rad/s); only with ``joint_velocity_sensing=True``
joint_torque    n     joint loads: actuator torque at each joint during the last physics step (N·m)
imu_quat        4     pelvis orientation, world <- pelvis, quaternion w, x, y, z
imu_gyro        3     pelvis angular velocity in the pelvis frame (rad/s)
imu_accel       3     pelvis proper acceleration in the pelvis frame (m/s², +9.81 up at rest)
ft_l, ft_r      6     force (N) then torque (N·m) that the shin exerts on the foot, at the ankle,
                      in the foot frame (a sensor between shin and foot)
(task groups)         e.g. ``command`` for Walk: the commanded forward speed (m/s)
==============  ====  ====================================================================

Position and velocity channels describe the state at the end of the control step; load, force and
accelerometer channels are those of the last physics step (they depend on the torques applied in it).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from humanoid_push_envs.core.errors import ConfigError, check_range, config_from_value

#: Sensor groups that can enter the observation, in order.
SENSOR_GROUPS = ("joint_pos", "joint_vel", "joint_torque", "imu_quat", "imu_gyro", "imu_accel", "ft_l", "ft_r")


@dataclass(frozen=True)
class SensorNoise:
    """Standard deviation of additive Gaussian noise per channel group (0 disables it).

    Units: joint_pos rad, joint_vel rad/s, joint_torque N·m, imu_quat (per component, then renormalized),
    imu_gyro rad/s, imu_accel m/s², ft_force N, ft_torque N·m. Draws come from the env's generator.
    """

    joint_pos: float = 0.0
    joint_vel: float = 0.0
    joint_torque: float = 0.0
    imu_quat: float = 0.0
    imu_gyro: float = 0.0
    imu_accel: float = 0.0
    ft_force: float = 0.0
    ft_torque: float = 0.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            check_range(f"sensor_noise.{f.name}", getattr(self, f.name), 0.0, 1e3)

    @classmethod
    def from_value(cls, value: SensorNoise | dict | None) -> SensorNoise:
        """Accept a config, a dict of channel stds (unknown keys rejected) or ``None`` (no noise)."""
        return config_from_value(cls, value, "sensor_noise")


class ObservationLayout:
    """Names to slices of the flat observation. ``layout["imu_quat"]`` is a slice; ``layout.get(obs, name)``."""

    def __init__(self, groups: list[tuple[str, int]]):
        self._slices: dict[str, slice] = {}
        start = 0
        for name, size in groups:
            if name in self._slices:
                raise ConfigError(f"observation group {name!r} defined twice")
            self._slices[name] = slice(start, start + size)
            start += size
        self.size = start

    def __getitem__(self, name: str) -> slice:
        try:
            return self._slices[name]
        except KeyError:
            raise KeyError(f"no observation group {name!r}; groups are {list(self._slices)}") from None

    def __contains__(self, name: str) -> bool:
        return name in self._slices

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self._slices)

    def extended(self, name: str, size: int) -> ObservationLayout:
        """This layout with one more group of ``size`` entries appended (e.g. a wrapper's extra observation)."""
        return ObservationLayout([*((n, s.stop - s.start) for n, s in self._slices.items()), (name, size)])

    def get(self, obs: np.ndarray, name: str) -> np.ndarray:
        """The ``name`` group of one observation (or the last axis of a batch)."""
        return obs[..., self[name]]

    def as_dict(self) -> dict[str, tuple[int, int]]:
        return {k: (s.start, s.stop) for k, s in self._slices.items()}

    def __repr__(self) -> str:
        return f"ObservationLayout({self.as_dict()})"


class SensorReader:
    """Gathers the observed sensor channels from ``MjData.sensordata`` in one ``np.take`` and adds noise."""

    def __init__(self, sensor_slices: dict[str, slice], n_joints: int, velocity_sensing: bool,
                 noise: SensorNoise):
        groups = [g for g in SENSOR_GROUPS if velocity_sensing or g != "joint_vel"]
        self.groups = [(g, sensor_slices[g].stop - sensor_slices[g].start) for g in groups]
        self.index = np.concatenate([np.arange(sensor_slices[g].start, sensor_slices[g].stop) for g in groups])
        layout = ObservationLayout(self.groups)
        std = np.zeros(layout.size)
        per_group = {"joint_pos": noise.joint_pos, "joint_vel": noise.joint_vel,
                     "joint_torque": noise.joint_torque, "imu_quat": noise.imu_quat, "imu_gyro": noise.imu_gyro,
                     "imu_accel": noise.imu_accel}
        for g, sigma in per_group.items():
            if g in layout:
                std[layout[g]] = sigma
        for g in ("ft_l", "ft_r"):
            s = layout[g]
            std[s.start:s.start + 3] = noise.ft_force
            std[s.start + 3:s.stop] = noise.ft_torque
        self._std = std if std.any() else None
        self._quat = layout["imu_quat"]
        self.layout = layout
        self.offset: np.ndarray | None = None  # constant sensor biases (set by the env's model_error)

    def read(self, sensordata: np.ndarray, rng: np.random.Generator, out: np.ndarray) -> None:
        """Write the (noisy) sensor channels into ``out[:size]`` (float32, a fresh array owned by the caller)."""
        vals = sensordata.take(self.index)
        if self.offset is not None:
            vals += self.offset
        if self._std is not None:
            vals += self._std * rng.standard_normal(vals.shape[0])
            q = vals[self._quat]
            vals[self._quat] = q / np.linalg.norm(q)
        out[:vals.shape[0]] = vals
