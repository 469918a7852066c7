"""Contacts of tilted thin cylinders with each other and with the hull's distance grid.

The law is the planar model's (paper Eq. 11-12, `floeflow.dem.contact_law`) written for 3-D
vectors: `contact_force_3d` reduces to `floeflow.dem.kernels.contact.contact_force` for in-plane
normals and velocities (tests/test_rigid_contact.py checks it does, to round-off).

Geometry (docs/dem.md, "6-DOF floes"): each floe is probed at points on its two rim circles
(`RIM_POINTS` per circle); against another floe also on its mid-plane circle (the inside distance
of a cylinder is the smaller of the radial and the axial depth, so a rim probe level with the
other floe's face reads the axial depth, zero, and only the mid-plane probes see the radial
overlap of two floes side by side); against the hull also on its two faces (the centre and six
points at radius sqrt(2/3) r). A probe with a negative signed distance to the other body (the
other floe's exact cylinder distance, or the hull grid) penetrates it. On each circle the
deepest probe is moved to the circle's deepest point, found by two parabolic refinements in the
angle, so a narrow contact (rim on rim, rim on a plate) has its exact depth. One contact per
body pair results: depth = the deepest penetration; contact point = the depth-weighted mean
of the penetrating probes; normal = the depth-weighted mean of the distance gradients there.

Fast path (`pair_geometry`): two floes whose axes are parallel are two coaxially aligned
cylinders, whose Minkowski difference is the cylinder of radius r_i + r_j and height h_i + h_j
along the common axis a. Their penetration depth is exactly min(r_i + r_j - d_perp,
(h_i + h_j)/2 - |s|), with s the centres' offset along a and d_perp across it: rim on rim with
the normal across the axis (the planar law's depth and normal), or face on face along a. For
axes at a small angle theta the rims move by at most (r + h/2) sin(theta) from the parallel
ones, so the closed form is used while that bound is below `FAST_DEPTH_SHARE` of the depth, and
the probes otherwise.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from numba import njit, types
from numba.extending import overload

from floeflow.dem.hull_sdf import HullSdf
from floeflow.dem.kernels.hull_sdf import sdf_sample
from floeflow.dem.kernels.quaternion import Quat, Vec, rotate, rotate_inv
from floeflow.dem.kernels.rigid_types import ContactParams

_sdf_inline = njit(inline="always")(sdf_sample.py_func)
"""`sdf_sample` compiled for inlining: a call passing the grid's arrays costs as much as the
trilinear interpolation itself."""

RIM_POINTS = 16
"""Probes per rim circle."""
REFINE_MARGIN = 0.05
"""A circle is refined only if its best probe is within this share of the radius of the target:
between two of the 16 probes a circle's distance to a cylinder of the same radius can dip by
up to 0.01 r below the probes' (0.02 r to a face), so nothing that touches is skipped."""
_COS = np.cos(np.arange(RIM_POINTS) * (2.0 * np.pi / RIM_POINTS))
_SIN = np.sin(np.arange(RIM_POINTS) * (2.0 * np.pi / RIM_POINTS))
FAST_DEPTH_SHARE = 1e-3
"""The parallel-axes closed form is used while its error bound, (max r + max h/2) times the
sine of the angle between the axes, is below this share of the depth it gives."""
_FACE_RADIUS = math.sqrt(2.0 / 3.0)
HULL_LIPSCHITZ = math.sqrt(3.0)
"""Lipschitz bound of the trilinear hull grid: each component of its gradient is a weighted mean
of node differences of a distance, so at most 1, and its length at most sqrt(3)."""


