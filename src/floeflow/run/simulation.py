"""`run_case`: one resistance simulation from a Case to R_ice, R_water and R_total (SPEC §8-9).

The steady flow is solved once for the ship's speed; a continuous natural ice route streams
through a window around the ship (floes enter upstream with the water, leave downstream and at
the sides); the DEM runs with the floes' hydrodynamic forcing; R_ice is the time mean of the
ship-ice contact force against the advance after the bow-entry transient, with a 95 % interval
from block means. A checkpoint is written every few simulated seconds, so a killed run
continues with ``resume=True`` and loses nothing already recorded.
"""

from __future__ import annotations

import math
import pickle
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from floeflow.analysis import MeanEstimate, combine_seeds
from floeflow.case import Case, case_to_toml, load_case
from floeflow.errors import FloeflowError
from floeflow.run.output_dir import write_atomic, write_json_atomic, write_text_atomic
from floeflow.run.recorder import (
    Recorder,
    aggregate,
    resistance_estimate,
    with_running_resistance,
)
from floeflow.run.setup import (
    HULL_SECTION_LEVELS_M,
    RunSetup,
    build_flow_field,
    build_hydrodynamics,
    build_route,
    contact_law,
    resolve_case,
)

CHECKPOINT = "checkpoint.pkl"
CHUNK_S = 0.5
"""Simulated time between progress updates and snapshot frames [s]."""
CHECKPOINT_EVERY_S = 5.0
"""Simulated time between checkpoints [s]."""
EXTEND_S = 10.0
"""With ``until_converged``, the run is extended by this much at a time [s]."""

ProgressFn = Callable[[float, float, float], None]
"""progress(simulated time [s], target [s], running R_ice [N])."""


@dataclass
class _Checkpoint:
    simulation: Any
    recorder: Recorder
    target_s: float
    wall_s: float


def _hull_shape(setup: RunSetup) -> Any:
    from floeflow.dem import HullShape

    return HullShape.from_hull(setup.hull, HULL_SECTION_LEVELS_M)


def _new_simulation(setup: RunSetup, forcing: Any, seed: int) -> Any:
    from floeflow.dem import FloeModel, FloeState, IceWindow, Simulation, WindowDomain

    domain = WindowDomain(
        x_min_m=setup.window_x_min_m,
        x_max_m=setup.window_x_max_m,
        half_width_m=setup.half_width_m,
        water_speed_m_s=setup.speed_m_s,
        side_walls=setup.case.window.side_walls,
        route_offset_m=-setup.window_x_max_m,
    )
    window = IceWindow(
        domain,
        build_route(setup, seed),
        thickness_m=setup.case.ice.thickness,
        added_mass=forcing.added_mass_kg,
    )
    empty = FloeModel(
        radius_m=np.zeros(0),
        thickness_m=np.zeros(0),
        mass_kg=np.zeros(0),
        contact=contact_law(setup.case),
        hull=_hull_shape(setup),
        walls=domain.walls(),
    )
    state = FloeState(
        position_m=np.zeros((0, 2)),
        velocity_m_s=np.zeros((0, 2)),
        contact_force_n=np.zeros((0, 2)),
        contact_torque_n_m=np.zeros(0),
    )
    return Simulation(
        empty,
        state,
        forcing=forcing,
        window=window,
        forcing_interval_s=setup.case.hydro.forcing_interval,
        time_step_s=setup.dt_s,
    )


def _open_water(setup: RunSetup) -> float:
    from floeflow.resistance import open_water_resistance
    from floeflow.resistance.open_water import KCS_FORM_FACTOR

    ff = setup.case.ship.form_factor
    res = open_water_resistance(
        setup.hull, [setup.speed_m_s], form_factor=KCS_FORM_FACTOR if ff is None else ff
    )
    return float(res.r_water_n[0])


def _save_checkpoint(out_dir: Path, ck: _Checkpoint) -> None:
    sim = ck.simulation
    forcing, sim.forcing = sim.forcing, None  # the flow is rebuilt from the case on resume
    try:
        write_atomic(out_dir / CHECKPOINT, lambda p: p.write_bytes(pickle.dumps(ck, protocol=5)))
    finally:
        sim.forcing = forcing


