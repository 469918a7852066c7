"""The 6-DOF loop (`advance_kernel`) on persistent threads, its result independent of their number.

One thread-pool region runs many steps (`steps_region`); the threads meet at two spin barriers
per step (`floeflow.dem.kernels.sync`) instead of paying a fork-join per phase. A step
(`floeflow.dem.kernels.rigid_step`: half kick, drift, forces, half kick) has three phases:

1. per floe, thread t taking the t-th of equal floe ranges: the half kick(s) and the drift;
   barrier;
2. the contacts, dealt so the costly ones spread evenly: the pairs that passed the bounding-box
   test at the previous step and the floes that met the full hull test there (microseconds
   each, where the others cost nanoseconds; the floes are sorted in space, so they sit together
   in the lists) go to the threads in equal shares of their rank, the others in interleaved
   blocks (`PAIR_BLOCK`, `HULL_BLOCK`). Each pair writes its force and torques into its own
   slot, each floe its hull force into its own row; barrier;
3. per floe, the ranges of phase 1: the floe's contact force and torque summed from the slots
   of its pairs in ascending pair order plus its hull row, its fluid load and the second half
   kick.

Every sum is per floe and taken in one fixed order (a floe's pairs in list order, the hull
impulse over the floes in floe order), so the result is the same to the bit on any number of
threads, and the same as a serial loop that adds the pair forces into the floes in list order.
Thread 0 adds a step's hull impulse to the tally in phase 3; the step's errors are read after
the next step's first barrier, so what a thread writes about them in phase 2 is double-buffered
by the step's parity.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from floeflow.dem.hull_region_grid import HullRegionGrid
from floeflow.dem.hull_sdf import HullSdf
from floeflow.dem.kernels.hull_sdf import sdf_sample
from floeflow.dem.kernels.prism_contact import (
    PrismShape,
    prism_distance,
    prism_hull_geometry,
    prism_pair_geometry,
)
from floeflow.dem.kernels.quaternion import Quat, Vec
from floeflow.dem.kernels.rigid_contact import (
    HULL_LIPSCHITZ,
    contact_force_3d,
    cylinder_distance,
    hull_contact,
    pair_geometry,
)
from floeflow.dem.kernels.rigid_step import (
    DEEP_FLOE_OVERLAP,
    ERR_FLOE_OVERLAP,
    ERR_HULL_OVERLAP,
    ERR_NAN,
    ERR_NONE,
    ERR_TUNNEL,
    _drift_range,
    _kick_range,
    _omega_world,
    _q,
    _tilt_sine,
    build_list,
    fast_range,
    region_of,
    static_range,
)
from floeflow.dem.kernels.rigid_types import (
    AdvanceInputs,
    ContactParams,
    FlowAtFloes,
    HydroParams,
    PairList,
    RigidArrays,
    RigidBodies,
    RigidTally,
    StepPlan,
)
from floeflow.dem.kernels.sync import patient_barrier

F64 = NDArray[np.float64]
I64 = NDArray[np.int64]
I8 = NDArray[np.int8]

PAIR_BLOCK = 8
"""Listed pairs per block of the pair phase's cheap pairs (thread t takes blocks t, t + T, ...;
blocks of 4 shared cache lines and ran slower)."""
HULL_BLOCK = 16
"""Floes per block of the hull phase's cheap floes."""

SPINS = 2000
"""Spins at a barrier before a waiting thread starts to yield the processor."""

EXIT_DONE = 0
EXIT_REBUILD = 1
EXIT_ERROR = 2


