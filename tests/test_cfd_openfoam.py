"""The OpenFOAM path end to end on a CI-sized case (about 40,000 cells, interFoam LTS, tens of
iterations): meshed (checkMesh and the potential-flow gate pass), run, killed and continued,
imported, and sampled by the DEM's run set-up exactly as the embedded flow is. Needs OpenFOAM
v1912 (scripts/test.sh installs the Debian package `openfoam`).

The mesh here is castellated (not snapped onto the hull): Debian 12's OpenFOAM build
reconstructs cell velocities wrongly on non-orthogonal cells (`floeflow.cfd.potential`), so on
that build the snapped mesh stops at the potential-flow gate
(`test_the_snapped_mesh_is_gated_on_its_potential_flow`) and the resistance of this case is
that of a stair-stepped hull, not compared with ITTC-57.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from floeflow.case import case_from_dict
from floeflow.cfd import CfdCaseInfo, import_to_netcdf, prepare_case, read_forces, run_case
from floeflow.cfd.run import MESH_DONE
from floeflow.errors import FloeflowError
from floeflow.hull import Hull

FROUDE = 0.26
"""High enough that the transverse wave (1.85 m) is resolved by a 40,000-cell mesh."""


def _prepare(out: Path, *, iterations: int, snap: bool) -> CfdCaseInfo:
    case = case_from_dict({"ship": {"froude": FROUDE}})
    return prepare_case(
        case,
        out,
        cells=50_000,
        iterations=iterations,
        surface_cell_m=0.04,
        hull_level=3,
        wedge_level=1,
        write_every=10,
        snap=snap,
        hull=Hull.kcs(n_x=81, n_z=24),
    )


@pytest.fixture(scope="module")
def ran_case(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Prepared, meshed, killed after iteration 20 was written, then continued to 40."""
    out = tmp_path_factory.mktemp("foam") / "ci"
    _prepare(out, iterations=40, snap=False)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    proc = subprocess.Popen(
        [sys.executable, "-m", "floeflow", "cfd", "run", str(out), "--nice", "10"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    deadline = time.monotonic() + 400
    while not (out / "20").is_dir() or not (out / "20" / "U").is_file():
        assert proc.poll() is None, "the run ended before it was killed"
        assert time.monotonic() < deadline, "iteration 20 was not written in time"
        time.sleep(0.5)
    time.sleep(1.0)
    os.killpg(proc.pid, 9)  # the run and its interFoam, as a batch system's kill
    proc.wait()
    assert not (out / "40").exists()
    run_case(out, nice=10)
    return out


def test_the_mesh_passed_checkmesh_within_the_budget(ran_case: Path) -> None:
    text = (ran_case / "log.checkMesh").read_text()
    assert "Mesh OK." in text
    cells = int(text.split("cells:")[1].split()[0])
    assert 20_000 < cells <= 60_000
    assert (ran_case / MESH_DONE).is_file()


def test_a_killed_run_continues_from_its_last_write(ran_case: Path) -> None:
    h = read_forces(ran_case)
    np.testing.assert_array_equal(h.iteration, np.arange(1, 41))  # no gap, no repeat
    assert np.all(np.isfinite(h.resistance_n))
    logs = sorted(ran_case.glob("log.interFoam*"))
    assert len(logs) == 2  # the killed run's log is kept beside the continued one
    assert "Time = 21\n" in (ran_case / "log.interFoam").read_text()


def test_imported_field_has_no_waves_upstream_and_the_flow_far_away(
    ran_case: Path, tmp_path: Path
) -> None:
    info = CfdCaseInfo.read(ran_case)
    flow = import_to_netcdf(ran_case, tmp_path / "flow.nc")
    import xarray as xr

    ds = xr.open_dataset(tmp_path / "flow.nc")
    for name in ("eta", "u", "v", "deta_dx", "ax", "u_below", "v_below", "w_below"):
        assert name in ds
    eta = ds["eta"]
    crest = float(eta.where(np.abs(ds.y) < 2 * info.beam_m).max())
    # the bow's stagnation rise is bounded by U^2 / 2g (Bernoulli)
    stagnation = info.speed_m_s**2 / (2 * 9.81)
    assert 0.1 * stagnation < crest < 1.2 * stagnation
    upstream = eta.sel(x=slice(info.x_bow_m + 0.25 * info.lpp_m, None))
    assert float(np.abs(upstream).max()) < 0.05 * crest
    far = ds["u"].sel(x=slice(info.x_bow_m + 0.2 * info.lpp_m, None))
    np.testing.assert_allclose(float(far.mean()), -info.speed_m_s, rtol=0.02)
    assert flow.attrs is not None and flow.attrs["R_water_N"] > 0
    assert flow.attrs["R_water_N"] == pytest.approx(
        flow.attrs["R_pressure_N"] + flow.attrs["R_viscous_N"]
    )
    # the imported v is mirrored: odd in y
    v = ds["v"].values
    np.testing.assert_allclose(np.nan_to_num(v), -np.nan_to_num(v[::-1]), atol=1e-12)


def test_the_run_setup_samples_the_imported_field(ran_case: Path, tmp_path: Path) -> None:
    from floeflow.run.setup import build_flow_field, resolve_case

    flow = import_to_netcdf(ran_case, tmp_path / "flow.nc")
    for source in (str(ran_case), str(tmp_path / "flow.nc")):
        case = case_from_dict(
            {"ship": {"froude": FROUDE}, "flow": {"model": "openfoam", "openfoam_case": source}}
        )
        field = build_flow_field(resolve_case(case))
        x = np.linspace(-4.0, 3.0, 50)
        y = np.full(50, 0.9)
        np.testing.assert_allclose(field.sample_packed(x, y), flow.sample_packed(x, y), atol=1e-9)


def test_a_diverging_run_stops_with_the_log_named(tmp_path: Path) -> None:
    # a deliberately broken case: water of negative viscosity (-1 m^2/s, anti-diffusion) on the
    # castellated mesh; measured: the hull force passes the blow-up limit at iteration 5
    from floeflow.cfd.dictionaries import set_entry

    _prepare(tmp_path, iterations=30, snap=False)
    set_entry(tmp_path / "constant" / "transportProperties", ("water", "nu"), -1.0)
    with pytest.raises(FloeflowError, match=r"diverged at iteration .*log\.interFoam"):
        run_case(tmp_path, nice=10, poll_s=0.3)


def test_the_snapped_mesh_is_gated_on_its_potential_flow(tmp_path: Path) -> None:
    from floeflow.cfd import OpenFoam
    from floeflow.cfd.potential import POTENTIAL_SPEED_LIMIT, reconstruction_check

    foam = OpenFoam.find("potentialFoam")
    build = reconstruction_check(foam, tmp_path / "box", nice=10)
    # the sheared box's potential flow is the uniform stream on any build (flux to the
    # uncorrected non-orthogonal part of "limited 0.5", measured 3.2e-4)
    assert build.flux_error < 1e-3
    _prepare(tmp_path / "case", iterations=10, snap=True)
    if build.ok:
        from floeflow.cfd.run import _mesh

        _mesh(foam, tmp_path / "case", CfdCaseInfo.read(tmp_path / "case"), lambda *a: None, 10)
        assert (tmp_path / "case" / MESH_DONE).is_file()
    else:
        # Debian 12's build: the gate stops the run before interFoam, naming log and cause
        # (measured on the snapped CI mesh: 516 m/s = 303 U, 691 cells above 5 U)
        with pytest.raises(
            FloeflowError,
            match=rf"above {POTENTIAL_SPEED_LIMIT:g} U \(see .*log\.potentialFoam\).*"
            "reconstructs cell velocities",
        ):
            run_case(tmp_path / "case", nice=10)
        assert not (tmp_path / "case" / "log.interFoam").exists()


def test_double_body_case_runs_and_imports_a_flat_surface(tmp_path: Path) -> None:
    case = case_from_dict({"ship": {"froude": FROUDE}, "flow": {"model": "rigid-lid"}})
    info = prepare_case(
        case,
        tmp_path,
        cells=30_000,
        iterations=20,
        surface_cell_m=0.04,
        hull_level=2,
        wedge_level=0,
        write_every=10,
        snap=False,
        hull=Hull.kcs(n_x=81, n_z=24),
    )
    result = run_case(tmp_path, nice=10)
    assert result.last_iteration == 20
    flow = import_to_netcdf(tmp_path, tmp_path / "flow.nc")
    out = ~flow.inside_hull
    np.testing.assert_array_equal(flow.values[..., 2][out], 0.0)  # eta: a rigid lid
    # the stream slows in front of the stem (stagnation) and is undisturbed far to the side
    # (20 SIMPLE iterations: measured 0.93 U 5 cm ahead of the stem)
    ahead = flow.sample(np.array([info.x_bow_m + 0.05]), np.array([0.0]))
    side = flow.sample(np.array([0.0]), np.array([2.0]))
    assert float(side.u[0]) == pytest.approx(-info.speed_m_s, rel=0.03)
    assert abs(float(ahead.u[0])) < abs(float(side.u[0])) - 0.03 * info.speed_m_s
    assert flow.attrs is not None and flow.attrs["flow_kind"] == "rigid-lid"
    assert 0 < flow.attrs["R_water_N"] < 0.5 * 998.8 * info.speed_m_s**2 * info.wetted_surface_m2


def test_an_mpi_run_decomposes_solves_and_reconstructs(tmp_path: Path) -> None:
    _prepare(tmp_path, iterations=10, snap=False)
    result = run_case(tmp_path, processes=2, nice=10)
    assert result.last_iteration == 10
    assert (tmp_path / "processor1").is_dir() and (tmp_path / "10" / "U").is_file()
    np.testing.assert_array_equal(result.forces.iteration, np.arange(1, 11))
    assert np.all(np.isfinite(result.forces.resistance_n))


def test_cfd_check_reports_the_build(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from floeflow.cfd import OpenFoam
    from floeflow.cfd.potential import reconstruction_check
    from floeflow.cli.main import main

    build = reconstruction_check(OpenFoam.find("potentialFoam"), tmp_path / "api", nice=10)
    with pytest.raises(SystemExit) as exc:
        main(["cfd", "check", "--dir", str(tmp_path / "cli")])
    printed = capsys.readouterr()
    assert f"velocity error {build.velocity_error:.3g}" in printed.out  # the same box, same build
    if build.ok:
        assert exc.value.code in (0, None)
    else:
        assert exc.value.code == 2
        assert f"see {tmp_path / 'cli' / 'log.potentialFoam'}" in printed.err
