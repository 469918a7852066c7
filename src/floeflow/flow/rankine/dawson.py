"""Steady ship waves by Rankine source panels with Dawson's double-body-linearised free surface.

Formulation (C. W. Dawson 1977, "A practical computer method for solving ship-wave problems",
2nd Int. Conf. on Numerical Ship Hydrodynamics, Berkeley, 30-38; H. C. Raven 1996, PhD thesis,
TU Delft, ch. 2-4 for the linearisation and the radiation condition): ship frame, stream
(-U, 0, 0), total potential Phi + phi with

1. the double body Phi: hull panels and their image in the lid z = 0 (rigid-lid flow,
   `floeflow.flow.panels.DoubleBodySolution`); on z = 0 its velocity is tangential;
2. the wave potential phi: new sources on the same hull panels (no lid image) and on
   free-surface panels at z = 0, both mirrored in the centreplane, with
   - on the hull: n . grad phi = 0 (the double body already satisfies the Neumann condition);
   - on z = 0, with V = grad Phi (horizontal there) and K = |V|^2 / 2:
     V . grad (V . grad phi) + grad phi . grad K + g phi_z = -V . grad K,
     the free-surface condition linearised about the double body (Raven 1996, ch. 2; along a
     streamline l it is Dawson's d/dl (Phi_l^2 phi_l) + g phi_z = -Phi_l^2 Phi_ll). The
     outer V . grad is the upstream operator of `floeflow.flow.rankine.operators` along the
     grid lines (the radiation condition; three points by default) plus a derivative across
     them where the flow crosses the lines (`FreeSurfaceGrid.flow_derivative`); V . grad phi
     and grad phi . grad K come from the panels' velocity influence, grad K from differences
     of the smooth double-body speed. Dawson's form along the grid lines themselves is kept
     as ``free_surface_condition="grid-line"``: at a full stern the lines turn with the
     waterline up to 30 degrees off the flow, V . t falls where |V| does not, and that
     spurious deceleration raised a stern crest of three times the bow crest.
3. the wave elevation from the linearised Bernoulli equation
   zeta = (U^2 - |grad Phi|^2 - 2 grad Phi . grad phi) / (2 g), and the hull pressure
   p / rho = (U^2 - |V_db|^2 - 2 V_db . grad phi) / 2 (hydrostatics give no x force).

Far from the hull phi_l -> -U phi_x and the condition becomes Kelvin's U^2 phi_xx + g phi_z = 0.
The matrix (hull + free-surface panels, dense) is solved by LU or preconditioned GMRES
(`floeflow.flow.rankine.solve`); solutions are cached per
hull object, speed and resolution. Influence matrices are built by numba kernels
(`floeflow.flow.rankine.kernels`).

An immersed transom: its waterline is closed to the centreline over 0.1 Lpp behind it
(`floeflow.flow.rankine.free_surface`), a smooth dead-water closure rather than Raven's dry-transom
condition (zeta = transom depth at the edge), which is not implemented; the parametric and real
KCS transoms lie above the design waterline, so the KCS needs neither.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg
import scipy.sparse
from numpy.typing import NDArray

from floeflow.constants import GRAVITY_M_S2, WATER_DENSITY_KG_M3
from floeflow.errors import FloeflowError, require_positive
from floeflow.flow.base import HullLike
from floeflow.flow.blas import one_blas_thread
from floeflow.flow.rankine import kernels
from floeflow.flow.rankine.free_surface import (
    FreeSurfaceGrid,
    Resolution,
    free_surface_grid,
)
from floeflow.flow.rankine.hull_panels import check_hull_triangles, conforming_hull_quads
from floeflow.flow.rankine.operators import central_derivative
from floeflow.flow.rankine.solve import LinearSolver, free_surface_blocks, solve_system
from floeflow.flow.rankine.stern import FairedStern
from floeflow.flow.rankine.viscous import BoundaryLayer, DisplacementBody

FloatArray = NDArray[np.float64]

QUADRATURE = kernels.Quadrature(ratio=2.0, max_depth=4)
"""Near-panel subdivision: split within 2 panel sizes, at most 4 levels (256 sub-triangles)."""


@dataclass(frozen=True)
class PanelGeometry:
    """Flat panels as groups of triangles with their collocation data.

    Attributes
    ----------
    triangles : (n_tri, 3, 3) corners [m], grouped by panel.
    first_triangle : (n + 1,) int64 offsets of each panel's triangles.
    centroid : (n, 3) area-weighted centroids (collocation points) [m].
    normal : (n, 3) unit normals (out of the hull; for free-surface panels, up).
    area : (n,) areas [m^2].
    size2 : (n,) squared largest centroid-corner distance [m^2].
    """

    triangles: FloatArray
    first_triangle: NDArray[np.int64]
    centroid: FloatArray
    normal: FloatArray
    area: FloatArray
    size2: FloatArray

    @classmethod
    def from_polygons(cls, polygons: FloatArray) -> PanelGeometry:
        """Panels from (n, k, 3) planar-ish polygons (k = 3 or 4), fanned into triangles from
        the first corner; degenerate triangles and panels are dropped."""
        poly = np.asarray(polygons, dtype=np.float64)
        k = poly.shape[1]
        fans = np.stack([poly[:, [0, m, m + 1]] for m in range(1, k - 1)], axis=1)
        cross = np.cross(fans[:, :, 1] - fans[:, :, 0], fans[:, :, 2] - fans[:, :, 0])
        a = 0.5 * np.linalg.norm(cross, axis=-1)  # (n, k-2)
        scale = float(np.max(a)) if a.size else 1.0
        ok_tri = a > 1e-10 * scale
        ok = np.any(ok_tri, axis=1)
        fans, cross, a, ok_tri = fans[ok], cross[ok], a[ok], ok_tri[ok]
        count = ok_tri.sum(axis=1)
        first = np.concatenate([[0], np.cumsum(count)]).astype(np.int64)
        tri = fans[ok_tri]
        area = np.sum(a * ok_tri, axis=1)
        c_tri = fans.mean(axis=2)
        centroid = np.sum(c_tri * (a * ok_tri)[:, :, None], axis=1) / area[:, None]
        nv = np.sum(cross * ok_tri[:, :, None], axis=1)
        normal = nv / np.linalg.norm(nv, axis=1, keepdims=True)
        corners = poly[ok]
        size2 = np.max(np.sum((corners - centroid[:, None]) ** 2, axis=-1), axis=1)
        return cls(
            triangles=np.ascontiguousarray(tri),
            first_triangle=first,
            centroid=np.ascontiguousarray(centroid),
            normal=np.ascontiguousarray(normal),
            area=area,
            size2=size2,
        )

    @property
    def n(self) -> int:
        """Number of panels."""
        return int(self.area.shape[0])

    def arrays(self, *, mirror_y: bool, mirror_z: bool) -> kernels.PanelArrays:
        """The kernels' named tuple of these panels."""
        return kernels.PanelArrays(
            triangles=self.triangles,
            first_triangle=self.first_triangle,
            centroid=self.centroid,
            area=self.area,
            size2=self.size2,
            mirror_y=mirror_y,
            mirror_z=mirror_z,
        )

    def join(self, other: PanelGeometry) -> PanelGeometry:
        """These panels followed by ``other``'s."""
        return PanelGeometry(
            triangles=np.concatenate([self.triangles, other.triangles]),
            first_triangle=np.concatenate(
                [self.first_triangle[:-1], other.first_triangle + self.triangles.shape[0]]
            ),
            centroid=np.concatenate([self.centroid, other.centroid]),
            normal=np.concatenate([self.normal, other.normal]),
            area=np.concatenate([self.area, other.area]),
            size2=np.concatenate([self.size2, other.size2]),
        )


