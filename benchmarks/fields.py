"""Benchmark of the floe-field generators: time and achieved C per method, pack scaling, routes.

Usage:
    PYTHONPATH=src python benchmarks/fields.py            # default run, a few minutes
    PYTHONPATH=src python benchmarks/fields.py --full     # longer limits for Algorithms I and II
    PYTHONPATH=src python benchmarks/fields.py --growth   # only: how far hard-disk LS growth gets
    PYTHONPATH=src python benchmarks/fields.py --pack     # only: pack at C = 0.84 and 0.85
    PYTHONPATH=src python benchmarks/fields.py --pack --full  # also LS growth of all at 0.85
    PYTHONPATH=src python benchmarks/fields.py --route    # only: IceRoute at C = 0.84 and 0.85

Times are CPU seconds of this process (one core: the kernels are single-threaded; wall-clock
on a shared machine drifts with its load), after a warm-up call that compiles (or loads from
the numba cache) every kernel: compile time is excluded. A method is skipped, with the reason
printed, where C is above what it can reach or where it would take longer than the time limit.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from floeflow.errors import FloeflowError
from floeflow.ice import (
    Domain,
    GeneticAlgorithm,
    IceRoute,
    Packer,
    RandomDrop,
    floe_diameters,
    generate_field,
    guo2018,
    violations,
)
from floeflow.ice.generators.base import Placer
from floeflow.ice.kernels.cells import X_WALLS
from floeflow.ice.kernels.growth import GROWTH_DONE, grow_disks

CONCENTRATIONS = (0.4, 0.55, 0.6, 0.7, 0.8, 0.84, 0.85)
"""The issue's concentrations, plus 0.55: the highest that Algorithm I is allowed, for a
speed-up of pack over it at a concentration where it works hard, and 0.84: FIRE's limit."""
DOMAINS = ((2.0, 1.0), (10.0, 4.0), (100.0, 10.0))
"""2 m x 1 m (about 35 floes at C = 0.7) is where Algorithm II with the paper's population
finishes, so pack's speed-up over it is measured there; the issue's domains follow."""


def timed(
    placer: Placer, length: float, width: float, c: float, seed: int = 1
) -> tuple[float, float, int] | str:
    """(CPU seconds, achieved C, N) or the reason it failed."""
    t0 = time.process_time()
    try:
        f = generate_field(
            length_m=length, width_m=width, concentration=c, method=placer, seed=seed
        )
    except FloeflowError as exc:
        return f"failed after {time.process_time() - t0:.1f} s: {str(exc).split(';')[0]}"
    dt = time.process_time() - t0
    n_pair, n_out = violations(f.x_m, f.y_m, f.radius_m, f.domain)
    assert n_pair == 0 and n_out == 0
    return dt, f.concentration, f.n_floes


def try_pack_beyond(length: float, width: float, c: float, limit_s: float) -> str:
    """Run pack above the concentration it accepts, to show where it jams."""
    rng = np.random.default_rng(1)
    dom = Domain(length_m=length, width_m=width)
    radius = 0.5 * floe_diameters(guo2018(), domain_area_m2=dom.area_m2, concentration=c, rng=rng)
    t0 = time.process_time()
    limits = {"max_seconds": limit_s, "banded_max_seconds": limit_s}
    try:
        Packer(**limits, growth_max_seconds=limit_s).place(radius, dom, rng)
    except FloeflowError as exc:
        return f"{str(exc).split(':')[0]} in {time.process_time() - t0:.1f} s"
    return f"settled in {time.process_time() - t0:.2f} s (this seed)"


