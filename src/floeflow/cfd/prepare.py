"""`prepare_case`: write a complete OpenFOAM case of a floeflow `Case`'s hull, scale and speed.

Two kinds (the case's ``[flow] model``):

- ``waves``: interFoam (VOF, water and air) with local time stepping (``ddtSchemes localEuler``),
  the steady free-surface set-up of OpenFOAM's DTCHull tutorial, kOmegaSST with wall functions.
- ``rigid-lid``: the double body, simpleFoam (water only) with a symmetry plane at the calm
  surface z = 0 (the reference's "without waves" flow).

The mesh: blockMesh background (fine uniform cells in z across the waterline, graded above and
below), refineMesh in x and y only inside the Kelvin wedge behind the bow and in boxes around the
hull, then snappyHexMesh cutting and snapping to the hull; the ``cells`` budget sizes the
background mesh (a quarter of it) and caps snappyHexMesh (maxGlobalCells, 4 x the budget).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from floeflow.cfd.dictionaries import write_dictionary
from floeflow.cfd.layout import KELVIN_HALF_ANGLE_DEG, DomainLayout, layout_domain
from floeflow.constants import (
    AIR_DENSITY_KG_M3,
    AIR_DYNAMIC_VISCOSITY_PA_S,
    GRAVITY_M_S2,
    WATER_DENSITY_KG_M3,
    Water,
)
from floeflow.errors import FloeflowError

if TYPE_CHECKING:
    from floeflow.case import Case
    from floeflow.hull import Hull

CfdKind = Literal["waves", "rigid-lid"]
INFO_FILE = "floeflow_cfd.json"
"""The case's own record (speed, hull, layout), read back by `floeflow cfd run` and import."""

TURBULENCE_INTENSITY = 0.01
"""Inlet turbulence intensity I [-]: k = 1.5 (I U)^2, a calm towing tank (ITTC 7.5-03-02-03,
"Practical guidelines for ship CFD applications", recommends low free-stream turbulence)."""

VISCOSITY_RATIO = 1.0
"""Inlet eddy-viscosity ratio nu_t / nu [-] (omega = k / (nu_t)), same source as above."""


@dataclass(frozen=True, kw_only=True)
class CfdCaseInfo:
    """What floeflow needs to know of a written OpenFOAM case (``floeflow_cfd.json``).

    Attributes
    ----------
    kind : "waves" (interFoam, LTS) or "rigid-lid" (simpleFoam double body).
    speed_m_s, froude : ship speed U [m/s] and Fr [-].
    lpp_m, beam_m, draught_m, x_stern_m, x_bow_m : hull sizes and waterline ends [m].
    wetted_surface_m2 : wetted surface of the whole hull [m^2].
    iterations : pseudo-time (LTS) or SIMPLE iterations to run.
    cells : the mesh budget.
    half_domain : True: y >= 0 only, forces doubled on import.
    sample_depth_m : depth of the sub-surface sampling plane [m] (floe draft).
    layout : the DomainLayout as a dict.
    refinement : the topoSet dictionaries of the refineMesh stages, in order.
    """

    kind: CfdKind
    speed_m_s: float
    froude: float
    lpp_m: float
    beam_m: float
    draught_m: float
    x_stern_m: float
    x_bow_m: float
    wetted_surface_m2: float
    iterations: int
    cells: int
    sample_depth_m: float
    layout: dict[str, Any]
    refinement: list[str]
    half_domain: bool = True

    def write(self, case_dir: Path) -> Path:
        """Write ``floeflow_cfd.json`` into ``case_dir``."""
        p = case_dir / INFO_FILE
        p.write_text(json.dumps(asdict(self), indent=2))
        return p

    @classmethod
    def read(cls, case_dir: Path) -> CfdCaseInfo:
        """Read ``floeflow_cfd.json``; FloeflowError if ``case_dir`` is not a floeflow case."""
        p = Path(case_dir) / INFO_FILE
        if not p.is_file():
            raise FloeflowError(
                f"{case_dir} is not an OpenFOAM case written by `floeflow cfd prepare` "
                f"(no {INFO_FILE}); prepare it first."
            )
        return cls(**json.loads(p.read_text()))


