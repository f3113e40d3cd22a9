"""Sweeps of the protocol: impulse x direction x seed grids, and the maximum recoverable impulse per
direction by bracketing and bisection. Trials run in worker processes (spawned, one trial per task, results
in submission order), so a parallel sweep returns exactly what a serial one does for the same seeds."""

from __future__ import annotations

import multiprocessing
import os
import pickle
from concurrent.futures import ProcessPoolExecutor

from humanoid_push_envs.core.errors import ConfigError, check_range
from humanoid_push_envs.evaluation.policies import policy_factory
from humanoid_push_envs.evaluation.protocol import DEFAULT_RULE, PushScenario, SuccessRule, TrialRecord, run_trial
from humanoid_push_envs.evaluation.results import EvaluationResult

_FACTORIES: dict = {}


def _task(args) -> dict:
    policy, scenario, impulse, direction, seed, rule = args
    key = policy if isinstance(policy, str) else id(policy)
    if key not in _FACTORIES:
        _FACTORIES[key] = policy_factory(policy)
    return run_trial(scenario, _FACTORIES[key], impulse, direction, seed, rule).as_dict()


class _Runner:
    """Runs batches of trials serially or on a process pool that lives for the whole sweep."""

    def __init__(self, policy, workers: int, progress):
        self.policy, self.workers, self.progress = policy, workers, progress
        self.pool = None
        if workers > 1:
            if not isinstance(policy, str):
                try:
                    pickle.dumps(policy)
                except Exception as e:
                    raise ConfigError(f"the policy object cannot be sent to worker processes ({e}); pass a "
                                      "'module:attribute' string or workers=1") from None
            self.pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"))

    def run(self, tasks: list) -> list[TrialRecord]:
        args = [(self.policy, *t) for t in tasks]
        it = self.pool.map(_task, args, chunksize=1) if self.pool else map(_task, args)
        out = []
        for rec in it:
            out.append(TrialRecord(**rec))
            if self.progress is not None:
                self.progress.update(1)
        return out

    def close(self):
        if self.pool:
            self.pool.shutdown()


def evaluate(policy, scenario: PushScenario, impulses=(), directions=(0.0,), seeds=(0, 1, 2),
             rule: SuccessRule = DEFAULT_RULE, bisect: bool = True, resolution: float = 0.5,
             max_impulse: float = 200.0, bisect_success: float = 1.0, workers: int | None = None,
             progress: bool = False, policy_name: str | None = None) -> EvaluationResult:
    """Evaluate ``policy`` (a ``"module:attribute"`` string, or a picklable policy/factory object).

    Args:
        impulses: grid impulses (N·s) for the success curves; may be empty.
        directions: push directions (degrees, 0 forward, 90 left).
        seeds: evaluation seeds (env reset seeds), the same for every impulse and direction.
        bisect: also find the maximum recoverable impulse per direction: the largest J whose success rate
            over ``seeds`` is at least ``bisect_success``, bracketed by doubling from 10 N·s up to
            ``max_impulse`` and then bisected to ``resolution`` N·s.
        workers: worker processes (default: all cores; 1 runs in this process).
    """
    check_range("resolution", resolution, 1e-3, 100.0)
    check_range("max_impulse", max_impulse, resolution, 1e5)
    check_range("bisect_success", bisect_success, 0.0, 1.0, lo_open=True)
    directions, seeds = [float(d) for d in directions], [int(s) for s in seeds]
    impulses = [check_range("impulse", j, 0.0, 1e5) for j in impulses]
    if not directions or not seeds:
        raise ConfigError("directions and seeds must not be empty")
    workers = os.cpu_count() or 1 if workers is None else int(check_range("workers", workers, 1, 256))
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(impulses) * len(directions) * len(seeds), unit="trial", desc="push trials")
    runner = _Runner(policy, workers, bar)
    try:
        grid = runner.run([(scenario, j, d, s, rule) for j in impulses for d in directions for s in seeds])
        maxima, bisect_records = (_bisect(runner, scenario, directions, seeds, rule, resolution, max_impulse,
                                          bisect_success, bar) if bisect else ({}, []))
    finally:
        runner.close()
        if bar is not None:
            bar.close()
    name = policy_name or (policy if isinstance(policy, str) else type(policy).__name__)
    return EvaluationResult.build(name, scenario, rule, impulses, directions, seeds, grid, bisect_records, maxima,
                                  resolution, bisect_success)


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
