"""Multi-seed training sweeps (``hpe-agents sweep``): one normal run folder per seed, a summary of the final
evaluations, a failing run reported without ending the others, the same runs on the serial and Ray backends."""

from __future__ import annotations

import json

import pytest
import yaml

pytest.importorskip("stable_baselines3")

from humanoid_push_envs.apps.agents import main as agents_main
from tests.test_agents import TINY, _write


def _sweep(tmp_path, cfg: dict, out: str, *extra: str) -> tuple[int, list[dict]]:
    code = agents_main(["sweep", str(_write(tmp_path, cfg, f"{out}.yaml")), "--out", str(tmp_path / out), *extra])
    return code, json.loads((tmp_path / out / "sweep.json").read_text())["runs"]


@pytest.mark.slow
def test_serial_sweep_writes_one_run_per_seed_and_reports_existing_ones(tmp_path, capsys):
    code, rows = _sweep(tmp_path, TINY, "s", "--seeds", "3", "4")
    assert code == 0
    assert [r["seed"] for r in rows] == [3, 4] and all(r["status"] == "trained" for r in rows)
    for r in rows:
        run = tmp_path / "s" / f"seed_{r['seed']}"
        assert yaml.safe_load((run / "config.yaml").read_text())["seed"] == r["seed"]
        assert (run / "model.zip").exists() and (run / "training_curve.png").exists()
        assert r["timesteps"] >= TINY["total_timesteps"] and r["final_return_mean"] is not None
    out = capsys.readouterr().out
    assert "| 3 | trained |" in out and "final return over 2 seed(s)" in out
    code, again = _sweep(tmp_path, TINY, "s", "--seeds", "3", "4")  # finished runs are reported, not retrained
    assert code == 0 and [r["status"] for r in again] == ["existing", "existing"]
    assert [r["final_return_mean"] for r in again] == [r["final_return_mean"] for r in rows]


@pytest.mark.slow
def test_a_failing_run_is_its_row_and_the_exit_code(tmp_path, capsys):
    bad = {**TINY, "env": {"id": "HumanoidPush/LIPM-v0", "kwargs": {"action_mode": "target", "bogus": 1}}}
    code, rows = _sweep(tmp_path, bad, "bad", "--seeds", "0")
    assert code == 1 and rows[0]["status"] == "error" and "bogus" in rows[0]["error"]
    assert "seed 0 failed" in capsys.readouterr().err


@pytest.mark.slow
def test_ray_sweep_trains_the_same_runs_as_serial(tmp_path):
    pytest.importorskip("ray")
    _, serial = _sweep(tmp_path, TINY, "serial", "--seeds", "5", "6")
    code, on_ray = _sweep(tmp_path, TINY, "ray", "--seeds", "5", "6", "--backend", "ray", "--workers", "2")
    assert code == 0 and [r["seed"] for r in on_ray] == [5, 6]
    for a, b in zip(serial, on_ray):
        assert b["status"] == "trained" and b["timesteps"] == a["timesteps"]
        assert b["final_return_mean"] == pytest.approx(a["final_return_mean"], rel=1e-6)


def test_sweep_input_errors_name_the_field(tmp_path, capsys):
    path = str(_write(tmp_path, TINY))
    assert agents_main(["sweep", path, "--out", str(tmp_path / "x"), "--seeds", "1", "1"]) == 2
    assert "distinct" in capsys.readouterr().err
    assert agents_main(["sweep", path, "--out", str(tmp_path / "x"), "--seeds", "1", "--address", "auto"]) == 2
    assert "needs backend='ray'" in capsys.readouterr().err
