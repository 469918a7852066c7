"""6-DOF square prisms through the ice window (`RigidIceWindow` of a `PolygonIceWindow`):
they enter floating level at their draft with the route's yaw as their heading, stream through
with the floe count kept, and an entering floe is checked on the outlines, not on circumscribed
disks (two squares flat on 1 cm apart fit; corner on, the second waits and is dropped)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from floeflow import FloeflowError
from floeflow.dem import IceWindow, WindowDomain
from floeflow.dem.polygon_window import PolygonIceWindow
from floeflow.dem.prism_plan import heading_rad, level_orientation, prism_outlines_m
from floeflow.dem.rigid_model import RigidFloeModel
from floeflow.dem.rigid_simulation import RigidSimulation, SurfaceFlowSampler
from floeflow.dem.rigid_window import RigidIceWindow
from floeflow.flow import UniformFlow
from floeflow.ice import parse_shape

SIDE, H = 0.1, 0.02
R_EQ = SIDE / math.sqrt(math.pi)
"""Area-equal radius of the 10 cm square [m]."""
SPEED = 0.5
DOMAIN = WindowDomain(x_min_m=-0.6, x_max_m=0.6, half_width_m=0.5, water_speed_m_s=SPEED)
SQUARE = parse_shape("square")


def _template() -> RigidFloeModel:
    return RigidFloeModel.from_prisms(4, radius_m=np.zeros(0), thickness_m=H)


def _lattice(spacing: float):  # -> source(x_from, x_to) of squares with yaw 0.1 k
    def source(x_from: float, x_to: float) -> tuple[np.ndarray, ...]:
        xs = np.arange(np.floor(x_from / spacing), np.floor(x_to / spacing) + 1) * spacing
        xs = xs[(xs > x_from) & (xs <= x_to)]
        x, y = np.meshgrid(xs, np.arange(-2, 3) * spacing)
        x, y = x.ravel(), y.ravel()
        yaw = np.mod(7.0 * x + 3.0 * y, 0.5 * math.pi)  # any yaw: the lattice never overlaps
        return x, y, np.full(x.size, R_EQ), np.full(x.size, H), yaw

    return source


def _two(yaw: float, gap_m: float):  # -> source of two squares along x
    x = np.array([0.5, 0.5 + SIDE + gap_m])

    def source(x_from: float, x_to: float) -> tuple[np.ndarray, ...]:
        k = (x > x_from) & (x <= x_to)
        n = int(k.sum())
        return x[k], np.zeros(n), np.full(n, R_EQ), np.full(n, H), np.full(n, yaw)

    return source


def _run(source, duration_s: float) -> tuple[RigidSimulation, RigidIceWindow, int]:
    window = RigidIceWindow(PolygonIceWindow(DOMAIN, source, SQUARE, thickness_m=H))
    model, state = window.fill(_template())
    n0 = state.n_floes
    sim = RigidSimulation(model, state, flow=SurfaceFlowSampler(UniformFlow(SPEED)), window=window)
    sim.run(duration_s)
    return sim, window, n0


def test_prisms_stream_through_floating_level_with_the_routes_yaw() -> None:
    """Open water, no hull, a lattice of turned squares (spacing 0.15 m above the diagonal):
    every prism floats level at its draft m / (rho_w A) with the water's speed, its heading the
    route's yaw, and whole columns enter and leave (on the circumradius)."""
    spacing = 0.15
    source = _lattice(spacing)
    window = RigidIceWindow(PolygonIceWindow(DOMAIN, source, SQUARE, thickness_m=H))
    model, state = window.fill(_template())
    assert window.prism_sides == model.prism_sides == 4 and state.n_floes == 5 * 8
    sim = RigidSimulation(model, state, flow=SurfaceFlowSampler(UniformFlow(SPEED)), window=window)
    ds = sim.run(0.95)
    # 0.475 m of drift: the columns from x = 0.75, 0.9, 1.05 m enter (x <= 0.6 m); those from
    # -0.45 and -0.3 m leave (x + R < -0.6 m, R = 0.0707 m the circumradius), not -0.15 m
    assert float(ds.floes_entered.sum()) == 5 * 3
    assert float(ds.floes_left.sum()) == 5 * 2
    assert float(ds.floes_dropped.sum()) == 0.0
    assert float(ds.n_floes[-1]) == 5 * 8 + 5 * 3 - 5 * 2
    m, st = sim.model, sim.state
    np.testing.assert_allclose(m.radius_m, R_EQ, rtol=1e-14)
    z0 = 0.5 * H - m.floating_draft_m()
    assert m.floating_draft_m()[0] == pytest.approx(900.0 * H / m.water.density_kg_m3)
    assert np.abs(st.position_m[:, 2] - z0).max() < 1e-9
    np.testing.assert_allclose(st.velocity_m_s[:, 0], -SPEED, atol=1e-9)
    np.testing.assert_allclose(np.abs(st.orientation[:, 1:3]), 0.0, atol=1e-12)  # level
    route_x = DOMAIN.route_x(st.position_m[:, 0], st.time_s)
    expected = np.mod(7.0 * route_x + 3.0 * st.position_m[:, 1], 0.5 * math.pi)
    turn = np.mod(heading_rad(st.orientation) - expected + 0.25 * math.pi, 0.5 * math.pi)
    np.testing.assert_allclose(turn, 0.25 * math.pi, atol=1e-9)


@pytest.mark.parametrize(("yaw", "fits"), [(0.0, True), (0.25 * math.pi, False)])
def test_an_entering_square_is_checked_on_its_outline(yaw: float, fits: bool) -> None:
    """Two squares of 10 cm 1 cm apart along x, the second entering after the first: flat on
    their outlines are clear (their circumscribed disks, and their area-equal disks, overlap),
    so both stream in; corner on the corners overlap by 3 cm and the second is dropped."""
    assert 2.0 * R_EQ > SIDE + 0.01  # the area-equal disks would clash
    sim, window, n0 = _run(_two(yaw, 0.01), 0.7)  # it waits until 4 R inside the inlet
    assert n0 == 1
    assert sim.state.n_floes == (2 if fits else 1)
    assert window.dropped == (0 if fits else 1)
    if fits:
        gap = np.diff(sim.state.position_m[:, 0])[0]
        assert gap == pytest.approx(SIDE + 0.01, abs=1e-9)  # never touched


def test_outlines_follow_the_heading_and_the_window_refuses_another_shape() -> None:
    """`prism_outlines_m` turns the N-gon of the floe's area by its heading; a cylinder model in
    a square window (or prisms in a disk window) is refused naming the fix."""
    q = level_orientation(np.array([0.3]))
    assert heading_rad(q)[0] == pytest.approx(0.3, abs=1e-15)
    out = prism_outlines_m(4, np.array([R_EQ]), np.array([[1.0, 2.0, -0.01]]), q)
    shifted = SQUARE.outline_m(SIDE * SIDE, 0.3) + np.array([1.0, 2.0])
    np.testing.assert_allclose(out[0], shifted, atol=1e-15)
    square = RigidIceWindow(PolygonIceWindow(DOMAIN, _two(0.0, 0.01), SQUARE, thickness_m=H))
    with pytest.raises(FloeflowError, match="from_prisms"):
        square.fill(RigidFloeModel.from_disks(radius_m=np.zeros(0), thickness_m=H))
    disks = RigidIceWindow(IceWindow(DOMAIN, _lattice(0.15), thickness_m=H))
    with pytest.raises(FloeflowError, match="prism_sides = 4"):
        disks.fill(_template())
