"""`floeflow run` with square floes in the 6-DOF model (``ice.shape = "square"``,
``dem.model = "6dof"``, issue 16): the prisms stream from the shaped route floating at their
draft, the window keeps count, the hull census works, the frames draw the prisms as squares of
the Guo 2018 sides, and a resumed run equals the uninterrupted one bit for bit.

The runs are tiny (as tests/test_run_6dof.py: a 3 m route, a short window, the uniform stream).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
import xarray as xr

from floeflow.case import load_case
from floeflow.constants import ICE_DENSITY_KG_M3, Water
from floeflow.ice import guo2018
from floeflow.run import checkpoint
from floeflow.run.driver import resume_run, run_case, simulate_seed
from floeflow.run.setup import build_flow_field, resolve_case

TINY = [
    "ice.field_width=3.0",
    "window.ahead=0.6",
    "window.behind=0.3",
    "flow.model=uniform",
    "run.duration=2.0",
    "run.transient=1.0",
    "dem.model=6dof",
    "ice.shape=square",
]
GUO_SIDES_M = np.sqrt(guo2018().areas_m2)


def tiny(*extra: str):  # -> Case
    return load_case(None, [*TINY, *extra])


def test_a_6dof_square_run_streams_floating_prisms_past_the_hull(tmp_path: Path) -> None:
    """The floes entered float at the draft h rho_i / rho_w until contacts begin, their outlines
    clear of each other; the recorded outlines are squares of the Guo sides, turned;
    the window's count is what entered less what left; floes met the hull and R_ice > 0."""
    setup = resolve_case(tiny())
    rec, simulated, _ = simulate_seed(setup, build_flow_field(setup), 1, tmp_path)
    assert simulated == pytest.approx(2.0)
    raw = rec.raw()
    assert raw.attrs["dem_model"] == "6dof" and raw.attrs["n_floes_met_hull"] > 0
    n = raw.n_floes.values
    assert n[-1] == raw.floes_entered.values.sum() - raw.floes_left.values.sum()
    assert n[-1] > 40  # none leaves yet: the window starts empty
    _, pos, radius, outline = rec.frames[-1]
    assert pos.shape == (n[-1], 3) and outline.shape == (n[-1], 4, 2)
    polys = shapely.polygons(outline.astype(np.float64))
    side = np.sqrt(shapely.area(polys))
    assert np.abs(side[:, None] - GUO_SIDES_M[None, :]).min(axis=1).max() < 1e-5  # float32
    np.testing.assert_allclose(radius, side / math.sqrt(2.0), rtol=1e-5)  # circumscribed
    edge = outline[:, 1] - outline[:, 0]
    assert np.ptp(np.mod(np.arctan2(edge[:, 1], edge[:, 0]), 0.5 * math.pi)) > 1.0
    h = setup.case.ice.thickness
    draft = h * ICE_DENSITY_KG_M3 / Water().density_kg_m3
    t_early, early = rec.frames[0][0], rec.frames[0][1]  # before the first contact (~1 s)
    assert t_early == pytest.approx(0.5) and early.shape[0] > 10
    assert raw.floe_contacts.values[raw.time.values <= t_early].max() == 0.0
    np.testing.assert_allclose(early[:, 2], 0.5 * h - draft, atol=2e-6)  # float32 frames
    entered = shapely.polygons(rec.frames[0][3].astype(np.float64))  # as the window let in
    i, j = shapely.STRtree(entered).query(entered, predicate="intersects")
    keep = i < j
    overlap = shapely.area(shapely.intersection(entered[i[keep]], entered[j[keep]]))
    assert overlap.max(initial=0.0) < 1e-9  # (later, rafted floes overlap in plan)
    assert -float(raw.hull_impulse_x_n_s.sum()) > 0.0


def test_a_6dof_square_run_resumed_after_a_stop_equals_the_uninterrupted_run(
    tmp_path: Path,
) -> None:
    """The checkpoint holds the prisms' state (orientations included), the polygon window's
    pending floes and the shaped route's state; ``prism_sides`` comes back from the case: the
    resumed series, census and snapshot equal the full run's bit for bit, and both outputs name
    the shape."""
    full = run_case(tiny(), tmp_path / "full")
    part = tmp_path / "part"
    assert run_case(tiny(), part, stop_after_s=1.0) == {"stopped": True}
    assert checkpoint.exists(part)
    resumed = resume_run(part)
    assert full["shape"] == resumed["shape"] == "square" and full["dem_model"] == "6dof"
    for key in ("R_ice_N", "n_floes_total", "n_floes_dropped", "n_floes_met_hull",
                "n_floes_under_hull", "hull_impulse_x_bow_N_s", "simulated_time_s"):  # fmt: skip
        assert resumed[key] == full[key], key
    assert full["n_floes_met_hull"] > 0 and full["R_ice_N"] > 0.0
    with (
        xr.open_dataset(tmp_path / "full" / "timeseries.nc") as a,
        xr.open_dataset(part / "timeseries.nc") as b,
    ):
        assert a.attrs["ice_shape"] == b.attrs["ice_shape"] == "square"
        for name in a.data_vars:
            np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=str(name))
    on_disk = json.loads((tmp_path / "full" / "summary.json").read_text())
    assert on_disk["shape"] == "square"
    assert (part / "snapshot.png").is_file()
