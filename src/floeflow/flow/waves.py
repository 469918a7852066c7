"""Build a steady flow around a hull: `build_flow(hull, froude=..., mode=...)` (docs/design.md §5).

Modes:
- ``uniform``: the undisturbed stream (`UniformFlow`).
- ``rigid-lid``: the double-body flow of the real hull (source panels) near the hull, blended into
  the thin ship's rigid-lid field further out; a flat surface (eta = 0).
- ``waves``: thin-ship sources with the Kelvin response by FFT (damping-extrapolated), plus the
  near-hull correction V = V_doublebody + (V_fft - V_fft_rigidlid)
  (docs/design.md §5, step 3); eta from
  Bernoulli, (U^2 - |V|^2) / (2 g).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import Literal

import numpy as np

from floeflow.constants import GRAVITY_M_S2, WATER_DENSITY_KG_M3, froude_to_speed
from floeflow.errors import FloeflowError, require_positive
from floeflow.flow import kelvin, kernels
from floeflow.flow.base import FloatArray, FlowField, HullLike
from floeflow.flow.blas import one_blas_thread
from floeflow.flow.grid import SMALLEST_DEFAULT_FLOE_M, FlowGrid, KelvinGrid, choose_grid
from floeflow.flow.gridded import GriddedFlow, fill_inside
from floeflow.flow.panels import DoubleBodySolution, hull_panels
from floeflow.flow.subsurface import (
    DoubleBodyGrid,
    SubsurfaceField,
    double_body_grid,
    null_double_body,
    null_wave_levels,
    wave_levels,
)
from floeflow.flow.thin_ship import thin_ship_sources
from floeflow.flow.uniform import UniformFlow

FlowMode = Literal["waves", "rigid-lid", "uniform"]
MODES: tuple[str, ...] = ("waves", "rigid-lid", "uniform")
NearField = Literal["thin-ship", "panel"]
NEAR_FIELDS: tuple[str, ...] = ("thin-ship", "panel")

MAX_FROUDE = 0.45
"""Above Fr ~ 0.45 the bow wave breaks and the hull sinks and trims strongly; the linear
thin-ship model with a fixed hull is no longer meaningful (the hump of wave resistance is at
Fr ~ 0.5 for slender hulls)."""

_DOUBLE_BODY_CACHE: dict[int, tuple[object, tuple[int, int], DoubleBodySolution]] = {}
_DOUBLE_BODY_GRID_CACHE: dict[
    tuple[int, tuple[int, int], float], tuple[object, DoubleBodyGrid]
] = {}
_NEAR_FIELD_CACHE: dict[int, tuple[object, tuple[int, int], FlowGrid, FloatArray]] = {}


def check_froude(froude: float) -> float:
    """Return Fr, or raise `FloeflowError` unless 0 < Fr <= MAX_FROUDE."""
    fr = float(froude)
    if not math.isfinite(fr) or fr <= 0.0:
        raise FloeflowError(f"the Froude number must be > 0, got {froude!r}.")
    if fr > MAX_FROUDE:
        raise FloeflowError(
            f"Froude number {fr:g} is above {MAX_FROUDE}: the linear wave model (thin ship, fixed "
            "sinkage and trim, no breaking) is not meaningful there; use Fr <= 0.45 or an "
            "OpenFOAM flow."
        )
    return fr


def double_body(hull: HullLike, *, panels: tuple[int, int] = (64, 10)) -> DoubleBodySolution:
    """The hull's double-body source-panel solution for U = 1, solved once per hull object."""
    key = id(hull)
    hit = _DOUBLE_BODY_CACHE.get(key)
    if hit is not None and hit[0] is hull and hit[1] == panels:
        return hit[2]
    tri = hull_panels(hull, n_x=panels[0], n_z=panels[1])
    sol = DoubleBodySolution.solve(tri, mirror_y=True, mirror_z=True)
    if len(_DOUBLE_BODY_CACHE) > 8:
        _DOUBLE_BODY_CACHE.clear()
    _DOUBLE_BODY_CACHE[key] = (hull, panels, sol)
    return sol