class StepWork(NamedTuple):
    """Work space of the loop (T threads, n floes, m listed pairs).

    slots : (m, 9) per pair the force on i [N] and the torques about the centres of i and j of
    that force at the contact point [N m] (i feels (f, t_i), j (-f, -t_j)).
    j_offsets, j_pairs : (n + 1,), (m,) CSR of the pairs by their second floe, ascending.
    hull_ft : (n, 6) each floe's hull contact force [N] and torque [N m].
    floe_hull_force : (n, 3) its force on the hull [N]; floe_region : (n,) the hull region of
    its contact point. hull_clear, hull_ref : (n,), (n, 7) the hull test's clearance [m] and the
    pose (centre, quaternion) it was found at (`_hull_phase`; <= 0 asks for a test).
    fast, slow : (n, 6) the fast (contact, drag, external) and the slow (hydrostatic) load.
    vol : (n,) volume below the surface [m^3].
    moved : (T,) largest squared drift since the list build [m^2]; nan_at : (T,) first floe
    with a non-finite state (-1 if none).
    pair_res : (2, T, 3) per step parity and thread (its first pair with an error, or m; that
    pair's floe i; its touching pairs). hull_res : (2, T, 3) (its first hull error code, its
    floe or n, its hull contacts).
    pair_hot, hull_hot : (2, m), (2, n) int8 per step parity: the pair passed the bounding-box
    test, the floe met the full hull test (the costly ones, dealt evenly at the next step).
    bar : (2,) barrier state. exit : (4,) (step, EXIT_*, error code, floe) as a region left.
    """

    slots: F64
    j_offsets: I64
    j_pairs: I64
    hull_ft: F64
    floe_hull_force: F64
    floe_region: I64
    hull_clear: F64
    hull_ref: F64
    fast: F64
    slow: F64
    vol: F64
    moved: F64
    nan_at: I64
    pair_res: I64
    hull_res: I64
    pair_hot: I8
    hull_hot: I8
    bar: I64
    exit: I64


@njit(cache=True)
def pairs_by_j(pairs: PairList, n: int) -> tuple[I64, I64]:
    """CSR (offsets (n + 1,), pair indices (m,)) of the listed pairs by their second floe, each
    floe's pairs in ascending order."""
    m = pairs.pair_j.shape[0]
    offsets = np.zeros(n + 1, dtype=np.int64)
    for p in range(m):
        offsets[pairs.pair_j[p] + 1] += 1
    for k in range(n):
        offsets[k + 1] += offsets[k]
    fill = offsets[:n].copy()
    out = np.empty(m, dtype=np.int64)
    for p in range(m):
        k = pairs.pair_j[p]
        out[fill[k]] = p
        fill[k] += 1
    return offsets, out


@njit(cache=True)
def new_work(pairs: PairList, n: int, n_threads: int) -> StepWork:
    """`StepWork` for n floes, the list and ``n_threads`` threads (hull clearances zero: every
    floe is tested at the first step)."""
    m = pairs.pair_i.shape[0]
    j_offsets, j_pairs = pairs_by_j(pairs, n)
    return StepWork(
        np.zeros((m, 9)),
        j_offsets,
        j_pairs,
        np.zeros((n, 6)),
        np.zeros((n, 3)),
        np.zeros(n, dtype=np.int64),
        np.zeros(n),
        np.empty((n, 7)),
        np.empty((n, 6)),
        np.empty((n, 6)),
        np.empty(n),
        np.zeros(n_threads),
        np.full(n_threads, -1, dtype=np.int64),
        np.zeros((2, n_threads, 3), dtype=np.int64),
        np.zeros((2, n_threads, 3), dtype=np.int64),
        np.zeros((2, m), dtype=np.int8),
        np.zeros((2, n), dtype=np.int8),
        np.zeros(2, dtype=np.int64),
        np.zeros(4, dtype=np.int64),
    )


@njit(cache=True)
def _relisted(w: StepWork, pairs: PairList, n: int) -> StepWork:
    """``w`` with the slots and the by-j index of a rebuilt list."""
    j_offsets, j_pairs = pairs_by_j(pairs, n)
    return StepWork(np.zeros((pairs.pair_i.shape[0], 9)), j_offsets, j_pairs, w.hull_ft,
                    w.floe_hull_force, w.floe_region, w.hull_clear, w.hull_ref, w.fast, w.slow,
                    w.vol, w.moved, w.nan_at, w.pair_res, w.hull_res,
                    np.zeros((2, pairs.pair_i.shape[0]), dtype=np.int8), w.hull_hot, w.bar,
                    w.exit)  # fmt: skip


@njit(cache=True, inline="always")
def _prism(b: RigidBodies, i: int) -> PrismShape:
    """Floe i's prism (`floeflow.dem.kernels.prism_contact`)."""
    return PrismShape(b.prism_vertices[i], b.prism_lines[i], b.prism_sides, b.thickness[i])