def pack_at_limit(seeds: int, limit_s: float, fire: bool = True, ls_all: bool = False) -> None:
    """pack at C = 0.84 (staged placement) and 0.85 (banded growth) on 10 m x 4 m over several
    seeds, and at 0.84 by LS growth of all floes and by FIRE with relocation alone (the path
    below C = 0.80), and (``ls_all``, 1-4 min a seed) at 0.85 by LS growth of all floes from
    C = 0.7 (the fallback of banded growth) for comparison; then banded growth at 0.85 on
    100 m x 10 m (one seed)."""
    print(f"\n== pack at C = 0.84 and 0.85, 10 m x 4 m, seeds 1-{seeds} (limit {limit_s:g} s) ==")
    limits = {"max_seconds": limit_s, "growth_max_seconds": limit_s}
    runs: list[tuple[str, Packer, float, int]] = [
        ("staged", Packer(**limits), 0.84, seeds),
        ("LS growth", Packer(**limits, staged_up_to=0.0), 0.84, seeds),
        ("banded", Packer(**limits), 0.85, 3 * seeds),
    ]
    if ls_all:
        runs.append(("LS growth", Packer(**limits, banded_above=1.0), 0.85, seeds))
    if fire:
        runs.append(("FIRE+reloc", Packer(max_seconds=limit_s, growth_above=0.85), 0.84, seeds))
    for label, packer, c, n_seeds in runs:
        for seed in range(1, n_seeds + 1):
            res = timed(packer, 10.0, 4.0, c, seed)
            text = res if isinstance(res, str) else f"C = {res[1]:.5f} in {res[0]:.2f} s"
            print(f"{label:>11} C = {c:.2f} seed {seed}: {text}")
    res = timed(Packer(), 100.0, 10.0, 0.85)
    text = res if isinstance(res, str) else f"C = {res[1]:.5f}, {res[2]} floes in {res[0]:.1f} s"
    print(f"{'banded':>11} C = 0.85, 100 m x 10 m, seed 1: {text}")


def growth_ceiling(
    seeds: int, c: float = 0.85, rate: float = 3e-3, hop: float = 1.0, thermostat: bool = True
) -> None:
    """Event-driven Lubachevsky-Stillinger growth (floeflow.ice.kernels.growth) towards C on
    10 m x 4 m between walls, from a pack field at C = 0.7 (radii scaled down), in chunks of 1e6
    events (each restarts at ds/dt = rate) until C is reached or a chunk adds less than 1e-4 to
    C (jammed). pack uses it above C = 0.80 (`floeflow.ice.generators.growth`)."""
    kind = "thermostat" if thermostat else "no thermostat"
    print(
        f"\n== LS growth towards C = {c}, 10 m x 4 m, walls, ds/dt = {rate:g} ({kind}), "
        f"{hop:g} hop tries per collision =="
    )
    one = np.array([0.5])
    grow_disks(
        one, one.copy(), one * 0, one * 0, one * 0.1, one * 0, one, one > 0, 1, 1.1, 0.1, 0, 1,
        0, 1, X_WALLS, 9, 9, thermostat, 0, 1,
    )  # fmt: skip
    for seed in range(1, seeds + 1):
        rng = np.random.default_rng(seed)
        dom = Domain(length_m=10.0, width_m=4.0)
        r = 0.5 * floe_diameters(guo2018(), domain_area_m2=dom.area_m2, concentration=c, rng=rng)
        t0 = time.process_time()
        s = float(np.sqrt(0.7 / c))
        x, y = Packer().place(r * s, dom, rng)
        mass = (r / r.mean()) ** 2
        vx = rng.normal(size=r.size) / np.sqrt(mass) * r.mean()
        vy = rng.normal(size=r.size) / np.sqrt(mass) * r.mean()
        events = 0
        trace = []
        for chunk in range(30):
            before = s
            status, s, n_ev, _, _ = grow_disks(
                x, y, vx, vy, r, np.zeros_like(r), mass, np.ones(r.size, np.bool_), s,
                1.0 + 1e-7, rate, 0.0, 10.0, 0.0, 4.0, X_WALLS, 1_000_000, 2000, thermostat, hop,
                seed + chunk,
            )  # fmt: skip
            events += n_ev
            trace.append(f"{c * min(s, 1.0) ** 2:.4f}")
            if status == GROWTH_DONE or c * (s**2 - before**2) < 1e-4:
                break
        dt = time.process_time() - t0
        n_pair, n_out = violations(x, y, r * min(s, 1.0) * (1.0 - 1e-9), dom)
        assert n_pair == 0 and n_out == 0
        what = "reached" if s >= 1.0 else "jammed at"
        print(
            f"seed {seed}: {what} C = {c * min(s, 1.0) ** 2:.4f} after {events / 1e6:.1f}e6 "
            f"events, {dt:.1f} s (C per 1e6 events: {' '.join(trace)})"
        )


