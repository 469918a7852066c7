"""`floeflow run` with polygon floes (`[ice] shape`, issue 16): square floes through the planar
run, resumed bit for bit, drawn as squares; disk runs keep their identity.

Runs are shortened as in tests/test_run.py (narrow route, short window, uniform flow).
"""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
import xarray as xr

from floeflow import FloeflowError
from floeflow.case import case_sha256, load_case
from floeflow.dem import PolygonFloeModel, regular_polygon_m
from floeflow.ice import guo2018, parse_shape
from floeflow.ice.shaped_route import inflated_route, route_inflation
from floeflow.run import checkpoint
from floeflow.run.driver import resume_run, run_case, simulate_seed
from floeflow.run.setup import build_flow_field, resolve_case

SHORT = [
    "ice.field_width=3.0",
    "window.ahead=0.6",
    "window.behind=0.3",
    "flow.model=uniform",
    "ice.shape=square",
]
GUO_SIDES_M = np.sqrt(guo2018().areas_m2)


def short_case(*extra: str):  # -> Case
    return load_case(None, [*SHORT, *extra])


def test_a_square_run_resumed_after_a_stop_equals_the_uninterrupted_run(tmp_path: Path) -> None:
    """The checkpoint holds the squares' outlines, the polygon window's pending floes and both
    the shaped route's and its disk route's state: the resumed series equal the full run's."""
    args = ("run.duration=5.0", "run.transient=2.0")
    full = run_case(short_case(*args), tmp_path / "full", animate=True)
    part = tmp_path / "part"
    assert run_case(short_case(*args), part, stop_after_s=2.5) == {"stopped": True}
    assert checkpoint.exists(part)
    resumed = resume_run(part)
    assert full["shape"] == resumed["shape"] == "square"
    for key in ("R_ice_N", "R_ice_ci95_N", "n_floes_total", "n_floes_dropped"):
        assert resumed[key] == full[key], key
    assert full["R_ice_N"] > 0.0 and full["n_floes_total"] > 50
    with (
        xr.open_dataset(tmp_path / "full" / "timeseries.nc") as a,
        xr.open_dataset(part / "timeseries.nc") as b,
    ):
        for name in a.data_vars:
            np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=str(name))
    assert (tmp_path / "full" / "animation.gif").is_file()
    assert load_case(tmp_path / "full" / "case.toml").ice.shape == "square"


def test_the_frames_hold_the_experiments_squares_apart(tmp_path: Path) -> None:
    """The recorded outlines are squares of the Guo 2018 sides (5-35 cm, the sizes survive the
    route's inflation and shrinking), at random orientations, and no two overlap by more than
    the contact law's small penetration."""
    setup = resolve_case(short_case("run.duration=3.0", "run.transient=1.0"))
    rec, _, _ = simulate_seed(setup, build_flow_field(setup), 1, tmp_path)
    _, pos, radius, outline = rec.frames[-1]
    assert outline.shape == (pos.shape[0], 4, 2) and pos.shape[0] > 40
    polys = shapely.polygons(outline.astype(np.float64))
    side = np.sqrt(shapely.area(polys))
    nearest = np.abs(side[:, None] - GUO_SIDES_M[None, :]).min(axis=1)
    assert nearest.max() < 1e-5  # float32 frames
    edge = outline[:, 1] - outline[:, 0]
    yaw = np.mod(np.arctan2(edge[:, 1], edge[:, 0]), 0.5 * np.pi)
    assert np.ptp(yaw) > 1.0  # turned, not all aligned
    np.testing.assert_allclose(radius, side / math.sqrt(2.0), rtol=1e-5)  # circumscribed
    tree = shapely.STRtree(polys)
    i, j = tree.query(polys, predicate="intersects")
    keep = i < j
    depth = shapely.area(shapely.intersection(polys[i[keep]], polys[j[keep]])) / np.minimum(
        side[i[keep]], side[j[keep]]
    )
    assert depth.max(initial=0.0) < 0.01 * GUO_SIDES_M.min()  # a fraction of a millimetre