def hull_stl(hull: Hull, path: Path) -> Path:
    """Write the hull surface as an ASCII STL solid named ``hull`` (the snappyHexMesh patch).

    Raises FloeflowError when the surface is not closed (snappyHexMesh needs an inside).
    """
    from floeflow.hull.mesh_io import check_closed

    mesh = hull.mesh
    check_closed(mesh, what=f"hull {hull.name!r} for snappyHexMesh")
    path.parent.mkdir(parents=True, exist_ok=True)
    text = str(mesh.export(file_type="stl_ascii"))
    if not text.startswith("solid hull"):
        text = "solid hull" + text[len("solid") :]
    path.write_text(text)
    return path


def wedge_stl(
    layout: DomainLayout, x_bow_m: float, beam_m: float, band_m: float, path: Path
) -> Path:
    """A closed prism over the Kelvin wedge behind the bow (half-angle 19.47 deg + 5 deg),
    from z = -band to +band [m]: the snappyHexMesh refinement region of the ship waves."""
    import trimesh

    angle = math.radians(KELVIN_HALF_ANGLE_DEG + 5.0)
    x_end = layout.x_min - 1.0
    half = 0.5 * beam_m + (x_bow_m - x_end) * math.tan(angle)
    x_tip = x_bow_m + 0.25 * beam_m
    poly = np.array([[x_tip, -0.5 * beam_m], [x_tip, 0.5 * beam_m], [x_end, half], [x_end, -half]])
    corners = np.array([[px, py, pz] for pz in (-band_m, band_m) for px, py in poly])
    prism = trimesh.Trimesh(vertices=corners).convex_hull
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(str(prism.export(file_type="stl_ascii")))
    return path


def _boundary_patches(layout: DomainLayout, free_surface: bool) -> list[Any]:
    """blockMesh boundary list for the z-stacked blocks (vertex numbering as in `_vertices`)."""
    nb = len(layout.z_runs)

    def v(i: int, level: int) -> int:
        return 4 * level + i

    inlet, outlet, side, centre = [], [], [], []
    for b in range(nb):
        lo, hi = b, b + 1
        inlet.append([v(1, lo), v(2, lo), v(2, hi), v(1, hi)])
        outlet.append([v(0, lo), v(0, hi), v(3, hi), v(3, lo)])
        side.append([v(3, lo), v(3, hi), v(2, hi), v(2, lo)])
        centre.append([v(0, lo), v(1, lo), v(1, hi), v(0, hi)])
    top = [[v(0, nb), v(1, nb), v(2, nb), v(3, nb)]]
    bottom = [[v(0, 0), v(3, 0), v(2, 0), v(1, 0)]]
    return [
        ("inlet", {"type": "patch", "faces": inlet}),
        ("outlet", {"type": "patch", "faces": outlet}),
        ("side", {"type": "symmetryPlane", "faces": side}),
        ("centreplane", {"type": "symmetryPlane", "faces": centre}),
        ("bottom", {"type": "symmetryPlane", "faces": bottom}),
        (
            "atmosphere" if free_surface else "calmSurface",
            {
                "type": "patch" if free_surface else "symmetryPlane",
                "faces": top,
            },
        ),
    ]


def _block_mesh(layout: DomainLayout, free_surface: bool) -> dict[str, Any]:
    levels = [layout.z_runs[0].z0] + [r.z1 for r in layout.z_runs]
    vertices = []
    for z in levels:
        for x, y in (
            (layout.x_min, 0.0),
            (layout.x_max, 0.0),
            (layout.x_max, layout.y_max),
            (layout.x_min, layout.y_max),
        ):
            vertices.append([x, y, z])
    blocks: list[Any] = []
    for b, r in enumerate(layout.z_runs):
        blocks += [
            "hex",
            [4 * b + i for i in range(4)] + [4 * (b + 1) + i for i in range(4)],
            [layout.nx, layout.ny, r.cells],
            "simpleGrading",
            [1, 1, r.grading],
        ]
    return {
        "scale": 1,
        "vertices": vertices,
        "blocks": blocks,
        "edges": [],
        "boundary": _boundary_patches(layout, free_surface),
        "mergePatchPairs": [],
    }


