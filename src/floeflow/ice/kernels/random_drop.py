"""Algorithm I of the reference study (Section 2.3): random drop, then per floe a 360-degree
vicinity search for free space, else random re-placement, repeated until nothing overlaps."""

# ruff: noqa: NPY002  (numba kernels use the np.random API, seeded per call)
from __future__ import annotations

import math

import numpy as np
from numba import njit

from floeflow.ice.kernels.cells import (
    cell_of,
    grid_shape,
    min_image,
    move_item,
    neighbour_cols,
    random_spot,
)


@njit(cache=True)
def _violates(i, qx, qy, x, y, r, x_lo, x_hi, y_lo, y_hi, x_mode, ncx, ncy, items, count, cols):  # type: ignore[no-untyped-def]
    """True if floe i at (qx, qy) crosses a boundary or overlaps another floe."""
    ri = r[i]
    if qy - ri < y_lo or qy + ri > y_hi:
        return True
    if x_mode == 0 and (qx - ri < x_lo or qx + ri > x_hi):
        return True
    if x_mode == 1 and (qx < x_lo or qx >= x_hi):
        return True
    period = x_hi - x_lo
    cx, cy = cell_of(qx, qy, x_lo, x_hi, y_lo, y_hi, ncx, ncy, x_mode)
    nk = neighbour_cols(cx, ncx, x_mode, cols)
    for a in range(nk):
        for cyy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            c = cols[a] * ncy + cyy
            for s in range(count[c]):
                j = items[c, s]
                if j == i:
                    continue
                dx = min_image(qx - x[j], period, x_mode)
                dy = qy - y[j]
                rs = ri + r[j]
                if dx * dx + dy * dy < rs * rs:
                    return True
    return False


@njit(cache=True)
def random_drop(  # type: ignore[no-untyped-def]
    x,
    y,
    r,
    x_lo,
    x_hi,
    y_lo,
    y_hi,
    x_mode,
    seed,
    drop,
    n_dir,
    n_ring,
    ring_step,
    n_random_tries,
    n_sweeps,
    cap,
):
    """Run up to ``n_sweeps`` sweeps of Algorithm I in place on (x, y).

    Parameters: ``drop`` (bool) first drops every floe at a random position; ``n_dir`` directions
    (360 / n_dir degrees apart) on each of ``n_ring`` rings at distances k * ring_step * r_i around
    the floe; up to ``n_random_tries`` random spots when the vicinity is full; ``cap`` floes per
    cell at most. ``x_mode`` 0 (walls) or 1 (periodic).

    Returns (status, sweeps, n_moved_last): status 0 = no violation left, 1 = still violations,
    -1 = a cell overflowed (call again with a larger cap).
    """
    np.random.seed(seed)
    n = r.size
    if drop:
        for i in range(n):
            x[i], y[i] = random_spot(r[i], x_lo, x_hi, y_lo, y_hi, x_mode)
    cell_m = 2.0 * r.max()
    ncx, ncy = grid_shape(x_lo, x_hi, y_lo, y_hi, cell_m)
    nc = ncx * ncy
    items = np.empty((nc, cap), np.int64)
    count = np.zeros(nc, np.int64)
    home = np.empty(n, np.int64)
    slot = np.empty(n, np.int64)
    for i in range(n):
        cx, cy = cell_of(x[i], y[i], x_lo, x_hi, y_lo, y_hi, ncx, ncy, x_mode)
        c = cx * ncy + cy
        if count[c] >= cap:
            return -1, 0, n
        items[c, count[c]] = i
        home[i] = c
        slot[i] = count[c]
        count[c] += 1
    cols = np.empty(3, np.int64)
    moved = n
    sweep = 0
    for sweep in range(n_sweeps):
        moved = 0
        for i in range(n):
            args = (x, y, r, x_lo, x_hi, y_lo, y_hi, x_mode, ncx, ncy, items, count, cols)
            if not _violates(i, x[i], y[i], *args):
                continue
            moved += 1
            qx = x[i]
            qy = y[i]
            found = False
            th0 = 2.0 * math.pi * np.random.random()
            for ring in range(1, n_ring + 1):
                s = ring * ring_step * r[i]
                for a in range(n_dir):
                    th = th0 + 2.0 * math.pi * a / n_dir
                    qx = x[i] + s * math.cos(th)
                    qy = y[i] + s * math.sin(th)
                    if x_mode == 1:
                        qx = x_lo + (qx - x_lo) % (x_hi - x_lo)
                    if not _violates(i, qx, qy, *args):
                        found = True
                        break
                if found:
                    break
            if not found:
                # re-place at random: the first free one of n_random_tries random spots,
                # else the last spot tried
                for _ in range(n_random_tries):
                    qx, qy = random_spot(r[i], x_lo, x_hi, y_lo, y_hi, x_mode)
                    if not _violates(i, qx, qy, *args):
                        break
            # move floe i to (qx, qy) and update its cell
            cx, cy = cell_of(qx, qy, x_lo, x_hi, y_lo, y_hi, ncx, ncy, x_mode)
            c = cx * ncy + cy
            old = home[i]
            if c != old:
                if count[c] >= cap:
                    return -1, sweep, moved
                move_item(i, old, c, items, count, slot)
                home[i] = c
            x[i] = qx
            y[i] = qy
        if moved == 0:
            return 0, sweep + 1, 0
    return 1, sweep + 1, moved
