"""Generate the humanoid's MJCF from a :class:`HumanoidParams` with MuJoCo's ``MjSpec``.

Why ``MjSpec`` rather than ``dm_control.mjcf``: it ships with the pinned ``mujoco`` (a core dependency,
while dm-control is an optional extra), it compiles straight to an ``MjModel`` without an XML round trip,
and ``MjSpec.to_xml`` gives the canonical MJCF that Pinocchio parses, so the controller's model and the
simulated one come from one source.

Kinematic tree (frames: x forward, y left, z up at the zero pose)::

    pelvis (free joint "root", IMU site)
    ├── torso (torso_yaw z, torso_pitch y, torso_roll x)  ── head (welded)
    │   ├── l/r_upper_arm (shoulder_pitch y, shoulder_roll x) ── l/r_forearm (elbow y)
    └── l/r_thigh (hip_yaw z, hip_roll x, hip_pitch y) ── l/r_shank (knee y)
            └── l/r_foot (ankle_pitch y, ankle_roll x; box sole; F/T site at the ankle)

The hip lateral offset is half the stance width, so the legs are vertical at the zero pose.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import mujoco
import numpy as np

from humanoid_push_envs.core.constants import GRAVITY
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.models import anthropometry as anth
from humanoid_push_envs.models.params import (
    ARM_KINDS,
    LEG_KINDS,
    MIRRORED_KINDS,
    TORSO_KINDS,
    HumanoidParams,
    SegmentLengths,
)

_AXES = {"yaw": (0, 0, 1), "roll": (1, 0, 0), "pitch": (0, 1, 0), "knee": (0, 1, 0), "elbow": (0, 1, 0)}
_BODY_GEOM = dict(contype=2, conaffinity=1, condim=3)  # collides with the floor only, never with itself
_G = mujoco.mjtGeom
_S = mujoco.mjtSensor
_O = mujoco.mjtObj

#: Home-pose angles besides the legs (left side; right roll angles mirrored).
_HOME_ARMS = {"shoulder_pitch": 0.0, "shoulder_roll": 0.15, "elbow": -0.3}


@dataclass(frozen=True)
class HumanoidDescription:
    """Everything the envs and controllers need to know about a generated model.

    ``joint_names`` is the actuated order, which is also the order of actions, of ``qpos[7:]`` and of
    ``qvel[6:]``. ``sensor_slices`` index ``MjData.sensordata``.
    """

    params: HumanoidParams
    segments: SegmentLengths
    xml: str
    joint_names: tuple[str, ...]
    torque_limits: np.ndarray  # (n,) N·m
    joint_ranges: np.ndarray  # (n, 2) rad
    home_qpos: np.ndarray  # (nq,)
    total_mass: float  # kg
    home_com: np.ndarray  # (3,) m, COM at the home pose
    foot_bodies: tuple[str, str]  # (left, right)
    sensor_slices: dict[str, slice]

    @property
    def gravity(self) -> float:
        """g (m/s²) of the generated model (its ``opt.gravity`` is (0, 0, -g))."""
        return GRAVITY

    def make_model(self) -> mujoco.MjModel:
        """Compile a fresh ``MjModel`` (each env owns its own)."""
        return mujoco.MjModel.from_xml_string(self.xml)


def _joint_range(kind: str, side: str, params: HumanoidParams) -> tuple[float, float]:
    lo, hi = params.joints[kind].range
    return (-hi, -lo) if side == "r" and kind in MIRRORED_KINDS else (lo, hi)


def segments_for_height(height: float) -> SegmentLengths:
    """Winter's length ratios scaled to a body height (m)."""
    return SegmentLengths(**{k: v * height for k, v in anth.LENGTH_RATIO.items()})


def _box_inertia(m: float, sx: float, sy: float, sz: float) -> list[float]:
    return [m * (sy**2 + sz**2) / 12, m * (sx**2 + sz**2) / 12, m * (sx**2 + sy**2) / 12]


def _limb_inertia(m: float, length: float, kind: str, radius: float) -> list[float]:
    it = m * (anth.GYRATION_RATIO[kind] * length) ** 2
    return [it, it, 0.5 * m * radius**2]


def _add_joint(body, name: str, kind: str, side: str, params: HumanoidParams, names: list, ranges: list,
               limits: list) -> None:
    spec = params.joints[kind]
    axis_key = kind.split("_")[-1] if "_" in kind else kind
    rng = _joint_range(kind, side, params)
    body.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(_AXES[axis_key]), range=list(rng),
                   limited=mujoco.mjtLimited.mjLIMITED_TRUE, armature=spec.armature, damping=spec.damping)
    names.append(name)
    ranges.append(rng)
    limits.append(spec.torque_limit)


