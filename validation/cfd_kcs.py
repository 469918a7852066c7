"""OpenFOAM (interFoam, LTS) against the embedded flow for the KCS at 1:52.667, Fr 0.12 and 0.18.

For each speed: prepare, mesh, run and import the OpenFOAM case; compare R_water with the
embedded open-water resistance (ITTC-57 x (1 + k) + Michell) and the wave elevation along a cut
B/2 + 0.1 m from the centreplane with the embedded `waves` field; then, at Fr 0.12, the default
case's R_ice with the OpenFOAM field against the embedded field on the same ice fields (same
seeds). Writes ``cfd_kcs.json`` and ``cfd_kcs.png`` into the output folder, and the wall time and
cell count of every OpenFOAM run. Hours on a workstation at the default 2 million cells; run it
on a cluster node with --np. The mesh is snapped to the hull, so on Debian 12's OpenFOAM build
(which reconstructs velocities wrongly on non-orthogonal cells; `floeflow cfd check`) it stops
at the potential-flow gate of `floeflow cfd run` (docs/cfd.md); it has not been run.

    python validation/cfd_kcs.py [--out runs/cfd_kcs] [--cells 2000000] [--np 16]
        [--iterations 4000] [--duration 40]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from floeflow.case import load_case
from floeflow.cfd import import_to_netcdf, prepare_case, run_case
from floeflow.flow import build_flow
from floeflow.hull import Hull
from floeflow.resistance import open_water_resistance

FROUDES = (0.12, 0.18)


def run_speed(froude: float, out: Path, args: argparse.Namespace) -> dict[str, object]:
    case = load_case(None, [f"ship.froude={froude}"])
    folder = out / f"foam_fr{froude:g}"
    info = prepare_case(case, folder, cells=args.cells, iterations=args.iterations)
    t0 = time.perf_counter()
    result = run_case(folder, processes=args.np)
    wall = time.perf_counter() - t0
    flow = import_to_netcdf(folder, out / f"flow_fr{froude:g}.nc")
    cells = int((folder / "log.checkMesh").read_text().split("cells:")[1].split()[0])
    hull = Hull.kcs()
    embedded = open_water_resistance(hull, [info.speed_m_s])
    waves = build_flow(hull, froude=froude, mode="waves")
    x = np.linspace(info.x_stern_m - 0.5 * info.lpp_m, info.x_bow_m + 0.2 * info.lpp_m, 400)
    y = np.full_like(x, 0.5 * info.beam_m + 0.1)
    attrs = flow.attrs or {}
    return {
        "froude": froude,
        "speed_m_s": info.speed_m_s,
        "cells": cells,
        "wall_s": wall,
        "processes": args.np,
        "converged": result.convergence.converged,
        "R_water_openfoam_N": attrs.get("R_water_N"),
        "R_pressure_openfoam_N": attrs.get("R_pressure_N"),
        "R_viscous_openfoam_N": attrs.get("R_viscous_N"),
        "R_water_embedded_N": float(embedded.r_water_n[0]),
        "cut_x_m": x.tolist(),
        "eta_openfoam_m": flow.sample(x, y).eta.tolist(),
        "eta_embedded_m": waves.sample(x, y).eta.tolist(),
        "case_dir": str(folder),
    }


def ice_comparison(out: Path, foam_dir: str, duration: float) -> dict[str, float]:
    from floeflow.run.driver import run_case as run_ice

    values = {}
    for label, extra in (
        ("embedded", []),
        ("openfoam", ["flow.model=openfoam", f"flow.openfoam_case={foam_dir}"]),
    ):
        case = load_case(None, ["ship.froude=0.12", f"run.duration={duration}", *extra])
        summary = run_ice(case, out / f"ice_{label}")
        values[f"R_ice_{label}_N"] = float(summary["R_ice_N"])
    return values


def plot(rows: list[dict[str, object]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(rows), 1, figsize=(10, 3.2 * len(rows)), squeeze=False)
    for ax, r in zip(axes[:, 0], rows, strict=True):
        ax.plot(r["cut_x_m"], r["eta_openfoam_m"], label="OpenFOAM interFoam")
        ax.plot(r["cut_x_m"], r["eta_embedded_m"], label="embedded (linear)")
        ax.set_title(f"KCS 1:52.667, Fr {r['froude']}: eta at y = B/2 + 0.1 m")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("eta [m]")
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=Path("runs/cfd_kcs"))
    p.add_argument("--cells", type=int, default=2_000_000)
    p.add_argument("--iterations", type=int, default=4000)
    p.add_argument("--np", type=int, default=1)
    p.add_argument("--duration", type=float, default=40.0)
    args = p.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    rows = [run_speed(fr, args.out, args) for fr in FROUDES]
    ice = ice_comparison(args.out, str(rows[0]["case_dir"]), args.duration)
    (args.out / "cfd_kcs.json").write_text(json.dumps({"speeds": rows, "ice": ice}, indent=2))
    plot(rows, args.out / "cfd_kcs.png")
    for r in rows:
        print(
            f"Fr {r['froude']}: {r['cells']} cells, {r['wall_s']:.0f} s on {r['processes']} "
            f"processes, R_water OpenFOAM {r['R_water_openfoam_N']:.4g} N, embedded "
            f"{r['R_water_embedded_N']:.4g} N"
        )
    print(
        f"R_ice: embedded {ice['R_ice_embedded_N']:.4g} N, OpenFOAM {ice['R_ice_openfoam_N']:.4g} N"
    )


if __name__ == "__main__":
    main()
