"""Event-driven Lubachevsky-Stillinger growth of hard disks (Lubachevsky & Stillinger 1990,
J. Stat. Phys. 60 561; growing-particle collision rule as in Donev, Torquato & Stillinger 2005,
J. Comput. Phys. 202 737).

Disk i has radius r0_i + r_i s(t): a fixed part r0_i and a growing part r_i s(t), the scale
s(t) = s_ref + g (t - t_ref) growing linearly in time (r0 = 0 is plain LS growth; r = 0 a disk of
fixed size among growing ones, as in `floeflow.ice.generators.banded`). Disks fly ballistically
between elastic collisions with each other and with the walls. Immobile disks (``mobile``
False: fixed obstacles) never move and never hop; a collision with one reflects only the mobile
partner (as off an infinite mass). The x edges act as ``x_mode`` says (`floeflow.ice.kernels`):
walls on the disk extent, periodic, or bounds on the centre only (X_CENTRE: a centre reflects
specularly at x_lo and x_hi, with no growth term, and the disk reaches across). A pair i, j
at centre distance vector dr and relative velocity dv touches again after the smallest tau > 0
with
|dr + dv tau| = sigma + sigma' tau, sigma = r0_i + r0_j + (r_i + r_j) s, sigma' = (r_i + r_j) g:
a quadratic a tau^2 + 2 b tau + c = 0 with a = dv.dv - sigma'^2, b = dr.dv - sigma sigma',
c = dr.dr - sigma^2.
At contact the normal relative velocity u_n (along the unit vector n from j to i) is reflected
in the frame of the growing surfaces, u_n -> 2 (r_i + r_j) g - u_n, which heats the system; the
velocities are rescaled to the starting kinetic energy now and then, either keeping g (a
thermostat: the growth stays equally fast against the thermal motion) or scaling g alike (a
change of time unit only: the growth slows against the heating motion as the pressure rises).

Events: pair collisions, wall collisions and cell crossings on a fixed cell grid of cells at
least 2 max(r0 + r s_end) wide (covering [x_lo, x_hi] and, unless periodic, every disk given,
so obstacles may lie outside the box); one pending event per disk (the earliest), held in an
indexed binary heap keyed by event time. A pair event predicted by disk i is stale once its
partner has had an event since (collision counters); i then predicts anew. Positions are kept
lazily: disk i's centre at time t is (x_i + vx_i (t - t_i), y_i + vy_i (t - t_i)).
Lengths in metres, time in units of ``time_unit``: a disk of kinetic energy 1 (mass (r/r_mean)^2)
moves r_mean per time unit.
"""

# ruff: noqa: NPY002  (numba kernels use the np.random API, seeded per call)
from __future__ import annotations

import math

import numpy as np
from numba import njit

from floeflow.ice.kernels.cells import X_CENTRE, X_PERIODIC, X_WALLS, move_item

EV_PAIR = 0
EV_WALL_X_LO = 1
EV_WALL_X_HI = 2
EV_WALL_Y_LO = 3
EV_WALL_Y_HI = 4
EV_CELL_X_LO = 5
EV_CELL_X_HI = 6
EV_CELL_Y_LO = 7
EV_CELL_Y_HI = 8
EV_NONE = 9

GROWTH_DONE = 0
GROWTH_MAX_EVENTS = 1


