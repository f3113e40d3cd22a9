"""Counting the steps of a trial: a foot that lifts off and lands somewhere else.

A touchdown alone is not a step: a rocking or chattering foot re-makes contact many times where it was. A step
is counted when a foot leaves the ground and lands at least :data:`STEP_MIN_DISTANCE` (horizontally) from
where it lifted off. MuJoCo envs report ``foot_contact`` and ``foot_pos`` in ``info``; the stepping LIPM env
reports ``swing_foot`` and ``feet``.
"""

from __future__ import annotations

import math
from typing import Any

#: Horizontal distance (m) between lift-off and touchdown above which a foot's landing counts as a step. Larger
#: than the few millimetres a rocking foot slides, smaller than any deliberate step.
STEP_MIN_DISTANCE = 0.02


class StepCounter:
    """Feed it every step's ``info``; :attr:`count` is the number of steps so far."""

    def __init__(self, min_distance: float = STEP_MIN_DISTANCE):
        self.min_distance = min_distance
        self.count = 0
        self._contact: list[bool] | None = None
        self._liftoff: dict[int, tuple[float, ...]] = {}
        self._last_feet: list[tuple[float, ...]] = []

    def update(self, info: dict[str, Any]) -> None:
        if "foot_contact" in info and "foot_pos" in info:
            contact = [bool(c) for c in info["foot_contact"]]
            feet = [tuple(float(v) for v in p[:2]) for p in info["foot_pos"]]
        elif "swing_foot" in info and "feet" in info:
            swing = {"left": 0, "right": 1}.get(info["swing_foot"])
            contact = [swing != 0, swing != 1]
            feet = [tuple(float(v) for v in p[:2]) for p in info["feet"]]
        else:
            return
        prev, last = self._contact, self._last_feet
        self._contact, self._last_feet = contact, feet
        if prev is None:
            return
        for i, (was, now) in enumerate(zip(prev, contact)):
            if was and not now:  # lift-off: where the foot last stood
                self._liftoff[i] = last[i]
            elif now and not was and i in self._liftoff:
                x0, y0 = self._liftoff.pop(i)
                if math.hypot(feet[i][0] - x0, feet[i][1] - y0) >= self.min_distance:
                    self.count += 1
