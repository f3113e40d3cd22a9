"""Foot contact from the ankle force/torque sensors, as on the robot (never from the simulator's contacts).

The sensor measures the force the shin exerts on the foot, in the foot frame (``ft_l``/``ft_r``, N). The ground
load on a foot is then N = −F_z + m_foot g (the foot's own weight is carried by the shin when it swings; the
foot's acceleration and tilt are neglected, errors of a few N against loads of hundreds). Contact switches with
hysteresis and a debounce, so that sensor noise and a chattering heel make no false events:

* touchdown: N > ``on_fraction`` · m g for ``debounce`` consecutive ticks;
* lift-off: N < ``off_fraction`` · m g for ``debounce`` consecutive ticks.

The thresholds are fractions of the robot's weight, so the same settings serve every model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from humanoid_push_envs.core.constants import GRAVITY
from humanoid_push_envs.core.errors import ConfigError, check_range

SIDES = ("left", "right")


@dataclass(frozen=True)
class ContactDetectorConfig:
    on_fraction: float = 0.10  # touchdown above this load (fraction of m g)
    off_fraction: float = 0.04  # lift-off below this load (fraction of m g)
    debounce: int = 2  # consecutive control ticks

    def __post_init__(self) -> None:
        check_range("off_fraction", self.off_fraction, 0.0, 1.0, lo_open=True)
        check_range("on_fraction", self.on_fraction, self.off_fraction, 1.0, lo_open=True)
        if not isinstance(self.debounce, int) or not 1 <= self.debounce <= 100:
            raise ConfigError(f"debounce={self.debounce!r} must be an integer in [1, 100] (ticks)")


@dataclass(frozen=True)
class ContactEvents:
    """One tick's contact state: ``contact`` (left, right), the loads (N), and this tick's switches."""

    contact: tuple[bool, bool]
    load: tuple[float, float]
    touchdown: tuple[bool, bool]
    liftoff: tuple[bool, bool]

    @property
    def phase(self) -> str:
        """``"double"``, ``"left"`` / ``"right"`` (the stance foot of single support) or ``"flight"``."""
        left, right = self.contact
        return "double" if left and right else "left" if left else "right" if right else "flight"


class FootContactDetector:
    """Per-foot contact with hysteresis and debounce from the F/T sensor groups of the observation.

    Args:
        layout: the env's observation layout (``ft_l``, ``ft_r`` groups).
        total_mass: robot mass m (kg), for the thresholds.
        foot_mass: mass of one foot below the sensor (kg), whose weight the sensor reads in the air.
        cfg: thresholds and debounce.
    """

    def __init__(self, layout, total_mass: float, foot_mass: float, cfg: ContactDetectorConfig | None = None):
        self.cfg = cfg or ContactDetectorConfig()
        self._fz = [layout["ft_l"].start + 2, layout["ft_r"].start + 2]
        weight = check_range("total_mass", total_mass, 0.0, 1e4, lo_open=True) * GRAVITY
        self._foot_weight = check_range("foot_mass", foot_mass, 0.0, total_mass) * GRAVITY
        self._on, self._off = self.cfg.on_fraction * weight, self.cfg.off_fraction * weight
        self._contact = [True, True]
        self._count = [0, 0]

    @classmethod
    def from_env(cls, env, cfg: ContactDetectorConfig | None = None) -> FootContactDetector:
        u = env.unwrapped
        foot = float(u.model.body("l_foot").mass[0])
        return cls(u.obs_layout, u.total_mass, foot, cfg)

    def loads(self, obs: np.ndarray) -> tuple[float, float]:
        """Ground load on each foot (N) from one observation."""
        return (self._foot_weight - float(obs[self._fz[0]]), self._foot_weight - float(obs[self._fz[1]]))

    def reset(self, obs: np.ndarray) -> ContactEvents:
        """Start from the loads of ``obs`` (a foot is in contact when its load is above the midpoint)."""
        load = self.loads(obs)
        mid = 0.5 * (self._on + self._off)
        self._contact = [n > mid for n in load]
        self._count = [0, 0]
        return ContactEvents(tuple(self._contact), load, (False, False), (False, False))  # type: ignore[arg-type]

    def update(self, obs: np.ndarray) -> ContactEvents:
        load = self.loads(obs)
        down, up = [False, False], [False, False]
        for i, n in enumerate(load):
            switching = n < self._off if self._contact[i] else n > self._on
            self._count[i] = self._count[i] + 1 if switching else 0
            if self._count[i] >= self.cfg.debounce:
                self._contact[i] = not self._contact[i]
                self._count[i] = 0
                (down if self._contact[i] else up)[i] = True
        return ContactEvents(tuple(self._contact), load, tuple(down), tuple(up))  # type: ignore[arg-type]