MESH_QUALITY: dict[str, Any] = {
    "maxNonOrtho": 65,
    "maxBoundarySkewness": 20,
    "maxInternalSkewness": 4,
    "maxConcave": 80,
    "minVol": 1e-13,
    "minTetQuality": 1e-15,
    "minArea": -1,
    "minTwist": 0.02,
    "minDeterminant": 0.001,
    "minFaceWeight": 0.05,
    "minVolRatio": 0.01,
    "minTriangleTwist": -1,
    "nSmoothScale": 4,
    "errorReduction": 0.75,
}
"""snappyHexMesh quality limits: OpenFOAM v1912's etc/caseDicts/meshQualityDict values."""


def _snappy(layout: DomainLayout, cells: int, hull_level: int, snap: bool) -> dict[str, Any]:
    loc = [
        layout.x_min + 0.1234 * (layout.x_max - layout.x_min),
        0.7321 * layout.y_max,
        0.4123 * layout.z_min,
    ]
    return {
        "castellatedMesh": True,
        "snap": snap,
        "addLayers": False,
        "geometry": {
            "hull.stl": {"type": "triSurfaceMesh", "name": "hull", "patchInfo": {"type": "wall"}},
        },
        "castellatedMeshControls": {
            "maxLocalCells": 4 * int(cells),
            "maxGlobalCells": 4 * int(cells),
            "minRefinementCells": -1,  # no dangling-cell pass on refineMesh cells
            "nCellsBetweenLevels": 3,
            "features": [],
            "refinementSurfaces": {"hull": {"level": [hull_level, hull_level]}},
            "resolveFeatureAngle": 45,
            "refinementRegions": {},
            "locationInMesh": loc,
            "allowFreeStandingZoneFaces": True,
        },
        "snapControls": {
            "nSmoothPatch": 3,
            "tolerance": 2.0,
            "nSolveIter": 50,
            "nRelaxIter": 5,
            "nFeatureSnapIter": 0,
            "implicitFeatureSnap": True,
        },
        "addLayersControls": {
            "relativeSizes": True,
            "layers": {},
            "expansionRatio": 1.3,
            "finalLayerThickness": 0.5,
            "minThickness": 0.1,
            "nGrow": 0,
            "featureAngle": 60,
            "nRelaxIter": 5,
            "nSmoothSurfaceNormals": 1,
            "nSmoothNormals": 3,
            "nSmoothThickness": 10,
            "maxFaceThicknessRatio": 0.5,
            "maxThicknessToMedialRatio": 0.3,
            "minMedialAxisAngle": 90,
            "nBufferCellsNoExtrude": 0,
            "nLayerIter": 50,
        },
        "meshQualityControls": MESH_QUALITY,
        "mergeTolerance": 1e-6,
    }


def refinement_stages(
    layout: DomainLayout,
    *,
    x_stern_m: float,
    x_bow_m: float,
    beam_m: float,
    draught_m: float,
    band_m: float,
    wedge_level: int,
    hull_level: int,
    free_surface: bool,
) -> list[tuple[str, dict[str, Any]]]:
    """topoSet dictionaries of the horizontal (x, y only) refinement stages, in order.

    Refining in x and y only (refineMesh with directions tan1 tan2, as the DTCHull tutorial)
    keeps the thin free-surface cells thin without making them needle-shaped: first the Kelvin
    wedge (``wedge_level`` times), then a box around the hull (``hull_level`` more times).
    """
    top = band_m if free_surface else 0.0
    stages: list[tuple[str, dict[str, Any]]] = []
    outside = [layout.x_max - 0.01, layout.y_max - 0.01, layout.z_min + 0.01]
    for i in range(wedge_level):
        stages.append(
            (
                f"topoSetDict.wedge{i}",
                {
                    "actions": [
                        {
                            "name": "refine",
                            "type": "cellSet",
                            "action": "new",
                            "source": "surfaceToCell",
                            "sourceInfo": {
                                "file": '"constant/triSurface/wedge.stl"',
                                "outsidePoints": [outside],
                                "includeCut": True,
                                "includeInside": True,
                                "includeOutside": False,
                                "nearDistance": -1,
                                "curvature": -100,
                            },
                        }
                    ]
                },
            )
        )
    for i in range(hull_level):
        grow = 0.5**i
        box = (
            [
                x_stern_m - 0.15 * grow * (x_bow_m - x_stern_m),
                -1.0,
                -(1.0 + grow) * draught_m - band_m,
            ],
            [
                x_bow_m + 0.1 * grow * (x_bow_m - x_stern_m),
                (0.5 + 0.5 * grow) * beam_m + band_m,
                top + 0.5 * band_m,
            ],
        )
        stages.append(
            (
                f"topoSetDict.hull{i}",
                {
                    "actions": [
                        {
                            "name": "refine",
                            "type": "cellSet",
                            "action": "new",
                            "source": "boxToCell",
                            "sourceInfo": {"box": box},
                        }
                    ]
                },
            )
        )
    return stages


