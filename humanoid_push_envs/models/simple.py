"""The simple-model parameters (thesis ch. 3-4) derived from the robot description.

One robot, one source of truth: the LIPM envs, the chapter-3 analyses, PR-MPC and the hip strategy all take
their mass, COM height, foot geometry, ω and flywheel limits from a :class:`HumanoidParams` (a preset such as
``"thesis72"``), through :func:`simple_params`. SI units; x forward, y left; support edges relative to the
ankle (mid-foot for the thesis's feet).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from humanoid_push_envs.core.constants import GRAVITY
from humanoid_push_envs.core.errors import check_range
from humanoid_push_envs.models.params import HumanoidParams, resolve_params


@dataclass(frozen=True)
class SimpleModelParams:
    """LIPM (+ flywheel) parameters. Derive them with :func:`simple_params` (no field has a default of its own:
    the numbers live in the robot description); to explore, ``simple_params("thesis72").replace(...)``.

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

    mass: float
    com_height: float
    foot_front: float
    foot_back: float
    foot_width: float
    stance_width: float
    flywheel_inertia: float
    tau_max: float
    theta_max: float
    gravity: float = GRAVITY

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

    def replace(self, **changes: Any) -> SimpleModelParams:
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_robot(cls, params: HumanoidParams) -> SimpleModelParams:
        """The lumped model of a generated humanoid: its mass and home-pose COM height, its feet about the ankle,
        its stance width, the flywheel limits it declares (``params.flywheel_*``), standard gravity."""
        com_height = params.com_height
        if com_height is None:  # explicit segment lengths: the height they give
            from humanoid_push_envs.models.builder import describe

            com_height = float(describe(params).home_com[2])
        return cls(mass=params.total_mass, com_height=com_height, foot_front=params.ankle_to_toe,
                   foot_back=-params.ankle_to_heel, foot_width=params.foot_width, stance_width=params.stance_width,
                   flywheel_inertia=params.flywheel_inertia, tau_max=params.flywheel_torque_limit,
                   theta_max=params.flywheel_angle_limit, gravity=GRAVITY)


@functools.lru_cache(maxsize=64)
def _derived(params: HumanoidParams) -> SimpleModelParams:
    return SimpleModelParams.from_robot(params)


def simple_params(model: str | HumanoidParams | SimpleModelParams | Mapping[str, Any] = "primus") -> SimpleModelParams:
    """The simple-model parameters of ``model``: the env's ``model`` keyword (a preset name, a
    :class:`HumanoidParams` or a dict of its fields), or a :class:`SimpleModelParams` taken as it is."""
    if isinstance(model, SimpleModelParams):
        return model
    return _derived(resolve_params(model))