def double_body_near_field(
    hull: HullLike, *, panels: tuple[int, int] = (64, 10)
) -> tuple[FlowGrid, FloatArray]:
    """Double-body surface velocity (ny, nx, 2) for U = 1 on the coarse near-hull grid.

    The grid has spacing B / 16 and reaches 0.15 Lpp beyond the ends and 1.5 B beyond the sides;
    cells inside the waterline hold their nearest outside value. Computed once per hull.
    """
    key = id(hull)
    hit = _NEAR_FIELD_CACHE.get(key)
    if hit is not None and hit[0] is hull and hit[1] == panels:
        return hit[2], hit[3]
    lpp, beam = float(hull.lpp_m), float(hull.beam_m)
    sol = double_body(hull, panels=panels)
    h = beam / 16.0
    bx = 0.5 * lpp + 0.15 * lpp
    by = 0.5 * beam + 1.5 * beam
    nx = 2 * math.ceil(bx / h) + 1
    ny = 2 * math.ceil(by / h) + 1
    cg = FlowGrid(x0=-(nx // 2) * h, y0=-(ny // 2) * h, dx=h, dy=h, nx=nx, ny=ny)
    X, Y = np.meshgrid(cg.x, cg.y)
    pts = np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], axis=1)
    inside_c = _waterline_mask(hull, cg)
    V = np.zeros((cg.ny, cg.nx, 2))
    out = ~inside_c.ravel()
    V.reshape(-1, 2)[out] = sol.velocity(pts[out], 1.0)[:, :2]
    V = np.ascontiguousarray(fill_inside(V, inside_c))
    if len(_NEAR_FIELD_CACHE) > 8:
        _NEAR_FIELD_CACHE.clear()
    _NEAR_FIELD_CACHE[key] = (hull, panels, cg, V)
    return cg, V


def _waterline_mask(hull: HullLike, grid: FlowGrid) -> np.ndarray:
    y_half = np.asarray(hull.half_breadth(grid.x, np.zeros(grid.nx)), dtype=np.float64)
    y_half = np.where(np.isfinite(y_half), y_half, 0.0)
    return np.abs(grid.y)[:, None] < y_half[None, :]


def _taper(s: np.ndarray) -> np.ndarray:
    """1 for s <= 0, 0 for s >= 1, raised cosine in between."""
    c = np.clip(s, 0.0, 1.0)
    return 0.5 * (1.0 + np.cos(np.pi * c))


def near_hull_correction(
    hull: HullLike,
    grid: FlowGrid,
    speed_m_s: float,
    v_rigid_lid: tuple[FloatArray, FloatArray],
    *,
    panels: tuple[int, int] = (64, 10),
) -> tuple[FloatArray, FloatArray]:
    """w (V_doublebody - V_thin_rigidlid) on the grid, (u, v) each (ny, nx) [m/s].

    The panel velocity comes from `double_body_near_field` (a coarse grid, once per hull, scaled
    by U), interpolated bilinearly, and tapered to zero by the weight w over the outer part of
    its box (beyond 0.5 B from the sides and beyond the ends).
    """
    lpp, beam = float(hull.lpp_m), float(hull.beam_m)
    cg, V1 = double_body_near_field(hull, panels=panels)
    h = cg.dx
    bx = -cg.x0
    by = -cg.y0
    V = speed_m_s * V1
    xs, ys = np.meshgrid(grid.x, grid.y)
    sel = (np.abs(xs) <= bx) & (np.abs(ys) <= by)
    vdb = kernels.sample_grid(
        np.ascontiguousarray(V),
        cg.x0,
        cg.y0,
        h,
        h,
        np.ascontiguousarray(xs[sel]),
        np.ascontiguousarray(ys[sel]),
        np.array([-speed_m_s, 0.0]),
        False,
    )
    sx = (np.abs(xs[sel]) - 0.5 * lpp) / (bx - 0.5 * lpp)
    sy = (np.abs(ys[sel]) - (0.5 * beam + 0.5 * beam)) / (by - beam)
    w = _taper(sx) * _taper(sy)
    cu = np.zeros_like(xs)
    cv = np.zeros_like(xs)
    cu[sel] = w * (vdb[:, 0] - (-speed_m_s + v_rigid_lid[0][sel]))
    cv[sel] = w * (vdb[:, 1] - v_rigid_lid[1][sel])
    return cu, cv


