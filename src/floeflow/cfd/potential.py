"""Two checks that a mesh and an OpenFOAM build can carry a VOF run, before interFoam is started.

- `potential_flow_gate`: potentialFoam on the case's own mesh. The potential flow past a ship
  hull exceeds the ship speed U only by a fraction of it (thin-ship theory: the perturbation
  velocity is of order B / L times U), so a cell velocity of several U marks cells whose
  velocity, reconstructed from the face fluxes, is wrong; interFoam reconstructs its velocity
  in the same way (``fvc::reconstruct``) and blows up in those cells within a few iterations.
- `reconstruction_check`: the uniform stream through a sheared box of identical
  parallelepiped cells. Its face fluxes are uniform, so any working build reconstructs the
  stream exactly; OpenFOAM v1912 as packaged by Debian 12 (``1912.200626-1+b1``, built with
  GCC 12) does not: it returns cross-stream velocities of several times the stream on
  non-orthogonal cells, while orthogonal (castellated) cells come out right. That build cannot
  run interFoam on a snapped mesh. (Loop vectorisation by GCC 11 and 12 is a reported cause of
  wrong OpenFOAM results: EasyBuild issue #20927 and pull request #15495, which build OpenFOAM
  with ``-fno-tree-vectorize``.)
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from floeflow.cfd.dictionaries import set_entry, write_dictionary
from floeflow.errors import FloeflowError

if TYPE_CHECKING:
    from floeflow.cfd.environment import OpenFoam
    from floeflow.cfd.prepare import CfdCaseInfo

POTENTIAL_SPEED_LIMIT = 5.0
"""Largest potential-flow cell speed allowed, in ship speeds U [-]. Thin-ship theory bounds the
perturbation by O(B / L) U near the hull; the coarse CI-sized castellated mesh reaches 2.2 U, at
the domain's top corner where the stream leaves through the atmosphere patch."""

RECONSTRUCTION_TOLERANCE = 0.01
"""Largest error of the reconstructed uniform stream, in stream speeds [-]; a working build
gets the sheared box's stream to the flux solution's accuracy (about 3e-4)."""

BROKEN_BUILD_HINT = (
    "this OpenFOAM build reconstructs cell velocities wrongly on non-orthogonal cells (a "
    "uniform stream through a sheared box comes back with cross-stream velocities of "
    "{error:.3g} times the stream; see {log}). Debian 12's openfoam 1912.200626-1+b1 does "
    "this. Use another OpenFOAM build (one compiled with -fno-tree-vectorize, or a newer "
    "release), or keep the mesh castellated (`floeflow cfd prepare --castellated`)"
)


@dataclass(frozen=True, kw_only=True)
class PotentialFlowCheck:
    """The potential flow on a case's mesh.

    Attributes
    ----------
    max_speed_m_s : the largest cell speed [m/s].
    ratio : max_speed_m_s / U [-].
    bad_cells : cells faster than POTENTIAL_SPEED_LIMIT x U.
    worst_centre_m : centre (x, y, z) of the fastest cell [m].
    log : the potentialFoam log.
    """

    max_speed_m_s: float
    ratio: float
    bad_cells: int
    worst_centre_m: tuple[float, float, float]
    log: Path


def potential_verdict(
    velocity_m_s: NDArray[np.float64],
    centres_m: NDArray[np.float64],
    speed_m_s: float,
    log: Path,
    *,
    limit: float = POTENTIAL_SPEED_LIMIT,
) -> PotentialFlowCheck:
    """Summarise the potential flow ``velocity_m_s`` (n_cells, 3) [m/s] at ``centres_m``
    (n_cells, 3) [m] for ship speed ``speed_m_s``; `PotentialFlowCheck.bad_cells` counts the
    cells faster than ``limit`` x U."""
    speed = np.linalg.norm(np.asarray(velocity_m_s, dtype=float), axis=1)
    if speed.size == 0 or not np.all(np.isfinite(speed)):
        raise FloeflowError(f"the potential flow has no cells or NaN velocities; see {log}.")
    k = int(np.argmax(speed))
    c = np.asarray(centres_m, dtype=float)[k]
    return PotentialFlowCheck(
        max_speed_m_s=float(speed[k]),
        ratio=float(speed[k] / speed_m_s),
        bad_cells=int(np.count_nonzero(speed > limit * speed_m_s)),
        worst_centre_m=(float(c[0]), float(c[1]), float(c[2])),
        log=log,
    )


