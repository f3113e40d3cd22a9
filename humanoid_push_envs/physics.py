"""Named physics accessors (dm_control style): the privileged truth about the simulated robot.

All quantities are in the world frame (x forward at reset, z up, ground at z = 0), SI units. They read a
``MjData`` that has been forwarded: position/velocity quantities describe the current state, contact
wrenches the last physics step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import mujoco
import numpy as np

from humanoid_push_envs.core.capture import capture_point, lipm_omega
from humanoid_push_envs.core.geometry import cross
from humanoid_push_envs.models.builder import HumanoidDescription

SIDES = ("l", "r")


@dataclass(slots=True)
class PhysicsSnapshot:
    """The privileged truth of one instant, as fresh arrays (never views of ``MjData``); world frame, SI units.

    The tasks compute their reward terms and falls from it; :meth:`as_info` gives the env's ``info`` entries.
    """

    com_pos: np.ndarray  # (3,) m, robot COM
    com_vel: np.ndarray  # (3,) m/s
    cop: np.ndarray  # (2,) m, total COP on the ground (see RobotPhysics.cop)
    capture_point: np.ndarray  # (2,) m, ξ = x + ẋ/ω with ω = √(g / z_com), Eq. (3.13)
    foot_pos: np.ndarray  # (2, 3) m, sole centres, left first
    foot_quat: np.ndarray  # (2, 4) foot orientations, w x y z
    foot_contact: np.ndarray  # (2,) bool, normal force above the contact threshold
    foot_force: np.ndarray  # (2, 3) N, ground reaction force on each foot
    foot_cop: np.ndarray  # (2, 2) m, per-foot COP (the sole centre when out of contact)
    torso_tilt: float  # rad, torso z axis against the vertical

    def as_info(self) -> dict:
        """The snapshot as ``info`` entries (a new dict; the arrays are the snapshot's own)."""
        return {name: getattr(self, name) for name in SNAPSHOT_FIELDS}


#: The ``info`` keys that :class:`PhysicsSnapshot` fills, in order.
SNAPSHOT_FIELDS = tuple(f.name for f in fields(PhysicsSnapshot))


class StepState:
    """The current state in plain Python floats, what the tasks' rewards and the fall rule read (both info levels).

    World frame, SI units: ``com`` (x, y, z) m and ``com_vel`` m/s (the robot COM), ``capture_point`` (x, y) m
    (ξ = x + ẋ/ω, ω = √(g/z), Eq. 3.13), ``soles`` ((x, y, z) left, right) m, ``torso_tilt`` rad,
    ``pelvis_height`` m; :meth:`heading` and ``foot_contact`` (left, right: normal force above the contact
    threshold) are computed on first use. Valid until the next physics step. On a few numbers plain floats are
    several times cheaper than numpy, and the env builds one of these every control step.
    """

    __slots__ = ("_contact", "_p", "capture_point", "com", "com_vel", "pelvis_height", "soles", "torso_tilt")

    def __init__(self, physics: RobotPhysics):
        self._p = p = physics
        sd = p._sd
        self.com = x, y, z = sd[p._com].tolist()
        self.com_vel = vx, vy, _ = sd[p._comvel].tolist()
        omega = lipm_omega(z, p.gravity)
        self.capture_point = (capture_point(x, vx, omega), capture_point(y, vy, omega))
        self.soles = (p._site[p._ls].tolist(), p._site[p._rs].tolist())
        self.torso_tilt = p.torso_tilt()
        self.pelvis_height = float(p._xpos[p.pelvis, 2])
        self._contact: list[bool] | None = None

    def heading(self) -> float:
        """Pelvis yaw (rad), as :meth:`RobotPhysics.heading`."""
        return self._p.heading()

    def capture_offset(self) -> tuple[float, float]:
        """(x, y) m, the capture point minus the midpoint of the soles (world frame): the standing balance error."""
        (lx, ly, _), (rx, ry, _) = self.soles
        return self.capture_point[0] - 0.5 * (lx + rx), self.capture_point[1] - 0.5 * (ly + ry)

    @property
    def foot_contact(self) -> list[bool]:
        """(left, right): each foot's normal force above the contact threshold (as the snapshot's)."""
        if self._contact is None:
            self._contact = self._p.contact_flags()
        return self._contact


class RobotPhysics:
    """Accessors over one env's ``(model, data)``; indices are resolved once."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, desc: HumanoidDescription,
                 contact_threshold: float = 5.0):
        self.model, self.data, self.desc = model, data, desc
        self.gravity = float(-model.opt.gravity[2])
        self.mass = desc.total_mass
        sl = desc.sensor_slices
        self._com, self._comvel, self._angmom = sl["com_pos"], sl["com_vel"], sl["angmom"]
        self.pelvis = model.body("pelvis").id
        self.torso = model.body("torso").id
        self.feet = np.array([model.body(f"{s}_foot").id for s in SIDES])
        self.soles = np.array([model.site(f"{s}_sole").id for s in SIDES])
        self._root = model.body_rootid[self.feet[0]]
        self.contact_threshold = contact_threshold  # N of normal force for "in contact"
        floor = model.geom("floor").id
        foot_geoms = {model.geom(f"{s}_foot").id for s in SIDES}
        self._floor = floor
        # The geoms whose touching the floor is no fall (the feet, the floor itself); every other one is a fall.
        self._no_fall_geoms = frozenset(foot_geoms | {floor})
        # Views into MjData, taken once: an MjData attribute access builds a new array object each time,
        # which costs more than the arithmetic done with it here. The buffers never move.
        self._sd, self._cfrc, self._scom = data.sensordata, data.cfrc_ext, data.subtree_com
        self._site, self._xquat, self._xmat, self._xpos = data.site_xpos, data.xquat, data.xmat, data.xpos
        self._lf, self._rf = (int(b) for b in self.feet)
        self._ls, self._rs = (int(b) for b in self.soles)

    # --- whole-body -----------------------------------------------------------------------------
    def com_position(self) -> np.ndarray:
        """Robot COM (m)."""
        return self.data.sensordata[self._com].copy()

    def com_velocity(self) -> np.ndarray:
        """Robot COM velocity (m/s)."""
        return self.data.sensordata[self._comvel].copy()

    def angular_momentum(self) -> np.ndarray:
        """Angular momentum about the COM (kg·m²/s)."""
        return self.data.sensordata[self._angmom].copy()

    def capture_point(self, com: np.ndarray, com_vel: np.ndarray) -> np.ndarray:
        """Instantaneous capture point ξ = x + ẋ/ω, ω = √(g/z) (thesis Eq. 3.13), on the ground (x, y)."""
        return capture_point(com, com_vel, gravity=self.gravity)

    def heading(self) -> float:
        """Pelvis yaw (rad): angle of its x axis projected on the ground."""
        r = self._xmat[self.pelvis]
        return math.atan2(r[3], r[0])

    def torso_tilt(self) -> float:
        """Angle between the torso's z axis and the world vertical (rad)."""
        c = float(self._xmat[self.torso, 8])  # the torso z axis's vertical component, clipped to acos's domain
        return math.acos((c if c < 1.0 else 1.0) if c > -1.0 else -1.0)  # (conditionals: cheaper than min/max)

    def pelvis_height(self) -> float:
        """Pelvis origin height above the ground (m)."""
        return float(self._xpos[self.pelvis, 2])

    # --- feet -----------------------------------------------------------------------------------
    def foot_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Sole-centre positions (2, 3) and foot orientations as w, x, y, z quaternions (2, 4), left first."""
        return self.data.site_xpos[self.soles], self.data.xquat[self.feet]

    def _wrench_scalars(self) -> tuple[list, list, list]:
        """Per foot [F_x, F_y, F_z] (N) and [M_x, M_y] about the world origin (N·m), as Python floats.

        From ``cfrc_ext`` (the external wrench on each body about its tree's COM c): M_o = M_c + c × F.
        Scalar arithmetic: on 2 x 6 numbers it is several times faster than numpy.
        """
        cx, cy, cz = self._scom[self._root].tolist()
        cfrc = self._cfrc
        forces, moments = [], []
        for b in (self._lf, self._rf):
            nx, ny, _nz, fx, fy, fz = cfrc[b].tolist()
            forces.append([fx, fy, fz])
            moments.append([nx + cy * fz - cz * fy, ny + cz * fx - cx * fz])
        return forces, moments, [self._site[self._ls].tolist(), self._site[self._rs].tolist()]

    def foot_wrenches(self) -> tuple[np.ndarray, np.ndarray]:
        """Ground reaction on each foot: forces (2, 3) N and horizontal moments about the world origin (2, 2) N·m."""
        forces, moments, _ = self._wrench_scalars()
        return np.array(forces), np.array(moments)

    def foot_wrench(self, side: str) -> tuple[np.ndarray, np.ndarray]:
        """One foot's ground reaction force (N) and moment about its sole centre (N·m), world frame."""
        i = SIDES.index(side)
        ext = self.data.cfrc_ext[self.feet[i]]
        force = ext[3:].copy()
        lever = self.data.site_xpos[self.soles[i]] - self.data.subtree_com[self._root]
        return force, ext[:3] - cross(lever, force)

    def contact_flags(self) -> list[bool]:
        """(left, right): each foot's ground normal force (``cfrc_ext``'s F_z) above ``contact_threshold``, the
        rule of :meth:`_cop_scalars` without the COP arithmetic."""
        c, th = self._cfrc, self.contact_threshold
        return [float(c[self._lf, 5]) > th, float(c[self._rf, 5]) > th]

    def _cop_scalars(self, forces: list, moments: list, soles: list) -> tuple[list, list, list]:
        """Total COP, per-foot COPs and contact flags on the ground plane z = 0 (see :meth:`cop`)."""
        foot_cop, contact = [], []
        sx = sy = sw = 0.0
        for (fx, fy, fz), (mx, my), sole in zip(forces, moments, soles):
            on = fz > self.contact_threshold
            p = [-my / fz, mx / fz] if on else sole[:2]
            if on:
                sx += p[0] * fz
                sy += p[1] * fz
                sw += fz
            foot_cop.append(p)
            contact.append(on)
        if sw > 0:
            cop = [sx / sw, sy / sw]
        else:
            cop = [0.5 * (soles[0][0] + soles[1][0]), 0.5 * (soles[0][1] + soles[1][1])]
        return cop, foot_cop, contact

    def cop(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Total COP (2,), per-foot COPs (2, 2) and contact flags (2,) on the ground plane z = 0.

        Per foot p = (-M_y / F_z, M_x / F_z) from the moment about the origin; the total COP is the
        F_z-weighted mean over feet in contact (thesis Eq. 6.33, with true rather than sensed wrenches). A
        foot out of contact reports its sole centre; with no contact at all the total COP is the mean of
        the sole centres, so nothing is ever NaN.
        """
        cop, foot_cop, contact = self._cop_scalars(*self._wrench_scalars())
        return np.array(cop), np.array(foot_cop), np.array(contact)

    def _capture_point_xy(self, com: np.ndarray, com_vel: np.ndarray) -> np.ndarray:
        """ξ = x + ẋ/ω on the ground (2,), Eq. (3.13), in scalar arithmetic."""
        x, y, z = com.tolist()
        omega = lipm_omega(z, self.gravity)
        vx, vy, _ = com_vel.tolist()
        return np.array((capture_point(x, vx, omega), capture_point(y, vy, omega)))

    def snapshot(self) -> PhysicsSnapshot:
        """All privileged quantities of the current state, as fresh arrays (see the env's ``info``)."""
        sd = self._sd
        com, com_vel = sd[self._com].copy(), sd[self._comvel].copy()  # never alias simulator memory
        cop, foot_cop, contact = self._cop_scalars(*self._wrench_scalars())
        return PhysicsSnapshot(com, com_vel, np.array(cop), self._capture_point_xy(com, com_vel),
                               self._site[self.soles], self._xquat[self.feet], np.array(contact),
                               self._cfrc[self.feet, 3:], np.array(foot_cop), self.torso_tilt())

    def step_state(self) -> StepState:
        """The current state in plain floats for rewards and falls (:class:`StepState`), valid for one step."""
        return StepState(self)

    def fall_contact(self) -> bool:
        """True when a non-foot geom touches the floor."""
        d = self.data
        if d.ncon == 0:
            return False
        # The robot's geoms collide with the floor only, so every contact has the floor on one side; a set test
        # on the contacts' geom ids as Python ints is cheaper than numpy on the few (~8) contacts of a stance.
        return not self._no_fall_geoms.issuperset(d.contact.geom.ravel().tolist())
