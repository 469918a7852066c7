"""What a run writes into its folder: the time series, the figures and the summary of one seed,
and the summary that combines several seeds (docs/design.md §9-10).

A seed's folder holds ``timeseries.nc`` (per output interval, with the resolved case in its
attributes), ``impulse.png``, ``running_r_ice.png``, ``snapshot.png`` (optionally
``animation.gif``) and ``summary.json``, written last, so a folder with a summary is complete.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from floeflow.analysis import MeanEstimate, combine_seeds
from floeflow.analysis.resistance import resistance_estimate, with_running_resistance
from floeflow.case import case_sha256, case_to_toml
from floeflow.files import write_atomic, write_json_atomic
from floeflow.run.recorder import Recorder, aggregate
from floeflow.run.setup import RunSetup

if TYPE_CHECKING:
    from floeflow.flow import FlowField

SNAPSHOT_POINTS_X = 400
"""Points along the window at which the snapshot figure samples the wave elevation."""

SERIES_UNITS = {
    "hull_force_x_n": ("N", "mean contact force on the hull in x"),
    "hull_force_y_n": ("N", "mean contact force on the hull in y"),
    "hull_moment_n_m": ("N m", "hull yaw moment about midship"),
    "hull_impulse_x_n_s": ("N s", "ship-ice contact impulse in x per output interval"),
    "hull_impulse_y_n_s": ("N s", "ship-ice contact impulse in y per output interval"),
    "floe_contacts": ("1", "floe-floe contacts per step"),
    "hull_contacts": ("1", "floe-hull contacts per step"),
    "n_floes": ("1", "floes in the window"),
    "floes_entered": ("1", "floes entering per output interval"),
    "floes_left": ("1", "floes leaving per output interval"),
    "floes_dropped": ("1", "floes that could not enter at the inlet, per output interval"),
    "hull_force_z_n": ("N", "mean contact force on the hull in z (up; 0 for planar floes)"),
    "hull_impulse_z_n_s": ("N s", "ship-ice contact impulse in z per output interval"),
    "hull_region_impulse_x_n_s": (
        "N s",
        "ship-ice contact impulse in x on each hull region per output interval (planar: bow "
        "and sides unknown, NaN)",
    ),
    "n_floes_under_hull": ("1", "floes whose centre lies under the hull's waterplane"),
    "n_floes_submerged": ("1", "floes whose top face is below the calm waterline"),
    "n_floes_rafted": ("1", "floes lifted more than h / 2 above their floating height"),
}
"""Units and long names of the time-series variables."""


def write_seed_outputs(
    setup: RunSetup,
    flow: FlowField,
    rec: Recorder,
    out_dir: Path,
    *,
    r_water_n: float,
    wall_s: float,
    seed: int,
    animate: bool,
) -> dict[str, Any]:
    """Write one seed's results into ``out_dir`` and return its summary."""
    from floeflow import __version__
    from floeflow.run import figures

    case = setup.case
    series = aggregate(rec.raw(), case.run.output_interval, case.hydro.forcing_interval)
    series = with_running_resistance(series, setup.transient_s)
    est = resistance_estimate(series, setup.transient_s)
    summary = seed_summary(setup, est, r_water_n, series, wall_s, seed, rec, __version__)
    # what the flow used near the hull (a panel fallback names its resolution here)
    summary["near_field"] = str((getattr(flow, "attrs", None) or {}).get("near_field", "none"))
    series.attrs.update(
        {
            "case_toml": case_to_toml(case),
            "floeflow_version": __version__,
            "seed": seed,
            "ice_shape": case.ice.shape,
            "R_ice_N": summary["R_ice_N"],
            "R_ice_ci95_N": summary["R_ice_ci95_N"],
            "averaging_start_s": setup.transient_s,
        }
    )
    _annotate(series)
    write_atomic(out_dir / "timeseries.nc", lambda p: series.to_netcdf(p, engine="netcdf4"))
    t = series.time.values
    figures.plot_impulse(
        t,
        -series.hull_impulse_x_n_s.values,
        out_dir / "impulse.png",
        title=_title(setup, "Ship-ice impulse against the advance"),
    )
    figures.plot_running_resistance(
        t,
        series.running_r_ice_n.values,
        out_dir / "running_r_ice.png",
        r_ice_n=est.mean,
        ci95_n=est.ci95,
        window_start_s=setup.transient_s,
        title=_title(setup, "Running R_ice"),
    )
    _snapshot(setup, flow, rec, out_dir / "snapshot.png")
    if animate:
        _animation(setup, rec, out_dir / "animation.gif")
    write_json_atomic(out_dir / "summary.json", summary)
    return summary


def _title(setup: RunSetup, what: str) -> str:
    c = setup.case
    return (
        f"{what}: Fr {setup.froude:.3g}, C {c.ice.concentration:.2g}, h {c.ice.thickness:g} m, "
        f"{c.flow.model}"
    )