def _read_vectors(path: Path) -> NDArray[np.float64]:
    from foamlib import FoamFieldFile

    values = np.asarray(FoamFieldFile(path).internal_field, dtype=float)
    return values.reshape(-1, 3)


def potential_flow(
    foam: OpenFoam, case: Path, info: CfdCaseInfo, *, nice: int = 0
) -> PotentialFlowCheck:
    """Run potentialFoam on the meshed ``case`` (in its ``0/``, which `run_case` then rewrites
    from ``0.orig``) and summarise the flow. The outlet velocity is zeroGradient for this solve
    (outletPhaseMeanVelocity needs alpha.water)."""
    zero = case / "0"
    if zero.exists():
        shutil.rmtree(zero)
    shutil.copytree(case / "0.orig", zero)
    set_entry(zero / "U", ("boundaryField", "outlet"), {"type": "zeroGradient"})
    pressure = "p_rgh" if info.kind == "waves" else "p"
    log = case / "log.potentialFoam"
    foam.run(["potentialFoam", "-pName", pressure], case, log, nice=nice)
    foam.run(
        ["postProcess", "-func", "writeCellCentres", "-time", "0"],
        case,
        case / "log.writeCellCentres",
        nice=nice,
    )
    return potential_verdict(
        _read_vectors(zero / "U"), _read_vectors(zero / "C"), info.speed_m_s, log
    )


@dataclass(frozen=True, kw_only=True)
class ReconstructionCheck:
    """The uniform stream through the sheared box.

    Attributes
    ----------
    flux_error : largest |phi - U0 . S| / (|U0| |S|) over the internal faces [-].
    velocity_error : largest |U - U0| / |U0| over the cells [-].
    log : the potentialFoam log.
    """

    flux_error: float
    velocity_error: float
    log: Path

    @property
    def ok(self) -> bool:
        """True when the build reconstructs the stream within RECONSTRUCTION_TOLERANCE."""
        return self.velocity_error <= RECONSTRUCTION_TOLERANCE


SHEAR_BOX_M = (
    (0.0, 0.0, 0.0),
    (1.0, 0.0, 0.0),
    (1.4, 1.0, 0.0),
    (0.4, 1.0, 0.0),
    (0.3, 0.0, 1.0),
    (1.3, 0.0, 1.0),
    (1.7, 1.0, 1.0),
    (0.7, 1.0, 1.0),
)
"""The box's corners [m]: its y and z faces contain the x axis (slip walls along the stream),
its x faces lean by 22 and 17 deg, so every cell is the same non-orthogonal parallelepiped."""


def _face_areas(points: NDArray[np.float64], faces: list[list[int]]) -> NDArray[np.float64]:
    """Area vectors [m^2] of polygon faces (triangles about the vertex mean, as OpenFOAM)."""
    out = np.zeros((len(faces), 3))
    for i, f in enumerate(faces):
        p = points[f]
        c = p.mean(axis=0)
        out[i] = 0.5 * np.cross(p - c, np.roll(p, -1, axis=0) - c).sum(axis=0)
    return out


