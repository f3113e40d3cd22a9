"""The gait clock the env reports: support phases and their progress, from the ankle force/torque sensors.

Walking alternates double support (both feet loaded), single support on one foot (``"left"``: only the left
foot loaded) and, if the robot ever leaves the ground, ``"flight"``. :class:`GaitTracker` runs the same F/T
contact detector as the controllers (:mod:`humanoid_push_envs.contact`, with its hysteresis and debounce) on the
noise-free sensor values, once per control step, and times the phases:

* ``support``: the current support phase; ``time_in_support`` (s) since it began;
* ``phase``: ``time_in_support`` / the duration of the last *completed* phase of the same kind (at least
  ``MIN_PHASE_DURATION`` long: shorter ones are contact chatter) — 0 at its start,
  about 1 at its expected end (it may pass 1 when a phase lasts longer than the one before); ``None`` until one
  phase of that kind has been seen from start to end (so the stance at reset never counts).

``matches(support, fraction)`` is what a phase-locked push waits for (:class:`~humanoid_push_envs.pushes.PushConfig`'s
``gait_phase``): true at the one update where ``support``'s ``phase`` reaches ``fraction``.
"""

from __future__ import annotations

from humanoid_push_envs.contact import FootContactDetector

SUPPORTS = ("double", "left", "right", "flight")
#: a completed phase shorter than this (s) is contact chatter (a foot bouncing at touchdown) and does not set the
#: expected duration of its kind
MIN_PHASE_DURATION = 0.05


class GaitTracker:
    """Support-phase clock from F/T contact (see the module docstring)."""

    def __init__(self, detector: FootContactDetector):
        self.detector = detector
        self.reset_state(0.0)

    def reset_state(self, t: float) -> None:
        self.support = "double"
        self.since = t
        self._complete = False  # the phase in progress began with a transition (not at reset)
        self.durations: dict[str, float] = {}
        self.transitions = 0
        self.contact = (True, True)
        self.now = t
        self._prev: tuple[str, float | None] = (self.support, None)  # (support, phase) one update ago

    def reset(self, sensordata, t: float) -> None:
        """Start an episode from the current sensor values at time ``t`` (s)."""
        self.reset_state(t)
        ev = self.detector.reset(sensordata)
        self.support, self.contact = ev.phase, ev.contact

    def update(self, sensordata, t: float) -> None:
        """One control step's sensor values at time ``t`` (s)."""
        ev = self.detector.update(sensordata)
        self._prev = (self.support, self.phase)
        self.now, self.contact = t, ev.contact
        if ev.phase != self.support:
            if self._complete and t - self.since >= MIN_PHASE_DURATION:
                self.durations[self.support] = t - self.since
            self.support, self.since, self._complete = ev.phase, t, True
            self.transitions += 1

    @property
    def phase(self) -> float | None:
        T = self.durations.get(self.support)
        return None if not T else (self.now - self.since) / T

    def matches(self, support: str, fraction: float) -> bool:
        """True at the update where ``support``'s ``phase`` reaches ``fraction`` (a completed phase of that kind
        seen): the phase is ``support``, ``phase`` ≥ ``fraction`` and it was below at the update before (or the
        phase began at this update). Once per phase: a push that has to wait goes to the next such phase."""
        if self.support != support or not self._complete:
            return False
        p = self.phase
        if p is None or p < fraction:
            return False
        before, p_before = self._prev
        return before != support or p_before is None or p_before < fraction

    def info(self) -> dict:
        """The ``info["gait"]`` entry (fresh containers)."""
        return {"support": self.support, "time_in_support": self.now - self.since, "phase": self.phase,
                "contact": tuple(self.contact), "transitions": self.transitions,
                "expected_duration": self.durations.get(self.support)}