@one_blas_thread
def build_flow(
    hull: HullLike | None,
    *,
    froude: float | None = None,
    speed_m_s: float | None = None,
    mode: FlowMode = "waves",
    smallest_floe_m: float = SMALLEST_DEFAULT_FLOE_M,
    spacing_m: float | None = None,
    domain_m: tuple[float, float, float] | None = None,
    damping_length_m: float | None = None,
    surface_tension_n_m: float = 0.0,
    n_layers: int = 4,
    panels: tuple[int, int] = (64, 10),
    near_hull_correction_on: bool = True,
    interpolation: Literal["cubic", "linear"] = "cubic",
    progress: Callable[[str], None] | None = None,
    below_surface: bool = False,
    near_field: NearField = "thin-ship",
    panel_resolution: object | None = None,
) -> FlowField:
    """The steady flow around ``hull`` at one speed, in one of `MODES`.

    Parameters
    ----------
    hull : lpp_m, beam_m, draught_m, half_breadth(x_m, z_m) (a `floeflow.hull.Hull`).
    froude, speed_m_s : give one; Fr = U / sqrt(g Lpp), 0 < Fr <= 0.45.
    mode : "waves" (default), "rigid-lid" or "uniform".
    smallest_floe_m : smallest floe diameter [m]; shorter scales are filtered (default 0.0564 m).
    spacing_m, domain_m, damping_length_m : see `floeflow.flow.grid.choose_grid`.
    surface_tension_n_m : surface tension in the dispersion relation [N/m]; 0 (default) for pure
        gravity waves, `floeflow.flow.kelvin.WATER_SURFACE_TENSION_N_M` (0.0728) for clean water.
    n_layers : thin-ship depth layers (default 4).
    panels : (n_x, n_z) double-body panels per side (default 64 x 10).
    near_hull_correction_on : add the double-body correction (default True).
    interpolation : "cubic" (default) or "linear" sampling.
    progress : optional callback called with a short label before each stage.
    below_surface : also build the flow below the surface down to 1.3 T (the 6-DOF floes'
        `sample_below`; `floeflow.flow.subsurface`); default False (surface only, as before).
    near_field : "thin-ship" (default) or "panel": in `waves` mode, the Rankine-source panel
        solution with Dawson's free surface (`floeflow.flow.rankine`) replaces the field near
        the hull, cross-faded into the FFT field (`floeflow.flow.rankine.near_field`). Where
        the budget gives fewer panels per wavelength than the minimum, the free surface is
        shrunk towards the hull (`near_field_resolution`) and ``attrs["near_field"]`` names the
        panels per wavelength and the extent used; where even that fails the thin-ship field is
        kept and the attribute says so.
    panel_resolution : a `floeflow.flow.rankine.Resolution` for the panel near field.
    """
    if mode not in MODES:
        raise FloeflowError(f"mode must be one of {', '.join(MODES)}; got {mode!r}.")
    if near_field not in NEAR_FIELDS:
        raise FloeflowError(
            f"near_field must be one of {', '.join(NEAR_FIELDS)}; got {near_field!r}."
        )
    if near_field == "panel" and mode != "waves":
        raise FloeflowError(
            f"near_field='panel' is the wave solution near the hull, for mode='waves'; mode "
            f"{mode!r} already uses the double-body panels near the hull (drop the option)."
        )
    if hull is None:
        raise FloeflowError("a hull is required; pass Hull.kcs() or a hull loaded from a file.")
    lpp = require_positive("hull lpp_m", hull.lpp_m)
    if (froude is None) == (speed_m_s is None):
        raise FloeflowError("give exactly one of froude= or speed_m_s=.")
    if froude is not None:
        fr = float(froude)
    else:
        fr = float(speed_m_s or 0.0) / math.sqrt(GRAVITY_M_S2 * lpp)
    fr = check_froude(fr)
    U = froude_to_speed(fr, lpp)
    if mode == "uniform":
        return UniformFlow(speed_m_s=U)
    say = progress or (lambda _s: None)
    kg = choose_grid(
        speed_m_s=U,
        lpp_m=lpp,
        beam_m=float(hull.beam_m),
        smallest_floe_m=smallest_floe_m,
        spacing_m=spacing_m,
        domain_m=domain_m,
        damping_length_m=damping_length_m,
    )
    say("thin-ship sources")
    sources = thin_ship_sources(hull, U, kelvin.box_x(kg), n_layers=n_layers)
    say("Kelvin FFT")
    spectra = kelvin.surface_spectra(
        sources, kg, U, surface_tension_n_m=surface_tension_n_m, density_kg_m3=WATER_DENSITY_KG_M3
    )
    v_rl = kelvin.spectrum_to_velocity(spectra.rigid_lid, kg)
    grid = kg.out
    if mode == "waves":
        up, vp = kelvin.spectrum_to_velocity(spectra.free_surface, kg)
    else:
        up, vp = v_rl
    u = -U + up
    v = vp.copy()
    if near_hull_correction_on:
        say("double-body panels")
        cu, cv = near_hull_correction(hull, grid, U, v_rl, panels=panels)
        u += cu
        v += cv
    inside = _waterline_mask(hull, grid)
    head = (U * U - (u * u + v * v)) / (2.0 * GRAVITY_M_S2)  # Bernoulli surface head [m]
    eta = head if mode == "waves" else np.zeros_like(u)
    used: str = near_field
    if near_field == "panel":
        from floeflow.flow.rankine import Resolution, solve_dawson
        from floeflow.flow.rankine.near_field import near_field_resolution, panel_surface_on_grid

        res = panel_resolution if isinstance(panel_resolution, Resolution) else Resolution()
        chosen = near_field_resolution(hull, U, res)
        if chosen is not None:
            used = chosen.describe(res)
            say(f"Rankine panels (Dawson): {used}")
            sol = solve_dawson(hull, U, resolution=chosen.resolution)
            pu, pv, peta, w = panel_surface_on_grid(sol, grid, blend_lpp=chosen.blend_lpp)
            u = w * pu + (1.0 - w) * u
            v = w * pv + (1.0 - w) * v
            eta = w * peta + (1.0 - w) * eta
            head = eta
        else:
            used = "thin-ship (panel unresolved)"
    say("gridded field")
    flow = GriddedFlow.from_surface(
        grid,
        U,
        u,
        v,
        eta,
        inside_hull=inside,
        interpolation=interpolation,
        mode=mode,
        attrs={**_attrs(fr, kg, surface_tension_n_m, n_layers), "near_field": used},
        pressure_head_m=head,
    )
    if not below_surface:
        return flow
    say("flow below the surface")
    phi_wave = spectra.free_surface - spectra.rigid_lid if mode == "waves" else None
    sub = _subsurface(hull, kg, U, phi_wave, panels=panels, double_body_on=near_hull_correction_on)
    return replace(flow, subsurface=sub)


