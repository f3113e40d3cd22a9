"""Typed parameter set of the generated humanoid, and its presets.

Frames: the robot faces +x, +y is its left, +z is up. Joint angles follow the right-hand rule about the
joint axis in the parent frame at the zero pose (legs straight, arms down). Units: m, kg, rad, N·m,
kg·m², N·m·s/rad.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field

from humanoid_push_envs.core.errors import ConfigError, check_keys, check_range, check_vector, config_from_value

#: Actuated joint kinds, in the order the builder creates them on each side.
LEG_KINDS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
TORSO_KINDS = ("torso_yaw", "torso_pitch", "torso_roll")
ARM_KINDS = ("shoulder_pitch", "shoulder_roll", "elbow")
JOINT_KINDS = LEG_KINDS + TORSO_KINDS + ARM_KINDS
#: Kinds whose range is mirrored (lo, hi) -> (-hi, -lo) on the right side.
MIRRORED_KINDS = frozenset({"hip_yaw", "hip_roll", "ankle_roll", "shoulder_roll"})


#: Largest joint torque limit accepted (N·m): several times a large hydraulic humanoid's strongest joint.
MAX_JOINT_TORQUE = 2000.0


@dataclass(frozen=True)
class JointSpec:
    """One joint kind. ``range`` is the left side's (rad); right-side roll and yaw ranges are mirrored."""

    range: tuple[float, float]
    torque_limit: float  # N·m
    armature: float = 0.05  # kg·m², reflected actuator inertia
    damping: float = 1.0  # N·m·s/rad, viscous joint damping

    def __post_init__(self) -> None:
        lo, hi = check_vector("JointSpec.range", self.range, 2, "rad")
        if not lo < hi:
            raise ConfigError(f"JointSpec.range={self.range!r} must satisfy lo < hi")
        object.__setattr__(self, "range", (lo, hi))
        # Physical bounds: beyond them MuJoCo's integration blows up on the first step (a 1e9 N·m limit did).
        check_range("JointSpec.torque_limit", self.torque_limit, 0.0, MAX_JOINT_TORQUE, lo_open=True)
        check_range("JointSpec.armature", self.armature, 0.0, 10.0)
        check_range("JointSpec.damping", self.damping, 0.0, 1e3)


DEFAULT_JOINTS: Mapping[str, JointSpec] = {
    "hip_yaw": JointSpec((-0.6, 0.6), 100.0),
    "hip_roll": JointSpec((-0.35, 0.6), 200.0),
    "hip_pitch": JointSpec((-1.8, 0.5), 200.0),
    "knee": JointSpec((0.0, 2.3), 200.0),
    "ankle_pitch": JointSpec((-0.7, 0.7), 150.0),
    "ankle_roll": JointSpec((-0.4, 0.4), 80.0),
    "torso_yaw": JointSpec((-0.6, 0.6), 150.0),
    "torso_pitch": JointSpec((-0.3, 0.8), 150.0),
    "torso_roll": JointSpec((-0.4, 0.4), 150.0),
    "shoulder_pitch": JointSpec((-2.5, 1.0), 60.0, armature=0.02, damping=0.5),
    "shoulder_roll": JointSpec((-0.2, 2.0), 60.0, armature=0.02, damping=0.5),
    "elbow": JointSpec((-2.2, 0.0), 40.0, armature=0.02, damping=0.5),
}


@dataclass(frozen=True)
class SegmentLengths:
    """Explicit segment lengths (m). When given, they replace the Winter ratios scaled to a body height."""

    ankle_height: float
    shank: float
    thigh: float
    pelvis: float
    torso: float
    head: float
    upper_arm: float
    forearm: float
    shoulder_width: float

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            check_range(f"SegmentLengths.{f.name}", getattr(self, f.name), 0.0, 3.0, lo_open=True)


