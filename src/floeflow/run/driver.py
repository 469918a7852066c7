"""`run_case` and `resume_run`: one resistance simulation from a Case to R_ice, R_water and
R_total, seed by seed, each continued from its checkpoint after a kill.

The steady flow is solved once for the ship's speed; a continuous natural ice route streams
through a window around the ship (floes enter upstream with the water, leave downstream and at
the sides); the DEM runs with the floes' hydrodynamic forcing; R_ice is the time mean of the
ship-ice contact force against the advance after the bow-entry transient, with a 95 % interval
from block means (docs/design.md §9, §10). A checkpoint is written every
few simulated seconds (`floeflow.run.checkpoint`), so a killed run continues with
`resume_run` and loses nothing already recorded; the folder's files are written by
`floeflow.run.outputs`.
"""

from __future__ import annotations

import contextlib
import json
import math
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from floeflow.analysis.resistance import mean_after, resistance_estimate
from floeflow.case import Case, case_sha256, case_to_toml, load_case
from floeflow.errors import FloeflowError, Interrupted
from floeflow.files import write_text_atomic
from floeflow.folder_lock import LOCK_FILE, FolderLock, lock_holder
from floeflow.run import checkpoint
from floeflow.run.checkpoint import Checkpoint
from floeflow.run.outputs import write_combined_summary, write_seed_outputs
from floeflow.run.progress import ProgressBar, RunProgress, SeedProgress, for_seed
from floeflow.run.recorder import Recorder
from floeflow.run.setup import (
    HULL_SECTION_LEVELS_M,
    RunSetup,
    build_flow_field,
    build_hull_contact,
    build_hydrodynamics,
    build_route,
    build_shaped_route,
    resolve_case,
)

if TYPE_CHECKING:
    from floeflow.dem import FloeModel, FloeState, RigidSimulation, Simulation, WindowDomain
    from floeflow.flow import FlowField
    from floeflow.hydro import FloeHydrodynamics

CHUNK_S = 0.5
"""Simulated time between progress updates and snapshot frames [s]."""
CHECKPOINT_EVERY_S = 5.0
"""Simulated time between checkpoints [s]."""
EXTEND_S = 10.0
"""With ``until_converged``, the run is extended by this much at a time [s]."""
DURATION_CAP = 4.0
"""With ``until_converged``, a run stops at this multiple of ``run.duration`` at the latest."""


class _Stopped(Exception):
    """Raised by `simulate_seed` when ``stop_after_s`` is reached."""


def _new_simulation(setup: RunSetup, forcing: FloeHydrodynamics, seed: int) -> Simulation:
    """The planar run of the case: an empty window that the ice route fills; polygon floes
    (``ice.shape`` not a disk) through `_polygon_window`."""
    from floeflow.dem import FloeModel, FloeState, HullShape, IceWindow, Simulation, WindowDomain

    domain = WindowDomain(
        x_min_m=setup.window_x_min_m,
        x_max_m=setup.window_x_max_m,
        half_width_m=setup.half_width_m,
        water_speed_m_s=setup.speed_m_s,
        side_walls=setup.case.window.side_walls,
        route_offset_m=-setup.window_x_max_m,
    )
    empty = FloeModel(
        radius_m=np.zeros(0),
        thickness_m=np.zeros(0),
        mass_kg=np.zeros(0),
        contact=setup.contact,
        hull=HullShape.from_hull(setup.hull, HULL_SECTION_LEVELS_M),
        walls=domain.walls(),
    )
    state = FloeState(
        position_m=np.zeros((0, 2)),
        velocity_m_s=np.zeros((0, 2)),
        contact_force_n=np.zeros((0, 2)),
        contact_torque_n_m=np.zeros(0),
    )
    if setup.case.ice.shape != "disk":
        return _polygon_simulation(setup, forcing, seed, domain, empty, state)
    window = IceWindow(
        domain,
        build_route(setup, seed),
        thickness_m=setup.case.ice.thickness,
        added_mass=forcing.added_mass_kg,
    )
    return Simulation(
        empty,
        state,
        forcing=forcing,
        window=window,
        forcing_interval_s=setup.case.hydro.forcing_interval,
        time_step_s=setup.dt_s,
    )