def test_the_inflated_route_gives_squares_without_overlap_at_c_0_6() -> None:
    """At C 0.6 the route's disks, inflated by f = 1.16 and shrunk back, leave room for every
    square: no overlap among 4 m of route streamed in the window's 7.85 mm strips, and the
    squares cover C of the route to within the route's chunk-to-chunk spread."""
    square = parse_shape("square")
    f = route_inflation(square, 0.6)
    assert f == pytest.approx(math.sqrt(0.97 * 0.835 / 0.6))
    assert route_inflation(square, 0.3) == pytest.approx(square.circumradius_factor())
    route = inflated_route(
        square, width_m=3.0, concentration=0.6, fsd=guo2018(), thickness_m=0.02, seed=1
    )
    step = 0.00785
    n_strips = int(4.0 / step)
    parts = [route(k * step, (k + 1) * step) for k in range(n_strips)]
    x, y, r, _, yaw = (np.concatenate([p[i] for p in parts]) for i in range(5))
    for k, p in enumerate(parts):  # shaped 0.5 m at a time, handed over strip by strip
        assert np.all((p[0] > k * step) | (k == 0)) and np.all(p[0] <= (k + 1) * step)
    disks = route.route.floes_between(0.0, n_strips * step)
    np.testing.assert_array_equal(np.sort(x), np.sort(disks.x_m))  # every floe once
    np.testing.assert_allclose(np.sort(r), np.sort(disks.radius_m / f), rtol=1e-15)
    polys = shapely.polygons(
        [
            square.outline_m(np.pi * ri * ri, a) + np.array([xi, yi])
            for xi, yi, ri, a in zip(x, y, r, yaw, strict=True)
        ]
    )
    i, j = shapely.STRtree(polys).query(polys, predicate="intersects")
    keep = i < j
    area = shapely.area(shapely.intersection(polys[i[keep]], polys[j[keep]]))
    assert area.max(initial=0.0) < 1e-12
    side = np.sqrt(shapely.area(polys))
    assert np.abs(side[:, None] - GUO_SIDES_M[None, :]).min(axis=1).max() < 1e-12
    inner = (x > 0.5) & (x < 3.5)
    covered = float(np.sum(np.pi * r[inner] ** 2)) / (3.0 * 3.0)
    assert covered == pytest.approx(0.6, abs=0.06)


def test_outlines_of_all_floes_equal_each_floes_outline() -> None:
    hexagon = regular_polygon_m(6, 0.01)
    tri = regular_polygon_m(3, 0.02)
    shifted = tri + np.array([0.3, 0.1])
    model, centres = PolygonFloeModel.from_polygons([hexagon, shifted], thickness_m=0.02)
    yaw = np.array([0.3, -1.1])
    every = model.outlines_m(centres, yaw)
    np.testing.assert_allclose(every[0], model.outline_m(0, centres[0], 0.3), atol=1e-15)
    np.testing.assert_allclose(every[1, :3], model.outline_m(1, centres[1], -1.1), atol=1e-15)
    np.testing.assert_array_equal(every[1, 3:], np.repeat(every[1, 2:3], 3, axis=0))


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["ice.shape=circle"], r"floe shape 'circle' is not known; write \"disk\", \"square\""),
        (["ice.shape=polygon:2"], "N >= 3"),
    ],
)
def test_a_bad_shape_is_refused_naming_it(overrides: list[str], message: str) -> None:
    with pytest.raises(FloeflowError, match=message):
        resolve_case(load_case(None, overrides))


def test_spellings_of_a_shape_are_one() -> None:
    assert load_case(None, ["ice.shape= Square"]).ice.shape == "square"
    assert load_case(None, ["ice.shape=polygon:4"]).ice.shape == "square"
    assert load_case(None, ["ice.shape=POLYGON:6"]).ice.shape == "polygon:6"
    assert parse_shape(load_case(None, ["ice.shape=polygon:6"]).ice.shape).sides == 6


def test_a_disk_case_keeps_the_identity_it_had_before_shapes() -> None:
    """The SHA-256 of a disk case is that of the same case without the ``ice.shape`` key (what
    floeflow wrote before it had the key; nor the later ``flow.near_field``), so earlier runs
    resume and their studies continue."""
    case = load_case(None, ["run.duration=10"])
    data = case.model_dump(mode="json")
    del data["ice"]["shape"]
    del data["flow"]["near_field"]
    before = hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()
    assert case_sha256(case) == before
    assert case_sha256(load_case(None, ["run.duration=10", "ice.shape=square"])) != before


def test_subset_and_append_equal_the_checked_constructor() -> None:
    """The run's `subset` / `append` (no checks, lines carried over) give the model that the
    checked constructor builds from the same outlines, and the areas are the shoelace's."""
    outlines = [
        regular_polygon_m(n, 0.01 * n, 0.2 * n) + np.array([0.3 * n, 0.0]) for n in (3, 4, 6)
    ]
    model, _ = PolygonFloeModel.from_polygons(outlines, thickness_m=0.02)
    square, _ = PolygonFloeModel.from_polygons([regular_polygon_m(4, 0.04)], thickness_m=0.02)
    mixed = model.subset(np.array([2, 0])).append(square)
    checked = PolygonFloeModel(
        floes=mixed.floes, vertices_m=mixed.vertices_m, n_vertices=mixed.n_vertices
    )
    np.testing.assert_array_equal(mixed.body_lines, checked.body_lines)
    np.testing.assert_array_equal(mixed.n_vertices, [6, 3, 4])
    np.testing.assert_allclose(mixed.area_m2, [0.06, 0.03, 0.04], rtol=1e-12)