@njit(cache=True)
def pair_contact_time(dx, dy, dvx, dvy, sigma, sigma_rate):  # type: ignore[no-untyped-def]
    """Time tau >= 0 until two disks of summed radius ``sigma`` (growing at ``sigma_rate``)
    touch, their centres dx, dy apart with relative velocity dvx, dvy; inf when they never do.

    Solves |dr + dv tau| = sigma + sigma_rate tau with the root forms that avoid cancellation.
    A pair that already touches or overlaps and approaches returns 0.
    """
    a = dvx * dvx + dvy * dvy - sigma_rate * sigma_rate
    b = dx * dvx + dy * dvy - sigma * sigma_rate
    c = dx * dx + dy * dy - sigma * sigma
    if b >= 0.0 and a >= 0.0:
        return math.inf  # moving apart faster than the surfaces grow
    disc = max(b * b - a * c, 0.0)
    if b < 0.0:
        if a > 0.0 and b * b - a * c < 0.0:
            return math.inf  # a near miss
        return max(c / (-b + math.sqrt(disc)), 0.0)
    # b >= 0 and a < 0: separating now, but the growth catches up at the far root
    return (-b - math.sqrt(disc)) / a


@njit(cache=True)
def _heap_less(ev_t, heap, a, b):  # type: ignore[no-untyped-def]
    ta = ev_t[heap[a]]
    tb = ev_t[heap[b]]
    return ta < tb or (ta == tb and heap[a] < heap[b])


@njit(cache=True)
def _heap_swap(heap, where, a, b):  # type: ignore[no-untyped-def]
    ia = heap[a]
    ib = heap[b]
    heap[a] = ib
    heap[b] = ia
    where[ib] = a
    where[ia] = b


@njit(cache=True)
def heap_update(ev_t, heap, where, i):  # type: ignore[no-untyped-def]
    """Restore the heap order after disk i's event time changed."""
    n = heap.size
    k = where[i]
    while k > 0:
        p = (k - 1) // 2
        if _heap_less(ev_t, heap, k, p):
            _heap_swap(heap, where, k, p)
            k = p
        else:
            break
    while True:
        c = 2 * k + 1
        if c >= n:
            break
        if c + 1 < n and _heap_less(ev_t, heap, c + 1, c):
            c += 1
        if _heap_less(ev_t, heap, c, k):
            _heap_swap(heap, where, k, c)
            k = c
        else:
            break


