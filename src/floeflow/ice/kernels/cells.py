"""Cell lists, exact overlap checks and the circle-circle overlap (lens) area."""

# ruff: noqa: NPY002  (numba kernels use the np.random API, seeded per call)
from __future__ import annotations

import math

import numpy as np
from numba import njit

X_WALLS = 0
X_PERIODIC = 1
X_CENTRE = 2


@njit(cache=True)
def grid_shape(x_lo, x_hi, y_lo, y_hi, cell_m):  # type: ignore[no-untyped-def]
    """Number of cells (ncx, ncy) of size >= cell_m covering the box."""
    ncx = max(1, math.floor((x_hi - x_lo) / cell_m))
    ncy = max(1, math.floor((y_hi - y_lo) / cell_m))
    return ncx, ncy


@njit(cache=True)
def cell_of(x, y, x_lo, x_hi, y_lo, y_hi, ncx, ncy, x_mode):  # type: ignore[no-untyped-def]
    """Cell (cx, cy) of a point; points outside are clipped to the edge cells (x_mode 1 wraps)."""
    lx = x_hi - x_lo
    xx = x - x_lo
    if x_mode == 1:
        xx = xx % lx
    cx = math.floor(xx / lx * ncx)
    cy = math.floor((y - y_lo) / (y_hi - y_lo) * ncy)
    cx = min(max(cx, 0), ncx - 1)
    cy = min(max(cy, 0), ncy - 1)
    return cx, cy


@njit(cache=True)
def build_cells(x, y, x_lo, x_hi, y_lo, y_hi, ncx, ncy, x_mode):  # type: ignore[no-untyped-def]
    """Counting-sort cell list. Returns (start, items): the floes of cell c = cx * ncy + cy are
    items[start[c]:start[c + 1]]."""
    n = x.size
    nc = ncx * ncy
    cid = np.empty(n, np.int64)
    start = np.zeros(nc + 1, np.int64)
    for i in range(n):
        cx, cy = cell_of(x[i], y[i], x_lo, x_hi, y_lo, y_hi, ncx, ncy, x_mode)
        c = cx * ncy + cy
        cid[i] = c
        start[c + 1] += 1
    for c in range(nc):
        start[c + 1] += start[c]
    fill = start[:nc].copy()
    items = np.empty(n, np.int64)
    for i in range(n):
        items[fill[cid[i]]] = i
        fill[cid[i]] += 1
    return start, items


@njit(cache=True)
def neighbour_cols(cx, ncx, x_mode, out):  # type: ignore[no-untyped-def]
    """Fill ``out`` with the distinct x-cells adjacent to cx (itself included); return the count."""
    k = 0
    for d in (-1, 0, 1):
        c = cx + d
        if x_mode == 1:
            c = c % ncx
        elif c < 0 or c >= ncx:
            continue
        dup = False
        for m in range(k):
            if out[m] == c:
                dup = True
        if not dup:
            out[k] = c
            k += 1
    return k


@njit(cache=True)
def min_image(dx, period, x_mode):  # type: ignore[no-untyped-def]
    if x_mode == 1:
        return dx - period * math.floor(dx / period + 0.5)
    return dx


@njit(cache=True)
def count_violations(x, y, r, x_lo, x_hi, y_lo, y_hi, x_mode, cell_m, n_check=-1):  # type: ignore[no-untyped-def]
    """Exact check of a field. Returns (n_overlapping_pairs, n_boundary_violations).

    A pair overlaps when its centre distance^2 < (r_i + r_j)^2 (touching is allowed).
    ``cell_m`` must be >= 2 max(r). With ``n_check`` >= 0 only floes 0..n_check-1 are checked
    (against each other and against all later floes, e.g. fixed obstacles).
    """
    n = x.size if n_check < 0 else n_check
    period = x_hi - x_lo
    n_bound = 0
    for i in range(n):
        if y[i] - r[i] < y_lo or y[i] + r[i] > y_hi:
            n_bound += 1
        elif x_mode == 0 and (x[i] - r[i] < x_lo or x[i] + r[i] > x_hi):
            n_bound += 1
        elif x_mode != 0 and (x[i] < x_lo or x[i] >= x_hi):
            n_bound += 1
    ncx, ncy = grid_shape(x_lo, x_hi, y_lo, y_hi, cell_m)
    start, items = build_cells(x, y, x_lo, x_hi, y_lo, y_hi, ncx, ncy, x_mode)
    cols = np.empty(3, np.int64)
    n_pair = 0
    for i in range(n):
        cx, cy = cell_of(x[i], y[i], x_lo, x_hi, y_lo, y_hi, ncx, ncy, x_mode)
        nk = neighbour_cols(cx, ncx, x_mode, cols)
        for a in range(nk):
            for cyy in range(max(cy - 1, 0), min(cy + 2, ncy)):
                c = cols[a] * ncy + cyy
                for s in range(start[c], start[c + 1]):
                    j = items[s]
                    if j <= i:
                        continue
                    dx = min_image(x[i] - x[j], period, x_mode)
                    dy = y[i] - y[j]
                    rs = r[i] + r[j]
                    if dx * dx + dy * dy < rs * rs:
                        n_pair += 1
    return n_pair, n_bound


@njit(cache=True)
def lens_area(d, r1, r2):  # type: ignore[no-untyped-def]
    """Overlap area of two circles of radii r1, r2 whose centres are d apart [m^2]."""
    if d >= r1 + r2:
        return 0.0
    rmin = min(r1, r2)
    if d <= abs(r1 - r2):
        return math.pi * rmin * rmin
    c1 = (d * d + r1 * r1 - r2 * r2) / (2.0 * d * r1)
    c2 = (d * d + r2 * r2 - r1 * r1) / (2.0 * d * r2)
    c1 = min(1.0, max(-1.0, c1))
    c2 = min(1.0, max(-1.0, c2))
    k = (-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2)
    return r1 * r1 * math.acos(c1) + r2 * r2 * math.acos(c2) - 0.5 * math.sqrt(max(k, 0.0))


@njit(cache=True)
def random_spot(ri, x_lo, x_hi, y_lo, y_hi, x_mode):  # type: ignore[no-untyped-def]
    """A uniformly random centre [m] for a floe of radius ``ri`` in the box: fully inside in y,
    and in x too when ``x_mode`` is 0 (inside), anywhere in [x_lo, x_hi) when periodic."""
    if x_mode == 0:
        qx = x_lo + ri + np.random.random() * (x_hi - x_lo - 2.0 * ri)
    else:
        qx = x_lo + np.random.random() * (x_hi - x_lo)
        if qx >= x_hi:
            qx = x_lo
    qy = y_lo + ri + np.random.random() * (y_hi - y_lo - 2.0 * ri)
    return qx, qy


@njit(cache=True)
def move_item(i, old, new, items, count, slot):  # type: ignore[no-untyped-def]
    """Move item ``i`` from cell ``old`` to cell ``new`` of a fixed-capacity cell table:
    ``items[c, :count[c]]`` are the items of cell c and ``slot[i]`` is i's place in its row (the
    last item of ``old`` fills the hole)."""
    last = items[old, count[old] - 1]
    items[old, slot[i]] = last
    slot[last] = slot[i]
    count[old] -= 1
    items[new, count[new]] = i
    slot[i] = count[new]
    count[new] += 1