def _load_checkpoint(out_dir: Path) -> _Checkpoint | None:
    path = out_dir / CHECKPOINT
    if not path.is_file():
        return None
    ck = pickle.loads(path.read_bytes())
    if not isinstance(ck, _Checkpoint):
        raise FloeflowError(f"{path} is not a floeflow checkpoint.")
    return ck


def _running(rec: Recorder, setup: RunSetup) -> float:
    t, fx = rec.force_history()
    after = t > setup.transient_s + 1e-9
    return float(-fx[after].mean()) if after.any() else float("nan")


def simulate_seed(
    setup: RunSetup,
    flow: Any,
    seed: int,
    out_dir: Path,
    *,
    progress: ProgressFn | None = None,
    stop_after_s: float | None = None,
) -> tuple[Recorder, float, float]:
    """Run (or continue from ``out_dir``'s checkpoint) one ice field; return the recorder,
    the simulated time and the wall time spent [s].

    ``stop_after_s`` ends the call once that much time is simulated, leaving the checkpoint in
    place (as if the run had been killed): for tests of `resume`.
    """
    case = setup.case
    forcing = build_hydrodynamics(setup, flow)
    ck = _load_checkpoint(out_dir)
    if ck is None:
        ck = _Checkpoint(
            simulation=_new_simulation(setup, forcing, seed),
            recorder=Recorder(),
            target_s=case.run.duration,
            wall_s=0.0,
        )
    else:
        ck.simulation.forcing = forcing
    sim, rec = ck.simulation, ck.recorder
    cap = 4.0 * case.run.duration
    next_checkpoint = (math.floor(rec.simulated_s / CHECKPOINT_EVERY_S) + 1) * CHECKPOINT_EVERY_S
    t_wall = time.perf_counter()
    eps = 1e-9
    while True:
        while rec.simulated_s < ck.target_s - eps:
            chunk = min(CHUNK_S, ck.target_s - rec.simulated_s)
            rec.add(sim.run(chunk))
            rec.add_frame(sim.state.time_s, sim.state.position_m, sim.model.radius_m)
            if progress is not None:
                progress(rec.simulated_s, ck.target_s, _running(rec, setup))
            if rec.simulated_s >= next_checkpoint - eps:
                ck.wall_s += time.perf_counter() - t_wall
                t_wall = time.perf_counter()
                _save_checkpoint(out_dir, ck)
                next_checkpoint += CHECKPOINT_EVERY_S
            if stop_after_s is not None and rec.simulated_s >= stop_after_s - eps:
                _save_checkpoint(out_dir, ck)
                raise _Stopped
        if not case.run.until_converged or ck.target_s >= cap - eps:
            break
        est = resistance_estimate(rec.raw(), setup.transient_s)
        if math.isfinite(est.relative_ci95) and est.relative_ci95 <= case.run.ci_target:
            break
        if est.mean == 0.0 and est.ci95 == 0.0:
            break
        ck.target_s = min(cap, ck.target_s + EXTEND_S)
    ck.wall_s += time.perf_counter() - t_wall
    return rec, rec.simulated_s, ck.wall_s


class _Stopped(Exception):
    """Raised by `simulate_seed` when ``stop_after_s`` is reached."""


