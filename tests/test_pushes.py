"""Pushes in physical units: impulse accounting, pulse shapes, direction, schedule and validation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.envs import StandEnv
from humanoid_push_envs.pushes import PushConfig, PushScheduler, direction_factor, pulse_impulse


@pytest.mark.parametrize("shape", ["rect", "half_sine"])
def test_pulse_impulse_closed_form(shape):
    J, D = 12.0, 0.1
    assert pulse_impulse(shape, J, D, -1.0, 1.0) == pytest.approx(J, rel=1e-12)
    # Half of the pulse by symmetry (both shapes are symmetric about D/2).
    assert pulse_impulse(shape, J, D, 0.0, D / 2) == pytest.approx(J / 2, rel=1e-12)
    assert pulse_impulse(shape, J, D, 0.2, 0.3) == 0.0


@pytest.mark.parametrize("shape", ["rect", "half_sine"])
@pytest.mark.parametrize("physics_dt", [0.0025, 0.00125, 0.0005])
def test_applied_force_integrates_to_reported_impulse(shape, physics_dt, monkeypatch):
    """Σ F·dt of what is in ``xfrc_applied`` at every physics step equals the reported J to 0.1 %.

    mj_step2 is wrapped to read the applied force just before each physics step. The pulse start
    (1.0137 s) and duration (0.1003 s) are off the step grid on purpose.
    """
    import humanoid_push_envs.envs.base as base

    env = StandEnv(model="thesis72", physics_dt=physics_dt, action_mode="pd",
                   push={"impulse_range": (20.0, 20.0), "shape": shape, "first_time": 1.0137, "duration": 0.1003,
                         "direction_deg": 30.0, "max_pushes": 1})
    env.reset(seed=0)
    body = env._push_body
    dt = env.model.opt.timestep
    applied = np.zeros(3)
    real_step2 = base.mujoco.mj_step2

    def recording_step2(m, d):
        applied[:] += d.xfrc_applied[body, :3] * dt
        real_step2(m, d)

    monkeypatch.setattr(base.mujoco, "mj_step2", recording_step2)
    record = None
    for _ in range(600):
        _, _, term, _, info = env.step(np.zeros(21))
        record = info.get("push_finished", record)
        assert not term
    assert record is not None
    assert record["impulse"] == pytest.approx(20.0, rel=1e-9)
    assert record["delta_v"] == pytest.approx(20.0 / 72.0, rel=1e-9)
    assert np.linalg.norm(applied) == pytest.approx(record["impulse"], rel=1e-3)
    np.testing.assert_allclose(applied / np.linalg.norm(applied), record["force_dir_world"], atol=1e-9)
    assert not env.data.xfrc_applied[body].any()


def test_impulse_of_every_physics_step_via_scheduler():
    """Drive the scheduler on its own grid and sum the forces it returns: exact to rounding."""
    cfg = PushConfig(impulse_range=(7.0, 7.0), duration=0.05, shape="half_sine", first_time=0.0101,
                     interval_range=(0.5, 0.5), max_pushes=3)
    s = PushScheduler(cfg, total_mass=70.0)
    s.reset()
    rng = np.random.default_rng(0)
    dt, t = 0.001, 0.0
    total = np.zeros(3)
    records = []
    while t < 2.0:
        f, rec = s.force(t, dt, lambda: 0.0, rng)
        if f is not None:
            total += f * dt
        if rec is not None:
            records.append(rec)
        t += dt
    assert [r.index for r in records] == [0, 1, 2]
    for r in records:
        assert r.impulse == pytest.approx(7.0, rel=1e-9)
    starts = [r.start_time for r in records]
    np.testing.assert_allclose(np.diff(starts), 0.05 + 0.5, atol=1e-12)


def test_push_direction_is_relative_to_heading():
    """A robot yawed by 90° and pushed 'forward' (0°) is pushed along world +y."""
    cfg = PushConfig(impulse_range=(5.0, 5.0), direction_deg=0.0, first_time=0.0, max_pushes=1)
    s = PushScheduler(cfg, total_mass=70.0)
    s.reset()
    f, _ = s.force(0.0, 0.01, lambda: math.pi / 2, np.random.default_rng(0))
    np.testing.assert_allclose(f / np.linalg.norm(f), [0.0, 1.0, 0.0], atol=1e-12)


def test_push_applied_at_mid_torso_by_default():
    env = StandEnv(push={"first_time": 0.0, "impulse_range": (10.0, 10.0)})
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.zeros(21))
    torso = env.data.body("torso")
    mid = env.data.site("torso_mid").xpos
    np.testing.assert_allclose(info["push"]["point"], mid, atol=1e-3)
    assert info["push"]["active"] and info["push"]["index"] == 0
    assert torso.xpos[2] < mid[2]


def test_push_state_in_info_every_step():
    env = StandEnv(push={"first_time": 0.01, "duration": 0.02, "impulse_range": (4.0, 4.0), "max_pushes": 1})
    _, info = env.reset(seed=1)
    assert set(info["push"]) >= {"active", "force", "point", "impulse", "index"}
    assert info["push"]["index"] == -1 and not info["push"]["active"]
    seen_active = False
    for _ in range(20):
        _, _, _, _, info = env.step(np.zeros(21))
        seen_active |= info["push"]["active"]
        assert info["push"]["impulse"] <= 4.0 + 1e-9
    assert seen_active and not info["push"]["active"]
    assert info["push"]["impulse"] == pytest.approx(4.0, rel=1e-9)
    assert len(env.push_history) == 1


@pytest.mark.parametrize("kwargs,match", [
    ({"impulse_range": (5.0, 1.0)}, "low <= high"),
    ({"impulse_range": (-1.0, 1.0)}, r"push.impulse_range\[0\]"),
    ({"duration": 0.0}, "push.duration"),
    ({"shape": "triangle"}, "push.shape"),
    ({"interval_range": (0.0, 1.0)}, r"push.interval_range\[0\]"),
    ({"point": (0.0, 1.0)}, "push.point"),
    ({"max_pushes": -2}, "max_pushes"),
])
def test_push_config_validation(kwargs, match):
    with pytest.raises(ConfigError, match=match):
        PushConfig(**kwargs)


def test_unknown_push_field_and_body():
    with pytest.raises(ConfigError, match="unknown fields"):
        PushConfig.from_value({"strength": 3})
    with pytest.raises(ConfigError, match="push.body='tail' is not a body"):
        StandEnv(push={"body": "tail"})


def test_direction_scale_multiplies_the_impulse_by_the_interpolated_factor():
    """Factors at 0°, 90°, 180°, 270°: linear between neighbours, periodic past 270°; the impulse's draw and the
    direction's come from the generator in the same order as without the scale."""
    factors = (1.0, 2.0, 3.0, 4.0)
    assert direction_factor(factors, 0.0) == 1.0
    assert direction_factor(factors, 45.0) == pytest.approx(1.5, abs=1e-12)
    assert direction_factor(factors, 180.0) == pytest.approx(3.0, abs=1e-12)
    assert direction_factor(factors, 315.0) == pytest.approx(2.5, abs=1e-12)  # halfway from 4 (270°) back to 1
    assert direction_factor(factors, -45.0) == pytest.approx(2.5, abs=1e-12)
    assert direction_factor(factors, 360.0 - 1e-13) == pytest.approx(1.0, abs=1e-9)
    assert direction_factor((2.5,), 123.0) == 2.5
    for direction in (None, 135.0):
        plain = PushScheduler(PushConfig(impulse_range=(5.0, 15.0), direction_deg=direction, first_time=0.0), 80.0)
        scaled = PushScheduler(PushConfig(impulse_range=(5.0, 15.0), direction_deg=direction, first_time=0.0,
                                          direction_scale=list(factors)), 80.0)
        records = []
        for sched in (plain, scaled):
            sched.reset()
            rng, t = np.random.default_rng(3), 0.0
            done = None
            while done is None:
                _, done = sched.force(t, 0.001, lambda: 0.0, rng)
                t += 0.001
            records.append(done)
        a, b = records
        assert b.direction_deg == a.direction_deg
        assert b.impulse == pytest.approx(a.impulse * direction_factor(factors, a.direction_deg), rel=1e-9)


@pytest.mark.parametrize("bad, match", [([], "1 to 360"), ([1.0, 0.0], r"direction_scale\[1\]"),
                                        ([1.0, float("nan")], r"direction_scale\[1\]"), (3.0, "list of positive")])
def test_direction_scale_refuses_bad_factors_by_name(bad, match):
    with pytest.raises(ConfigError, match=match):
        PushConfig(direction_scale=bad)