REFINE_XY: dict[str, Any] = {
    "set": "refine",
    "coordinateSystem": "global",
    "globalCoeffs": {"tan1": [1, 0, 0], "tan2": [0, 1, 0]},
    "directions": ["tan1", "tan2"],
    "useHexTopology": True,
    "geometricCut": False,
    "writeMesh": False,
}
"""refineMeshDict: split the cells of set ``refine`` in x and y only."""


def decomposition(processes: int) -> dict[str, Any]:
    """decomposeParDict: ``processes`` slabs along x (method simple; Debian's OpenFOAM ships
    scotch as a stub, and the ship's flow is mostly along x)."""
    return {
        "numberOfSubdomains": int(processes),
        "method": "simple",
        "coeffs": {"n": [int(processes), 1, 1]},
        "simpleCoeffs": {"n": [int(processes), 1, 1], "delta": 0.001},
    }


def _functions(info_depth_m: float, kind: CfdKind) -> dict[str, Any]:
    """Function objects: hull forces every iteration; surface samples at every write."""
    fields = ["U", "p_rgh", "p", "alpha.water"] if kind == "waves" else ["U", "p"]
    planes: dict[str, Any] = {
        "below": {
            "type": "cuttingPlane",
            "planeType": "pointAndNormal",
            "pointAndNormalDict": {"point": [0.0, 0.0, -info_depth_m], "normal": [0, 0, 1]},
            "interpolate": True,
        }
    }
    if kind == "waves":
        planes["freeSurface"] = {
            "type": "isoSurfaceCell",
            "isoField": "alpha.water",
            "isoValue": 0.5,
            "interpolate": True,
            "regularise": True,
        }
    else:
        planes["surface"] = {"type": "patch", "patches": ["calmSurface"], "interpolate": True}
    return {
        "forces": {
            "type": "forces",
            "libs": ['"libforces.so"'],
            "patches": ["hull"],
            "rho": "rho" if kind == "waves" else "rhoInf",
            "rhoInf": WATER_DENSITY_KG_M3,
            "log": True,
            "writeControl": "timeStep",
            "writeInterval": 1,
            "CofR": [0.0, 0.0, 0.0],
        },
        "surfaces": {
            "type": "surfaces",
            "libs": ['"libsampling.so"'],
            "writeControl": "writeTime",
            "surfaceFormat": "raw",
            "fields": fields,
            "interpolationScheme": "cellPoint",
            "surfaces": planes,
        },
    }


def _control(kind: CfdKind, iterations: int, write_every: int, depth_m: float) -> dict[str, Any]:
    return {
        "application": "interFoam" if kind == "waves" else "simpleFoam",
        "startFrom": "latestTime",
        "startTime": 0,
        "stopAt": "endTime",
        "endTime": int(iterations),
        "deltaT": 1,
        "writeControl": "timeStep",
        "writeInterval": int(write_every),
        "purgeWrite": 2,
        "writeFormat": "ascii",
        "writePrecision": 8,
        "writeCompression": False,
        "timeFormat": "general",
        "timePrecision": 6,
        "runTimeModifiable": True,
        "functions": _functions(depth_m, kind),
    }


