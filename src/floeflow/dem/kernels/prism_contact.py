"""Contact geometry of convex prisms in the 6-DOF model (docs/dem.md, "6-DOF prisms"): the
prism's exact signed distance, and probe contacts prism-prism and prism-hull in the manner of
the cylinders' (`floeflow.dem.kernels.rigid_contact`).

A prism is a convex polygon P (body x, y, counter-clockwise about its centroid) times
[-h/2, h/2] along body z. Its signed distance is exact: inside, the larger of the depth to the
nearest side plane (-max over the edges of a . x - c) and to the nearer face (|z| - h/2);
outside, sqrt(d_P^2 + d_z^2) with d_P the distance to the polygon (its nearest edge) and d_z the
axial excess, both clipped at zero (the distance to a product of two convex sets).

Probes: on each of the prism's three outlines (bottom, mid-plane, top) its vertices and
`EDGE_POINTS` points inside each edge; against the hull also on its two faces (the centroid and
the midpoints between it and each vertex). As for the cylinders, a rim probe level with the other
prism's face reads the axial depth, zero, so two level prisms side by side meet through their
mid-plane outlines.

Prism-prism (`prism_pair_geometry`): the depth and normal are exact, the separating-axis
theorem's smallest overlap over the face normals and edge-edge cross products of the two
prisms (the minimum translation that parts two convex polyhedra); the contact point is the
depth-weighted mean of the probes of each prism that penetrate the other (exact distance). A
depth-weighted mean of the probes' gradients, as the cylinders', would tilt a corner-on-face
normal: the face's probes that lie inside the corner read the corner's side normals. In the
plane (level prisms at one height) this gives the planar model's depth and normal flat on and
corner on; for two flat faces offset sideways it gives the overlap d and the face normal, where
the planar model's chord normal tilts by about d / L (L the faces' common length) and its width
along it is about 2 d. The normal switches between axes where two overlaps tie (as any
separating-axis contact).

Prism-hull (`prism_hull_geometry`, the hull a distance grid): one contact from the probes:
depth = the deepest penetration, point = the depth-weighted mean of the penetrating probes,
normal = the depth-weighted mean of the hull's distance gradients there (the cylinders' rule),
and the cylinders' two-sided tests for sharp hull edges and corners: hull points mapped from
the prism's axis and mid-plane outline, and the face search over its mid-plane polygon
(`prism_face_probe`), tested against its exact distance.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

from floeflow.dem.hull_sdf import HullSdf
from floeflow.dem.kernels.hull_sdf import sdf_sample
from floeflow.dem.kernels.quaternion import Quat, Vec, rotate, rotate_inv
from floeflow.dem.kernels.rigid_contact import FACE_ITERATIONS, HULL_LIPSCHITZ

F64 = NDArray[np.float64]

EDGE_POINTS = 3
"""Probes inside each edge of an outline, besides its two vertices (equally spaced)."""

FACE_SHARES = (1.0 / 3.0, 2.0 / 3.0, 1.0)
"""The face search's sample outlines on the prism's mid-plane: the outline's probes scaled by
these shares about the centroid, besides the centroid itself."""


class PrismShape(NamedTuple):
    """A prism's body-frame shape: ``vertices`` (v, 2) [m] about the centroid, counter-clockwise,
    the first ``n`` used; ``lines`` (v, 3) the edges' half-planes (unit outward normal, offset
    [m]; `floeflow.dem.kernels.polygon_geometry.polygon_lines`); ``thickness`` h [m]."""

    vertices: F64
    lines: F64
    n: int
    thickness: float


@njit(cache=True)
def prism_distance(p: Vec, c: Vec, q: Quat, shape: PrismShape) -> tuple[float, float, float, float]:
    """Signed distance [m] from p to the prism (centre c, orientation q) and its world gradient."""
    bx, by, bz = rotate_inv(q, (p[0] - c[0], p[1] - c[1], p[2] - c[2]))
    n = shape.n
    best = -np.inf
    kb = 0
    for k in range(n):
        s = shape.lines[k, 0] * bx + shape.lines[k, 1] * by - shape.lines[k, 2]
        if s > best:
            best = s
            kb = k
    dz = abs(bz) - 0.5 * shape.thickness
    sz = 1.0 if bz >= 0.0 else -1.0
    if best <= 0.0:  # inside the polygon
        if dz < 0.0:
            if best > dz:
                g = rotate(q, (shape.lines[kb, 0], shape.lines[kb, 1], 0.0))
                return best, g[0], g[1], g[2]
            g = rotate(q, (0.0, 0.0, sz))
            return dz, g[0], g[1], g[2]
        g = rotate(q, (0.0, 0.0, sz))
        return dz, g[0], g[1], g[2]
    # outside the polygon: its nearest point, on an edge
    d2 = np.inf
    ex = 0.0
    ey = 0.0
    for k in range(n):
        j = k + 1 if k + 1 < n else 0
        ax = shape.vertices[k, 0]
        ay = shape.vertices[k, 1]
        ux = shape.vertices[j, 0] - ax
        uy = shape.vertices[j, 1] - ay
        t = min(1.0, max(0.0, ((bx - ax) * ux + (by - ay) * uy) / (ux * ux + uy * uy)))
        rx = bx - ax - t * ux
        ry = by - ay - t * uy
        r2 = rx * rx + ry * ry
        if r2 < d2:
            d2 = r2
            ex = rx
            ey = ry
    pr = math.sqrt(d2)
    if pr > 0.0:
        ex /= pr
        ey /= pr
    else:
        ex = shape.lines[kb, 0]
        ey = shape.lines[kb, 1]
    pz = max(dz, 0.0)
    d = math.sqrt(pr * pr + pz * pz)
    if d < 1e-300:
        g = rotate(q, (ex, ey, 0.0))
        return 0.0, g[0], g[1], g[2]
    g = rotate(q, (pr * ex / d, pr * ey / d, pz * sz / d))
    return d, g[0], g[1], g[2]


@njit(cache=True, inline="always")
def _outline_point(shape: PrismShape, m: int) -> tuple[float, float]:
    """Body (x, y) of probe m of an outline: vertex k = m // (EDGE_POINTS + 1) and the points
    after it along its edge."""
    per = EDGE_POINTS + 1
    k = m // per
    s = (m - k * per) / per
    j = k + 1 if k + 1 < shape.n else 0
    return (
        shape.vertices[k, 0] + s * (shape.vertices[j, 0] - shape.vertices[k, 0]),
        shape.vertices[k, 1] + s * (shape.vertices[j, 1] - shape.vertices[k, 1]),
    )


@njit(cache=True, inline="always")
def _add(acc: F64, w: float, p: Vec, g0: float, g1: float, g2: float, sign: float) -> None:
    """Add a probe of penetration w at p with gradient g (times sign) to the sums ``acc``
    (w, w p (3), w sign g (3), deepest)."""
    acc[0] += w
    acc[1] += w * p[0]
    acc[2] += w * p[1]
    acc[3] += w * p[2]
    acc[4] += w * sign * g0
    acc[5] += w * sign * g1
    acc[6] += w * sign * g2
    acc[7] = max(acc[7], w)


@njit(cache=True)
def _probe_into_prism(
    c: Vec, q: Quat, shape: PrismShape, ct: Vec, qt: Quat, target: PrismShape, sign: float,
    acc: F64,
) -> None:  # fmt: skip
    """The outlines' probes of prism (c, q, shape) that penetrate the target prism, summed."""
    n_probes = shape.n * (EDGE_POINTS + 1)
    for side in range(3):
        zeta = 0.5 * (1 - side) * shape.thickness
        for m in range(n_probes):
            bx, by = _outline_point(shape, m)
            o = rotate(q, (bx, by, zeta))
            p = (c[0] + o[0], c[1] + o[1], c[2] + o[2])
            d, g0, g1, g2 = prism_distance(p, ct, qt, target)
            if d < 0.0:
                _add(acc, -d, p, g0, g1, g2, sign)