def _seed_outputs(
    setup: RunSetup,
    flow: Any,
    rec: Recorder,
    out_dir: Path,
    *,
    r_water_n: float,
    wall_s: float,
    seed: int,
    animate: bool,
) -> dict[str, Any]:
    from floeflow import __version__
    from floeflow.run import figures

    case = setup.case
    series = aggregate(rec.raw(), case.run.output_interval, case.hydro.forcing_interval)
    series = with_running_resistance(series, setup.transient_s)
    est = resistance_estimate(series, setup.transient_s)
    summary = _summary(setup, est, r_water_n, series, wall_s, seed, rec, __version__)
    series.attrs.update(
        {
            "case_toml": case_to_toml(case),
            "floeflow_version": __version__,
            "seed": seed,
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


def _annotate(series: Any) -> None:
    units = {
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
    }
    for name, (unit, long) in units.items():
        if name in series:
            series[name].attrs.update({"units": unit, "long_name": long})
    series.time.attrs.update({"units": "s", "long_name": "simulated time (end of interval)"})


def _summary(
    setup: RunSetup,
    est: MeanEstimate,
    r_water_n: float,
    series: Any,
    wall_s: float,
    seed: int,
    rec: Recorder,
    version: str,
) -> dict[str, Any]:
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
        "seed": seed,
        "simulated_time_s": round(rec.simulated_s, 9),
        "averaging_start_s": setup.transient_s,
        "wall_time_s": wall_s,
        "n_floes_total": int(entered),
        "n_floes_max_in_window": int(series.n_floes.values.max(initial=0)),
        # floes of the route that found no room at the inlet (disturbed ice reaching it)
        "n_floes_dropped": int(series.floes_dropped.values.sum()),
        "dem_dt_s": setup.dt_s,
        "converged": bool(
            est.ci95 == 0.0
            or (math.isfinite(est.relative_ci95) and est.relative_ci95 <= case.run.ci_target)
        ),
        "floeflow_version": version,
    }


def _snapshot(setup: RunSetup, flow: Any, rec: Recorder, path: Path) -> None:
    from floeflow.run.figures import plot_snapshot

    wl = setup.hull.waterline()
    hull_xy = np.asarray(wl.exterior.coords)
    t, pos, rad = rec.frames[-1] if rec.frames else (0.0, np.zeros((0, 2)), np.zeros(0))
    kw: dict[str, Any] = {}
    if hasattr(flow, "grid") and setup.case.flow.model == "waves":
        g = flow.grid
        xs, ys = g.x, g.y
        sel_x = (xs >= setup.window_x_min_m) & (xs <= setup.window_x_max_m)
        sel_y = np.abs(ys) <= setup.half_width_m
        eta = flow.values[..., 2][np.ix_(sel_y, sel_x)].T
        kw = {"eta_x_m": xs[sel_x], "eta_y_m": ys[sel_y], "eta_m": eta}
    plot_snapshot(
        path,
        floe_xy_m=pos,
        floe_radius_m=rad,
        hull_xy_m=hull_xy,
        time_s=t,
        title=_title(setup, f"Floes at t = {t:.1f} s"),
        **kw,
    )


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


def prepare_out_dir(out_dir: Path, *, resume: bool) -> None:
    """Refuse to write over another run's results unless resuming it."""
    if resume:
        if not (out_dir / "case.toml").is_file():
            raise FloeflowError(f"--resume {out_dir}: no case.toml there; nothing to resume.")
        return
    if out_dir.exists() and any(out_dir.iterdir()):
        raise FloeflowError(
            f"output folder {out_dir} already holds files; choose another --out, or "
            f"continue it with --resume {out_dir}."
        )


def run_case(
    case: Case,
    out_dir: Path,
    *,
    resume: bool = False,
    progress: bool | Callable[[int, float, float, float], None] = False,
    animate: bool = False,
    stop_after_s: float | None = None,
) -> dict[str, Any]:
    """Run ``case`` into ``out_dir`` and return its summary (see ``summary.json``).

    Parameters
    ----------
    case : Case
        The case; with ``run.seeds`` = N > 1, N independent ice fields (seeds seed .. seed+N-1)
        run into ``out_dir/seed-<s>/`` and the top summary combines them.
    out_dir : Path
        Output folder: must be empty or absent (or hold this run, with ``resume``).
    resume : bool
        Continue a killed run from its checkpoint; what was recorded is kept.
    progress : bool or callable
        True shows a rich progress bar; a callable gets (seed, simulated s, target s, R_ice N).
    animate : bool
        Also write ``animation.gif`` of the floes around the hull.
    stop_after_s : float, optional
        Stop once this much time is simulated, as a kill would (tests of resume).
    """
    out_dir = Path(out_dir)
    prepare_out_dir(out_dir, resume=resume)
    setup = resolve_case(case)
    out_dir.mkdir(parents=True, exist_ok=True)
    if not resume:
        write_text_atomic(out_dir / "case.toml", case_to_toml(setup.case))
    return _run(setup, out_dir, progress=progress, animate=animate, stop_after_s=stop_after_s)


def resume_run(
    out_dir: Path,
    *,
    progress: bool | Callable[[int, float, float, float], None] = False,
    animate: bool = False,
) -> dict[str, Any]:
    """Continue the run in ``out_dir`` from its resolved case and checkpoint (a finished run
    returns its summary)."""
    out_dir = Path(out_dir)
    prepare_out_dir(out_dir, resume=True)
    if (out_dir / "summary.json").is_file() and not (out_dir / CHECKPOINT).is_file():
        import json

        return dict(json.loads((out_dir / "summary.json").read_text()))
    case = load_case(out_dir / "case.toml")
    return _run(resolve_case(case), out_dir, progress=progress, animate=animate, stop_after_s=None)


def _run(
    setup: RunSetup,
    out_dir: Path,
    *,
    progress: bool | Callable[[int, float, float, float], None],
    animate: bool,
    stop_after_s: float | None,
) -> dict[str, Any]:
    case = setup.case
    seeds = [case.run.seed + k for k in range(case.run.seeds)]
    bar = _ProgressBar(len(seeds)) if progress is True else None
    report: Callable[[int, float, float, float], None] | None = (
        bar.update if bar is not None else (progress if callable(progress) else None)
    )
    t0 = time.perf_counter()
    try:
        if bar is not None:
            bar.stage("solving the flow")
        flow = build_flow_field(setup)
        r_water = _open_water(setup)
        summaries = []
        for seed in seeds:
            seed_dir = out_dir if len(seeds) == 1 else out_dir / f"seed-{seed}"
            if (seed_dir / "summary.json").is_file() and not (seed_dir / CHECKPOINT).is_file():
                import json

                summaries.append(json.loads((seed_dir / "summary.json").read_text()))
                continue
            seed_dir.mkdir(parents=True, exist_ok=True)
            fn: ProgressFn | None = None
            if report is not None:
                fn = _bind(report, seed)
            try:
                rec, _, wall = simulate_seed(
                    setup, flow, seed, seed_dir, progress=fn, stop_after_s=stop_after_s
                )
            except _Stopped:
                return {"stopped": True}
            summaries.append(
                _seed_outputs(
                    setup,
                    flow,
                    rec,
                    seed_dir,
                    r_water_n=r_water,
                    wall_s=wall,
                    seed=seed,
                    animate=animate,
                )
            )
            (seed_dir / CHECKPOINT).unlink(missing_ok=True)
    finally:
        if bar is not None:
            bar.stop()
    if len(summaries) == 1:
        return dict(summaries[0])
    return _combine(summaries, out_dir, time.perf_counter() - t0)


def _bind(report: Callable[[int, float, float, float], None], seed: int) -> ProgressFn:
    def fn(t: float, target: float, r: float) -> None:
        report(seed, t, target, r)

    return fn


def _combine(summaries: list[dict[str, Any]], out_dir: Path, wall_s: float) -> dict[str, Any]:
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
        }
    )
    out.pop("seed", None)
    write_json_atomic(out_dir / "summary.json", out)
    return out


