"""The panel solution as the near field of the gridded `waves` flow.

On the (x, y) grid of `floeflow.flow.build_flow` the Dawson solution's surface elevation and
velocity (at the free-surface panel centres, mirrored to starboard) are interpolated linearly
inside the panel domain, and joined to the FFT Kelvin field (thin-ship sources with the
double-body correction) by a raised-cosine weight that falls from 1 to 0 over the outer
``blend_lpp`` of the panel domain (upstream, downstream and at the side):

    F = w F_panel + (1 - w) F_fft,   F in (u, v, eta).

The FFT field carries the waves beyond the panels (and their far wake, which the panels'
upstream operator damps); the two are not matched in phase, so the join region is a smooth
cross-fade rather than a continuation.

At low speed the default free surface (0.4 Lpp ahead, 1.0 Lpp behind, 0.8 Lpp out) cannot
carry enough panels per wavelength within the panel budget (KCS 1:52.667 at Fr 0.06: 2.3 in
10,000 panels). `near_field_resolution` then shrinks the extent (and the blend band with it)
towards the hull, where the floes meet the near field, until the budget gives the minimum
panels per wavelength, down to a quarter of the default extent; the flow's ``near_field``
attribute names the panels per wavelength and the extent used.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import LinearNDInterpolator

from floeflow.flow.base import HullLike
from floeflow.flow.grid import FlowGrid
from floeflow.flow.rankine.dawson import DawsonSolution
from floeflow.flow.rankine.free_surface import Resolution, panels_per_wavelength

FloatArray = NDArray[np.float64]

BLEND_LPP = 0.15
"""Width of the cross-fade band at the default free-surface extent [Lpp]."""

SMALLEST_EXTENT = 0.25
"""The fallback shrinks the free-surface extent to at most this fraction of the resolution's
(KCS: 0.1 Lpp ahead, 0.25 Lpp behind, 0.2 Lpp out, the first 0.13 Lpp beyond the side)."""

EXTENT_STEP = 0.9
"""Factor by which the fallback shrinks the extent per try."""


@dataclass(frozen=True)
class NearFieldResolution:
    """The panelling the near field is solved with.

    Attributes
    ----------
    resolution : the `Resolution` solved (the asked one, or its extent shrunk).
    extent_factor : its extent over the asked one's (1: as asked).
    panels_per_wavelength : free-surface panels per transverse wavelength it gives.
    blend_lpp : cross-fade band [Lpp], `BLEND_LPP` times ``extent_factor``.
    """

    resolution: Resolution
    extent_factor: float
    panels_per_wavelength: float
    blend_lpp: float

    def describe(self, asked: Resolution) -> str:
        """``panel``, or what the fallback used: its panels per wavelength and extent."""
        if self.extent_factor == 1.0 and self.panels_per_wavelength >= (
            asked.panels_per_wavelength - 1e-9
        ):
            return "panel"
        r = self.resolution
        return (
            f"panel ({self.panels_per_wavelength:.1f} panels per wavelength, asked "
            f"{asked.panels_per_wavelength:g}; free surface {r.upstream_lpp:.3g} Lpp ahead, "
            f"{r.downstream_lpp:.3g} behind, {r.side_lpp:.3g} out)"
        )


def near_field_resolution(
    hull: HullLike, speed_m_s: float, resolution: Resolution | None = None
) -> NearFieldResolution | None:
    """The resolution the panel near field uses at speed U [m/s].

    ``resolution`` itself (default `Resolution()`) where its rule gives at least
    ``min_panels_per_wavelength`` within the budget (fewer than asked is accepted: the rule
    coarsens to fit the budget); otherwise the same with upstream_lpp, downstream_lpp and side_lpp
    scaled by `EXTENT_STEP` ** k, k = 1, 2, ..., down to `SMALLEST_EXTENT`, the first that
    gives the minimum. None where even the smallest extent does not (or where it does not reach
    two half-beams beyond the hull): the caller keeps the thin-ship near field.
    """
    res = resolution or Resolution()
    lpp = float(hull.lpp_m)
    factor = 1.0
    while factor >= SMALLEST_EXTENT - 1e-12:
        trial = replace(
            res,
            upstream_lpp=res.upstream_lpp * factor,
            downstream_lpp=res.downstream_lpp * factor,
            side_lpp=res.side_lpp * factor,
        )
        if trial.side_lpp * lpp <= float(hull.beam_m):
            return None
        ppw = panels_per_wavelength(hull, speed_m_s, trial)
        if ppw >= res.min_panels_per_wavelength:
            return NearFieldResolution(trial, factor, ppw, BLEND_LPP * factor)
        factor *= EXTENT_STEP
    return None


def _taper(s: FloatArray) -> FloatArray:
    c = np.clip(s, 0.0, 1.0)
    return 0.5 * (1.0 + np.cos(np.pi * c))


def panel_surface_on_grid(
    solution: DawsonSolution, grid: FlowGrid, *, blend_lpp: float = BLEND_LPP
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(u, v, eta, w), each (ny, nx), of the panel solution on ``grid`` [m/s, m/s, m, -].

    ``w`` is the blending weight (1 inside the panel domain, 0 outside it); u, v, eta are 0
    where w = 0.
    """
    fs = solution.free_surface
    zeta, vel = solution.surface_fields()
    c = fs.centroid
    pts = np.concatenate([c[:, :2], c[:, :2] * np.array([1.0, -1.0])])
    vals = np.concatenate(
        [
            np.stack([vel[:, 0], vel[:, 1], zeta], axis=1),
            np.stack([vel[:, 0], -vel[:, 1], zeta], axis=1),
        ]
    )
    X, Y = np.meshgrid(grid.x, grid.y)
    x0 = float(fs.nodes[0, 0, 0])
    x1 = float(fs.nodes[-1, 0, 0])
    y1 = float(fs.nodes[0, -1, 1])
    blend = blend_lpp * solution.lpp_m
    inside = (X > x0) & (X < x1) & (np.abs(Y) < y1)
    w = np.zeros_like(X)
    d = np.minimum(np.minimum(X - x0, x1 - X), y1 - np.abs(Y))
    w[inside] = _taper(1.0 - d[inside] / blend)
    out = np.zeros((3, *X.shape))
    if np.any(inside):
        interp = LinearNDInterpolator(pts, vals)
        f = np.asarray(interp(X[inside], Y[inside]), dtype=np.float64)
        ok = np.all(np.isfinite(f), axis=1)
        w_in = w[inside]
        w_in[~ok] = 0.0
        w[inside] = w_in
        f[~ok] = 0.0
        for k in range(3):
            out[k][inside] = f[:, k]
    return out[0], out[1], out[2], w
