"""Rankine-source panel method with Dawson's free surface (floeflow.flow.rankine).

Small problems only (a coarse Wigley hull, under 2,000 panels, a few seconds each); the
resolution studies and the figures are in validation/rankine_wigley.py and
validation/rankine_kcs.py.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from floeflow.constants import GRAVITY_M_S2, Water
from floeflow.errors import FloeflowError
from floeflow.flow.rankine import (
    Resolution,
    check_hull_triangles,
    panels_per_wavelength,
    solve_dawson,
)
from floeflow.flow.rankine.free_surface import free_surface_grid
from floeflow.flow.rankine.operators import lagrange_derivative_weights, upstream_weights
from floeflow.flow.rankine.solve import LinearSolver, free_surface_blocks
from floeflow.flow.rankine.stern import FairedStern
from floeflow.flow.rankine.viscous import BoundaryLayer, DisplacementBody
from floeflow.hull import Hull
from floeflow.resistance import michell_wave_resistance, open_water_resistance

L, B, T = 4.0, 0.4, 0.25  # the standard Wigley proportions L/B = 10, B/T = 1.6
COARSE = Resolution(
    panels_per_wavelength=12.0, max_panel_length_lpp=0.05, max_free_surface_panels=1500
)
MEDIUM = Resolution(
    panels_per_wavelength=18.0, max_panel_length_lpp=0.035, max_free_surface_panels=1500
)


def speed(froude: float, lpp: float = L) -> float:
    return froude * math.sqrt(GRAVITY_M_S2 * lpp)


@pytest.fixture(scope="module")
def wigley() -> Hull:
    return Hull.wigley(L, B, T)


@pytest.fixture(scope="module")
def wigley_030(wigley: Hull):
    return solve_dawson(wigley, speed(0.30), resolution=COARSE)


@pytest.mark.parametrize("points", [3, 4])
def test_upstream_operator_is_exact_for_its_polynomials_on_uneven_spacing(points: int) -> None:
    s = np.array([0.0, 0.13, 0.31, 0.36, 0.62, 0.8, 1.1])
    w = upstream_weights(s, points)
    c = [2.0, -1.0, 3.0, -1.5][:points]  # degree points - 1
    f = sum(ck * s**k for k, ck in enumerate(c))
    df = sum(k * ck * s ** (k - 1) for k, ck in enumerate(c) if k > 0)
    for i in range(s.size - points + 1):  # rows whose points all lie on the line
        assert w[i] @ f[i : i + points] == pytest.approx(df[i], rel=1e-12, abs=1e-12)
    # points past the upstream end count as undisturbed: zero values there
    assert lagrange_derivative_weights(np.array([0.0, 1.0]), 0.0) == pytest.approx([-1.0, 1.0])


def test_resolution_rule_gets_the_target_panels_per_wavelength(wigley: Hull) -> None:
    u = speed(0.35)
    rule = Resolution(panels_per_wavelength=15.0, max_panel_length_lpp=0.1)
    g = free_surface_grid(wigley, u, rule)
    assert g.panels_per_wavelength == pytest.approx(15.0)
    assert g.wavelength_m == pytest.approx(2 * math.pi * u * u / GRAVITY_M_S2)
    capped = free_surface_grid(wigley, u, Resolution(panels_per_wavelength=15.0))
    assert capped.panel_length_m == pytest.approx(0.025 * L)  # the hull's 40 columns
    tight = free_surface_grid(wigley, u, Resolution(max_free_surface_panels=300))
    assert tight.n_panels <= 300
    assert tight.panels_per_wavelength < 15.0


def test_unresolvable_speed_is_refused_with_the_fix(wigley: Hull) -> None:
    with pytest.raises(FloeflowError, match="max_free_surface_panels to about"):
        solve_dawson(wigley, speed(0.06), resolution=Resolution(max_free_surface_panels=2000))


def test_no_waves_ahead_of_the_bow(wigley_030) -> None:
    """The upstream operator is the radiation condition: beyond 0.1 Lpp ahead of the bow the
    surface carries only the hull's local rise (under 4 % of the largest elevation, 3.1 %
    here, and of one sign along every line: no wave), while the waves behind the stern are of
    the bow wave's size."""
    zeta, _ = wigley_030.surface_fields()
    fs = wigley_030.free_surface
    x = fs.centroid[:, 0]
    ahead = np.abs(zeta[x > 0.6 * L]).max()
    behind = np.abs(zeta[x < -0.6 * L]).max()
    assert ahead < 0.04 * np.abs(zeta).max()
    rows = fs.field(zeta)[:, fs.field(x)[0] > 0.6 * L]
    assert np.all(rows > 0.0) or np.all(rows < 0.0)
    assert behind > 0.3 * np.abs(zeta).max()