@njit(cache=True, inline="always")
def _result(acc: F64) -> tuple[float, Vec, Vec]:
    if acc[0] == 0.0:
        return 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    gn = math.sqrt(acc[4] * acc[4] + acc[5] * acc[5] + acc[6] * acc[6])
    if gn < 1e-300:
        return 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    return (
        acc[7],
        (acc[4] / gn, acc[5] / gn, acc[6] / gn),
        (acc[1] / acc[0], acc[2] / acc[0], acc[3] / acc[0]),
    )


@njit(cache=True, inline="always")
def _extent(c: Vec, q: Quat, shape: PrismShape, u: Vec) -> tuple[float, float]:
    """Smallest and largest u . x [m] over the prism (centre c, orientation q)."""
    bx, by, bz = rotate_inv(q, u)
    lo = np.inf
    hi = -np.inf
    for k in range(shape.n):
        p = shape.vertices[k, 0] * bx + shape.vertices[k, 1] * by
        lo = min(lo, p)
        hi = max(hi, p)
    half = 0.5 * shape.thickness * abs(bz)
    base = c[0] * u[0] + c[1] * u[1] + c[2] * u[2]
    return base + lo - half, base + hi + half


@njit(cache=True, inline="always")
def _try_axis(
    ux: float, uy: float, uz: float, ci: Vec, qi: Quat, si: PrismShape, cj: Vec, qj: Quat,
    sj: PrismShape, best: F64,
) -> None:  # fmt: skip
    """Overlap of the two prisms along axis u (normalised here; skipped if near zero), kept in
    ``best`` = (depth, nx, ny, nz) when smaller; depth <= 0 (apart) is kept at once."""
    un = math.sqrt(ux * ux + uy * uy + uz * uz)
    if un < 1e-9:
        return
    u = (ux / un, uy / un, uz / un)
    lo_i, hi_i = _extent(ci, qi, si, u)
    lo_j, hi_j = _extent(cj, qj, sj, u)
    fwd = hi_i - lo_j  # j on the +u side of i
    back = hi_j - lo_i
    depth = min(fwd, back)
    if depth < best[0]:
        sgn = 1.0 if fwd <= back else -1.0
        best[0] = depth
        best[1] = sgn * u[0]
        best[2] = sgn * u[1]
        best[3] = sgn * u[2]


