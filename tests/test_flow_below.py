"""The flow below the free surface (`FlowField.sample_below`): the uniform stream, the double body
(stream far away, no flow through the hull, continuity), the surface left as it was, and the wave
part decaying as exp(k z) per Fourier component."""

from __future__ import annotations

import math

import numpy as np
import pytest

from floeflow.constants import GRAVITY_M_S2
from floeflow.errors import FloeflowError
from floeflow.flow import FlowField, GriddedFlow, UniformFlow, build_flow
from floeflow.flow.grid import FlowGrid, KelvinGrid
from floeflow.flow.subsurface import (
    SubsurfaceField,
    below_and_pressure_acceleration,
    null_double_body,
    pressure_acceleration,
    wave_levels,
)
from flow_helpers import WigleyHull

WIGLEY = WigleyHull(2.0, 0.25, 0.125)
KW = {"froude": 0.3, "spacing_m": 0.02, "domain_m": (-2.5, 1.5, 1.0), "panels": (32, 6)}


@pytest.fixture(scope="module")
def rigid_lid() -> GriddedFlow:
    flow = build_flow(WIGLEY, mode="rigid-lid", below_surface=True, **KW)
    assert isinstance(flow, GriddedFlow)
    return flow


@pytest.fixture(scope="module")
def waves() -> GriddedFlow:
    flow = build_flow(WIGLEY, mode="waves", below_surface=True, smallest_floe_m=0.15, **KW)
    assert isinstance(flow, GriddedFlow)
    return flow


def _divergence(flow: FlowField, pts: np.ndarray, step_m: float = 1e-3) -> tuple:
    """div V by central differences and the sum of the |diagonal terms| [1/s] at pts (n, 3)."""
    div = np.zeros(len(pts))
    scale = np.zeros(len(pts))
    for a in range(3):
        d = np.zeros(3)
        d[a] = step_m
        hi = flow.sample_below_packed(*(pts + d).T)[:, a]
        lo = flow.sample_below_packed(*(pts - d).T)[:, a]
        g = (hi - lo) / (2.0 * step_m)
        div += g
        scale += np.abs(g)
    return div, scale


def test_uniform_flow_below_is_the_stream() -> None:
    flow = UniformFlow(speed_m_s=0.8)
    assert isinstance(flow, FlowField)
    s = flow.sample_below(np.array([0.0, 1.0]), np.array([0.5, -2.0]), np.array([-0.1, -1.0]))
    np.testing.assert_array_equal(s.u, [-0.8, -0.8])
    np.testing.assert_array_equal(np.concatenate([s.v, s.w, s.dynamic_head]), np.zeros(6))


def test_surface_only_flow_refuses_to_sample_below() -> None:
    flow = build_flow(WIGLEY, mode="rigid-lid", **KW)
    assert isinstance(flow, GriddedFlow) and flow.subsurface is None
    with pytest.raises(FloeflowError, match="below_surface=True"):
        flow.sample_below(np.zeros(1), np.zeros(1), -np.ones(1))


def test_the_surface_field_is_unchanged_bit_for_bit(rigid_lid: GriddedFlow) -> None:
    plain = build_flow(WIGLEY, mode="rigid-lid", **KW)
    assert isinstance(plain, GriddedFlow)
    np.testing.assert_array_equal(plain.values, rigid_lid.values)
    rng = np.random.default_rng(1)
    x, y = rng.uniform(-2.4, 1.4, 300), rng.uniform(-0.9, 0.9, 300)
    surface = rigid_lid.sample_packed(x, y)
    below = rigid_lid.sample_below_packed(x, y, np.zeros_like(x))
    np.testing.assert_array_equal(below[:, :2], surface[:, :2])
    above = rigid_lid.sample_below_packed(x, y, np.full_like(x, 0.02))  # in a crest: as z = 0
    np.testing.assert_array_equal(above, below)