def test_hull_is_a_stream_surface_and_far_field_is_the_stream(wigley_030) -> None:
    """Neumann condition just outside the hull (0.002 Lpp off the panel centres): the normal
    velocity is a small fraction of U; far below, the velocity is the stream (-U, 0, 0)."""
    sol = wigley_030
    u = sol.speed_m_s
    n = sol.hull.normal[::5]
    near = sol.hull.centroid[::5] + 0.002 * L * n
    vn = np.sum(sol.velocity(near) * n, axis=1)
    assert np.median(np.abs(vn)) < 0.03 * u
    deep = sol.velocity(np.array([[0.0, 0.0, -3.0 * L]]))[0]
    assert deep == pytest.approx([-u, 0.0, 0.0], abs=0.01 * u)


def test_dalembert_double_body_has_no_drag(wigley_030) -> None:
    """The double body alone (rigid lid) has zero drag in exact theory; its discrete pressure
    integral is under 5 % of the wave resistance."""
    sol = wigley_030
    n = sol.hull.normal
    v = sol.double_body_velocity(sol.hull.centroid, np.arange(sol.n_hull, dtype=np.int64))
    v -= np.sum(v * n, axis=1, keepdims=True) * n
    p = 0.5 * (sol.speed_m_s**2 - np.sum(v * v, axis=1))
    drag = 2.0 * np.sum(p * n[:, 0] * sol.hull.area)
    assert abs(drag) < 0.05 * sol.wave_resistance_n(1.0)


@pytest.mark.parametrize("froude", [0.25, 0.30])
def test_wigley_cw_in_band_of_michell(wigley: Hull, froude: float) -> None:
    """Wigley at Fn 0.25 and 0.30, 18 panels per wavelength (about 1,000-2,000 free-surface
    panels): Cw by pressure integration within 20 % of Michell's thin-ship value for this
    slender hull (10^3 Cw = 1.06 and 2.14; the integral is checked against its closed form and
    Doctors & Beck 1987 in tests/test_michell.py). Measured: 1.27 and 1.87."""
    u = speed(froude)
    s = wigley.particulars().wetted_surface_m2
    q = 0.5 * Water().density_kg_m3 * u * u * s
    cw = solve_dawson(wigley, u, resolution=MEDIUM).wave_resistance_n() / q
    assert cw == pytest.approx(michell_wave_resistance(wigley, u) / q, rel=0.20)


def test_thin_hull_limit_is_michell() -> None:
    """B/L = 0.02: the double-body perturbation vanishes and Dawson's method becomes the
    Neumann-Kelvin thin-ship problem, so Cw / (B/L)^2 tends to Michell's (1.15 times it on
    this coarse grid, 1.14 with the grid-line form of the condition; 1.25 at 18 panels per
    wavelength with either)."""
    thin = Hull.wigley(L, 0.08, T)
    u = speed(0.32)
    sol = solve_dawson(thin, u, resolution=COARSE)
    assert sol.wave_resistance_n() == pytest.approx(michell_wave_resistance(thin, u), rel=0.2)


