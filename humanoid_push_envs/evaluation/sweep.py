"""Sweeps of the protocol: impulse x direction x seed grids, and the maximum recoverable impulse per
direction by bracketing and bisection. Trials run in this process, in spawned worker processes or as Ray
tasks (one trial per task, results put back in submission order), so a parallel sweep returns exactly what a
serial one does for the same seeds; the trial execution (journal, resume, timeout, shutdown) is
:mod:`humanoid_push_envs.evaluation.runner`'s."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

import gymnasium as gym

from humanoid_push_envs.adapter import ADAPTERS
from humanoid_push_envs.core.errors import ConfigError, check_choice, check_range
from humanoid_push_envs.evaluation.backends import backend_name
from humanoid_push_envs.evaluation.protocol import DEFAULT_RULE, PushScenario, SuccessRule, TrialRecord
from humanoid_push_envs.evaluation.results import EvaluationResult
from humanoid_push_envs.evaluation.runner import Journal, Runner, resolve_factory


def evaluate(policy, scenario: PushScenario, impulses=(), directions=(0.0,), seeds=(0, 1, 2),
             rule: SuccessRule = DEFAULT_RULE, bisect: bool = True, resolution: float = 0.5,
             max_impulse: float = 200.0, bisect_success: float = 1.0, workers: int | None = None,
             progress: bool = False, policy_name: str | None = None, adapter: str | None = None,
             journal: str | Path | None = None, resume: bool = False,
             trial_timeout: float | None = None, backend: str | None = None,
             address: str | None = None) -> EvaluationResult:
    """Evaluate ``policy`` (a ``"module:attribute"`` string, or a picklable policy/factory object).

    Args:
        impulses: grid impulses (N·s) for the success curves; may be empty.
        directions: push directions (degrees, 0 forward, 90 left).
        seeds: evaluation seeds (env reset seeds), the same for every impulse and direction.
        bisect: also find the maximum recoverable impulse per direction: the largest J whose success rate
            over ``seeds`` is at least ``bisect_success``, bracketed by doubling from 10 N·s up to
            ``max_impulse`` and then bisected to ``resolution`` N·s.
        workers: worker processes (default: all cores; 1 runs in this process); for ``backend="ray"`` without
            ``address``, the CPUs of the local Ray it starts.
        backend: ``"serial"``, ``"process"`` (spawned workers) or ``"ray"`` (Ray tasks; the ``ray`` extra);
            default: serial for one worker, else process. Every backend returns the same records in the same
            order (:mod:`humanoid_push_envs.evaluation.backends`).
        address: with ``backend="ray"``, an existing cluster to run on (``"auto"``, ``"HOST:6379"``,
            ``"ray://HOST:10001"``); None starts a local Ray for this sweep and stops it at the end.
        adapter: ``"hydraulic"`` runs a torque-mode policy through the hydraulic action adapter
            (:func:`humanoid_push_envs.adapter.adapted`); the scenario's env must then be made with
            ``action_mode="hydraulic"``.
        journal: a ``trials.jsonl`` path: every finished trial is appended there as it finishes.
        resume: continue the sweep journaled at ``journal`` (same settings): finished trials are not re-run.
        trial_timeout: wall-time limit of one trial (s); a trial over it fails with ``reason="timeout"``.
    """
    if adapter is not None:
        check_choice("adapter", adapter, tuple(ADAPTERS))
        mode = ADAPTERS[adapter][1]
        if scenario.env_kwargs.get("action_mode") != mode:
            raise ConfigError(f"adapter={adapter!r} needs env_kwargs action_mode={mode!r}, got "
                              f"{scenario.env_kwargs.get('action_mode', 'torque')!r}")
    check_range("resolution", resolution, 1e-3, 100.0)
    check_range("max_impulse", max_impulse, resolution, 1e5)
    check_range("bisect_success", bisect_success, 0.0, 1.0, lo_open=True)
    directions, seeds = [float(d) for d in directions], [int(s) for s in seeds]
    impulses = [check_range("impulse", j, 0.0, 1e5) for j in impulses]
    if not directions or not seeds:
        raise ConfigError("directions and seeds must not be empty")
    workers = os.cpu_count() or 1 if workers is None else int(check_range("workers", workers, 1, 4096))
    backend_name(backend, workers, address)  # a bad backend or a stray address fails here
    bar = None
    if progress:
        from tqdm import tqdm

        # disable=None: on a terminal only (a log file would get one long line of carriage returns)
        bar = tqdm(total=len(impulses) * len(directions) * len(seeds), unit="trial", desc="push trials", disable=None)
    if trial_timeout is not None:
        check_range("trial_timeout", trial_timeout, 0.0, 1e6, lo_open=True)
    if resume and journal is None:
        raise ConfigError("resume needs the journal of the sweep to continue (journal=..., hpe-eval --out)")
    resolve_factory(policy, adapter)  # fail fast on a bad reference or env, before any worker starts
    _check_env(scenario)
    header = {"policy": policy if isinstance(policy, str) else repr(policy), "adapter": adapter,
              "scenario": scenario.as_dict(), "rule": dataclasses.asdict(rule), "impulses": impulses,
              "directions": directions, "seeds": seeds, "bisect": bisect, "resolution": resolution,
              "max_impulse": max_impulse, "bisect_success": bisect_success, "trial_timeout": trial_timeout}
    jour = Journal(journal, header, resume) if journal is not None else None
    try:
        runner = Runner(policy, workers, bar, adapter, trial_timeout, jour, backend, address)
    except BaseException:
        if jour is not None:
            jour.close()
        raise
    interrupted = True
    try:
        grid = runner.run([(scenario, j, d, s, rule) for j in impulses for d in directions for s in seeds])
        maxima, bisect_records = (_bisect(runner, scenario, directions, seeds, rule, resolution, max_impulse,
                                          bisect_success, bar) if bisect else ({}, []))
        interrupted = False
    finally:
        runner.close(terminate=interrupted)
        if bar is not None:
            bar.close()
    name = policy_name or (policy if isinstance(policy, str) else type(policy).__name__)
    return EvaluationResult.build(name, scenario, rule, impulses, directions, seeds, grid, bisect_records, maxima,
                                  resolution, bisect_success, adapter)


def _check_env(scenario: PushScenario) -> None:
    """Make the scenario's env once here, so that bad env keywords fail before any trial, naming the field."""
    try:
        gym.make(scenario.env_id, **scenario.env_kwargs).close()
    except gym.error.Error as e:
        raise ConfigError(f"env {scenario.env_id!r} with env_kwargs {scenario.env_kwargs}: {e}") from None


