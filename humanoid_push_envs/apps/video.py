"""Offscreen videos of an episode: the robot from the tracking camera, the push drawn as an arrow while it acts,
and the COM (blue), COP (red) and capture point (green) marked on the ground.

Rendering uses MuJoCo's own renderer on the env's model and data (set ``MUJOCO_GL=egl`` on a machine without a
display; :func:`gl_available` says whether a context can be made); writing uses imageio with its ffmpeg plugin
(the ``video`` extra). Use a :class:`VideoRecorder` as the ``observer`` of
:func:`humanoid_push_envs.evaluation.protocol.run_trial` or call it after every ``env.step``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, cast

import mujoco
import numpy as np

#: Newtons per metre of the drawn push arrow.
ARROW_SCALE = 1.0 / 400.0
MARKERS = {"com_pos": (0.1, 0.3, 1.0, 1.0), "cop": (1.0, 0.2, 0.2, 1.0), "capture_point": (0.1, 0.8, 0.2, 1.0)}


def gl_available() -> bool:
    """Whether an offscreen OpenGL context can be made here (MUJOCO_GL defaults to EGL when unset)."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    try:
        m = mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>")
        mujoco.Renderer(m, 16, 16).close()
        return True
    except Exception:  # no display, no EGL/OSMesa: the caller skips or says so
        return False


class VideoRecorder:
    """Frames of one HumanoidPush MuJoCo env at ``fps`` (the env's control steps decimated).

    Args:
        env: the env (wrapped or not) whose ``model``/``data`` are rendered.
        fps: frames per second of the video; one frame every round(1 / (fps · control_dt)) steps.
        width, height: pixels.
    """

    def __init__(self, env, fps: float = 50.0, width: int = 640, height: int = 480):
        os.environ.setdefault("MUJOCO_GL", "egl")
        u: Any = env.unwrapped
        if not hasattr(u, "model") or not hasattr(u, "data"):
            raise ValueError("VideoRecorder renders the MuJoCo envs (Stand-v0, Walk-v0), not the simple models")
        self.model, self.data = u.model, u.data
        self.every = max(1, round(1.0 / (fps * u.control_dt)))
        self.fps = 1.0 / (self.every * u.control_dt)
        self.renderer = mujoco.Renderer(self.model, height, width)
        self.frames: list[np.ndarray] = []
        self._tick = 0

    def __call__(self, env, info: dict) -> None:
        if self._tick % self.every == 0:
            self.frames.append(self.frame(info))
        self._tick += 1

    def frame(self, info: dict) -> np.ndarray:
        """One RGB frame (height, width, 3) of the current state with the push and the balance markers."""
        r = self.renderer
        r.update_scene(self.data, camera="track")
        scn = r.scene
        for key, rgba in MARKERS.items():
            if key in info:
                p = np.zeros(3)
                p[:2] = np.asarray(info[key])[:2]
                self._geom(scn, mujoco.mjtGeom.mjGEOM_CYLINDER, [0.04, 0.04, 0.003], p + [0, 0, 0.006], rgba)
        push = info.get("push", {})
        if push.get("active"):
            f = np.asarray(push["force"], dtype=float)
            start = np.asarray(push["point"], dtype=float)
            if np.linalg.norm(f) > 0:
                g = self._geom(scn, mujoco.mjtGeom.mjGEOM_ARROW, [0.02, 0.02, 0.1], start, (1.0, 0.6, 0.0, 1.0))
                if g is not None:
                    mujoco.mjv_connector(g, mujoco.mjtGeom.mjGEOM_ARROW, 0.02, start - f * ARROW_SCALE, start)
        return r.render().copy()

    @staticmethod
    def _geom(scn, kind, size, pos, rgba):
        if scn.ngeom >= scn.maxgeom:
            return None
        g = scn.geoms[scn.ngeom]
        mujoco.mjv_initGeom(g, kind, np.asarray(size, float), np.asarray(pos, float), np.eye(3).ravel(),
                            np.asarray(rgba, np.float32))
        scn.ngeom += 1
        return g

    def save(self, path: str | Path) -> Path:
        """Write the frames as a video (the ``video`` extra: imageio + imageio-ffmpeg)."""
        try:
            import imageio.v2 as imageio
        except ImportError as e:
            raise RuntimeError("writing videos needs the video extra: pip install -e '.[video]'") from e
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with imageio.get_writer(path, fps=self.fps, macro_block_size=1) as writer:  # an ffmpeg Writer
            ffmpeg_writer = cast(Any, writer)  # typed as the generic writer by some imageio versions, not others
            for frame in self.frames:
                ffmpeg_writer.append_data(frame)
        return path

    def close(self) -> None:
        self.renderer.close()


class LazyVideoRecorder:
    """An observer that makes its :class:`VideoRecorder` on the first step (for code that creates the env
    itself, such as ``run_trial``); ``recorder`` is None until then."""

    def __init__(self, fps: float = 50.0, width: int = 640, height: int = 480):
        self.fps, self.width, self.height = fps, width, height
        self.recorder: VideoRecorder | None = None

    def __call__(self, env, info: dict) -> None:
        if self.recorder is None:
            self.recorder = VideoRecorder(env, self.fps, self.width, self.height)
        self.recorder(env, info)