@njit(cache=True)
def contact_force_3d(
    n: Vec,
    overlap: float,
    vrel: Vec,
    spring: Vec,
    m_eq: float,
    law: ContactParams,
    mu: float,
    dt: float,
    update: bool,
) -> tuple[Vec, Vec, Vec]:
    """Force on body A of one contact and its updated tangential spring (3-D Eq. 11-12).

    Parameters
    ----------
    n : unit normal from A towards B. overlap : d_n > 0 [m].
    vrel : velocity of A's contact point minus B's [m/s]. spring : tangential spring d_t [m].
    m_eq : M_eq [kg]. law : `ContactParams`. mu : C_f of the pair. dt : step [s].
    update : advance the spring (False in a set-up evaluation).

    Returns
    -------
    (force on A [N], its tangential part [N], the updated spring [m]).
    """
    nx, ny, nz = n
    eta = 2.0 * law.zeta * math.sqrt(law.k_n * m_eq)
    vn = vrel[0] * nx + vrel[1] * ny + vrel[2] * nz
    fn = law.k_n * overlap + eta * vn
    if fn < 0.0:
        fn = 0.0
    vtx = vrel[0] - vn * nx
    vty = vrel[1] - vn * ny
    vtz = vrel[2] - vn * nz
    sx, sy, sz = spring
    if update:
        sx += vtx * dt
        sy += vty * dt
        sz += vtz * dt
    smag2 = sx * sx + sy * sy + sz * sz
    if update:
        sn = sx * nx + sy * ny + sz * nz
        sx -= sn * nx
        sy -= sn * ny
        sz -= sn * nz
    eta_t = eta if law.tangential_damping else 0.0
    ftx = -(law.k_t * sx + eta_t * vtx)
    fty = -(law.k_t * sy + eta_t * vty)
    ftz = -(law.k_t * sz + eta_t * vtz)
    ft = math.sqrt(ftx * ftx + fty * fty + ftz * ftz)
    cap = mu * (fn if law.total_normal_cap else law.k_n * overlap)
    if ft > cap:
        if smag2 != 0.0:
            ratio = cap / ft
            dx = eta_t * vtx / law.k_t
            dy = eta_t * vty / law.k_t
            dz = eta_t * vtz / law.k_t
            sx = ratio * (sx + dx) - dx
            sy = ratio * (sy + dy) - dy
            sz = ratio * (sz + dz) - dz
            ftx *= ratio
            fty *= ratio
            ftz *= ratio
        else:
            ftx = 0.0
            fty = 0.0
            ftz = 0.0
    force = (-fn * nx + ftx, -fn * ny + fty, -fn * nz + ftz)
    return force, (ftx, fty, ftz), (sx, sy, sz)


@njit(cache=True, inline="always")
def cylinder_distance(
    p: Vec, c: Vec, q: Quat, radius: float, thickness: float
) -> tuple[float, float, float, float]:
    """Signed distance [m] from p to a cylinder (centre c, axis R(q) e3) and its world gradient."""
    bx, by, bz = rotate_inv(q, (p[0] - c[0], p[1] - c[1], p[2] - c[2]))
    rho = math.sqrt(bx * bx + by * by)
    dr = rho - radius
    dz = abs(bz) - 0.5 * thickness
    ex = bx / rho if rho > 1e-300 else 1.0
    ey = by / rho if rho > 1e-300 else 0.0
    sz = 1.0 if bz >= 0.0 else -1.0
    if dr < 0.0 and dz < 0.0:
        if dr > dz:
            g = rotate(q, (ex, ey, 0.0))
            return dr, g[0], g[1], g[2]
        g = rotate(q, (0.0, 0.0, sz))
        return dz, g[0], g[1], g[2]
    pr = max(dr, 0.0)
    pz = max(dz, 0.0)
    d = math.sqrt(pr * pr + pz * pz)
    if d < 1e-300:  # on the surface
        g = rotate(q, (ex, ey, 0.0))
        return 0.0, g[0], g[1], g[2]
    g = rotate(q, (pr * ex / d, pr * ey / d, pz * sz / d))
    return d, g[0], g[1], g[2]


class Cylinder(NamedTuple):
    """A floe as a probe target: centre (cx, cy, cz) [m], orientation (qw, qx, qy, qz), radius
    and thickness [m] (floats only, so passing it costs nothing)."""

    cx: float
    cy: float
    cz: float
    qw: float
    qx: float
    qy: float
    qz: float
    radius: float
    thickness: float


def distance_to(target: Any, p: Vec) -> tuple[float, float, float, float]:
    """Signed distance [m] of p to the target (a `Cylinder` or the `HullSdf`) and its gradient;
    compiled per target type (`numba.extending.overload`)."""
    raise NotImplementedError("distance_to is compiled only")


@overload(distance_to)
def _distance_to(target: Any, p: Any) -> Any:
    if (
        isinstance(target, types.BaseNamedTuple)
        and getattr(target, "instance_class", None) is Cylinder
    ):

        def cylinder(target: Any, p: Any) -> Any:
            c = (target.cx, target.cy, target.cz)
            q = (target.qw, target.qx, target.qy, target.qz)
            return cylinder_distance(p, c, q, target.radius, target.thickness)

        return cylinder

    def grid(target: Any, p: Any) -> Any:
        return _sdf_inline(target, p[0], p[1], p[2])

    return grid


def surely_beyond(target: Any, p: Vec, margin: float) -> bool:
    """True where p is certainly more than ``margin`` [m] from the target: outside a `Cylinder`'s
    bounding sphere by more than the margin (the signed distance is then larger still); never for
    the `HullSdf` (its probes are all read). Compiled per target type."""
    raise NotImplementedError("surely_beyond is compiled only")