def test_wave_resistance_grid_convergence_trend(wigley: Hull) -> None:
    """Fn 0.35 at 9, 12 and 16 panels per wavelength: the changes shrink."""
    u = speed(0.35)
    r = [
        solve_dawson(
            wigley,
            u,
            resolution=Resolution(
                panels_per_wavelength=p, max_panel_length_lpp=0.1, max_free_surface_panels=1500
            ),
        ).pressure_resistance_n()
        for p in (9.0, 12.0, 16.0)
    ]
    assert abs(r[2] - r[1]) < abs(r[1] - r[0])


def test_bow_wave_rises_and_stern_fairing_is_left_alone_for_wigley(wigley, wigley_030) -> None:
    x, zeta = wigley_030.wave_profile()
    u = wigley_030.speed_m_s
    head = 2.0 * GRAVITY_M_S2 * zeta / u**2
    bow = head[x > 0.4 * L]
    assert 0.15 < bow.max() < 0.6  # 2 g zeta / U^2 of the bow crest (stagnation gives 1)
    assert not FairedStern(wigley).faired
    assert FairedStern(Hull.kcs()).faired  # its waterline ends bluntly at the transom


def test_inverted_and_holed_hull_panels_are_refused(wigley_030) -> None:
    tri = wigley_030.hull.triangles
    assert check_hull_triangles(tri, L).shape == tri.shape
    with pytest.raises(FloeflowError, match="reverse the triangle corner order"):
        check_hull_triangles(tri[:, ::-1], L)
    holed = np.delete(tri, np.arange(200, 206), axis=0)
    with pytest.raises(FloeflowError, match="hole"):
        check_hull_triangles(holed, L)


def test_open_water_panel_model_and_its_fallback(wigley: Hull) -> None:
    """--wave-model panel: Cw from the panels where they resolve the waves, Michell (and said
    so) where they do not."""
    u = [speed(0.05), speed(0.30)]
    r = open_water_resistance(
        wigley, u, form_factor=1.0, wave_model="panel", panel_resolution=COARSE
    )
    assert r.wave_models == ("michell (panel unresolved)", "panel")
    rho = Water().density_kg_m3
    q = 0.5 * rho * u[1] ** 2 * r.wetted_surface_m2
    sol = solve_dawson(wigley, u[1], resolution=COARSE)
    assert r.cw[1] == pytest.approx(sol.wave_resistance_n(rho) / q, rel=1e-9)
    assert r.cw[0] == pytest.approx(
        michell_wave_resistance(wigley, u[0]) / (0.5 * rho * u[0] ** 2 * r.wetted_surface_m2)
    )


def test_port_starboard_symmetry_and_decay_with_depth(wigley_030) -> None:
    """Mirror images make the field symmetric: u, w even and v odd in y; the wave velocity
    decays with depth below the bow wave (deep-water waves fall off like exp(k z))."""
    sol = wigley_030
    p = np.array([[0.3 * L, 0.15 * L, -0.02 * L], [-0.7 * L, 0.3 * L, -0.05 * L]])
    v_port = sol.velocity(p)
    v_stbd = sol.velocity(p * np.array([1.0, -1.0, 1.0]))
    assert v_stbd[:, [0, 2]] == pytest.approx(v_port[:, [0, 2]], abs=1e-12)
    assert v_stbd[:, 1] == pytest.approx(-v_port[:, 1], abs=1e-12)
    depths = np.array([0.01, 0.05, 0.15]) * L
    pts = np.stack([np.full(3, -0.8 * L), np.full(3, 0.2 * L), -depths], axis=1)
    w = np.linalg.norm(sol.wave_velocity(pts), axis=1)
    assert w[0] > w[1] > w[2]


def test_free_hull_sinks_and_waterplane_is_the_hulls(wigley: Hull, wigley_030) -> None:
    """A ship in steady motion sinks (the double body's suction under the bilge); at Fn 0.30
    the Wigley hull's estimated sinkage is of order 1e-3 Lpp, downwards. The waterplane used
    for the restoring force is the hull's own (2/3 L B for the parabolic waterline)."""
    sinkage, trim = wigley_030.sinkage_trim()
    assert -1e-2 * L < sinkage < -1e-4 * L
    assert abs(trim) < 0.02  # rad
    fs = wigley_030.free_surface
    dx = np.diff(fs.nodes[:, 0, 0])
    a_wp = float(np.sum(2.0 * fs.waterline_y * dx))
    assert a_wp == pytest.approx(2.0 / 3.0 * L * B, rel=0.02)


