"""Which support phase each prediction knot is in, and which footholds are known or still to be chosen.

Relative to *now* the foothold sequence is ``seq = [a, b, v1, …, vK]``: ``a`` is the foot that swings next
(its current position), ``b`` the current stance foot, and v1…vK the K footsteps still to be placed, as QP
variables (v1 replaces a, v2 replaces b, …). With K = 0 both feet are known and stay put. A region centre is
a linear combination of ``seq`` (a row of coefficients, length K + 2), so every COP constraint and goal is
linear in the QP variables (4.24-4.28).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hpe_baselines.mpc.config import PRMPCConfig

_EPS = 1e-9


@dataclass(frozen=True)
class PhaseKey:
    """Lookup key of the discretized phase (4.3.4): K footsteps left, in the shift phase or not, and the time
    left in the current phase quantized to ``phase_resolution``."""

    remaining_steps: int
    in_shift: bool
    time_left_bins: int


@dataclass(frozen=True)
class Timeline:
    """Phase layout of the horizon for one :class:`PhaseKey`.

    Attributes:
        key: the lookup key.
        knot_region: per knot k = 1..N, ``"exact"`` (double support on the two known feet, box plus angled
            edges, 4.29-4.34) or ``"box"`` (a ±Δ box around ``knot_center[k]``).
        knot_center: (N, K + 2) coefficients of the region centre over ``seq``.
        goal: (K + 2,) coefficients of the COM goal ½(seq[K] + seq[K+1]) (Eq. 4.18).
        touchdowns: times from now of the K touchdowns (s).
        side: +1 if v_i is a left foot, −1 if right.
    """

    key: PhaseKey
    knot_region: tuple[str, ...]
    knot_center: np.ndarray
    goal: np.ndarray
    touchdowns: np.ndarray
    side: np.ndarray

    @property
    def K(self) -> int:
        return self.key.remaining_steps


def locate(cfg: PRMPCConfig, elapsed: float) -> tuple[PhaseKey, str]:
    """The phase key at ``elapsed`` seconds after the start of the manoeuvre (t = 0: start of the shift), and
    the foot that swings next (``"left"``/``"right"``; after the last touchdown, the one that swung last).
    """
    M = cfg.n_steps
    res = cfg.phase_resolution
    if M == 0:
        return PhaseKey(0, False, 0), cfg.first_swing
    other = {"left": "right", "right": "left"}
    if elapsed < cfg.shift_time - _EPS:
        left = cfg.shift_time - elapsed
        return PhaseKey(M, True, max(1, round(left / res))), cfg.first_swing
    done = min(M, int(math.floor((elapsed - cfg.shift_time + _EPS) / cfg.step_time)))
    swing = cfg.first_swing if done % 2 == 0 else other[cfg.first_swing]
    if done >= M:
        return PhaseKey(0, False, 0), swing
    left = cfg.shift_time + (done + 1) * cfg.step_time - elapsed
    return PhaseKey(M - done, False, max(1, round(left / res))), swing


def first_interval(cfg: PRMPCConfig, key: PhaseKey) -> float:
    """Length of the first prediction step: the time to the next multiple of dt on the manoeuvre clock, so
    that every phase boundary (a multiple of dt, as the config enforces) falls on a knot."""
    if key.remaining_steps == 0:
        return cfg.dt
    left = key.time_left_bins * cfg.phase_resolution
    r = left - np.floor(left / cfg.dt + _EPS) * cfg.dt
    return cfg.dt if r < _EPS else float(r)


def knot_times(cfg: PRMPCConfig, key: PhaseKey) -> np.ndarray:
    """Times of knots 0..N from now (s)."""
    return np.concatenate([[0.0], first_interval(cfg, key) + cfg.dt * np.arange(cfg.horizon_steps)])


def build_timeline(cfg: PRMPCConfig, key: PhaseKey, swing: str) -> Timeline:
    """Assign every knot of the horizon to a support region (knot times from :func:`knot_times`)."""
    N, K = cfg.horizon_steps, key.remaining_steps
    ncoef = K + 2
    left = key.time_left_bins * cfg.phase_resolution
    if K == 0:
        ends = []
    else:
        ends = [left + j * cfg.step_time for j in range(K + (1 if key.in_shift else 0))]
        if key.in_shift:  # the shift phase, then K single-support phases
            touchdowns = np.array(ends[1:])
        else:
            touchdowns = np.array(ends)
    if K == 0:
        touchdowns = np.zeros(0)
    regions, centers = [], np.zeros((N, ncoef))

    def unit(i):
        e = np.zeros(ncoef)
        e[i] = 1.0
        return e

    final = 0.5 * (unit(K) + unit(K + 1))
    times = knot_times(cfg, key)
    for k in range(1, N + 1):
        t = times[k]
        phase = sum(t > e + _EPS for e in ends)  # number of phase ends passed
        if K == 0:
            regions.append("exact")
            centers[k - 1] = 0.5 * (unit(0) + unit(1))
            continue
        if key.in_shift:
            phase -= 1  # -1: shift, 0..K-1: single support on seq[1 + j], K: final double support
        if phase < 0:
            regions.append("exact")
            centers[k - 1] = 0.5 * (unit(0) + unit(1))
        elif phase < K:
            regions.append("box")
            centers[k - 1] = unit(1 + phase)
        else:
            regions.append("box")
            centers[k - 1] = final
    first = 1.0 if swing == "left" else -1.0
    side = np.array([first * (-1) ** i for i in range(K)])
    return Timeline(key, tuple(regions), centers, final, touchdowns, side)