def _add_limb(parent, pos: list, side: str, parts, M: float, H: float, joint_args: tuple):
    """A chain of capsule segments hanging along -z; ``parts`` is ((segment, length, joint kinds), ...).

    Returns the last segment and the position of its distal joint, for what hangs below it.
    """
    for part, length, kinds in parts:
        m = anth.MASS_RATIO[part] * M
        rad = anth.RADIUS_RATIO[part] * H
        b = parent.add_body(name=f"{side}_{part}", pos=pos, mass=m, explicitinertial=True,
                            ipos=[0, 0, -anth.COM_RATIO[part] * length], inertia=_limb_inertia(m, length, part, rad))
        for kind in kinds:
            _add_joint(b, f"{side}_{kind}", kind, side, *joint_args)
        b.add_geom(name=f"{side}_{part}", type=_G.mjGEOM_CAPSULE, fromto=[0, 0, -rad, 0, 0, -length + rad],
                   size=[rad, 0, 0], rgba=[0.6, 0.6, 0.65, 1], **_BODY_GEOM)
        parent, pos = b, [0, 0, -length]
    return parent, pos


def _build_spec(params: HumanoidParams, seg: SegmentLengths, H: float) -> tuple[mujoco.MjSpec, dict]:
    """Build the spec; ``H`` (body-height scale, m) sizes the limb radii and the trunk boxes."""
    M = params.total_mass
    mr = anth.MASS_RATIO
    s = mujoco.MjSpec()
    s.modelname = f"humanoid_{params.name}"
    s.compiler.degree = False  # every angle here is in radians (MjSpec defaults to degrees, like MJCF)
    s.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    s.option.gravity = [0.0, 0.0, -GRAVITY]
    s.add_texture(name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
                  rgb1=[0.25, 0.3, 0.35], rgb2=[0.35, 0.4, 0.45], width=256, height=256)
    s.add_material(name="grid", textures=["", "grid"], texrepeat=[8, 8], reflectance=0.1)
    s.visual.headlight.ambient = [0.35, 0.35, 0.35]
    s.visual.headlight.diffuse = [0.6, 0.6, 0.6]
    s.worldbody.add_light(pos=[0, 0, 4], dir=[0, 0, -1], diffuse=[0.6, 0.6, 0.6])
    s.worldbody.add_geom(name="floor", type=_G.mjGEOM_PLANE, size=[20, 20, 0.1], material="grid",
                         contype=1, conaffinity=2, condim=3, friction=[params.foot_friction, 0.005, 0.0001])
    names: list[str] = []
    ranges: list[tuple[float, float]] = []
    limits: list[float] = []
    joint_args = (params, names, ranges, limits)

    pelvis_w = params.stance_width + 0.08 * H
    pelvis = s.worldbody.add_body(name="pelvis", mass=mr["pelvis"] * M, ipos=[0, 0, 0], explicitinertial=True,
                                  inertia=_box_inertia(mr["pelvis"] * M, 0.12 * H, pelvis_w, seg.pelvis))
    pelvis.add_freejoint(name="root")
    pelvis.add_geom(name="pelvis", type=_G.mjGEOM_BOX, size=[0.06 * H, pelvis_w / 2, seg.pelvis / 2],
                    rgba=[0.55, 0.55, 0.6, 1], **_BODY_GEOM)
    pelvis.add_site(name="imu", pos=[0, 0, 0], size=[0.01, 0.01, 0.01])
    pelvis.add_camera(name="track", mode=mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM, pos=[0.3, -3.2, 0.4],
                      xyaxes=[1, 0, 0, 0, 0.2, 1])

    # Torso, head and arms.
    torso_m = mr["torso"] * M
    torso_w = 0.9 * seg.shoulder_width
    torso = pelvis.add_body(name="torso", pos=[0, 0, seg.pelvis / 2], mass=torso_m, explicitinertial=True,
                            ipos=[0, 0, anth.COM_RATIO["torso"] * seg.torso],
                            inertia=_box_inertia(torso_m, 0.14 * H, torso_w, seg.torso))
    for kind in TORSO_KINDS:
        _add_joint(torso, kind, kind, "c", *joint_args)
    torso.add_geom(name="torso", type=_G.mjGEOM_BOX, size=[0.07 * H, torso_w / 2, seg.torso / 2],
                   pos=[0, 0, seg.torso / 2], rgba=[0.45, 0.5, 0.7, 1], **_BODY_GEOM)
    torso.add_site(name="torso_mid", pos=[0, 0, seg.torso / 2], size=[0.01, 0.01, 0.01])
    head_r = 0.065 * H
    head_m = mr["head"] * M
    head = torso.add_body(name="head", pos=[0, 0, seg.torso + seg.head - head_r], mass=head_m, ipos=[0, 0, 0],
                          explicitinertial=True, inertia=[0.4 * head_m * head_r**2] * 3)
    head.add_geom(name="head", type=_G.mjGEOM_SPHERE, size=[head_r, 0, 0], rgba=[0.8, 0.7, 0.6, 1], **_BODY_GEOM)
    arm_parts = (("upper_arm", seg.upper_arm, ARM_KINDS[:2]), ("forearm", seg.forearm, ARM_KINDS[2:]))
    for side, sign in (("l", 1.0), ("r", -1.0)):
        _add_limb(torso, [0, sign * seg.shoulder_width / 2, seg.torso], side, arm_parts, M, H, joint_args)

    # Legs.
    foot_m = mr["foot"] * M
    foot_cx = (params.ankle_to_toe - params.ankle_to_heel) / 2
    for side, sign in (("l", 1.0), ("r", -1.0)):
        leg_parts = (("thigh", seg.thigh, LEG_KINDS[:3]), ("shank", seg.shank, LEG_KINDS[3:4]))
        parent, pos = _add_limb(pelvis, [0, sign * params.stance_width / 2, -seg.pelvis / 2], side, leg_parts, M, H,
                                joint_args)
        foot = parent.add_body(name=f"{side}_foot", pos=pos, mass=foot_m, explicitinertial=True,
                               ipos=[foot_cx, 0, -seg.ankle_height / 2],
                               inertia=_box_inertia(foot_m, params.foot_length, params.foot_width, seg.ankle_height))
        for kind in LEG_KINDS[4:]:
            _add_joint(foot, f"{side}_{kind}", kind, side, *joint_args)
        foot.add_geom(name=f"{side}_foot", type=_G.mjGEOM_BOX, pos=[foot_cx, 0, -seg.ankle_height / 2],
                      size=[params.foot_length / 2, params.foot_width / 2, seg.ankle_height / 2],
                      rgba=[0.3, 0.3, 0.35, 1], contype=2, conaffinity=1, condim=3,
                      friction=[params.foot_friction, 0.005, 0.0001])
        foot.add_site(name=f"{side}_ft", pos=[0, 0, 0], size=[0.01, 0.01, 0.01])
        foot.add_site(name=f"{side}_sole", pos=[foot_cx, 0, -seg.ankle_height], size=[0.01, 0.01, 0.01])

    # Actuators: one torque motor per joint, ctrl in N·m.
    for name, lim in zip(names, limits):
        a = s.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        a.set_to_motor()
        a.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        a.ctrlrange = [-lim, lim]

    # Sensors, in the order of the observation groups (see humanoid_push_envs.sensors).
    slices: dict[str, slice] = {}
    cursor = 0

    def add(group: str, items: list[tuple[str, int, int, str]]) -> None:
        nonlocal cursor
        start = cursor
        for sname, stype, otype, oname in items:
            s.add_sensor(name=sname, type=stype, objtype=otype, objname=oname)
        cursor += sum(_SENSOR_DIM[t] for _, t, _, _ in items)
        slices[group] = slice(start, cursor)

    add("joint_pos", [(f"{n}_pos", _S.mjSENS_JOINTPOS, _O.mjOBJ_JOINT, n) for n in names])
    add("joint_vel", [(f"{n}_vel", _S.mjSENS_JOINTVEL, _O.mjOBJ_JOINT, n) for n in names])
    add("joint_torque", [(f"{n}_load", _S.mjSENS_JOINTACTFRC, _O.mjOBJ_JOINT, n) for n in names])
    add("imu_quat", [("imu_quat", _S.mjSENS_FRAMEQUAT, _O.mjOBJ_SITE, "imu")])
    add("imu_gyro", [("imu_gyro", _S.mjSENS_GYRO, _O.mjOBJ_SITE, "imu")])
    add("imu_accel", [("imu_accel", _S.mjSENS_ACCELEROMETER, _O.mjOBJ_SITE, "imu")])
    for side in ("l", "r"):
        add(f"ft_{side}", [(f"{side}_ft_force", _S.mjSENS_FORCE, _O.mjOBJ_SITE, f"{side}_ft"),
                           (f"{side}_ft_torque", _S.mjSENS_TORQUE, _O.mjOBJ_SITE, f"{side}_ft")])
    # Privileged (never in the observation): whole-robot COM, its velocity, and angular momentum about it.
    add("com_pos", [("com_pos", _S.mjSENS_SUBTREECOM, _O.mjOBJ_BODY, "pelvis")])
    add("com_vel", [("com_vel", _S.mjSENS_SUBTREELINVEL, _O.mjOBJ_BODY, "pelvis")])
    add("angmom", [("angmom", _S.mjSENS_SUBTREEANGMOM, _O.mjOBJ_BODY, "pelvis")])

    # Home keyframe: knees bent, feet flat with the soles on z = 0 and the ankles at x = 0.
    a = params.knee_bend / 2
    home = {"knee": params.knee_bend, "hip_pitch": -a, "ankle_pitch": -a, **_HOME_ARMS}
    joint_q = []
    for n in names:
        side, kind = (n[0], n[2:]) if n[:2] in ("l_", "r_") else ("c", n)
        q = home.get(kind, 0.0)
        joint_q.append(-q if side == "r" and kind in MIRRORED_KINDS else q)
    z = seg.ankle_height + (seg.thigh + seg.shank) * np.cos(a) + seg.pelvis / 2
    x = -(seg.thigh - seg.shank) * np.sin(a)
    home_qpos = np.array([x, 0.0, z, 1, 0, 0, 0, *joint_q])
    s.add_key(name="home", qpos=home_qpos.tolist())
    info = dict(names=tuple(names), ranges=np.array(ranges), limits=np.array(limits), home_qpos=home_qpos,
                slices=slices)
    return s, info


