"""Parameters of the simple balance models (thesis ch. 3). SI units; x forward, y left; support edges
relative to the ankle (mid-foot for the thesis's feet)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from humanoid_push_envs.errors import ConfigError, check_range


@dataclass(frozen=True)
class SimpleModelParams:
    """LIPM (+ flywheel) parameters.

    Attributes:
        mass: total mass m (kg).
        com_height: constant COM height z0 (m).
        foot_front: front edge of the support δ⁺ (m, > 0), from the ankle.
        foot_back: back edge δ⁻ (m, < 0), from the ankle.
        foot_width: width of one foot (m), for the lateral support.
        stance_width: distance between the feet centres W (m).
        flywheel_inertia: I (kg·m²), the upper body as a flywheel.
        tau_max: flywheel torque limit τ_max (N·m).
        theta_max: flywheel angle limit θ_max (rad).
        gravity: g (m/s²).
    """

    mass: float = 72.0
    com_height: float = 1.0
    foot_front: float = 0.1
    foot_back: float = -0.1
    foot_width: float = 0.1
    stance_width: float = 0.25
    flywheel_inertia: float = 4.0
    tau_max: float = 40.0
    theta_max: float = 0.5
    gravity: float = 9.81

    def __post_init__(self) -> None:
        check_range("mass", self.mass, 0.0, 1e4, lo_open=True)
        check_range("com_height", self.com_height, 0.0, 10.0, lo_open=True)
        check_range("foot_front", self.foot_front, 0.0, 2.0, lo_open=True)
        check_range("foot_back", self.foot_back, -2.0, 0.0, hi_open=True)
        check_range("foot_width", self.foot_width, 0.0, 2.0, lo_open=True)
        check_range("stance_width", self.stance_width, 0.0, 5.0)
        check_range("flywheel_inertia", self.flywheel_inertia, 0.0, 1e4, lo_open=True)
        check_range("tau_max", self.tau_max, 0.0, 1e5)
        check_range("theta_max", self.theta_max, 0.0, math.pi)
        check_range("gravity", self.gravity, 0.0, 100.0, lo_open=True)

    @property
    def omega(self) -> float:
        """Natural frequency ω = √(g / z0) (1/s)."""
        return math.sqrt(self.gravity / self.com_height)

    def replace(self, **changes) -> "SimpleModelParams":
        return dataclasses.replace(self, **changes)


#: Table 4.1: 72 kg, COM 1.0 m, 0.1 m from mid-foot to toe, τ_max = 40 N·m, I = 4.0 kg·m², θ_max = 0.5 rad;
#: feet 0.2 x 0.1 m, 0.25 m apart (Fig. 4.9).
THESIS72 = SimpleModelParams()

PRESETS = {"thesis72": THESIS72}


def resolve(value) -> SimpleModelParams:
    """A preset name, a :class:`SimpleModelParams`, or a dict of its fields."""
    if isinstance(value, SimpleModelParams):
        return value
    if isinstance(value, str):
        if value not in PRESETS:
            raise ConfigError(f"params={value!r} is not a preset; choose one of {sorted(PRESETS)}")
        return PRESETS[value]
    if isinstance(value, dict):
        from humanoid_push_envs.errors import config_from_value

        return config_from_value(SimpleModelParams, value, "params")
    raise ConfigError(f"params must be a preset name, SimpleModelParams or dict, got {type(value).__name__}")