SUBSURFACE_FLOOR_DRAUGHTS = 1.3
"""The flow below the surface reaches this many draughts below the calm waterline [-]."""


def _subsurface(
    hull: HullLike,
    kg: KelvinGrid,
    speed_m_s: float,
    phi_wave_hat: np.ndarray | None,
    *,
    panels: tuple[int, int],
    double_body_on: bool,
) -> SubsurfaceField:
    """The double-body grid (once per hull, for U = 1; null where the surface flow has no
    near-hull correction) and the wave levels (phi_wave_hat None: a rigid lid, null waves)."""
    lpp, beam = float(hull.lpp_m), float(hull.beam_m)
    floor = -SUBSURFACE_FLOOR_DRAUGHTS * float(hull.draught_m)
    key = (id(hull), panels, floor)
    hit = _DOUBLE_BODY_GRID_CACHE.get(key)
    if not double_body_on:
        db = null_double_body()
    elif hit is not None and hit[0] is hull:
        db = hit[1]
    else:
        db = double_body_grid(hull, double_body(hull, panels=panels), floor_m=floor)
        if len(_DOUBLE_BODY_GRID_CACHE) > 8:
            _DOUBLE_BODY_GRID_CACHE.clear()
        _DOUBLE_BODY_GRID_CACHE[key] = (hull, db)
    if phi_wave_hat is None:
        waves = null_wave_levels()
    else:
        box = (-0.65 * lpp, 0.65 * lpp, 0.5 * beam + 0.25 * lpp)
        waves = wave_levels(phi_wave_hat, kg, speed_m_s, floor_m=floor, box_m=box)
    return SubsurfaceField(speed_m_s=speed_m_s, double_body=db, waves=waves, floor_m=floor)


def _attrs(fr: float, kg: KelvinGrid, tension: float, n_layers: int) -> dict[str, float | str]:
    return {
        "froude": fr,
        "spacing_m": kg.out.dx,
        "damping_length_m": kg.damping_length_m,
        "damping_extrapolation": "2 F(l_d) - F(l_d / 2)",
        "filter_length_m": kg.filter_length_m if kg.filter_length_m is not None else 0.0,
        "fft_box": f"{kg.nx_fft} x {kg.ny_fft}",
        "surface_tension_n_m": tension,
        "thin_ship_layers": n_layers,
    }
