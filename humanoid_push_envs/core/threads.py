"""BLAS threads of evaluation trials and of the worker processes the project starts (sweeps, training envs).

NumPy's and SciPy's BLAS (OpenBLAS) start one thread per core unless told otherwise. The controllers' linear
algebra is small (QP and whole-body matrices of tens to a few hundred rows), where BLAS threads cost more than
they save, and the project's workers already run one per core, so N workers with N BLAS threads each
oversubscribe N cores. The thread count also changes the order of BLAS's sums, so a closed-loop trial's
trajectory differs at the rounding level between counts (and a trial near a fall can end differently): every
trial runs with one BLAS thread, so that a sweep's records do not depend on the backend or the machine's cores.

A spawned process fixes its BLAS thread count from its environment when the library is loaded, so the count
is set in the environment that the children inherit while they are started; in this process the libraries
already loaded are limited through threadpoolctl. A count the user set (any of :data:`BLAS_THREAD_VARS`) is
kept everywhere.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator

#: The variables that OpenBLAS, OpenMP and MKL read for their thread counts.
BLAS_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def user_chose_blas_threads() -> bool:
    """Whether the environment names a BLAS thread count (then the project leaves every count alone)."""
    return any(k in os.environ for k in BLAS_THREAD_VARS)


@contextlib.contextmanager
def single_threaded_blas_children() -> Iterator[None]:
    """While active, processes started from this one use one BLAS thread each (unless the user chose a count:
    each of :data:`BLAS_THREAD_VARS` is set to 1); this process's environment is restored afterwards. This
    process's own BLAS, already loaded, is unaffected (see :func:`single_threaded_blas`)."""
    added = [] if user_chose_blas_threads() else list(BLAS_THREAD_VARS)
    for k in added:
        os.environ[k] = "1"
    try:
        yield
    finally:
        for k in added:
            os.environ.pop(k, None)


@contextlib.contextmanager
def single_threaded_blas() -> Iterator[None]:
    """While active, the BLAS libraries of this process use one thread (unless the user chose a count); their
    counts are restored afterwards. NumPy's and SciPy's (the ones the project calls) are loaded first, so that
    both are limited; a library first loaded inside the block is not."""
    if user_chose_blas_threads():
        yield
        return
    import scipy.linalg  # noqa: F401  (loads SciPy's own BLAS)
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        yield
