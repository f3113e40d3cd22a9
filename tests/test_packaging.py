"""Packaging: unique installed import names, shipped configs, and the README's import paths."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import tomllib

ROOT = Path(__file__).resolve().parents[1]


def test_every_package_folder_is_listed_for_installation():
    """The explicit package list (needed for the name mapping) misses no folder with an __init__.py."""
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed, mapping = set(cfg["packages"]), cfg["package-dir"]
    folders = {}
    for name in ("humanoid_push_envs", "hpe_baselines", "hpe_agents"):
        base = ROOT / mapping.get(name, name)
        for init in base.rglob("__init__.py"):
            rel = init.parent.relative_to(base)
            folders[".".join((name, *rel.parts))] = init
    folders["humanoid_push_envs.configs"] = ROOT / mapping["humanoid_push_envs.configs"] / "__init__.py"
    assert set(folders) == listed


@pytest.mark.slow
def test_a_project_with_its_own_agents_and_baselines_packages(tmp_path):
    """Regression: a user's own top-level `agents` / `baselines` packages shadowed ours ("No module named
    'agents.residual'")."""
    for name in ("agents", "baselines"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "__init__.py").write_text("MINE = True\n")
    code = ("import gymnasium as gym, humanoid_push_envs, agents, baselines\n"
            "assert agents.MINE and baselines.MINE\n"
            "env = gym.make('HumanoidPush/Residual-v0', env_id='HumanoidPush/Stand-v0',"
            " base_policy='hpe_baselines.policies:pd_hold', action_mode='pd')\n"
            "env.reset(seed=0); print('ok')\n")
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120,
                       check=False)
    assert r.returncode == 0 and "ok" in r.stdout, r.stderr


def test_shipped_configs_are_found_by_name(tmp_path, monkeypatch):
    from humanoid_push_envs.core.config_files import find_config, shipped_configs
    from humanoid_push_envs.core.errors import ConfigError

    assert {"ppo_lipm", "ppo_stand_pd", "ppo_residual_stand"} <= set(shipped_configs("agents"))
    monkeypatch.chdir(tmp_path)  # not from the checkout
    assert find_config("ppo_lipm", "agents").read_text().startswith("#")
    assert find_config("ankle_thesis72", "eval").exists()
    with pytest.raises(ConfigError, match="shipped: \\['ppo_lipm'"):
        find_config("ppo_lipn", "agents")


def test_readme_import_paths_exist():
    from hpe_baselines.wbc import RobotDynamics, StandingBalancePolicy  # noqa: F401
    from humanoid_push_envs.evaluation import EvaluationResult, PushScenario, evaluate  # noqa: F401


@pytest.mark.slow
def test_the_wheel_holds_the_unique_names_and_the_configs(tmp_path):
    import zipfile

    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "-w",
                        str(tmp_path), str(ROOT)], capture_output=True, text=True, timeout=300, check=False)
    assert r.returncode == 0, r.stderr
    (wheel,) = tmp_path.glob("*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names}
    assert {"humanoid_push_envs", "hpe_baselines", "hpe_agents"} <= tops
    assert not {"baselines", "agents", "configs"} & tops
    assert "humanoid_push_envs/configs/agents/ppo_lipm.yaml" in names
    assert "hpe_baselines/py.typed" in names and "hpe_agents/registration.py" in names
