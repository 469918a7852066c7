"""KCS at the towing-tank scale (1:31.5994, Lpp 7.2786 m, nu 1.27e-6 m^2/s): total resistance
C_T = (1 + k) C_F(ITTC-1957) + C_W with C_W from the Dawson panel method and from Michell's
integral over Fr 0.108-0.26, and the computed wave profile on the hull at Fr 0.26.

The measured curve is the Tokyo 2015 workshop's case 2.1 (the file
``validation/data/kcs_tokyo2015_case21.csv``, its source in its header: model free to sink and
trim, with rudder, C_T on S0 = 0.1803 Lpp^2); it is drawn as C_T S0 / S, on the hull's own bare
wetted surface S like the computed curves (``--measured FILE`` for another CSV with columns
``froude,ct``, ``--measured-s-over-lpp2`` its S0 / Lpp^2). 1 + k = 1.10 (the workshop's value,
`floeflow.resistance.KCS_FORM_FACTOR`). ``--boundary-layer`` solves the viscous displacement
body (`floeflow.flow.rankine.viscous`). Above 3,000 unknowns the solve is GMRES
(`floeflow.flow.rankine.solve`).

Writes ``rankine_kcs.json``, ``rankine_kcs_resistance.png`` and ``rankine_kcs_profile.png``.

    python validation/rankine_kcs.py [--out docs/validation] [--measured FILE]
        [--ppw 18] [--rows 10] [--max-panels 6000] [--boundary-layer]
        [--condition streamline|grid-line] [--froude 0.195,0.26] [--square-rows 0.3]
        [--upstream-points 3|4]

``--square-rows LPP`` keeps the free-surface rows square out to LPP from the centreline
(`Resolution.square_rows_lpp`: the diverging waves reach a cut there over rows that resolve
them); ``--froude`` runs a subset of the speeds.

Each row also carries the longitudinal wave cut at y = 0.15 and 0.3 Lpp
(`DawsonSolution.wave_cut_resistance_n`).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from floeflow.constants import GRAVITY_M_S2, Water
from floeflow.errors import FloeflowError
from floeflow.flow.rankine import BoundaryLayer, Resolution, solve_dawson
from floeflow.hull import Hull
from floeflow.resistance import KCS_FORM_FACTOR, michell_wave_resistance
from floeflow.resistance.ittc import ittc57_cf

FROUDE = (0.108, 0.152, 0.195, 0.227, 0.26)
WATER = Water(kinematic_viscosity_m2_s=1.27e-6)
MEASURED = Path(__file__).parent / "data" / "kcs_tokyo2015_case21.csv"


def read_measured(path: Path) -> np.ndarray:
    """(n, 2) Fr and C_T from a CSV with a header line (``froude,ct,...``) after # comments."""
    lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    cols = lines[0].split(",")
    data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    return data[:, [cols.index("froude"), cols.index("ct")]]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("docs/validation"))
    ap.add_argument("--measured", type=Path, default=MEASURED)
    ap.add_argument("--measured-s-over-lpp2", type=float, default=0.1803)
    ap.add_argument("--boundary-layer", action="store_true", help="viscous displacement body")
    ap.add_argument("--max-panels", type=int, default=6000, help="free-surface panel budget")
    ap.add_argument("--ppw", type=float, default=18.0, help="panels per transverse wavelength")
    ap.add_argument("--rows", type=int, default=10, help="hull panel rows")
    ap.add_argument(
        "--condition",
        default="streamline",
        choices=("streamline", "grid-line"),
        help="free-surface condition (solve_dawson's free_surface_condition)",
    )
    ap.add_argument(
        "--froude",
        type=lambda t: tuple(float(v) for v in t.split(",")),
        default=FROUDE,
        help="comma-separated Froude numbers (default the five of case 2.1)",
    )
    ap.add_argument(
        "--square-rows", type=float, default=0.0, help="square rows out to this y [Lpp]"
    )
    ap.add_argument(
        "--upstream-points",
        type=int,
        default=3,
        choices=(3, 4),
        help="points of the upstream operator (Resolution.upstream_points)",
    )
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    hull = Hull.kcs(scale=31.5994)
    lpp = hull.lpp_m
    s = hull.particulars().wetted_surface_m2
    rho = WATER.density_kg_m3
    res = Resolution(
        max_free_surface_panels=args.max_panels,
        panels_per_wavelength=args.ppw,
        hull_panels_z=args.rows,
        square_rows_lpp=args.square_rows,
        upstream_points=args.upstream_points,
    )
    bl = BoundaryLayer(kinematic_viscosity_m2_s=WATER.kinematic_viscosity_m2_s)
    bl = bl if args.boundary_layer else None
    rows = []
    profile: list[list[float]] = []
    for fr in args.froude:
        u = fr * math.sqrt(GRAVITY_M_S2 * lpp)
        q = 0.5 * rho * u * u * s
        cf = float(ittc57_cf(np.array([u * lpp / WATER.kinematic_viscosity_m2_s]))[0])
        row: dict[str, float | str] = {
            "froude": fr,
            "cf": cf,
            "cw_michell": michell_wave_resistance(hull, u, water=WATER) / q,
        }
        try:
            sol = solve_dawson(
                hull, u, resolution=res, boundary_layer=bl, free_surface_condition=args.condition
            )
        except FloeflowError as err:
            row["panel"] = f"refused: {err}"
        else:
            row.update(
                panel="solved",
                n_hull=sol.n_hull,
                n_free_surface=sol.n_free_surface,
                panels_per_wavelength=sol.free_surface.panels_per_wavelength,
                cw_pressure=sol.pressure_resistance_n(rho) / q,
                cw_waterline=sol.waterline_resistance_n(rho) / q,
                cw_panel=sol.wave_resistance_n(rho) / q,
                cw_cut_015=sol.wave_cut_resistance_n(0.15 * lpp, rho) / q,
                cw_cut_030=sol.wave_cut_resistance_n(0.3 * lpp, rho) / q,
                time_s=sol.timings_s["total"],
            )
            if fr == args.froude[-1]:
                x, zeta = sol.wave_profile()
                profile = [list(x / lpp), list(2.0 * GRAVITY_M_S2 * zeta / u**2)]
        rows.append(row)
        print(json.dumps(row), flush=True)
    measured = None
    if args.measured is not None:
        measured = read_measured(args.measured)
        measured[:, 1] *= args.measured_s_over_lpp2 * lpp**2 / s  # C_T on the bare hull's S
        for fr_m, ct_m in measured:
            print(f"measured Fr {fr_m:.3f}: 10^3 C_T = {1e3 * ct_m:.3f} on S = {s:.4f} m^2")
    (args.out / "rankine_kcs.json").write_text(
        json.dumps(
            {
                "rows": rows,
                "profile_fr026": profile,
                "form_factor": KCS_FORM_FACTOR,
                "resolution": {
                    "ppw": args.ppw,
                    "rows": args.rows,
                    "budget": args.max_panels,
                    "square_rows_lpp": args.square_rows,
                    "upstream_points": args.upstream_points,
                },
                "condition": args.condition,
                "boundary_layer": args.boundary_layer,
                "measured_ct_on_s": None if measured is None else measured.tolist(),
            }
        )
    )
    plot(rows, profile, measured, args.out, args.froude[-1])