@njit(cache=True)
def _predict(  # type: ignore[no-untyped-def]
    i, now, x, y, vx, vy, tl, r, r0, s_now, g, x_lo, x_hi, y_lo, y_hi, x_mode, gx_lo,
    ncx, ncy, hx, hy, dcx, dcy, cell_items, cell_count, count,
    ev_t, ev_type, ev_partner, ev_pcount,
):  # fmt: skip
    """Disk i's earliest event after ``now`` (disk i is mobile and at its position at ``now``;
    the cell grid starts at x = ``gx_lo``)."""
    periodic = x_mode == X_PERIODIC
    best = math.inf
    kind = EV_NONE
    partner = -1
    ri = r[i]
    xi = x[i]
    yi = y[i]
    # walls
    rate = ri * g - vy[i]
    if rate > 0.0:
        t = max((yi - (r0[i] + ri * s_now) - y_lo) / rate, 0.0)
        if t < best:
            best, kind = t, EV_WALL_Y_LO
    rate = ri * g + vy[i]
    if rate > 0.0:
        t = max((y_hi - yi - (r0[i] + ri * s_now)) / rate, 0.0)
        if t < best:
            best, kind = t, EV_WALL_Y_HI
    if x_mode == X_WALLS:
        rate = ri * g - vx[i]
        if rate > 0.0:
            t = max((xi - (r0[i] + ri * s_now) - x_lo) / rate, 0.0)
            if t < best:
                best, kind = t, EV_WALL_X_LO
        rate = ri * g + vx[i]
        if rate > 0.0:
            t = max((x_hi - xi - (r0[i] + ri * s_now)) / rate, 0.0)
            if t < best:
                best, kind = t, EV_WALL_X_HI
    elif x_mode == X_CENTRE:  # the centre reflects at the bounds
        if vx[i] < 0.0:
            t = max((xi - x_lo) / -vx[i], 0.0)
            if t < best:
                best, kind = t, EV_WALL_X_LO
        elif vx[i] > 0.0:
            t = max((x_hi - xi) / vx[i], 0.0)
            if t < best:
                best, kind = t, EV_WALL_X_HI
    # cell crossings (none out of the grid through a wall)
    cx = dcx[i]
    cy = dcy[i]
    if vx[i] > 0.0 and (periodic or cx < ncx - 1):
        t = max((gx_lo + (cx + 1) * hx - xi) / vx[i], 0.0)
        if t < best:
            best, kind = t, EV_CELL_X_HI
    elif vx[i] < 0.0 and (periodic or cx > 0):
        t = max((gx_lo + cx * hx - xi) / vx[i], 0.0)
        if t < best:
            best, kind = t, EV_CELL_X_LO
    if vy[i] > 0.0 and cy < ncy - 1:
        t = max((y_lo + (cy + 1) * hy - yi) / vy[i], 0.0)
        if t < best:
            best, kind = t, EV_CELL_Y_HI
    elif vy[i] < 0.0 and cy > 0:
        t = max((y_lo + cy * hy - yi) / vy[i], 0.0)
        if t < best:
            best, kind = t, EV_CELL_Y_LO
    # pairs in the 3 x 3 cells around, own cell first (an early small `best` skips more)
    period = x_hi - x_lo
    for ddx in (0, -1, 1):
        ccx = cx + ddx
        if periodic:
            ccx = ccx % ncx
        elif ccx < 0 or ccx >= ncx:
            continue
        for ddy in (0, -1, 1):
            ccy = cy + ddy
            if ccy < 0 or ccy >= ncy:
                continue
            c = ccx * ncy + ccy
            for q in range(cell_count[c]):
                j = cell_items[c, q]
                if j == i:
                    continue
                dt = now - tl[j]
                dx = xi - (x[j] + vx[j] * dt)
                if periodic:
                    dx -= period * math.floor(dx / period + 0.5)
                dy = yi - (y[j] + vy[j] * dt)
                sig = ri + r[j]
                dvx = vx[i] - vx[j]
                dvy = vy[i] - vy[j]
                # cannot touch before `best`: closing speed <= |dvx| + |dvy| + sig g (no root)
                reach = r0[i] + r0[j] + sig * s_now + (abs(dvx) + abs(dvy) + sig * g) * best
                if dx * dx + dy * dy > reach * reach:
                    continue
                t = pair_contact_time(dx, dy, dvx, dvy, r0[i] + r0[j] + sig * s_now, sig * g)
                if t < best:
                    best, kind, partner = t, EV_PAIR, j
    ev_t[i] = now + best
    ev_type[i] = kind
    ev_partner[i] = partner
    ev_pcount[i] = count[partner] if partner >= 0 else 0


@njit(cache=True)
def _cell_move(i, c_new, dcx, dcy, ncy, cell_items, cell_count, slot):  # type: ignore[no-untyped-def]
    move_item(i, dcx[i] * ncy + dcy[i], c_new, cell_items, cell_count, slot)
    dcx[i] = c_new // ncy
    dcy[i] = c_new % ncy


@njit(cache=True)
def _fits(  # type: ignore[no-untyped-def]
    i, skip, ri, xi, yi, cx, cy, now, x, y, vx, vy, tl, r, r0, s_now, x_lo, x_hi, y_lo, y_hi,
    x_mode, ncx, ncy, cell_items, cell_count,
):  # fmt: skip
    """Whether disk i at (xi, yi) in cell (cx, cy) with radius ``ri`` s_now overlaps no wall
    and no disk other than ``skip`` (with a relative clearance of 1e-9)."""
    rs = (r0[i] + ri * s_now) * (1.0 + 1e-9)
    if yi - rs < y_lo or yi + rs > y_hi:
        return False
    if x_mode == X_WALLS and (xi - rs < x_lo or xi + rs > x_hi):
        return False
    periodic = x_mode == X_PERIODIC
    period = x_hi - x_lo
    for ddx in range(-1, 2):
        ccx = cx + ddx
        if periodic:
            ccx = ccx % ncx
        elif ccx < 0 or ccx >= ncx:
            continue
        for ccy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            c = ccx * ncy + ccy
            for q in range(cell_count[c]):
                k = cell_items[c, q]
                if k == i or k == skip:
                    continue
                dt = now - tl[k]
                dx = xi - (x[k] + vx[k] * dt)
                if periodic:
                    dx -= period * math.floor(dx / period + 0.5)
                dy = yi - (y[k] + vy[k] * dt)
                sig = rs + (r0[k] + r[k] * s_now) * (1.0 + 1e-9)
                if dx * dx + dy * dy <= sig * sig:
                    return False
    return True