def reconstruction_check(foam: OpenFoam, folder: Path, *, nice: int = 0) -> ReconstructionCheck:
    """Run the uniform stream U0 = (-1, 0, 0) m/s through the sheared box (5 x 5 x 5 cells) in
    ``folder`` (created) with potentialFoam and compare its flux and velocity with U0."""
    from foamlib import FoamFile

    folder = Path(folder)
    if folder.exists():
        shutil.rmtree(folder)
    system = folder / "system"
    stream = [-1.0, 0.0, 0.0]
    write_dictionary(
        system / "controlDict",
        {
            "application": "potentialFoam",
            "startFrom": "startTime",
            "startTime": 0,
            "stopAt": "endTime",
            "endTime": 1,
            "deltaT": 1,
            "writeControl": "timeStep",
            "writeInterval": 1,
            "writeFormat": "ascii",
            "writePrecision": 12,
        },
    )
    write_dictionary(
        system / "blockMeshDict",
        {
            "scale": 1,
            "vertices": [list(v) for v in SHEAR_BOX_M],
            "blocks": ["hex", list(range(8)), [5, 5, 5], "simpleGrading", [1, 1, 1]],
            "edges": [],
            "boundary": [
                ("inlet", {"type": "patch", "faces": [[1, 2, 6, 5]]}),
                ("outlet", {"type": "patch", "faces": [[0, 4, 7, 3]]}),
                (
                    "walls",
                    {
                        "type": "wall",
                        "faces": [[0, 1, 5, 4], [3, 7, 6, 2], [0, 3, 2, 1], [4, 5, 6, 7]],
                    },
                ),
            ],
            "mergePatchPairs": [],
        },
    )
    write_dictionary(
        system / "fvSchemes",
        {
            "ddtSchemes": {"default": "steadyState"},
            "gradSchemes": {"default": "Gauss linear"},
            "divSchemes": {"default": "none"},
            "laplacianSchemes": {"default": "Gauss linear limited 0.5"},
            "interpolationSchemes": {"default": "linear"},
            "snGradSchemes": {"default": "limited 0.5"},
        },
    )
    write_dictionary(
        system / "fvSolution",
        {
            "solvers": {
                "Phi": {"solver": "GAMG", "smoother": "DIC", "tolerance": 1e-6, "relTol": 0.01}
            },
            "potentialFlow": {"nNonOrthogonalCorrectors": 3},
        },
    )
    from foamlib import DimensionSet

    write_dictionary(
        folder / "0" / "U",
        {
            "dimensions": DimensionSet(length=1, time=-1),
            "internalField": np.array(stream),
            "boundaryField": {
                "inlet": {"type": "fixedValue", "value": np.array(stream)},
                "outlet": {"type": "zeroGradient"},
                "walls": {"type": "slip"},
            },
        },
        foam_class="volVectorField",
        field=True,
    )
    write_dictionary(
        folder / "0" / "p",
        {
            "dimensions": DimensionSet(length=2, time=-2),
            "internalField": 0.0,
            "boundaryField": {
                "inlet": {"type": "zeroGradient"},
                "outlet": {"type": "fixedValue", "value": 0.0},
                "walls": {"type": "zeroGradient"},
            },
        },
        foam_class="volScalarField",
        field=True,
    )
    foam.run(["blockMesh"], folder, folder / "log.blockMesh", nice=nice)
    log = folder / "log.potentialFoam"
    foam.run(["potentialFoam", "-writephi"], folder, log, nice=nice)
    mesh = folder / "constant" / "polyMesh"
    points = np.asarray(FoamFile(mesh / "points")[None], dtype=float)
    face_lists: Any = FoamFile(mesh / "faces")[None]
    faces = [[int(v) for v in f] for f in face_lists]
    n_internal = np.asarray(FoamFile(mesh / "neighbour")[None]).size
    areas = _face_areas(points, faces[:n_internal])
    from foamlib import FoamFieldFile

    phi = np.asarray(FoamFieldFile(folder / "0" / "phi").internal_field, dtype=float)
    u0 = np.array(stream)
    flux_error = np.abs(phi - areas @ u0) / np.linalg.norm(areas, axis=1)
    u = _read_vectors(folder / "0" / "U")
    return ReconstructionCheck(
        flux_error=float(flux_error.max()),
        velocity_error=float(np.linalg.norm(u - u0, axis=1).max()),
        log=log,
    )


def potential_flow_gate(
    foam: OpenFoam, case: Path, info: CfdCaseInfo, *, nice: int = 0
) -> PotentialFlowCheck:
    """`potential_flow` on ``case``; FloeflowError when a cell is faster than
    POTENTIAL_SPEED_LIMIT x U, naming the log, the cells and (via `reconstruction_check`)
    whether the OpenFOAM build or the mesh is at fault."""
    check = potential_flow(foam, case, info, nice=nice)
    if check.bad_cells == 0:
        return check
    build = reconstruction_check(foam, case / "reconstructionCheck", nice=nice)
    x, y, z = check.worst_centre_m
    where = (
        f"the potential flow on the mesh of {case} reaches {check.max_speed_m_s:.3g} m/s = "
        f"{check.ratio:.3g} U at ({x:.3f}, {y:.3f}, {z:.3f}) m, with {check.bad_cells} cells "
        f"above {POTENTIAL_SPEED_LIMIT:g} U (see {check.log})"
    )
    if not build.ok:
        cause = BROKEN_BUILD_HINT.format(error=build.velocity_error, log=build.log)
        raise FloeflowError(f"{where}: {cause}.")
    raise FloeflowError(
        f"{where}: the mesh has cells whose velocity cannot be reconstructed from their "
        "face fluxes; interFoam would diverge on it. Refine at the hull (--hull-level), "
        "or keep the mesh castellated (--castellated)."
    )