def _schemes(kind: CfdKind) -> dict[str, Any]:
    div: dict[str, Any] = {
        "default": "none",
        "div(phi,k)": "bounded Gauss upwind" if kind == "rigid-lid" else "Gauss upwind",
        "div(phi,omega)": "bounded Gauss upwind" if kind == "rigid-lid" else "Gauss upwind",
        "div((nuEff*dev2(T(grad(U)))))": "Gauss linear",
    }
    if kind == "waves":
        div.update(
            {
                "div(rhoPhi,U)": "Gauss linearUpwind grad(U)",
                "div(phi,alpha)": "Gauss vanLeer",
                "div(phirb,alpha)": "Gauss linear",
                "div(((rho*nuEff)*dev2(T(grad(U)))))": "Gauss linear",
            }
        )
    else:
        div["div(phi,U)"] = "bounded Gauss linearUpwind grad(U)"
    return {
        "ddtSchemes": {"default": "localEuler" if kind == "waves" else "steadyState"},
        "gradSchemes": {"default": "Gauss linear", "grad(U)": "cellLimited Gauss linear 1"},
        "divSchemes": div,
        "laplacianSchemes": {"default": "Gauss linear limited 0.5"},
        "interpolationSchemes": {"default": "linear"},
        "snGradSchemes": {"default": "limited 0.5"},
        "wallDist": {"method": "meshWave"},
    }


PHI_SOLVER: dict[str, Any] = {
    "solver": "GAMG",
    "smoother": "DIC",
    "tolerance": 1e-6,
    "relTol": 0.01,
}
"""Solver of the velocity potential Phi (potentialFoam, the mesh gate of `floeflow cfd run`)."""

POTENTIAL_FLOW: dict[str, Any] = {"nNonOrthogonalCorrectors": 3}
"""potentialFoam's non-orthogonal correctors."""


def _solution(kind: CfdKind) -> dict[str, Any]:
    smooth = {
        "solver": "smoothSolver",
        "smoother": "symGaussSeidel",
        "nSweeps": 1,
        "tolerance": 1e-7,
        "relTol": 0.1,
        "minIter": 1,
    }
    if kind == "waves":
        return {
            "solvers": {
                '"alpha.water.*"': {
                    "nAlphaCorr": 2,
                    "nAlphaSubCycles": 1,
                    "cAlpha": 1,
                    "icAlpha": 0,
                    "MULESCorr": True,
                    "nLimiterIter": 10,
                    "alphaApplyPrevCorr": True,
                    "solver": "smoothSolver",
                    "smoother": "symGaussSeidel",
                    "tolerance": 1e-8,
                    "relTol": 0,
                    "minIter": 1,
                },
                '"pcorr.*"': {
                    "solver": "GAMG",
                    "smoother": "GaussSeidel",
                    "tolerance": 1e-5,
                    "relTol": 0,
                },
                "p_rgh": {"solver": "GAMG", "smoother": "DIC", "tolerance": 1e-7, "relTol": 0.01},
                "Phi": PHI_SOLVER,
                "p_rghFinal": {"solver": "GAMG", "smoother": "DIC", "tolerance": 1e-7, "relTol": 0},
                '"(U|k|omega).*"': smooth,
            },
            "PIMPLE": {
                "momentumPredictor": False,
                "nOuterCorrectors": 1,
                "nCorrectors": 2,
                "nNonOrthogonalCorrectors": 0,
                "maxCo": 5,
                "maxAlphaCo": 2,
                "rDeltaTSmoothingCoeff": 0.05,
                "rDeltaTDampingCoeff": 0.5,
                "nAlphaSpreadIter": 0,
                "nAlphaSweepIter": 0,
                "maxDeltaT": 1,
            },
            "relaxationFactors": {"equations": {'".*"': 1}},
            "potentialFlow": POTENTIAL_FLOW,
        }
    return {
        "solvers": {
            "p": {"solver": "GAMG", "smoother": "GaussSeidel", "tolerance": 1e-7, "relTol": 0.05},
            '"(U|k|omega)"': smooth,
            "Phi": PHI_SOLVER,
        },
        "potentialFlow": POTENTIAL_FLOW,
        "SIMPLE": {
            "nNonOrthogonalCorrectors": 0,
            "consistent": True,
            "residualControl": {"p": 1e-5, "U": 1e-6, '"(k|omega)"': 1e-6},
        },
        "relaxationFactors": {"fields": {"p": 0.3}, "equations": {"U": 0.7, '"(k|omega)"': 0.7}},
    }


