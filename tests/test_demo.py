"""The quick start's main job: an episode under pushes with the PD hold, printed and plotted."""

from __future__ import annotations

import json

from humanoid_push_envs.apps import demo


def test_demo_prints_pushes_and_writes_plot(tmp_path, capsys):
    rc = demo.main(["--model", "thesis72", "--seed", "1", "--duration", "3.5", "--impulse-range", "5", "10",
                    "--out", str(tmp_path)])
    assert rc == 0
    out = capsys.readouterr().out
    assert "push 0:" in out and "N·s" in out and "fell:" in out
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["model"] == "thesis72" and summary["mass_kg"] == 72.0 and summary["policy"] == "reference"
    assert len(summary["pushes"]) >= 1
    for p in summary["pushes"]:
        assert 5.0 - 1e-9 <= p["impulse"] <= 10.0 + 1e-9
        assert abs(p["delta_v"] - p["impulse"] / 72.0) < 1e-12
    # Small pushes against the reference policy: it stays up.
    assert summary["outcome"]["fell"] is False
    png = (tmp_path / "stand_episode.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


def test_demo_rejects_bad_duration(capsys):
    import pytest

    with pytest.raises(SystemExit):
        demo.main(["--duration", "-1"])
    assert "--duration must be positive" in capsys.readouterr().err


def test_demo_pd_hold_and_mode_check(tmp_path, capsys):
    import pytest

    rc = demo.main(["--model", "thesis72", "--seed", "1", "--duration", "2.0", "--impulse-range", "5", "10",
                    "--policy", "pd_hold", "--action-mode", "pd", "--out", str(tmp_path)])
    assert rc == 0 and "joint-PD hold (pd mode)" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        demo.main(["--policy", "reference", "--action-mode", "pd"])
    assert "needs --policy pd_hold" in capsys.readouterr().err
