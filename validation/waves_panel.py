"""Waves against the rigid lid with the panel near field and with the thin-ship near field.

Reads the results of the sweeps (docs/sweeps.md), 3 ice fields (seeds 1-3) per point, planar
floes, C 0.6, h 0.02 m, Fr 0.06 / 0.12 / 0.18:

    floeflow sweep studies/waves_panel.toml --out runs/waves_panel     # panel near field
    floeflow sweep studies/waves.toml --out runs/waves                 # thin ship and rigid lid
    python validation/waves_panel.py --panel runs/waves_panel --waves runs/waves

``--thin-ship DIR`` takes the thin-ship points from another study with the same cases and a
``shape`` dimension (studies/shapes.toml's disks) where the waves study lacks them. Prints a
markdown table (for docs/flow.md and docs/validation/README.md) and writes ``--out``
(docs/validation by default) ``waves_panel.json`` and ``waves_panel.png``:

- R_ice [N] per near field and for the rigid lid: the seed mean with the 95 % Student-t
  interval of the seeds' spread (`floeflow.analysis.block_means.combine_seeds`);
- the reduction by the waves, 1 - R_waves / R_rigid-lid, with the interval of the two means
  in quadrature (as `floeflow.analysis.fits.wave_reductions`);
- panel minus thin ship on the same ice fields: the mean of the per-seed differences with its
  t interval (paired, so the ice fields' spread cancels);
- the near field each panel run used (its ``near_field`` summary: the fallback's resolution).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from floeflow.analysis.block_means import combine_seeds
from floeflow.sweep.results import open_results

FROUDE = (0.06, 0.12, 0.18)
SEEDS = (1, 2, 3)


def _seed_values(ds: xr.Dataset | None, froude: float, **sel: str) -> np.ndarray:
    """R_ice [N] of seeds 1-3 at ``froude`` (NaN where the point is missing or not ok)."""
    out = np.full(len(SEEDS), math.nan)
    if ds is None:
        return out
    for dim, value in sel.items():
        if dim not in ds.dims or value not in ds[dim].values:
            return out
    sub = ds.sel(**sel) if sel else ds
    if froude not in sub["froude"].values:
        return out
    sub = sub.sel(froude=froude)
    for k, seed in enumerate(SEEDS):
        if seed in sub["seed"].values:
            p = sub.sel(seed=seed)
            if str(p["status"].values) == "ok":
                out[k] = float(p["R_ice_N"].values)
    return out


def _mean_ci(values: np.ndarray) -> tuple[float, float]:
    v = values[np.isfinite(values)]
    if v.size == 0:
        return math.nan, math.nan
    est = combine_seeds(v)
    return est.mean, est.ci95


def _reduction(waves: tuple[float, float], lid: tuple[float, float]) -> tuple[float, float]:
    (rw, cw), (rr, cr) = waves, lid
    if not (math.isfinite(rw) and math.isfinite(rr)) or rr == 0.0:
        return math.nan, math.nan
    ratio = rw / rr
    return 1.0 - ratio, abs(ratio) * math.hypot(cw / rw, cr / rr)


def _near_fields(ds: xr.Dataset | None, froude: float) -> list[str]:
    if ds is None or "near_field" not in ds or froude not in ds["froude"].values:
        return []
    vals = np.atleast_1d(ds["near_field"].sel(froude=froude).values)
    return sorted({str(v) for v in vals if isinstance(v, str) and v})


def analyse(panel: xr.Dataset | None, waves: xr.Dataset | None, thin: xr.Dataset | None) -> dict:
    """Per Fr: seed values, means and intervals, reductions and the paired difference."""
    rows: dict[str, Any] = {}
    for fr in FROUDE:
        p = _seed_values(panel, fr)
        t = _seed_values(waves, fr, model="waves")
        if not np.any(np.isfinite(t)):
            t = _seed_values(thin, fr, shape="disk")
        lid = _seed_values(waves, fr, model="rigid-lid")
        mp, mt, ml = _mean_ci(p), _mean_ci(t), _mean_ci(lid)
        both = np.isfinite(p) & np.isfinite(t)
        rows[f"{fr:g}"] = {
            "panel_seeds": p.tolist(),
            "thin_ship_seeds": t.tolist(),
            "rigid_lid_seeds": lid.tolist(),
            "panel": mp,
            "thin_ship": mt,
            "rigid_lid": ml,
            "reduction_panel": _reduction(mp, ml),
            "reduction_thin_ship": _reduction(mt, ml),
            "panel_minus_thin_ship_paired": _mean_ci(p[both] - t[both]),
            "panel_near_field": _near_fields(panel, fr),
        }
    return rows


def _fmt(pair: tuple[float, float], digits: int = 3, pct: bool = False) -> str:
    m, c = pair
    if not math.isfinite(m):
        return "not run"
    if pct:
        return f"{100 * m:+.0f} % ± {100 * c:.0f} %" if math.isfinite(c) else f"{100 * m:+.0f} %"
    return f"{m:.{digits}g} ± {c:.2g}" if math.isfinite(c) else f"{m:.{digits}g}"


def table(rows: dict[str, Any]) -> str:
    """The markdown table of `analyse`'s rows."""
    lines = [
        "| Fr | R_ice panel [N] | R_ice thin ship [N] | R_ice rigid lid [N] | reduction, panel "
        "| reduction, thin ship | panel - thin ship, paired [N] |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for fr, r in rows.items():
        lines.append(
            f"| {fr} | {_fmt(r['panel'])} | {_fmt(r['thin_ship'])} | {_fmt(r['rigid_lid'])} | "
            f"{_fmt(r['reduction_panel'], pct=True)} | {_fmt(r['reduction_thin_ship'], pct=True)}"
            f" | {_fmt(r['panel_minus_thin_ship_paired'])} |"
        )
    return "\n".join(lines)


def figure(rows: dict[str, Any], path: Path) -> None:
    """R_ice against Fr for the two near fields and the rigid lid, seed mean ± 95 %."""
    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    fr = np.array([float(k) for k in rows])
    for key, label, marker, shift in (
        ("panel", "waves, panel near field", "o", -0.002),
        ("thin_ship", "waves, thin-ship near field", "s", 0.0),
        ("rigid_lid", "rigid lid", "^", 0.002),
    ):
        m = np.array([rows[k][key][0] for k in rows])
        c = np.array([rows[k][key][1] for k in rows])
        ok = np.isfinite(m)
        if np.any(ok):
            ax.errorbar(
                fr[ok] + shift,
                m[ok],
                yerr=np.nan_to_num(c[ok]),
                fmt=marker + "-",
                capsize=3,
                label=label,
            )
    ax.set_xlabel("Fr")
    ax.set_ylabel("R_ice [N] (3 ice fields, mean ± 95 %)")
    ax.set_title("KCS 1:52.667, C 0.6, h 0.02 m, planar floes")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _open(path: Path | None) -> xr.Dataset | None:
    return None if path is None else open_results(path)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--panel", type=Path, help="results of studies/waves_panel.toml")
    ap.add_argument("--waves", type=Path, help="results of studies/waves.toml")
    ap.add_argument("--thin-ship", type=Path, help="thin-ship disks from studies/shapes.toml")
    ap.add_argument("--out", type=Path, default=Path("docs/validation"))
    args = ap.parse_args()
    rows = analyse(_open(args.panel), _open(args.waves), _open(args.thin_ship))
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "waves_panel.json").write_text(json.dumps(rows, indent=1))
    figure(rows, args.out / "waves_panel.png")
    print(table(rows))
    for fr, r in rows.items():
        if r["panel_near_field"]:
            print(f"Fr {fr}: panel runs used {'; '.join(r['panel_near_field'])}")


if __name__ == "__main__":
    main()