SYMMETRY = ("side", "centreplane", "bottom")


def _field(
    dimensions: list[int], internal: Any, patches: dict[str, Any], symmetric: tuple[str, ...]
) -> dict[str, Any]:
    from foamlib import DimensionSet

    names = ("mass", "length", "time", "temperature", "moles", "current", "luminous_intensity")
    boundary = {name: {"type": "symmetryPlane"} for name in symmetric}
    boundary.update(patches)
    return {
        "dimensions": DimensionSet(**dict(zip(names, dimensions, strict=True))),
        "internalField": internal,
        "boundaryField": boundary,
    }


def _fields(kind: CfdKind, speed_m_s: float, nu_m2_s: float) -> dict[str, tuple[str, Any]]:
    """The 0/ fields: name -> (OpenFOAM class, entries)."""
    u_in = np.array([-speed_m_s, 0.0, 0.0])
    k_in = 1.5 * (TURBULENCE_INTENSITY * speed_m_s) ** 2
    omega_in = k_in / (VISCOSITY_RATIO * nu_m2_s)
    nut_in = k_in / omega_in
    sym = SYMMETRY if kind == "waves" else (*SYMMETRY, "calmSurface")
    top = "atmosphere"
    if kind == "waves":
        u_out = {
            "type": "outletPhaseMeanVelocity",
            "alpha": "alpha.water",
            "Umean": speed_m_s,
            "value": u_in,
        }
    else:
        u_out = {"type": "inletOutlet", "inletValue": np.zeros(3), "value": u_in}

    def inlet_outlet(value: float) -> dict[str, Any]:
        return {"type": "inletOutlet", "inletValue": value, "value": value}

    turb: dict[str, Any] = {
        "k": ([0, 2, -2, 0, 0, 0, 0], k_in, {"type": "kqRWallFunction", "value": k_in}),
        "omega": (
            [0, 0, -1, 0, 0, 0, 0],
            omega_in,
            {"type": "omegaWallFunction", "value": omega_in},
        ),
        "nut": ([0, 2, -1, 0, 0, 0, 0], nut_in, {"type": "nutkWallFunction", "value": nut_in}),
    }
    out: dict[str, tuple[str, Any]] = {}
    for name, (dims, value, wall) in turb.items():
        patches = {"inlet": {"type": "fixedValue", "value": value}, "hull": wall}
        if name == "nut":
            patches["inlet"] = {"type": "calculated", "value": value}
            patches["outlet"] = {"type": "calculated", "value": value}
            if kind == "waves":
                patches[top] = {"type": "calculated", "value": value}
        else:
            patches["outlet"] = inlet_outlet(value)
            if kind == "waves":
                patches[top] = inlet_outlet(value)
        out[name] = ("volScalarField", _field(dims, value, patches, sym))
    u_patches: dict[str, Any] = {
        "inlet": {"type": "fixedValue", "value": u_in},
        "outlet": u_out,
        "hull": {"type": "noSlip"},
    }
    if kind == "waves":
        u_patches[top] = {"type": "pressureInletOutletVelocity", "value": np.zeros(3)}
        out["U"] = ("volVectorField", _field([0, 1, -1, 0, 0, 0, 0], u_in, u_patches, sym))
        out["p_rgh"] = (
            "volScalarField",
            _field(
                [1, -1, -2, 0, 0, 0, 0],
                0.0,
                {
                    "inlet": {"type": "fixedFluxPressure", "value": 0.0},
                    "outlet": {"type": "zeroGradient"},
                    top: {"type": "totalPressure", "p0": 0.0},
                    "hull": {"type": "fixedFluxPressure", "value": 0.0},
                },
                sym,
            ),
        )
        out["alpha.water"] = (
            "volScalarField",
            _field(
                [0, 0, 0, 0, 0, 0, 0],
                0.0,
                {
                    "inlet": {"type": "fixedValue", "value": 0.0},
                    "outlet": {
                        "type": "variableHeightFlowRate",
                        "lowerBound": 0,
                        "upperBound": 1,
                        "value": 0.0,
                    },
                    top: inlet_outlet(0.0),
                    "hull": {"type": "zeroGradient"},
                },
                sym,
            ),
        )
    else:
        out["U"] = ("volVectorField", _field([0, 1, -1, 0, 0, 0, 0], u_in, u_patches, sym))
        out["p"] = (
            "volScalarField",
            _field(
                [0, 2, -2, 0, 0, 0, 0],
                0.0,
                {
                    "inlet": {"type": "zeroGradient"},
                    "outlet": {"type": "fixedValue", "value": 0.0},
                    "hull": {"type": "zeroGradient"},
                },
                sym,
            ),
        )
    return out


