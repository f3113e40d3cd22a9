"""Modeling-error options of the MuJoCo envs (thesis 6.2.2, 6.5): what the controller's model gets wrong.

* ``com_offset`` (m, world frame at the home pose): the simulated robot's COM lies this far from the
  nominal model's (the one Pinocchio and the estimators use). Realised by moving the torso's COM by
  offset · M / m_torso, so that the whole-body COM moves by exactly ``offset`` (D1).
* ``hose_force`` (N, world frame): a constant, unmeasured force on the pelvis, like the hydraulic hoses (D2).
* ``latency`` (control steps): the observation is delayed by this many steps (the first ones repeat the
  reset observation).
* ``sensor_offsets``: constant biases added to sensor channels, the calibration problem of thesis 7.6
  (observed = true + offset): ``joint_pos`` (n, rad, potentiometer zero offsets), ``joint_torque`` (n, N·m),
  ``ft_l``/``ft_r`` (6, N and N·m), ``imu_gyro`` (3, rad/s) and ``imu_accel`` (3, m/s²), both in the IMU's
  (pelvis) frame.

All are deterministic; sensor noise (seeded) is the env's ``sensor_noise``. The values, with the sensor
noise standard deviations, are reported in ``info["model_error"]``.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import mujoco
import numpy as np

from humanoid_push_envs.core.errors import ConfigError, check_vector, config_from_value

OFFSET_CHANNELS = ("joint_pos", "joint_torque", "ft_l", "ft_r", "imu_gyro", "imu_accel")


def _vec3(name: str, value) -> tuple[float, float, float]:
    return check_vector(f"model_error.{name}", value, 3)  # type: ignore[return-value]


@dataclass(frozen=True)
class ModelErrorConfig:
    """What the controller's nominal model gets wrong about the simulated robot (the env's ``model_error``).

    Attributes: ``com_offset`` (m, of the simulated COM against the nominal model), ``hose_force`` (N, constant,
    on the pelvis), ``latency`` (control steps of observation delay), ``sensor_offsets`` (constant offsets per
    sensor channel, see ``OFFSET_CHANNELS``).
    """

    com_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    hose_force: tuple[float, float, float] = (0.0, 0.0, 0.0)
    latency: int = 0
    sensor_offsets: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "com_offset", _vec3("com_offset", self.com_offset))
        object.__setattr__(self, "hose_force", _vec3("hose_force", self.hose_force))
        if np.linalg.norm(self.com_offset) > 0.2:
            raise ConfigError(f"model_error.com_offset={self.com_offset} is out of range; allowed |offset| <= 0.2 m")
        if np.linalg.norm(self.hose_force) > 500:
            raise ConfigError(f"model_error.hose_force={self.hose_force} is out of range; allowed |force| <= 500 N")
        if int(self.latency) != self.latency or not 0 <= self.latency <= 100:
            raise ConfigError(f"model_error.latency={self.latency!r} must be an integer in [0, 100] (steps)")
        unknown = set(self.sensor_offsets) - set(OFFSET_CHANNELS)
        if unknown:
            raise ConfigError(f"model_error.sensor_offsets has unknown channels {sorted(unknown)}; allowed "
                              f"{list(OFFSET_CHANNELS)}")
        clean = {}
        for k, v in self.sensor_offsets.items():
            arr = np.asarray(v, dtype=float).ravel()
            if not np.all(np.isfinite(arr)):
                raise ConfigError(f"model_error.sensor_offsets[{k!r}] must be finite")
            clean[k] = tuple(arr.tolist())
        object.__setattr__(self, "sensor_offsets", clean)

    @classmethod
    def from_value(cls, value) -> ModelErrorConfig:
        return config_from_value(cls, value, "model_error")

    def as_dict(self) -> dict:
        """Immutable values (tuples), safe to share between info dicts."""
        return {"com_offset": self.com_offset, "hose_force": self.hose_force, "latency": int(self.latency),
                "sensor_offsets": dict(self.sensor_offsets)}

    def offset_vector(self, layout) -> np.ndarray | None:
        """The offsets laid out like the observation (``None`` without offsets); lengths are checked."""
        if not self.sensor_offsets:
            return None
        out = np.zeros(layout.size)
        for k, v in self.sensor_offsets.items():
            s = layout[k]
            if len(v) != s.stop - s.start:
                raise ConfigError(f"model_error.sensor_offsets[{k!r}] has {len(v)} values; expected "
                                  f"{s.stop - s.start}")
            out[s] = v
        return out


def apply_com_offset(model: mujoco.MjModel, total_mass: float, offset) -> None:
    """Shift the torso's COM so that the whole-body COM moves by ``offset`` (torso frame = world at home)."""
    if not np.any(offset):
        return
    torso = model.body("torso").id
    model.body_ipos[torso] += np.asarray(offset) * total_mass / model.body_mass[torso]


class Latency:
    """A FIFO that returns the observation of ``steps`` control steps ago."""

    def __init__(self, steps: int):
        self.steps = steps
        self._q: deque = deque(maxlen=steps + 1)

    def reset(self, obs: np.ndarray) -> np.ndarray:
        self._q.clear()
        for _ in range(self.steps + 1):
            self._q.append(obs)
        return obs

    def push(self, obs: np.ndarray) -> np.ndarray:
        self._q.append(obs)
        return self._q[0]
