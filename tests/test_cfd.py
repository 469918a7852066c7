"""The OpenFOAM path without running OpenFOAM: case layout, written dictionaries, force
histories, the imported-flow file and the errors of bad input."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import trimesh

from floeflow.case import Case, case_from_dict
from floeflow.cfd import (
    CfdCaseInfo,
    OpenFoam,
    check_convergence,
    load_flow_netcdf,
    openfoam_flow,
    prepare_case,
    read_forces,
)
from floeflow.cfd.dictionaries import read_entry
from floeflow.cfd.layout import graded_run, layout_domain
from floeflow.errors import FloeflowError
from floeflow.flow import FlowGrid, GriddedFlow
from floeflow.hull import Hull


def test_graded_run_fills_its_span_and_grows_from_the_fine_end() -> None:
    # the geometric series of cell sizes sums to the span, first cell fine, ratio <= 1.2
    r = graded_run(-4.0, -0.1, 0.02, 0.4, fine_at_top=True)
    ratio = r.grading ** (1.0 / (r.cells - 1))  # blockMesh: grading = top cell / bottom cell
    bottom = 3.9 * (1.0 - ratio) / (1.0 - ratio**r.cells)  # the cells sum to the span
    assert ratio < 1.0  # cells shrink towards the top
    assert bottom * ratio ** (r.cells - 1) == pytest.approx(0.02, rel=1e-9)
    assert bottom == pytest.approx(0.4, rel=0.25)
    assert 1.0 / ratio <= 1.2 + 1e-9


def test_layout_respects_the_budget_and_resolves_the_waterline() -> None:
    lay = layout_domain(
        lpp_m=4.367,
        beam_m=0.611,
        draught_m=0.205,
        x_stern_m=-2.2,
        x_bow_m=2.3,
        speed_m_s=1.7,
        cells=50_000,
        surface_cell_m=0.04,
    )
    assert 0.2 * 50_000 < lay.background_cells <= 0.25 * 50_000 * 1.1
    band = next(r for r in lay.z_runs if r.z0 < 0.0 < r.z1)
    assert band.grading == 1.0
    assert (band.z1 - band.z0) / band.cells == pytest.approx(0.04, rel=0.05)
    assert lay.x_max - 2.3 == pytest.approx(4.367)  # 1 Lpp ahead of the bow


@pytest.fixture(scope="module")
def small_case(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("cfd") / "case"
    case = case_from_dict({"ship": {"froude": 0.26}})
    prepare_case(
        case,
        out,
        cells=20_000,
        iterations=50,
        surface_cell_m=0.05,
        hull=Hull.kcs(n_x=41, n_z=12),
        hull_level=1,
    )
    return out


def test_prepare_writes_a_complete_interfoam_lts_case(small_case: Path) -> None:
    sys_ = small_case / "system"
    for name in (
        "blockMeshDict",
        "snappyHexMeshDict",
        "controlDict",
        "fvSchemes",
        "fvSolution",
        "decomposeParDict",
        "setFieldsDict",
        "refineMeshDict",
    ):
        assert (sys_ / name).is_file(), name
    for name in ("U", "p_rgh", "alpha.water", "k", "omega", "nut"):
        assert (small_case / "0.orig" / name).is_file(), name
    assert read_entry(sys_ / "fvSchemes", "ddtSchemes", "default") == "localEuler"
    assert read_entry(sys_ / "controlDict", "application") == "interFoam"
    assert read_entry(sys_ / "controlDict", "functions", "forces", "patches") == ["hull"]
    info = CfdCaseInfo.read(small_case)
    u_in = np.asarray(read_entry(small_case / "0.orig" / "U", "boundaryField", "inlet", "value"))
    np.testing.assert_allclose(u_in, [-info.speed_m_s, 0.0, 0.0])
    assert info.speed_m_s == pytest.approx(0.26 * math.sqrt(9.81 * info.lpp_m))
    # the hull STL is the closed hull, the wedge a closed prism behind the bow
    hull = trimesh.load_mesh(small_case / "constant" / "triSurface" / "hull.stl")
    wedge = trimesh.load_mesh(small_case / "constant" / "triSurface" / "wedge.stl")
    assert hull.is_watertight and wedge.is_watertight
    assert wedge.bounds[1, 0] > info.x_bow_m and wedge.bounds[0, 0] < info.x_stern_m


def test_double_body_case_has_a_symmetry_plane_at_the_calm_surface(tmp_path: Path) -> None:
    case = case_from_dict({"ship": {"froude": 0.2}, "flow": {"model": "rigid-lid"}})
    prepare_case(
        case,
        tmp_path,
        cells=20_000,
        iterations=10,
        surface_cell_m=0.05,
        hull=Hull.kcs(n_x=41, n_z=12),
        hull_level=1,
    )
    assert read_entry(tmp_path / "system" / "controlDict", "application") == "simpleFoam"
    top = read_entry(tmp_path / "0.orig" / "U", "boundaryField", "calmSurface", "type")
    assert top == "symmetryPlane"
    info = CfdCaseInfo.read(tmp_path)
    assert info.layout["z_max"] == 0.0


def test_an_open_hull_is_refused_with_the_reason(tmp_path: Path) -> None:
    box = trimesh.creation.box(extents=(4.0, 0.6, 0.4))
    box.apply_translation([0.0, 0.0, -0.1])
    hull = Hull(box, lpp_m=4.0)
    hull._mesh = trimesh.Trimesh(box.vertices, box.faces[:-2])  # a hole in the deck
    with pytest.raises(FloeflowError, match="not watertight"):
        prepare_case(Case(), tmp_path, cells=20_000, hull=hull)


def test_missing_openfoam_is_a_clear_error(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv("FLOEFLOW_OPENFOAM_BASHRC", str(tmp_path / "nowhere" / "bashrc"))
    with pytest.raises(FloeflowError, match="apt-get install openfoam"):
        OpenFoam.find()
    monkeypatch.delenv("FLOEFLOW_OPENFOAM_BASHRC")
    monkeypatch.setattr("floeflow.cfd.environment.BASHRC_CANDIDATES", ())
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(FloeflowError, match="OpenFOAM was not found"):
        OpenFoam.find()


def _write_forces(case: Path, start: int, fx: np.ndarray) -> None:
    d = case / "postProcessing" / "forces" / str(start)
    d.mkdir(parents=True, exist_ok=True)
    rows = ["# Time (total_x total_y total_z) (pressure_x ...) (viscous_x ...)"]
    for i, f in enumerate(fx):
        t = start + i + 1
        rows.append(f"{t}\t({0.8 * f} 0 0)\t({0.6 * f} 0 1)\t({0.2 * f} 0 0)")
    (d / "force.dat").write_text("\n".join(rows) + "\n")


def test_force_history_doubles_the_half_hull_and_merges_restarts(tmp_path: Path) -> None:
    _write_forces(tmp_path, 0, np.full(30, -10.0))
    _write_forces(tmp_path, 20, np.full(30, -12.0))  # restart at 20 replaces 21..30
    h = read_forces(tmp_path)
    assert h.iteration[0] == 1 and h.iteration[-1] == 50 and len(h.iteration) == 50
    np.testing.assert_allclose(h.resistance_n[:20], 2 * 0.8 * 10.0)
    np.testing.assert_allclose(h.resistance_n[20:], 2 * 0.8 * 12.0)
    np.testing.assert_allclose(h.pressure_n[:, 2], 2.0)


def test_convergence_check_tells_a_settled_history_from_a_drifting_one(tmp_path: Path) -> None:
    it = np.arange(400)
    settled = -(20.0 + 5.0 * np.exp(-it / 30.0))
    _write_forces(tmp_path / "a", 0, settled)
    _write_forces(tmp_path / "b", 0, -(20.0 + 0.02 * it))
    assert check_convergence(read_forces(tmp_path / "a"), window=100).converged
    c = check_convergence(read_forces(tmp_path / "b"), window=100)
    assert not c.converged and c.change > 0.02


def test_flow_file_round_trip_and_speed_check(tmp_path: Path) -> None:
    grid = FlowGrid(x0=-3.0, y0=-1.0, dx=0.05, dy=0.05, nx=121, ny=41)
    gx, gy = np.meshgrid(grid.x, grid.y)
    eta = 0.01 * np.cos(4.0 * gx) * np.exp(-(gy**2))
    u = -1.7 + 0.1 * np.sin(gx)
    v = 0.05 * gy
    inside = (np.abs(gx) < 1.0) & (np.abs(gy) < 0.2)
    flow = GriddedFlow.from_surface(
        grid, 1.7, u, v, eta, inside_hull=inside, mode="openfoam", attrs={"R_water_N": 31.0}
    )
    path = tmp_path / "flow.nc"
    flow.to_dataset().to_netcdf(path)
    back = openfoam_flow(path, speed_m_s=1.7)
    assert back.attrs is not None and back.attrs["R_water_N"] == 31.0
    out = ~inside
    np.testing.assert_allclose(back.values[out], flow.values[out], rtol=0, atol=1e-12)
    x, y = np.array([-2.5, 2.2]), np.array([0.3, -0.7])
    np.testing.assert_allclose(back.sample_packed(x, y), flow.sample_packed(x, y), atol=1e-12)
    with pytest.raises(FloeflowError, match=r"computed at U = 1\.7"):
        openfoam_flow(path, speed_m_s=1.0)
    with pytest.raises(FloeflowError, match="neither an OpenFOAM case folder"):
        load_flow_netcdf  # noqa: B018 - the loader exists; the source check comes first
        openfoam_flow(tmp_path / "missing.nc", speed_m_s=1.7)


def test_case_openfoam_model_needs_its_source() -> None:
    with pytest.raises(FloeflowError, match="openfoam_case"):
        case_from_dict({"flow": {"model": "openfoam"}})
    c = case_from_dict({"flow": {"model": "openfoam", "openfoam_case": "flow.nc"}})
    assert c.flow.openfoam_case == "flow.nc"
    with pytest.raises(FloeflowError, match="only with"):
        case_from_dict({"flow": {"model": "waves", "openfoam_case": "flow.nc"}})


def test_potential_verdict_passes_the_sphere_and_names_a_bad_cell() -> None:
    from floeflow.cfd.potential import POTENTIAL_SPEED_LIMIT, potential_verdict

    # potential flow past a sphere of radius a in a stream U along -x: at most 1.5 U, at the
    # equator (Batchelor 1967, sec. 6.8), well under the gate's limit
    rng = np.random.default_rng(3)
    a, speed = 0.5, 1.7
    r = a * (1.0 + rng.uniform(1e-4, 2.0, 4000))
    d = rng.normal(size=(4000, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    x = r[:, None] * d
    stream = np.array([-speed, 0.0, 0.0])
    ux = x @ stream
    u = (
        stream * (1.0 + 0.5 * a**3 / r[:, None] ** 3)
        - 1.5 * a**3 * ux[:, None] * x / r[:, None] ** 5
    )
    good = potential_verdict(u, x, speed, Path("log.potentialFoam"))
    assert good.bad_cells == 0
    assert good.ratio == pytest.approx(1.5, rel=2e-3)
    u[17] = [0.0, 0.0, 40.0 * speed]  # one cell whose velocity is not its fluxes'
    bad = potential_verdict(u, x, speed, Path("log.potentialFoam"))
    assert bad.bad_cells == 1 and bad.ratio == pytest.approx(40.0)
    assert bad.worst_centre_m == pytest.approx(tuple(x[17]))
    assert POTENTIAL_SPEED_LIMIT < 40.0
    with pytest.raises(FloeflowError, match="NaN"):
        potential_verdict(np.full((3, 3), np.nan), x[:3], speed, Path("log.potentialFoam"))
