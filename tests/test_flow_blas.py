"""The flow's dense linear algebra runs on one BLAS thread (`floeflow.flow.blas`), so a flow
comes out the same to the bit under any BLAS thread limit of the caller: a Dask sweep worker
(one thread) and a direct `floeflow run` (every core) build the same flow."""

from __future__ import annotations

import numpy as np
import pytest
from threadpoolctl import threadpool_info, threadpool_limits

from floeflow.flow import waves
from floeflow.flow.panels import DoubleBodySolution
from floeflow.hull import Hull
from test_panels import quarter_sphere, ring


def _blas_threads() -> set[int]:
    return {lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"}


def test_double_body_identical_on_one_and_two_blas_threads() -> None:
    """The quarter sphere's double-body sources (a dense solve of 368 panels: unpinned, two
    OpenBLAS threads moved them by 7e-16 and the velocities by 1e-16 from one thread) and the
    velocities they give are identical whether the caller allows one BLAS thread or two."""
    tri = quarter_sphere(24, 8)
    pts = ring(1.2)
    out = {}
    for threads in (1, 2):
        with threadpool_limits(limits=threads, user_api="blas"):
            sol = DoubleBodySolution.solve(tri, mirror_y=True, mirror_z=True)
        out[threads] = (sol.sigma, sol.velocity(pts, 1.0))
    assert np.array_equal(out[1][0], out[2][0])
    assert np.array_equal(out[1][1], out[2][1])


class _Stop(Exception):
    pass


def test_build_flow_runs_on_one_blas_thread(monkeypatch: pytest.MonkeyPatch) -> None:
    """Inside `build_flow` every BLAS library runs one thread, also when the caller allows two,
    and the caller's limit is back after it."""
    seen: list[set[int]] = []

    def spy(**_kwargs: object) -> None:
        seen.append(_blas_threads())
        raise _Stop

    monkeypatch.setattr(waves, "choose_grid", spy)
    with threadpool_limits(limits=2, user_api="blas"):
        outer = _blas_threads()
        with pytest.raises(_Stop):
            waves.build_flow(Hull.kcs(), froude=0.12)
        assert _blas_threads() == outer
    assert seen == [{1}]
