"""configs/: evaluation-scenario, controller and env YAML with the same field-naming errors everywhere."""

from __future__ import annotations

import json
import re
import warnings
from pathlib import Path

import gymnasium as gym
import pytest
import yaml

from humanoid_push_envs.apps.evaluate import main as eval_main
from humanoid_push_envs.apps.wbc import main as wbc_main
from humanoid_push_envs.core.config_files import load_yaml_mapping
from humanoid_push_envs.core.errors import ConfigError

CONFIGS = Path(__file__).resolve().parents[1] / "configs"


def test_eval_config_runs_and_flags_override(tmp_path, capsys):
    cfg = CONFIGS / "eval" / "lipm_capture_point.yaml"
    assert eval_main(["--config", str(cfg), "--quiet", "--workers", "1", "--directions", "0",
                      "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "| 0 |" in out and "| 90 |" not in out  # --directions from the command line won over the file
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["scenario"]["env_kwargs"]["model"] == "thesis72"


@pytest.mark.parametrize("content,match", [
    ("- 1\n- 2\n", "mapping"),
    ("policy: hpe_baselines.policies:pd_hold\npolcy: x\n", "unknown keys \\['polcy'\\]"),
    ("policy: [unclosed\n", "not valid YAML"),
])
def test_bad_eval_configs_exit_2_naming_the_problem(tmp_path, capsys, content, match):
    path = tmp_path / "bad.yaml"
    path.write_text(content)
    assert eval_main(["--config", str(path)]) == 2
    assert re.search(match, capsys.readouterr().err)


def test_config_path_must_be_an_existing_file(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_yaml_mapping(tmp_path / "missing.yaml")
    with pytest.raises(ConfigError, match="folder"):
        load_yaml_mapping(tmp_path)
    assert eval_main(["--config", str(tmp_path)]) == 2


def test_wbc_stand_config(tmp_path, capsys):
    path = tmp_path / "stand.yaml"
    path.write_text(yaml.safe_dump({"strategy": "ankle", "seconds": 0.5, "model": "thesis72",
                                    "controller": {"k_xi": 1.2}}))
    assert wbc_main(["stand", "--config", str(path)]) == 0
    row = json.loads(capsys.readouterr().out)
    assert row["strategy"] == "ankle" and not row["fell"] and row["seconds"] == pytest.approx(0.5, abs=0.01)
    path.write_text(yaml.safe_dump({"controller": {"k_xi": -1.0}, "seconds": 0.1}))
    assert wbc_main(["stand", "--config", str(path)]) == 2  # StandingConfig's own validation, exit 2
    path.write_text(yaml.safe_dump({"controller": {"k_ksi": 1.0}, "seconds": 0.1}))
    assert wbc_main(["stand", "--config", str(path)]) == 2
    assert "unknown fields ['k_ksi']" in capsys.readouterr().err
    path.write_text(yaml.safe_dump({"sekonds": 1}))
    assert wbc_main(["stand", "--config", str(path)]) == 2


@pytest.mark.parametrize("path", sorted((CONFIGS / "eval").glob("*.yaml")) + sorted(
    (CONFIGS / "controllers").glob("*.yaml")))
def test_shipped_scenario_and_controller_configs_are_mappings_of_known_keys(path):
    from humanoid_push_envs.apps.evaluate import build_parser

    data = load_yaml_mapping(path)
    if path.parent.name == "eval":
        known = {a.dest for a in build_parser()._actions}
        assert set(data) <= known
    else:
        assert {"strategy", "state"} <= set(data)


def test_shipped_env_configs_make_envs():
    for path in sorted((CONFIGS / "envs").glob("*.yaml")):
        env = gym.make("HumanoidPush/Stand-v0", **load_yaml_mapping(path))
        env.reset(seed=0)


def test_a_broken_env_plugin_warns_and_leaves_the_built_in_ids(monkeypatch):
    import humanoid_push_envs.registration as reg

    class EP:
        name, value = "broken", "nowhere:register"

        def load(self):
            raise ImportError("no module named nowhere")

    monkeypatch.setattr(reg, "entry_points", lambda group: [EP()])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        reg.register_envs()
    assert any("broken" in str(w.message) for w in caught)
    assert "HumanoidPush/Stand-v0" in gym.registry
