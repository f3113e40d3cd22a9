"""Motion-capture inverse kinematics (thesis 7.2.2, Eq. 7.9) and the marker clip the project ships.

A marker is a point on a robot feature (a frame and an offset in it: head, shoulders, elbows, hands). Marker IK
runs the IK of 7.2.1 with one extra row block per marker, J_i ẋ = K_mocap (X_i^mocap − X_i^IK) (Eq. 7.9), while
the feet stay where they stand, the COM stays over the middle of the feet and the joints respect their limits
(7.8): the result is a balanced reference pose per frame of the clip.

Clips are read and written as C3D, the motion-capture standard, with the ``c3d`` package (the ``mocap``
extra); units in the file are millimetres, in memory metres. The shipped clip is generated, not downloaded:
:func:`dance_clip` moves the robot's own upper body (arms flapping and swinging, torso swaying — the thesis's
"chicken dance" in spirit) and records the markers by forward kinematics, so the IK has a known answer.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from hpe_baselines.robot_model import RobotModel
from hpe_baselines.wbc.ik import FeatureTarget, IKConfig, InverseKinematics, PointTarget
from humanoid_push_envs.core.errors import ConfigError, check_range
from humanoid_push_envs.models import HumanoidDescription


def marker_set(desc: HumanoidDescription) -> dict[str, tuple[str, np.ndarray]]:
    """The markers on the robot: name -> (Pinocchio frame, offset in that frame (m))."""
    z = np.zeros(3)
    hand = np.array([0.0, 0.0, -desc.segments.forearm])
    return {"head": ("head", z), "l_shoulder": ("l_upper_arm", z), "r_shoulder": ("r_upper_arm", z),
            "l_elbow": ("l_forearm", z), "r_elbow": ("r_forearm", z), "l_hand": ("l_forearm", hand),
            "r_hand": ("r_forearm", hand), "l_hip": ("l_thigh", z), "r_hip": ("r_thigh", z)}


@dataclass
class MarkerClip:
    """Marker trajectories: ``positions`` (T, M, 3) in m, world frame, at ``rate`` Hz, columns named ``names``."""

    names: tuple[str, ...]
    positions: np.ndarray
    rate: float

    def __post_init__(self) -> None:
        self.positions = np.asarray(self.positions, dtype=float)
        if self.positions.ndim != 3 or self.positions.shape[1:] != (len(self.names), 3):
            raise ConfigError(f"positions must be (frames, {len(self.names)}, 3), got {self.positions.shape}")
        if not np.all(np.isfinite(self.positions)):
            raise ConfigError("marker positions contain NaN or inf (gaps must be filled before IK)")
        check_range("rate", self.rate, 1.0, 1e4)

    @property
    def duration(self) -> float:
        return (len(self.positions) - 1) / self.rate

    def save_c3d(self, path: str | Path) -> Path:
        """Write a C3D file (points in mm)."""
        c3d = _c3d()
        w = c3d.Writer(point_rate=float(self.rate), point_units="mm")
        for frame in self.positions:
            pts = np.zeros((len(self.names), 5), np.float32)
            pts[:, :3] = frame * 1000.0
            w.add_frames([(pts, np.zeros((0, 0), np.float32))])
        w.set_point_labels(list(self.names))
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("wb") as f:
            w.write(f)
        return path

    @classmethod
    def load_c3d(cls, path: str | Path) -> MarkerClip:
        """Read a C3D file (any point units the header names: mm or m)."""
        c3d = _c3d()
        path = Path(path)
        if not path.is_file():
            raise ConfigError(f"marker clip {path} does not exist")
        with path.open("rb") as f:
            r = c3d.Reader(f)
            names = tuple(s.strip() for s in r.point_labels)
            scale = 0.001 if r.get("POINT:UNITS").string_value.strip().lower() == "mm" else 1.0
            frames = [points[:, :3] * scale for _, points, _ in r.read_frames()]
            rate = float(r.point_rate)
        return cls(names, np.array(frames), rate)


def _c3d():
    try:
        import c3d
    except ImportError as e:
        raise ImportError("C3D marker clips need the mocap extra: pip install -e '.[mocap]'") from e
    # Marker-only files have no analog channels, which the c3d package reports as a UserWarning.
    warnings.filterwarnings("ignore", message="No analog data found in file", category=UserWarning)
    return c3d


def markers_of(desc: HumanoidDescription, q_traj: np.ndarray, rate: float) -> MarkerClip:
    """The markers of :func:`marker_set` along a robot configuration trajectory (T, nq), by forward kinematics."""
    robot = RobotModel(desc)
    m, d = robot.model, robot.model.createData()
    mset = marker_set(desc)
    frames = [(m.getFrameId(f), off) for f, off in mset.values()]
    out = np.empty((len(q_traj), len(frames), 3))
    for k, q in enumerate(q_traj):
        pin.framesForwardKinematics(m, d, q)
        for i, (f, off) in enumerate(frames):
            out[k, i] = d.oMf[f].translation + d.oMf[f].rotation @ off
    return MarkerClip(tuple(mset), out, rate)


def dance_motion(desc: HumanoidDescription, q_home: np.ndarray, seconds: float = 6.0, rate: float = 100.0,
                 beat_hz: float = 0.5) -> np.ndarray:
    """A dance of the upper body from the home configuration (Pinocchio q): shoulders flap (roll) and swing
    (pitch) out of phase, elbows bend, the torso sways in yaw, at ``beat_hz``; legs and feet stay. Returns
    (T, nq), inside the joint limits."""
    names = list(desc.joint_names)
    ranges = np.asarray(desc.joint_ranges)
    t = np.arange(int(round(seconds * rate)) + 1) / rate
    ramp = np.clip(t / 0.5, 0.0, 1.0) * np.clip((seconds - t) / 0.5, 0.0, 1.0)  # in and out of the home pose
    w = 2 * np.pi * check_range("beat_hz", beat_hz, 0.05, 5.0)  # the flapping goes at twice the beat
    flap = 0.6 * (1 - np.cos(2 * w * t)) / 2
    moves = {"l_shoulder_roll": flap, "r_shoulder_roll": -flap,
             "l_shoulder_pitch": -0.5 * np.sin(w * t), "r_shoulder_pitch": 0.5 * np.sin(w * t),
             "l_elbow": -0.5 * (1 - np.cos(w * t)), "r_elbow": -0.5 * (1 + np.cos(w * t)),
             "torso_yaw": 0.15 * np.sin(w * t / 2)}
    q = np.repeat(np.asarray(q_home, float)[None], len(t), axis=0)
    for name, delta in moves.items():
        j = names.index(name)
        q[:, 7 + j] = np.clip(q[:, 7 + j] + ramp * delta, ranges[j, 0] + 1e-3, ranges[j, 1] - 1e-3)
    return q


class MarkerIK:
    """Eq. (7.9) on the standing robot: markers tracked, feet fixed, COM over the feet, joint limits kept.

    Args:
        desc: the robot; q0: its starting configuration (Pinocchio q), whose feet (and COM) are held.
        cfg: IK settings (``weights["marker"]``, ``marker_gain`` K_mocap).
        hold_com: keep the COM over its starting point (balance); off, only the markers and feet count.
    """

    def __init__(self, desc: HumanoidDescription, q0: np.ndarray, cfg: IKConfig | None = None,
                 hold_com: bool = True):
        self.ik = InverseKinematics(desc, q0, cfg)
        f = self.ik.features()
        self.left = FeatureTarget(position=f["left"].translation, rotation=f["left"].rotation)
        self.right = FeatureTarget(position=f["right"].translation, rotation=f["right"].rotation)
        self.com = FeatureTarget(position=f["com"]) if hold_com else None
        self.mset = marker_set(desc)

    def _targets(self, names: tuple[str, ...], frame: np.ndarray) -> tuple[PointTarget, ...]:
        unknown = set(names) - set(self.mset)
        if unknown:
            raise ConfigError(f"clip has markers {sorted(unknown)} the robot does not carry; known {sorted(self.mset)}")
        return tuple(PointTarget(self.ik.model.getFrameId(self.mset[n][0]), p, self.mset[n][1])
                     for n, p in zip(names, frame))

    def track(self, clip: MarkerClip, iterations: int = 12) -> tuple[np.ndarray, dict[str, float]]:
        """Reference configurations (T, nq) for the clip, and the RMS marker error (m) of the IK per marker.

        Each frame is solved by ``iterations`` IK steps of T = 0.5 / K (K the larger of K_mocap and K_pf), each
        halving what is left of the marker error: offline, every frame converges (the real-time use of 7.2.1
        instead takes one step per control tick)."""
        check_range("iterations", iterations, 1, 1000)
        dt = 0.5 / max(self.ik.cfg.marker_gain, self.ik.cfg.gain, 1e-6)
        qs, err = [], np.zeros((len(clip.positions), len(clip.names)))
        for k, frame in enumerate(clip.positions):
            targets = self._targets(clip.names, frame)
            for _ in range(iterations):
                self.ik.step(dt, self.left, self.right, self.com, markers=targets)
            qs.append(self.ik.q.copy())
            pin.framesForwardKinematics(self.ik.model, self.ik.data, self.ik.q)
            for i, tg in enumerate(targets):
                err[k, i] = np.linalg.norm(self.ik.point(tg)[0] - tg.position)
        rms = {n: float(np.sqrt(np.mean(err[:, i] ** 2))) for i, n in enumerate(clip.names)}
        return np.array(qs), rms