_SENSOR_DIM = {_S.mjSENS_JOINTPOS: 1, _S.mjSENS_JOINTVEL: 1, _S.mjSENS_JOINTACTFRC: 1, _S.mjSENS_FRAMEQUAT: 4,
               _S.mjSENS_GYRO: 3, _S.mjSENS_ACCELEROMETER: 3, _S.mjSENS_FORCE: 3, _S.mjSENS_TORQUE: 3,
               _S.mjSENS_SUBTREECOM: 3, _S.mjSENS_SUBTREELINVEL: 3, _S.mjSENS_SUBTREEANGMOM: 3}


def _home_com(spec: mujoco.MjSpec, home_qpos: np.ndarray) -> tuple[np.ndarray, float]:
    model = spec.compile()
    data = mujoco.MjData(model)
    data.qpos[:] = home_qpos
    mujoco.mj_forward(model, data)
    pelvis = model.body("pelvis").id
    return data.subtree_com[pelvis].copy(), float(model.body_subtreemass[pelvis])


def _settle_on_floor(spec: mujoco.MjSpec, home_qpos: np.ndarray) -> np.ndarray:
    """Shift the pelvis height so that the lower sole of the XML-compiled model is exactly at z = 0."""
    model = mujoco.MjModel.from_xml_string(spec.to_xml())
    data = mujoco.MjData(model)
    data.qpos[:] = home_qpos
    mujoco.mj_kinematics(model, data)
    qpos = home_qpos.copy()
    qpos[2] -= min(data.site("l_sole").xpos[2], data.site("r_sole").xpos[2])
    return qpos


