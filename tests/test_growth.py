"""Event-driven Lubachevsky-Stillinger growth: contact times, collision rules, invariants."""

from __future__ import annotations

import math

import numpy as np
import pytest

from floeflow.ice import Domain, Packer
from floeflow.ice.kernels.cells import X_CENTRE, X_PERIODIC, X_WALLS
from floeflow.ice.kernels.growth import (
    GROWTH_DONE,
    GROWTH_MAX_EVENTS,
    grow_disks,
    pair_contact_time,
)

NO_RESCALE = 10**12


def brute_pairs(x: np.ndarray, y: np.ndarray, r: np.ndarray, period: float = 0.0) -> int:
    dx = x[:, None] - x[None, :]
    if period > 0.0:
        dx -= period * np.floor(dx / period + 0.5)
    d2 = dx**2 + (y[:, None] - y[None, :]) ** 2
    return int(np.triu(d2 < (r[:, None] + r[None, :]) ** 2, 1).sum())


def test_pair_contact_time_against_the_analytic_roots() -> None:
    # head-on, approaching at 1, sum of radii 0.5 growing at 0.1: 1 - tau = 0.5 + 0.1 tau
    assert pair_contact_time(1.0, 0.0, -1.0, 0.0, 0.5, 0.1) == pytest.approx(0.5 / 1.1, rel=1e-14)
    # receding at 0.1 but growing at 1: the growth catches up, 1 + 0.1 tau = 0.5 + tau
    assert pair_contact_time(1.0, 0.0, 0.1, 0.0, 0.5, 1.0) == pytest.approx(0.5 / 0.9, rel=1e-14)
    # receding faster than the growth, or passing by: never
    assert pair_contact_time(1.0, 0.0, 1.0, 0.0, 0.5, 0.1) == math.inf
    assert pair_contact_time(-2.0, 0.6, 1.0, 0.0, 0.5, 0.0) == math.inf
    # oblique, no growth: |(-2 + tau, 0.3)| = 0.5 -> tau = 2 - 0.4
    assert pair_contact_time(-2.0, 0.3, 1.0, 0.0, 0.5, 0.0) == pytest.approx(1.6, rel=1e-14)
    # general case against numpy's roots of |dr + dv t|^2 - (s + g t)^2
    rng = np.random.default_rng(3)
    for _ in range(200):
        dx, dy, dvx, dvy = rng.normal(size=4)
        sig = 0.3 * math.hypot(dx, dy) * rng.random()
        rate = 0.5 * rng.random()
        coef = [dvx**2 + dvy**2 - rate**2, 2 * (dx * dvx + dy * dvy - sig * rate)]
        coef.append(dx**2 + dy**2 - sig**2)
        roots = [z.real for z in np.roots(coef) if abs(z.imag) < 1e-12 and z.real > 0]
        expect = min(roots) if roots else math.inf
        got = pair_contact_time(dx, dy, dvx, dvy, sig, rate)
        assert got == pytest.approx(expect, rel=1e-9)
    # touching and approaching: now
    assert pair_contact_time(0.5, 0.0, -1.0, 0.0, 0.5, 0.0) == 0.0


def test_wall_bounce_of_a_growing_disk() -> None:
    # one disk r = 0.2 falling at 1 onto the lower wall, growing at ds/dt = 0.1; the box is one
    # cell (cells >= 2 r s_end = 0.52 m), so the first event is the wall: gap 0.05 closes at
    # 1 + r g = 1.02; the disk leaves at 2 r g + 1 (the bounce in the frame of its growing edge)
    x, y = np.array([0.5]), np.array([0.25])
    vx, vy = np.array([0.0]), np.array([-1.0])
    r, m = np.array([0.2]), np.array([1.0])
    st, s, n_ev, n_coll, _ = grow_disks(
        x, y, vx, vy, r, 0 * r, m, m > 0, 1.0, 1.3, 0.1, 0.0, 1.0, 0.0, 0.5, X_WALLS, 1,
        NO_RESCALE, False,
        0.0, 1,
    )  # fmt: skip
    tau = 0.05 / 1.02
    assert st == GROWTH_MAX_EVENTS and n_ev == 1 and n_coll == 0
    assert s == pytest.approx(1.0 + 0.1 * tau, rel=1e-14)
    assert y[0] == pytest.approx(0.25 - tau, rel=1e-14)
    assert y[0] - 0.2 * s == pytest.approx(0.0, abs=1e-15)  # touching the wall
    assert vy[0] == pytest.approx(1.0 + 2 * 0.2 * 0.1, rel=1e-14) and vx[0] == 0.0


