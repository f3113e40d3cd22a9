"""The quick start's main job (``hpe-demo``): by default the reference policy, PR-MPC + DBFC, steps to recover."""

from __future__ import annotations

import json

import pytest

from humanoid_push_envs.apps.demo import main as demo_main


@pytest.mark.slow
def test_the_default_demo_steps_and_stays_up(tmp_path, capsys):
    assert demo_main(["--duration", "6", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["policy"] == "stepping" and summary["model"] == "thesis72"
    assert not summary["outcome"]["fell"] and len(summary["pushes"]) == 2
    assert len(summary["steps"]) >= 1 and "step: t =" in out and f"{len(summary['steps'])} step(s) taken" in out
    for s in summary["steps"]:  # each landing within 3 cm of its planned footstep
        assert sum((a - b) ** 2 for a, b in zip(s["landed"], s["planned"])) ** 0.5 < 0.03
    assert (tmp_path / "stand_episode.png").stat().st_size > 0


def test_demo_interval_is_checked(tmp_path):
    with pytest.raises(SystemExit):
        demo_main(["--interval", "2", "1", "--out", str(tmp_path)])