def _polygon_simulation(
    setup: RunSetup,
    forcing: FloeHydrodynamics,
    seed: int,
    domain: WindowDomain,
    empty: FloeModel,
    state: FloeState,
) -> Simulation:
    """The planar run of polygon floes (docs/dem.md, "Polygon floes"): the route's floes as
    ``ice.shape`` polygons (`floeflow.ice.ShapedIceRoute`) through a
    `floeflow.dem.polygon_window.PolygonIceWindow`, the hydrodynamics on their area-equal disks
    (`floeflow.dem.forcing.AreaEqualDiskForcing`), the polygon DEM loop."""
    from floeflow.dem import PolygonFloeModel, Simulation, advance_polygons
    from floeflow.dem.forcing import AreaEqualDiskForcing
    from floeflow.dem.polygon_window import PolygonIceWindow
    from floeflow.ice import parse_shape

    shape = parse_shape(setup.case.ice.shape)
    window = PolygonIceWindow(
        domain,
        build_shaped_route(setup, seed),
        shape,
        thickness_m=setup.case.ice.thickness,
        added_mass=forcing.added_mass_kg,
    )
    polygons = PolygonFloeModel(
        floes=empty, vertices_m=np.zeros((0, shape.sides, 2)), n_vertices=np.zeros(0, np.int64)
    )
    return Simulation(
        polygons,
        state,
        forcing=AreaEqualDiskForcing(forcing),
        window=window,
        forcing_interval_s=setup.case.hydro.forcing_interval,
        time_step_s=setup.dt_s,
        stepper=advance_polygons,
    )


def _new_rigid_simulation(setup: RunSetup, flow: FlowField, seed: int) -> RigidSimulation:
    """The 6-DOF run of the case: an empty window that the ice route fills, the hull's distance
    grid with its bow / sides / bottom labels, and the flow below the surface at the floes;
    polygon floes (``ice.shape`` not a disk) as prisms of that shape streamed from the shaped
    route (`floeflow.dem.rigid_window`)."""
    from floeflow.dem import (
        IceWindow,
        RigidFloeModel,
        RigidFloeState,
        RigidSimulation,
        WindowDomain,
    )
    from floeflow.dem.hull_regions import REGION_NAMES
    from floeflow.dem.polygon_window import PolygonIceWindow
    from floeflow.dem.rigid_hydro import RigidHydroCoefficients
    from floeflow.dem.rigid_simulation import BelowSurfaceFlowSampler
    from floeflow.dem.rigid_window import RigidIceWindow
    from floeflow.hydro import HydroCoefficients
    from floeflow.ice import parse_shape
    from floeflow.ice.fsd import area_to_diameter_m

    case = setup.case
    domain = WindowDomain(
        x_min_m=setup.window_x_min_m,
        x_max_m=setup.window_x_max_m,
        half_width_m=setup.half_width_m,
        water_speed_m_s=setup.speed_m_s,
        side_walls=False,
        route_offset_m=-setup.window_x_max_m,
    )
    shape = parse_shape(case.ice.shape)
    planar = (
        IceWindow(domain, build_route(setup, seed), thickness_m=case.ice.thickness)
        if shape.is_disk
        else PolygonIceWindow(
            domain, build_shaped_route(setup, seed), shape, thickness_m=case.ice.thickness
        )
    )
    window = RigidIceWindow(planar)
    sdf, regions = build_hull_contact(setup)
    h = case.hydro
    template: dict[str, Any] = {
        "radius_m": np.zeros(0),
        "thickness_m": case.ice.thickness,
        "hydro": RigidHydroCoefficients(
            horizontal=HydroCoefficients(
                form_drag=h.form_drag, skin_drag=h.skin_drag, added_mass=h.added_mass
            )
        ),
        "contact": setup.contact,
        "hull": sdf,
        "hull_regions": regions,
        "hull_region_names": REGION_NAMES,
    }
    empty = (
        RigidFloeModel.from_disks(**template)
        if shape.is_disk
        else RigidFloeModel.from_prisms(shape.sides, **template)
    )
    state = RigidFloeState(position_m=np.zeros((0, 3)))
    return RigidSimulation(
        empty,
        state,
        flow=BelowSurfaceFlowSampler(flow),
        window=window,
        forcing_interval_s=h.forcing_interval,
        time_step_s=setup.dt_s,
        # 0.1 of the mean diameter, as the planar run (fixed: the window starts empty)
        skin_m=0.1 * float(area_to_diameter_m(setup.fsd.mean_area_m2)),
        hydrostatics_interval_s=case.dem.hydrostatics_interval,
    )