def test_kcs_stern_fairing_joins_the_waterline_smoothly_and_closes_monotonely() -> None:
    """A kink where the fairing meets the hull is a concave corner: the double-body flow
    stagnates in it (2 g zeta / U^2 = 0.91 at the KCS waterline's aft end at Fr 0.195, and the
    waterline term of the resistance turned a thrust). Y and dY/dx must be continuous there
    and the closure must fall monotonely to zero."""
    kcs = Hull.kcs()
    body = FairedStern(kcs)
    lpp = kcs.lpp_m
    x = np.linspace(-0.62 * lpp, -0.35 * lpp, 5401)
    dx = x[1] - x[0]
    for z in (0.0, -0.02 * kcs.draught_m):
        y = body.half_breadth(x, np.full_like(x, z))
        real = body.is_real(x, np.full_like(x, z))
        j = int(np.flatnonzero(real)[0])  # the junction
        slope = np.diff(y) / dx
        assert np.all(slope >= -1e-9 * kcs.beam_m / dx)  # monotone, no hollow
        assert y[j - 1] > 0.0
        # the slope jump across the junction is small against the slope itself
        assert abs(slope[j] - slope[j - 2]) < 0.15 * abs(slope[j])


def test_kcs_stern_crest_follows_the_flow_not_the_grid_lines_and_cw_is_a_drag() -> None:
    """KCS 1:31.6 at Fr 0.26, default panels. Along the grid lines (the old form of Dawson's
    condition, `free_surface_condition="grid-line"`) the lines' turn at the stern reads as a
    deceleration of the flow and raises a crest behind the stern of 3.2 times the bow crest
    (2 g zeta / U^2 0.76 against 0.24). Along the double-body flow it is 1.4 times (0.33
    against 0.23), the waterline's stern crest below the bow's, and C_W stays a drag."""
    kcs = Hull.kcs(scale=31.5994)
    lpp = kcs.lpp_m
    u = 0.26 * math.sqrt(GRAVITY_M_S2 * lpp)
    crest = {}
    for form in ("streamline", "grid-line"):
        sol = solve_dawson(kcs, u, free_surface_condition=form)
        zeta = 2.0 * GRAVITY_M_S2 * sol.surface_fields()[0] / u**2
        x = sol.free_surface.centroid[:, 0]
        crest[form] = zeta[x < -0.4 * lpp].max() / zeta[x > 0.3 * lpp].max()
        if form == "streamline":
            xw, zw = sol.wave_profile()
            bow = zw[xw > 0.3 * lpp].max()
            assert 0.15 < 2.0 * GRAVITY_M_S2 * bow / u**2 < 0.6
            assert zw[xw < -0.4 * lpp].max() < bow
            assert sol.wave_resistance_n() > 0.0
            assert sol.waterline_resistance_n() > 0.0
    assert crest["streamline"] < 1.6
    assert crest["grid-line"] > 2.5


def test_displacement_body_thickens_by_the_flat_plate_delta_star_and_leaves_a_wake() -> None:
    """The viscous displacement body: Y + delta* on the hull, delta* growing as the run from
    the stem to the power 0.8 (delta* = 0.046 s Re_s^-0.2, Schlichting 1979), the trailing
    edge's delta* frozen in the wake behind the stern, nothing ahead of the bow; the wake is
    left out of the pressure integral."""
    hull = Hull.wigley(L, B, T)
    u = speed(0.30)
    body = DisplacementBody(FairedStern(hull), u, BoundaryLayer(kinematic_viscosity_m2_s=1e-6))
    z = np.full(4, -0.3 * T)
    x = np.array([0.25, 0.0, -0.5 + 1e-3, -0.9]) * L  # on the hull, at the stern, in the wake
    thick = body.half_breadth(x, z) - hull.half_breadth(x, z)
    run = 0.5 * L - x[:3]  # the Wigley's waterlines all start at the stem x = L/2
    assert thick[1] / thick[0] == pytest.approx((run[1] / run[0]) ** 0.8, rel=0.01)
    assert thick[3] == pytest.approx(thick[2], rel=2e-3)  # frozen wake
    re_l = u * L / 1e-6
    assert thick[2] / L == pytest.approx(0.37 / 8 * re_l**-0.2, rel=0.01)
    assert body.half_breadth(np.array([0.51 * L]), np.array([-0.3 * T]))[0] == 0.0
    assert list(body.is_real(x, z)) == [True, True, True, False]


