"""Pickling of the MuJoCo envs: rebuild the model from its description, restore the full integration state.

``MjModel``/``MjData`` and the objects holding views into them are not pickled; the env's description, settings,
push scheduler, gait clock, generator and actuator state are, and :meth:`PicklableSim.__setstate__` rebuilds the
simulation (``_build_sim``) and restores MuJoCo's integration state bitwise.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np


class PicklableSim:
    """Mixin of :class:`~humanoid_push_envs.envs.base.HumanoidPushEnv` (which provides ``_build_sim``)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    _actuator: Any
    _push: Any
    _gait: Any
    push_history: list
    _build_sim: Callable[[], None]  # the env's: builds model, data, physics, sensors and actuator

    def __getstate__(self):
        state = {k: v for k, v in self.__dict__.items()
                 if k not in ("model", "data", "physics", "_renderer", "_sensors", "_actuator", "_warning_view",
                              "_opt")}
        state["_mj_state"] = self._get_mj_state()
        skip = getattr(self._actuator, "TRANSIENT", ())  # views into this MjData: rebuilt after unpickling
        state["_actuator_state"] = {k: v for k, v in self._actuator.__dict__.items() if k not in skip}
        return state

    def __setstate__(self, state):
        mj_state = state.pop("_mj_state")
        actuator_state = state.pop("_actuator_state")
        self.__dict__.update(state)
        self._build_sim_keep_push()
        self._actuator.__dict__.update(actuator_state)
        mujoco.mj_setState(self.model, self.data, mj_state, mujoco.mjtState.mjSTATE_INTEGRATION)
        mujoco.mj_forward(self.model, self.data)

    def _get_mj_state(self) -> np.ndarray:
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        out = np.empty(mujoco.mj_stateSize(self.model, spec))
        mujoco.mj_getState(self.model, self.data, out, spec)
        return out

    def _build_sim_keep_push(self) -> None:
        push, gait = self._push, self._gait
        self._build_sim()
        self._push, self._gait = push, gait
        self.push_history = push.history
