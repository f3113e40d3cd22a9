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


def _blas_counts(_args=None) -> list[int]:
    """This process's BLAS libraries' thread counts (NumPy's and SciPy's)."""
    import threadpoolctl

    return [i["num_threads"] for i in threadpoolctl.threadpool_info() if i["user_api"] == "blas"]


def test_serial_trials_run_one_blas_thread_and_restore_the_count(no_blas_vars):
    import scipy.linalg  # noqa: F401  (both BLAS libraries loaded before the counts are read)

    from humanoid_push_envs.core.threads import single_threaded_blas
    from humanoid_push_envs.evaluation.backends import SerialBackend

    before = _blas_counts()
    seen: list = []
    SerialBackend().run(_blas_counts, {"a": None}, lambda k, r: seen.append(r))
    assert seen[0] and set(seen[0]) == {1}  # NumPy's and SciPy's BLAS
    assert _blas_counts() == before
    with single_threaded_blas():
        assert set(_blas_counts()) == {1}


def test_a_stepping_sweep_gives_the_same_records_serial_and_in_processes(no_blas_vars):
    """The stepping policy's closed loop differs at 1e-10 between BLAS thread counts (its peak COM offset, forward
    at 30 N·s); with one thread in every trial the serial and process backends agree bit for bit."""
    from humanoid_push_envs.evaluation import PushScenario, evaluate

    sc = PushScenario(env_kwargs={"model": "thesis72"})
    runs = [evaluate("hpe_baselines.stepping.policy:prmpc_dbfc", sc, impulses=[30.0], directions=[0.0],
                     seeds=[0, 1], bisect=False, workers=w, backend=b) for w, b in ((1, "serial"), (2, "process"))]
    assert [r.as_dict() for r in runs[0].records] == [r.as_dict() for r in runs[1].records]
    assert all(r.success and r.steps_taken >= 1 for r in runs[0].records)