def test_displacement_body_changes_the_wigley_cw_little() -> None:
    """A slender hull's boundary layer is thin against its beam (delta* = 0.2 % of L at its
    stern): the wave resistance moves by under 3 % at Fn 0.25 and 0.30."""
    hull = Hull.wigley(L, B, T)
    bl = BoundaryLayer(kinematic_viscosity_m2_s=Water().kinematic_viscosity_m2_s)
    for fn in (0.25, 0.30):
        u = speed(fn)
        bare = solve_dawson(hull, u, resolution=MEDIUM).wave_resistance_n()
        thick = solve_dawson(hull, u, resolution=MEDIUM, boundary_layer=bl).wave_resistance_n()
        assert thick == pytest.approx(bare, rel=0.03)


def test_kcs_flat_plate_displacement_body_leaves_cw_at_fr026_nearly_unchanged() -> None:
    """KCS 1:31.6 at Fr 0.26: the flat-plate delta* at the stern (1.3 cm) is 2.5 % of the
    half-beam, so the displacement body moves C_W by under 5 % and it stays a drag."""
    kcs = Hull.kcs(scale=31.5994)
    u = 0.26 * math.sqrt(GRAVITY_M_S2 * kcs.lpp_m)
    bl = BoundaryLayer(kinematic_viscosity_m2_s=1.27e-6)
    bare = solve_dawson(kcs, u).wave_resistance_n()
    thick = solve_dawson(kcs, u, boundary_layer=bl)
    assert thick.wave_resistance_n() == pytest.approx(bare, rel=0.05)
    assert thick.wave_resistance_n() > 0.0
    assert not np.any(thick.real_hull[thick.hull.centroid[:, 0] < -0.52 * kcs.lpp_m])


def test_gmres_with_block_jacobi_reproduces_dense_lu(wigley: Hull) -> None:
    """The preconditioned GMRES solve gives the dense LU's source strengths (relative residual
    1e-10) and wave resistance, in fewer iterations than a tenth of the unknowns; the blocks
    are whole free-surface lines that tile the rows."""
    u = speed(0.30)
    lu = solve_dawson(wigley, u, resolution=COARSE, solver=LinearSolver(method="lu"))
    it = solve_dawson(wigley, u, resolution=COARSE, solver=LinearSolver(method="gmres", rtol=1e-10))
    assert it.solve_info["method"] == "gmres"
    assert it.solve_info["iterations"] < 0.1 * (it.n_hull + it.n_free_surface)
    scale = np.abs(lu.sigma).max()
    assert np.abs(it.sigma - lu.sigma).max() < 1e-7 * scale
    assert it.wave_resistance_n() == pytest.approx(lu.wave_resistance_n(), rel=1e-7)
    fs = it.free_surface
    blocks = free_surface_blocks(fs.line_start, 500)
    assert blocks[0][0] == 0 and blocks[-1][1] == fs.n_panels
    assert all(b0[1] == b1[0] for b0, b1 in itertools.pairwise(blocks))
    assert all(a in fs.line_start and b in fs.line_start for a, b in blocks)
    assert max(b - a for a, b in blocks) <= max(500, fs.nx)