def _solve_double_body(hull: PanelGeometry) -> FloatArray:
    """Source densities (n,) [m/s] of the double body (images in y = 0 and z = 0) in the
    stream (-1, 0, 0): n . (V_stream + grad Phi) = 0 at every hull centroid."""
    P = hull.arrays(mirror_y=True, mirror_z=True)
    n = hull.n
    A = np.zeros((n, n))
    own = np.arange(n, dtype=np.int64)
    kernels.add_projected_influence(
        A, P, hull.centroid, hull.normal, np.ones(n), own, 0, n, QUADRATURE
    )
    A[own, own] += 0.5
    return np.asarray(scipy.linalg.solve(A, hull.normal[:, 0].copy()), dtype=np.float64)


@dataclass(frozen=True, eq=False)
class DawsonSolution:
    """The solved wave problem at one speed (port side; the starboard side is its mirror).

    Attributes
    ----------
    speed_m_s : ship speed U [m/s].
    lpp_m : hull Lpp [m].
    free_surface : the free-surface panels (`FreeSurfaceGrid`).
    hull : the port-side wetted hull panels (`PanelGeometry`).
    panels : hull then free-surface panels, mirrored in y = 0, for the kernels.
    sigma : (n_hull + n_free_surface,) wave source densities [m/s].
    sigma_double_body : (n_hull,) double-body source densities for U = 1 [m/s].
    real_hull : (n_hull,) bool, panels on the real hull (False on a stern fairing,
        `floeflow.flow.rankine.stern`); only these enter the pressure integral.
    real_waterline : (nx,) bool, free-surface stations along the real hull's waterline.
    timings_s : wall times of the stages [s].
    solve_info : the linear solve's "method" ("lu" or "gmres"), "iterations" and
        "relative_residual" (nan for LU).
    """

    speed_m_s: float
    lpp_m: float
    free_surface: FreeSurfaceGrid
    hull: PanelGeometry
    panels: kernels.PanelArrays
    sigma: FloatArray
    sigma_double_body: FloatArray
    real_hull: NDArray[np.bool_]
    real_waterline: NDArray[np.bool_]
    timings_s: dict[str, float] = field(default_factory=dict)
    solve_info: dict[str, Any] = field(default_factory=dict)
    _memo: dict[str, Any] = field(default_factory=dict, repr=False)

    # ------------------------------------------------------------------ sizes
    @property
    def n_hull(self) -> int:
        """Hull panels on the port side."""
        return self.hull.n

    @property
    def n_free_surface(self) -> int:
        """Free-surface panels on the port side."""
        return self.free_surface.n_panels

    @property
    def froude(self) -> float:
        """Fr = U / sqrt(g Lpp)."""
        return self.speed_m_s / math.sqrt(GRAVITY_M_S2 * self.lpp_m)

    # ------------------------------------------------------------------ fields
    def double_body_velocity(
        self, points: FloatArray, self_panel: NDArray[np.int64] | None = None
    ) -> FloatArray:
        """Double-body velocity (m, 3) [m/s] at points (m, 3) [m], stream included;
        ``self_panel`` (m,) names the hull panel a point is the centroid of (-1: none)."""
        pts = np.ascontiguousarray(np.atleast_2d(points), dtype=np.float64)
        idx = np.full(pts.shape[0], -1, np.int64) if self_panel is None else self_panel
        P = self.hull.arrays(mirror_y=True, mirror_z=True)
        v = kernels.induced_velocity(P, self.sigma_double_body, pts, idx, QUADRATURE)
        v[:, 0] -= 1.0
        return self.speed_m_s * v

    def wave_velocity(
        self, points: FloatArray, self_panel: NDArray[np.int64] | None = None
    ) -> FloatArray:
        """grad phi (m, 3) [m/s] of the wave sources at points (m, 3) [m], both sides."""
        pts = np.ascontiguousarray(np.atleast_2d(points), dtype=np.float64)
        idx = np.full(pts.shape[0], -1, np.int64) if self_panel is None else self_panel
        return kernels.induced_velocity(self.panels, self.sigma, pts, idx, QUADRATURE)

    def velocity(self, points: FloatArray) -> FloatArray:
        """Total velocity V_db + grad phi (m, 3) [m/s] at field points (m, 3) [m], z <= 0,
        outside the hull (at the surface, below it, and around the hull)."""
        pts = np.ascontiguousarray(np.atleast_2d(points), dtype=np.float64)
        return self.double_body_velocity(pts) + self.wave_velocity(pts)

    def _linear_head(self, v_db: FloatArray, v_w: FloatArray) -> FloatArray:
        """(U^2 - |V_db|^2 - 2 V_db . v_w) / 2 [m^2/s^2] row-wise."""
        u2 = self.speed_m_s**2
        return 0.5 * (u2 - np.sum(v_db * v_db, axis=1) - 2.0 * np.sum(v_db * v_w, axis=1))

    def elevation(self, x_m: FloatArray, y_m: FloatArray) -> FloatArray:
        """Wave elevation zeta [m] at surface points (x, y) (any equal shapes), linearised
        Bernoulli on z = 0."""
        x = np.asarray(x_m, dtype=np.float64)
        y = np.asarray(y_m, dtype=np.float64)
        pts = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
        v_db = self.double_body_velocity(pts)
        v_w = self.wave_velocity(pts)
        v_db[:, 2] = 0.0
        return (self._linear_head(v_db, v_w) / GRAVITY_M_S2).reshape(x.shape)

    def surface_fields(self) -> tuple[FloatArray, FloatArray]:
        """(zeta (n_f,) [m], velocity (n_f, 3) [m/s]) at the free-surface collocation points."""
        if "surface" not in self._memo:
            fs = self.free_surface
            own = self.n_hull + np.arange(fs.n_panels, dtype=np.int64)
            v_db = self.double_body_velocity(fs.centroid)
            v_db[:, 2] = 0.0
            v_w = self.wave_velocity(fs.centroid, own)
            v_w[:, 2] -= 0.5 * self.sigma[self.n_hull :]
            zeta = self._linear_head(v_db, v_w) / GRAVITY_M_S2
            self._memo["surface"] = (zeta, v_db + v_w)
        return self._memo["surface"]

    def wave_profile(self) -> tuple[FloatArray, FloatArray]:
        """(x (k,) [m], zeta (k,) [m]) on the hull waterline: the two free-surface rows next to
        the hull extrapolated linearly to the waterline, at the panel stations along the hull."""
        fs = self.free_surface
        zeta = fs.field(self.surface_fields()[0])
        y = fs.field(fs.centroid[:, 1])
        x = fs.field(fs.centroid[:, 0])[0]
        z0, z1 = zeta[0], zeta[1]
        zw = z0 - (z1 - z0) * (y[0] - fs.waterline_y) / (y[1] - y[0])
        on = self.real_waterline
        return x[on], zw[on]

    def _hull_velocities(self) -> tuple[FloatArray, FloatArray]:
        """Tangential (V_db, grad phi) (n_hull, 3) [m/s] at the hull panel centroids."""
        if "hull" not in self._memo:
            c = self.hull.centroid
            n = self.hull.normal
            own = np.arange(self.n_hull, dtype=np.int64)
            v_db = self.double_body_velocity(c, own)
            v_w = self.wave_velocity(c, own)
            v_db -= np.sum(v_db * n, axis=1, keepdims=True) * n
            v_w -= np.sum(v_w * n, axis=1, keepdims=True) * n
            self._memo["hull"] = (v_db, v_w)
        return self._memo["hull"]

    def hull_pressure(self) -> FloatArray:
        """Linearised dynamic pressure over density p / rho [m^2/s^2] at the hull panels,
        (U^2 - |V_db|^2 - 2 V_db . grad phi) / 2."""
        return self._linear_head(*self._hull_velocities())

    def hull_wave_pressure(self) -> FloatArray:
        """Its wave part -V_db . grad phi [m^2/s^2] (the double-body part, zero drag in exact
        theory, is left out of the resistance)."""
        v_db, v_w = self._hull_velocities()
        return -np.sum(v_db * v_w, axis=1)

    # ------------------------------------------------------------------ forces
    def wave_resistance_n(self, density_kg_m3: float = WATER_DENSITY_KG_M3) -> float:
        """Wave resistance by hull pressure integration [N] (both sides):
        R = 2 rho sum_j (-V_db . grad phi)_j n_x,j A_j + rho g int zeta_wl^2 (-dY/dx) dx over
        the real hull. The first term is the wave part of the linearised pressure: the double
        body's own pressure has no drag (d'Alembert) and is left out, which also removes its
        discretisation error and the force a stern fairing takes; the second term is the
        hydrostatic pressure between z = 0 and the wave on the hull."""
        return self.pressure_resistance_n(density_kg_m3) + self.waterline_resistance_n(
            density_kg_m3
        )

    def pressure_resistance_n(self, density_kg_m3: float = WATER_DENSITY_KG_M3) -> float:
        """The hull-panel part of `wave_resistance_n` [N] (real hull panels only)."""
        nx_area = self.hull.normal[:, 0] * self.hull.area * self.real_hull
        return float(2.0 * density_kg_m3 * np.sum(self.hull_wave_pressure() * nx_area))

    def waterline_resistance_n(self, density_kg_m3: float = WATER_DENSITY_KG_M3) -> float:
        """The waterline part of `wave_resistance_n` [N]."""
        fs = self.free_surface
        dy = np.diff(fs.nodes[:, 0, 1])
        _, zw = self.wave_profile()
        on = self.real_waterline
        return float(density_kg_m3 * GRAVITY_M_S2 * np.sum(zw**2 * (-dy[on])))

    def wave_cut_resistance_n(
        self, y_cut_m: float | None = None, density_kg_m3: float = WATER_DENSITY_KG_M3
    ) -> float:
        """Wave resistance from a longitudinal wave cut [N] (cross-check of the pressure
        integral), `floeflow.flow.rankine.wave_cut.longitudinal_cut_resistance`; the cut lies
        at y = ``y_cut_m`` from the centreline, default 0.3 Lpp (closer cuts also carry the
        local, non-wave disturbance of the hull)."""
        from floeflow.flow.rankine.wave_cut import longitudinal_cut_resistance

        y0 = 0.3 * self.lpp_m if y_cut_m is None else float(y_cut_m)
        return longitudinal_cut_resistance(
            self.free_surface,
            self.surface_fields()[0],
            self.speed_m_s,
            y0,
            density_kg_m3,
            taper_m=0.2 * self.lpp_m,
        )

    def sinkage_trim(self, density_kg_m3: float = WATER_DENSITY_KG_M3) -> tuple[float, float]:
        """(sinkage [m], positive up; trim [rad], positive bow up) of a free hull in this flow,
        from the linearised dynamic pressure on the real hull and the waterplane's restoring
        stiffness: s = F_z / (rho g A_wp), theta = sum (x - x_F) F_z / (rho g I_L), with A_wp,
        the centre of flotation x_F and I_L about it from the waterline half-breadth at the
        free-surface stations (the hull itself is solved fixed; a first-order estimate)."""
        c = self.hull.centroid
        fz = -2.0 * density_kg_m3 * self.hull_pressure() * self.hull.normal[:, 2] * self.hull.area
        fz = fz * self.real_hull
        fs = self.free_surface
        x_n = fs.nodes[:, 0, 0]
        x_c = 0.5 * (x_n[1:] + x_n[:-1])
        y = np.where(self.real_waterline, fs.waterline_y, 0.0)
        dx = np.diff(x_n)
        a_wp = float(np.sum(2.0 * y * dx))
        x_f = float(np.sum(2.0 * y * dx * x_c) / a_wp)
        i_l = float(np.sum(2.0 * y * dx * (x_c - x_f) ** 2))
        rg = density_kg_m3 * GRAVITY_M_S2
        return float(np.sum(fz)) / (rg * a_wp), float(np.sum((c[:, 0] - x_f) * fz)) / (rg * i_l)

    def wetted_surface_m2(self) -> float:
        """Area of the real hull panels, both sides [m^2]."""
        return float(2.0 * np.sum(self.hull.area * self.real_hull))

    def wave_resistance_coefficient(self, wetted_surface_m2: float | None = None) -> float:
        """Cw = R_w / (1/2 rho U^2 S) with S the panels' wetted surface unless given."""
        s = self.wetted_surface_m2() if wetted_surface_m2 is None else wetted_surface_m2
        rho = WATER_DENSITY_KG_M3
        return self.wave_resistance_n(rho) / (0.5 * rho * self.speed_m_s**2 * s)