PLANAR_ZEROS = (
    "hull_force_z_n",
    "hull_impulse_z_n_s",
    "n_floes_under_hull",
    "n_floes_submerged",
    "n_floes_rafted",
)
"""Series of the 6-DOF run that are zero for planar floes (they stay on the surface)."""


def _like_6dof(ds: xr.Dataset) -> xr.Dataset:
    """A planar run's interval outputs with the 6-DOF run's columns: zeros for what cannot
    happen to planar floes, the impulse on the bottom zero and on the bow and sides unknown
    (NaN: the planar run does not locate its hull contacts)."""
    from floeflow.dem.hull_regions import REGION_BOTTOM, REGION_NAMES

    n = ds.sizes["time"]
    extra: dict[str, Any] = {k: ("time", np.zeros(n)) for k in PLANAR_ZEROS}
    split = np.full((n, len(REGION_NAMES)), np.nan)
    split[:, REGION_BOTTOM] = 0.0
    extra["hull_region_impulse_x_n_s"] = (("time", "hull_region"), split)
    out = ds.assign(extra).assign_coords(hull_region=list(REGION_NAMES))
    out.attrs.update(
        {
            "dem_model": "planar",
            "n_floes_met_hull": float("nan"),
            "n_floes_under_hull": 0,
            "share_under_hull": 0.0,
            "mean_hull_contact_time_s": float("nan"),
            "n_floes_rafted_total": 0,
        }
    )
    return out


def _open_water(setup: RunSetup) -> float:
    from floeflow.resistance import open_water_resistance
    from floeflow.resistance.open_water import KCS_FORM_FACTOR

    ff = setup.case.ship.form_factor
    res = open_water_resistance(
        setup.hull, [setup.speed_m_s], form_factor=KCS_FORM_FACTOR if ff is None else ff
    )
    return float(res.r_water_n[0])


def _running(rec: Recorder, setup: RunSetup) -> float:
    t, fx = rec.force_history()
    return mean_after(t, fx, setup.transient_s)


def _converged(rec: Recorder, setup: RunSetup) -> bool:
    """Whether R_ice so far meets ``run.ci_target`` (or is exactly zero: open water)."""
    est = resistance_estimate(rec.raw(), setup.transient_s)
    if math.isfinite(est.relative_ci95) and est.relative_ci95 <= setup.case.run.ci_target:
        return True
    return est.mean == 0.0 and est.ci95 == 0.0


def simulate_seed(
    setup: RunSetup,
    flow: FlowField,
    seed: int,
    out_dir: Path,
    *,
    progress: SeedProgress | None = None,
    stop_after_s: float | None = None,
) -> tuple[Recorder, float, float]:
    """Run (or continue from ``out_dir``'s checkpoint) one ice field; return the recorder,
    the simulated time and the wall time spent [s].

    With ``run.until_converged`` the run is extended by `EXTEND_S` until the relative 95 %
    interval of R_ice meets ``run.ci_target``, up to `DURATION_CAP` times ``run.duration``.
    ``stop_after_s`` ends the call once that much time is simulated, leaving the checkpoint in
    place (as if the run had been killed): for tests of `resume_run`.
    """
    case = setup.case
    rigid = case.dem.model == "6dof"
    fresh: Simulation | RigidSimulation = (
        _new_rigid_simulation(setup, flow, seed)
        if rigid
        else _new_simulation(setup, build_hydrodynamics(setup, flow), seed)
    )
    ck = checkpoint.load(out_dir, fresh, case)
    if ck is None:
        ck = Checkpoint(
            simulation=fresh, recorder=Recorder(), target_s=case.run.duration, wall_s=0.0
        )
    sim, rec = ck.simulation, ck.recorder
    cap = DURATION_CAP * case.run.duration
    next_checkpoint = (math.floor(rec.simulated_s / CHECKPOINT_EVERY_S) + 1) * CHECKPOINT_EVERY_S
    t_wall = time.perf_counter()
    eps = 1e-9
    with deferred_interrupt() as interrupted:
        while True:
            while rec.simulated_s < ck.target_s - eps:
                chunk = min(CHUNK_S, ck.target_s - rec.simulated_s)
                ds = sim.run(chunk)
                rec.add(ds if rigid else _like_6dof(ds))
                _add_frame(rec, sim)
                if progress is not None:
                    progress(rec.simulated_s, ck.target_s, _running(rec, setup))
                stop = stop_after_s is not None and rec.simulated_s >= stop_after_s - eps
                if rec.simulated_s >= next_checkpoint - eps or stop or interrupted():
                    ck.wall_s += time.perf_counter() - t_wall
                    t_wall = time.perf_counter()
                    checkpoint.save(out_dir, ck, case)
                    next_checkpoint += CHECKPOINT_EVERY_S
                if stop:
                    raise _Stopped
                if interrupted():
                    raise Interrupted(
                        f"interrupted (Ctrl-C) at t = {rec.simulated_s:.1f} s of "
                        f"{ck.target_s:g} s; the checkpoint is saved in {out_dir}. Continue "
                        f"with: floeflow run --resume {_resume_dir(out_dir)}"
                    )
            if not case.run.until_converged or ck.target_s >= cap - eps:
                break
            if _converged(rec, setup):
                break
            ck.target_s = min(cap, ck.target_s + EXTEND_S)
    ck.wall_s += time.perf_counter() - t_wall
    return rec, rec.simulated_s, ck.wall_s