def test_gmres_that_cannot_converge_says_what_to_do(wigley: Hull) -> None:
    with pytest.raises(FloeflowError, match=r"raise LinearSolver\.max_iterations"):
        solve_dawson(
            wigley,
            speed(0.30),
            resolution=COARSE,
            solver=LinearSolver(method="gmres", restart=2, max_iterations=1, block_rows=1),
        )
    with pytest.raises(FloeflowError, match="method must be one of"):
        LinearSolver(method="cholesky")


def test_default_budget_gives_the_kcs_15_panels_per_wavelength_at_fr0152() -> None:
    """The default 10,000 free-surface panels (a GMRES-sized system) resolve the KCS's
    transverse waves at Fr 0.152 with 15 panels per wavelength, at either model scale."""
    for scale in (31.5994, 52.667):
        kcs = Hull.kcs(scale=scale)
        u = 0.152 * math.sqrt(GRAVITY_M_S2 * kcs.lpp_m)
        assert panels_per_wavelength(kcs, u) >= 15.0 - 1e-6


def test_single_precision_gmres_keeps_the_wave_resistance_to_four_digits(wigley: Hull) -> None:
    """A float32 matrix (half the memory) solved by GMRES to a relative residual of 1e-5
    gives the float64 LU's wave resistance within 1e-4 and its wave profile within 1e-3 of
    the bow crest."""
    u = speed(0.30)
    lu = solve_dawson(wigley, u, resolution=COARSE, solver=LinearSolver(method="lu"))
    single = LinearSolver(method="gmres", precision="float32")
    s32 = solve_dawson(wigley, u, resolution=COARSE, solver=single)
    assert s32.solve_info["relative_residual"] <= 1e-4
    assert s32.wave_resistance_n() == pytest.approx(lu.wave_resistance_n(), rel=1e-4)
    _, z64 = lu.wave_profile()
    _, z32 = s32.wave_profile()
    assert np.abs(z32 - z64).max() < 1e-3 * np.abs(z64).max()
    with pytest.raises(FloeflowError, match="precision must be one of"):
        LinearSolver(precision="float16")


def _kcs_stern_grid():
    """The default free-surface grid of the faired KCS at Fr 0.195 (no solve)."""
    kcs = Hull.kcs(scale=31.5994)
    return kcs, free_surface_grid(FairedStern(kcs), speed(0.195, kcs.lpp_m))


def test_flow_derivative_is_v_dot_grad_where_the_grid_lines_cross_the_flow() -> None:
    """V . grad q on the KCS grid, whose lines turn with the stern's waterline: the sparse
    operator (upstream along the lines + cross-line) matches the analytic value of a
    quadratic q for a flow V that crosses the lines, where the grid-line derivative
    (V . t) dq/dl, the old form of Dawson's condition, is off by the crossing angle."""
    kcs, fs = _kcs_stern_grid()
    lpp = kcs.lpp_m
    x, y = fs.centroid[:, 0] / lpp, fs.centroid[:, 1] / lpp
    q = x**2 + 3.0 * x * y - 2.0 * y**2  # [-], of (x, y) in Lpp
    v = np.zeros((fs.n_panels, 3))
    v[:, 0] = -1.0 + 0.3 * y
    v[:, 1] = 0.2 * np.sin(3.0 * x)
    exact = (v[:, 0] * (2.0 * x + 3.0 * y) + v[:, 1] * (3.0 * x - 4.0 * y)) / lpp
    along = (fs.flow_derivative(v) @ q) - exact
    t = fs.tangent
    crossing = np.abs(t[:, 0] * v[:, 1] - t[:, 1] * v[:, 0]) / np.linalg.norm(v, axis=1)
    stern = (x < -0.4) & (x > -0.6) & (y < 0.1)
    assert crossing[stern].max() > 0.5  # the lines cross the flow at up to 30 deg and more
    scale = np.abs(exact[stern]).max()
    assert np.abs(along[stern]).max() < 0.04 * scale  # 2.3 %: the lines curve
    # the derivative along the lines alone with the coefficient V . t (beta dropped)
    D_l = fs.flow_derivative(np.sum(v * t, axis=1)[:, None] * t)
    assert np.abs((D_l @ q - exact)[stern]).max() > 0.2 * scale  # 31 %


