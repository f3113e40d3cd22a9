"""Regression tests of the hardening issue, evaluation and training side."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from humanoid_push_envs.apps.evaluate import main as eval_main
from humanoid_push_envs.evaluation import PushScenario, evaluate
from humanoid_push_envs.evaluation.protocol import run_trial
from humanoid_push_envs.evaluation.steps import StepCounter

ROOT = Path(__file__).resolve().parents[1]
LIPM = PushScenario(env_id="HumanoidPush/LIPM-v0", env_kwargs={"model": "thesis72", "action_mode": "target"},
                    settle_time=0.1)
THESIS72_HYDRAULIC = PushScenario(env_kwargs={"model": "thesis72", "action_mode": "hydraulic"})


@pytest.mark.slow
@pytest.mark.parametrize("policy", ["hpe_baselines.wbc.standing:ankle", "hpe_baselines.policies:pd_hold"])
def test_reference_policies_run_through_the_hydraulic_adapter(policy):
    from humanoid_push_envs.adapter import adapted
    from humanoid_push_envs.evaluation.policies import policy_factory

    rec = run_trial(THESIS72_HYDRAULIC, adapted(policy_factory(policy)), 10.0, 0.0, 0)
    assert rec.success, rec  # was: policy_error on every trial


def test_adapter_needs_the_hydraulic_env():
    from humanoid_push_envs.core.errors import ConfigError

    with pytest.raises(ConfigError, match="action_mode='hydraulic'"):
        evaluate("hpe_baselines.policies:pd_hold", PushScenario(env_kwargs={"model": "thesis72"}), seeds=[0],
                 workers=1, bisect=False, impulses=[5.0], adapter="hydraulic")


def test_torque_view_is_the_live_env():
    import gymnasium as gym

    from humanoid_push_envs.adapter import TorqueModeView

    env = gym.make("HumanoidPush/Stand-v0", action_mode="hydraulic")
    view = TorqueModeView(env)
    assert view.unwrapped.action_mode == "torque" and env.unwrapped.action_mode == "hydraulic"
    assert view.unwrapped.data is env.unwrapped.data and view.obs_layout is env.unwrapped.obs_layout


def test_journal_keeps_finished_trials_and_resume_reruns_none(tmp_path, monkeypatch):
    counter = tmp_path / "count.txt"
    monkeypatch.setenv("HPE_TEST_COUNTER", str(counter))
    monkeypatch.setenv("HPE_TEST_LIMIT", "3")
    journal = tmp_path / "trials.jsonl"
    kw = dict(impulses=[5.0, 10.0, 20.0], directions=[0.0, 90.0], seeds=[0], workers=1, bisect=False,
              journal=journal)
    with pytest.raises(KeyboardInterrupt):
        evaluate("tests.helpers.policies:interrupting", LIPM, **kw)
    kept = journal.read_text().splitlines()
    assert len(kept) == 1 + 3  # header + the three finished trials (was: everything lost)
    monkeypatch.delenv("HPE_TEST_LIMIT")
    res = evaluate("tests.helpers.policies:interrupting", LIPM, **kw, resume=True)
    assert len(counter.read_text().splitlines()) == 3 + 3  # only the three missing trials ran
    assert len(res.records) == 6
    fresh = evaluate("tests.helpers.policies:counted", LIPM, impulses=[5.0, 10.0, 20.0], directions=[0.0, 90.0],
                     seeds=[0], workers=1, bisect=False)
    assert [r.success for r in res.records] == [r.success for r in fresh.records]


def test_resume_refuses_other_settings(tmp_path):
    from humanoid_push_envs.core.errors import ConfigError

    j = tmp_path / "t.jsonl"
    evaluate("hpe_baselines.policies:capture_point", LIPM, impulses=[5.0], seeds=[0], workers=1, bisect=False,
             journal=j)
    with pytest.raises(ConfigError, match=r"differ in \['seeds'\]"):
        evaluate("hpe_baselines.policies:capture_point", LIPM, impulses=[5.0], seeds=[1], workers=1, bisect=False,
                 journal=j, resume=True)
    with pytest.raises(ConfigError, match="does not exist"):
        evaluate("hpe_baselines.policies:capture_point", LIPM, impulses=[5.0], seeds=[0], workers=1, bisect=False,
                 journal=tmp_path / "none.jsonl", resume=True)


def test_trial_timeout_is_a_failed_record():
    res = evaluate("tests.helpers.policies:sleepy", LIPM, impulses=[5.0], seeds=[0], workers=1, bisect=False,
                   trial_timeout=0.5)
    (rec,) = res.records
    assert not rec.success and rec.reason == "timeout" and "0.5 s" in rec.detail


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signals_stop_the_sweep_and_its_workers(tmp_path, sig):
    cmd = [sys.executable, "-m", "humanoid_push_envs.apps.evaluate", "--policy", "tests.helpers.policies:sleepy",
           "--env", "HumanoidPush/LIPM-v0", "--directions", "4", "--seeds", "0", "1", "--impulses", "5",
           "--no-bisect", "--workers", "2", "--quiet", "--out", str(tmp_path)]
    # The child starts with the default SIGINT disposition whatever this test process inherited (an ignored SIGINT
    # would stay ignored across exec, and Ctrl-C would then mean nothing to the sweep).
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": str(ROOT)},
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 60
    children: list[int] = []
    while time.time() < deadline and not children:  # wait for the workers
        time.sleep(0.5)
        children = [int(p) for p in subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True,
                                                   text=True).stdout.split()]
    assert children
    workers: list[int] = []
    while time.time() < deadline:  # until both workers run trials (imports done, CPU spent), however loaded the host
        time.sleep(0.5)
        children = [int(p) for p in subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True,
                                                   text=True).stdout.split()]
        workers = [c for c in children if "spawn_main" in _cmdline(c)]
        if len(workers) == 2 and all(_cpu_seconds(c) > 0.3 for c in workers):
            break
    assert workers, [_cmdline(c) for c in children]
    time.sleep(1.0)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "--resume" in err
    for _ in range(50):  # terminated and joined by the driver; the resource tracker exits on its own
        alive = [c for c in children if Path(f"/proc/{c}").exists() and _cmdline(c)]
        if not alive:
            break
        time.sleep(0.1)
    assert not alive, f"orphaned processes {[(c, _cmdline(c)) for c in alive]}"


def _cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process (s), 0 when it is gone."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


@pytest.mark.parametrize("argv,code,message", [
    (["--policy", "hpe_baselines.policies:pd_hold", "--env-kwargs", '{"modle": 1}'], 2, "unknown keys"),
    (["--policy", "hpe_baselines.policies:pd_hold", "--env", "HumanoidPush/Nope-v0"], 2, "not registered"),
    (["--policy", "runs/no/such/run"], 2, "no file or folder"),
    (["--policy", "tests.helpers.policies:broken", "--env", "HumanoidPush/LIPM-v0", "--seeds", "0",
      "--impulses", "5", "--no-bisect"], 3, "failed (or timed out) on every trial"),
])
def test_cli_exit_codes(argv, code, message, capsys):
    assert eval_main([*argv, "--quiet", "--workers", "1"]) == code
    assert message in capsys.readouterr().err


def test_steps_are_landings_elsewhere_not_contact_chatter():
    c = StepCounter()
    feet = np.array([[0.0, 0.1, 0.0], [0.0, -0.1, 0.0]])
    for contact in ([1, 1], [1, 0], [1, 1], [1, 0], [1, 1]):  # a rocking right foot: lifts and lands in place
        c.update({"foot_contact": np.array(contact, bool), "foot_pos": feet})
    assert c.count == 0
    c.update({"foot_contact": np.array([1, 0], bool), "foot_pos": feet})
    moved = feet.copy()
    moved[1, 0] = 0.3
    c.update({"foot_contact": np.array([1, 1], bool), "foot_pos": moved})
    assert c.count == 1


def test_recovered_standing_trial_takes_no_step():
    rec = run_trial(PushScenario(env_kwargs={"model": "thesis72"}), __import__(
        "hpe_baselines.policies", fromlist=["pd_hold"]).pd_hold, 5.0, 0.0, 0)
    assert rec.success and rec.steps_taken == 0


@pytest.mark.parametrize("content,message", [
    ("- 1\n", "must hold a mapping"),
    (None, "folder"),
    ("algo: PPO\nenv: {id: HumanoidPush/LIPM-v0}\ntotal_timesteps: 64\ndevice: tpu\n", "device='tpu'"),
    ("algo: PPO\nenv: {id: HumanoidPush/LIPM-v0}\ntotal_timesteps: 64\npolicy: CnnPolycy\n", "not a PPO policy"),
    ("algo: PPO\nenv: {id: HumanoidPush/LIPM-v0}\ntotal_timesteps: 64\nn_envs: 1\n"
     "hyperparameters: {n_steps: 32, batch_size: -4}\n", "rejected the config's hyperparameters"),
])
def test_agents_cli_bad_input_exits_2(tmp_path, capsys, content, message):
    pytest.importorskip("stable_baselines3")
    from humanoid_push_envs.apps.agents import main as agents_main

    path = tmp_path if content is None else tmp_path / "c.yaml"
    if content is not None:
        path.write_text(content)
    assert agents_main(["train", str(path), "--out", str(tmp_path / "run"), "--no-progress"]) == 2
    assert message in capsys.readouterr().err


def test_resume_from_the_newest_checkpoint_or_say_what_is_missing(tmp_path, capsys):
    pytest.importorskip("stable_baselines3")
    import yaml

    from humanoid_push_envs.apps.agents import main as agents_main

    cfg = {"algo": "PPO", "env": {"id": "HumanoidPush/LIPM-v0", "kwargs": {"action_mode": "target"}},
           "total_timesteps": 128, "n_envs": 1, "hyperparameters": {"n_steps": 32, "batch_size": 32, "n_epochs": 1},
           "policy_kwargs": {"net_arch": [8]}, "eval": {"freq": 64, "n_episodes": 1}, "checkpoint_freq": 64}
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(cfg))
    run = tmp_path / "run"
    assert agents_main(["train", str(tmp_path / "c.yaml"), "--out", str(run), "--no-progress"]) == 0
    (run / "model.zip").unlink()  # as if the run had been killed after its last checkpoint
    (run / "vecnormalize.pkl").unlink()
    assert agents_main(["resume", str(run), "--timesteps", "64", "--no-progress"]) == 0
    assert (run / "model.zip").exists()
    empty = tmp_path / "empty"
    empty.mkdir()
    (empty / "config.yaml").write_text(yaml.safe_dump(cfg))
    assert agents_main(["resume", str(empty), "--timesteps", "64", "--no-progress"]) == 2
    assert "nothing to resume" in capsys.readouterr().err
    assert agents_main(["resume", str(tmp_path / "nowhere"), "--timesteps", "64"]) == 2


@pytest.mark.slow
@pytest.mark.parametrize("residual", [False, True])
def test_saved_and_residual_agents_run_through_the_hydraulic_adapter(tmp_path, residual):
    pytest.importorskip("stable_baselines3")
    from hpe_agents.config import load_config
    from hpe_agents.train import train

    cfg = {"algo": "PPO", "env": {"id": "HumanoidPush/Stand-v0", "kwargs": {"model": "thesis72"}},
           "total_timesteps": 64, "n_envs": 1, "hyperparameters": {"n_steps": 32, "batch_size": 32, "n_epochs": 1},
           "policy_kwargs": {"net_arch": [8]}, "eval": {"freq": 64, "n_episodes": 1}, "checkpoint_freq": 64}
    if residual:
        cfg["residual"] = {"base_policy": "hpe_baselines.policies:pd_hold", "scale": 0.05}
    path = tmp_path / "c.yaml"
    import yaml

    path.write_text(yaml.safe_dump(cfg))
    train(load_config(path), tmp_path / "run", progress_bar=False)
    res = evaluate(str(tmp_path / "run"), THESIS72_HYDRAULIC, impulses=[5.0], seeds=[0], workers=1, bisect=False,
                   adapter="hydraulic")
    (rec,) = res.records
    assert rec.reason != "policy_error", rec.detail


def test_interrupted_training_saves_a_resumable_run(tmp_path, monkeypatch):
    pytest.importorskip("stable_baselines3")
    import yaml
    from stable_baselines3 import PPO

    from hpe_agents.config import load_config
    from hpe_agents.train import train

    def interrupted(self, *args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(PPO, "learn", interrupted)
    cfg = {"algo": "PPO", "env": {"id": "HumanoidPush/LIPM-v0", "kwargs": {"action_mode": "target"}},
           "total_timesteps": 64, "n_envs": 1, "hyperparameters": {"n_steps": 32, "batch_size": 32, "n_epochs": 1}}
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(cfg))
    with pytest.raises(KeyboardInterrupt):
        train(load_config(tmp_path / "c.yaml"), tmp_path / "run", progress_bar=False)
    assert (tmp_path / "run" / "model.zip").exists() and (tmp_path / "run" / "vecnormalize.pkl").exists()


def test_hydraulic_rig_bad_model_exits_2(capsys):
    from humanoid_push_envs.apps.hydraulic_rig import main

    assert main(["--model", "atlas"]) == 2
    assert "not a preset" in capsys.readouterr().err
