"""The true support polygon of axis-aligned rectangular feet, point-in-polygon and projection onto it."""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import ConvexHull


def support_polygon(feet, half_length: float, half_width: float) -> np.ndarray:
    """Counter-clockwise vertices of the convex hull of the feet in contact (each an (x, y) centre)."""
    corners = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float) * [half_length, half_width]
    pts = np.vstack([np.asarray(f, float)[:2] + corners for f in feet])
    if len(feet) == 1:
        return pts
    hull = ConvexHull(pts)
    return pts[hull.vertices]  # scipy orders 2-D hull vertices counter-clockwise


def signed_distance(poly: np.ndarray, p) -> float:
    """Distance from p to the polygon's boundary, negative inside (m)."""
    p = np.asarray(p, float)[:2]
    a, b = poly, np.roll(poly, -1, axis=0)
    e = b - a
    s = np.clip(np.einsum("ij,ij->i", p - a, e) / np.einsum("ij,ij->i", e, e), 0.0, 1.0)
    d = np.min(np.linalg.norm(a + s[:, None] * e - p, axis=1))
    cross = e[:, 0] * (p[1] - a[:, 1]) - e[:, 1] * (p[0] - a[:, 0])
    return float(-d if np.all(cross >= -1e-12) else d)


def project(poly: np.ndarray, p) -> np.ndarray:
    """The closest point of the (filled) polygon to p."""
    p = np.asarray(p, float)[:2]
    if signed_distance(poly, p) <= 0:
        return p.copy()
    a, b = poly, np.roll(poly, -1, axis=0)
    e = b - a
    s = np.clip(np.einsum("ij,ij->i", p - a, e) / np.einsum("ij,ij->i", e, e), 0.0, 1.0)
    q = a + s[:, None] * e
    return q[np.argmin(np.linalg.norm(q - p, axis=1))]


def double_support_strip(a, b, half_length: float, half_width: float) -> tuple[np.ndarray, float] | None:
    """The angled edges of the double-support polygon of feet centred at a and b: (n, h) with the polygon
    = bounding box ∩ {z : |n·(z − b)| ≤ h}, n ⊥ (a − b) a unit vector and h = Δx|n_x| + Δy|n_y| the foot's
    support function (Eq. 4.29-4.31 with the exact half-width). None when a − b is axis-aligned (the box
    alone is exact)."""
    dx, dy = float(a[0]) - float(b[0]), float(a[1]) - float(b[1])  # plain floats: this runs every PR-MPC solve
    C = math.hypot(dx, dy)
    if C < 1e-9 or min(abs(dx), abs(dy)) < 1e-9 * max(C, 1.0):
        return None
    nx, ny = dy / C, -dx / C
    return np.array([nx, ny]), half_length * abs(nx) + half_width * abs(ny)
