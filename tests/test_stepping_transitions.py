"""The stepping policy's contact transitions and swing: touchdown from the F/T sensors (early, late, a contact read
with the foot in the air), the swing re-targeted when a re-plan moves the footstep."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hpe_baselines.stepping.config import SteppingConfig
from hpe_baselines.stepping.policy import SIDES, SteppingPolicy
from hpe_baselines.stepping.support import lowest_corner
from hpe_baselines.wbc.swing import SwingTrajectory
from humanoid_push_envs.contact import ContactEvents
from humanoid_push_envs.core.errors import ConfigError
from tests.helpers.rollouts import pushed_stand_env, run_episode


class _ForcedContact:
    """Wraps the policy's F/T detector: from ``after`` (s since lift-off, or since the planned touchdown when
    ``late``) the swing foot's contact is reported as ``value``; before it, the opposite (early: the foot is
    reported down while still in the air; late: reported in the air although it landed)."""

    def __init__(self, pol, after: float, late: bool):
        self.pol, self.inner, self.after, self.late = pol, pol.contact, after, late
        self.lift: float | None = None

    def reset(self, obs):
        self.inner.reset(obs)

    def update(self, obs) -> ContactEvents:
        ev = self.inner.update(obs)
        p = self.pol
        if p.phase != "swing" or p.swing_foot is None:
            return ev
        self.lift = p.t if self.lift is None else self.lift
        contact = list(ev.contact)
        if self.late:
            contact[p.swing_foot] = p.t - p.t0 >= float(p.plan_.touchdown_times[0]) + self.after
        else:
            contact[p.swing_foot] = p.t - self.lift >= self.after
        return dataclasses.replace(ev, contact=tuple(contact))


@pytest.mark.parametrize("late", [False, True])
def test_touchdown_early_and_late_advances_the_plan_on_the_real_touchdown(late):
    env = pushed_stand_env(26.0, seconds=2.0)
    pol = SteppingPolicy(env)
    swing = pol.cfg.step_time  # the planned swing lasts one step time
    pol.contact = _ForcedContact(pol, 0.1 if late else 0.7 * swing, late)
    below = []

    def hook(p, info):
        if p.phase == "swing" and p.t - p.t0 > float(p.plan_.touchdown_times[0]) + 0.02:
            below.append(p.last["swing_target"][2] < p.traj.end[2] - 1e-3)

    log, _, _ = run_episode(env, pol, hook=hook)
    first = next(r for r in log if "touchdown" in r)
    if late:  # 0.1 s after the planned touchdown; meanwhile the swing target kept descending below the ground
        assert first["touchdown_error"] == pytest.approx(0.1, abs=0.01)
        assert below and all(below)
    else:  # 70 % into the swing: the plan advances at once
        assert first["touchdown_error"] == pytest.approx(-0.3 * swing, abs=0.01)
    nxt = log[log.index(first)]
    assert nxt["phase"] in ("balance", "shift")


@pytest.mark.parametrize("clearance", [None, 0.03])
def test_a_contact_read_with_the_swing_foot_in_the_air_is_not_its_touchdown(clearance):
    """The F/T sensor reads a swinging foot's own inertia as load; reported in contact from lift-off on, the foot
    lands at once (after ``touchdown_after`` of the swing) without the kinematic check, at its clearance height,
    and with it only once the lowest corner of its sole is within ``touchdown_clearance`` of the ground."""
    env = pushed_stand_env(26.0, seconds=2.0)
    pol = SteppingPolicy(env, SteppingConfig(touchdown_clearance=clearance))
    pol.contact = _ForcedContact(pol, 0.0, late=False)
    at_touchdown = []

    def hook(p, info):
        if "touchdown" in p.last:
            i = SIDES.index(p.last["touchdown"])
            d = p.stand.dyn
            at_touchdown.append((lowest_corner(d.foot_pos[i], d.foot_rot[i], p.foot_half), p.last["touchdown_error"]))

    run_episode(env, pol, hook=hook)
    height, early = at_touchdown[0]
    swing = pol.cfg.step_time
    if clearance is None:
        assert height > 0.03 and early == pytest.approx(-(1 - pol.cfg.touchdown_after) * swing, abs=0.01)
    else:
        assert height <= clearance and early > -(1 - pol.cfg.touchdown_after) * swing + 0.02
    with pytest.raises(ConfigError, match="touchdown_clearance"):
        SteppingConfig(touchdown_clearance=0.0)


def test_swing_retarget_is_smooth_and_lands_on_the_new_footstep():
    s = SwingTrajectory([0, -0.12, 0], [0.25, -0.15, 0.0], 1.0, 0.4)
    r = s.retarget(1.2, np.array([0.35, -0.2, 0.0]))
    for t in (1.2 - 1e-9, 1.2 + 1e-9):
        for a, b in zip(s.at(t), r.at(t)):
            np.testing.assert_allclose(a, b, atol=1e-6)  # position, velocity, acceleration continuous
    np.testing.assert_allclose(r.at(1.4)[0], [0.35, -0.2, 0.0], atol=1e-12)
    np.testing.assert_allclose(r.at(1.4)[1], 0.0, atol=1e-12)
    twice = r.retarget(1.3, np.array([0.3, -0.25, 0.0]))
    np.testing.assert_allclose(twice.at(1.4)[0], [0.3, -0.25, 0.0], atol=1e-12)


def _smooth(u: float) -> np.ndarray:
    return np.array([10 * u ** 3 - 15 * u ** 4 + 6 * u ** 5, 30 * u ** 2 - 60 * u ** 3 + 30 * u ** 4,
                     60 * u - 180 * u ** 2 + 120 * u ** 3])


@pytest.mark.parametrize("kind", ["quintic", "minimum_jerk"])
def test_swing_retargeted_every_tick_matches_the_sum_of_its_blends(kind):
    """A walker re-targets on every tick: the summed polynomial must equal the blends taken one by one
    (pos, vel, acc of the horizontal path), at the last retarget, between ticks, at touchdown and after; a
    retarget after touchdown changes nothing."""
    rng = np.random.default_rng(3)
    start, t0, T = np.array([0.0, -0.12, 0.0]), 1.0, 0.25
    s = SwingTrajectory(start, [0.25, -0.15, 0.0], t0, T, kind=kind)
    ends, times = [s.end], []
    for t in np.arange(t0, t0 + T + 0.05, 0.0025):
        s = s.retarget(t, s.end + np.r_[rng.normal(0.0, 0.01, 2), 0.0])
        ends.append(s.end)
        times.append(t)
        for tq in (t, t + 0.001, t0 + T, t0 + T + 0.1):
            ref = _smooth(min(max((tq - t0) / T, 0.0), 1.0)) / [1.0, T, T ** 2]
            exp = np.outer(ref, ends[0][:2] - start[:2])  # the first end's path, then each blend that has begun
            exp[0] += start[:2]
            for tb, e0, e1 in zip(times, ends[:-1], ends[1:]):
                if t0 + T - tb > 1e-6 * T and tq >= tb:
                    span = t0 + T - tb
                    exp += np.outer(_smooth(min((tq - tb) / span, 1.0)) / [1.0, span, span ** 2], e1[:2] - e0[:2])
            got = np.array([x[:2] for x in s.at(tq)])
            np.testing.assert_allclose(got, exp, rtol=0, atol=1e-9 * (1 + np.abs(exp).max()))
    last_in_time = max(i for i, tb in enumerate(times) if t0 + T - tb > 1e-6 * T)
    landed = s.at(t0 + T + 1.0)[0][:2]
    np.testing.assert_allclose(landed, ends[last_in_time + 1][:2], atol=1e-12)  # the last retarget in time
    assert not np.allclose(s.end[:2], landed)  # the later ones moved ``end`` only


@pytest.mark.slow
def test_every_tick_replanning_retargets_the_swing_foot():
    env = pushed_stand_env(30.0, seconds=2.0)
    pol = SteppingPolicy(env, SteppingConfig(replan="every_tick"))
    ends = []

    def hook(p, info):
        if p.phase == "swing":
            ends.append(p.traj.end[:2].copy())
            np.testing.assert_allclose(p.traj.end[:2], p.plan_.footsteps[0], atol=1e-12)

    run_episode(env, pol, hook=hook)
    assert len(ends) > 10 and np.ptp(np.array(ends), axis=0).max() > 1e-3  # the footstep moved, the foot followed