def test_head_on_collision_of_growing_disks() -> None:
    # equal disks r = 0.2 at x = 0.6, 1.4 meeting at 1 each, growing at 0.05: contact when
    # 0.8 - 2 tau = 0.4 (1 + 0.05 tau); the normal relative speed 2 becomes 2 + 2 * 0.02
    x, y = np.array([0.6, 1.4]), np.array([0.5, 0.5])
    vx, vy = np.array([1.0, -1.0]), np.zeros(2)
    r, m = np.array([0.2, 0.2]), np.ones(2)
    _st, _s, n_ev, n_coll, _ = grow_disks(
        x, y, vx, vy, r, 0 * r, m, m > 0, 1.0, 2.6, 0.05, 0.0, 2.0, 0.0, 1.0, X_WALLS, 1,
        NO_RESCALE, False,
        0.0, 1,
    )  # fmt: skip
    tau = 0.4 / 2.02
    assert n_ev == 1 and n_coll == 1
    assert x.tolist() == pytest.approx([0.6 + tau, 1.4 - tau], rel=1e-14)
    assert vx.tolist() == pytest.approx([-1.02, 1.02], rel=1e-14)
    assert vy.tolist() == [0.0, 0.0]


def test_head_on_collision_with_fixed_radius_parts() -> None:
    # radius r0 + r s: r0 = 0.1 fixed, r = 0.1 growing at ds/dt = 0.05 from s = 1 (radius 0.2):
    # contact when 0.8 - 2 tau = 0.2 + 0.2 (1 + 0.05 tau), tau = 0.4 / 2.01; only the growing
    # parts push, u_n = 2 -> 2 + 2 (0.1 + 0.1) 0.05 = 2.02
    x, y = np.array([0.6, 1.4]), np.array([0.5, 0.5])
    vx, vy = np.array([1.0, -1.0]), np.zeros(2)
    r, r0, m = np.array([0.1, 0.1]), np.array([0.1, 0.1]), np.ones(2)
    _st, _s, n_ev, n_coll, _ = grow_disks(
        x, y, vx, vy, r, r0, m, m > 0, 1.0, 2.6, 0.05, 0.0, 2.0, 0.0, 1.0, X_WALLS, 1,
        NO_RESCALE, False,
        0.0, 1,
    )  # fmt: skip
    tau = 0.4 / 2.01
    assert n_ev == 1 and n_coll == 1
    assert x.tolist() == pytest.approx([0.6 + tau, 1.4 - tau], rel=1e-14)
    assert vx.tolist() == pytest.approx([-1.01, 1.01], rel=1e-14)


def test_fixed_and_growing_disks_grow_to_their_own_radii() -> None:
    # half the disks at full size (r0 = radius, r = 0), half grown from half size (r0 = 0):
    # at s = 1 every disk has its full radius and nothing overlaps
    x, y, vx, vy, rad, m = random_disks(60, 2.5, 1.2, False, 7)
    grow = np.arange(rad.size) % 2 == 0
    r = np.where(grow, rad, 0.0)
    r0 = np.where(grow, 0.0, rad)
    st, s, *_ = grow_disks(
        x, y, vx, vy, r, r0, m, m > 0, 0.5, 1.0 + 1e-7, 0.05, 0.0, 2.5, 0.0, 1.2, X_WALLS,
        2_000_000, 2000, True, 1.0, 3,
    )  # fmt: skip
    assert st == GROWTH_DONE and s == pytest.approx(1.0 + 1e-7)
    assert brute_pairs(x, y, rad, 0.0) == 0
    assert np.all((y - rad >= 0.0) & (y + rad <= 1.2) & (x - rad >= 0.0) & (x + rad <= 2.5))


