"""Wall time of the default case (`floeflow run`: KCS, Fr 0.12, C 0.6, waves) with disk floes
and with square floes (``ice.shape``), in the planar or the 6-DOF model (``dem.model``; squares
are prisms there), from one invocation.

Prints per model and shape the run's wall time (flow, DEM, outputs) and its CPU time (all
threads: the work, less sensitive than wall time to other jobs on a shared machine), the DEM
wall time, the mean number of floes in the window and the DEM cost per floe-step (DEM wall time
/ sum over DEM steps of the floes in the window), then the squares-to-disks ratios of the whole
run and of the cost per floe-step (the issue's limit: squares at most 3 times the disks). The
compiled kernels are warmed by a 2 s run of each first; with ``--repeat N`` the two shapes are
run alternately N times and the fastest of each kept (on a shared machine the load changes
between runs).

    python benchmarks/run_shapes.py [--duration 40] [--repeat 1] [--shape square]
        [--model planar | 6dof | both]
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

import xarray as xr

from floeflow.case import load_case
from floeflow.run.driver import run_case


def one(model: str, shape: str, duration_s: float, out: Path) -> dict[str, Any]:
    """Run the default case in ``model`` with ``shape`` floes into ``out``; its timings."""
    t0, c0 = time.perf_counter(), time.process_time()
    args = [f"run.duration={duration_s}", f"ice.shape={shape}", f"dem.model={model}"]
    summary = run_case(load_case(None, args), out)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    with xr.open_dataset(out / "timeseries.nc") as ts:
        floes = float(ts.n_floes.mean())
    sim = summary["simulated_time_s"]
    dem = summary["wall_time_s"]
    steps = floes * sim / summary["dem_dt_s"]
    return {
        "wall_s": wall,
        "cpu_s": cpu,
        "cpu_ns_per_floe_step": 1e9 * cpu / steps,
        "dem_s": dem,
        "floes": floes,
        "ns_per_floe_step": 1e9 * dem / steps,
        "r_ice_n": summary["R_ice_N"],
        "ci95_n": summary["R_ice_ci95_N"],
        "dropped": summary["n_floes_dropped"],
        "streamed": summary["n_floes_total"],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--duration", type=float, default=40.0, help="simulated time [s]")
    parser.add_argument("--repeat", type=int, default=1, help="alternated runs of each shape")
    parser.add_argument("--shape", default="square", help="the polygon shape against disks")
    parser.add_argument(
        "--model", default="planar", choices=("planar", "6dof", "both"), help="DEM model"
    )
    args = parser.parse_args()
    shapes = ("disk", args.shape)
    models = ("planar", "6dof") if args.model == "both" else (args.model,)
    root = Path(tempfile.mkdtemp(prefix="floeflow-bench-shapes-"))
    try:
        for model in models:
            compare(model, shapes, args.duration, args.repeat, root / model)
    finally:
        shutil.rmtree(root, ignore_errors=True)


def compare(
    model: str, shapes: tuple[str, str], duration_s: float, repeat: int, root: Path
) -> None:
    """Run and print the two shapes in ``model`` (module docstring)."""
    for shape in shapes:  # warm the numba cache: compile time is not counted
        run_case(
            load_case(
                None,
                ["run.duration=2", "run.transient=1", f"ice.shape={shape}", f"dem.model={model}"],
            ),
            root / f"warm-{shape}",
        )
    best: dict[str, dict[str, Any]] = {}
    for k in range(max(1, repeat)):
        for shape in shapes:
            r = one(model, shape, duration_s, root / f"{shape}-{k}")
            if shape not in best or r["wall_s"] < best[shape]["wall_s"]:
                best[shape] = r
    for shape in shapes:
        r = best[shape]
        print(
            f"{model} {shape}: R_ice = {r['r_ice_n']:.4g} +- {r['ci95_n']:.2g} N; "
            f"{r['streamed']} floes streamed, {r['dropped']} without room at the inlet"
        )
        print(
            f"{model} {shape}: whole run {r['wall_s']:.1f} s wall, {r['cpu_s']:.1f} s CPU, DEM "
            f"{r['dem_s']:.1f} s; {r['floes']:.0f} floes on average, "
            f"{r['ns_per_floe_step']:.0f} ns per floe-step "
            f"({r['cpu_ns_per_floe_step']:.0f} ns CPU, whole run)"
        )
    d, s = best["disk"], best[shapes[1]]
    print(
        f"{model} {shapes[1]} / disk ({duration_s:g} s simulated): whole run "
        f"{s['wall_s'] / d['wall_s']:.2f} x wall, {s['cpu_s'] / d['cpu_s']:.2f} x CPU, DEM "
        f"{s['dem_s'] / d['dem_s']:.2f} x, per floe-step "
        f"{s['ns_per_floe_step'] / d['ns_per_floe_step']:.2f} x (limit: 3 x)"
    )


if __name__ == "__main__":
    main()