def test_double_body_far_from_the_hull_is_the_stream(rigid_lid: GriddedFlow) -> None:
    assert rigid_lid.subsurface is not None
    grid = rigid_lid.subsurface.double_body
    corner = grid.velocity[0, -1, 0]  # aft end of the box, outer side, floor
    np.testing.assert_allclose(corner, [-1.0, 0.0, 0.0], atol=0.01)
    mid_side = grid.velocity[grid.velocity.shape[0] // 2, 5, -1]  # beside the hull: faster
    assert mid_side[0] < -1.02


def test_double_body_flow_below_far_away_is_the_stream(rigid_lid: GriddedFlow) -> None:
    U = rigid_lid.speed_m_s
    s = rigid_lid.sample_below_packed(
        np.array([-2.4, 0.0]), np.array([0.95, 0.95]), -0.3 * np.ones(2)
    )
    np.testing.assert_allclose(s[:, :3], [[-U, 0.0, 0.0]] * 2, atol=0.02 * U)


def test_no_flow_through_the_hull(rigid_lid: GriddedFlow) -> None:
    """The Neumann condition of the panels: at points 2 mm off the Wigley surface the velocity is
    tangential to it, |V.n| a few percent of U at most, while |V| is about U."""
    rng = np.random.default_rng(4)
    x = rng.uniform(-0.8, 0.8, 300)
    z = rng.uniform(-0.11, -0.01, 300)
    b, L, T = 0.5 * WIGLEY.beam_m, WIGLEY.lpp_m, WIGLEY.draught_m
    y = WIGLEY.half_breadth(x, z)
    n = np.stack(
        [
            -b * (-8 * x / L**2) * (1 - (z / T) ** 2),
            np.ones_like(x),
            b * (1 - (2 * x / L) ** 2) * 2 * z / T**2,
        ],
        axis=1,
    )
    n /= np.linalg.norm(n, axis=1)[:, None]
    p = np.stack([x, y, z], axis=1) + 0.002 * n
    V = rigid_lid.sample_below_packed(*p.T)[:, :3]
    U = rigid_lid.speed_m_s
    vn = np.abs(np.sum(V * n, axis=1)) / U
    assert np.median(np.linalg.norm(V, axis=1)) == pytest.approx(U, rel=0.1)
    assert np.median(vn) < 0.02 and np.percentile(vn, 90) < 0.06


@pytest.mark.parametrize("mode", ["rigid-lid", "waves"])
def test_continuity_below_the_surface(
    mode: str, rigid_lid: GriddedFlow, waves: GriddedFlow
) -> None:
    """div V = 0 by central differences within a beam of the hull, to a few percent of its terms
    (the surface flow and the grids below it are interpolated separately: not exactly zero)."""
    flow = rigid_lid if mode == "rigid-lid" else waves
    rng = np.random.default_rng(2)
    pts = rng.uniform([-0.9, 0.16, -0.16], [0.9, 0.35, -0.01], size=(300, 3))
    div, scale = _divergence(flow, pts)
    rel = np.abs(div) / scale
    assert np.median(rel) < 0.06 and np.percentile(rel, 90) < 0.25


def test_rigid_lid_dynamic_head_at_the_surface_is_the_lid_pressure(rigid_lid: GriddedFlow) -> None:
    """At z = 0 the dynamic head of a rigid lid is the lid's pressure head, whose gradient the
    surface sample carries (deta_dx, deta_dy)."""
    rng = np.random.default_rng(3)
    x, y = rng.uniform(-1.6, 1.2, 200), rng.uniform(0.25, 0.8, 200)
    h = 1e-3
    head = lambda xx, yy: rigid_lid.sample_below_packed(xx, yy, np.zeros_like(xx))[:, 3]  # noqa: E731
    gx = (head(x + h, y) - head(x - h, y)) / (2 * h)
    ref = rigid_lid.sample_packed(x, y)[:, 3]
    assert np.sqrt(np.mean((gx - ref) ** 2)) < 0.1 * np.sqrt(np.mean(ref**2))


def test_waves_dynamic_pressure_vanishes_at_the_free_surface(waves: GriddedFlow) -> None:
    """Under a free surface p = rho g (eta - z) at z = 0 to first order: the dynamic head there is
    small against the elevation."""
    rng = np.random.default_rng(5)
    x, y = rng.uniform(-2.5, 0.5, 400), rng.uniform(0.3, 1.0, 400)
    head = waves.sample_below_packed(x, y, np.zeros_like(x))[:, 3]
    eta = waves.sample_packed(x, y)[:, 2]
    assert np.sqrt(np.mean(head**2)) < 0.1 * np.sqrt(np.mean(eta**2))


def _one_component_levels(ix: int, iy: int, speed_m_s: float):
    """Wave levels of a single Fourier component phi = A cos(kx x + ky y) on a 2.56 m box."""
    n, dx = 128, 0.02
    out = FlowGrid(x0=-1.0, y0=-1.0, dx=dx, dy=dx, nx=101, ny=101)
    kg = KelvinGrid(
        out=out, nx_fft=n, ny_fft=n, fft_x0=-1.0, damping_length_m=1.0, filter_length_m=None
    )
    phi_hat = np.zeros((n, n // 2 + 1), dtype=np.complex128)
    phi_hat[iy, ix] = 1e-3 * n * n * dx * dx  # amplitude ~ 2e-3 m^2/s after the 1/(dx dy) scale
    levels = wave_levels(phi_hat, kg, speed_m_s, floor_m=-0.3, box_m=(-1.0, 1.0, 1.0))
    k = 2 * math.pi / (n * dx) * math.hypot(ix, iy)
    return SubsurfaceField(speed_m_s, null_double_body(), levels, -0.3), k


@pytest.mark.parametrize(("ix", "iy"), [(5, 3), (16, 12)])
def test_a_wave_component_decays_as_exp_kz(ix: int, iy: int) -> None:
    """A single Fourier component of the wave potential decays as exp(k z) (k = 1.5 k0 and
    5.1 k0 at U = 1 m/s), to 0.1 % of its surface amplitude; |w| / |u| = k / kx."""
    field, k = _one_component_levels(ix, iy, 1.0)
    rng = np.random.default_rng(6)
    x, y = rng.uniform(-0.9, 0.9, 50), rng.uniform(-0.9, 0.9, 50)
    surf, _ = field.velocity_change(x, y, np.zeros_like(x))
    assert np.all(surf == 0.0)
    top = field.waves.velocity[-1]
    u0 = np.array(
        [_top_level(top[..., 0], field.waves, xi, yi) for xi, yi in zip(x, y, strict=True)]
    )
    _, w0 = field.velocity_change(x, y, np.zeros_like(x))
    assert np.abs(w0).max() == pytest.approx(
        k / (2 * math.pi / 2.56 * ix) * np.abs(u0).max(), rel=0.02
    )
    for z in (-0.01, -0.04, -0.1, -0.2):
        d, w = field.velocity_change(x, y, np.full_like(x, z))
        decay = math.exp(k * z)
        np.testing.assert_allclose(u0 + d[:, 0], u0 * decay, atol=1e-3 * np.abs(u0).max())
        np.testing.assert_allclose(w, w0 * decay, atol=1e-3 * np.abs(w0).max())


def _top_level(grid: np.ndarray, w, x: float, y: float) -> float:
    """The top level's u at (x, y) through the same Catmull-Rom sampler (a z = 0 read)."""
    from floeflow.flow.kernels import accumulate_point

    acc = np.zeros(1)
    g = np.ascontiguousarray(grid[..., None], dtype=np.float64)
    accumulate_point(g, w.x0_m, w.y0_m, w.dx_m, w.dy_m, x, y, np.zeros(1), True, 1.0, acc)
    return float(acc[0])


def test_pressure_acceleration_of_a_rigid_lid_is_the_lid_gradient(rigid_lid: GriddedFlow) -> None:
    """At z = 0 the horizontal -grad(p_dyn) / rho is -g times the lid head gradient the planar
    model uses; below the bow's stagnation point the dynamic pressure pushes water forward
    (+x), and the uniform stream has none."""
    rng = np.random.default_rng(8)
    x, y = rng.uniform(-1.6, 1.2, 200), rng.uniform(0.25, 0.8, 200)
    acc = pressure_acceleration(rigid_lid, x, y, np.zeros_like(x))
    lid = -9.81 * rigid_lid.sample_packed(x, y)[:, 3:5]
    assert np.sqrt(np.mean((acc[:, :2] - lid) ** 2)) < 0.1 * np.sqrt(np.mean(lid**2))
    ahead = pressure_acceleration(rigid_lid, np.array([1.08]), np.array([0.0]), np.array([-0.05]))
    assert ahead[0, 0] > 0.0
    none = pressure_acceleration(UniformFlow(speed_m_s=1.0), x, y, -0.1 * np.ones_like(x))
    np.testing.assert_array_equal(none, 0.0)


def test_one_packed_call_gives_the_seven_separate_samples_bit_for_bit(waves: GriddedFlow) -> None:
    """The 6-DOF sampler's single ``sample_below_packed`` call over the floes and their
    pressure-gradient stencils gives the values of a call for the floes plus six stencil calls
    to the bit (each point is sampled on its own), at points near and below the Wigley bow,
    some above z = 0 (the one-sided z difference)."""
    rng = np.random.default_rng(3)
    x, y = rng.uniform(-1.2, 1.3, 300), rng.uniform(-0.6, 0.6, 300)
    z = rng.uniform(-0.15, 0.01, 300)
    below, acc = below_and_pressure_acceleration(waves, x, y, z)
    np.testing.assert_array_equal(below, waves.sample_below_packed(x, y, z))
    h = 0.005
    zs = np.minimum(z, 0.0)

    def head(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
        return waves.sample_below_packed(a, b, c)[:, 3]

    z_hi = np.minimum(zs + h, 0.0)
    z_lo = z_hi - 2.0 * h
    separate = np.c_[
        (head(x + h, y, zs) - head(x - h, y, zs)) / (2.0 * h),
        (head(x, y + h, zs) - head(x, y - h, zs)) / (2.0 * h),
        (head(x, y, z_hi) - head(x, y, z_lo)) / (z_hi - z_lo),
    ]
    np.testing.assert_array_equal(acc, -GRAVITY_M_S2 * separate)
    np.testing.assert_array_equal(pressure_acceleration(waves, x, y, z), acc)
