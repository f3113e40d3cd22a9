"""The Ray backend of evaluation sweeps: the same records as the serial backend, retries counted once, partial
results kept on interruption. A local Ray with 2 CPUs (the ``ray`` extra, installed by the test command)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.evaluation import PushScenario, evaluate

ray = pytest.importorskip("ray")

ROOT = Path(__file__).resolve().parents[1]
LIPM = PushScenario(env_id="HumanoidPush/LIPM-v0", env_kwargs={"model": "thesis72", "action_mode": "target"},
                    settle_time=0.1)
SWEEP = dict(impulses=[5.0, 15.0], directions=[0.0, 90.0, 225.0], seeds=[0, 1], bisect=True, resolution=1.0)


@pytest.fixture(scope="module")
def local_ray(tmp_path_factory):
    """One local Ray of 2 CPUs for the module (a sweep uses a Ray that is already up and leaves it running).
    Its workers see the test policies' files through variables set before it starts."""
    files = tmp_path_factory.mktemp("ray_files")
    saved = {k: os.environ.get(k) for k in ("HPE_TEST_MARKER", "HPE_TEST_COUNTER")}
    os.environ.update(HPE_TEST_MARKER=str(files / "died"), HPE_TEST_COUNTER=str(files / "count.txt"))
    started = not ray.is_initialized()
    if started:
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False,
                 job_config=ray.job_config.JobConfig(code_search_path=[str(ROOT)]))
    yield files
    if started:
        ray.shutdown()
    for k, v in saved.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v


def _saved(result, path: Path) -> dict:
    return json.loads(result.save(path).read_text())


@pytest.mark.slow
def test_ray_backend_equals_serial_record_for_record(local_ray, tmp_path):
    serial = evaluate("hpe_baselines.policies:capture_point", LIPM, workers=1, backend="serial", **SWEEP)
    on_ray = evaluate("hpe_baselines.policies:capture_point", LIPM, workers=2, backend="ray", **SWEEP)
    assert on_ray.records == serial.records and on_ray.bisection_records == serial.bisection_records
    assert on_ray.maxima == serial.maxima
    assert _saved(on_ray, tmp_path / "ray.json") == _saved(serial, tmp_path / "serial.json")  # the same JSON
    assert ray.is_initialized()  # a Ray the caller started is left running


@pytest.mark.slow
def test_a_dead_ray_worker_is_retried_and_counted_once(local_ray, tmp_path):
    journal = tmp_path / "trials.jsonl"
    kw = dict(impulses=[5.0, 10.0], directions=[0.0, 90.0], seeds=[0], bisect=False)
    res = evaluate("tests.helpers.policies:dies_once", LIPM, workers=2, backend="ray", journal=journal, **kw)
    assert (local_ray / "died").exists()  # a worker really died
    keys = [json.loads(line)["key"] for line in journal.read_text().splitlines()[1:]]
    assert len(keys) == len(set(keys)) == 4  # every trial journaled exactly once, the retried one too
    ref = evaluate("tests.helpers.policies:counted", LIPM, workers=1, **kw)
    assert res.records == ref.records


@pytest.mark.slow
def test_an_interrupted_ray_sweep_keeps_partial_results_and_resumes(tmp_path):
    out = tmp_path / "eval"
    cmd = [sys.executable, "-m", "humanoid_push_envs.apps.evaluate", "--policy", "tests.helpers.policies:slow",
           "--env", LIPM.env_id, "--env-kwargs", json.dumps(LIPM.env_kwargs), "--settle-time", "0.1",
           "--directions", "4", "--seeds", "0", "1", "--impulses", "5,10", "--no-bisect", "--workers", "2",
           "--backend", "ray", "--quiet", "--out", str(out)]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    journal = out / "trials.jsonl"
    deadline = time.time() + 120
    while time.time() < deadline and (not journal.exists() or len(journal.read_text().splitlines()) < 3):
        time.sleep(0.2)  # wait for two finished trials
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    kept = journal.read_text().splitlines()[1:]
    assert 2 <= len(kept) < 16, err  # finished trials kept, the sweep not finished
    done = subprocess.run(cmd + ["--resume"], cwd=ROOT, capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    keys = [json.loads(line)["key"] for line in journal.read_text().splitlines()[1:]]
    assert len(keys) == len(set(keys)) == 16
    assert kept == journal.read_text().splitlines()[1:len(kept) + 1]  # nothing finished before was re-run


def test_backend_and_address_are_checked():
    with pytest.raises(ConfigError, match=r"backend.*'serial', 'process', 'ray'"):
        evaluate("hpe_baselines.policies:capture_point", LIPM, impulses=[5.0], seeds=[0], bisect=False,
                 backend="threads")
    with pytest.raises(ConfigError, match="needs backend='ray'"):
        evaluate("hpe_baselines.policies:capture_point", LIPM, impulses=[5.0], seeds=[0], bisect=False,
                 backend="process", address="auto")


def test_missing_ray_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    from humanoid_push_envs.core.distributed import import_ray

    with pytest.raises(ConfigError, match=r"humanoid-push-envs\[ray\]"):
        import_ray()
