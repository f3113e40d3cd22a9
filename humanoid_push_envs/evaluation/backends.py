"""Where a sweep's trials run: ``"serial"`` (this process), ``"process"`` (spawned worker processes on this
machine) or ``"ray"`` (Ray tasks on a local or existing Ray cluster, the ``ray`` extra).

A backend runs a batch of independent calls ``fn(args)`` keyed by trial and hands each result to ``done(key,
result)`` as it finishes (the runner journals it and counts progress there); the order of completion is free,
the records are put back in submission order by the runner, so every backend returns the same sweep.

Failures: a worker process that dies (killed, out of memory) makes the process backend raise
:class:`SweepAborted` at once; Ray re-runs a task whose worker died up to ``retries`` times (its result is
still delivered once, so nothing is counted twice) and raises :class:`SweepAborted` when the retries are spent.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol

from humanoid_push_envs.core.distributed import RayConnection
from humanoid_push_envs.core.errors import ConfigError, HumanoidPushError, check_choice, check_range
from humanoid_push_envs.core.threads import single_threaded_blas, single_threaded_blas_children

#: The backends' names.
BACKENDS = ("serial", "process", "ray")

Done = Callable[[str, Any], None]


class SweepAborted(HumanoidPushError, RuntimeError):
    """A sweep stopped before its end (a worker died); the finished trials are in the journal."""


class Backend(Protocol):
    def run(self, fn: Callable[[Any], Any], items: dict[str, Any], done: Done) -> None:
        """Call ``fn(args)`` for every ``key: args`` of ``items``; ``done(key, result)`` as each finishes."""

    def close(self, terminate: bool = False) -> None:
        """Release the workers; ``terminate`` also stops running calls (an interruption)."""


class SerialBackend:
    """The calls one after the other in this process, each with one BLAS thread (as a process worker's)."""

    def run(self, fn, items, done) -> None:
        for key, args in items.items():
            with single_threaded_blas():
                result = fn(args)
            done(key, result)

    def close(self, terminate: bool = False) -> None:
        pass


def _worker_init() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the driver decides; it terminates the workers itself


class ProcessBackend:
    """A spawned process pool that lives for the whole sweep; each worker uses one BLAS thread
    (:mod:`humanoid_push_envs.core.threads`)."""

    def __init__(self, workers: int):
        self.pool: ProcessPoolExecutor | None = ProcessPoolExecutor(
            workers, mp_context=multiprocessing.get_context("spawn"), initializer=_worker_init)

    def run(self, fn, items, done) -> None:
        assert self.pool is not None, "the backend was closed"
        with single_threaded_blas_children():  # the pool starts its workers as the calls are submitted
            pending = {self.pool.submit(fn, args): key for key, args in items.items()}
        try:
            while pending:
                finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in finished:
                    done(pending.pop(fut), fut.result())
        except BrokenProcessPool as e:
            raise SweepAborted(f"a worker process died ({e})") from None

    def close(self, terminate: bool = False) -> None:
        if self.pool is None:
            return
        workers = list((getattr(self.pool, "_processes", None) or {}).values())  # no public API before 3.14
        self.pool.shutdown(wait=not terminate, cancel_futures=True)
        if terminate:
            for p in workers:
                p.terminate()
            for p in workers:
                p.join(5)
        self.pool = None


class RayBackend:
    """Each call is a Ray task of ``cpus_per_task`` CPUs; ``address`` None starts a local Ray with ``workers``
    CPUs."""

    def __init__(self, workers: int | None, address: str | None = None, retries: int = 3,
                 cpus_per_task: float = 1.0):
        self.retries = int(check_range("retries", retries, 0, 100))
        self.cpus_per_task = check_range("cpus_per_task", cpus_per_task, 0.0, 1024.0, lo_open=True)
        self.conn: RayConnection | None = RayConnection(address, workers if address is None else None)
        self.ray = self.conn.ray
        self._remote: dict[Callable, Any] = {}
        self._pending: dict[Any, str] = {}

    def run(self, fn, items, done) -> None:
        ray = self.ray
        if fn not in self._remote:
            self._remote[fn] = ray.remote(fn).options(num_cpus=self.cpus_per_task, max_retries=self.retries)
        task = self._remote[fn]
        self._pending = {task.remote(args): key for key, args in items.items()}
        while self._pending:
            # A timeout keeps the driver responsive to Ctrl-C / SIGTERM between completions.
            ready, _ = ray.wait(list(self._pending), num_returns=1, timeout=1.0)
            if ready:
                ready, _ = ray.wait(list(self._pending), num_returns=len(self._pending), timeout=0)
            for ref in ready:
                key = self._pending.pop(ref)
                try:
                    result = ray.get(ref)
                except ray.exceptions.RayTaskError as e:  # the call raised: the same error as in this process
                    raise e.as_instanceof_cause() from None
                except ray.exceptions.RayError as e:  # a worker died more often than the retries allow
                    raise SweepAborted(f"a Ray task failed after {self.retries} retries "
                                       f"({type(e).__name__}: {e})") from None
                done(key, result)

    def close(self, terminate: bool = False) -> None:
        if self.conn is None:
            return
        if terminate and not self.conn.local:
            # On a cluster that outlives the sweep, stop the queued and running tasks. A local Ray started for
            # the sweep is shut down with its workers instead: force-cancelling a task whose reply is in flight
            # can trip an internal check of Ray (2.60) and abort the driver.
            for ref in self._pending:
                try:
                    self.ray.cancel(ref, force=False)
                except Exception:  # already finished or gone: nothing to stop
                    pass
        self._pending = {}
        self.conn.close()
        self.conn = None


def backend_name(name: str | None, workers: int, address: str | None = None) -> str:
    """The backend to use: ``name`` checked, or for None ``"serial"`` with one worker and ``"process"`` with more."""
    if name is not None:
        check_choice("backend", name, BACKENDS)
    if address is not None and name != "ray":
        raise ConfigError(f"address={address!r} is a Ray cluster address: it needs backend='ray'")
    if name is None:
        return "serial" if workers == 1 else "process"
    return name


def make_backend(name: str | None, workers: int | None, address: str | None = None, retries: int = 3,
                 cpus_per_task: float = 1.0) -> Backend:
    """The backend :func:`backend_name` picks, started (``retries`` and ``cpus_per_task``: Ray only).
    ``workers`` None: all cores (process), the whole local machine or cluster (Ray)."""
    name = backend_name(name, workers or 1, address)
    if name == "serial":
        return SerialBackend()
    if name == "process":
        return ProcessBackend(workers or os.cpu_count() or 1)
    return RayBackend(workers, address, retries, cpus_per_task)