def warm_up() -> None:
    t0 = time.process_time()
    generate_field(length_m=2.0, width_m=2.0, concentration=0.3, method="pack")
    generate_field(length_m=2.0, width_m=2.0, concentration=0.3, method="random")
    generate_field(
        length_m=1.0, width_m=1.0, concentration=0.3, method=GeneticAlgorithm(m0=20, m1=10, m2=2)
    )
    IceRoute(width_m=2.0, concentration=0.3, chunk_length_m=2.0).floes_between(0.0, 3.0)
    IceRoute(width_m=2.0, concentration=0.85, chunk_length_m=2.0).floes_between(0.0, 3.0)
    for packer in (Packer(banded_above=0.5), Packer(staged_up_to=0.0, growth_above=0.5)):
        generate_field(length_m=2.0, width_m=2.0, concentration=0.6, method=packer)
    dt = time.process_time() - t0
    print(f"warm-up (numba compile or cache load, excluded below): {dt:.1f} s")


def methods_table(limit_s: float) -> None:
    n_mean = guo2018().mean_area_m2
    print(f"\n== methods (limit {limit_s:g} s each; Guo 2018 FSD; walls) ==")
    print(f"{'domain':>10} {'C':>5} {'method':>8} {'N':>6} {'achieved C':>11} {'time [s]':>9}")
    for length, width in DOMAINS:
        for c in CONCENTRATIONS:
            n_est = int(c * length * width / n_mean)
            results: dict[str, float] = {}
            placers: list[Placer] = [
                RandomDrop(max_seconds=limit_s),
                GeneticAlgorithm(max_seconds=limit_s),
                Packer(max_seconds=limit_s),
            ]
            for placer in placers:
                tag = f"{length:g}x{width:g} {c:5.2f} {placer.name:>8}"
                if isinstance(placer, Packer) and c > placer.max_concentration:
                    print(
                        f"{tag:>25}  above its limit {placer.max_concentration:g}; tried: "
                        + try_pack_beyond(length, width, c, min(limit_s, 20.0))
                    )
                    continue
                if c > placer.max_concentration:
                    print(
                        f"{tag:>25}  skipped: C above what it can reach "
                        f"({placer.max_concentration:g})"
                    )
                    continue
                if isinstance(placer, GeneticAlgorithm) and n_est > 2000:
                    mem = 6 * placer.m0 * n_est * 8 / 1e9
                    print(
                        f"{tag:>25}  skipped: M0={placer.m0} fields of {n_est} floes "
                        f"({mem:.1f} GB) would take far over {limit_s:g} s"
                    )
                    continue
                res = timed(placer, length, width, c)
                if isinstance(res, str):
                    print(f"{tag:>25}  {res}")
                    continue
                dt, achieved, n = res
                results[placer.name] = dt
                print(f"{tag:>25} {n:6d} {achieved:11.5f} {dt:9.3f}")
            if "pack" in results:
                for other in ("random", "genetic"):
                    if other in results:
                        print(
                            f"{'':>25}  pack speed-up over {other}: "
                            f"{results[other] / results['pack']:.1f}x"
                        )