def _add_frame(rec: Recorder, sim: Simulation | RigidSimulation) -> None:
    """A snapshot of the floes if one is due: polygon floes and prisms with their outlines
    (prisms at their heading, `floeflow.dem.prism_plan`) and circumradii."""
    from floeflow.dem import FloeState, PolygonFloeModel, RigidFloeModel, RigidFloeState
    from floeflow.dem.prism_plan import prism_outlines_m

    st, model = sim.state, sim.model
    if not rec.frame_due(st.time_s):
        return
    outline = None
    radius = model.radius_m
    if isinstance(model, PolygonFloeModel) and isinstance(st, FloeState):
        outline = model.outlines_m(st.position_m, st.yaw_rad)
    elif isinstance(model, RigidFloeModel) and isinstance(st, RigidFloeState):
        if model.prism_sides:
            outline = prism_outlines_m(
                model.prism_sides, model.radius_m, st.position_m, st.orientation
            )
            radius = model.outer_radius_m
    rec.add_frame(st.time_s, st.position_m, radius, outline)


def _resume_dir(seed_dir: Path) -> Path:
    """The folder to give --resume: the run folder (above a seed-<s> folder)."""
    return seed_dir.parent if seed_dir.name.startswith("seed-") else seed_dir


@contextlib.contextmanager
def deferred_interrupt() -> Iterator[Callable[[], bool]]:
    """Hold Ctrl-C (SIGINT) until the caller asks: yields ``interrupted() -> bool``.

    The run checks it after each chunk, so the checkpoint it then writes is of a whole chunk
    (a simulation stopped inside a chunk could not be continued exactly). A second Ctrl-C
    interrupts at once (KeyboardInterrupt), keeping the last periodic checkpoint. Outside the
    main thread (a Dask worker) signals cannot be handled; the run is then not interruptible
    this way and ``interrupted()`` stays False.
    """
    if threading.current_thread() is not threading.main_thread():
        yield lambda: False
        return
    hits: list[int] = []

    def handler(signum: int, frame: object) -> None:
        hits.append(signum)
        signal.signal(signal.SIGINT, previous)
        print(
            "\nfloeflow: stopping after this chunk to save a checkpoint (Ctrl-C again: now).",
            file=sys.stderr,
        )

    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield lambda: bool(hits)
    finally:
        signal.signal(signal.SIGINT, previous)


def prepare_out_dir(out_dir: Path, *, resume: bool) -> None:
    """Refuse to write over another run's results unless resuming it."""
    if resume:
        if not (out_dir / "case.toml").is_file():
            raise FloeflowError(f"--resume {out_dir}: no case.toml there; nothing to resume.")
        return
    if out_dir.exists() and any(p.name != LOCK_FILE for p in out_dir.iterdir()):
        holder = lock_holder(out_dir)
        if holder is not None:
            raise FloeflowError(
                f"run folder '{out_dir}' is in use by another floeflow ({holder}); wait for it "
                "to finish, or choose another --out."
            )
        raise FloeflowError(
            f"output folder {out_dir} already holds files; choose another --out, or "
            f"continue it with --resume {out_dir}."
        )