@njit(cache=True)
def separating_axis(
    ci: Vec, qi: Quat, si: PrismShape, cj: Vec, qj: Quat, sj: PrismShape
) -> tuple[float, Vec]:
    """Penetration depth [m] of two convex prisms and its unit normal from i to j, by the
    separating-axis theorem: the smallest overlap of their projections over the candidate axes,
    the face normals of both (side normals and the axis) and the cross products of their edge
    directions (outline edges and the axis); exact for convex polyhedra. A depth <= 0: apart."""
    best = np.array([np.inf, 0.0, 0.0, 0.0])
    for side in range(2):
        q, sh = (qi, si) if side == 0 else (qj, sj)
        a = rotate(q, (0.0, 0.0, 1.0))
        _try_axis(a[0], a[1], a[2], ci, qi, si, cj, qj, sj, best)
        for k in range(sh.n):
            g = rotate(q, (sh.lines[k, 0], sh.lines[k, 1], 0.0))
            _try_axis(g[0], g[1], g[2], ci, qi, si, cj, qj, sj, best)
            if best[0] <= 0.0:
                return best[0], (best[1], best[2], best[3])
    for k in range(
        si.n + 1
    ):  # edge directions: the outline edges (along the side lines) and the axis
        ei = (
            rotate(qi, (-si.lines[k, 1], si.lines[k, 0], 0.0))
            if k < si.n
            else rotate(qi, (0.0, 0.0, 1.0))
        )
        for m in range(sj.n + 1):
            ej = (
                rotate(qj, (-sj.lines[m, 1], sj.lines[m, 0], 0.0))
                if m < sj.n
                else rotate(qj, (0.0, 0.0, 1.0))
            )
            _try_axis(
                ei[1] * ej[2] - ei[2] * ej[1], ei[2] * ej[0] - ei[0] * ej[2],
                ei[0] * ej[1] - ei[1] * ej[0], ci, qi, si, cj, qj, sj, best,
            )  # fmt: skip
            if best[0] <= 0.0:
                return best[0], (best[1], best[2], best[3])
    return best[0], (best[1], best[2], best[3])