@dataclass(frozen=True)
class HumanoidParams:
    """Parameters of the generated humanoid.

    Either ``segment_lengths`` is ``None`` and the body height is solved so that the standing COM height
    at the home pose equals ``com_height``, or explicit lengths are given and ``com_height`` must be
    ``None`` (it is then whatever those lengths give) or agree with them to 1 cm.
    """

    name: str = "custom"
    total_mass: float = 95.0  # kg
    com_height: float | None = 0.95  # m, above the sole, at the home pose
    foot_length: float = 0.22  # m, heel to toe
    foot_width: float = 0.12  # m
    ankle_to_toe: float = 0.10  # m, horizontal distance from the ankle joint to the toe
    stance_width: float = 0.25  # m, lateral distance between the ankle joint centres
    knee_bend: float = 0.4  # rad, knee angle of the home pose (hip and ankle pitch take -knee_bend/2)
    foot_friction: float = 1.0  # Coulomb coefficient, foot against floor
    # The upper body seen as a flywheel by the simple models (3.2.3, Table 4.1): inertia about the hip (kg·m²),
    # torque limit (N·m) and angle limit (rad). They shape no MuJoCo body; the hip strategy plans with them.
    flywheel_inertia: float = 4.0
    flywheel_torque_limit: float = 40.0
    flywheel_angle_limit: float = 0.5
    segment_lengths: SegmentLengths | None = None
    joints: Mapping[str, JointSpec] = field(default_factory=lambda: dict(DEFAULT_JOINTS))

    def __post_init__(self) -> None:
        if isinstance(self.segment_lengths, Mapping):  # the plain (JSON/YAML) form
            object.__setattr__(self, "segment_lengths",
                               config_from_value(SegmentLengths, self.segment_lengths, "model.segment_lengths"))
        elif self.segment_lengths is not None and not isinstance(self.segment_lengths, SegmentLengths):
            raise ConfigError(f"model.segment_lengths must be a SegmentLengths or a dict of its fields, got "
                              f"{type(self.segment_lengths).__name__}")
        if not isinstance(self.joints, Mapping):
            raise ConfigError(f"model.joints must map joint kinds to JointSpec or dicts, got "
                              f"{type(self.joints).__name__}")
        check_range("total_mass", self.total_mass, 1.0, 500.0)
        if self.com_height is None and self.segment_lengths is None:
            raise ConfigError("com_height may be None only when segment_lengths are given")
        if self.com_height is not None:
            check_range("com_height", self.com_height, 0.2, 2.5)
        check_range("foot_length", self.foot_length, 0.05, 0.6)
        check_range("foot_width", self.foot_width, 0.03, 0.4)
        check_range("ankle_to_toe", self.ankle_to_toe, 0.0, self.foot_length, lo_open=True, hi_open=True)
        check_range("stance_width", self.stance_width, self.foot_width, 1.0)
        check_range("knee_bend", self.knee_bend, 0.0, 1.5)
        check_range("foot_friction", self.foot_friction, 0.05, 5.0)
        check_range("flywheel_inertia", self.flywheel_inertia, 0.0, 1e3, lo_open=True)
        check_range("flywheel_torque_limit", self.flywheel_torque_limit, 0.0, 1e4)
        check_range("flywheel_angle_limit", self.flywheel_angle_limit, 0.0, 3.1416)
        unknown = set(self.joints) - set(JOINT_KINDS)
        if unknown:
            raise ConfigError(f"joints has unknown kinds {sorted(unknown)}; allowed {list(JOINT_KINDS)}")
        merged = {**DEFAULT_JOINTS}
        for kind, spec in self.joints.items():
            if isinstance(spec, Mapping):  # the plain form; unset fields keep the default joint's values
                base = dataclasses.asdict(DEFAULT_JOINTS[kind])
                check_keys(f"model.joints[{kind!r}]", spec, base)
                spec = JointSpec(**{**base, **spec})
            if not isinstance(spec, JointSpec):
                raise ConfigError(f"model.joints[{kind!r}] must be a JointSpec or a dict of its fields, got "
                                  f"{type(spec).__name__}")
            merged[kind] = spec
        # Stored as a sorted tuple so that the dataclass stays hashable (the builder caches on it).
        object.__setattr__(self, "joints", _FrozenJoints(merged))
        a = self.knee_bend / 2
        for kind, q in (("knee", self.knee_bend), ("hip_pitch", -a), ("ankle_pitch", -a)):
            lo, hi = merged[kind].range
            if not lo <= q <= hi:
                raise ConfigError(f"knee_bend={self.knee_bend} puts {kind} at {q:.3f} rad outside its range "
                                  f"[{lo}, {hi}]")

    @property
    def ankle_to_heel(self) -> float:
        """Horizontal distance from the ankle joint to the heel (m)."""
        return self.foot_length - self.ankle_to_toe

    def replace(self, **changes) -> HumanoidParams:
        """A copy with ``changes`` applied (validated again)."""
        return dataclasses.replace(self, **changes)


class _FrozenJoints(dict):
    """A read-only, hashable joint table."""

    def __hash__(self) -> int:  # type: ignore[override]
        return hash(tuple(sorted(self.items())))

    def _readonly(self, *args, **kwargs):
        raise TypeError("HumanoidParams.joints is read-only; use params.replace(joints={...})")

    __setitem__ = __delitem__ = update = pop = popitem = clear = setdefault = _readonly

    def __reduce__(self):
        return (_FrozenJoints, (dict(self),))


#: Sarcos-Primus-like robot (thesis 1.6, Table 8.1 note 5): 95 kg, COM about 0.95 m, 0.10 m ankle to toe.
PRIMUS = HumanoidParams(name="primus", total_mass=95.0, com_height=0.95, foot_length=0.22, foot_width=0.12,
                        ankle_to_toe=0.10, stance_width=0.25)

#: The thesis's simulated robot (Tables 4.1, 8.1): 72 kg, COM 1.0 m, feet 0.20 x 0.10 m with the ankle at
#: mid-foot (0.10 m to the toe), 0.25 m between the feet as in Fig. 4.9; the flywheel of Table 4.1
#: (I = 4.0 kg·m², τ_max = 40 N·m, θ_max = 0.5 rad) is the default.
THESIS72 = HumanoidParams(name="thesis72", total_mass=72.0, com_height=1.0, foot_length=0.20, foot_width=0.10,
                          ankle_to_toe=0.10, stance_width=0.25)

PRESETS: Mapping[str, HumanoidParams] = {"primus": PRIMUS, "thesis72": THESIS72}


def resolve_params(model: str | HumanoidParams | Mapping) -> HumanoidParams:
    """Turn the env's ``model`` keyword (a preset name, a parameter set, or a dict of fields) into params."""
    if isinstance(model, HumanoidParams):
        return model
    if isinstance(model, str):
        if model not in PRESETS:
            raise ConfigError(f"model={model!r} is not a preset; choose one of {sorted(PRESETS)} "
                              "or pass a HumanoidParams")
        return PRESETS[model]
    if isinstance(model, Mapping):
        return config_from_value(HumanoidParams, dict(model), "model")
    raise ConfigError(f"model must be a preset name, HumanoidParams or dict, got {type(model).__name__}")
