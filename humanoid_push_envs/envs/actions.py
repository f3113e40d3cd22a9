"""One rule for actions, shared by every env and wrapper of the project (MuJoCo, simple-model, residual).

An action is array-like of real numbers with exactly the action space's shape: a NumPy array, a list, a
torch tensor (taken through ``.detach().cpu().numpy()``, never NumPy's deprecated ``__array__`` path), a
scalar only for a one-element space. Complex numbers, NaN and inf are refused with an :class:`ActionError`
(MuJoCo would silently zero every control); values beyond [-1, 1] are clipped and reported.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from humanoid_push_envs.core.errors import ActionError


def _as_array(action: Any) -> np.ndarray:
    if type(action) is np.ndarray:
        return action
    if hasattr(action, "detach") and hasattr(action, "numpy"):  # a torch tensor, without importing torch
        return np.asarray(action.detach().cpu().numpy())
    try:
        return np.asarray(action)
    except (TypeError, ValueError) as e:
        raise ActionError(f"action must be an array of numbers, got {type(action).__name__} ({e})") from None


def validate_action(action: Any, shape: tuple[int, ...], names: Sequence[str] | None = None,
                    low: float = -1.0, high: float = 1.0) -> tuple[np.ndarray, bool]:
    """The action as a fresh float64 array clipped to [low, high], and whether clipping changed it.

    Raises :class:`ActionError` for a wrong shape (a scalar counts as shape ``()``), complex or non-numeric
    entries, and NaN or inf (naming the offending joints when ``names`` are given).
    """
    raw = _as_array(action)
    if raw.shape != tuple(shape):
        raise ActionError(f"action has shape {raw.shape}; expected {tuple(shape)}"
                          + (f" for the joints {list(names)}" if names is not None else ""))
    if raw.dtype.kind not in "biuf":
        what = "complex" if raw.dtype.kind == "c" else f"of dtype {raw.dtype}"
        raise ActionError(f"action must be real numbers, got {what} values")
    if raw.dtype.kind == "f" and raw.ndim == 1 and raw.size:  # the common case, in plain floats (faster on ~20)
        vals = raw.tolist()
        # A finite sum means every entry is finite (one inf or NaN makes the sum inf or NaN; an overflowing sum of
        # huge finite values only sends them down the general path, which decides exactly).
        if math.isfinite(sum(vals)) and low <= min(vals) and max(vals) <= high:
            return raw.astype(np.float64), False  # always a copy: the caller's array is never aliased or changed
    a = raw.astype(np.float64)  # always a copy: the caller's array is never aliased or changed
    lo, hi = (float(a.min()), float(a.max())) if a.size else (0.0, 0.0)  # NaN and inf propagate through both
    if not (math.isfinite(lo) and math.isfinite(hi)):
        bad_idx = np.flatnonzero(~np.isfinite(a)).tolist()
        where = f"for joints {[names[i] for i in bad_idx]}" if names is not None else f"at indices {bad_idx}"
        raise ActionError(f"action contains NaN or inf {where}; MuJoCo would silently zero every control, "
                          "so the step was refused")
    if lo < low or hi > high:
        np.clip(a, low, high, out=a)
        return a, True
    return a, False
