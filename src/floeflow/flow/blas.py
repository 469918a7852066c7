"""The flow's dense linear algebra on one BLAS thread, so that a case gives the same numbers
whatever thread settings the process has (docs/design.md, "5. Flow").

A threaded BLAS (OpenBLAS, MKL) splits a factorisation or a product among its threads and sums
the parts in an order that depends on their number, so the double-body source strengths, and
with them every flow value, move at round-off (1e-14 m/s in the velocities at the floes) between
a direct `floeflow run` (numpy's OpenBLAS takes every core) and a Dask sweep worker (which starts
with ``OPENBLAS_NUM_THREADS=1``); the floe field is chaotic and amplifies that. `one_blas_thread`
limits the BLAS libraries of the process to one thread while the wrapped function runs
(threadpoolctl, https://github.com/joblib/threadpoolctl) and restores them after it.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import ParamSpec, TypeVar

from threadpoolctl import threadpool_limits

P = ParamSpec("P")
R = TypeVar("R")


def one_blas_thread(fn: Callable[P, R]) -> Callable[P, R]:
    """``fn`` run with every BLAS library of the process limited to one thread."""

    @functools.wraps(fn)
    def pinned(*args: P.args, **kwargs: P.kwargs) -> R:
        with threadpool_limits(limits=1, user_api="blas"):
            return fn(*args, **kwargs)

    return pinned