@overload(surely_beyond)
def _surely_beyond(target: Any, p: Any, margin: Any) -> Any:
    if (
        isinstance(target, types.BaseNamedTuple)
        and getattr(target, "instance_class", None) is Cylinder
    ):

        def cylinder(target: Any, p: Any, margin: Any) -> Any:
            dx = p[0] - target.cx
            dy = p[1] - target.cy
            dz = p[2] - target.cz
            reach = math.sqrt(target.radius * target.radius + 0.25 * target.thickness**2) + margin
            return dx * dx + dy * dy + dz * dz > reach * reach

        return cylinder

    def grid(target: Any, p: Any, margin: Any) -> Any:
        return False

    return grid


@njit(cache=True, inline="always")
def _circle_point(o: Vec, e1: Vec, e2: Vec, cphi: float, sphi: float) -> Vec:
    """o + cos(phi) e1 + sin(phi) e2: a point of a circle with centre o and radius vectors e1,
    e2 [m]."""
    return (
        o[0] + cphi * e1[0] + sphi * e2[0],
        o[1] + cphi * e1[1] + sphi * e2[1],
        o[2] + cphi * e1[2] + sphi * e2[2],
    )


@njit(cache=True, inline="always")
def _vertex(dm: float, d0: float, dp: float) -> float:
    """Offset (in sample spacings, within [-1, 1]) of the parabola's vertex through 3 samples."""
    curv = dm - 2.0 * d0 + dp
    if curv <= 1e-300:
        return 0.0
    return max(-1.0, min(1.0, 0.5 * (dm - dp) / curv))


@njit(cache=True)
def rim_probes(
    c: Vec,
    q: Quat,
    radius: float,
    zeta: float,
    target: Any,
    sign: float,
    margin: float,
) -> tuple[float, float, float, float, float, float, float, float, float, float]:
    """Depth-weighted sums of one rim's probes that penetrate the target, a `Cylinder` or the
    `HullSdf` (module docstring).

    ``zeta`` is the rim's axial coordinate [m]; ``sign`` multiplies the gradients (-1 turns the
    target's outward normal into the normal from the probed floe towards the target).
    ``margin`` [m]: the rim is refined only when its best probe is within it of the target.

    Returns
    -------
    (sum w, sum w p (3), sum w sign grad (3), deepest penetration [m] (>= 0), found (1 or -1),
    the smallest probe reading [m] (before refinement; +inf if every probe was surely beyond)).
    """
    k = RIM_POINTS
    step = 2.0 * math.pi / k
    # the circle: centre o, radius vectors e1, e2 (body x, y scaled by r, in world axes)
    a3 = rotate(q, (0.0, 0.0, zeta))
    o = (c[0] + a3[0], c[1] + a3[1], c[2] + a3[2])
    e1 = rotate(q, (radius, 0.0, 0.0))
    e2 = rotate(q, (0.0, radius, 0.0))
    # a probe surely beyond the margin is not read (+inf): it cannot be the best one that is
    # refined nor penetrate, so the result is that of reading every probe
    d = np.empty(k)
    best = 0
    for m in range(k):
        p = _circle_point(o, e1, e2, _COS[m], _SIN[m])
        d[m] = math.inf if surely_beyond(target, p, margin) else distance_to(target, p)[0]
        if d[m] < d[best]:
            best = m
    nearest = d[best]
    if nearest > margin:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, nearest
    for m in ((best - 1) % k, (best + 1) % k):  # the refinement's neighbours, read if skipped
        if d[m] == math.inf:
            d[m] = distance_to(target, _circle_point(o, e1, e2, _COS[m], _SIN[m]))[0]
    # two parabolic refinements of the deepest point in the angle
    phi = best * step + step * _vertex(d[(best - 1) % k], d[best], d[(best + 1) % k])
    s = 0.25 * step
    dm = distance_to(target, _circle_point(o, e1, e2, math.cos(phi - s), math.sin(phi - s)))[0]
    d0 = distance_to(target, _circle_point(o, e1, e2, math.cos(phi), math.sin(phi)))[0]
    dp = distance_to(target, _circle_point(o, e1, e2, math.cos(phi + s), math.sin(phi + s)))[0]
    phi2 = phi + s * _vertex(dm, d0, dp)
    pr = _circle_point(o, e1, e2, math.cos(phi2), math.sin(phi2))
    dr, gx, gy, gz = distance_to(target, pr)
    if dr > d[best]:  # refinement did not help (a kink): keep the best probe
        pr = _circle_point(o, e1, e2, _COS[best], _SIN[best])
        dr, gx, gy, gz = distance_to(target, pr)
    sw = 0.0
    spx = 0.0
    spy = 0.0
    spz = 0.0
    sgx = 0.0
    sgy = 0.0
    sgz = 0.0
    deepest = 0.0
    for m in range(k):
        if m == best:
            p = pr
            dd = dr
            g = (gx, gy, gz)
        else:
            if d[m] >= 0.0:
                continue
            p = _circle_point(o, e1, e2, _COS[m], _SIN[m])
            dd, g0, g1, g2 = distance_to(target, p)
            g = (g0, g1, g2)
        if dd >= 0.0:
            continue
        w = -dd
        deepest = max(deepest, w)
        sw += w
        spx += w * p[0]
        spy += w * p[1]
        spz += w * p[2]
        sgx += w * sign * g[0]
        sgy += w * sign * g[1]
        sgz += w * sign * g[2]
    if sw == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, nearest
    return sw, spx, spy, spz, sgx, sgy, sgz, deepest, 1.0, nearest