@functools.lru_cache(maxsize=32)
def describe(params: HumanoidParams) -> HumanoidDescription:
    """Generate (and cache) the model for ``params``.

    With Winter ratios, every length scales with the body height H, so the home COM height is linear in
    H: one build at H = 1 gives the ratio and H = com_height / ratio hits the target exactly.
    """
    if params.segment_lengths is None:
        spec1, info1 = _build_spec(params, segments_for_height(1.0), 1.0)
        ratio = _home_com(spec1, info1["home_qpos"])[0][2]
        height = float(params.com_height or 0.0) / ratio  # com_height is set on this branch
        seg = segments_for_height(height)
    else:
        seg = params.segment_lengths
        height = seg.thigh / anth.LENGTH_RATIO["thigh"]
    spec, info = _build_spec(params, seg, height)
    home_qpos = _settle_on_floor(spec, info["home_qpos"])
    spec.keys[0].qpos = home_qpos.tolist()
    xml = spec.to_xml()
    com, mass = _home_com(mujoco.MjSpec.from_string(xml), home_qpos)
    if params.segment_lengths is not None and params.com_height is not None:
        if abs(com[2] - params.com_height) > 0.01:
            raise ConfigError(f"com_height={params.com_height} disagrees with segment_lengths, which give "
                              f"{com[2]:.3f} m; pass com_height=None or matching lengths")
    return HumanoidDescription(
        params=params, segments=seg, xml=xml, joint_names=info["names"],
        torque_limits=info["limits"], joint_ranges=info["ranges"], home_qpos=home_qpos,
        total_mass=mass, home_com=com, foot_bodies=("l_foot", "r_foot"), sensor_slices=info["slices"])
