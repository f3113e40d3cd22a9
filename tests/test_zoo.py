"""RL Baselines3 Zoo trains the project's ids (``--gym-packages humanoid_push_envs``) with the shipped
hyperparameters (``hpe-agents zoo-conf ppo``)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys

import pytest

# Never imported here: rl_zoo3 replaces gymnasium.wrappers.TimeLimit with its own class on import, which would
# break pickling of every env made later in this process. It runs in a subprocess.
if importlib.util.find_spec("rl_zoo3") is None:
    pytest.skip("rl-zoo3 is not installed (the rl extra)", allow_module_level=True)

from humanoid_push_envs.core.config_files import find_config
from humanoid_push_envs.core.errors import ConfigError


@pytest.mark.slow
@pytest.mark.parametrize("env_id,kwargs", [("HumanoidPush/LIPM-v0", ["--env-kwargs", "action_mode:'target'"]),
                                           ("HumanoidPush/Stand-v0", ["--env-kwargs", "model:'thesis72'"])])
def test_rl_zoo3_trains_a_project_id(tmp_path, env_id, kwargs):
    cmd = [sys.executable, "-m", "rl_zoo3.train", "--algo", "ppo", "--env", env_id, "--gym-packages",
           "humanoid_push_envs", "-conf", str(find_config("ppo", "zoo")), *kwargs, "-f", str(tmp_path), "-n", "512",
           "-params", "n_steps:128", "batch_size:64", "n_envs:1", "--eval-freq", "-1", "--seed", "3"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    name = env_id.replace("/", "-")
    (run,) = (tmp_path / "ppo").glob(f"{name}_*")
    assert (run / f"{name}.zip").exists() and (run / name / "vecnormalize.pkl").exists()


def test_zoo_conf_names_the_shipped_files():
    assert find_config("ppo", "zoo").name == "ppo.yaml"
    with pytest.raises(ConfigError, match=r"shipped zoo config; shipped: \['ppo'\]"):
        find_config("a2c", "zoo")