@njit(cache=True)
def prism_pair_geometry(
    ci: Vec, qi: Quat, si: PrismShape, cj: Vec, qj: Quat, sj: PrismShape
) -> tuple[float, Vec, Vec]:
    """Contact of prisms i and j: (depth [m] (0 if none), unit normal from i to j, point [m]).

    Depth and normal: `separating_axis` (exact). Point: the depth-weighted mean of the probes
    of each prism that penetrate the other; where none does (two edges crossing between
    probes), the middle of the overlap along the normal below i's support point."""
    depth, n = separating_axis(ci, qi, si, cj, qj, sj)
    if depth <= 0.0:
        return 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    acc = np.zeros(8)
    _probe_into_prism(ci, qi, si, cj, qj, sj, -1.0, acc)
    _probe_into_prism(cj, qj, sj, ci, qi, si, 1.0, acc)
    if acc[0] > 0.0:
        return depth, n, (acc[1] / acc[0], acc[2] / acc[0], acc[3] / acc[0])
    _, hi = _extent(ci, qi, si, n)
    off = hi - 0.5 * depth - (ci[0] * n[0] + ci[1] * n[1] + ci[2] * n[2])
    return depth, n, (ci[0] + off * n[0], ci[1] + off * n[1], ci[2] + off * n[2])


@njit(cache=True, inline="always")
def _mapped_depth(
    p: Vec, c: Vec, q: Quat, shape: PrismShape, hull: HullSdf, passes: int
) -> tuple[float, Vec, Vec]:
    """The hull point nearest to p (p - d grad d, ``passes`` times) and its depth inside the
    prism less the distance left there (a lower bound, as the cylinders' two-sided test), with
    the prism's outward normal at it: (depth [m], point [m], normal)."""
    x = p
    for _ in range(passes):
        d, gx, gy, gz = sdf_sample(hull, x[0], x[1], x[2])
        x = (x[0] - d * gx, x[1] - d * gy, x[2] - d * gz)
    dc, nx, ny, nz = prism_distance(x, c, q, shape)
    return -dc - abs(sdf_sample(hull, x[0], x[1], x[2])[0]), x, (nx, ny, nz)


@njit(cache=True, inline="always")
def _onto_polygon(shape: PrismShape, bx: float, by: float) -> tuple[float, float]:
    """The point of the polygon nearest to body (bx, by) [m]: itself inside, else the nearest
    point of its nearest edge."""
    outside = False
    for k in range(shape.n):
        if shape.lines[k, 0] * bx + shape.lines[k, 1] * by - shape.lines[k, 2] > 0.0:
            outside = True
            break
    if not outside:
        return bx, by
    d2 = np.inf
    nx = bx
    ny = by
    for k in range(shape.n):
        j = k + 1 if k + 1 < shape.n else 0
        ax = shape.vertices[k, 0]
        ay = shape.vertices[k, 1]
        ux = shape.vertices[j, 0] - ax
        uy = shape.vertices[j, 1] - ay
        t = min(1.0, max(0.0, ((bx - ax) * ux + (by - ay) * uy) / (ux * ux + uy * uy)))
        px = ax + t * ux
        py = ay + t * uy
        r2 = (bx - px) ** 2 + (by - py) ** 2
        if r2 < d2:
            d2 = r2
            nx = px
            ny = py
    return nx, ny