@njit(cache=True, inline="always")
def parallel_pair_geometry(
    ci: Vec,
    qi: Quat,
    ri: float,
    hi: float,
    cj: Vec,
    qj: Quat,
    rj: float,
    hj: float,
) -> tuple[float, Vec, Vec, float]:
    """Contact of cylinders i and j as if their axes were parallel (module docstring).

    Returns (depth [m], normal from i to j, point [m], error bound [m]); a depth <= 0 is
    minus a lower bound of the gap (normal and point then zero). The point is the middle of
    the overlap: for a rim contact at r_i - depth/2 from i's axis towards j, for a face
    contact in the middle of the footprints' overlap along the line of centres, and in both
    at the middle of the axial overlap.
    """
    ai = rotate(qi, (0.0, 0.0, 1.0))
    aj = rotate(qj, (0.0, 0.0, 1.0))
    if ai[0] * aj[0] + ai[1] * aj[1] + ai[2] * aj[2] < 0.0:  # the axis' sign is arbitrary
        aj = (-aj[0], -aj[1], -aj[2])
    cx = ai[1] * aj[2] - ai[2] * aj[1]
    cy = ai[2] * aj[0] - ai[0] * aj[2]
    cz = ai[0] * aj[1] - ai[1] * aj[0]
    bound = math.sqrt(cx * cx + cy * cy + cz * cz) * (max(ri, rj) + 0.5 * max(hi, hj))
    ax = ai[0] + aj[0]
    ay = ai[1] + aj[1]
    az = ai[2] + aj[2]
    an = math.sqrt(ax * ax + ay * ay + az * az)
    ax /= an
    ay /= an
    az /= an
    ux = cj[0] - ci[0]
    uy = cj[1] - ci[1]
    uz = cj[2] - ci[2]
    s = ux * ax + uy * ay + uz * az
    wx = ux - s * ax
    wy = uy - s * ay
    wz = uz - s * az
    d = math.sqrt(wx * wx + wy * wy + wz * wz)
    radial = ri + rj - d
    axial = 0.5 * (hi + hj) - abs(s)
    none = (0.0, 0.0, 0.0)
    if radial <= 0.0 or axial <= 0.0:  # apart by at least -min(radial, axial)
        return min(radial, axial), none, none, bound
    if d > 1e-300:
        ex = wx / d
        ey = wy / d
        ez = wz / d
    else:
        ex = 1.0
        ey = 0.0
        ez = 0.0
    # middle of the axial overlap, in i's axial coordinate
    zeta = 0.5 * (max(-0.5 * hi, s - 0.5 * hj) + min(0.5 * hi, s + 0.5 * hj))
    if radial <= axial:
        depth = radial
        n = (ex, ey, ez)
        rho = ri - 0.5 * radial
    else:
        depth = axial
        sg = 1.0 if s >= 0.0 else -1.0
        n = (sg * ax, sg * ay, sg * az)
        rho = 0.5 * (max(-ri, d - rj) + min(ri, d + rj))
    pt = (
        ci[0] + rho * ex + zeta * ax,
        ci[1] + rho * ey + zeta * ay,
        ci[2] + rho * ez + zeta * az,
    )
    return depth, n, pt, bound


@njit(cache=True)
def pair_geometry(
    ci: Vec,
    qi: Quat,
    ri: float,
    hi: float,
    cj: Vec,
    qj: Quat,
    rj: float,
    hj: float,
) -> tuple[float, Vec, Vec]:
    """Contact of cylinders i and j: (depth [m] (0 if none), normal from i to j, point [m]).

    The parallel-axes closed form where its error bound allows (module docstring), else
    `probe_pair_geometry`.
    """
    depth, n, pt, bound = parallel_pair_geometry(ci, qi, ri, hi, cj, qj, rj, hj)
    if depth <= 0.0 and -depth >= bound:  # apart even with the rims moved by the bound
        return 0.0, n, pt
    if depth > 0.0 and bound <= FAST_DEPTH_SHARE * depth:
        return depth, n, pt
    # each centre within the other's bounding-sphere radius of the other cylinder
    if cylinder_distance(cj, ci, qi, ri, hi)[0] >= math.sqrt(
        rj * rj + 0.25 * hj * hj
    ) or cylinder_distance(ci, cj, qj, rj, hj)[0] >= math.sqrt(ri * ri + 0.25 * hi * hi):
        return 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    return probe_pair_geometry(ci, qi, ri, hi, cj, qj, rj, hj)