def _annotate(series: xr.Dataset) -> None:
    for name, (unit, long) in SERIES_UNITS.items():
        if name in series:
            series[name].attrs.update({"units": unit, "long_name": long})
    series.time.attrs.update({"units": "s", "long_name": "simulated time (end of interval)"})


def seed_summary(
    setup: RunSetup,
    est: MeanEstimate,
    r_water_n: float,
    series: xr.Dataset,
    wall_s: float,
    seed: int,
    rec: Recorder,
    version: str,
) -> dict[str, Any]:
    """The ``summary.json`` of one seed: R_ice with its 95 % interval, R_water, R_total [N],
    the case's speed and ice, the floe counts and the run's times."""
    case = setup.case
    r_ice = est.mean
    total = r_ice + r_water_n
    entered = float(series.floes_entered.values.sum())
    return {
        "R_ice_N": r_ice,
        "R_ice_ci95_N": est.ci95,
        "R_water_N": r_water_n,
        "R_total_N": total,
        "R_ice_over_R_water": r_ice / r_water_n,
        "effective_power_W": total * setup.speed_m_s,
        "froude": setup.froude,
        "speed_m_s": setup.speed_m_s,
        "concentration": case.ice.concentration,
        "thickness_m": case.ice.thickness,
        "diameter_scale": case.ice.diameter_scale,
        "flow_model": case.flow.model,
        "shape": case.ice.shape,
        "seed": seed,
        "simulated_time_s": round(rec.simulated_s, 9),
        "averaging_start_s": setup.transient_s,
        "wall_time_s": wall_s,
        "n_floes_total": int(entered),
        "n_floes_max_in_window": int(series.n_floes.values.max(initial=0)),
        # floes of the route that found no room at the inlet (disturbed ice reaching it)
        "n_floes_dropped": int(series.floes_dropped.values.sum()),
        "dem_dt_s": setup.dt_s,
        **hull_census(series, setup.transient_s),
        "converged": bool(
            est.ci95 == 0.0
            or (math.isfinite(est.relative_ci95) and est.relative_ci95 <= case.run.ci_target)
        ),
        "floeflow_version": version,
        "case_sha256": case_sha256(case),
    }


def hull_census(series: xr.Dataset, averaging_start_s: float) -> dict[str, Any]:
    """The run's floes at the hull, flat numbers (the same keys for both DEM models where they
    have a meaning: a planar run has no ``n_floes_met_hull``, ``mean_hull_contact_time_s`` and
    bow / sides split, as it does not locate its hull contacts, and zero under the hull, rafted,
    on the bottom and in z). ``dem_model``; ``n_floes_met_hull``; ``n_floes_under_hull`` (floes
    that met the hull and whose centre was later under its waterplane); ``share_under_hull`` (of
    those that met it); ``mean_hull_contact_time_s`` (per floe that met it) [s];
    ``n_floes_rafted`` (floes lifted more than h / 2 above their floating height at the end of
    some forcing interval); the ship-ice impulse in x on each hull region over the whole run,
    ``hull_impulse_x_bow_N_s``, ``hull_impulse_x_sides_N_s``, ``hull_impulse_x_bottom_N_s``
    [N s] (negative: against the advance, as ``hull_impulse_x_n_s``); and the vertical hull
    force ``hull_force_z_N`` (up) [N], its mean after ``averaging_start_s`` [s] as R_ice's."""
    from floeflow.analysis.resistance import mean_after

    a = series.attrs
    split = series.hull_region_impulse_x_n_s.values.sum(axis=0)
    out: dict[str, Any] = {
        "dem_model": str(a.get("dem_model", "planar")),
        "n_floes_met_hull": float(a.get("n_floes_met_hull", math.nan)),
        "n_floes_under_hull": int(a.get("n_floes_under_hull", 0)),
        "share_under_hull": float(a.get("share_under_hull", 0.0)),
        "mean_hull_contact_time_s": float(a.get("mean_hull_contact_time_s", math.nan)),
        "n_floes_rafted": int(a.get("n_floes_rafted_total", 0)),
        **{
            f"hull_impulse_x_{r}_N_s": float(v)
            for r, v in zip(series.hull_region.values, split, strict=True)
        },
        "hull_force_z_N": -mean_after(
            series.time.values, series.hull_force_z_n.values, averaging_start_s
        ),
    }
    if math.isfinite(out["n_floes_met_hull"]):
        out["n_floes_met_hull"] = int(out["n_floes_met_hull"])
    return {k: v for k, v in out.items() if not (isinstance(v, float) and math.isnan(v))}