def random_disks(n: int, length: float, width: float, periodic: bool, seed: int):  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(seed)
    r = rng.choice([0.05, 0.08, 0.12], n)
    dom = Domain(length_m=length, width_m=width, boundary="periodic-x" if periodic else "inside")
    x, y = Packer().place(r, dom, rng)
    m = (r / r.mean()) ** 2
    vx = rng.normal(size=n) / np.sqrt(m)
    vy = rng.normal(size=n) / np.sqrt(m)
    return x, y, vx, vy, r, m


def test_momentum_and_energy_without_growth_periodic_in_x() -> None:
    # periodic in x, walls in y: pair collisions conserve x momentum and (without growth)
    # kinetic energy; disks cross the seam
    x, y, vx, vy, r, m = random_disks(60, 3.0, 1.5, True, 2)
    px0 = float(np.sum(m * vx))
    ke0 = float(np.sum(m * (vx**2 + vy**2)))
    st, s, _n_ev, n_coll, _ = grow_disks(
        x,
        y,
        vx,
        vy,
        r,
        0 * r,
        m,
        m > 0,
        1.0,
        1.01,
        1e-15,
        0.0,
        3.0,
        0.0,
        1.5,
        X_PERIODIC,
        20000,
        NO_RESCALE,
        False,
        0.0,
        1,
    )
    assert st == GROWTH_MAX_EVENTS and n_coll > 5000
    assert float(np.sum(m * vx)) == pytest.approx(px0, abs=1e-9 * abs(ke0))
    assert float(np.sum(m * (vx**2 + vy**2))) == pytest.approx(ke0, rel=1e-9)
    assert brute_pairs(x, y, r * s * (1 - 1e-9), 3.0) == 0
    assert np.all((x >= 0.0) & (x < 3.0))


def test_growth_heats_and_rescaling_holds_the_energy() -> None:
    x, y, vx, vy, r, m = random_disks(60, 3.0, 1.5, False, 4)
    ke0 = float(np.sum(m * (vx**2 + vy**2)))
    args = (m > 0, 1.0, 1.5, 0.01, 0.0, 3.0, 0.0, 1.5, X_WALLS, 3000)
    a = [q.copy() for q in (x, y, vx, vy)]
    grow_disks(*a, r, 0 * r, m, *args, NO_RESCALE, False, 0.0, 1)
    assert float(np.sum(m * (a[2] ** 2 + a[3] ** 2))) > 1.1 * ke0  # collisions of growing disks
    b = [q.copy() for q in (x, y, vx, vy)]
    grow_disks(*b, r, 0 * r, m, *args, 1, False, 0.0, 1)  # rescaled after every event
    assert float(np.sum(m * (b[2] ** 2 + b[3] ** 2))) == pytest.approx(ke0, rel=1e-12)


@pytest.mark.parametrize("periodic", [False, True])
def test_no_overlap_after_any_event(periodic: bool) -> None:
    # one event per call, continuing from the returned state: nothing overlaps at any event
    # (velocities rescaled after every event, every other call with the thermostat)
    x, y, vx, vy, r, m = random_disks(40, 2.0, 1.0, periodic, 5)
    s = 1.0
    for k in range(600):
        _st, s, *_ = grow_disks(
            x,
            y,
            vx,
            vy,
            r,
            0 * r,
            m,
            m > 0,
            s,
            1.25,
            0.02,
            0.0,
            2.0,
            0.0,
            1.0,
            X_PERIODIC if periodic else X_WALLS,
            1,
            1,
            k % 2 == 1,
            0.5,
            k,
        )
        rs = r * s * (1 - 1e-12)
        assert brute_pairs(x, y, rs, 2.0 if periodic else 0.0) == 0
        assert np.all((y - rs >= 0.0) & (y + rs <= 1.0))
        if not periodic:
            assert np.all((x - rs >= 0.0) & (x + rs <= 2.0))


