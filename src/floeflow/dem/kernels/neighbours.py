"""Verlet pair list from a cell list: O(n) build, pairs within r_i + r_j + skin."""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray


@njit(cache=True)
def _cell_sort(
    pos: NDArray[np.float64], cutoff: float
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64], float, float, float, int, int]:
    """Counting sort of floes into square cells of side >= ``cutoff`` [m]."""
    n = pos.shape[0]
    xmin, xmax, ymin, ymax = np.inf, -np.inf, np.inf, -np.inf
    for i in range(n):
        xmin = min(xmin, pos[i, 0])
        xmax = max(xmax, pos[i, 0])
        ymin = min(ymin, pos[i, 1])
        ymax = max(ymax, pos[i, 1])
    size = cutoff
    ncx = int((xmax - xmin) / size) + 1
    ncy = int((ymax - ymin) / size) + 1
    limit = 4 * n + 64
    if ncx * ncy > limit:  # sparse field: coarser cells keep memory O(n)
        size *= math.sqrt(ncx * ncy / limit) * 1.01
        ncx = int((xmax - xmin) / size) + 1
        ncy = int((ymax - ymin) / size) + 1
    ncell = ncx * ncy
    cell = np.empty(n, dtype=np.int64)
    start = np.zeros(ncell + 1, dtype=np.int64)
    for i in range(n):
        cx = int((pos[i, 0] - xmin) / size)
        cy = int((pos[i, 1] - ymin) / size)
        c = cy * ncx + cx
        cell[i] = c
        start[c + 1] += 1
    for c in range(ncell):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    members = np.empty(n, dtype=np.int64)
    for i in range(n):
        c = cell[i]
        members[fill[c]] = i
        fill[c] += 1
    return cell, start, members, xmin, ymin, size, ncx, ncy


@njit(cache=True)
def _scan_chunk(
    lo: int,
    hi: int,
    pos: NDArray[np.float64],
    radius: NDArray[np.float64],
    skin: float,
    cell: NDArray[np.int64],
    start: NDArray[np.int64],
    members: NDArray[np.int64],
    ncx: int,
    ncy: int,
    fill: bool,
    counts: NDArray[np.int64],
    offsets: NDArray[np.int64],
    pair_i: NDArray[np.int64],
    pair_j: NDArray[np.int64],
) -> None:
    """Count (``fill`` False, into ``counts[i + 1]``) or list the pairs (i, j > i) of floes
    lo..hi-1."""
    for i in range(lo, hi):
        cx = cell[i] % ncx
        cy = cell[i] // ncx
        xi = pos[i, 0]
        yi = pos[i, 1]
        ri = radius[i] + skin
        p = offsets[i] if fill else 0
        for gy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for gx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                g = gy * ncx + gx
                for q in range(start[g], start[g + 1]):
                    j = members[q]
                    if j > i:
                        dx = pos[j, 0] - xi
                        dy = pos[j, 1] - yi
                        cut = ri + radius[j]
                        if dx * dx + dy * dy < cut * cut:
                            if fill:
                                pair_i[p] = i
                                pair_j[p] = j
                            p += 1
        if not fill:
            counts[i + 1] = p


@njit(cache=True)
def _cells_for(
    pos: NDArray[np.float64], radius: NDArray[np.float64], skin: float
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64], int, int]:
    """Cell list for a Verlet list with ``skin`` [m]: (cell of each floe, CSR start, members,
    ncx, ncy), cells of side >= 2 max(r) + skin."""
    rmax = 0.0
    for i in range(pos.shape[0]):
        rmax = max(rmax, radius[i])
    cell, start, members, _, _, _, ncx, ncy = _cell_sort(pos, 2.0 * rmax + skin)
    return cell, start, members, ncx, ncy


@njit(cache=True)
def _pair_arrays(
    counts: NDArray[np.int64],
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64]]:
    """CSR offsets from per-floe pair counts (``counts[i + 1]``) and the empty pair arrays."""
    offsets = np.cumsum(counts)
    m = offsets[-1]
    return offsets, np.empty(m, dtype=np.int64), np.empty(m, dtype=np.int64)


