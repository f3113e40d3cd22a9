"""Worker processes get one BLAS thread each (humanoid_push_envs.core.threads); a count the user set is kept."""

from __future__ import annotations

import os

import pytest

from humanoid_push_envs.core.threads import BLAS_THREAD_VARS, single_threaded_blas_children
from humanoid_push_envs.evaluation.backends import ProcessBackend


def _blas_env(_args) -> dict[str, str | None]:
    return {k: os.environ.get(k) for k in BLAS_THREAD_VARS}


@pytest.fixture
def no_blas_vars(monkeypatch):
    for k in BLAS_THREAD_VARS:
        monkeypatch.delenv(k, raising=False)


def _in_workers() -> list[dict]:
    backend = ProcessBackend(2)
    results: list[dict] = []
    try:
        backend.run(_blas_env, {str(i): None for i in range(4)}, lambda key, r: results.append(r))
    finally:
        backend.close()
    return results


def test_process_workers_run_one_blas_thread_and_the_driver_is_unchanged(no_blas_vars):
    results = _in_workers()
    assert len(results) == 4 and all(r == {k: "1" for k in BLAS_THREAD_VARS} for r in results)
    assert all(k not in os.environ for k in BLAS_THREAD_VARS)  # restored in the driver


def test_a_count_the_user_set_is_inherited_as_it_is(no_blas_vars, monkeypatch):
    monkeypatch.setenv("OMP_NUM_THREADS", "3")
    assert all(r == {"OMP_NUM_THREADS": "3", "OPENBLAS_NUM_THREADS": None, "MKL_NUM_THREADS": None}
               for r in _in_workers())
    with single_threaded_blas_children():
        assert os.environ["OMP_NUM_THREADS"] == "3" and "OPENBLAS_NUM_THREADS" not in os.environ


def test_the_environment_is_restored_when_the_block_raises(no_blas_vars):
    with pytest.raises(RuntimeError), single_threaded_blas_children():
        assert os.environ["OPENBLAS_NUM_THREADS"] == "1"
        raise RuntimeError("boom")
    assert all(k not in os.environ for k in BLAS_THREAD_VARS)