def _snapshot(setup: RunSetup, flow: FlowField, rec: Recorder, path: Path) -> None:
    from floeflow.run.figures import plot_snapshot

    wl = setup.hull.waterline()
    hull_xy = np.asarray(wl.exterior.coords)
    frame = rec.frames[-1] if rec.frames else (0.0, np.zeros((0, 2)), np.zeros(0))
    t, pos, rad = frame[:3]
    xs = np.linspace(setup.window_x_min_m, setup.window_x_max_m, SNAPSHOT_POINTS_X)
    dx = float(xs[1] - xs[0])
    ny = max(2, math.ceil(2.0 * setup.half_width_m / dx) + 1)
    ys = np.linspace(-setup.half_width_m, setup.half_width_m, ny)
    xx, yy = np.meshgrid(xs, ys, indexing="ij")
    eta = flow.sample(xx, yy).eta.reshape(xx.shape)  # (nx, ny)
    kw: dict[str, Any] = {}
    if np.any(eta != 0.0):  # a flow with a free surface
        kw = {"eta_x_m": xs, "eta_y_m": ys, "eta_m": eta}
    if len(frame) > 3:  # polygon floes: their outlines
        kw["floe_outline_m"] = frame[3]
    if pos.ndim == 2 and pos.shape[1] == 3:  # 6-DOF floes: depth shading and a side view
        kw["floe_top_z_m"] = pos[:, 2] + 0.5 * setup.case.ice.thickness  # level floes
        kw["hull_profile_xz_m"] = _centre_plane_profile(setup.hull)
    plot_snapshot(
        path,
        floe_xy_m=pos[:, :2],
        floe_radius_m=rad,
        hull_xy_m=hull_xy,
        time_s=t,
        title=_title(setup, f"Floes at t = {t:.1f} s"),
        **kw,
    )


def _centre_plane_profile(hull: Any) -> list[np.ndarray]:
    """The hull's section by the centre plane y = 0 as (x, z) polylines [m] (none if the mesh
    has no such section)."""
    section = hull.mesh.section(plane_origin=[0.0, 0.0, 0.0], plane_normal=[0.0, 1.0, 0.0])
    if section is None:
        return []
    return [np.asarray(line)[:, [0, 2]] for line in section.discrete]


def _animation(setup: RunSetup, rec: Recorder, path: Path) -> None:
    from floeflow.run.animation import write_gif

    wl = setup.hull.waterline()
    write_atomic(
        path,
        lambda p: write_gif(
            p,
            rec.frames,
            hull_xy_m=np.asarray(wl.exterior.coords),
            x_range_m=(setup.window_x_min_m, setup.window_x_max_m),
            y_range_m=(-setup.half_width_m, setup.half_width_m),
        ),
    )


def _combined_census(summaries: list[dict[str, Any]]) -> dict[str, Any]:
    """The hull census (`hull_census`) of several seeds: counts and impulses summed, the share
    under the hull and the mean contact time over all the floes that met the hull, the vertical
    force averaged over the seeds; a key is kept only if every seed has it."""
    keys = [k for k in summaries[0] if k.startswith("hull_impulse_x_") and k.endswith("_N_s")]
    out: dict[str, Any] = {
        k: sum(s[k] for s in summaries)
        for k in ("n_floes_met_hull", "n_floes_under_hull", "n_floes_rafted", *keys)
        if all(k in s for s in summaries)
    }
    out["hull_force_z_N"] = sum(s["hull_force_z_N"] for s in summaries) / len(summaries)
    met = out.get("n_floes_met_hull")
    if met is not None:
        out["share_under_hull"] = out["n_floes_under_hull"] / met if met else 0.0
        if all("mean_hull_contact_time_s" in s for s in summaries):
            contact = sum(s["mean_hull_contact_time_s"] * s["n_floes_met_hull"] for s in summaries)
            out["mean_hull_contact_time_s"] = contact / met if met else 0.0
    return out


def write_combined_summary(
    summaries: list[dict[str, Any]], out_dir: Path, wall_s: float
) -> dict[str, Any]:
    """Combine the seeds' summaries (R_ice: mean over seeds with its 95 % interval from their
    spread, `floeflow.analysis.combine_seeds`), write it as ``out_dir/summary.json`` and
    return it."""
    est = combine_seeds([s["R_ice_N"] for s in summaries])
    first = summaries[0]
    r_water = first["R_water_N"]
    out = dict(first)
    out.update(
        {
            "R_ice_N": est.mean,
            "R_ice_ci95_N": est.ci95,
            "R_total_N": est.mean + r_water,
            "R_ice_over_R_water": est.mean / r_water,
            "effective_power_W": (est.mean + r_water) * first["speed_m_s"],
            "seeds": [s["seed"] for s in summaries],
            "R_ice_per_seed_N": [s["R_ice_N"] for s in summaries],
            "simulated_time_s": sum(s["simulated_time_s"] for s in summaries),
            "wall_time_s": wall_s,
            "n_floes_total": sum(s["n_floes_total"] for s in summaries),
            "n_floes_dropped": sum(s.get("n_floes_dropped", 0) for s in summaries),
            "converged": all(s["converged"] for s in summaries),
            **_combined_census(summaries),
        }
    )
    out.pop("seed", None)
    write_json_atomic(out_dir / "summary.json", out)
    return out