@njit(cache=True)
def probe_pair_geometry(
    ci: Vec,
    qi: Quat,
    ri: float,
    hi: float,
    cj: Vec,
    qj: Quat,
    rj: float,
    hj: float,
) -> tuple[float, Vec, Vec]:
    """Contact of cylinders i and j: (depth [m] (0 if none), normal from i to j, point [m])."""
    sw = 0.0
    sp = [0.0, 0.0, 0.0]
    sg = [0.0, 0.0, 0.0]
    deepest = 0.0
    margin = REFINE_MARGIN * min(ri, rj)
    ti = Cylinder(ci[0], ci[1], ci[2], qi[0], qi[1], qi[2], qi[3], ri, hi)
    tj = Cylinder(cj[0], cj[1], cj[2], qj[0], qj[1], qj[2], qj[3], rj, hj)
    for side in range(6):
        if side < 3:  # i's rims and mid-plane circle in j: the normal from i to j is -grad d_j
            zeta = 0.5 * (1 - side) * hi
            hit = rim_probes(ci, qi, ri, zeta, tj, -1.0, margin)
        else:  # j's in i: +grad d_i
            zeta = 0.5 * (4 - side) * hj
            hit = rim_probes(cj, qj, rj, zeta, ti, 1.0, margin)
        if hit[8] < 0.0:
            continue
        sw += hit[0]
        for a in range(3):
            sp[a] += hit[1 + a]
            sg[a] += hit[4 + a]
        deepest = max(deepest, hit[7])
    if sw == 0.0:
        return 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    gn = math.sqrt(sg[0] * sg[0] + sg[1] * sg[1] + sg[2] * sg[2])
    if gn < 1e-300:
        return 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    return (
        deepest,
        (sg[0] / gn, sg[1] / gn, sg[2] / gn),
        (sp[0] / sw, sp[1] / sw, sp[2] / sw),
    )


@njit(cache=True, inline="always")
def _edge_depth(
    o: Vec,
    e1: Vec,
    e2: Vec,
    cphi: float,
    sphi: float,
    c: Vec,
    q: Quat,
    radius: float,
    thickness: float,
    hull: HullSdf,
) -> tuple[float, Vec, Vec]:
    """Depth [m] of the hull point nearest to the mid-plane circle's point at angle phi (given
    as its cosine and sine) inside the floe's exact cylinder (<= 0 if it lies outside), that
    point [m] and the cylinder's outward gradient there (the normal from the floe into the
    hull). The point found lies within |d| of the hull surface, d the grid's distance there,
    and the cylinder distance is 1-Lipschitz, so the depth less |d| is a lower bound: never a
    contact that is not there."""
    p = _circle_point(o, e1, e2, cphi, sphi)
    d, gx, gy, gz = _sdf_inline(hull, p[0], p[1], p[2])
    x = (p[0] - d * gx, p[1] - d * gy, p[2] - d * gz)
    dc, nx, ny, nz = cylinder_distance(x, c, q, radius, thickness)
    return -dc - abs(_sdf_inline(hull, x[0], x[1], x[2])[0]), x, (nx, ny, nz)


_EDGE_COS = np.array([math.cos(m * (2.0 * math.pi / RIM_POINTS)) for m in range(RIM_POINTS)])
_EDGE_SIN = np.array([math.sin(m * (2.0 * math.pi / RIM_POINTS)) for m in range(RIM_POINTS)])
"""cos and sin of the mid-plane probes' angles m 2 pi / k in `hull_edge_probe`, as the loop
evaluates them (`math`; numpy's vector cos may differ in the last bit)."""


_GOLDEN = 0.5 * (math.sqrt(5.0) - 1.0)
EDGE_ITERATIONS = 12
"""Golden-section steps of the two-sided test: they shrink the bracket of two probe spacings
to 0.618^12 = 0.3 % of it (0.1 mm on a 0.1 m floe)."""


