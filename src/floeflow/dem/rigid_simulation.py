"""A 6-DOF floe run: model + state + a flow sampler, on a clock of forcing intervals.

Each forcing interval (default 0.01 s, the paper's CFD step) the flow is sampled at the floes
once (`FlowSampler`) and held while the compiled loop `advance_rigid` runs the DEM sub-steps;
`run` returns the interval outputs as an xarray Dataset. With a `RigidIceWindow` floes enter
upstream and leave downstream and at the sides, as in the planar `Simulation`.
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import numpy as np
import xarray as xr
from numba import njit
from numpy.typing import NDArray

from floeflow.dem.hull_sdf import HullSdf
from floeflow.dem.kernels.hull_sdf import sdf_sample
from floeflow.dem.kernels.rigid_types import FlowAtFloes
from floeflow.dem.rigid_model import RigidFloeModel
from floeflow.dem.rigid_state import RigidFloeState
from floeflow.dem.rigid_stepping import advance_rigid, still_water
from floeflow.dem.rigid_window import RigidIceWindow
from floeflow.dem.stability import split_interval
from floeflow.errors import FloeflowError, require_positive
from floeflow.flow.base import FlowField

FloatArray = NDArray[np.float64]


class FlowSampler(Protocol):
    """The flow at the floes: ``sampler(model, state) -> FlowAtFloes``."""

    def __call__(self, model: RigidFloeModel, state: RigidFloeState) -> FlowAtFloes: ...


class StillWater:
    """Calm water at rest (the null flow component)."""

    def __call__(self, model: RigidFloeModel, state: RigidFloeState) -> FlowAtFloes:
        return still_water(state.n_floes)


class SurfaceFlowSampler:
    """A surface `FlowField` at the floes: footprint means of (u, v), eta and its slope.

    The surface velocity stands for the velocity at the floe (vertical part zero) and no
    dynamic-pressure acceleration is given below the surface: a flow that knows the velocity
    and pressure below the surface (the double-body panels) gives a sampler of its own.

    Parameters
    ----------
    flow : FlowField
        Any surface flow (`floeflow.flow`).
    footprint_points : int
        7 (Radon's disk rule, default) or 1 (the centre), as the planar model.
    """

    def __init__(self, flow: FlowField, *, footprint_points: int = 7) -> None:
        if footprint_points not in (1, 7):
            raise FloeflowError(f"footprint_points must be 1 or 7, got {footprint_points!r}.")
        self.flow = flow
        self.footprint_points = footprint_points

    def __call__(self, model: RigidFloeModel, state: RigidFloeState) -> FlowAtFloes:
        from floeflow.hydro.floe_forces import footprint_mean

        n = state.n_floes
        s = footprint_mean(
            self.flow, state.position_m[:, :2], model.radius_m, self.footprint_points
        )
        vel = np.zeros((n, 3))
        vel[:, :2] = s[:, 0:2]
        return FlowAtFloes(
            vel,
            np.ascontiguousarray(s[:, 2]),
            np.ascontiguousarray(s[:, 3:5]),
            np.zeros((n, 3)),
        )


class BelowSurfaceFlowSampler:
    """A `FlowField` that knows the flow below the surface (``build_flow(...,
    below_surface=True)``, `floeflow.flow.subsurface`), at the floes.

    The velocity (u, v, w) and -grad(p_dyn) / rho (`floeflow.flow.pressure_acceleration`) are
    sampled at each floe's centre, at its depth, so a floe pushed under the bow meets the flow
    there (one packed call, `floeflow.flow.subsurface.below_and_pressure_acceleration`); eta
    and its slope are footprint means at the surface, as in `SurfaceFlowSampler`.

    Parameters
    ----------
    flow : FlowField
        A flow with ``sample_below_packed`` (the gridded flows built with ``below_surface=True``
        and `floeflow.flow.UniformFlow`).
    footprint_points : int
        7 (Radon's disk rule, default) or 1 (the centre), for eta and its slope.
    """

    def __init__(self, flow: FlowField, *, footprint_points: int = 7) -> None:
        self.surface = SurfaceFlowSampler(flow, footprint_points=footprint_points)
        self.flow = flow

    def __call__(self, model: RigidFloeModel, state: RigidFloeState) -> FlowAtFloes:
        from floeflow.flow.subsurface import below_and_pressure_acceleration

        at_surface = self.surface(model, state)
        x, y, z = (np.ascontiguousarray(state.position_m[:, k]) for k in range(3))
        below, acceleration = below_and_pressure_acceleration(self.flow, x, y, z)
        return FlowAtFloes(
            np.ascontiguousarray(below[:, 0:3]),
            at_surface.elevation,
            at_surface.slope,
            np.ascontiguousarray(acceleration),
        )


@njit(cache=True)
def _under_hull(sdf: HullSdf, position: FloatArray) -> NDArray[np.bool_]:
    """Whether the waterline point above each floe centre lies inside the hull."""
    out = np.zeros(position.shape[0], dtype=np.bool_)
    for i in range(position.shape[0]):
        out[i] = sdf_sample(sdf, position[i, 0], position[i, 1], 0.0)[0] < 0.0
    return out


def floe_census(model: RigidFloeModel, state: RigidFloeState) -> dict[str, NDArray[np.bool_]]:
    """Per-floe flags [bool (n,)]: ``under_hull`` (the waterline point above the centre is inside
    the hull), ``submerged`` (the top face's centre below the calm waterline), ``rafted``
    (lifted more than half a thickness above its floating height)."""
    z = state.position_m[:, 2]
    h = model.thickness_m
    floating = 0.5 * h - model.floating_draft_m()
    top = z + 0.5 * h * state.axis()[:, 2]
    under = (
        np.zeros(state.n_floes, dtype=bool)
        if model.hull is None
        else _under_hull(model.hull, state.position_m)
    )
    return {"under_hull": under, "submerged": top < 0.0, "rafted": z - floating > 0.5 * h}


class RigidSimulation:
    """6-DOF floes (and a hull) under contacts and a sampled flow.

    Parameters
    ----------
    model, state : RigidFloeModel, RigidFloeState
        The start.
    flow : FlowSampler or None
        The flow at the floes, sampled once per interval; default `StillWater`.
    window : RigidIceWindow or None
        Inflow/outflow of floes; None keeps the floe set fixed.
    forcing_interval_s : float
        Interval at which the flow is sampled and held [s], default 0.01.
    time_step_s : float or None
        DEM step [s]; default 1/50 of the shortest contact (the two lightest floes, or the
        lightest floe against the hull), shortened so a whole number of steps fills an interval.
    skin_m : float or None
        Verlet skin [m], default 0.1 of the mean floe diameter.
    hydrostatics_interval_s : float
        Interval at which the hydrostatics are evaluated (multiple time stepping, see
        `advance_rigid`'s ``fluid_every``) [s], default 0.001: a fifth of the contact period of a
        5 cm floe on the hull, where the held-under force is exact to 1e-6.
    """

    def __init__(
        self,
        model: RigidFloeModel,
        state: RigidFloeState,
        *,
        flow: FlowSampler | None = None,
        window: RigidIceWindow | None = None,
        forcing_interval_s: float = 0.01,
        time_step_s: float | None = None,
        skin_m: float | None = None,
        hydrostatics_interval_s: float = 0.001,
    ) -> None:
        if model.n_floes != state.n_floes or (model.n_floes == 0 and time_step_s is None):
            raise FloeflowError(
                f"the model ({model.n_floes}) and state ({state.n_floes}) need the same number "
                "of floes, at least one unless time_step_s is given."
            )
        self.model = model
        self.state = state
        self.flow: FlowSampler = flow if flow is not None else StillWater()
        self.window = window
        self.interval_s = require_positive("forcing_interval_s", forcing_interval_s)
        base = self.stable_time_step() if time_step_s is None else float(time_step_s)
        require_positive("time_step_s", base)
        self.substeps, self.dt_s = split_interval(self.interval_s, base)
        self.skin_m = skin_m
        every = require_positive("hydrostatics_interval_s", hydrostatics_interval_s) / self.dt_s
        self.fluid_every = max(1, math.floor(every + 1e-9))
        n = model.n_floes
        self.met_hull = np.zeros(n, dtype=bool)
        self.went_under = np.zeros(n, dtype=bool)
        self.hull_contact_steps = np.zeros(n, dtype=np.int64)
        self.was_rafted = np.zeros(n, dtype=bool)
        self._gone = [0, 0, 0, 0]  # floes that left: met the hull, went under, steps, rafted

    def _renumber(self, kept: NDArray[np.int64], n_new: int) -> None:
        """Per-floe tallies after a window update: the kept floes', zeros for the new ones."""
        left = np.ones(self.met_hull.shape[0], dtype=bool)
        left[kept] = False
        self._gone[0] += int(np.count_nonzero(self.met_hull[left]))
        self._gone[1] += int(np.count_nonzero(self.went_under[left]))
        self._gone[2] += int(self.hull_contact_steps[left & self.met_hull].sum())
        self._gone[3] += int(np.count_nonzero(self.was_rafted[left]))
        pad = np.zeros(n_new, dtype=bool)
        self.was_rafted = np.concatenate([self.was_rafted[kept], pad])
        self.met_hull = np.concatenate([self.met_hull[kept], pad])
        self.went_under = np.concatenate([self.went_under[kept], pad])
        self.hull_contact_steps = np.concatenate(
            [self.hull_contact_steps[kept], np.zeros(n_new, dtype=np.int64)]
        )

    def stable_time_step(self) -> float:
        """1/50 of the contact duration of the lightest pair [s] (`ContactLaw`)."""
        m = np.sort(self.model.mass_kg)
        m_eq = m[0] * m[1] / (m[0] + m[1]) if m.shape[0] > 1 else m[0]
        if self.model.hull is not None:
            m_eq = min(m_eq, m[0])
        return self.model.contact.contact_duration_s(float(m_eq)) / 50.0

    def run(self, duration_s: float) -> xr.Dataset:
        """Advance by ``duration_s`` [s] (whole intervals); per-interval outputs over ``time``.

        Variables: hull_force_x_n, hull_force_y_n, hull_force_z_n (mean contact force on the
        hull; R_ice = -mean(hull_force_x_n)), hull_impulse_x_n_s, hull_impulse_y_n_s,
        hull_impulse_z_n_s, floe_contacts, hull_contacts (mean per step), n_floes_under_hull,
        n_floes_submerged, n_floes_rafted (`floe_census` at the end of the interval, before the
        window's update), n_floes, floes_entered, floes_left, floes_dropped (the window's
        update); hull_region_impulse_x_n_s over (time, hull_region), the x-impulse on each hull
        region (the model's ``hull_regions``). Attributes (totals since the start): the time
        step, the floes that met the hull, ``share_under_hull`` of them that went under it,
        ``mean_hull_contact_time_s`` of those floes and ``n_floes_rafted_total``, the floes that
        were rafted at the end of some interval.
        """
        n_int = max(1, round(require_positive("duration_s", duration_s) / self.interval_s))
        rec: dict[str, list[float]] = {k: [] for k in _VARIABLES}
        regions: list[FloatArray] = []
        for _ in range(n_int):
            sample = self.flow(self.model, self.state)
            self.state, out = advance_rigid(
                self.model,
                self.state,
                self.substeps,
                self.dt_s,
                flow=sample,
                skin_m=self.skin_m,
                fluid_every=self.fluid_every,
            )
            touched = out.hull_contact_steps > 0
            self.met_hull |= touched
            self.hull_contact_steps += out.hull_contact_steps
            census = floe_census(self.model, self.state)
            self.went_under |= census["under_hull"] & self.met_hull
            self.was_rafted |= census["rafted"]
            n_in = n_out = n_drop = 0
            if self.window is not None:
                before = self.window.dropped
                self.model, self.state, n_in, n_out = self.window.update(self.model, self.state)
                n_drop = self.window.dropped - before
                kept = self.window.last_kept
                self._renumber(kept, self.state.n_floes - kept.shape[0])
            values = (
                self.state.time_s,
                *out.hull_force_n,
                out.hull_impulse_n_s[0],
                out.hull_impulse_n_s[1],
                out.hull_impulse_n_s[2],
                out.floe_contacts_mean,
                out.hull_contacts_mean,
                np.count_nonzero(census["under_hull"]),
                np.count_nonzero(census["submerged"]),
                np.count_nonzero(census["rafted"]),
                self.state.n_floes,
                n_in,
                n_out,
                n_drop,
            )
            for key, value in zip(_VARIABLES, values, strict=True):
                rec[key].append(float(value))
            regions.append(out.hull_region_impulse_n_s[:, 0].copy())
        time = np.array(rec.pop("time"))
        data: dict[str, Any] = {k: ("time", np.array(v)) for k, v in rec.items()}
        data["hull_region_impulse_x_n_s"] = (("time", "hull_region"), np.array(regions))
        coords = {"time": time, "hull_region": list(self.model.hull_region_names)}
        return xr.Dataset(data, coords=coords, attrs=self._summary())

    def _summary(self) -> dict[str, Any]:
        met = int(np.count_nonzero(self.met_hull)) + self._gone[0]
        under = int(np.count_nonzero(self.went_under)) + self._gone[1]
        steps = int(self.hull_contact_steps[self.met_hull].sum()) + self._gone[2]
        return {
            "dem_model": "6dof",
            "dem_time_step_s": self.dt_s,
            "hydrostatics_every_steps": self.fluid_every,
            "forcing_interval_s": self.interval_s,
            "n_floes_met_hull": met,
            "n_floes_under_hull": under,
            "share_under_hull": under / met if met else 0.0,
            "mean_hull_contact_time_s": steps * self.dt_s / met if met else 0.0,
            "n_floes_rafted_total": int(np.count_nonzero(self.was_rafted)) + self._gone[3],
        }


_VARIABLES = (
    "time",
    "hull_force_x_n",
    "hull_force_y_n",
    "hull_force_z_n",
    "hull_impulse_x_n_s",
    "hull_impulse_y_n_s",
    "hull_impulse_z_n_s",
    "floe_contacts",
    "hull_contacts",
    "n_floes_under_hull",
    "n_floes_submerged",
    "n_floes_rafted",
    "n_floes",
    "floes_entered",
    "floes_left",
    "floes_dropped",
)
