"""Free-surface panels around a hull and the resolution rule per speed.

The calm surface z = 0 from ``upstream_lpp`` ahead of the bow to ``downstream_lpp`` behind
the stern and out to ``side_lpp`` from the centreline (port side; the starboard side is the
image in y = 0) is covered by a structured grid of flat quadrilaterals. Its lines j run from
upstream to downstream and follow the waterline near the hull: line j lies at
y_j(x) = y_in(x) + (W - y_in(x)) eta_j, with y_in(x) the waterline half-breadth Y(x, 0)
(0 ahead of the bow and behind the stern) and eta_j stretched geometrically away from the
hull. The double-body streamline nearest the hull is the waterline itself, so the lines
are close to double-body streamlines (Dawson 1977 used streamline-following grids), except
at a full stern, where they turn with the waterline up to 30 degrees off the flow; the
free-surface condition's derivative along the flow is taken along the lines plus across them
(`FreeSurfaceGrid.flow_derivative`).

Resolution rule: the transverse wavelength lambda = 2 pi U^2 / g is cut into
``panels_per_wavelength`` panels (default 18, within the 15-20 the method needs to carry the
waves without much numerical damping; Raven 1996, ch. 4), but no panel is longer than
``max_panel_length_lpp`` (0.025 Lpp, for the hull's sake at high speed); panels are twice finer
at bow and stern (``end_refinement``); rows start at ``first_row_fraction`` of the panel length
next to the hull and grow by 15 % per row to at most ``max_aspect`` panel lengths. If that
exceeds ``max_free_surface_panels``, the panels are coarsened uniformly to fit, and the panels
per wavelength actually used are recorded (`FreeSurfaceGrid.panels_per_wavelength`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse
from numpy.typing import NDArray

from floeflow.constants import GRAVITY_M_S2
from floeflow.errors import FloeflowError
from floeflow.flow.base import HullLike
from floeflow.flow.rankine.operators import (
    central_derivative,
    cross_line_stencil,
    upstream_weights,
)

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, kw_only=True)
class Resolution:
    """How finely the hull and the free surface are panelled.

    Attributes
    ----------
    panels_per_wavelength : float
        Target free-surface panels per transverse wavelength 2 pi U^2 / g (default 18).
    max_panel_length_lpp : float
        Longest free-surface (and hull) panel, in Lpp (default 0.025: at least 40 hull columns,
        which at high speed is finer than the wavelength rule).
    max_free_surface_panels : int
        Budget of free-surface panels on the port side (default 10,000: 15 panels per
        wavelength for the KCS at Fr 0.152, a 1 GB dense matrix solved by GMRES,
        `floeflow.flow.rankine.solve`); coarser panels if the target does not fit.
    min_panels_per_wavelength : float
        Below this (default 6) the upstream operator damps the waves away; the solver refuses.
    hull_panels_z : int
        Hull panel rows down the draught (default 10); hull columns follow the free-surface
        panel length along the waterline.
    upstream_lpp, downstream_lpp, side_lpp : float
        Free-surface extent ahead of the bow, behind the stern, and from the centreline, in Lpp
        (defaults 0.4, 1.0, 0.8).
    end_refinement : float
        Extra panel density at bow and stern (default 1: twice finer there), over +-0.05 Lpp.
    first_row_fraction : float
        First row width next to the hull over the panel length (default 0.5).
    max_aspect : float
        Largest row width over the panel length far from the hull (default 2.5).
    square_rows_lpp : float
        Distance from the centreline [Lpp] out to which rows are at most one panel length
        wide (aspect 1; beyond it they grow to ``max_aspect``): square panels out to a
        longitudinal wave cut, so the diverging waves reach it over rows that resolve them
        across. Default 0: the growth rule everywhere.
    upstream_points : int
        Points of the upstream operator (`floeflow.flow.rankine.operators`): 3 (default,
        second order, stable on every grid tried) or 4 (third order, less damping of the far
        waves, but it grew a saw-tooth downstream of the KCS at Fr 0.195 and of the Wigley
        hull at Fn 0.2).
    """

    panels_per_wavelength: float = 18.0
    max_panel_length_lpp: float = 0.025
    max_free_surface_panels: int = 10000
    min_panels_per_wavelength: float = 6.0
    hull_panels_z: int = 10
    upstream_lpp: float = 0.4
    downstream_lpp: float = 1.0
    side_lpp: float = 0.8
    end_refinement: float = 1.0
    first_row_fraction: float = 0.5
    max_aspect: float = 2.5
    square_rows_lpp: float = 0.0
    upstream_points: int = 3

    def __post_init__(self) -> None:
        if self.upstream_points not in (3, 4):
            raise FloeflowError(
                f"Resolution.upstream_points must be 3 or 4, got {self.upstream_points!r}."
            )
        for name in ("panels_per_wavelength", "upstream_lpp", "downstream_lpp", "side_lpp"):
            if not (getattr(self, name) > 0.0):
                raise FloeflowError(f"Resolution.{name} must be > 0, got {getattr(self, name)!r}.")
        if not (0.0 <= self.square_rows_lpp < math.inf):
            raise FloeflowError(
                f"Resolution.square_rows_lpp must be >= 0 (0: no square rows), got "
                f"{self.square_rows_lpp!r}."
            )
        if self.max_free_surface_panels < 100:
            raise FloeflowError(
                "Resolution.max_free_surface_panels must be >= 100, got "
                f"{self.max_free_surface_panels!r}."
            )
        if self.hull_panels_z < 3:
            raise FloeflowError(f"Resolution.hull_panels_z must be >= 3, got {self.hull_panels_z}.")


def transverse_wavelength_m(speed_m_s: float) -> float:
    """Transverse ship-wave length 2 pi U^2 / g [m]."""
    return 2.0 * math.pi * speed_m_s**2 / GRAVITY_M_S2


@dataclass(frozen=True)
class FreeSurfaceGrid:
    """Structured free-surface panels on z = 0 (port side).

    Attributes
    ----------
    nodes : (nx + 1, ny + 1, 3) corners [m]; i runs downstream -> upstream (x increasing),
        j outwards from the hull.
    centroid : (n, 3) collocation points [m], n = nx ny, panel (i, j) at index j nx + i.
    tangent : (n, 3) unit vector along line j, pointing upstream (+x).
    arc_m : (n,) arc length along each line [m], increasing upstream.
    line_start : (ny + 1,) first index of every line (and n).
    weights : (n, k) upstream derivative weights along the lines (k = upstream points).
    wavelength_m : transverse wavelength 2 pi U^2 / g [m].
    panel_length_m : free-surface panel length away from bow and stern [m].
    panels_per_wavelength : wavelength_m / panel_length_m actually used.
    waterline_y : (nx,) inner boundary half-breadth at the panel centres x [m].
    transom_closure_m : length over which an immersed transom's waterline is closed to the
        centreline behind the stern [m] (0: no immersed transom).
    """

    nodes: FloatArray
    centroid: FloatArray
    tangent: FloatArray
    arc_m: FloatArray
    line_start: NDArray[np.int64]
    weights: FloatArray
    wavelength_m: float
    panel_length_m: float
    panels_per_wavelength: float
    waterline_y: FloatArray
    transom_closure_m: float

    @property
    def nx(self) -> int:
        """Panels along each line."""
        return int(self.nodes.shape[0] - 1)

    @property
    def ny(self) -> int:
        """Lines (panel rows outwards from the hull)."""
        return int(self.nodes.shape[1] - 1)

    @property
    def n_panels(self) -> int:
        """Free-surface panels on the port side."""
        return self.nx * self.ny

    def quads(self) -> FloatArray:
        """(n, 4, 3) corners of every panel, counter-clockwise seen from above."""
        P = self.nodes
        q = np.stack([P[:-1, :-1], P[1:, :-1], P[1:, 1:], P[:-1, 1:]], axis=2)  # (nx, ny, 4, 3)
        return np.ascontiguousarray(q.transpose(1, 0, 2, 3).reshape(-1, 4, 3))

    def field(self, values: FloatArray) -> FloatArray:
        """Values (n,) on the panels as a (ny, nx) array, row j = line j."""
        return np.asarray(values).reshape(self.ny, self.nx)

    def _frame(self) -> tuple[NDArray[np.int64], FloatArray, FloatArray, FloatArray]:
        """(cross-stencil columns (n, 3), their weights (n, 3) [1/m], the cross-line unit
        direction m (n, 3), det(t, m) (n,)) at the collocation points."""
        nx, n = self.nx, self.n_panels
        lines, w_m, m = cross_line_stencil(self.centroid.reshape(self.ny, nx, 3))
        row = np.arange(n, dtype=np.int64)
        cols = lines[row // nx] * nx + (row % nx)[:, None]
        m = m.reshape(n, 3)
        t = self.tangent
        return cols, w_m.reshape(n, 3), m, t[:, 0] * m[:, 1] - t[:, 1] * m[:, 0]

    def gradient(self, values: FloatArray) -> FloatArray:
        """Horizontal gradient (n, 3) [unit/m] of a smooth field given at the collocation
        points (n,): central differences along the lines (d/dl, on t) and across them (d/dm,
        `floeflow.flow.rankine.operators.cross_line_stencil`), solved for (d/dx, d/dy)."""
        f = np.asarray(values, dtype=np.float64)
        cols, w_m, m, det = self._frame()
        t = self.tangent
        d_l = np.concatenate(
            [
                central_derivative(self.arc_m[a:b], f[a:b])
                for a, b in zip(self.line_start[:-1], self.line_start[1:], strict=True)
            ]
        )
        d_m = np.sum(w_m * f[cols], axis=1)
        grad = np.zeros((f.size, 3))
        grad[:, 0] = (d_l * m[:, 1] - d_m * t[:, 1]) / det
        grad[:, 1] = (t[:, 0] * d_m - m[:, 0] * d_l) / det
        return grad

    def flow_derivative(self, velocity: FloatArray) -> scipy.sparse.csr_matrix:
        """V . grad as a sparse (n, n) matrix on the collocation points, for the horizontal
        velocity ``velocity`` (n, 3) [m/s] (its z component is ignored).

        V = alpha t + beta m on the line's unit tangent t and the cross-line direction m;
        alpha multiplies the upstream operator along the line (``weights``: the radiation
        condition, points past the upstream end count as zero) and beta the three-point
        derivative across the lines. Where V runs along the lines (beta = 0) this is
        V_l d/dl of Dawson's condition; where the lines cross the flow (the converging
        waterlines of a full stern) beta carries the part of V . grad a derivative along the
        lines misses.
        """
        v = np.asarray(velocity, dtype=np.float64)
        nx, n = self.nx, self.n_panels
        cols_m, w_m, m, det = self._frame()
        t = self.tangent
        alpha = (v[:, 0] * m[:, 1] - v[:, 1] * m[:, 0]) / det
        beta = (t[:, 0] * v[:, 1] - t[:, 1] * v[:, 0]) / det
        row = np.arange(n, dtype=np.int64)
        k = self.weights.shape[1]
        inside = ((row % nx)[:, None] + np.arange(k)[None, :]) < nx
        cols_l = np.where(inside, row[:, None] + np.arange(k)[None, :], row[:, None])
        w_l = np.where(inside, self.weights, 0.0)
        cols = np.concatenate([cols_l, cols_m], axis=1)
        vals = np.concatenate([alpha[:, None] * w_l, beta[:, None] * w_m], axis=1)
        rows = np.repeat(row, cols.shape[1])
        return scipy.sparse.csr_matrix((vals.ravel(), (rows, cols.ravel())), shape=(n, n))


def _x_nodes(
    x0: float, x1: float, n: int, ends: tuple[float, float], width: float, r: float
) -> tuple[FloatArray, float]:
    xs = np.linspace(x0, x1, 4001)
    d = np.ones_like(xs)
    for e in ends:
        d += r * np.exp(-(((xs - e) / width) ** 2))
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (d[1:] + d[:-1]) * np.diff(xs))])
    cdf /= cdf[-1]
    return np.interp(np.linspace(0.0, 1.0, n + 1), cdf, xs), float(np.mean(d))


def _eta_nodes(
    width: float, h: float, first: float, max_aspect: float, square_m: float = 0.0
) -> FloatArray:
    """Row edges 0 .. 1 (fraction of ``width``) from a first row ``first`` h growing 15 %, to
    at most ``max_aspect`` h, and to at most h while the edge lies within ``square_m``."""
    edges = [0.0]
    dy = first * h
    while edges[-1] < width:
        edges.append(edges[-1] + dy)
        cap = (min(1.0, max_aspect) if edges[-1] < square_m else max_aspect) * h
        dy = min(dy * 1.15, cap)
    e = np.asarray(edges)
    return e / e[-1]


def waterline_half_breadth(hull: HullLike, x_m: FloatArray) -> FloatArray:
    """Y(x, 0) [m] clipped to >= 0 (0 where the hull does not reach the waterline)."""
    y = np.asarray(hull.half_breadth(x_m, np.zeros_like(x_m)), dtype=np.float64)
    return np.where(np.isfinite(y), np.maximum(y, 0.0), 0.0)


def _inner_boundary(hull: HullLike, x: FloatArray) -> tuple[FloatArray, float]:
    """The waterline half-breadth at x, closed smoothly behind an immersed transom."""
    lpp = float(hull.lpp_m)
    y = waterline_half_breadth(hull, x)
    fine = np.linspace(-0.6 * lpp, 0.6 * lpp, 2401)
    yf = waterline_half_breadth(hull, fine)
    wet = np.nonzero(yf > 0.0)[0]
    if wet.size == 0:
        raise FloeflowError(
            "the hull has no waterline (half_breadth(x, 0) is zero everywhere); check that z = 0 "
            "is its design waterline."
        )
    x_aft = float(fine[wet[0]])
    y_aft = float(yf[wet[0]])
    closure = 0.0
    if y_aft > 0.05 * float(np.max(yf)):
        # Immersed transom: its edge is closed to the centreline over 0.1 Lpp behind it.
        closure = 0.1 * lpp
        s = np.clip((x_aft - x) / closure, 0.0, 1.0)
        behind = x < x_aft
        y = np.where(behind, y_aft * (1.0 - s) ** 2, y)
    return y, closure


def _panel_length(
    hull: HullLike, speed_m_s: float, res: Resolution
) -> tuple[float, int, FloatArray]:
    """(panel length h [m], nx, row edges eta) by the resolution rule, within the budget."""
    lpp = float(hull.lpp_m)
    lam = transverse_wavelength_m(speed_m_s)
    x0 = -0.5 * lpp - res.downstream_lpp * lpp
    x1 = 0.5 * lpp + res.upstream_lpp * lpp
    width = res.side_lpp * lpp
    half_beam = 0.5 * float(hull.beam_m)
    ends = (0.5 * lpp, -0.5 * lpp)
    h = min(lam / res.panels_per_wavelength, res.max_panel_length_lpp * lpp)
    _, mean_d = _x_nodes(x0, x1, 10, ends, 0.05 * lpp, res.end_refinement)
    for _ in range(200):
        nx = max(8, math.ceil((x1 - x0) * mean_d / h))
        eta = _eta_nodes(
            width - half_beam,
            h,
            res.first_row_fraction,
            res.max_aspect,
            res.square_rows_lpp * lpp - half_beam,
        )
        if nx * (eta.size - 1) <= res.max_free_surface_panels:
            return h, nx, eta
        h *= 1.02 * math.sqrt(nx * (eta.size - 1) / res.max_free_surface_panels)
    return h, nx, eta


def panels_per_wavelength(
    hull: HullLike, speed_m_s: float, resolution: Resolution | None = None
) -> float:
    """Free-surface panels per transverse wavelength the resolution rule gives at speed U."""
    res = resolution or Resolution()
    h, _, _ = _panel_length(hull, speed_m_s, res)
    return transverse_wavelength_m(speed_m_s) / h


def free_surface_grid(
    hull: HullLike, speed_m_s: float, resolution: Resolution | None = None
) -> FreeSurfaceGrid:
    """The free-surface panels for ``hull`` at speed U by the resolution rule (module doc).

    Raises
    ------
    FloeflowError
        If the panel budget gives fewer than ``min_panels_per_wavelength`` panels per
        transverse wavelength: the message names the speed, the wavelength and the fix.
    """
    res = resolution or Resolution()
    lpp = float(hull.lpp_m)
    lam = transverse_wavelength_m(speed_m_s)
    x0 = -0.5 * lpp - res.downstream_lpp * lpp
    x1 = 0.5 * lpp + res.upstream_lpp * lpp
    width = res.side_lpp * lpp
    half_beam = 0.5 * float(hull.beam_m)
    if width <= 2.0 * half_beam:
        raise FloeflowError(
            f"Resolution.side_lpp = {res.side_lpp} Lpp does not reach two half-beams beyond the "
            "hull; use side_lpp >= 0.3."
        )
    ends = (0.5 * lpp, -0.5 * lpp)
    h, nx, eta = _panel_length(hull, speed_m_s, res)
    ny = eta.size - 1
    ppw = lam / h
    if ppw < res.min_panels_per_wavelength:
        need = res.max_free_surface_panels * (res.min_panels_per_wavelength / ppw) ** 2
        raise FloeflowError(
            f"at U = {speed_m_s:.4g} m/s the transverse wavelength 2 pi U^2/g = {lam:.4g} m "
            f"gets only {ppw:.1f} free-surface panels with max_free_surface_panels = "
            f"{res.max_free_surface_panels} (at least {res.min_panels_per_wavelength:g} are "
            f"needed): raise max_free_surface_panels to about {int(need):,}, shrink the "
            "free-surface extent (upstream_lpp, downstream_lpp, side_lpp), or use the Michell "
            "wave model at this speed."
        )
    xn, _ = _x_nodes(x0, x1, nx, ends, 0.05 * lpp, res.end_refinement)
    y_in, closure = _inner_boundary(hull, xn)
    if np.any(y_in >= width):
        raise FloeflowError("the free surface is narrower than the hull; raise side_lpp.")
    Y = y_in[:, None] + (width - y_in[:, None]) * eta[None, :]
    X = np.broadcast_to(xn[:, None], Y.shape)
    nodes = np.stack([X, Y, np.zeros_like(Y)], axis=-1)
    quad = np.stack([nodes[:-1, :-1], nodes[1:, :-1], nodes[1:, 1:], nodes[:-1, 1:]], axis=2)
    cen = quad.mean(axis=2).transpose(1, 0, 2)  # (ny, nx, 3)
    aft_mid = 0.5 * (nodes[:-1, :-1] + nodes[:-1, 1:])
    fwd_mid = 0.5 * (nodes[1:, :-1] + nodes[1:, 1:])
    t = (fwd_mid - aft_mid).transpose(1, 0, 2)
    t /= np.linalg.norm(t, axis=-1, keepdims=True)
    step = np.linalg.norm(np.diff(cen, axis=1), axis=-1)
    arc = np.concatenate([np.zeros((ny, 1)), np.cumsum(step, axis=1)], axis=1)
    weights = np.concatenate([upstream_weights(arc[j], res.upstream_points) for j in range(ny)])
    line_start = np.arange(ny + 1, dtype=np.int64) * nx
    return FreeSurfaceGrid(
        nodes=np.ascontiguousarray(nodes),
        centroid=np.ascontiguousarray(cen.reshape(-1, 3)),
        tangent=np.ascontiguousarray(t.reshape(-1, 3)),
        arc_m=arc.reshape(-1),
        line_start=line_start,
        weights=np.ascontiguousarray(weights),
        wavelength_m=lam,
        panel_length_m=h,
        panels_per_wavelength=ppw,
        waterline_y=0.5 * (y_in[1:] + y_in[:-1]),
        transom_closure_m=closure,
    )