@njit(cache=True)
def hull_edge_probe(
    c: Vec, q: Quat, radius: float, thickness: float, hull: HullSdf
) -> tuple[float, Vec, Vec, float]:
    """The two-sided test against the hull's convex edges: (depth [m] (<= 0 if none), point
    [m], normal from the floe into the hull, clearance [m]).

    The clearance is how far the test is from finding anything: the smaller of the mid-plane
    probes' smallest hull distance less the reach that starts the angle search, and minus the
    deepest axis mapping (0 when the search ran).

    A sharp edge (the stem) can poke into a floe between two rim probes while every probe reads
    the hull clear. The hull point nearest to a point p is p - d(p) grad d(p) (exact for a
    distance field, d(p) signed); on a convex edge it is the edge itself. Each point of the
    floe's mid-plane circle is mapped so onto the hull and that hull point is tested against
    the floe's exact cylinder distance; the deepest of the `RIM_POINTS` probes is refined by a
    golden-section search in the angle over its two neighbouring spacings (the mapped depth is
    flat, not smooth, across the arc that faces an edge). The depth is the smaller of the
    radial and the axial depth of that hull point (`cylinder_distance`).
    """
    # the hull points nearest to the floe's axis (its centre and both face centres): for a
    # convex hull the one nearest the axis is the deepest inside the floe's rim; the far
    # field's distance is coarse, so the point found is projected once more onto the hull
    axis_depth = 0.0
    axis_top = -math.inf  # the deepest axis mapping, also when negative
    axis_x = (0.0, 0.0, 0.0)
    axis_n = (0.0, 0.0, 0.0)
    for side in range(3):
        a3 = rotate(q, (0.0, 0.0, 0.5 * (side - 1) * thickness))
        x = (c[0] + a3[0], c[1] + a3[1], c[2] + a3[2])
        for _ in range(2):
            d, gx, gy, gz = _sdf_inline(hull, x[0], x[1], x[2])
            x = (x[0] - d * gx, x[1] - d * gy, x[2] - d * gz)
        dc, nx, ny, nz = cylinder_distance(x, c, q, radius, thickness)
        depth = -dc - abs(_sdf_inline(hull, x[0], x[1], x[2])[0])
        axis_top = max(axis_top, depth)
        if depth > axis_depth:
            axis_depth = depth
            axis_x = x
            axis_n = (nx, ny, nz)
    k = RIM_POINTS
    step = 2.0 * math.pi / k
    o = c
    e1 = rotate(q, (radius, 0.0, 0.0))
    e2 = rotate(q, (0.0, radius, 0.0))
    # a hull point at depth <= h/2 lies within an arc of half a spacing and h/2 of a probe
    reach = 2.0 * radius * math.sin(0.25 * step) + 0.5 * thickness
    best = -1
    best_depth = 0.0
    nearest = math.inf
    for m in range(k):
        p = _circle_point(o, e1, e2, _COS[m], _SIN[m])
        d = _sdf_inline(hull, p[0], p[1], p[2])[0]
        nearest = min(nearest, d)
        if d > reach:
            continue
        depth = _edge_depth(o, e1, e2, _EDGE_COS[m], _EDGE_SIN[m], c, q, radius, thickness,
                            hull)[0]  # fmt: skip
        if best < 0 or depth > best_depth:
            best = m
            best_depth = depth
    if best < 0:
        return axis_depth, axis_x, axis_n, min(nearest - reach, -axis_top)
    # golden-section search for the largest depth on [phi_best - step, phi_best + step]
    lo = (best - 1) * step
    hi = (best + 1) * step
    a = hi - _GOLDEN * (hi - lo)
    b = lo + _GOLDEN * (hi - lo)
    fa = _edge_depth(o, e1, e2, math.cos(a), math.sin(a), c, q, radius, thickness, hull)[0]
    fb = _edge_depth(o, e1, e2, math.cos(b), math.sin(b), c, q, radius, thickness, hull)[0]
    for _ in range(EDGE_ITERATIONS):
        if fa > fb:
            hi = b
            b = a
            fb = fa
            a = hi - _GOLDEN * (hi - lo)
            fa = _edge_depth(o, e1, e2, math.cos(a), math.sin(a), c, q, radius, thickness, hull)[0]
        else:
            lo = a
            a = b
            fa = fb
            b = lo + _GOLDEN * (hi - lo)
            fb = _edge_depth(o, e1, e2, math.cos(b), math.sin(b), c, q, radius, thickness, hull)[0]
    phi = a if fa > fb else b
    depth, x, n = _edge_depth(
        o, e1, e2, math.cos(phi), math.sin(phi), c, q, radius, thickness, hull
    )
    if depth < best_depth:
        depth, x, n = _edge_depth(
            o, e1, e2, math.cos(best * step), math.sin(best * step), c, q, radius, thickness, hull
        )
    if axis_depth > depth:
        return axis_depth, axis_x, axis_n, 0.0
    return depth, x, n, 0.0


