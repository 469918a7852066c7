"""`run_case`: mesh (once), initialise (once) and solve an OpenFOAM case written by
`prepare_case`, serially or with MPI, continuing from the latest written iteration.

Every step writes ``log.<utility>`` in the case folder; a failing step raises `FloeflowError`
naming its log. The solver is watched while it runs: a NaN or a force far beyond any physical
value (a Courant blow-up) stops it with an error naming the log and the iteration.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from floeflow.cfd.environment import OpenFoam, last_error
from floeflow.cfd.forces import Convergence, ForceHistory, check_convergence, read_forces
from floeflow.cfd.potential import potential_flow_gate
from floeflow.cfd.prepare import CfdCaseInfo
from floeflow.constants import WATER_DENSITY_KG_M3
from floeflow.errors import FloeflowError

MESH_DONE = "mesh.done"
"""Marker written after checkMesh passed (a continued run does not mesh again)."""

BLOW_UP_FACTOR = 1e3
"""A hull force above this many times the dynamic-pressure scale 0.5 rho U^2 S is a blow-up."""

_TIME = re.compile(r"^Time = ([0-9.eE+-]+)\s*$", re.MULTILINE)
_NAN = re.compile(r"[=(\s]-?nan\b|sigFpe::sigHandler", re.IGNORECASE)

Progress = Callable[[str, float, float], None]
"""progress(stage, done, total): stage name and counts (iterations for the solver)."""


@dataclass(frozen=True)
class RunResult:
    """What a finished run gives: its forces, their convergence and the wall time.

    Attributes
    ----------
    forces : the hull force history (whole hull).
    convergence : check of the resistance history's last windows.
    last_iteration : the latest iteration reached.
    wall_s : wall time of this call [s].
    """

    forces: ForceHistory
    convergence: Convergence
    last_iteration: float
    wall_s: float


def time_dirs(case_dir: Path) -> list[float]:
    """Numeric time folders of ``case_dir`` (the serial case), ascending."""
    out = []
    for p in Path(case_dir).iterdir():
        try:
            t = float(p.name)
        except ValueError:
            continue
        if p.is_dir() and math.isfinite(t):
            out.append(t)
    return sorted(out)


def _mesh(foam: OpenFoam, case: Path, info: CfdCaseInfo, progress: Progress, nice: int) -> None:
    steps: list[tuple[str, list[str]]] = [("blockMesh", ["blockMesh"])]
    for name in info.refinement:
        steps.append((f"topoSet.{name}", ["topoSet", "-dict", f"system/{name}"]))
        steps.append(
            (f"refineMesh.{name}", ["refineMesh", "-dict", "system/refineMeshDict", "-overwrite"])
        )
    steps.append(("snappyHexMesh", ["snappyHexMesh", "-overwrite"]))
    for i, (label, args) in enumerate(steps):
        progress(f"mesh: {label}", i, len(steps) + 2)
        foam.run(args, case, case / f"log.{label}", nice=nice)
    progress("mesh: checkMesh", len(steps), len(steps) + 2)
    log = case / "log.checkMesh"
    foam.run(["checkMesh"], case, log, nice=nice)
    text = log.read_text(errors="replace")
    if "Mesh OK." not in text:
        failed = [s.strip() for s in text.splitlines() if s.lstrip().startswith("***")]
        raise FloeflowError(
            f"checkMesh failed on the mesh of {case}: {'; '.join(failed) or 'see the log'}; "
            f"see {log}. Coarsen the free-surface cells (--surface-cell) or change --cells."
        )
    progress("mesh: potentialFoam", len(steps) + 1, len(steps) + 2)
    potential_flow_gate(foam, case, info, nice=nice)
    (case / MESH_DONE).write_text(text.split("Checking geometry")[0][-2000:])


def _initialise(foam: OpenFoam, case: Path, info: CfdCaseInfo, nice: int) -> None:
    zero = case / "0"
    if zero.exists():
        shutil.rmtree(zero)
    shutil.copytree(case / "0.orig", zero)
    if info.kind == "waves":
        foam.run(["setFields"], case, case / "log.setFields", nice=nice)


def _watch(
    proc: subprocess.Popen[bytes],
    log: Path,
    case: Path,
    info: CfdCaseInfo,
    progress: Progress,
    poll_s: float,
) -> float:
    """Follow the solver's log until it exits; return the last iteration. Kills the solver and
    raises FloeflowError on a NaN or a blow-up."""
    scale = 0.5 * WATER_DENSITY_KG_M3 * info.speed_m_s**2 * info.wetted_surface_m2
    last = 0.0
    checked = 0
    while True:
        done = proc.poll() is not None
        text = log.read_text(errors="replace") if log.exists() else ""
        times = _TIME.findall(text)
        if times:
            last = float(times[-1])
        progress("solve", last, info.iterations)
        reason = None
        if _NAN.search(text, checked):
            reason = "NaN or floating-point exception in the solution"
        else:
            try:
                hist = read_forces(case)
                big = float(abs(hist.pressure_n).max() + abs(hist.viscous_n).max())
                if not math.isfinite(big) or big > BLOW_UP_FACTOR * scale:
                    reason = (
                        f"hull force {big:.3g} N is beyond {BLOW_UP_FACTOR:g} x 0.5 rho U^2 S "
                        f"= {BLOW_UP_FACTOR * scale:.3g} N (a Courant blow-up)"
                    )
            except FloeflowError:
                pass
        checked = max(0, len(text) - 200)
        if reason is not None:
            if not done:
                proc.kill()
                proc.wait()
            raise FloeflowError(
                f"the OpenFOAM run diverged at iteration {last:g}: {reason}; see {log}. "
                "Check the mesh quality in log.checkMesh, lower maxCo in system/fvSolution, or "
                "refine the mesh at the hull."
            )
        if done:
            if proc.returncode != 0:
                raise FloeflowError(
                    f"the OpenFOAM solver failed (exit status {proc.returncode}): "
                    f"{last_error(log)}; see {log}."
                )
            return last
        time.sleep(poll_s)


def run_case(
    case_dir: str | Path,
    *,
    processes: int = 1,
    progress: Progress | None = None,
    nice: int = 0,
    poll_s: float = 1.0,
    foam: OpenFoam | None = None,
) -> RunResult:
    """Mesh, initialise and solve ``case_dir``; continue from its latest iteration if it ran.

    Parameters
    ----------
    case_dir : path
        A case written by `prepare_case`.
    processes : int
        MPI processes (decomposePar + mpirun when > 1; default 1, serial).
    progress : callable, optional
        progress(stage, done, total), called about every ``poll_s`` seconds.
    nice : int
        Niceness of the OpenFOAM processes (0: as the caller).
    foam : OpenFoam, optional
        The installation (default `OpenFoam.find`).

    Raises
    ------
    FloeflowError
        OpenFOAM missing, a failing utility, checkMesh failing, a diverging solution; each
        names the log file.
    """
    t0 = time.perf_counter()
    case = Path(case_dir)
    info = CfdCaseInfo.read(case)
    if processes < 1:
        raise FloeflowError(f"--np must be >= 1, got {processes}.")
    solver = "interFoam" if info.kind == "waves" else "simpleFoam"
    foam = foam or OpenFoam.find(solver)
    report = progress or (lambda stage, done, total: None)
    if not (case / MESH_DONE).exists():
        _mesh(foam, case, info, report, nice)
        _initialise(foam, case, info, nice)
    elif not (case / "0" / "U").exists():
        _initialise(foam, case, info, nice)
    log = case / f"log.{solver}"
    if log.exists() and time_dirs(case)[-1:] != [0.0]:
        # a continued run: keep the earlier log beside the new one
        log.rename(case / f"log.{solver}.{int(time.time())}")
    if processes > 1:
        proc_dirs = sorted(case.glob("processor*"))
        if len(proc_dirs) != processes:
            for p in proc_dirs:
                shutil.rmtree(p)
            from floeflow.cfd.dictionaries import write_dictionary
            from floeflow.cfd.prepare import decomposition

            write_dictionary(case / "system" / "decomposeParDict", decomposition(processes))
            foam.run(["decomposePar", "-latestTime"], case, case / "log.decomposePar", nice=nice)
        mpi = ["mpirun", "--oversubscribe", "-np", str(processes)]
        if hasattr(os, "geteuid") and os.geteuid() == 0:
            mpi.append("--allow-run-as-root")  # containers run as root; Open MPI refuses it
        args = [*mpi, solver, "-parallel"]
    else:
        args = [solver]
    command = foam._shell(" ".join(([f"nice -n {nice}"] if nice else []) + args))
    with open(log, "wb") as out:
        proc = subprocess.Popen(command, cwd=case, stdout=out, stderr=subprocess.STDOUT)
        try:
            last = _watch(proc, log, case, info, report, poll_s)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    if processes > 1:
        foam.run(["reconstructPar", "-latestTime"], case, case / "log.reconstructPar", nice=nice)
    forces = read_forces(case)
    window = max(10, min(200, info.iterations // 10))
    return RunResult(
        forces=forces,
        convergence=check_convergence(forces, window=window),
        last_iteration=last,
        wall_s=time.perf_counter() - t0,
    )