FREE_SURFACE_CONDITIONS = ("streamline", "grid-line")
"""The two forms of the double-body-linearised free-surface condition (`solve_dawson`)."""


def _unit(v: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(unit vectors (m, 3), lengths (m,)) of the rows of v; a zero row gets (1, 0, 0)."""
    size = np.linalg.norm(v, axis=1)
    safe = np.where(size > 0.0, size, 1.0)
    unit = v / safe[:, None]
    unit[size == 0.0] = (1.0, 0.0, 0.0)
    return np.ascontiguousarray(unit), size


def _grid_line_rows(
    A_f: FloatArray,
    P: kernels.PanelArrays,
    fs: FreeSurfaceGrid,
    v_db: FloatArray,
    own_f: NDArray[np.int64],
) -> FloatArray:
    """Dawson's condition along the grid lines l, d/dl (Phi_l^2 phi_l) + g phi_z =
    -Phi_l^2 Phi_ll with Phi_l = V_db . t (the g phi_z part is added by the caller): the
    influence rows into ``A_f`` (n_f, n), the right-hand side (n_f,) returned [m^2/s^3]. Where
    a grid line crosses the double-body streamlines (the KCS stern), Phi_l and Phi_ll follow
    the line's turning, not the flow's."""
    phi_s = np.sum(v_db * fs.tangent, axis=1)
    phi_ss = np.concatenate(
        [
            central_derivative(fs.arc_m[a:b], phi_s[a:b])
            for a, b in zip(fs.line_start[:-1], fs.line_start[1:], strict=True)
        ]
    )
    kernels.add_projected_influence(
        A_f, P, fs.centroid, fs.tangent, phi_s**2, own_f, 0, A_f.shape[1], QUADRATURE
    )
    kernels.apply_line_operator(A_f, fs.line_start, fs.weights, fs.weights.shape[1])
    return np.asarray(-(phi_s**2) * phi_ss, dtype=np.float64)


def _streamline_rows(
    A_f: FloatArray,
    P: kernels.PanelArrays,
    fs: FreeSurfaceGrid,
    v_db: FloatArray,
    own_f: NDArray[np.int64],
) -> FloatArray:
    """The condition along the double-body flow V = V_db (horizontal on z = 0), K = |V|^2 / 2:
    V . grad (V . grad phi) + grad phi . grad K + g phi_z = -V . grad K (the g phi_z part is
    added by the caller): influence rows into ``A_f`` (n_f, n), right-hand side (n_f,)
    returned [m^2/s^3].

    V . grad phi and grad phi . grad K come from the panels' velocity influence; the outer
    V . grad is `FreeSurfaceGrid.flow_derivative` (the upstream operator along the lines plus
    a cross-line derivative), grad K `FreeSurfaceGrid.gradient`. Where V runs along the grid
    lines this is Dawson's condition with the middle term of the consistent linearisation
    (Raven 1996, ch. 2): Phi_l (Phi_l phi_l)_l + Phi_l Phi_ll phi_l = (Phi_l^2 phi_l)_l.
    """
    D = fs.flow_derivative(v_db)
    grad_k = fs.gradient(0.5 * np.sum(v_db * v_db, axis=1))
    n = A_f.shape[1]
    v_hat, speed = _unit(v_db)
    g_hat, g_size = _unit(grad_k)
    width = 256
    block_a = np.empty((A_f.shape[0], width), dtype=A_f.dtype)
    block_b = np.empty_like(block_a)
    for a in range(0, n, width):
        w = min(width, n - a)
        ba, bb = block_a[:, :w], block_b[:, :w]
        kernels.projected_influence_pair(
            ba, bb, P, fs.centroid, v_hat, speed, g_hat, g_size, own_f, a, QUADRATURE
        )
        A_f[:, a : a + w] += D @ ba + bb
    return np.asarray(-np.sum(v_db * grad_k, axis=1), dtype=np.float64)


_CacheKey = tuple[int, float, Resolution, float | None, BoundaryLayer | None, LinearSolver, str]
_CACHE: dict[_CacheKey, tuple[object, DawsonSolution]] = {}


@one_blas_thread
def solve_dawson(
    hull: HullLike,
    speed_m_s: float,
    *,
    resolution: Resolution | None = None,
    hull_triangles: FloatArray | None = None,
    stern_closure_m: float | None = None,
    boundary_layer: BoundaryLayer | None = None,
    solver: LinearSolver | None = None,
    free_surface_condition: str = "streamline",
) -> DawsonSolution:
    """Solve the Dawson wave problem for ``hull`` at speed U [m/s] (cached per hull object,
    speed, resolution, stern closure, boundary layer, solver and free-surface condition).

    Parameters
    ----------
    hull : lpp_m, beam_m, draught_m, half_breadth(x, z) in the ship frame (midship origin, x
        to the bow, z up from the calm waterline; a `Hull`).
    speed_m_s : U > 0 [m/s].
    resolution : panel counts and free-surface extent (`Resolution`, defaults documented there).
    hull_triangles : optional port-side wetted hull panels (n, 3, 3) [m] of your own (checked
        for holes and inverted normals); default: quadrilaterals from the half-breadth on the
        free surface's stations (`conforming_hull_quads`).
    stern_closure_m : fairing length behind a bluff stern or transom [m]
        (`floeflow.flow.rankine.stern`), default 0.1 Lpp; 0 turns it off.
    boundary_layer : optional viscous displacement body (`floeflow.flow.rankine.viscous`): the
        hull (faired or not) thickened by the turbulent boundary layer's displacement thickness
        and continued by its wake; default None (the bare hull).
    solver : the linear solve (`floeflow.flow.rankine.solve.LinearSolver`); default: dense LU up
        to 3,000 unknowns, block-Jacobi preconditioned GMRES above.
    free_surface_condition : "streamline" (default): the condition along the double-body flow,
        V . grad (V . grad phi) + grad phi . grad K + g phi_z = -V . grad K, K = |V|^2 / 2,
        whatever the grid lines' direction; "grid-line": Dawson's d/dl (Phi_l^2 phi_l) +
        g phi_z = -Phi_l^2 Phi_ll along the grid lines, Phi_l = V . t, which is that condition
        only where the lines follow the flow (not at a full stern, where the lines turn with
        the waterline: there the turn reads as a deceleration, docs/flow.md).

    Raises
    ------
    FloeflowError
        Bad speed, a speed the free-surface panels cannot resolve, or bad hull panels.
    """
    U = require_positive("speed_m_s", speed_m_s)
    res = resolution or Resolution()
    solver = solver or LinearSolver()
    if free_surface_condition not in FREE_SURFACE_CONDITIONS:
        raise FloeflowError(
            f"free_surface_condition must be one of {FREE_SURFACE_CONDITIONS}, got "
            f"{free_surface_condition!r}."
        )
    key = (
        id(hull),
        round(U, 9),
        res,
        stern_closure_m,
        boundary_layer,
        solver,
        free_surface_condition,
    )
    if hull_triangles is None:
        hit = _CACHE.get(key)
        if hit is not None and hit[0] is hull:
            return hit[1]
    t0 = time.perf_counter()
    lpp = float(hull.lpp_m)
    faired = FairedStern(hull, stern_closure_m)
    body: FairedStern | DisplacementBody = faired
    if boundary_layer is not None:
        body = DisplacementBody(faired, U, boundary_layer)
    fs = free_surface_grid(body, U, res)
    if hull_triangles is None:
        quads = conforming_hull_quads(body, fs.nodes[:, 0, 0], res.hull_panels_z)
        check_hull_triangles(np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]), lpp)
        hp = PanelGeometry.from_polygons(quads)
    else:
        hp = PanelGeometry.from_polygons(check_hull_triangles(hull_triangles, lpp))
    sigma_db = _solve_double_body(hp)
    t1 = time.perf_counter()
    fp = PanelGeometry.from_polygons(fs.quads())
    if fp.n != fs.n_panels:
        raise FloeflowError("degenerate free-surface panels; check the hull's waterline.")
    allp = hp.join(fp)
    P = allp.arrays(mirror_y=True, mirror_z=False)
    n_h, n_f = hp.n, fs.n_panels
    n = n_h + n_f
    A = np.zeros((n, n), dtype=solver.dtype)
    # hull rows: n . grad phi = 0
    own_h = np.arange(n_h, dtype=np.int64)
    kernels.add_projected_influence(
        A[:n_h], P, hp.centroid, hp.normal, np.ones(n_h), own_h, 0, n, QUADRATURE
    )
    A[own_h, own_h] += 0.5
    # free-surface rows
    v_db = kernels.induced_velocity(
        hp.arrays(mirror_y=True, mirror_z=True),
        sigma_db,
        fs.centroid,
        np.full(n_f, -1, np.int64),
        QUADRATURE,
    )
    v_db[:, 0] -= 1.0
    v_db *= U
    v_db[:, 2] = 0.0
    A_f = A[n_h:]
    own_f = n_h + np.arange(n_f, dtype=np.int64)
    rhs = np.zeros(n)
    if free_surface_condition == "grid-line":
        rhs[n_h:] = _grid_line_rows(A_f, P, fs, v_db, own_f)
    else:
        rhs[n_h:] = _streamline_rows(A_f, P, fs, v_db, own_f)
    ez = np.zeros((n_f, 3))
    ez[:, 2] = 1.0
    kernels.add_projected_influence(
        A_f, P, fs.centroid, ez, np.full(n_f, GRAVITY_M_S2), own_f, 0, n_h, QUADRATURE
    )
    A[own_f, own_f] -= 0.5 * GRAVITY_M_S2
    t2 = time.perf_counter()
    blocks = [(0, n_h)] + [
        (n_h + a, n_h + b) for a, b in free_surface_blocks(fs.line_start, solver.block_rows)
    ]
    sigma, solve_info = solve_system(A, rhs, solver, blocks)
    del A, A_f
    t3 = time.perf_counter()
    if not np.all(np.isfinite(sigma)):
        raise FloeflowError(
            "the panel system is singular (non-finite source strengths); check the hull panels "
            "(degenerate or overlapping triangles)."
        )
    x_fs = 0.5 * (fs.nodes[1:, 0, 0] + fs.nodes[:-1, 0, 0])
    real_wl = np.asarray(hull.half_breadth(x_fs, np.zeros_like(x_fs)), dtype=np.float64) > 0.0
    real_wl &= body.is_real(x_fs, np.zeros_like(x_fs))
    sol = DawsonSolution(
        speed_m_s=U,
        lpp_m=lpp,
        free_surface=fs,
        hull=hp,
        panels=P,
        sigma=sigma,
        sigma_double_body=sigma_db,
        real_hull=body.is_real(hp.centroid[:, 0], hp.centroid[:, 2]),
        real_waterline=real_wl & (fs.waterline_y > 0.0),
        timings_s={
            "panels_and_double_body": t1 - t0,
            "assembly": t2 - t1,
            "solve": t3 - t2,
            "total": t3 - t0,
        },
        solve_info=solve_info,
    )
    if hull_triangles is None:
        if len(_CACHE) > 16:
            _CACHE.clear()
        _CACHE[key] = (hull, sol)
    return sol
