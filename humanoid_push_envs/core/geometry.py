"""Small 3-vector helpers used in hot paths (envs and controllers alike)."""

from __future__ import annotations

import numpy as np


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b over the last axis of 3-vectors (broadcasting); several times faster than ``np.cross`` on tiny arrays."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0), axis=-1)


def skew(p: np.ndarray) -> np.ndarray:
    """The 3 x 3 cross-product matrix [p]ₓ, so that [p]ₓ v = p × v."""
    return np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])

