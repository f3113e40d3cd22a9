"""The push-recovery evaluation protocol: a known answer, determinism, parallel = serial, JSON, CLI, errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hpe_baselines.simple_models.regions import ankle_limit_pulse
from humanoid_push_envs.apps.evaluate import main as cli_main
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.evaluation import EvaluationResult, PushScenario, SuccessRule, evaluate, run_trial
from humanoid_push_envs.evaluation.policies import policy_factory
from humanoid_push_envs.models import simple_params

THESIS72 = simple_params("thesis72")

LIPM = PushScenario(env_id="HumanoidPush/LIPM-v0",
                    env_kwargs={"model": "thesis72", "action_mode": "target", "control_dt": 0.002,
                                "max_cop_rate": 100.0},
                    duration=1e-3, settle_time=0.1)


def test_capture_point_controller_reaches_the_capture_point_bound():
    """Known answer: forward/backward the ankle bound m ω δ (22.55 N·s), sideways m ω (W/2 + w/2) (39.46 N·s),
    within the bisection resolution (the 1 ms pulse and 2 ms control period cost < 0.3 N·s)."""
    res = evaluate("hpe_baselines.policies:capture_point", LIPM, directions=[0, 90, 180], seeds=[0], workers=1,
                   resolution=0.5)
    p = THESIS72
    assert abs(res.maxima[0.0]["impulse"] - p.mass * p.omega * p.foot_front) <= 0.5
    assert abs(res.maxima[180.0]["impulse"] - p.mass * p.omega * -p.foot_back) <= 0.5
    lateral = p.mass * p.omega * (p.stance_width + p.foot_width) / 2
    assert abs(res.maxima[90.0]["impulse"] - lateral) <= 0.5
    assert res.maxima[0.0]["delta_v"] == pytest.approx(res.maxima[0.0]["impulse"] / 72.0)
    assert res.maxima[0.0]["first_failure"] - res.maxima[0.0]["impulse"] <= 0.5


def test_finite_pulse_ankle_bound_closed_form():
    p = THESIS72
    assert ankle_limit_pulse(p, 1e-9) == pytest.approx(p.mass * p.omega * p.foot_front, rel=1e-6)
    assert ankle_limit_pulse(p, 0.1) > ankle_limit_pulse(p, 0.05) > ankle_limit_pulse(p, 0.0)
    # A feedback controller cannot beat the bound of a COP already at the toe when the pulse starts.
    sc = PushScenario(env_id=LIPM.env_id, env_kwargs=LIPM.env_kwargs, duration=0.1, settle_time=0.1)
    r = run_trial(sc, policy_factory("hpe_baselines.policies:capture_point"), ankle_limit_pulse(p, 0.1) + 0.3, 0.0, 0)
    assert not r.success and r.reason == "fall"


def test_trial_record_summary_and_success_rule():
    f = policy_factory("hpe_baselines.policies:capture_point")
    ok = run_trial(LIPM, f, 15.0, 0.0, 0)
    assert ok.success and ok.reason is None and ok.impulse == pytest.approx(15.0)
    assert 0 < ok.peak_com_offset < 0.1 and ok.time_to_recover is not None and ok.time_to_recover < 3.0
    strict = run_trial(LIPM, f, 15.0, 0.0, 0, SuccessRule(recovery_window=0.05, speed_threshold=0.01))
    assert not strict.success and strict.reason == "not_recovered"
    bad = run_trial(LIPM, f, 30.0, 0.0, 0)
    assert bad.reason == "fall" and bad.detail == "capture_point_outside_support"


class NaNPolicy:
    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return np.full(2, np.nan), state


def wrong_shape(obs):
    return np.zeros(5)


def raising(obs):
    raise RuntimeError("boom")


@pytest.mark.parametrize("policy,match", [(NaNPolicy(), "NaN"), (wrong_shape, "shape"), (raising, "boom")])
def test_bad_policies_are_failed_trials_not_crashes(policy, match):
    res = evaluate(policy, LIPM, impulses=[5.0, 10.0], directions=[0], seeds=[0, 1], workers=1, bisect=False)
    assert len(res.records) == 4
    for r in res.records:
        assert not r.success and r.reason == "policy_error" and match in r.detail


def test_determinism_parallel_equals_serial_and_json_round_trip(tmp_path):
    sc = PushScenario(env_id="HumanoidPush/Stand-v0", env_kwargs={"model": "thesis72", "sensor_noise":
                                                                  {"joint_pos": 1e-3}}, settle_time=0.3)
    rule = SuccessRule(recovery_window=0.7)
    kw = dict(impulses=[5.0, 25.0], directions=[0.0, 90.0], seeds=[0, 1], rule=rule, bisect=False)
    serial = evaluate("hpe_baselines.policies:pd_hold", sc, workers=1, **kw)
    again = evaluate("hpe_baselines.policies:pd_hold", sc, workers=1, **kw)
    parallel = evaluate("hpe_baselines.policies:pd_hold", sc, workers=2, **kw)
    assert serial == again == parallel
    assert serial.table() == parallel.table()
    assert serial.curve(0.0)[0] == (5.0, 1.0) and serial.curve(0.0)[1] == (25.0, 0.0)
    path = serial.save(tmp_path / "r.json")
    loaded = EvaluationResult.load(path)
    assert loaded == serial and loaded.records[0] == serial.records[0]
    assert loaded.grid_array().shape == (2, 2, 2)
    plots = loaded.plot(tmp_path / "plots")
    assert len(plots) == 2 and all(p.stat().st_size > 5000 for p in plots)


def test_errors_for_bad_env_and_policy_paths():
    with pytest.raises(ConfigError, match="is not registered"):
        PushScenario(env_id="HumanoidPush/Fly-v0")
    with pytest.raises(ConfigError, match="cannot import module"):
        policy_factory("no_such_module:policy")
    with pytest.raises(ConfigError, match="has no attribute"):
        policy_factory("hpe_baselines.policies:nope")
    with pytest.raises(ConfigError, match="module:attribute"):
        policy_factory("hpe_baselines.policies")
    with pytest.raises(ConfigError, match="must not set 'push'"):
        PushScenario(env_kwargs={"push": {}})


def _cli(tmp_path, *extra):
    return cli_main(["--policy", "hpe_baselines.policies:capture_point", "--env", LIPM.env_id, "--env-kwargs",
                     json.dumps(LIPM.env_kwargs), "--duration", "0.001", "--settle-time", "0.1", "--seeds", "0",
                     "--workers", "1", "--quiet", "--out", str(tmp_path), *extra])


def test_cli_exit_codes(tmp_path, capsys):
    assert _cli(tmp_path, "--impulses", "10,20", "--directions", "0", "--no-bisect",
                "--min-success", "1.0", "--at-impulse", "20") == 0
    out = capsys.readouterr().out
    assert "success rate by impulse" in out and (tmp_path / "results.json").exists()
    assert _cli(tmp_path, "--directions", "0", "--no-bisect", "--min-success", "0.5", "--at-impulse", "30") == 1
    assert "FAIL: success rate 0.00" in capsys.readouterr().out
    assert _cli(tmp_path, "--directions", "4", "--min-max-impulse", "25") == 1  # forward max is ~22.5 N·s
    assert _cli(tmp_path, "--directions", "0", "--min-max-impulse", "20") == 0
    assert cli_main(["--policy", "nope:nothing", "--quiet"]) == 2
    assert "cannot import module" in capsys.readouterr().err
    assert cli_main(["--policy", "hpe_baselines.policies:pd_hold", "--env", "HumanoidPush/Fly-v0", "--quiet"]) == 2