FACE_RINGS = ((1.0 / 3.0, 8), (2.0 / 3.0, 16), (1.0, 16))
"""The face search's sample points on the floe's mid-plane disk besides its centre:
(radius / r, points) per ring, the rings' first points on the body x axis."""
FACE_COVER = math.sqrt((1.0 / 6.0) ** 2 + math.sin(math.pi / 16.0) ** 2)
"""Covering radius of the face samples over r [-]: every point of the mid-plane disk lies
within FACE_COVER r of a sample (half the rings' radial step across, half the outer rings'
chord along: sqrt((1/6)^2 + sin(pi/16)^2) = 0.26)."""
FACE_ITERATIONS = 3
"""Alternating projections (onto the hull, back onto the mid-plane disk) per face sample."""


def _face_samples() -> np.ndarray:
    """(samples, 3) the face search's samples (radius share, cos phi, sin phi), the centre
    first, then `FACE_RINGS` (phi = 2 pi m / count, as evaluated in the loop it replaces)."""
    rows = [(0.0, 1.0, 0.0)]
    for share, count in FACE_RINGS:
        for m in range(count):
            phi = 2.0 * math.pi * m / count
            rows.append((share, math.cos(phi), math.sin(phi)))
    return np.array(rows)


_FACE_SAMPLES = _face_samples()
_HEX_COS = np.array([math.cos(m * (math.pi / 3.0)) for m in range(6)])
_HEX_SIN = np.array([math.sin(m * (math.pi / 3.0)) for m in range(6)])
"""cos and sin of the face probes' angles m pi / 3 in `hull_contact` (as evaluated in the loop)."""


@njit(cache=True)
def hull_face_probe(
    c: Vec, q: Quat, radius: float, thickness: float, hull: HullSdf
) -> tuple[float, Vec, Vec, float]:
    """The two-sided test across the faces: (depth [m] (<= 0 if none), hull point [m],
    normal from the floe into the hull, clearance [m]).

    A convex corner or edge of the hull (the stem crossing a tilted floe, the bulb's nose) can
    poke into a face far from every rim and face probe, while the floe's axis and mid-plane
    circle map onto other parts of the hull. Any hull point inside the floe lies within h/2 of
    the mid-plane disk, so within h/2 + `FACE_COVER` r of one of its samples (the centre and
    `FACE_RINGS`): each sample that reads the hull that near is moved by alternating projections
    onto the hull (p - d(p) grad d(p)) and back onto the mid-plane disk, which converge to the
    hull point nearest the disk (for a locally convex hull), and that hull point is tested
    against the floe's exact cylinder as in `hull_edge_probe` (depth less the grid distance
    left there: a lower bound). Within h/2 of the rim the depth and normal are radial: a thin
    floe met edgewise by the stem is pushed off sideways, not along its axis (the smaller of
    the radial and axial depth flips the normal to the axis as a stem point near the mid-plane
    reaches h/2 radially). The clearance is the samples' smallest reading less
    h/2 + `HULL_LIPSCHITZ` `FACE_COVER` r: while it is positive no hull point of the grid can
    lie inside the floe.
    """
    e1 = rotate(q, (radius, 0.0, 0.0))
    e2 = rotate(q, (0.0, radius, 0.0))
    reach = 0.5 * thickness + HULL_LIPSCHITZ * FACE_COVER * radius
    best = 0.0
    best_x = (0.0, 0.0, 0.0)
    best_n = (0.0, 0.0, 0.0)
    clear = math.inf
    for sample in range(_FACE_SAMPLES.shape[0]):  # the trigonometry tabled: bit for bit
        share = _FACE_SAMPLES[sample, 0]
        cphi = _FACE_SAMPLES[sample, 1]
        sphi = _FACE_SAMPLES[sample, 2]
        p = (
            c[0] + share * (cphi * e1[0] + sphi * e2[0]),
            c[1] + share * (cphi * e1[1] + sphi * e2[1]),
            c[2] + share * (cphi * e1[2] + sphi * e2[2]),
        )
        d, gx, gy, gz = _sdf_inline(hull, p[0], p[1], p[2])
        clear = min(clear, d - reach)
        if d > reach:
            continue
        x = (p[0] - d * gx, p[1] - d * gy, p[2] - d * gz)
        for _ in range(FACE_ITERATIONS - 1):
            # back onto the mid-plane disk, then onto the hull again
            bx, by, _bz = rotate_inv(q, (x[0] - c[0], x[1] - c[1], x[2] - c[2]))
            rho = math.sqrt(bx * bx + by * by)
            if rho > radius:
                bx *= radius / rho
                by *= radius / rho
            o = rotate(q, (bx, by, 0.0))
            p = (c[0] + o[0], c[1] + o[1], c[2] + o[2])
            d, gx, gy, gz = _sdf_inline(hull, p[0], p[1], p[2])
            x = (p[0] - d * gx, p[1] - d * gy, p[2] - d * gz)
        # the hull point's depth in the floe: radial within h/2 of the rim, where a thin
        # plate met edgewise (the stem, head on) can only be pushed off sideways; deeper in,
        # the smaller of the radial and the axial depth (`cylinder_distance`)
        bx, by, bz = rotate_inv(q, (x[0] - c[0], x[1] - c[1], x[2] - c[2]))
        rho = math.sqrt(bx * bx + by * by)
        radial = radius - rho
        axial = 0.5 * thickness - abs(bz)
        if radial <= 0.0 or axial <= 0.0:
            continue
        if radial <= 0.5 * thickness and rho > 1e-300:
            inner = radial
            nx, ny, nz = rotate(q, (bx / rho, by / rho, 0.0))
        else:
            dc, nx, ny, nz = cylinder_distance(x, c, q, radius, thickness)
            inner = -dc
        depth = inner - abs(_sdf_inline(hull, x[0], x[1], x[2])[0])
        if depth > best:
            best = depth
            best_x = x
            best_n = (nx, ny, nz)
    return best, best_x, best_n, (0.0 if best > 0.0 else clear)