def _bisect(runner, scenario, directions, seeds, rule, resolution, max_impulse, need, bar):
    records: list[TrialRecord] = []

    def recoverable(js: dict[float, float]) -> dict[float, bool]:
        tasks = [(scenario, j, d, s, rule) for d, j in js.items() for s in seeds]
        if bar is not None:
            bar.total += len(tasks)
            bar.refresh()
        recs = runner.run(tasks)
        records.extend(recs)
        out = {}
        for i, d in enumerate(js):
            chunk = recs[i * len(seeds):(i + 1) * len(seeds)]
            out[d] = sum(r.success for r in chunk) / len(chunk) >= need
        return out

    lo = {d: 0.0 for d in directions}
    hi: dict[float, float | None] = {d: None for d in directions}
    ok0 = recoverable({d: 0.0 for d in directions})
    open_dirs = [d for d in directions if ok0[d]]
    probe = {d: min(10.0, max_impulse) for d in open_dirs}
    while probe:  # bracket by doubling
        res = recoverable(probe)
        nxt = {}
        for d, j in probe.items():
            if res[d]:
                lo[d] = j
                if j < max_impulse:
                    nxt[d] = min(2 * j, max_impulse)
            else:
                hi[d] = j
        probe = nxt
    active = {d for d in open_dirs if hi[d] is not None and hi[d] - lo[d] > resolution}
    while active:
        mids = {d: 0.5 * (lo[d] + hi[d]) for d in active}
        res = recoverable(mids)
        for d, j in mids.items():
            if res[d]:
                lo[d] = j
            else:
                hi[d] = j
        active = {d for d in active if hi[d] - lo[d] > resolution}
    maxima = {d: {"impulse": lo[d], "first_failure": hi[d], "censored": ok0[d] and hi[d] is None,
                  "fails_without_push": not ok0[d]} for d in directions}
    return maxima, records
