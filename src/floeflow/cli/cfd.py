"""`floeflow cfd prepare|run|import`: the OpenFOAM RANS-VOF flow of a case's ship."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from floeflow.cli.app import app

cfd_app = typer.Typer(
    name="cfd",
    help="OpenFOAM ship flow: write the case, run it (serial or MPI), import its flow.",
    no_args_is_help=True,
)
app.add_typer(cfd_app, name="cfd")


@cfd_app.command("prepare")
def prepare(
    case_file: Annotated[Path, typer.Argument(help="Case TOML file (ship, speed, flow model).")],
    out: Annotated[Path, typer.Option("--out", help="Folder of the OpenFOAM case.")],
    cells: Annotated[
        int, typer.Option("--cells", min=2000, help="Mesh budget (cells).")
    ] = 2_000_000,
    iterations: Annotated[
        int, typer.Option("--iterations", min=1, help="LTS / SIMPLE iterations.")
    ] = 4000,
    surface_cell: Annotated[
        float | None,
        typer.Option("--surface-cell", help="Vertical cell at the waterline (m); default h / 4."),
    ] = None,
    hull_level: Annotated[
        int, typer.Option("--hull-level", min=0, help="x-y refinements around the hull.")
    ] = 2,
    wedge_level: Annotated[
        int, typer.Option("--wedge-level", min=0, help="x-y refinements in the Kelvin wedge.")
    ] = 1,
    castellated: Annotated[
        bool, typer.Option("--castellated", help="Do not snap the mesh onto the hull.")
    ] = False,
    write_every: Annotated[
        int, typer.Option("--write-every", min=1, help="Iterations between restart points.")
    ] = 100,
) -> None:
    """Write a complete OpenFOAM case (interFoam LTS for waves, simpleFoam for the rigid lid)."""
    from floeflow.case import load_case
    from floeflow.cfd import prepare_case

    info = prepare_case(
        load_case(case_file),
        out,
        cells=cells,
        iterations=iterations,
        surface_cell_m=surface_cell,
        hull_level=hull_level,
        wedge_level=wedge_level,
        snap=not castellated,
        write_every=write_every,
    )
    lay = info.layout
    typer.echo(
        f"{info.kind} case at Fr {info.froude:.4g} (U {info.speed_m_s:.4g} m/s) in {out}: "
        f"background {lay['nx']} x {lay['ny']} x {sum(r['cells'] for r in lay['z_runs'])} "
        f"cells of {lay['cell_m']:.3g} m, {len(info.refinement)} refinement stages, "
        f"{info.iterations} iterations; run it with `floeflow cfd run {out}`."
    )


@cfd_app.command("run")
def run(
    case_dir: Annotated[Path, typer.Argument(help="Folder written by `floeflow cfd prepare`.")],
    np_: Annotated[int, typer.Option("--np", min=1, help="MPI processes (1: serial).")] = 1,
    nice: Annotated[int, typer.Option("--nice", min=0, max=19, help="Niceness.")] = 0,
) -> None:
    """Mesh (once), then solve; a killed run continues from its latest write."""
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from floeflow.cfd import run_case

    console = Console(stderr=True)
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        TextColumn("{task.completed:.0f}/{task.total:.0f}"),
        TimeElapsedColumn(),
        console=console,
    ) as bar:
        task = bar.add_task("OpenFOAM", total=1)

        def progress(stage: str, done: float, total: float) -> None:
            bar.update(task, description=stage, completed=done, total=total)

        result = run_case(case_dir, processes=np_, progress=progress, nice=nice)
    c = result.convergence
    state = "converged" if c.converged else "NOT converged"
    typer.echo(
        f"iteration {result.last_iteration:g}: R_water {c.resistance_n:.4g} N "
        f"({state}: change {c.change:.2%} over the last window), {result.wall_s:.0f} s"
    )


@cfd_app.command("check")
def check(
    folder: Annotated[
        Path | None, typer.Option("--dir", help="Scratch folder; default a temporary one.")
    ] = None,
) -> None:
    """Check that this OpenFOAM build reconstructs a uniform stream on non-orthogonal cells."""
    import tempfile

    from floeflow.cfd import OpenFoam
    from floeflow.cfd.potential import BROKEN_BUILD_HINT, reconstruction_check
    from floeflow.errors import FloeflowError

    foam = OpenFoam.find("potentialFoam")
    with tempfile.TemporaryDirectory() as tmp:
        result = reconstruction_check(foam, folder or Path(tmp) / "box")
        typer.echo(
            f"sheared box: flux error {result.flux_error:.2g}, velocity error "
            f"{result.velocity_error:.3g} (of the stream speed)"
        )
        if not result.ok:
            log = result.log if folder else "`floeflow cfd check --dir DIR` keeps the log"
            raise FloeflowError(
                BROKEN_BUILD_HINT.format(error=result.velocity_error, log=log) + "."
            )
    typer.echo("this OpenFOAM build reconstructs velocities correctly.")


@cfd_app.command("import")
def import_(
    case_dir: Annotated[Path, typer.Argument(help="An OpenFOAM case that has run.")],
    out: Annotated[Path, typer.Option("--out", help="netCDF file (as `floeflow flow --out`).")],
    spacing: Annotated[
        float | None, typer.Option("--spacing", help="Grid spacing (m); default the mesh's.")
    ] = None,
) -> None:
    """Write eta, u, v, slopes and the sub-surface velocity of the latest iteration; R_water."""
    from floeflow.cfd import import_to_netcdf

    flow = import_to_netcdf(case_dir, out, spacing_m=spacing)
    a = flow.attrs or {}
    typer.echo(
        f"{out}: grid {flow.grid.nx} x {flow.grid.ny} at {flow.grid.dx:.3g} m, iteration "
        f"{a.get('iteration')}, R_water {float(a.get('R_water_N', 0.0)):.4g} N (pressure "
        f"{float(a.get('R_pressure_N', 0.0)):.4g}, viscous {float(a.get('R_viscous_N', 0.0)):.4g})"
    )