class _ProgressBar:
    """A rich progress bar: simulated time, running R_ice and time left."""

    def __init__(self, n_seeds: int) -> None:
        from rich.progress import (
            BarColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self.progress = Progress(
            TextColumn("[bold]{task.description}"),
            BarColumn(),
            TextColumn("{task.fields[sim]}"),
            TextColumn("R_ice {task.fields[r_ice]}"),
            TimeElapsedColumn(),
            TimeRemainingColumn(),
            transient=False,
        )
        self.n_seeds = n_seeds
        self.tasks: dict[int, Any] = {}
        self.progress.start()
        self.stage_task: Any = self.progress.add_task("setup", total=None, r_ice="", sim="")

    def stage(self, text: str) -> None:
        self.progress.update(self.stage_task, description=text)

    def update(self, seed: int, t: float, target: float, r_ice: float) -> None:
        if self.stage_task is not None:
            self.progress.remove_task(self.stage_task)
            self.stage_task = None
        if seed not in self.tasks:
            label = f"seed {seed}" if self.n_seeds > 1 else "DEM"
            self.tasks[seed] = self.progress.add_task(label, total=target, r_ice="-", sim="")
        text = f"{r_ice:.3g} N" if math.isfinite(r_ice) else "(transient)"
        self.progress.update(
            self.tasks[seed],
            completed=t,
            total=target,
            r_ice=text,
            sim=f"{t:.1f}/{target:.0f} s simulated",
        )

    def stop(self) -> None:
        self.progress.stop()
