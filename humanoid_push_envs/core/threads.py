"""BLAS threads of the worker processes the project starts (evaluation sweeps, vectorized training envs).

NumPy's BLAS (OpenBLAS) starts one thread per core unless told otherwise. The controllers' linear algebra is
small (QP and whole-body matrices of tens to a few hundred rows), where BLAS threads cost more than they save,
and the project's workers already run one per core, so N workers with N BLAS threads each oversubscribe N
cores. A spawned process fixes its BLAS thread count from its environment when NumPy is first imported, so
the count is set in the environment that the children inherit while they are started; a count the user set
is kept.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator

#: The variables that OpenBLAS, OpenMP and MKL read for their thread counts.
BLAS_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


@contextlib.contextmanager
def single_threaded_blas_children() -> Iterator[None]:
    """While active, processes started from this one use one BLAS thread each (where the user set none of
    :data:`BLAS_THREAD_VARS`, each unset one is set to 1); this process's environment is restored afterwards.
    This process's own BLAS, already loaded, is unaffected."""
    added = [k for k in BLAS_THREAD_VARS if k not in os.environ]
    if len(added) < len(BLAS_THREAD_VARS):  # the user chose a count: children inherit it as it is
        added = []
    for k in added:
        os.environ[k] = "1"
    try:
        yield
    finally:
        for k in added:
            os.environ.pop(k, None)
