"""Disk against a hull section polygon: nearest boundary point and penetration."""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray


@njit(cache=True, inline="always")
def nearest_level(levels: NDArray[np.float64], z: float) -> int:
    """Index of the level nearest height z [m]."""
    best = 0
    dist = abs(levels[0] - z)
    for k in range(1, levels.shape[0]):
        d = abs(levels[k] - z)
        if d < dist:
            best = k
            dist = d
    return best


@njit(cache=True, inline="always")
def _nearest_on_edge(
    edges: NDArray[np.float64], e: int, x: float, y: float
) -> tuple[float, float, float]:
    """Nearest point (px, py) [m] of edge ``e`` (ax, ay, bx, by) to (x, y) and its squared
    distance [m^2]."""
    ax = edges[e, 0]
    ay = edges[e, 1]
    ex = edges[e, 2] - ax
    ey = edges[e, 3] - ay
    len2 = ex * ex + ey * ey
    s = ((x - ax) * ex + (y - ay) * ey) / len2 if len2 > 0.0 else 0.0
    s = min(1.0, max(0.0, s))
    px = ax + s * ex
    py = ay + s * ey
    return px, py, (px - x) ** 2 + (py - y) ** 2


@njit(cache=True, inline="always")
def near_section(bbox: NDArray[np.float64], level: int, x: float, y: float, r: float) -> bool:
    """Whether a disk (centre x, y, radius r [m]) reaches the bounding box of section ``level``:
    a cheap inline test before `disk_polygon`."""
    return not (
        x + r < bbox[level, 0]
        or x - r > bbox[level, 1]
        or y + r < bbox[level, 2]
        or y - r > bbox[level, 3]
    )


@njit(cache=True)
def disk_polygon(
    x: float,
    y: float,
    r: float,
    level: int,
    edges: NDArray[np.float64],
    level_offsets: NDArray[np.int64],
    bbox: NDArray[np.float64],
    bin_x0: NDArray[np.float64],
    bin_dx: NDArray[np.float64],
    bin_count: NDArray[np.int64],
    bin_offsets: NDArray[np.int64],
    bin_start: NDArray[np.int64],
    bin_edges: NDArray[np.int64],
) -> tuple[bool, float, float, float, float, float]:
    """Contact of a disk (centre x, y, radius r [m]) with section ``level`` of a hull.

    The disk meets the polygon at the nearest point q of its boundary. If the centre lies outside,
    the overlap is r - |q - c| and the normal points from the centre to q; if it lies inside (deep
    penetration), the overlap is r + |q - c| and the normal points from q to the centre, so the
    force still pushes the disk out through the nearest boundary point.

    Returns
    -------
    touching, qx, qy [m] (contact point on the hull), nx, ny (unit normal from the disk centre into
    the hull), overlap [m].
    """
    if not near_section(bbox, level, x, y, r):
        return False, 0.0, 0.0, 0.0, 0.0, 0.0
    x0 = bin_x0[level]
    dxb = bin_dx[level]
    nb = bin_count[level]
    base = bin_offsets[level]
    b_lo = max(0, min(nb - 1, math.floor((x - r - x0) / dxb)))
    b_hi = max(0, min(nb - 1, math.floor((x + r - x0) / dxb)))
    b_c = math.floor((x - x0) / dxb)
    best = np.inf
    qx = 0.0
    qy = 0.0
    best_edge = -1
    crossings = 0
    for b in range(b_lo, b_hi + 1):
        g = base + b
        for q in range(bin_start[g], bin_start[g + 1]):
            e = bin_edges[q]
            px, py, d2 = _nearest_on_edge(edges, e, x, y)
            if d2 < best:
                best = d2
                qx = px
                qy = py
                best_edge = e
            ax = edges[e, 0]
            bx = edges[e, 2]
            if b == b_c and ((ax <= x) != (bx <= x)):  # ray cast upwards for inside/outside
                ay = edges[e, 1]
                yc = ay + (x - ax) * (edges[e, 3] - ay) / (bx - ax)
                if yc > y:
                    crossings += 1
    inside = (crossings % 2) == 1 and 0 <= b_c < nb
    if inside and best > r * r:
        # deep penetration: the nearest edge may lie beyond x +- r, so scan the whole section
        for e in range(level_offsets[level], level_offsets[level + 1]):
            px, py, d2 = _nearest_on_edge(edges, e, x, y)
            if d2 < best:
                best = d2
                qx = px
                qy = py
                best_edge = e
    if best_edge < 0:
        return False, 0.0, 0.0, 0.0, 0.0, 0.0
    d = math.sqrt(best)
    if not inside and d >= r:
        return False, 0.0, 0.0, 0.0, 0.0, 0.0
    if d > 1e-12 * r:
        nx = (qx - x) / d
        ny = (qy - y) / d
        if inside:
            nx = -nx
            ny = -ny
    else:  # centre on the boundary: into the hull is minus the edge's outward normal
        ex = edges[best_edge, 2] - edges[best_edge, 0]
        ey = edges[best_edge, 3] - edges[best_edge, 1]
        le = math.sqrt(ex * ex + ey * ey)
        nx = -ey / le
        ny = ex / le
    overlap = r + d if inside else r - d
    return True, qx, qy, nx, ny, overlap