@pytest.mark.parametrize("thermostat", [False, True])
def test_growth_to_the_target_with_hops_is_exact_and_reproducible(thermostat: bool) -> None:
    # 60 disks from C ~ 0.49 to 0.72 (s = 1 + 1e-7), with relocation hops; same seed, same field
    x, y, vx, vy, r, m = random_disks(60, 2.5, 1.2, False, 6)
    c0 = float(np.sum(np.pi * r**2)) / 3.0
    s0 = math.sqrt(c0 / 0.72)
    r_target = r / s0
    outs = []
    for _ in range(2):
        q = [v.copy() for v in (x, y, vx, vy)]
        res = grow_disks(
            *q,
            r_target,
            0 * r_target,
            m,
            m > 0,
            s0,
            1.0 + 1e-7,
            0.01,
            0.0,
            2.5,
            0.0,
            1.2,
            X_WALLS,
            10**7,
            2000,
            thermostat,
            1.0,
            9,
        )
        outs.append((res, q))
    (st, s, _n_ev, _, n_hop), (xf, yf, _, _) = outs[0]
    assert st == GROWTH_DONE and s == pytest.approx(1.0 + 1e-7, rel=1e-12) and n_hop > 0
    assert brute_pairs(xf, yf, r_target) == 0
    assert np.all((xf - r_target >= 0.0) & (xf + r_target <= 2.5))
    assert np.all((yf - r_target >= 0.0) & (yf + r_target <= 1.2))
    assert outs[0][0] == outs[1][0]
    assert np.array_equal(xf, outs[1][1][0]) and np.array_equal(yf, outs[1][1][1])


def test_bounce_off_a_fixed_disk_keeps_the_speed_and_leaves_the_obstacle() -> None:
    # disk 0 (r = 0.1, growing at ds/dt = 0.05 from s = 1) flies at 1 along x onto the fixed
    # disk 1 (r0 = 0.1, immobile, a finite mass that must not matter): contact when
    # 0.5 - tau = 0.2 + 0.005 tau; u_n = -1 (n from 1 to 0) reflects in the frame of the growing
    # surface, u_n -> 2 sigma' - u_n = 1.01, so vx = -1.01; the obstacle does not move
    x, y = np.array([0.5, 1.0]), np.array([0.5, 0.5])
    vx, vy = np.array([1.0, 0.0]), np.zeros(2)
    r, r0, m = np.array([0.1, 0.0]), np.array([0.0, 0.1]), np.array([1.0, 1e-3])
    mobile = np.array([True, False])
    _st, s, n_ev, n_coll, _ = grow_disks(
        x, y, vx, vy, r, r0, m, mobile, 1.0, 2.0, 0.05, 0.0, 2.0, 0.0, 1.0, X_WALLS, 1,
        NO_RESCALE, False, 0.0, 1,
    )  # fmt: skip
    tau = 0.3 / 1.005
    assert n_ev == 1 and n_coll == 1 and s == pytest.approx(1.0 + 0.05 * tau, rel=1e-14)
    assert x.tolist() == pytest.approx([0.5 + tau, 1.0], rel=1e-14) and x[1] == 1.0
    assert vx.tolist() == pytest.approx([-1.01, 0.0], rel=1e-14) and vy.tolist() == [0.0, 0.0]
    # no growth, an oblique hit (cell crossings before it): the normal component reverses, the
    # speed stays
    x, y = np.array([0.5, 1.0]), np.array([0.45, 0.5])
    vx, vy = np.array([1.0, 0.0]), np.array([0.3, 0.0])
    s = 1.0
    n_coll = 0
    while n_coll == 0:
        _st, s, _n, n_coll, _ = grow_disks(
            x, y, vx, vy, np.zeros(2), np.array([0.1, 0.1]), m, mobile, s, 1.01, 1e-15, 0.0,
            2.0, 0.0, 1.0, X_WALLS, 1, NO_RESCALE, False, 0.0, 1,
        )  # fmt: skip
    assert math.hypot(x[0] - 1.0, y[0] - 0.5) == pytest.approx(0.2, rel=1e-12)
    assert math.hypot(vx[0], vy[0]) == pytest.approx(math.hypot(1.0, 0.3), rel=1e-14)
    assert (x[1], y[1], vx[1], vy[1]) == (1.0, 0.5, 0.0, 0.0)


