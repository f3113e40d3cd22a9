"""Foot contact from the F/T sensors (the stepping controller's contact transitions)."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_push_envs.contact import ContactDetectorConfig, FootContactDetector
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.sensors import ObservationLayout
from tests.helpers.rollouts import pushed_stand_env

LAYOUT = ObservationLayout([("ft_l", 6), ("ft_r", 6)])
M, FOOT = 72.0, 1.0  # kg


def _obs(load_l: float, load_r: float) -> np.ndarray:
    o = np.zeros(12, np.float32)
    o[2], o[8] = FOOT * 9.81 - load_l, FOOT * 9.81 - load_r  # the sensor reads −(load) + foot weight
    return o


def test_hysteresis_and_debounce():
    det = FootContactDetector(LAYOUT, M, FOOT, ContactDetectorConfig(on_fraction=0.1, off_fraction=0.04, debounce=2))
    assert det.reset(_obs(350, 350)).phase == "double"
    w = M * 9.81
    ev = det.update(_obs(350, 0.03 * w))  # below the lift-off load once: not yet
    assert ev.contact == (True, True)
    ev = det.update(_obs(350, 0.03 * w))
    assert ev.contact == (True, False) and ev.liftoff == (False, True) and ev.phase == "left"
    for load in (0.07 * w, 0.07 * w, 0.07 * w):  # between the thresholds: stays in the air
        ev = det.update(_obs(350, load))
        assert ev.contact == (True, False)
    det.update(_obs(350, 0.12 * w))
    ev = det.update(_obs(350, 0.12 * w))
    assert ev.touchdown == (False, True) and ev.phase == "double"
    assert ev.load[1] == pytest.approx(0.12 * w, rel=1e-5)


def test_noise_makes_no_false_events():
    rng = np.random.default_rng(0)
    det = FootContactDetector(LAYOUT, M, FOOT)
    det.reset(_obs(350, 350))
    events = 0
    for _ in range(2000):  # 2 N noise on a loaded foot and on a swinging one
        ev = det.update(_obs(350 + 2 * rng.standard_normal(), 2 * rng.standard_normal()))
        events += sum(ev.touchdown) + sum(ev.liftoff)
    assert events == 1  # the one real lift-off of the right foot


def test_bad_settings_are_refused():
    with pytest.raises(ConfigError, match="on_fraction"):
        ContactDetectorConfig(on_fraction=0.01, off_fraction=0.05)
    with pytest.raises(ConfigError, match="debounce"):
        ContactDetectorConfig(debounce=0)


@pytest.mark.slow
def test_agrees_with_the_simulated_contacts_through_a_fall():
    """Standing, then a sideways push the ankle strategy cannot hold (a foot lifts, the robot falls): the F/T
    contact state equals the one the true ground forces give with the same thresholds on >= 97 % of ticks."""
    from hpe_baselines.wbc.standing import ankle

    env = pushed_stand_env(40.0, 90.0)
    obs, info = env.reset(seed=0)
    pol, det = ankle(env), FootContactDetector.from_env(env)
    det.reset(obs)
    weight = env.unwrapped.total_mass * 9.81
    truth = np.array([True, True])
    agree = ticks = liftoffs = 0
    for _ in range(1600):
        a, _ = pol.predict(obs)
        obs, _, term, trunc, info = env.step(a)
        ev = det.update(obs)
        fz = np.asarray(info["foot_force"])[:, 2]
        truth = np.where(truth, fz >= 0.04 * weight, fz > 0.10 * weight)  # the same hysteresis, no debounce
        agree += int(np.array_equal(ev.contact, truth))
        liftoffs += sum(ev.liftoff)
        ticks += 1
        if term or trunc:
            break
    assert liftoffs >= 1, "the push should lift a foot"
    assert ticks > 400 and agree / ticks >= 0.97, agree / ticks