@njit(cache=True, inline="always")
def _face_cover(shape: PrismShape) -> float:
    """Covering radius [m] of the face search's samples: every point of the mid-plane polygon
    lies within it of a sample (half the shares' step along the ray from the centroid, 1/6 of
    the circumradius R at most, and half the outer outline's probe spacing along it:
    sqrt((R / 6)^2 + (L / (2 (EDGE_POINTS + 1)))^2), L the longest edge)."""
    r2 = 0.0
    l2 = 0.0
    for k in range(shape.n):
        j = k + 1 if k + 1 < shape.n else 0
        r2 = max(r2, shape.vertices[k, 0] ** 2 + shape.vertices[k, 1] ** 2)
        l2 = max(
            l2,
            (shape.vertices[j, 0] - shape.vertices[k, 0]) ** 2
            + (shape.vertices[j, 1] - shape.vertices[k, 1]) ** 2,
        )
    return math.sqrt(r2 / 36.0 + l2 / (2.0 * (EDGE_POINTS + 1)) ** 2)


@njit(cache=True)
def prism_face_probe(c: Vec, q: Quat, shape: PrismShape, hull: HullSdf) -> tuple[float, Vec, Vec]:
    """The two-sided test across the prism's faces: (depth [m] (<= 0 if none), hull point [m],
    the prism's outward normal there), the cylinders' face search
    (`floeflow.dem.kernels.rigid_contact.hull_face_probe`) over the polygon.

    A convex corner or edge of the hull (the stem crossing a tilted floe) can poke into a face
    between every outline and face probe while the prism's axis and mid-plane outline map onto
    other parts of the hull. Any hull point inside the prism lies within h/2 of the mid-plane
    polygon, so within h/2 + `_face_cover` of one of the samples (the centroid and the outline's
    probes scaled by `FACE_SHARES`): each sample that reads the hull within h/2 +
    `HULL_LIPSCHITZ` times that cover is moved by alternating projections onto the hull
    (p - d(p) grad d(p)) and back onto the mid-plane polygon (`_onto_polygon`), which converge to
    the hull point nearest the polygon (for a locally convex hull), and that hull point is tested
    against the prism's exact distance (the smaller of the side and the face depth) less the
    grid distance left there (a lower bound). Not the cylinders' radial rule (the side's depth
    and normal within h/2 of the sides): on a small square under a flat hull bottom the samples
    at 2/3 of the way out lie within h/2 of a side (1/3 of the apothem, 8 mm on a 5 cm square
    against h/2 = 1 cm), and the rule turned a 1 mm face contact into an 8 mm side contact (the
    default run then stopped at 3.9 s instead of 7.0 s). A vertical stem's point nearest the
    mid-plane lies on it, so its side depth is below its face depth h/2 while less than h/2.
    """
    half = 0.5 * shape.thickness
    reach = half + HULL_LIPSCHITZ * _face_cover(shape)
    n_probes = shape.n * (EDGE_POINTS + 1)
    best = 0.0
    best_x = (0.0, 0.0, 0.0)
    best_n = (0.0, 0.0, 0.0)
    for ring in range(len(FACE_SHARES) + 1):
        share = 0.0 if ring == 0 else FACE_SHARES[ring - 1]
        count = 1 if ring == 0 else n_probes
        for m in range(count):
            bx, by = _outline_point(shape, m)
            o = rotate(q, (share * bx, share * by, 0.0))
            p = (c[0] + o[0], c[1] + o[1], c[2] + o[2])
            d, gx, gy, gz = sdf_sample(hull, p[0], p[1], p[2])
            if d > reach:
                continue
            x = (p[0] - d * gx, p[1] - d * gy, p[2] - d * gz)
            for _ in range(FACE_ITERATIONS - 1):
                # back onto the mid-plane polygon, then onto the hull again
                bx, by, _bz = rotate_inv(q, (x[0] - c[0], x[1] - c[1], x[2] - c[2]))
                bx, by = _onto_polygon(shape, bx, by)
                o = rotate(q, (bx, by, 0.0))
                p = (c[0] + o[0], c[1] + o[1], c[2] + o[2])
                d, gx, gy, gz = sdf_sample(hull, p[0], p[1], p[2])
                x = (p[0] - d * gx, p[1] - d * gy, p[2] - d * gz)
            dc, nx, ny, nz = prism_distance(x, c, q, shape)
            if dc >= 0.0:
                continue
            inner = -dc
            depth = inner - abs(sdf_sample(hull, x[0], x[1], x[2])[0])
            if depth > best:
                best = depth
                best_x = x
                best_n = (nx, ny, nz)
    return best, best_x, best_n


