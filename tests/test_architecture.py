"""The layered architecture and the code standards, checked by the test suite (issue: one layered architecture).

The import contracts (``[tool.importlinter]`` in pyproject.toml), ruff and mypy run here, so a layer violation,
a lint error or a type error fails the suite like any other defect.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


def _run(tool: str, *args: str) -> subprocess.CompletedProcess:
    exe = BIN / tool
    if not exe.exists():
        pytest.fail(f"{tool} is not installed next to {sys.executable}; install the dev extra")
    return subprocess.run([str(exe), *args], cwd=ROOT, capture_output=True, text=True, timeout=300, check=False)


@pytest.mark.slow
def test_import_contracts_hold():
    r = _run("lint-imports", "--no-cache")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "0 broken" in r.stdout


@pytest.mark.slow
def test_ruff_is_clean():
    r = _run("ruff", "check", "--output-format", "concise", ".")
    assert r.returncode == 0, r.stdout + r.stderr


@pytest.mark.slow
def test_mypy_is_clean(tmp_path):
    """mypy on the three installed packages; their names point at the repo's folders through links, since mypy
    cannot follow setuptools' editable import hook (hpe_baselines -> baselines/, hpe_agents -> agents/)."""
    for name, folder in (("humanoid_push_envs", "humanoid_push_envs"), ("hpe_baselines", "baselines"),
                         ("hpe_agents", "agents")):
        (tmp_path / name).symlink_to(ROOT / folder, target_is_directory=True)
    exe = BIN / "mypy"
    r = subprocess.run([str(exe), "--no-incremental", "--config-file", str(ROOT / "pyproject.toml"),
                        "-p", "humanoid_push_envs", "-p", "hpe_baselines", "-p", "hpe_agents"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=300, check=False,
                       env={**os.environ, "MYPYPATH": str(tmp_path)})
    assert r.returncode == 0, r.stdout + r.stderr


def test_env_package_imports_no_controller_or_agent_module():
    """Importing the env package (and making every env) loads neither baselines nor agents code: the residual
    ids come from the agents' entry point, which imports only hpe_agents.registration."""
    code = ("import sys, gymnasium as gym, humanoid_push_envs\n"
            "for i in humanoid_push_envs.ENV_IDS: gym.make(i).reset(seed=0)\n"
            "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('baselines', 'agents', 'hpe_baselines') or "
            "(m.startswith('hpe_agents') and m not in ('hpe_agents', 'hpe_agents.registration')))\n"
            "print(bad); sys.exit(1 if bad else 0)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False)
    assert r.returncode == 0, r.stdout + r.stderr


def test_error_hierarchy_separates_configuration_runtime_and_policy_errors():
    from humanoid_push_envs.core import errors as E

    for cls in (E.ConfigError, E.ActionError, E.ResetNeededError, E.NumericalError, E.PolicyError):
        assert issubclass(cls, E.HumanoidPushError)
    assert issubclass(E.ConfigError, ValueError) and not issubclass(E.NumericalError, ValueError)
    assert issubclass(E.PhysicsDivergedError, E.ResetNeededError)
    from hpe_baselines.qp import QPSolveError

    assert issubclass(QPSolveError, E.NumericalError)


def test_step_before_reset_raises_reset_needed():
    from humanoid_push_envs.core.errors import ResetNeededError
    from humanoid_push_envs.envs import StandEnv

    env = StandEnv(model="thesis72")
    with pytest.raises(ResetNeededError, match="reset"):
        env.step(np.zeros(env.action_space.shape))
    env.reset(seed=0)
    env.step(np.zeros(env.action_space.shape))


def test_residual_id_and_saved_run_source_come_from_entry_points():
    from humanoid_push_envs.evaluation.policies import policy_sources

    assert "HumanoidPush/Residual-v0" in gym.registry
    assert gym.registry["HumanoidPush/Residual-v0"].entry_point == "hpe_agents.residual:make_residual_env"
    assert "sb3_run" in policy_sources()


def test_policy_reference_errors_name_the_problem(tmp_path):
    from humanoid_push_envs.core.errors import ConfigError
    from humanoid_push_envs.evaluation.policies import policy_factory

    with pytest.raises(ConfigError, match="no file or folder"):
        policy_factory(str(tmp_path / "missing_run"))
    with pytest.raises(ConfigError, match="has no attribute"):
        policy_factory("hpe_baselines.policies:nope")


def test_one_policy_protocol_for_callables_and_predictors():
    from humanoid_push_envs.core.policy import CallablePolicy, Policy, as_policy

    wrapped = as_policy(lambda obs: obs * 2)
    assert isinstance(wrapped, CallablePolicy) and isinstance(wrapped, Policy)
    a, state = wrapped.predict(np.ones(3), state="s")
    assert np.all(a == 2) and state == "s"
    from hpe_baselines.pd_hold import JointPDHoldPolicy

    env = gym.make("HumanoidPush/Stand-v0")
    pol = JointPDHoldPolicy.from_env(env)
    assert as_policy(pol) is pol
    with pytest.raises(TypeError):
        as_policy(3.0)


def test_env_exposes_what_controllers_need():
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72", action_mode="pd").unwrapped
    assert env.action_mode == "pd"
    np.testing.assert_array_equal(env.torque_limits, env.desc.torque_limits)
    env.torque_limits[0] = -1.0  # a copy: the env's limits are untouched
    assert env.desc.torque_limits[0] > 0
    assert env.actuator is env.actuator


def test_snapshot_is_typed_and_fills_the_info():
    from humanoid_push_envs.physics import SNAPSHOT_FIELDS, PhysicsSnapshot

    env = gym.make("HumanoidPush/Stand-v0", model="thesis72")
    _, info = env.reset(seed=0)
    snap = env.unwrapped.physics.snapshot()
    assert isinstance(snap, PhysicsSnapshot)
    assert set(SNAPSHOT_FIELDS) <= set(info)
    np.testing.assert_array_equal(snap.com_pos, info["com_pos"])
    assert not np.shares_memory(snap.com_pos, env.unwrapped.data.sensordata)


def test_actuator_options_checked_against_the_factory_signature():
    from humanoid_push_envs.actuators import make_actuator
    from humanoid_push_envs.core.errors import ConfigError
    from humanoid_push_envs.models import THESIS72, describe

    with pytest.raises(ConfigError, match=r"allowed keys \['kp', 'kd', 'pd_action_scale'\]"):
        make_actuator("pd", describe(THESIS72), {"kq": 1.0})