def _constant(kind: CfdKind, water: Water) -> dict[str, tuple[str, dict[str, Any]]]:
    from foamlib import DimensionSet

    turbulence = {
        "simulationType": "RAS",
        "RAS": {"RASModel": "kOmegaSST", "turbulence": True, "printCoeffs": False},
    }
    files: dict[str, tuple[str, dict[str, Any]]] = {
        "turbulenceProperties": ("dictionary", turbulence)
    }
    nu = water.kinematic_viscosity_m2_s
    if kind == "waves":
        files["transportProperties"] = (
            "dictionary",
            {
                "phases": ["water", "air"],
                "water": {"transportModel": "Newtonian", "nu": nu, "rho": water.density_kg_m3},
                "air": {
                    "transportModel": "Newtonian",
                    "nu": AIR_DYNAMIC_VISCOSITY_PA_S / AIR_DENSITY_KG_M3,
                    "rho": AIR_DENSITY_KG_M3,
                },
                "sigma": 0,
            },
        )
        files["g"] = (
            "uniformDimensionedVectorField",
            {
                "dimensions": DimensionSet(length=1, time=-2),
                "value": [0.0, 0.0, -GRAVITY_M_S2],
            },
        )
        files["hRef"] = (
            "uniformDimensionedScalarField",
            {
                "dimensions": DimensionSet(length=1),
                "value": 0.0,
            },
        )
    else:
        files["transportProperties"] = ("dictionary", {"transportModel": "Newtonian", "nu": nu})
    return files