@njit(cache=True, inline="always")
def _centre_inside(b: RigidBodies, p: Vec, c: Vec, q: Quat, j: int) -> bool:
    """Whether point p [m] lies inside floe j (centre c, orientation q)."""
    if b.prism_sides > 0:
        return prism_distance(p, c, q, _prism(b, j))[0] < 0.0
    return cylinder_distance(p, c, q, b.radius[j], b.thickness[j])[0] < 0.0


@njit(cache=True, inline="always")
def _rank_share(hot: I8, t: int, n_threads: int) -> tuple[int, int]:
    """Thread ``t``'s ranks [lo, hi) among the items flagged in ``hot`` (the costly ones of the
    last step), an even split by rank."""
    n_hot = 0
    for k in range(hot.shape[0]):
        n_hot += hot[k]
    return t * n_hot // n_threads, (t + 1) * n_hot // n_threads


@njit(cache=True, inline="always")
def _owned(
    flagged: int, rank: int, lo: int, hi: int, k: int, block: int, t: int, n_threads: int
) -> tuple[bool, int]:
    """Whether thread ``t`` takes item ``k``, and the rank after it: a flagged item by its rank
    among the flagged ones (`_rank_share`), the others in interleaved blocks of ``block``."""
    if flagged:
        return lo <= rank < hi, rank + 1
    return (k // block) % n_threads == t, rank


@njit(cache=True)
def _pair_phase(
    t: int,
    n_threads: int,
    b: RigidBodies,
    law: ContactParams,
    st: RigidArrays,
    pairs: PairList,
    w: StepWork,
    par: int,
    dt: float,
    update: bool,
) -> None:
    """Floe-floe contacts of thread ``t``'s share of the pairs into their slots (touching flags and
    springs updated); (first pair with an error, its floe, touching pairs) into
    ``w.pair_res[par, t]``. (The pair's body is written out here: a compiled call taking the
    named tuples per pair costs more than the body.)"""
    m = pairs.pair_i.shape[0]
    first = m
    bad = -1
    n_ff = 0
    pos = st.position
    vel = st.velocity
    slots = w.slots
    prev = w.pair_hot[par ^ 1]
    cur = w.pair_hot[par]
    lo_rank, hi_rank = _rank_share(prev, t, n_threads)
    rank = 0
    for p in range(m):
        mine, rank = _owned(prev[p], rank, lo_rank, hi_rank, p, PAIR_BLOCK, t, n_threads)
        if mine:
            i = pairs.pair_i[p]
            j = pairs.pair_j[p]
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            dz = pos[j, 2] - pos[i, 2]
            # bounding boxes of the tilted cylinders: horizontal reach r + h/2 sin(tilt),
            # vertical reach h/2 cos(tilt) + r sin(tilt) (exact for level floes)
            si = _tilt_sine(st, i)
            sj = _tilt_sine(st, j)
            hi = 0.5 * b.thickness[i]
            hj = 0.5 * b.thickness[j]
            reach = b.outer_radius[i] + b.outer_radius[j] + hi * si + hj * sj
            up = hi + hj + b.outer_radius[i] * si + b.outer_radius[j] * sj
            depth = 0.0
            ci = (pos[i, 0], pos[i, 1], pos[i, 2])
            cj = (pos[j, 0], pos[j, 1], pos[j, 2])
            hot = dx * dx + dy * dy < reach * reach and abs(dz) < up
            if cur[p] != hot:  # written on a change only: the flags' lines stay shared
                cur[p] = hot
            if hot:
                if b.prism_sides > 0:
                    depth, nrm, pt = prism_pair_geometry(
                        ci, _q(st, i), _prism(b, i), cj, _q(st, j), _prism(b, j)
                    )
                else:
                    depth, nrm, pt = pair_geometry(
                        ci, _q(st, i), b.radius[i], b.thickness[i], cj, _q(st, j), b.radius[j],
                        b.thickness[j],
                    )  # fmt: skip
            if depth <= 0.0:
                if pairs.touch[p]:
                    pairs.spring[p, :] = 0.0
                    pairs.touch[p] = 0
                continue
            if first == m and (
                depth > DEEP_FLOE_OVERLAP * min(b.thickness[i], b.thickness[j])
                or _centre_inside(b, ci, cj, _q(st, j), j)
                or _centre_inside(b, cj, ci, _q(st, i), i)
            ):
                first = p
                bad = i
            wi = _omega_world(b, st, i)
            wj = _omega_world(b, st, j)
            aix = pt[0] - pos[i, 0]
            aiy = pt[1] - pos[i, 1]
            aiz = pt[2] - pos[i, 2]
            ajx = pt[0] - pos[j, 0]
            ajy = pt[1] - pos[j, 1]
            ajz = pt[2] - pos[j, 2]
            vrel = (
                vel[i, 0] + wi[1] * aiz - wi[2] * aiy - (vel[j, 0] + wj[1] * ajz - wj[2] * ajy),
                vel[i, 1] + wi[2] * aix - wi[0] * aiz - (vel[j, 1] + wj[2] * ajx - wj[0] * ajz),
                vel[i, 2] + wi[0] * aiy - wi[1] * aix - (vel[j, 2] + wj[0] * ajy - wj[1] * ajx),
            )
            mi = b.mass[i]
            mj = b.mass[j]
            sp = (pairs.spring[p, 0], pairs.spring[p, 1], pairs.spring[p, 2])
            f, _, s = contact_force_3d(nrm, depth, vrel, sp, mi * mj / (mi + mj), law,
                                       law.mu_ice, dt, update)  # fmt: skip
            pairs.spring[p, 0] = s[0]
            pairs.spring[p, 1] = s[1]
            pairs.spring[p, 2] = s[2]
            pairs.touch[p] = 1
            n_ff += 1
            slots[p, 0] = f[0]
            slots[p, 1] = f[1]
            slots[p, 2] = f[2]
            slots[p, 3] = aiy * f[2] - aiz * f[1]
            slots[p, 4] = aiz * f[0] - aix * f[2]
            slots[p, 5] = aix * f[1] - aiy * f[0]
            slots[p, 6] = ajy * f[2] - ajz * f[1]
            slots[p, 7] = ajz * f[0] - ajx * f[2]
            slots[p, 8] = ajx * f[1] - ajy * f[0]
    w.pair_res[par, t, 0] = first
    w.pair_res[par, t, 1] = bad
    w.pair_res[par, t, 2] = n_ff


@njit(cache=True)
def _hull_phase(
    t: int,
    n_threads: int,
    b: RigidBodies,
    law: ContactParams,
    hull: HullSdf,
    regions: HullRegionGrid,
    st: RigidArrays,
    w: StepWork,
    par: int,
    dt: float,
    update: bool,
) -> None:
    """Hull contacts of thread ``t``'s share of the floes into ``w.hull_ft``, ``w.floe_hull_force``
    and ``w.floe_region``; (first error code, its floe, contacts) into ``w.hull_res[par, t]``.

    A floe clear of the hull is not tested again while its rigid displacement since the test
    that found the clearance (the centre's shift plus the bounding radius times the chord
    2 sin(theta/2) of its rotation) stays below that clearance over `HULL_LIPSCHITZ`: no
    reading of the test can have crossed its threshold, so the test would find no contact
    again. The clearance of a far floe is its centre distance beyond the bounding radius plus
    0.05 r; of a near floe, `hull_contact`'s.
    """
    n = b.radius.shape[0]
    err = ERR_NONE
    bad = n
    n_fh = 0
    pos = st.position
    hull_clear = w.hull_clear
    hull_ref = w.hull_ref
    prev = w.hull_hot[par ^ 1]
    cur = w.hull_hot[par]
    lo_rank, hi_rank = _rank_share(prev, t, n_threads)
    rank = 0
    for i in range(n):
        mine, rank = _owned(prev[i], rank, lo_rank, hi_rank, i, HULL_BLOCK, t, n_threads)
        if mine:
            c = (pos[i, 0], pos[i, 1], pos[i, 2])
            w.floe_hull_force[i, :] = 0.0
            q = _q(st, i)
            if hull_clear[i] > 0.0:
                ref = hull_ref[i]
                dx = c[0] - ref[0]
                dy = c[1] - ref[1]
                dz = c[2] - ref[2]
                dot = q[0] * ref[3] + q[1] * ref[4] + q[2] * ref[5] + q[3] * ref[6]
                moved = math.sqrt(dx * dx + dy * dy + dz * dz) + 2.0 * b.bound_radius[
                    i
                ] * math.sqrt(max(0.0, 1.0 - dot * dot))
                if HULL_LIPSCHITZ * moved < hull_clear[i]:
                    if cur[i]:
                        cur[i] = 0
                    continue  # still clear (not touching: a touching floe has no clearance)
            centre = sdf_sample(hull, c[0], c[1], c[2])[0]
            if centre < 0.0 and err == ERR_NONE:
                err = ERR_TUNNEL
                bad = i
            far = centre - (b.bound_radius[i] + 0.05 * b.radius[i])
            hot = far <= 0.0
            if cur[i] != hot:
                cur[i] = hot
            if far > 0.0:
                depth = 0.0
                clear = far
            elif b.prism_sides > 0:  # tested every step while near (no clearance kept)
                depth, nrm, pt = prism_hull_geometry(c, q, _prism(b, i), hull)
                clear = 0.0
            else:
                depth, nrm, pt, clear = hull_contact(c, q, b.radius[i], b.thickness[i], hull)
            hull_clear[i] = clear
            if clear > 0.0:
                hull_ref[i, 0] = c[0]
                hull_ref[i, 1] = c[1]
                hull_ref[i, 2] = c[2]
                for a in range(4):
                    hull_ref[i, 3 + a] = q[a]
            if depth <= 0.0:
                if st.hull_touch[i]:
                    st.hull_spring[i, :] = 0.0
                    st.hull_touch[i] = 0
                continue
            if depth > 0.5 * b.thickness[i] and err == ERR_NONE:
                err = ERR_HULL_OVERLAP
                bad = i
            om = _omega_world(b, st, i)
            ax = pt[0] - c[0]
            ay = pt[1] - c[1]
            az = pt[2] - c[2]
            vrel = (
                st.velocity[i, 0] + om[1] * az - om[2] * ay,
                st.velocity[i, 1] + om[2] * ax - om[0] * az,
                st.velocity[i, 2] + om[0] * ay - om[1] * ax,
            )
            sp = (st.hull_spring[i, 0], st.hull_spring[i, 1], st.hull_spring[i, 2])
            f, _, s = contact_force_3d(nrm, depth, vrel, sp, b.mass[i], law, law.mu_hull, dt,
                                       update)  # fmt: skip
            st.hull_spring[i, 0] = s[0]
            st.hull_spring[i, 1] = s[1]
            st.hull_spring[i, 2] = s[2]
            st.hull_touch[i] = 1
            w.floe_region[i] = region_of(regions, pt[0], pt[1], pt[2])
            n_fh += 1
            for a in range(3):
                w.hull_ft[i, a] = f[a]
                w.floe_hull_force[i, a] = -f[a]
            w.hull_ft[i, 3] = ay * f[2] - az * f[1]
            w.hull_ft[i, 4] = az * f[0] - ax * f[2]
            w.hull_ft[i, 5] = ax * f[1] - ay * f[0]
    w.hull_res[par, t, 0] = err
    w.hull_res[par, t, 1] = bad
    w.hull_res[par, t, 2] = n_fh


@njit(cache=True)
def _gather(
    st: RigidArrays, pairs: PairList, w: StepWork, has_hull: bool, lo: int, hi: int
) -> None:
    """Contact force and torque of floes ``lo``..``hi`` - 1 into ``st.force``/``st.torque``:
    the touching pairs' slots summed in ascending pair order, then the hull contact."""
    slots = w.slots
    for k in range(lo, hi):
        a = pairs.offsets[k]
        a_end = pairs.offsets[k + 1]
        c = w.j_offsets[k]
        c_end = w.j_offsets[k + 1]
        f0 = 0.0
        f1 = 0.0
        f2 = 0.0
        t0 = 0.0
        t1 = 0.0
        t2 = 0.0
        while a < a_end or c < c_end:
            if c >= c_end or (a < a_end and a < w.j_pairs[c]):
                p = a
                a += 1
                if pairs.touch[p]:
                    f0 += slots[p, 0]
                    f1 += slots[p, 1]
                    f2 += slots[p, 2]
                    t0 += slots[p, 3]
                    t1 += slots[p, 4]
                    t2 += slots[p, 5]
            else:
                p = w.j_pairs[c]
                c += 1
                if pairs.touch[p]:
                    f0 -= slots[p, 0]
                    f1 -= slots[p, 1]
                    f2 -= slots[p, 2]
                    t0 -= slots[p, 6]
                    t1 -= slots[p, 7]
                    t2 -= slots[p, 8]
        if has_hull and st.hull_touch[k]:
            f0 += w.hull_ft[k, 0]
            f1 += w.hull_ft[k, 1]
            f2 += w.hull_ft[k, 2]
            t0 += w.hull_ft[k, 3]
            t1 += w.hull_ft[k, 4]
            t2 += w.hull_ft[k, 5]
        st.force[k, 0] = f0
        st.force[k, 1] = f1
        st.force[k, 2] = f2
        st.torque[k, 0] = t0
        st.torque[k, 1] = t1
        st.torque[k, 2] = t2


@njit(cache=True)
def tally_step(
    st: RigidArrays, w: StepWork, tally: RigidTally, par: int, n_threads: int, dt: float
) -> None:
    """Add the step of parity ``par`` to the tally: its hull impulse (the floes' hull forces
    summed in floe order), the per-floe and per-region impulse and contact steps, the counts."""
    n_ff = 0
    n_fh = 0
    for t in range(n_threads):
        n_ff += w.pair_res[par, t, 2]
        n_fh += w.hull_res[par, t, 2]
    hx = 0.0
    hy = 0.0
    hz = 0.0
    fh = w.floe_hull_force
    if n_fh:
        for i in range(st.hull_touch.shape[0]):
            if st.hull_touch[i]:
                hx += fh[i, 0]
                hy += fh[i, 1]
                hz += fh[i, 2]
    tally.hull_impulse[0] += hx * dt
    tally.hull_impulse[1] += hy * dt
    tally.hull_impulse[2] += hz * dt
    if n_fh:
        for i in range(st.hull_touch.shape[0]):
            if st.hull_touch[i]:
                tally.hull_contact_steps[i] += 1
                for a in range(3):
                    tally.floe_hull_impulse[i, a] += fh[i, a] * dt
                    tally.region_impulse[w.floe_region[i], a] += fh[i, a] * dt
    tally.counts[0] += n_ff
    tally.counts[1] += n_fh


@njit(cache=True)
def step_error(w: StepWork, m: int, n: int, par: int, n_threads: int) -> tuple[int, int]:
    """The first error of the step of parity ``par``: (error code, floe); a floe-floe one in
    pair order first, else a hull one in floe order (the serial loop's order)."""
    first = m
    floe = -1
    for t in range(n_threads):
        if w.pair_res[par, t, 0] < first:
            first = w.pair_res[par, t, 0]
            floe = w.pair_res[par, t, 1]
    if first < m:
        return ERR_FLOE_OVERLAP, floe
    code = ERR_NONE
    floe = n
    for t in range(n_threads):
        if w.hull_res[par, t, 0] != ERR_NONE and w.hull_res[par, t, 1] < floe:
            code = w.hull_res[par, t, 0]
            floe = w.hull_res[par, t, 1]
    if code == ERR_NONE:
        return ERR_NONE, -1
    return code, floe


@njit(cache=True)
def _thread_steps(
    t: int,
    inp: AdvanceInputs,
    st: RigidArrays,
    pairs: PairList,
    plan: StepPlan,
    tally: RigidTally,
    w: StepWork,
) -> None:
    """Thread ``t``'s share of steps ``plan.first_step``.. (module docstring); with
    ``plan.at_contacts`` that step's kick and drift are done (the region re-entered after a list
    rebuild). Leaves, every thread at the same point, after the last step (whose errors are left
    to the caller), on an error or when the list needs a rebuild; ``w.exit`` (thread 0) says
    which."""
    b = inp.bodies
    law = inp.law
    hp = inp.hydro
    flow = inp.flow
    has_hull = inp.has_hull
    n_threads = plan.n_threads
    n_steps = plan.n_steps
    dt = plan.dt
    fluid_every = plan.fluid_every
    n = b.radius.shape[0]
    m = pairs.pair_i.shape[0]
    combined = fluid_every == 1
    half = 0.5 * dt
    limit = 0.25 * pairs.skin * pairs.skin
    lo = t * n // n_threads
    hi = (t + 1) * n // n_threads
    pending = False
    step = plan.first_step
    skip = plan.at_contacts
    while step < n_steps:
        par = step & 1
        if not skip:
            if not combined and step % fluid_every == 0:
                block = min(fluid_every, n_steps - step)
                _kick_range(b, st, w.slow, 0.5 * block * dt, lo, hi)
            _kick_range(b, st, w.fast, half, lo, hi)
            _drift_range(b, st, pairs.reference, dt, lo, hi, w.moved, w.nan_at, t)
            if n_threads > 1:
                patient_barrier(w.bar, n_threads, SPINS)
            if pending:
                pending = False
                err, floe = step_error(w, m, n, par ^ 1, n_threads)
                if err != ERR_NONE:
                    if t == 0:
                        w.exit[0] = step - 1
                        w.exit[1] = EXIT_ERROR
                        w.exit[2] = err
                        w.exit[3] = floe
                    return
            worst = 0.0
            nan_at = -1
            for u in range(n_threads):
                worst = max(worst, w.moved[u])
                if nan_at < 0 and w.nan_at[u] >= 0:
                    nan_at = w.nan_at[u]
            if nan_at >= 0 or worst > limit:
                if t == 0:
                    w.exit[0] = step
                    w.exit[1] = EXIT_ERROR if nan_at >= 0 else EXIT_REBUILD
                    w.exit[2] = ERR_NAN if nan_at >= 0 else ERR_NONE
                    w.exit[3] = nan_at
                return
        skip = False
        _pair_phase(t, n_threads, b, law, st, pairs, w, par, dt, True)
        if has_hull:
            _hull_phase(t, n_threads, b, law, inp.hull, inp.regions, st, w, par, dt, True)
        if n_threads > 1:
            patient_barrier(w.bar, n_threads, SPINS)
        if t == 0:  # nobody writes the contacts' results until the next step's barrier
            tally_step(st, w, tally, par, n_threads, dt)
        _gather(st, pairs, w, has_hull, lo, hi)
        if combined:
            static_range(b, hp, flow, st, w.slow, w.vol, lo, hi)
        fast_range(b, hp, flow, st, inp.external_force, inp.external_torque, w.vol, w.fast, lo,
                   hi)  # fmt: skip
        if combined:
            for i in range(lo, hi):
                for a in range(6):
                    w.fast[i, a] += w.slow[i, a]
        _kick_range(b, st, w.fast, half, lo, hi)
        if not combined and ((step + 1) % fluid_every == 0 or step + 1 == n_steps):
            block = min(fluid_every, n_steps - (step // fluid_every) * fluid_every)
            static_range(b, hp, flow, st, w.slow, w.vol, lo, hi)
            _kick_range(b, st, w.slow, 0.5 * block * dt, lo, hi)
        pending = True
        step += 1
    if t == 0:
        w.exit[0] = step
        w.exit[1] = EXIT_DONE
        w.exit[2] = ERR_NONE
        w.exit[3] = -1


@njit(cache=True, parallel=True)
def steps_region(
    b: RigidBodies,
    law: ContactParams,
    hp: HydroParams,
    flow: FlowAtFloes,
    hull: HullSdf,
    has_hull: bool,
    regions: HullRegionGrid,
    ext_f: F64,
    ext_t: F64,
    st: RigidArrays,
    pairs: PairList,
    plan: StepPlan,
    tally: RigidTally,
    w: StepWork,
) -> None:
    """`_thread_steps` on ``plan.n_threads`` threads at once (one prange iteration per thread).

    Takes the fields of `AdvanceInputs` one by one and builds it inside the loop: numba's
    parallel loop (0.68) splits a named tuple it hands its threads into fields and must find
    where each was defined, which fails for a named tuple read from a field of another
    (`AdvanceInputs` as the argument: "scalar type ... given for non scalar argument")."""
    for t in prange(plan.n_threads):
        inp = AdvanceInputs(b, law, hp, flow, hull, has_hull, regions, ext_f, ext_t)
        _thread_steps(t, inp, st, pairs, plan, tally, w)


@njit(cache=True)
def advance_kernel(
    inp: AdvanceInputs,
    st: RigidArrays,
    pairs: PairList,
    plan: StepPlan,
    fresh: bool,
    tally: RigidTally,
) -> tuple[PairList, int, int, int]:
    """Steps ``plan.first_step``..``plan.n_steps`` - 1 of size ``plan.dt`` [s]
    (`floeflow.dem.kernels.rigid_step`), the state and the tally changed in place, on
    ``plan.n_threads`` threads (the result does not depend on their number).

    The static fluid load (hydrostatics, the flow's inertia forces and gravity) is evaluated
    every ``plan.fluid_every`` steps and applied as two half kicks around each block of steps
    (the multiple-time-step splitting r-RESPA, Tuckerman, Berne and Martyna 1992, J. Chem. Phys.
    97, 1990: symplectic and time reversible for a conservative slow force); ``fluid_every`` = 1
    evaluates it every step and kicks it with the contacts (plain velocity Verlet). Keep the
    block well below the contact period (tests/test_rigid_hydro.py: 5 ms blocks give the
    held-under force to 1e-6, 15 ms blocks bias it by 1.4 %).

    ``fresh``: the state has no contact force yet; evaluate it first without advancing springs.
    Returns (the pair list, error code, step, floe); the error code is ERR_NONE or the first
    blow-up (NaN, floe overlap beyond half a thickness, hull overlap beyond half a thickness,
    a floe centre inside the hull), the loop stopping at that step.
    """
    b = inp.bodies
    has_hull = inp.has_hull
    n_steps = plan.n_steps
    dt = plan.dt
    nt = plan.n_threads
    n = b.radius.shape[0]
    m = pairs.pair_i.shape[0]
    w = new_work(pairs, n, nt)
    if fresh:
        _pair_phase(0, 1, b, inp.law, st, pairs, w, 0, dt, False)
        if has_hull:
            _hull_phase(0, 1, b, inp.law, inp.hull, inp.regions, st, w, 0, dt, False)
        _gather(st, pairs, w, has_hull, 0, n)
        err, floe = step_error(w, m, n, 0, 1)
        if err != ERR_NONE:
            return pairs, err, 0, floe
    static_range(b, inp.hydro, inp.flow, st, w.slow, w.vol, 0, n)
    fast_range(b, inp.hydro, inp.flow, st, inp.external_force, inp.external_torque, w.vol,
               w.fast, 0, n)  # fmt: skip
    if plan.fluid_every == 1:  # one load, kicked with the contacts: velocity Verlet
        for i in range(n):
            for a in range(6):
                w.fast[i, a] += w.slow[i, a]
    while True:
        if nt == 1:
            _thread_steps(0, inp, st, pairs, plan, tally, w)
        else:
            steps_region(inp.bodies, inp.law, inp.hydro, inp.flow, inp.hull, has_hull,
                         inp.regions, inp.external_force, inp.external_torque, st, pairs, plan,
                         tally, w)  # fmt: skip
        step = w.exit[0]
        if w.exit[1] == EXIT_ERROR:
            return pairs, w.exit[2], step, w.exit[3]
        if w.exit[1] == EXIT_DONE:
            break
        pairs = build_list(st.position, b.bound_radius, pairs.skin, pairs)
        w = _relisted(w, pairs, n)
        m = pairs.pair_i.shape[0]
        plan = StepPlan(step, True, n_steps, dt, plan.fluid_every, nt)
    if n_steps > 0:  # the last step's errors
        err, floe = step_error(w, m, n, (n_steps - 1) & 1, nt)
        if err != ERR_NONE:
            return pairs, err, n_steps - 1, floe
    return pairs, ERR_NONE, n_steps, -1
