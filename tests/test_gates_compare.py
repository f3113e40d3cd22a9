"""Regression gates against a stored baseline, the JUnit report, and ``hpe-eval compare`` (on the fast LIPM)."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import pytest

from humanoid_push_envs.apps.evaluate import main as eval_main

LIPM = ["--env", "HumanoidPush/LIPM-v0", "--env-kwargs",
        json.dumps({"model": "thesis72", "action_mode": "target", "control_dt": 0.002, "max_cop_rate": 100.0}),
        "--duration", "0.001", "--settle-time", "0.1", "--directions", "0", "90", "--resolution", "1.0",
        "--quiet", "--workers", "1"]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Two stored runs: the capture-point controller (the baseline) and the zero-action policy (weaker)."""
    root = tmp_path_factory.mktemp("runs")
    for name, policy in (("cp", "hpe_baselines.policies:capture_point"),
                         ("zero", "hpe_baselines.policies:zero_torque")):
        assert eval_main(["--policy", policy, *LIPM, "--seeds", "0", "--out", str(root / name)]) == 0
    return root


def test_gate_passes_against_itself(runs, tmp_path, capsys):
    junit = tmp_path / "gates.xml"
    code = eval_main(["--policy", "hpe_baselines.policies:capture_point", *LIPM, "--seeds", "0",
                      "--baseline", str(runs / "cp" / "results.json"), "--max-drop", "0.5", "--junit", str(junit)])
    assert code == 0
    suite = ET.parse(junit).getroot().find("testsuite")
    assert suite is not None and suite.get("failures") == "0" and int(suite.get("tests")) == 2


def test_regression_fails_and_names_the_direction(runs, tmp_path, capsys):
    junit = tmp_path / "gates.xml"
    code = eval_main(["--policy", "hpe_baselines.policies:zero_torque", *LIPM, "--seeds", "0",
                      "--baseline", str(runs / "cp" / "results.json"), "--max-drop", "1.0", "--junit", str(junit)])
    assert code == 1
    out = capsys.readouterr().out
    assert "FAIL: 0°: regressed" in out
    failed = [c.get("name") for c in ET.parse(junit).getroot().iter("testcase") if c.find("failure") is not None]
    assert "regression_max_impulse_0deg" in failed


def test_baseline_with_another_protocol_is_refused_before_running(runs, capsys):
    code = eval_main(["--policy", "hpe_baselines.policies:capture_point", *LIPM, "--seeds", "1",
                      "--baseline", str(runs / "cp" / "results.json")])
    assert code == 2
    assert "seeds: [0] -> [1]" in capsys.readouterr().err


def test_compare_table_and_figures(runs, tmp_path, capsys):
    out = tmp_path / "cmp"
    code = eval_main(["compare", str(runs / "cp"), str(runs / "zero" / "results.json"), "--names", "CP", "zero",
                      "--at", "10", "--out", str(out)])
    assert code == 0
    table = capsys.readouterr().out
    assert "CP: max J (N·s) / Δv (m/s)" in table and "zero: success at 10 N·s" in table
    assert table.count("\n| 0 |") == 1 and table.count("\n| 90 |") == 1
    for name in ("recovery_envelope.png", "compare_000deg.png", "compare_090deg.png"):
        assert (out / name).stat().st_size > 1000
    assert (runs / "cp" / "recovery_envelope.png").exists()  # the single-run command writes it too
    assert eval_main(["compare", str(tmp_path / "missing.json")]) == 2


def test_success_rate_drop_gate(runs, tmp_path, capsys):
    """--at-impulse with --max-rate-drop: the success rate at that impulse may not fall more than allowed."""
    code = eval_main(["--policy", "hpe_baselines.policies:zero_torque", *LIPM, "--seeds", "0",
                      "--baseline", str(runs / "cp" / "results.json"), "--max-drop", "100",
                      "--at-impulse", "20", "--max-rate-drop", "0.5"])
    out = capsys.readouterr().out
    assert code == 1 and "FAIL: 0°: success at 20 N·s 0.00 against 1.00" in out
