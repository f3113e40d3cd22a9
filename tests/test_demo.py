"""The quick start's main job (``hpe-demo``): an episode under pushes, printed and plotted; by default the reference
policy, PR-MPC + DBFC, steps to recover."""

from __future__ import annotations

import json

import pytest

from humanoid_push_envs.apps import demo


def test_demo_prints_pushes_and_writes_plot(tmp_path, capsys):
    rc = demo.main(["--model", "thesis72", "--seed", "1", "--duration", "3.5", "--impulse-range", "5", "10",
                    "--policy", "ankle", "--out", str(tmp_path)])
    assert rc == 0
    out = capsys.readouterr().out
    assert "push 0:" in out and "N·s" in out and "fell:" in out
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["model"] == "thesis72" and summary["mass_kg"] == 72.0 and summary["policy"] == "ankle"
    assert len(summary["pushes"]) >= 1
    for p in summary["pushes"]:
        assert 5.0 - 1e-9 <= p["impulse"] <= 10.0 + 1e-9
        assert abs(p["delta_v"] - p["impulse"] / 72.0) < 1e-12
    # Small pushes against the ankle strategy: it stays up without a step.
    assert summary["outcome"]["fell"] is False and summary["steps"] == []
    png = (tmp_path / "stand_episode.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


@pytest.mark.slow
def test_the_default_demo_steps_and_stays_up(tmp_path, capsys):
    assert demo.main(["--duration", "8", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["policy"] == "stepping" and summary["model"] == "thesis72"
    assert not summary["outcome"]["fell"] and len(summary["pushes"]) == 2
    assert len(summary["steps"]) >= 1 and "step: t =" in out and f"{len(summary['steps'])} step(s) taken" in out
    for s in summary["steps"]:  # each landing within 3 cm of its planned footstep
        assert sum((a - b) ** 2 for a, b in zip(s["landed"], s["planned"])) ** 0.5 < 0.03
    assert (tmp_path / "stand_episode.png").stat().st_size > 0


def test_demo_rejects_bad_duration_and_interval(tmp_path, capsys):
    with pytest.raises(SystemExit):
        demo.main(["--duration", "-1"])
    assert "--duration must be positive" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        demo.main(["--interval", "2", "1", "--out", str(tmp_path)])
    assert "--interval must be 0 <= LOW <= HIGH" in capsys.readouterr().err


def test_demo_pd_hold_and_mode_check(tmp_path, capsys):
    rc = demo.main(["--model", "thesis72", "--seed", "1", "--duration", "2.0", "--impulse-range", "5", "10",
                    "--policy", "pd_hold", "--action-mode", "pd", "--out", str(tmp_path)])
    assert rc == 0 and "joint-PD hold (pd mode)" in capsys.readouterr().out
    for policy in ("stepping", "ankle", "reference"):
        with pytest.raises(SystemExit):
            demo.main(["--policy", policy, "--action-mode", "pd"])
        assert "needs --policy pd_hold" in capsys.readouterr().err
