"""The flow below the free surface, for floes that the hull pushes down (the 6-DOF model).

A `GriddedFlow` stores the flow at the calm surface z = 0. Below it, its `SubsurfaceField` adds
the change with depth of the two parts the surface flow is made of (docs/flow.md, "The flow below
the surface"):

* the **double body** (rigid lid): the source-panel velocity of the hull
  (`floeflow.flow.panels.DoubleBodySolution`) at the nodes of a 3-D grid around the hull, for
  U = 1 and scaled by U; the change V_db(x, y, z) - V_db(x, y, 0) is added (zero at z = 0);
* the **ship waves**: the wave part of the linear Kelvin potential (free surface minus rigid lid
  of the thin ship, `floeflow.flow.kelvin`) is harmonic and regular in z < 0, so each Fourier
  component decays as exp(k z), k = |(kx, ky)| (Newman, Marine Hydrodynamics (1977) §6.2; Lighthill,
  Waves in Fluids (1978) ch. 3). Its velocity (u, v, w) is computed by FFT at levels equally spaced
  in s = exp(k0 z), k0 = g / U^2 the transverse wavenumber (a transverse wave is then linear in s
  and interpolates exactly; a diverging wave at k = m k0 is s^m), and the change
  V_w(z) - V_w(0) is added for u and v, the whole w_w for w.

The thin ship's own rigid-lid part (the far field beyond the near-hull box) keeps its surface
value at every depth; outside the two boxes the sample is the surface flow. Velocity above z = 0
(a crest) is the z = 0 value, below the grids' floor the floor value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit
from scipy import fft as sfft

from floeflow.constants import GRAVITY_M_S2
from floeflow.errors import FloeflowError
from floeflow.flow.base import FloatArray, FlowField, HullLike
from floeflow.flow.grid import KelvinGrid
from floeflow.flow.kernels import accumulate_point
from floeflow.flow.panels import DoubleBodySolution

N_WAVE_LEVELS = 8
"""Levels of the wave part below the surface, equally spaced in s = exp(k0 z) from the floor to
s = 1 (z = 0). Between levels the velocity is the cubic Hermite interpolant in s of the values
and their exact z-derivatives: exact for components of wavenumber up to 3 k0 (s, s^2, s^3) and
within m (m - 1) (m - 2) (m - 3) / (384 (N - 1)^4) of the surface amplitude at k = m k0
(3e-5 at m = 4, 2e-3 at m = 8)."""


class DoubleBodyGrid(NamedTuple):
    """The double-body velocity for the stream (-1, 0, 0) on a 3-D grid, y >= 0 half.

    Attributes
    ----------
    origin_m : (3,) node (0, 0, 0) [m]; origin_m[1] = 0 (mirrored in y: v changes sign).
    spacing_m : (3,) node spacing [m].
    velocity : (nx, ny, nz, 3) total velocity for U = 1 m/s [-]; nodes inside the hull hold the
        value of the nearest node outside; the top level is z = 0.
    """

    origin_m: FloatArray
    spacing_m: FloatArray
    velocity: FloatArray


class WaveLevels(NamedTuple):
    """The wave part's velocity at levels below the surface, over a box around the hull.

    Attributes
    ----------
    x0_m, y0_m, dx_m, dy_m : the (x, y) grid of the box [m] (both signs of y).
    k0_per_m : transverse wavenumber g / U^2 [rad/m].
    s_min : s = exp(k0 z) of the lowest level [-]; level l is at s = s_min + l ds.
    ds : level spacing in s [-].
    velocity : (n_levels, ny, nx, 6) wave-part velocity (u, v, w) [m/s] and its z-derivative
        (du/dz, dv/dz, dw/dz) [1/s], float32.
    """

    x0_m: float
    y0_m: float
    dx_m: float
    dy_m: float
    k0_per_m: float
    s_min: float
    ds: float
    velocity: np.ndarray


def null_double_body() -> DoubleBodyGrid:
    """A double-body part that adds nothing anywhere (its box lies out of reach): the null
    component, for a surface flow built without the near-hull correction."""
    far = np.array([1e12, 0.0, -1.0])
    return DoubleBodyGrid(far, np.ones(3), np.zeros((2, 2, 2, 3)))


def null_wave_levels() -> WaveLevels:
    """A wave part that is zero everywhere (rigid lid): the null component."""
    return WaveLevels(0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 1.0, np.zeros((2, 2, 2, 6), dtype=np.float32))


@dataclass(frozen=True, eq=False)
class SubsurfaceField:
    """What a `GriddedFlow` adds below its surface (see the module docstring).

    Attributes
    ----------
    speed_m_s : ship speed U [m/s].
    double_body : the double-body grid for U = 1 (scaled by U when sampled).
    waves : the wave part's levels (`null_wave_levels()` for a rigid lid).
    floor_m : the lowest z the grids reach [m] (< 0).
    """

    speed_m_s: float
    double_body: DoubleBodyGrid
    waves: WaveLevels
    floor_m: float

    def velocity_change(
        self, x: FloatArray, y: FloatArray, z: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """The change with depth (n, 2) of (u, v) and the vertical velocity w (n,) [m/s]."""
        out = subsurface_change(
            self.double_body,
            self.waves,
            float(self.speed_m_s),
            np.ascontiguousarray(x, dtype=np.float64),
            np.ascontiguousarray(y, dtype=np.float64),
            np.ascontiguousarray(z, dtype=np.float64),
        )
        return out[:, :2], np.ascontiguousarray(out[:, 2])


# ------------------------------------------------------------------------------------ builders
def double_body_grid(
    hull: HullLike,
    solution: DoubleBodySolution,
    *,
    floor_m: float,
    spacing_m: tuple[float, float, float] | None = None,
) -> DoubleBodyGrid:
    """The double-body velocity for U = 1 on a 3-D grid around ``hull``, from z = ``floor_m`` to 0.

    The box reaches 0.1 Lpp beyond both ends and one beam beyond the side (where the change with
    depth has fallen below 0.5 % of U on the KCS model); default spacing
    (Lpp / 100, B / 24, T / 12). Nodes inside the hull (|y| < Y(x, z)) take the value of the
    nearest outside node (scipy.ndimage.distance_transform_edt's indices).
    """
    from scipy import ndimage

    lpp, beam, t = float(hull.lpp_m), float(hull.beam_m), float(hull.draught_m)
    if not (math.isfinite(floor_m) and floor_m < 0.0):
        raise FloeflowError(f"floor_m must be below the surface (< 0) [m], got {floor_m!r}.")
    h = np.array(spacing_m if spacing_m is not None else (lpp / 100.0, beam / 24.0, t / 12.0))
    x_lo, x_hi = -0.5 * lpp - 0.1 * lpp, 0.5 * lpp + 0.1 * lpp
    x_range = getattr(hull, "x_range_m", None)
    if x_range is not None:
        x_lo, x_hi = float(x_range[0]) - 0.1 * lpp, float(x_range[1]) + 0.1 * lpp
    nx = math.ceil((x_hi - x_lo) / h[0]) + 1
    ny = math.ceil(1.5 * beam / h[1]) + 1
    nz = math.ceil(-floor_m / h[2]) + 1
    h[2] = -floor_m / (nz - 1)  # the top level is exactly z = 0
    origin = np.array([x_lo, 0.0, floor_m])
    xs = origin[0] + h[0] * np.arange(nx)
    ys = h[1] * np.arange(ny)
    zs = floor_m + h[2] * np.arange(nz)
    zs[-1] = 0.0
    X, Y, Z = np.meshgrid(xs, ys, zs, indexing="ij")
    half = np.asarray(hull.half_breadth(X, Z), dtype=np.float64)
    inside = Y < np.where(np.isfinite(half), half, 0.0)
    vel = np.zeros((nx, ny, nz, 3))
    pts = np.stack([X[~inside], Y[~inside], Z[~inside]], axis=1)
    vel[~inside] = solution.velocity(pts, 1.0)
    if np.any(inside):
        _, idx = ndimage.distance_transform_edt(inside, sampling=h, return_indices=True)
        vel = vel[idx[0], idx[1], idx[2]]
    return DoubleBodyGrid(origin, h, np.ascontiguousarray(vel))


def wave_levels(
    phi_wave_hat: np.ndarray,
    kg: KelvinGrid,
    speed_m_s: float,
    *,
    floor_m: float,
    box_m: tuple[float, float, float],
    n_levels: int = N_WAVE_LEVELS,
) -> WaveLevels:
    """The wave part's velocity below the surface from its surface-potential spectrum.

    Parameters
    ----------
    phi_wave_hat : (ny_fft, nx_fft // 2 + 1) rfft2 spectrum of the wave part of the potential at
        z = 0, on ``kg``'s layout (free surface minus rigid lid, `floeflow.flow.kelvin`).
    kg : the FFT box.
    speed_m_s : U [m/s] (sets k0 = g / U^2 and so the levels).
    floor_m : depth of the lowest level [m] (< 0).
    box_m : (x_min, x_max, y_half_width) of the stored box [m], clipped to the output window.
    n_levels : number of levels (>= 2).
    """
    from floeflow.flow.kelvin import wavenumbers

    if n_levels < 2:
        raise FloeflowError(f"n_levels must be >= 2, got {n_levels}.")
    if not (math.isfinite(floor_m) and floor_m < 0.0):
        raise FloeflowError(f"floor_m must be below the surface (< 0) [m], got {floor_m!r}.")
    out = kg.out
    k0 = GRAVITY_M_S2 / (speed_m_s * speed_m_s)
    s_min = math.exp(k0 * floor_m)
    ds = (1.0 - s_min) / (n_levels - 1)
    x_min, x_max, y_half = box_m
    i0 = max(0, math.floor((x_min - out.x0) / out.dx))
    i1 = min(out.nx - 1, math.ceil((x_max - out.x0) / out.dx))
    j0 = max(0, math.floor((-y_half - out.y0) / out.dy))
    j1 = min(out.ny - 1, math.ceil((y_half - out.y0) / out.dy))
    kx, ky = wavenumbers(kg)
    KX = kx[None, :]
    KY = ky[:, None]
    K = np.sqrt(KX * KX + KY * KY)
    scale = 1.0 / (out.dx * out.dy)
    shape = (kg.ny_fft, kg.nx_fft)
    vel = np.empty((n_levels, j1 - j0 + 1, i1 - i0 + 1, 6), dtype=np.float32)
    # The inverse 2-D FFT in two passes, each cut to what the box needs: along y for the kx
    # columns that carry any amplitude (the spectrum is low-pass filtered), keeping the box's
    # rows; then along x, keeping its columns. Same result as irfft2, a fraction of the work.
    amplitude = np.abs(phi_wave_hat).max(axis=0)
    live = np.nonzero(amplitude > 1e-12 * max(float(amplitude.max()), 1e-300))[0]
    n_kx = int(live.max()) + 1 if live.size else 1
    rows = ((round(out.y0 / out.dy) + np.arange(out.ny)) % kg.ny_fft)[j0 : j1 + 1]
    cols = kg.i_out + np.arange(i0, i1 + 1)
    spec_all = phi_wave_hat[:, :n_kx]
    KXc, KYc, Kc = KX[:, :n_kx], np.broadcast_to(KY, (KY.shape[0], n_kx)), K[:, :n_kx]
    factors = (1j * KXc, 1j * KYc, Kc, 1j * KXc * Kc, 1j * KYc * Kc, Kc * Kc)  # d/dz e^{kz} = k
    for level in range(n_levels):
        s = s_min + level * ds
        z = floor_m if level == 0 else math.log(min(s, 1.0)) / k0
        spec = spec_all * np.exp(Kc * z) if level < n_levels - 1 else spec_all
        for c, factor in enumerate(factors):
            half = sfft.ifft(factor * spec, axis=0, workers=-1)[rows]
            field = sfft.irfft(half, n=shape[1], axis=1, workers=-1)[:, cols] * scale
            vel[level, :, :, c] = field
    return WaveLevels(
        x0_m=out.x0 + i0 * out.dx,
        y0_m=out.y0 + j0 * out.dy,
        dx_m=out.dx,
        dy_m=out.dy,
        k0_per_m=k0,
        s_min=s_min,
        ds=ds,
        velocity=np.ascontiguousarray(vel),
    )


# ------------------------------------------------------------------------------------ kernels
WORK_SIZE = 32
"""Length of the scratch array the point kernels take (no allocation per point)."""


@njit(cache=True)
def _double_body_at(
    g: DoubleBodyGrid, x: float, y: float, z: float
) -> tuple[bool, float, float, float]:
    """(inside the box, u, v, w): trilinear double-body velocity for U = 1 at (x, |y|, z), the
    sign of v restored (z is clamped to the grid's floor and top)."""
    sign = 1.0
    if y < 0.0:
        y = -y
        sign = -1.0
    v = g.velocity
    nx, ny, nz, _ = v.shape
    fx = (x - g.origin_m[0]) / g.spacing_m[0]
    fy = y / g.spacing_m[1]
    fz = (z - g.origin_m[2]) / g.spacing_m[2]
    if fx < 0.0 or fx > nx - 1 or fy > ny - 1:
        return False, 0.0, 0.0, 0.0
    fz = min(max(fz, 0.0), nz - 1.0)
    i = min(int(fx), nx - 2)
    j = min(int(fy), ny - 2)
    k = min(int(fz), nz - 2)
    tx, ty, tz = fx - i, fy - j, fz - k
    r0 = 0.0
    r1 = 0.0
    r2 = 0.0
    for c in range(3):
        c00 = v[i, j, k, c] + tx * (v[i + 1, j, k, c] - v[i, j, k, c])
        c10 = v[i, j + 1, k, c] + tx * (v[i + 1, j + 1, k, c] - v[i, j + 1, k, c])
        c01 = v[i, j, k + 1, c] + tx * (v[i + 1, j, k + 1, c] - v[i, j, k + 1, c])
        c11 = v[i, j + 1, k + 1, c] + tx * (v[i + 1, j + 1, k + 1, c] - v[i, j + 1, k + 1, c])
        c0 = c00 + ty * (c10 - c00)
        c1 = c01 + ty * (c11 - c01)
        value = c0 + tz * (c1 - c0)
        if c == 0:
            r0 = value
        elif c == 1:
            r1 = sign * value
        else:
            r2 = value
    return True, r0, r1, r2


@njit(cache=True)
def _waves_at(
    w: WaveLevels, x: float, y: float, s: float, lo: np.ndarray, hi: np.ndarray
) -> tuple[bool, float, float, float]:
    """(inside the box, u, v, w): wave-part velocity at (x, y) and level coordinate
    s = exp(k0 z), Catmull-Rom in (x, y), cubic Hermite in s; ``lo``, ``hi`` are (6,) scratch."""
    v = w.velocity
    nl, ny, nx, nc = v.shape
    fx = (x - w.x0_m) / w.dx_m
    fy = (y - w.y0_m) / w.dy_m
    if fx < 0.0 or fy < 0.0 or fx > nx - 1 or fy > ny - 1:
        return False, 0.0, 0.0, 0.0
    fl = min(max((s - w.s_min) / w.ds, 0.0), nl - 1.0)
    if fl >= nl - 1.0:  # the top level, z = 0
        hi[:nc] = 0.0
        accumulate_point(v[nl - 1], w.x0_m, w.y0_m, w.dx_m, w.dy_m, x, y, hi, True, 1.0, hi)
        return True, hi[0], hi[1], hi[2]
    k = min(int(fl), nl - 2)
    t = fl - k
    lo[:nc] = 0.0
    hi[:nc] = 0.0
    # the point is inside the box: accumulate_point's far-field argument is never read
    accumulate_point(v[k], w.x0_m, w.y0_m, w.dx_m, w.dy_m, x, y, lo, True, 1.0, lo)
    accumulate_point(v[k + 1], w.x0_m, w.y0_m, w.dx_m, w.dy_m, x, y, hi, True, 1.0, hi)
    s0 = max(w.s_min + k * w.ds, 1e-300)
    s1 = w.s_min + (k + 1) * w.ds
    t2 = t * t
    t3 = t2 * t
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0
    h10 = t3 - 2.0 * t2 + t
    h01 = -2.0 * t3 + 3.0 * t2
    h11 = t3 - t2
    # dV/ds = (dV/dz) / (k0 s), since ds/dz = k0 s
    a0 = h10 * w.ds / (w.k0_per_m * s0)
    a1 = h11 * w.ds / (w.k0_per_m * s1)
    u = h00 * lo[0] + a0 * lo[3] + h01 * hi[0] + a1 * hi[3]
    vv = h00 * lo[1] + a0 * lo[4] + h01 * hi[1] + a1 * hi[4]
    ww = h00 * lo[2] + a0 * lo[5] + h01 * hi[2] + a1 * hi[5]
    return True, u, vv, ww


@njit(cache=True)
def change_at(
    db: DoubleBodyGrid,
    waves: WaveLevels,
    speed_m_s: float,
    x: float,
    y: float,
    z: float,
    work: np.ndarray,
) -> tuple[float, float, float]:
    """(du, dv, w) [m/s]: the change with depth of (u, v) from the surface value, and the
    vertical velocity, at (x, y, z) [m]; z >= 0 reads as z = 0 (no change, w of the surface).
    ``work`` is a scratch array of at least `WORK_SIZE` floats."""
    du = 0.0
    dv = 0.0
    dw = 0.0
    zp = min(z, 0.0)
    if zp < 0.0:  # at z = 0 the double body changes nothing and its w is 0 (the lid)
        ok_a, ua, va, wa = _double_body_at(db, x, y, zp)
        ok_b, ub, vb, _ = _double_body_at(db, x, y, 0.0)
        if ok_a and ok_b:
            du += speed_m_s * (ua - ub)
            dv += speed_m_s * (va - vb)
            dw += speed_m_s * wa
    lo = work[0:6]
    hi = work[6:12]
    ok_a, ua, va, wa = _waves_at(waves, x, y, math.exp(waves.k0_per_m * zp), lo, hi)
    if ok_a:
        dw += wa
        if zp < 0.0:
            _, ub, vb, _ = _waves_at(waves, x, y, 1.0, lo, hi)
            du += ua - ub
            dv += va - vb
    return du, dv, dw


@njit(cache=True)
def subsurface_change(
    db: DoubleBodyGrid,
    waves: WaveLevels,
    speed_m_s: float,
    x: np.ndarray,
    y: np.ndarray,
    z: np.ndarray,
) -> np.ndarray:
    """(n, 3): `change_at` at n points (x, y, z) [m]."""
    n = x.shape[0]
    res = np.zeros((n, 3))
    work = np.empty(WORK_SIZE)
    for p in range(n):
        du, dv, dw = change_at(db, waves, speed_m_s, x[p], y[p], z[p], work)
        res[p, 0] = du
        res[p, 1] = dv
        res[p, 2] = dw
    return res


class SurfaceGrid(NamedTuple):
    """A `GriddedFlow`'s surface grid as a numba argument (`GriddedFlow.surface_grid`).

    Attributes
    ----------
    values : (ny, nx, 7) channels `floeflow.flow.base.CHANNELS` [SI].
    x0_m, y0_m, dx_m, dy_m : grid origin and spacing [m].
    cubic : Catmull-Rom (True) or bilinear (False) interpolation.
    speed_m_s : U [m/s]; outside the grid the stream (-U, 0) on a calm surface.
    """

    values: FloatArray
    x0_m: float
    y0_m: float
    dx_m: float
    dy_m: float
    cubic: bool
    speed_m_s: float


@njit(cache=True)
def sample_below_at(
    surface: SurfaceGrid,
    db: DoubleBodyGrid,
    waves: WaveLevels,
    x: float,
    y: float,
    z: float,
    out: np.ndarray,
    work: np.ndarray,
) -> None:
    """Into ``out`` (4,): u, v, w [m/s] and the dynamic head [m] at (x, y, z) [m] (the columns of
    `floeflow.flow.base.BELOW_CHANNELS`; what `GriddedFlow.sample_below_packed` returns), for
    use inside other kernels; ``work`` is a scratch array of at least `WORK_SIZE` floats."""
    nc = surface.values.shape[2]
    acc = work[12 : 12 + nc]
    far = work[12 + nc : 12 + 2 * nc]
    acc[:] = 0.0
    far[:] = 0.0
    far[0] = -surface.speed_m_s
    accumulate_point(
        surface.values,
        surface.x0_m,
        surface.y0_m,
        surface.dx_m,
        surface.dy_m,
        x,
        y,
        far,
        surface.cubic,
        1.0,
        acc,
    )
    du, dv, dw = change_at(db, waves, surface.speed_m_s, x, y, z, work)
    out[0] = acc[0] + du
    out[1] = acc[1] + dv
    out[2] = dw
    speed2 = out[0] * out[0] + out[1] * out[1] + out[2] * out[2]
    out[3] = (surface.speed_m_s * surface.speed_m_s - speed2) / (2.0 * GRAVITY_M_S2) - acc[2]


@njit(cache=True)
def sample_below_many(
    surface: SurfaceGrid,
    db: DoubleBodyGrid,
    waves: WaveLevels,
    x: np.ndarray,
    y: np.ndarray,
    z: np.ndarray,
) -> np.ndarray:
    """(n, 4) `sample_below_at` at n points (x, y, z) [m]."""
    n = x.shape[0]
    out = np.empty((n, 4))
    work = np.empty(WORK_SIZE)
    for p in range(n):
        sample_below_at(surface, db, waves, x[p], y[p], z[p], out[p], work)
    return out


def pressure_acceleration(
    flow: FlowField, x: FloatArray, y: FloatArray, z: FloatArray, *, step_m: float = 0.005
) -> FloatArray:
    """-grad(p_dyn) / rho [m/s^2], (n, 3), at points (x, y, z) [m] of any `FlowField`.

    p_dyn = rho g ``dynamic_head`` is the pressure less the hydrostatic pressure under the local
    free surface (`floeflow.flow.base.FlowBelowSample`), so this is the acceleration its
    gradient gives the water (the Froude-Krylov part a body of displaced mass m feels is m times
    it, the hydrostatic part being integrated separately). Central differences of
    ``sample_below_packed`` over +-``step_m`` (default 5 mm, a tenth of the smallest default floe);
    in z one-sided where the upper point would be above z = 0. For a rigid lid at z = 0 its
    horizontal part is -g times the lid's head gradient (the surface sample's deta_dx, deta_dy).
    """
    return below_and_pressure_acceleration(flow, x, y, z, step_m=step_m, below=False)[1]


def below_and_pressure_acceleration(
    flow: FlowField,
    x: FloatArray,
    y: FloatArray,
    z: FloatArray,
    *,
    step_m: float = 0.005,
    below: bool = True,
) -> tuple[FloatArray, FloatArray]:
    """``flow.sample_below_packed(x, y, z)`` (n, 4) (with ``below``, else (0, 4)) and
    `pressure_acceleration` (n, 3) [m/s^2] at the points, from one ``sample_below_packed`` call
    on the points and the six of each one's stencil (each point is sampled on its own, so the
    values are those of seven separate calls)."""
    xs = np.asarray(x, dtype=np.float64).ravel()
    ys = np.asarray(y, dtype=np.float64).ravel()
    zs = np.minimum(np.asarray(z, dtype=np.float64).ravel(), 0.0)
    if not (math.isfinite(step_m) and step_m > 0.0):
        raise FloeflowError(f"step_m must be finite and > 0 [m], got {step_m!r}.")
    h = step_m
    z_hi = np.minimum(zs + h, 0.0)
    z_lo = z_hi - 2.0 * h
    at = ([xs], [ys], [np.asarray(z, dtype=np.float64).ravel()]) if below else ([], [], [])
    px = np.concatenate([*at[0], xs + h, xs - h, xs, xs, xs, xs])
    py = np.concatenate([*at[1], ys, ys, ys + h, ys - h, ys, ys])
    pz = np.concatenate([*at[2], zs, zs, zs, zs, z_hi, z_lo])
    n = xs.size
    sample = flow.sample_below_packed(px, py, pz)
    k = n if below else 0
    head = sample[k:, 3]
    out = np.empty((n, 3))
    out[:, 0] = (head[0:n] - head[n : 2 * n]) / (2.0 * h)
    out[:, 1] = (head[2 * n : 3 * n] - head[3 * n : 4 * n]) / (2.0 * h)
    out[:, 2] = (head[4 * n : 5 * n] - head[5 * n : 6 * n]) / (z_hi - z_lo)
    return sample[:k], -GRAVITY_M_S2 * out