@pytest.mark.parametrize(("x0", "v0", "x_hit"), [(0.5, -1.0, 0.0), (1.6, 1.0, 2.0)])
def test_a_centre_reflects_at_a_centre_bound(x0: float, v0: float, x_hit: float) -> None:
    # X_CENTRE on [0, 2]: the centre of a disk r = 0.2 (growing at 0.1) reaches the bound after
    # |x_hit - x0| and reflects specularly (no growth term), its edge reaching across
    x, y = np.array([x0]), np.array([0.5])
    vx, vy = np.array([v0]), np.array([0.0])
    r, m = np.array([0.2]), np.array([1.0])
    _st, s, n_ev, n_coll, _ = grow_disks(
        x, y, vx, vy, r, 0 * r, m, m > 0, 1.0, 1.3, 0.1, 0.0, 2.0, 0.0, 1.0, X_CENTRE, 1,
        NO_RESCALE, False, 0.0, 1,
    )  # fmt: skip
    tau = abs(x_hit - x0)
    assert n_ev == 1 and n_coll == 0 and s == pytest.approx(1.0 + 0.1 * tau, rel=1e-14)
    assert x[0] == pytest.approx(x_hit, abs=1e-15) and vx[0] == -v0


def test_no_overlap_after_any_event_with_obstacles_and_centre_bounds() -> None:
    # a packing on [-0.4, 2] x [0, 1]: the disks left of x = 0 and every fourth disk inside are
    # fixed obstacles (r0 = radius, never moving, the left ones outside the box), the others
    # grow from s = 1 in the box x in [0, 2] with centre bounds, one event per call
    x, y, vx, vy, rad, m = random_disks(60, 2.4, 1.0, False, 8)
    x -= 0.4
    mobile = (x >= 0.0) & (np.arange(rad.size) % 4 != 0)
    assert 5 < int(np.sum(~mobile & (x < 0.0))) and 5 < int(np.sum(~mobile & (x >= 0.0)))
    r = np.where(mobile, rad, 0.0)
    r0 = np.where(mobile, 0.0, rad)
    fixed_at = (x[~mobile].copy(), y[~mobile].copy())
    s = 1.0
    reached_across = False
    for k in range(800):
        _st, s, *_ = grow_disks(
            x, y, vx, vy, r, r0, m, mobile, s, 1.3, 1.0, 0.0, 2.0, 0.0, 1.0, X_CENTRE, 1, 1,
            k % 2 == 1, 0.5, k,
        )  # fmt: skip
        rs = (r0 + r * s) * (1 - 1e-12)
        assert brute_pairs(x, y, rs) == 0
        assert np.all((y - rs >= 0.0) & (y + rs <= 1.0))
        assert np.all((x[mobile] >= -1e-12) & (x[mobile] <= 2.0 + 1e-12))
        assert np.array_equal(x[~mobile], fixed_at[0]) and np.array_equal(y[~mobile], fixed_at[1])
        reached_across |= bool(np.any(x[mobile] - rs[mobile] < 0.0))
    assert s > 1.002 and reached_across