def _finished(seed_dir: Path) -> bool:
    return (seed_dir / "summary.json").is_file() and not checkpoint.exists(seed_dir)


def _read_summary(seed_dir: Path) -> dict[str, Any]:
    return dict(json.loads((seed_dir / "summary.json").read_text()))


def _finished_summary(seed_dir: Path, setup: RunSetup) -> dict[str, Any]:
    """The summary of a seed finished earlier, refused if it was run with another case."""
    summary = _read_summary(seed_dir)
    if summary.get("case_sha256", case_sha256(setup.case)) != case_sha256(setup.case):
        raise FloeflowError(
            f"{seed_dir} finished with another case than {_resume_dir(seed_dir) / 'case.toml'} "
            "(its case.toml was edited since); put it back as it was to resume, or start the "
            "edited case in a new --out."
        )
    return summary


def run_case(
    case: Case,
    out_dir: Path,
    *,
    resume: bool = False,
    progress: bool | RunProgress = False,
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
    prepare_out_dir(out_dir, resume=resume)  # before anything is created, then again locked
    setup = resolve_case(case)
    with FolderLock(out_dir, what="run"):
        prepare_out_dir(out_dir, resume=resume)
        if not resume:
            write_text_atomic(out_dir / "case.toml", case_to_toml(setup.case))
        return _run(setup, out_dir, progress=progress, animate=animate, stop_after_s=stop_after_s)


def resume_run(
    out_dir: Path,
    *,
    progress: bool | RunProgress = False,
    animate: bool = False,
) -> dict[str, Any]:
    """Continue the run in ``out_dir`` from its resolved case and checkpoint (a finished run
    returns its summary)."""
    out_dir = Path(out_dir)
    prepare_out_dir(out_dir, resume=True)
    with FolderLock(out_dir, what="run"):
        if _finished(out_dir):
            return _read_summary(out_dir)
        setup = resolve_case(load_case(out_dir / "case.toml"))
        for seed_dir in _seed_dirs(setup, out_dir):  # before the flow is built: seconds
            checkpoint.verify(seed_dir, setup.case)
        return _run(setup, out_dir, progress=progress, animate=animate, stop_after_s=None)


def _seed_dirs(setup: RunSetup, out_dir: Path) -> list[Path]:
    run = setup.case.run
    if run.seeds == 1:
        return [out_dir]
    return [out_dir / f"seed-{run.seed + k}" for k in range(run.seeds)]


def _run(
    setup: RunSetup,
    out_dir: Path,
    *,
    progress: bool | RunProgress,
    animate: bool,
    stop_after_s: float | None,
) -> dict[str, Any]:
    """The seed loop: the flow and R_water once, then each seed not yet finished."""
    case = setup.case
    seeds = [case.run.seed + k for k in range(case.run.seeds)]
    bar = ProgressBar(len(seeds)) if progress is True else None
    report: RunProgress | None = (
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
            if _finished(seed_dir):
                summaries.append(_finished_summary(seed_dir, setup))
                continue
            seed_dir.mkdir(parents=True, exist_ok=True)
            fn = for_seed(report, seed) if report is not None else None
            try:
                rec, _, wall = simulate_seed(
                    setup, flow, seed, seed_dir, progress=fn, stop_after_s=stop_after_s
                )
            except _Stopped:
                return {"stopped": True}
            summaries.append(
                write_seed_outputs(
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
            checkpoint.discard(seed_dir)
    except KeyboardInterrupt:  # outside the DEM loop, or a second Ctrl-C inside it
        kept = (
            "the last checkpoint is kept"
            if any(checkpoint.exists(d) for d in _seed_dirs(setup, out_dir))
            else "no checkpoint yet: it starts again from t = 0"
        )
        raise Interrupted(
            f"interrupted (Ctrl-C); {kept}. Continue with: floeflow run --resume {out_dir}"
        ) from None
    finally:
        if bar is not None:
            bar.stop()
    if len(summaries) == 1:
        return dict(summaries[0])
    return write_combined_summary(summaries, out_dir, time.perf_counter() - t0)