def prepare_case(
    case: Case,
    out_dir: str | Path,
    *,
    cells: int = 2_000_000,
    iterations: int = 4000,
    surface_cell_m: float | None = None,
    hull_level: int = 2,
    wedge_level: int = 1,
    snappy_level: int = 0,
    snap: bool = True,
    write_every: int = 100,
    processes: int = 1,
    hull: Hull | None = None,
) -> CfdCaseInfo:
    """Write the OpenFOAM case of ``case`` (hull, scale, speed, flow model) into ``out_dir``.

    Parameters
    ----------
    case : Case
        Its ``flow.model`` picks the kind: ``waves`` (interFoam, LTS) or ``rigid-lid``
        (simpleFoam double body); its ice thickness sets the default vertical cell size.
    out_dir : path
        Case folder (created; an existing floeflow case there is overwritten).
    cells : int
        Mesh budget (default 2,000,000; about 50,000 for a CI-sized case).
    iterations : int
        LTS pseudo-time steps (interFoam) or SIMPLE iterations (default 4000, the DTCHull
        tutorial's count).
    surface_cell_m : float, optional
        Vertical cell size across the calm waterline [m]; default a quarter of the floe
        thickness (4 cells per floe thickness, as the reference).
    hull_level, wedge_level : int
        Horizontal (x, y) refinements (each halves the cell) in a box around the hull and
        inside the Kelvin wedge (refineMesh, before snappyHexMesh).
    snappy_level : int
        snappyHexMesh's own (isotropic) refinement level at the hull surface.
    snap : bool
        Snap the castellated mesh onto the hull (default). False keeps the stair-stepped
        castellated hull: robust, but its resistance is that of the steps.
    write_every : int
        Iterations between writes (the restart points of a killed run).
    processes : int
        Subdomains in decomposeParDict (slabs along x).
    hull : Hull, optional
        The hull, if already loaded (default: from ``case.ship``).
    """
    from floeflow.constants import froude_to_speed, speed_to_froude
    from floeflow.flow import check_froude
    from floeflow.run.setup import load_hull

    kind = case.flow.model
    if kind not in ("waves", "rigid-lid"):
        raise FloeflowError(
            f"[flow] model = {kind!r} has no OpenFOAM case; use 'waves' (interFoam) or "
            "'rigid-lid' (double body)."
        )
    if iterations < 1 or write_every < 1:
        raise FloeflowError(
            f"iterations ({iterations}) and write_every ({write_every}) must be >= 1."
        )
    if processes < 1:
        raise FloeflowError(f"processes must be >= 1, got {processes}.")
    hull = hull if hull is not None else load_hull(case)
    from floeflow.hull.mesh_io import check_closed

    check_closed(hull.mesh, what=f"hull {hull.name!r} for snappyHexMesh")
    lpp = float(hull.lpp_m)
    if case.ship.speed is not None:
        speed = float(case.ship.speed)
        froude = check_froude(speed_to_froude(speed, lpp))
    else:
        froude = check_froude(float(case.ship.froude or 0.0))
        speed = froude_to_speed(froude, lpp)
    x_stern, x_bow = (float(v) for v in hull.x_range_m)
    dz = surface_cell_m if surface_cell_m is not None else 0.25 * case.ice.thickness
    free_surface = kind == "waves"
    layout = layout_domain(
        lpp_m=lpp,
        beam_m=float(hull.beam_m),
        draught_m=float(hull.draught_m),
        x_stern_m=x_stern,
        x_bow_m=x_bow,
        speed_m_s=speed,
        cells=cells,
        surface_cell_m=dz,
        free_surface=free_surface,
    )
    band = layout.band_m
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    water = Water()
    tri = out / "constant" / "triSurface"
    hull_stl(hull, tri / "hull.stl")
    wedge_stl(layout, x_bow, float(hull.beam_m), max(band, dz), tri / "wedge.stl")
    depth = min(float(case.ice.thickness), 0.5 * float(hull.draught_m))
    system = out / "system"
    write_dictionary(system / "blockMeshDict", _block_mesh(layout, free_surface))
    write_dictionary(system / "snappyHexMeshDict", _snappy(layout, cells, snappy_level, snap))
    stages = refinement_stages(
        layout,
        x_stern_m=x_stern,
        x_bow_m=x_bow,
        beam_m=float(hull.beam_m),
        draught_m=float(hull.draught_m),
        band_m=max(band, dz),
        wedge_level=wedge_level,
        hull_level=hull_level,
        free_surface=free_surface,
    )
    for name, entries in stages:
        write_dictionary(system / name, entries)
    write_dictionary(system / "refineMeshDict", REFINE_XY)
    write_dictionary(system / "controlDict", _control(kind, iterations, write_every, depth))
    write_dictionary(system / "fvSchemes", _schemes(kind))
    write_dictionary(system / "fvSolution", _solution(kind))
    write_dictionary(system / "decomposeParDict", decomposition(processes))
    if free_surface:
        below = ([-1e6, -1e6, -1e6], [1e6, 1e6, 0.0])
        write_dictionary(
            system / "setFieldsDict",
            {
                "defaultFieldValues": ["volScalarFieldValue", "alpha.water", 0],
                "regions": [
                    "boxToCell",
                    {"box": below, "fieldValues": ["volScalarFieldValue", "alpha.water", 1]},
                    "boxToFace",
                    {"box": below, "fieldValues": ["volScalarFieldValue", "alpha.water", 1]},
                ],
            },
        )
    for name, (cls, entries) in _constant(kind, water).items():
        write_dictionary(out / "constant" / name, entries, foam_class=cls)
    for name, (cls, entries) in _fields(kind, speed, water.kinematic_viscosity_m2_s).items():
        write_dictionary(out / "0.orig" / name, entries, foam_class=cls, field=True)
    (out / "case.foam").touch()
    info = CfdCaseInfo(
        kind=kind,
        speed_m_s=speed,
        froude=froude,
        lpp_m=lpp,
        beam_m=float(hull.beam_m),
        draught_m=float(hull.draught_m),
        x_stern_m=x_stern,
        x_bow_m=x_bow,
        wetted_surface_m2=float(hull.particulars(water).wetted_surface_m2),
        iterations=int(iterations),
        cells=int(cells),
        sample_depth_m=depth,
        layout=asdict(layout),
        refinement=[name for name, _ in stages],
    )
    info.write(out)
    return info