@njit(cache=True)
def prism_hull_geometry(
    c: Vec, q: Quat, shape: PrismShape, hull: HullSdf
) -> tuple[float, Vec, Vec]:
    """Contact of a prism with the hull's distance grid: (depth [m] (0 if none), unit normal from
    the prism into the hull, point [m]).

    Probes on the top and bottom outlines and faces read the hull's distance; the two-sided
    test maps the prism's axis points (centre and face centres, twice: the far field is coarse)
    and its mid-plane outline probes onto the hull and tests those hull points against the
    prism's exact distance, so a sharp hull edge (the stem) between two probes is found; the
    face search (`prism_face_probe`) finds a hull corner or edge inside a face between the
    probes. Where a mapped hull point is deeper than every probe the contact is that edge's:
    depth its depth, point the hull point, normal the prism's outward normal there (the
    cylinders' rule,
    `floeflow.dem.kernels.rigid_contact.hull_edge_probe`)."""
    acc = np.zeros(8)
    n_probes = shape.n * (EDGE_POINTS + 1)
    for side in range(2):
        zeta = (0.5 - side) * shape.thickness
        for m in range(n_probes + shape.n + 1):
            if m < n_probes:
                bx, by = _outline_point(shape, m)
            elif m < n_probes + shape.n:
                k = m - n_probes
                bx = 0.5 * shape.vertices[k, 0]
                by = 0.5 * shape.vertices[k, 1]
            else:
                bx = 0.0
                by = 0.0
            o = rotate(q, (bx, by, zeta))
            p = (c[0] + o[0], c[1] + o[1], c[2] + o[2])
            d, g0, g1, g2 = sdf_sample(hull, p[0], p[1], p[2])
            if d < 0.0:
                _add(acc, -d, p, g0, g1, g2, -1.0)
    edge = 0.0
    ex = (0.0, 0.0, 0.0)
    en = (0.0, 0.0, 0.0)
    for m in range(n_probes + 3):
        if m < n_probes:
            bx, by = _outline_point(shape, m)
            o = rotate(q, (bx, by, 0.0))
            passes = 1
        else:
            o = rotate(q, (0.0, 0.0, 0.5 * (m - n_probes - 1) * shape.thickness))
            passes = 2
        depth, x, nrm = _mapped_depth(
            (c[0] + o[0], c[1] + o[1], c[2] + o[2]), c, q, shape, hull, passes
        )
        if depth > edge:
            edge = depth
            ex = x
            en = nrm
    depth, x, nrm = prism_face_probe(c, q, shape, hull)
    if depth > edge:
        edge = depth
        ex = x
        en = nrm
    # an edge contact, its point and the prism's normal there alone, where it is deeper than
    # every probe (by more than round-off: on a flat hull the mapped depths equal the probes')
    if edge > acc[7] + 1e-9 * shape.thickness:
        return edge, en, ex
    return _result(acc)
