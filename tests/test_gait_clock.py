"""The env's F/T gait clock and phase-locked pushes (the walking issue's push timing)."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from hpe_baselines.wbc.standing import ankle
from humanoid_push_envs.contact import ContactDetectorConfig, FootContactDetector
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.evaluation.protocol import PushScenario, SuccessRule, run_trial
from humanoid_push_envs.gait import MIN_PHASE_DURATION, GaitTracker
from humanoid_push_envs.pushes import PushConfig, PushScheduler, parse_gait_phase
from humanoid_push_envs.sensors import ObservationLayout

LAYOUT = ObservationLayout([("ft_l", 6), ("ft_r", 6)])
M, FOOT, G = 72.0, 1.0, 9.81
DT = 0.0025


def _data(load_l: float, load_r: float) -> np.ndarray:
    o = np.zeros(12)
    o[2], o[8] = FOOT * G - load_l, FOOT * G - load_r
    return o


def _tracker() -> GaitTracker:
    return GaitTracker(FootContactDetector(LAYOUT, M, FOOT, ContactDetectorConfig(debounce=1)))


def _run(tr: GaitTracker, t: float, seconds: float, loads) -> float:
    for _ in range(round(seconds / DT)):
        t += DT
        tr.update(_data(*loads), t)
    return t


def test_phases_durations_and_chatter():
    w = M * G
    tr = _tracker()
    tr.reset(_data(w / 2, w / 2), 0.0)
    t = _run(tr, 0.0, 0.5, (w / 2, w / 2))
    assert tr.support == "double" and tr.phase is None  # the stance at reset is never a completed phase
    t = _run(tr, t, 0.25, (w, 0.0))  # left single support, 0.25 s
    assert tr.support == "left" and tr.phase is None  # none completed yet
    t = _run(tr, t, 0.1, (w / 2, w / 2))
    t = _run(tr, t, 0.25, (0.0, w))
    t = _run(tr, t, 0.1, (w / 2, w / 2))
    assert tr.durations["left"] == pytest.approx(0.25, abs=1.5 * DT)
    assert tr.durations["double"] == pytest.approx(0.1, abs=1.5 * DT)
    t = _run(tr, t, 0.02, (w, 0.0))  # a bounce: shorter than MIN_PHASE_DURATION
    t = _run(tr, t, 0.1, (w / 2, w / 2))
    assert 0.02 < MIN_PHASE_DURATION and tr.durations["left"] == pytest.approx(0.25, abs=1.5 * DT)
    fired = []
    for _ in range(round(0.3 / DT)):  # a left single support: matches fires once, where the phase reaches 0.5
        t += DT
        tr.update(_data(w, 0.0), t)
        if tr.matches("left", 0.5):
            fired.append(tr.phase)
    assert len(fired) == 1 and 0.5 <= fired[0] < 0.5 + 1.01 * DT / 0.25
    assert not tr.matches("right", 0.0) and tr.info()["support"] == "left"
    assert tr.info()["expected_duration"] == pytest.approx(0.25, abs=1.5 * DT)


def test_gait_phase_parsing_and_errors():
    assert parse_gait_phase("left:0.5") == ("left", 0.5)
    assert parse_gait_phase(("double", 0)) == ("double", 0.0)
    assert PushConfig(gait_phase="right:0.25").gait_phase == ("right", 0.25)
    for bad in ("left", "walk:0.5", "left:1.0", "left:-0.1", ("left",), 3):
        with pytest.raises(ConfigError, match="gait_phase"):
            parse_gait_phase(bad)
    with pytest.raises(ConfigError, match="gait_phase"):
        PushScenario(env_id="HumanoidPush/LIPM-v0", gait_phase="left:0.5")
    with pytest.raises(ConfigError, match="criterion"):
        SuccessRule(criterion="walking")


def test_a_closed_gate_holds_the_push_and_it_starts_when_opened():
    s = PushScheduler(PushConfig(impulse_range=(10, 10), first_time=0.0, duration=0.1), 10.0)
    s.reset()
    rng = np.random.default_rng(0)
    s.gate = False
    assert s.force(0.0, 0.01, lambda: 0.0, rng) == (None, None)
    s.gate = True
    f, _ = s.force(0.5, 0.01, lambda: 0.0, rng)
    assert f is not None and s.state(f, np.zeros(3))["start_time"] == 0.5
    total = 0.01 * np.linalg.norm(f)
    t = 0.51
    while s.active:
        f, _ = s.force(t, 0.01, lambda: 0.0, rng)
        total += 0.01 * np.linalg.norm(f)
        t += 0.01
    assert total == pytest.approx(10.0, rel=1e-9) and s.history[0].start_time == 0.5


def test_a_standing_robot_never_gets_a_single_support_push():
    """A phase-locked push on a robot that never leaves double support is reported, not silently skipped."""
    sc = PushScenario(env_id="HumanoidPush/Stand-v0", env_kwargs={"model": "thesis72"}, settle_time=0.2,
                      gait_phase="left:0.5")
    rec = run_trial(sc, ankle, 5.0, 0.0, 0,
                    SuccessRule(recovery_window=0.2))
    assert rec.reason == "push_not_applied" and not rec.success and "left:0.5" in rec.detail


def test_info_reports_the_gait_clock():
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72", push={"enabled": False})
    _, info = env.reset(seed=0)
    g = info["gait"]
    assert g["support"] == "double" and g["phase"] is None and g["contact"] == (True, True)
    _, _, _, _, info = env.step(np.zeros(env.action_space.shape, np.float32))
    assert math.isclose(info["gait"]["time_in_support"], info["time"])