@njit(cache=True, parallel=True)
def build_pairs(
    pos: NDArray[np.float64],
    radius: NDArray[np.float64],
    skin: float,
    n_threads: int,
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64]]:
    """Verlet half list: pairs (i, j), i < j, |x_i - x_j| < r_i + r_j + skin.

    Parameters
    ----------
    pos : (n, 2) centres [m]; radius : (n,) [m]; skin : Verlet skin [m]; n_threads : chunks.

    Returns
    -------
    offsets : (n + 1,) CSR offsets; the pairs of i are ``offsets[i]:offsets[i + 1]``.
    pair_i, pair_j : (m,) floe indices, grouped by i.
    """
    n = pos.shape[0]
    cell, start, members, ncx, ncy = _cells_for(pos, radius, skin)
    counts = np.zeros(n + 1, dtype=np.int64)
    dummy = np.zeros(0, dtype=np.int64)
    for t in prange(n_threads):
        lo, hi = t * n // n_threads, (t + 1) * n // n_threads
        _scan_chunk(
            lo, hi, pos, radius, skin, cell, start, members, ncx, ncy, False, counts,
            dummy, dummy, dummy,
        )  # fmt: skip
    offsets, pair_i, pair_j = _pair_arrays(counts)
    for t in prange(n_threads):
        lo, hi = t * n // n_threads, (t + 1) * n // n_threads
        _scan_chunk(
            lo, hi, pos, radius, skin, cell, start, members, ncx, ncy, True, counts,
            offsets, pair_i, pair_j,
        )  # fmt: skip
    return offsets, pair_i, pair_j


@njit(cache=True, parallel=True)
def carry_springs(
    new_offsets: NDArray[np.int64],
    new_j: NDArray[np.int64],
    old_offsets: NDArray[np.int64],
    old_j: NDArray[np.int64],
    old_spring: NDArray[np.float64],
    old_touch: NDArray[np.int8],
    n_threads: int,
) -> tuple[NDArray[np.float64], NDArray[np.int8]]:
    """Tangential springs of the new pair list, copied from the old list by matching (i, j)."""
    n = new_offsets.shape[0] - 1
    m = new_j.shape[0]
    spring = np.zeros((m, 2))
    touch = np.zeros(m, dtype=np.int8)
    for t in prange(n_threads):
        _carry_chunk(
            t * n // n_threads,
            (t + 1) * n // n_threads,
            new_offsets,
            new_j,
            old_offsets,
            old_j,
            old_spring,
            old_touch,
            spring,
            touch,
        )
    return spring, touch


@njit(cache=True)
def _carry_chunk(
    lo: int,
    hi: int,
    new_offsets: NDArray[np.int64],
    new_j: NDArray[np.int64],
    old_offsets: NDArray[np.int64],
    old_j: NDArray[np.int64],
    old_spring: NDArray[np.float64],
    old_touch: NDArray[np.int8],
    spring: NDArray[np.float64],
    touch: NDArray[np.int8],
) -> None:
    """Copy the springs of floes lo..hi-1 from the old pair list to the new one."""
    for i in range(lo, hi):
        a = old_offsets[i]
        b = old_offsets[i + 1]
        if a == b:
            continue
        for p in range(new_offsets[i], new_offsets[i + 1]):
            j = new_j[p]
            for q in range(a, b):
                if old_j[q] == j:
                    spring[p, 0] = old_spring[q, 0]
                    spring[p, 1] = old_spring[q, 1]
                    touch[p] = old_touch[q]
                    break


@njit(cache=True)
def build_pairs_serial(
    pos: NDArray[np.float64], radius: NDArray[np.float64], skin: float
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64]]:
    """`build_pairs` (half list) on the calling thread only: no thread pool, for small fields
    and for callers inside a thread pool."""
    n = pos.shape[0]
    cell, start, members, ncx, ncy = _cells_for(pos, radius, skin)
    counts = np.zeros(n + 1, dtype=np.int64)
    dummy = np.zeros(0, dtype=np.int64)
    _scan_chunk(
        0, n, pos, radius, skin, cell, start, members, ncx, ncy, False, counts, dummy,
        dummy, dummy,
    )  # fmt: skip
    offsets, pair_i, pair_j = _pair_arrays(counts)
    _scan_chunk(
        0, n, pos, radius, skin, cell, start, members, ncx, ncy, True, counts, offsets,
        pair_i, pair_j,
    )  # fmt: skip
    return offsets, pair_i, pair_j


@njit(cache=True)
def carry_springs_serial(
    new_offsets: NDArray[np.int64],
    new_j: NDArray[np.int64],
    old_offsets: NDArray[np.int64],
    old_j: NDArray[np.int64],
    old_spring: NDArray[np.float64],
    old_touch: NDArray[np.int8],
) -> tuple[NDArray[np.float64], NDArray[np.int8]]:
    """`carry_springs` on the calling thread only."""
    m = new_j.shape[0]
    spring = np.zeros((m, 2))
    touch = np.zeros(m, dtype=np.int8)
    _carry_chunk(
        0,
        new_offsets.shape[0] - 1,
        new_offsets,
        new_j,
        old_offsets,
        old_j,
        old_spring,
        old_touch,
        spring,
        touch,
    )
    return spring, touch