def pack_scaling(sizes: tuple[int, ...]) -> None:
    print("\n== pack scaling (C = 0.7, width 10 m, Guo 2018 FSD) ==")
    print(f"{'N target':>9} {'length [m]':>10} {'N':>7} {'time [s]':>9} {'us/floe':>8}")
    a_mean = guo2018().mean_area_m2
    for n in sizes:
        length = n * a_mean / (0.7 * 10.0)
        res = timed(Packer(max_seconds=600.0), length, 10.0, 0.7)
        if isinstance(res, str):
            print(f"{n:9d} {length:10.1f}  {res}")
            continue
        dt, _, got = res
        print(f"{n:9d} {length:10.1f} {got:7d} {dt:9.3f} {1e6 * dt / got:8.1f}")


def route_timing(length_m: float) -> None:
    print(f"\n== IceRoute (width 4 m, C = 0.7, chunks of 10 m), {length_m:g} m ==")
    route = IceRoute(width_m=4.0, concentration=0.7, seed=1)
    t0 = time.process_time()
    n = 0
    for a in np.arange(0.0, length_m, 5.0):
        n += route.floes_between(float(a), float(a) + 5.0).n_floes
    dt = time.process_time() - t0
    t1 = time.process_time()
    route.floes_between(0.0, length_m)
    again = time.process_time() - t1
    print(
        f"{n} floes streamed in 5 m windows: {dt:.2f} s ({1e3 * dt / (length_m / 10):.0f} ms per "
        f"10 m chunk); the whole route again from the cache: {1e3 * again:.1f} ms"
    )


def route_at_limit(seeds: int, length_m: float = 100.0) -> None:
    """IceRoute near its limit, 4 m wide: FIRE with relocation (banded growth off) at C = 0.84
    against banded growth of the chunks at 0.84 and 0.85, CPU seconds per route."""
    print(f"\n== IceRoute at C = 0.84-0.85, width 4 m, {length_m:g} m, chunks of 10 m (CPU) ==")
    rows = ((0.84, 1.0, "FIRE"), (0.84, 0.5, "banded"), (0.85, 0.5, "banded"))
    for c, banded_above, name in rows:
        for seed in range(1, seeds + 1):
            t0 = time.process_time()
            try:
                route = IceRoute(width_m=4.0, concentration=c, seed=seed, banded_above=banded_above)
                f = route.floes_between(0.0, length_m)
            except FloeflowError as err:
                print(f"C = {c}, {name:>6}, seed {seed}: failed after "
                      f"{time.process_time() - t0:.1f} s ({err})")  # fmt: skip
                continue
            dt = time.process_time() - t0
            n_pair, _ = violations(f.x_m, f.y_m, f.radius_m, f.domain)
            c_got = f.ice_area_m2 / (length_m * 4.0)
            print(
                f"C = {c}, {name:>6}, seed {seed}: {dt:5.1f} s, {f.n_floes} floes, C over the "
                f"route {c_got:.4f}, {n_pair} overlapping pairs"
            )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="60 s limits, route of 500 m")
    parser.add_argument("--growth", action="store_true", help="only the LS growth runs")
    parser.add_argument("--pack", action="store_true", help="only pack at C = 0.84 and 0.85")
    parser.add_argument("--route", action="store_true", help="only IceRoute at C = 0.84-0.85")
    args = parser.parse_args()
    if args.growth:
        growth_ceiling(6, rate=1e-3)
        growth_ceiling(6, c=0.84, rate=6e-3, thermostat=False)  # compare pack_at_limit
        return
    limit = 60.0 if args.full else 15.0
    warm_up()
    if args.pack:
        pack_at_limit(3, 600.0, fire=False, ls_all=args.full)
        return
    if args.route:
        route_at_limit(3)
        return
    methods_table(limit)
    pack_at_limit(3, 600.0)
    pack_scaling((1_000, 10_000, 100_000))
    route_timing(500.0 if args.full else 200.0)
    route_at_limit(3)


if __name__ == "__main__":
    main()