@njit(cache=True)
def grow_disks(  # type: ignore[no-untyped-def]
    x, y, vx, vy, r, r0, mass, mobile, s_start, s_end, growth_rate, x_lo, x_hi, y_lo, y_hi,
    x_mode, max_events, rescale_every, thermostat, hop_tries, seed,
):  # fmt: skip
    """Grow hard disks of radii ``r0`` + ``r`` s from s_start to s_end in place (x, y, vx, vy).

    Parameters
    ----------
    x, y : ndarray, shape (n,)
        Centres [m], non-overlapping at radii r0 + r s_start; the mobile ones inside the box
        (in y, and in x as ``x_mode`` says); overwritten with the centres at s_end.
    vx, vy : ndarray, shape (n,)
        Starting velocities [m per time unit]; overwritten with the final ones (zero for the
        immobile disks).
    r : ndarray, shape (n,)
        Growing part of the radii [m]: r0 + r at s = 1.
    r0 : ndarray, shape (n,)
        Fixed part of the radii [m] (zeros for plain LS growth).
    mass : ndarray, shape (n,)
        Disk masses (any unit, finite and > 0 for the mobile disks).
    mobile : ndarray of bool, shape (n,)
        False: a fixed obstacle, which never moves, never hops and reflects a mobile disk that
        hits it as an infinite mass would. Immobile disks may lie outside the box (e.g. left of
        x_lo, unless periodic); they should not grow (r = 0): nothing keeps them off the walls.
    s_start, s_end : float
        Scale of the radii at the start and at the end.
    growth_rate : float
        ds/dt at the start [1 / time unit].
    x_lo, x_hi, y_lo, y_hi : float
        The box [m]; walls in y (on the disk extent).
    x_mode : int
        How the x edges act: X_WALLS (0) walls on the disk extent, X_PERIODIC (1) periodic
        with period x_hi - x_lo (then at least 3 cells of 2 max(r0 + r s_end) long), X_CENTRE
        (2) bounds on the centres (x_lo <= x <= x_hi; a centre reflects specularly there, the
        disk reaches across).
    max_events : int
        Give up after this many events.
    rescale_every : int
        Events between rescalings of the velocities to the starting kinetic energy.
    thermostat : bool
        True: ds/dt stays ``growth_rate``, so the growth stays equally fast against the
        thermal motion (every event is predicted anew at each rescaling). False: ds/dt is
        rescaled with the velocities, a mere change of time unit, so the collisions of the
        growing disks heat the packing and the growth slows against the thermal motion as the
        pressure rises (plain LS without a thermostat; cheaper).
    hop_tries : float
        Relocation attempts per pair collision: the smaller disk of the pair (if mobile) jumps
        to a uniformly random spot where it overlaps nothing (the disks that collide most are
        the caged ones). 0 turns hops off.
    seed : int
        Seed of the hop moves' random stream.

    Returns
    -------
    (status, s_reached, n_events, n_collisions, n_hops)
        status GROWTH_DONE when s reached s_end, GROWTH_MAX_EVENTS when the event budget ran out
        first (the disks are then returned at s_reached, still without overlap).
    """
    n = x.size
    periodic = x_mode == X_PERIODIC
    cell = 2.0 * float(np.max(r0 + r * s_end)) * (1.0 + 1e-9)
    gx_lo = x_lo
    gx_hi = x_hi
    if not periodic:  # the grid covers every disk (obstacles may lie outside the box)
        gx_lo = min(x_lo, float(np.min(x)))
        gx_hi = max(x_hi, float(np.max(x)))
    ncx = max(1, int((gx_hi - gx_lo) / cell))
    ncy = max(1, int((y_hi - y_lo) / cell))
    hx = (gx_hi - gx_lo) / ncx
    hy = (y_hi - y_lo) / ncy
    rho = float(np.min(r0 + r * s_start))
    cap = int((hx + 2.0 * rho) * (hy + 2.0 * rho) / (math.pi * rho * rho)) + 8
    cap = min(cap, n)
    cell_items = np.empty((ncx * ncy, cap), np.int64)
    cell_count = np.zeros(ncx * ncy, np.int64)
    dcx = np.empty(n, np.int64)
    dcy = np.empty(n, np.int64)
    slot = np.empty(n, np.int64)
    period = x_hi - x_lo
    for i in range(n):
        if periodic:
            x[i] = x_lo + (x[i] - x_lo) % period
        if not mobile[i]:
            vx[i] = 0.0
            vy[i] = 0.0
        cx = min(max(int((x[i] - gx_lo) / hx), 0), ncx - 1)
        cy = min(max(int((y[i] - y_lo) / hy), 0), ncy - 1)
        c = cx * ncy + cy
        dcx[i] = cx
        dcy[i] = cy
        slot[i] = cell_count[c]
        cell_items[c, cell_count[c]] = i
        cell_count[c] += 1
    tl = np.zeros(n)
    count = np.zeros(n, np.int64)
    ev_t = np.full(n, math.inf)  # immobile disks have no events of their own
    ev_type = np.full(n, EV_NONE, np.int64)
    ev_partner = np.full(n, -1, np.int64)
    ev_pcount = np.zeros(n, np.int64)
    ke0 = 0.0
    for i in range(n):
        ke0 += 0.5 * mass[i] * (vx[i] * vx[i] + vy[i] * vy[i])
    g = growth_rate
    s_ref = s_start
    t_ref = 0.0
    now = 0.0
    for i in range(n):
        if mobile[i]:
            _predict(
                i, now, x, y, vx, vy, tl, r, r0, s_ref, g, x_lo, x_hi, y_lo, y_hi, x_mode, gx_lo,
                ncx, ncy, hx, hy, dcx, dcy, cell_items, cell_count, count,
                ev_t, ev_type, ev_partner, ev_pcount,
            )  # fmt: skip
    heap = np.argsort(ev_t, kind="mergesort")  # sorted (ties by index): a valid heap
    where = np.empty(n, np.int64)
    for k in range(n):
        where[heap[k]] = k
    n_events = 0
    n_coll = 0
    n_hop = 0
    hop_credit = 0.0
    status = GROWTH_DONE
    np.random.seed(seed)
    while n > 0:
        t_end = t_ref + (s_end - s_ref) / g
        i = heap[0]
        te = ev_t[i]
        if te >= t_end:
            now = t_end
            break
        if n_events >= max_events:
            status = GROWTH_MAX_EVENTS  # stop at the last event: every pair is apart or touches
            break
        kind = ev_type[i]
        j = ev_partner[i]
        if kind == EV_PAIR and count[j] != ev_pcount[i]:
            # the partner changed course since: predict again from i's last position
            dt = now - tl[i]
            x[i] += vx[i] * dt
            y[i] += vy[i] * dt
            tl[i] = now
            s_now = s_ref + g * (now - t_ref)
            _predict(
                i, now, x, y, vx, vy, tl, r, r0, s_now, g, x_lo, x_hi, y_lo, y_hi, x_mode, gx_lo,
                ncx, ncy, hx, hy, dcx, dcy, cell_items, cell_count, count,
                ev_t, ev_type, ev_partner, ev_pcount,
            )  # fmt: skip
            heap_update(ev_t, heap, where, i)
            continue
        now = te
        n_events += 1
        s_now = s_ref + g * (now - t_ref)
        dt = now - tl[i]
        x[i] += vx[i] * dt
        y[i] += vy[i] * dt
        tl[i] = now
        count[i] += 1
        if kind == EV_PAIR:
            n_coll += 1
            dt = now - tl[j]
            x[j] += vx[j] * dt
            y[j] += vy[j] * dt
            tl[j] = now
            if mobile[j]:
                count[j] += 1
            dx = x[i] - x[j]
            if periodic:
                dx -= period * math.floor(dx / period + 0.5)
            dy = y[i] - y[j]
            d = math.sqrt(dx * dx + dy * dy)
            nx = dx / d
            ny = dy / d
            w = (vx[i] - vx[j]) * nx + (vy[i] - vy[j]) * ny - (r[i] + r[j]) * g
            if w < 0.0:
                if mobile[j]:
                    mu = mass[i] * mass[j] / (mass[i] + mass[j])
                    jn = -2.0 * w * mu
                    vx[i] += jn / mass[i] * nx
                    vy[i] += jn / mass[i] * ny
                    vx[j] -= jn / mass[j] * nx
                    vy[j] -= jn / mass[j] * ny
                else:  # off a fixed obstacle: only i reflects, as off an infinite mass
                    vx[i] -= 2.0 * w * nx
                    vy[i] -= 2.0 * w * ny
        elif kind == EV_WALL_Y_LO:
            vy[i] = 2.0 * r[i] * g - vy[i]
        elif kind == EV_WALL_Y_HI:
            vy[i] = -2.0 * r[i] * g - vy[i]
        elif kind == EV_WALL_X_LO:
            vx[i] = -vx[i] if x_mode == X_CENTRE else 2.0 * r[i] * g - vx[i]
        elif kind == EV_WALL_X_HI:
            vx[i] = -vx[i] if x_mode == X_CENTRE else -2.0 * r[i] * g - vx[i]
        elif kind == EV_CELL_X_HI:
            cx = dcx[i] + 1
            if cx == ncx:
                cx = 0
                x[i] -= period
            _cell_move(i, cx * ncy + dcy[i], dcx, dcy, ncy, cell_items, cell_count, slot)
        elif kind == EV_CELL_X_LO:
            cx = dcx[i] - 1
            if cx < 0:
                cx = ncx - 1
                x[i] += period
            _cell_move(i, cx * ncy + dcy[i], dcx, dcy, ncy, cell_items, cell_count, slot)
        elif kind == EV_CELL_Y_HI:
            _cell_move(i, dcx[i] * ncy + dcy[i] + 1, dcx, dcy, ncy, cell_items, cell_count, slot)
        elif kind == EV_CELL_Y_LO:
            _cell_move(i, dcx[i] * ncy + dcy[i] - 1, dcx, dcy, ncy, cell_items, cell_count, slot)
        _predict(
            i, now, x, y, vx, vy, tl, r, r0, s_now, g, x_lo, x_hi, y_lo, y_hi, x_mode, gx_lo,
            ncx, ncy, hx, hy, dcx, dcy, cell_items, cell_count, count,
            ev_t, ev_type, ev_partner, ev_pcount,
        )  # fmt: skip
        heap_update(ev_t, heap, where, i)
        if kind == EV_PAIR and mobile[j]:
            _predict(
                j, now, x, y, vx, vy, tl, r, r0, s_now, g, x_lo, x_hi, y_lo, y_hi, x_mode, gx_lo,
                ncx, ncy, hx, hy, dcx, dcy, cell_items, cell_count, count,
                ev_t, ev_type, ev_partner, ev_pcount,
            )  # fmt: skip
            heap_update(ev_t, heap, where, j)
        if kind == EV_PAIR:
            hop_credit += hop_tries
            a = i if r0[i] + r[i] * s_now <= r0[j] + r[j] * s_now else j
            if not mobile[a]:  # an obstacle does not hop: its tries lapse
                hop_credit -= math.floor(hop_credit)
            while hop_credit >= 1.0:
                hop_credit -= 1.0
                ra = r0[a] + r[a] * s_now
                if x_mode == X_WALLS:
                    qx = x_lo + ra + np.random.random() * (x_hi - x_lo - 2.0 * ra)
                else:  # periodic, or centre bounds
                    qx = x_lo + np.random.random() * period
                qy = y_lo + ra + np.random.random() * (y_hi - y_lo - 2.0 * ra)
                qcx = min(max(int((qx - gx_lo) / hx), 0), ncx - 1)
                qcy = min(max(int((qy - y_lo) / hy), 0), ncy - 1)
                if not _fits(
                    a, -1, r[a], qx, qy, qcx, qcy, now, x, y, vx, vy, tl, r, r0, s_now,
                    x_lo, x_hi, y_lo, y_hi, x_mode, ncx, ncy, cell_items, cell_count,
                ):  # fmt: skip
                    continue
                n_hop += 1
                x[a] = qx
                y[a] = qy
                tl[a] = now
                count[a] += 1
                if qcx * ncy + qcy != dcx[a] * ncy + dcy[a]:
                    _cell_move(a, qcx * ncy + qcy, dcx, dcy, ncy, cell_items, cell_count, slot)
                _predict(
                    a, now, x, y, vx, vy, tl, r, r0, s_now, g, x_lo, x_hi, y_lo, y_hi, x_mode,
                    gx_lo, ncx, ncy, hx, hy, dcx, dcy, cell_items, cell_count, count,
                    ev_t, ev_type, ev_partner, ev_pcount,
                )  # fmt: skip
                heap_update(ev_t, heap, where, a)
                hop_credit = 0.0
        if n_events % rescale_every == 0:
            # bring every disk to `now` and rescale the velocities to the starting kinetic energy
            ke = 0.0
            for k in range(n):
                dt = now - tl[k]
                x[k] += vx[k] * dt
                y[k] += vy[k] * dt
                tl[k] = now
                ke += 0.5 * mass[k] * (vx[k] * vx[k] + vy[k] * vy[k])
            lam = math.sqrt(ke0 / ke)
            for k in range(n):
                vx[k] *= lam
                vy[k] *= lam
            s_ref = s_now
            t_ref = now
            if thermostat:
                # the growth rate stays: every trajectory changes, so predict every event anew
                for k in range(n):
                    if mobile[k]:
                        _predict(
                            k, now, x, y, vx, vy, tl, r, r0, s_now, g, x_lo, x_hi, y_lo, y_hi,
                            x_mode, gx_lo, ncx, ncy, hx, hy, dcx, dcy, cell_items, cell_count,
                            count, ev_t, ev_type, ev_partner, ev_pcount,
                        )  # fmt: skip
                heap[:] = np.argsort(ev_t, kind="mergesort")
                for k in range(n):
                    where[heap[k]] = k
            else:
                # the growth rate scales alike: a change of time unit, every pending event
                # time stretches about `now`
                g *= lam
                for k in range(n):
                    if ev_t[k] < math.inf:
                        ev_t[k] = now + (ev_t[k] - now) / lam
    s_final = s_ref + g * (now - t_ref)
    for k in range(n):
        dt = now - tl[k]
        x[k] += vx[k] * dt
        y[k] += vy[k] * dt
        if periodic:
            x[k] = x_lo + (x[k] - x_lo) % period
    return status, s_final, n_events, n_coll, n_hop