@njit(cache=True)
def hull_geometry(
    c: Vec, q: Quat, radius: float, thickness: float, hull: HullSdf
) -> tuple[float, Vec, Vec]:
    """Contact of a floe with the hull: (depth [m] (0 if none), normal from the floe into the
    hull, point [m]); probes on both rims and both faces (module docstring)."""
    depth, n, pt, _ = hull_contact(c, q, radius, thickness, hull)
    return depth, n, pt


@njit(cache=True)
def hull_contact(
    c: Vec, q: Quat, radius: float, thickness: float, hull: HullSdf
) -> tuple[float, Vec, Vec, float]:
    """`hull_geometry` and the test's clearance [m]: where no contact is found, how far every
    probe reading is from one that would start a contact (a rim probe within the refinement
    margin, a face probe below zero, a mid-plane probe within the edge search's reach, an axis
    mapping inside the floe, a face sample within the face search's reach); 0 where a contact
    is found or a refinement or search ran. A floe displaced rigidly by less than the
    clearance over `HULL_LIPSCHITZ` reads no contact again (each reading changes by at most
    that bound times its point's displacement)."""
    sw = 0.0
    sp = [0.0, 0.0, 0.0]
    sg = [0.0, 0.0, 0.0]
    deepest = 0.0
    clear = math.inf
    for side in range(2):
        zeta = (0.5 - side) * thickness
        hit = rim_probes(c, q, radius, zeta, hull, -1.0, REFINE_MARGIN * radius)
        clear = min(clear, hit[9] - REFINE_MARGIN * radius)
        if hit[8] > 0.0:
            sw += hit[0]
            for a in range(3):
                sp[a] += hit[1 + a]
                sg[a] += hit[4 + a]
            deepest = max(deepest, hit[7])
        for m in range(7):
            if m == 0:
                bx = 0.0
                by = 0.0
            else:
                bx = _FACE_RADIUS * radius * _HEX_COS[m - 1]
                by = _FACE_RADIUS * radius * _HEX_SIN[m - 1]
            o = rotate(q, (bx, by, zeta))
            p = (c[0] + o[0], c[1] + o[1], c[2] + o[2])
            d, gx, gy, gz = sdf_sample(hull, p[0], p[1], p[2])
            clear = min(clear, d)
            if d >= 0.0:
                continue
            w = -d
            deepest = max(deepest, w)
            sw += w
            sp[0] += w * p[0]
            sp[1] += w * p[1]
            sp[2] += w * p[2]
            sg[0] -= w * gx
            sg[1] -= w * gy
            sg[2] -= w * gz
    # two-sided tests: the hull's sharp edges (stem, bilge) inside the floe's rim or face
    tw, tp, tg, edge_clear = hull_edge_probe(c, q, radius, thickness, hull)
    fw, fp, fg, face_clear = hull_face_probe(c, q, radius, thickness, hull)
    if fw > tw:
        tw, tp, tg = fw, fp, fg
    clear = max(0.0, min(clear, edge_clear, face_clear))
    if tw > deepest:  # an edge contact: its point and the floe's normal there, alone
        deepest = tw
        sw = tw
        for a in range(3):
            sp[a] = tw * tp[a]
            sg[a] = tw * tg[a]
    if sw == 0.0:
        return 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), clear
    gn = math.sqrt(sg[0] * sg[0] + sg[1] * sg[1] + sg[2] * sg[2])
    if gn < 1e-300:
        return 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0
    return (
        deepest,
        (sg[0] / gn, sg[1] / gn, sg[2] / gn),
        (sp[0] / sw, sp[1] / sw, sp[2] / sw),
        0.0,
    )