def plot(rows, profile, measured, out: Path, profile_froude: float = 0.26) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    k = KCS_FORM_FACTOR
    fr = np.array([r["froude"] for r in rows])
    cf = np.array([r["cf"] for r in rows])
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(fr, 1e3 * k * cf, "k:", label="(1+k) C_F, ITTC-1957")
    ax.plot(fr, 1e3 * (k * cf + [r["cw_michell"] for r in rows]), "s--", label="+ Michell C_W")
    solved = [r for r in rows if r.get("panel") == "solved"]
    if solved:
        ax.plot(
            [r["froude"] for r in solved],
            [1e3 * (k * r["cf"] + r["cw_panel"]) for r in solved],
            "o-",
            label="+ panel C_W (Dawson)",
        )
    if measured is not None:
        ax.plot(
            measured[:, 0],
            1e3 * measured[:, 1],
            "k^",
            label="measured, Tokyo 2015 case 2.1 (free, with rudder)",
        )
    ax.set_xlabel("Fr")
    ax.set_ylabel("10^3 C_T")
    ax.set_title("KCS 1:31.6 (Lpp 7.28 m, nu 1.27e-6 m^2/s), 1+k = 1.10")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "rankine_kcs_resistance.png", dpi=120)
    plt.close(fig)
    if profile:
        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.plot(profile[0], profile[1], "b-", label=f"panels, Fr {profile_froude:g}")
        ax.set_xlabel("x / Lpp (bow at +0.5)")
        ax.set_ylabel("2 g zeta / U^2")
        ax.set_title("KCS: computed wave profile on the hull (no measurement available here)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out / "rankine_kcs_profile.png", dpi=120)
        plt.close(fig)


if __name__ == "__main__":
    main()
