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


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """The rotation matrix of a quaternion in MuJoCo's (w, x, y, z) order; q need not be unit (normalized)."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