def test_surface_gradient_of_a_quadratic_field() -> None:
    """`FreeSurfaceGrid.gradient` from differences along and across the curved lines."""
    kcs, fs = _kcs_stern_grid()
    lpp = kcs.lpp_m
    x, y = fs.centroid[:, 0] / lpp, fs.centroid[:, 1] / lpp
    g = fs.gradient(x**2 - x * y + 2.0 * y**2) * lpp
    ex = np.stack([2.0 * x - y, -x + 4.0 * y], axis=1)
    assert np.abs(g[:, :2] - ex).max() < 0.02 * np.abs(ex).max()  # 1.2 % at a kink
    assert np.all(g[:, 2] == 0.0)


def test_wave_cut_recovers_havelock_resistance_of_a_synthetic_kelvin_spectrum(wigley) -> None:
    """The longitudinal cut against Havelock's R = pi rho U^2 int_0^{pi/2} |A|^2 cos^3 theta
    d theta (both sides) for free waves zeta = Re int A(theta) exp(i k0 sec^2 theta (x'
    cos theta + y sin theta)) d theta, A a smooth window over 17-69 deg (Fn 0.2 on the Wigley's
    length, the waves 2.8-5.5 y behind their origin). On the exact profile the transform,
    the taper and the tau-integral are within 1 % (0.1 %); through the panel grid (Clough-
    Tocher interpolation between the centroids) within 3 % at 0.15 and 0.2 Lpp (0.998,
    0.979; linear interpolation read 0.916, 0.851: it flattened the diverging waves on the
    wide outer rows)."""
    from floeflow.flow.rankine.wave_cut import longitudinal_cut_resistance, profile_cut_resistance

    u = speed(0.20)
    k0 = GRAVITY_M_S2 / u**2
    theta = np.linspace(0.0, 0.5 * np.pi, 801)[1:-1]
    amp = 0.004 * np.sin(np.pi * np.clip((theta - 0.3) / 0.9, 0.0, 1.0)) ** 2  # [m/rad]
    k = k0 / np.cos(theta) ** 2

    def zeta(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        phase = np.outer(x - 0.25 * L, k * np.cos(theta)) + np.outer(y, k * np.sin(theta))
        return (np.cos(phase) @ amp) * (theta[1] - theta[0])

    rho = 1000.0
    exact = np.pi * rho * u**2 * np.trapezoid(amp**2 * np.cos(theta) ** 3, theta)
    res = Resolution(
        panels_per_wavelength=18.0,
        max_panel_length_lpp=0.035,
        max_free_surface_panels=4000,
        downstream_lpp=2.0,
        side_lpp=0.5,
    )
    fs = free_surface_grid(wigley, u, res)
    h = fs.panel_length_m
    x = np.arange(-2.5 * L, 0.9 * L, 0.5 * h)
    for y_cut in (0.15 * L, 0.2 * L):
        line = profile_cut_resistance(
            x, zeta(x, np.full_like(x, y_cut)), u, rho, taper_m=0.2 * L, shortest_m=2.0 * h
        )
        assert line == pytest.approx(exact, rel=0.01)
    on_grid = zeta(fs.centroid[:, 0], fs.centroid[:, 1])
    for y_cut in (0.15 * L, 0.2 * L):
        cut = longitudinal_cut_resistance(fs, on_grid, u, y_cut, rho, taper_m=0.2 * L)
        assert cut == pytest.approx(exact, rel=0.03)


def test_unknown_free_surface_condition_is_refused_with_the_choices(wigley) -> None:
    with pytest.raises(FloeflowError, match="streamline"):
        solve_dawson(wigley, speed(0.3), resolution=COARSE, free_surface_condition="dawson")


def test_near_field_fallback_shrinks_the_free_surface_and_says_what_it_used(
    wigley: Hull,
) -> None:
    """Where the budget gives fewer than the minimum panels per wavelength on the default
    extent, the near field is solved on a free surface shrunk towards the hull that does give
    them, and the flow's ``near_field`` attribute names the panels per wavelength and extent."""
    from floeflow.flow import build_flow
    from floeflow.flow.rankine.near_field import (
        BLEND_LPP,
        SMALLEST_EXTENT,
        near_field_resolution,
    )

    low = Resolution(panels_per_wavelength=12.0, max_free_surface_panels=600)
    u = speed(0.15)  # 0.55 m waves on the 4 m hull
    assert panels_per_wavelength(wigley, u, low) < low.min_panels_per_wavelength
    chosen = near_field_resolution(wigley, u, low)
    assert chosen is not None
    assert SMALLEST_EXTENT <= chosen.extent_factor < 1.0
    r = chosen.resolution
    assert (r.upstream_lpp, r.downstream_lpp, r.side_lpp) == pytest.approx(
        (0.4 * chosen.extent_factor, 1.0 * chosen.extent_factor, 0.8 * chosen.extent_factor)
    )
    assert chosen.blend_lpp == pytest.approx(BLEND_LPP * chosen.extent_factor)
    grid = free_surface_grid(wigley, u, r)
    assert grid.n_panels <= low.max_free_surface_panels
    assert grid.panels_per_wavelength >= low.min_panels_per_wavelength
    # the first extent that fits: one step larger does not give the minimum
    larger = Resolution(
        panels_per_wavelength=12.0,
        max_free_surface_panels=600,
        upstream_lpp=r.upstream_lpp / 0.9,
        downstream_lpp=r.downstream_lpp / 0.9,
        side_lpp=r.side_lpp / 0.9,
    )
    assert panels_per_wavelength(wigley, u, larger) < low.min_panels_per_wavelength
    said = chosen.describe(low)
    assert said.startswith("panel (") and f"{grid.panels_per_wavelength:.1f} panels" in said
    # a resolution that fits as asked is named plainly; slower waves than the smallest extent
    # can carry keep the thin-ship near field
    assert near_field_resolution(wigley, speed(0.30), COARSE).describe(COARSE) == "panel"
    assert near_field_resolution(wigley, speed(0.05), low) is None

    flow = build_flow(wigley, froude=0.15, near_field="panel", panel_resolution=low)
    assert flow.attrs is not None and flow.attrs["near_field"] == said
    s = flow.sample(np.array([0.5 * L + 0.02]), np.array([0.0]))
    assert np.isfinite(s.eta[0])
    unresolved = build_flow(
        wigley, froude=0.05, near_field="panel", panel_resolution=low, spacing_m=0.05
    )
    assert unresolved.attrs is not None
    assert unresolved.attrs["near_field"] == "thin-ship (panel unresolved)"


def test_square_rows_reach_the_cut_and_widen_beyond_it(wigley: Hull) -> None:
    """``square_rows_lpp``: rows at most one panel length wide out to that distance from the
    centreline (midship), then growing as before; the default grid's rows there are wider."""
    u = speed(0.30)
    base = Resolution(panels_per_wavelength=12.0, max_free_surface_panels=4000)
    square = Resolution(
        panels_per_wavelength=12.0, max_free_surface_panels=4000, square_rows_lpp=0.3
    )
    with pytest.raises(FloeflowError, match="square_rows_lpp must be >= 0"):
        Resolution(square_rows_lpp=-0.1)
    for res, widest_inside in ((square, 1.0 + 1e-9), (base, None)):
        g = free_surface_grid(wigley, u, res)
        mid = int(np.argmin(np.abs(g.nodes[:, 0, 0])))  # the station nearest midship
        y = g.nodes[mid, :, 1]
        width = np.diff(y) / g.panel_length_m  # row widths over the panel length
        inner = y[:-1] < 0.3 * L
        if widest_inside is not None:
            # the rows scale with the local width (width - Y) / (width - B/2): at midship 1
            assert width[inner].max() <= widest_inside
            assert width[~inner].max() > 2.0  # growing towards max_aspect beyond the cut
            assert width[~inner].max() <= res.max_aspect + 1e-9
        else:
            assert width[inner].max() > 1.5
