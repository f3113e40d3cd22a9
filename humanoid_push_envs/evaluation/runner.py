"""Running the trials of a sweep on a backend (this process, spawned workers, Ray), journaled, resumable,
time-limited.

* **Journal** (``trials.jsonl``): each finished trial is appended as one JSON line the moment it finishes, after
  a header line with the sweep's protocol settings (a new sweep into the same file starts it afresh). An
  interrupted sweep (Ctrl-C, SIGTERM, a worker that died)
  keeps every finished trial; resuming with the same settings re-runs none of them, and a trial asked for twice
  (a bisection probe on a grid impulse) is run and counted once.
* **Timeout**: a trial running longer than ``trial_timeout`` seconds of wall time is stopped (``SIGALRM`` in the
  process running it) and recorded as failed with ``reason="timeout"``.
* **Shutdown**: process workers ignore SIGINT; the driver, on KeyboardInterrupt, SystemExit (the CLIs turn SIGTERM into
  one) or a dead worker, cancels what is queued and terminates the workers (Ray: cancels the tasks and stops
  the local Ray it started) before the error propagates, so no process outlives the sweep.
"""

from __future__ import annotations

import json
import pickle
import signal
from pathlib import Path
from typing import Any

import gymnasium as gym

from humanoid_push_envs.adapter import ADAPTERS
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.evaluation.backends import Backend, SweepAborted, backend_name, make_backend
from humanoid_push_envs.evaluation.policies import policy_factory
from humanoid_push_envs.evaluation.protocol import TrialRecord, run_trial

__all__ = ["TIMEOUT_REASON", "Journal", "Runner", "SweepAborted", "resolve_factory", "trial_key"]

#: ``TrialRecord.reason`` of a trial stopped by the timeout.
TIMEOUT_REASON = "timeout"


class _TrialTimeout(BaseException):  # BaseException: a policy's ``except Exception`` cannot swallow it
    pass


def _on_alarm(signum, frame):
    raise _TrialTimeout


_FACTORIES: dict = {}
_MASSES: dict = {}


def resolve_factory(policy: Any, adapter: str | None):
    factory = policy_factory(policy)
    return ADAPTERS[adapter][0](factory) if adapter is not None else factory


def _mass(scenario) -> float:
    key = (scenario.env_id, json.dumps(scenario.env_kwargs, sort_keys=True, default=str))
    if key not in _MASSES:
        env = gym.make(scenario.env_id, **scenario.env_kwargs)
        _MASSES[key] = float(env.unwrapped.total_mass)  # type: ignore[attr-defined]
        env.close()
    return _MASSES[key]


def _task(args) -> dict:
    policy, adapter, timeout, scenario, impulse, direction, seed, rule = args
    key = (policy if isinstance(policy, str) else id(policy), adapter)
    if key not in _FACTORIES:
        _FACTORIES[key] = resolve_factory(policy, adapter)
    if timeout is not None:
        signal.signal(signal.SIGALRM, _on_alarm)
        signal.setitimer(signal.ITIMER_REAL, timeout)
    try:
        return run_trial(scenario, _FACTORIES[key], impulse, direction, seed, rule).as_dict()
    except _TrialTimeout:
        return TrialRecord(impulse, impulse, direction, seed, False, TIMEOUT_REASON,
                           f"the trial ran longer than {timeout:g} s of wall time", impulse / _mass(scenario), 0.0,
                           0, None, 0.0).as_dict()
    finally:
        if timeout is not None:
            signal.setitimer(signal.ITIMER_REAL, 0.0)


def trial_key(impulse: float, direction: float, seed: int) -> str:
    return json.dumps([round(float(impulse), 9), round(float(direction), 9), int(seed)])


class Journal:
    """Append-only JSON-lines record of finished trials, headed by the sweep's settings."""

    def __init__(self, path: str | Path, header: dict, resume: bool = False):
        self.path = Path(path)
        self.records: dict[str, dict] = {}
        header = json.loads(json.dumps(header, default=str))  # as it reads back
        if resume:
            if not self.path.exists() or self.path.stat().st_size == 0:
                raise ConfigError(f"cannot resume: {self.path} does not exist or is empty")
            lines = self.path.read_text().splitlines()
            stored = json.loads(lines[0])["header"]
            if stored != header:
                diff = sorted(k for k in set(stored) | set(header) if stored.get(k) != header.get(k))
                raise ConfigError(f"cannot resume {self.path}: the protocol settings differ in {diff}")
            for line in lines[1:]:
                try:
                    entry = json.loads(line)
                except json.JSONDecodeError:  # a line cut by the interruption: that trial runs again
                    continue
                self.records[entry["key"]] = entry["record"]
            self._file = self.path.open("a")
        else:  # a new sweep starts a new journal (as results.json is rewritten); --resume continues one
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file = self.path.open("w")
            self._write({"header": header})

    def _write(self, obj: dict) -> None:
        self._file.write(json.dumps(obj) + "\n")
        self._file.flush()

    def add(self, key: str, record: dict) -> None:
        if key not in self.records:
            self.records[key] = record
            self._write({"key": key, "record": record})

    def close(self) -> None:
        self._file.close()


class Runner:
    """Runs batches of trials on one backend (:mod:`humanoid_push_envs.evaluation.backends`) that lives for the
    whole sweep; finished trials are cached (and journaled), so a trial asked for twice runs once."""

    def __init__(self, policy: Any, workers: int, progress: Any, adapter: str | None = None,
                 trial_timeout: float | None = None, journal: Journal | None = None, backend: str | None = None,
                 address: str | None = None):
        self.policy, self.workers, self.progress, self.adapter = policy, workers, progress, adapter
        self.timeout, self.journal = trial_timeout, journal
        self.cache: dict[str, dict] = dict(journal.records) if journal is not None else {}
        name = backend_name(backend, workers, address)
        if name != "serial" and not isinstance(policy, str):
            try:
                pickle.dumps(policy)
            except Exception as e:
                raise ConfigError(f"the policy object cannot be sent to worker processes ({e}); pass a "
                                  "'module:attribute' string or the serial backend (workers=1)") from None
        self.backend: Backend = make_backend(name, workers, address)

    def _done(self, key: str, rec: dict) -> None:
        if key in self.cache:  # delivered twice (a retried task): counted once
            return
        self.cache[key] = rec
        if self.journal is not None:
            self.journal.add(key, rec)
        if self.progress is not None:
            self.progress.update(1)

    def run(self, tasks: list) -> list[TrialRecord]:
        """``tasks`` are ``(scenario, impulse, direction, seed, rule)``; records come back in that order."""
        keys = [trial_key(t[1], t[2], t[3]) for t in tasks]
        todo = {}
        for k, t in zip(keys, tasks):
            if k not in self.cache and k not in todo:
                todo[k] = (self.policy, self.adapter, self.timeout, *t)
        if self.progress is not None:
            self.progress.update(len(tasks) - len(todo))
        try:
            self.backend.run(_task, todo, self._done)
        except SweepAborted as e:
            where = f"; the finished trials are in {self.journal.path}" if self.journal else ""
            raise SweepAborted(f"{e}{where}; resume to run the rest") from None
        return [TrialRecord(**self.cache[k]) for k in keys]

    def close(self, terminate: bool = False) -> None:
        """Release the backend; ``terminate`` also stops running trials (an interruption)."""
        self.backend.close(terminate)
        if self.journal is not None:
            self.journal.close()
