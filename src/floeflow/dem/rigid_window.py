"""The ice window for 6-DOF floes: the planar `IceWindow`'s inflow and outflow, reused.

`RigidIceWindow` hands the planar window a planar view of the 6-DOF floes (their (x, y),
velocity and radii), lets it remove the floes that left and append the strip that entered, and
maps the result back: kept floes keep their 6-DOF state (height, tilt, springs), new floes enter
floating at their draft, level, moving with the water. Each floe's index travels through the
planar view in its contact torque (index + 1; entering floes have 0), which the planar windows
never read, so their own rules decide, unchanged. The window must be in open water (the 6-DOF
model has no side walls); at the first fill, floes whose centre lies within a circumradius of
the hull (its distance grid at the waterline) are left out.

Prisms (``RigidFloeModel.prism_sides`` N >= 3) stream through a
`floeflow.dem.polygon_window.PolygonIceWindow` of the same N-gon: the planar view holds their
outlines at their heading (`floeflow.dem.prism_plan`), so an entering floe is checked against
the floes in the window by the outlines themselves (shapely), as in the planar polygon run; the
route gives each entering prism its area-equal radius (the inflated route's disk radius divided
by the inflation, `floeflow.ice.ShapedIceRoute`) and its yaw, which becomes its orientation
about z. Leaving uses the circumradius, as for planar polygons.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from floeflow.dem.hull_sdf import HullSdf
from floeflow.dem.kernels.hull_sdf import sdf_sample
from floeflow.dem.model import FloeModel
from floeflow.dem.polygon_window import PolygonIceWindow
from floeflow.dem.prism_plan import heading_rad, level_orientation, planar_prisms
from floeflow.dem.rigid_model import RigidFloeModel
from floeflow.dem.rigid_state import RigidFloeState
from floeflow.dem.state import FloeState
from floeflow.dem.window import IceWindow
from floeflow.errors import FloeflowError

FloatArray = NDArray[np.float64]


@njit(cache=True)
def _waterline_distance(sdf: HullSdf, x: FloatArray, y: FloatArray) -> FloatArray:
    out = np.empty(x.shape[0])
    for i in range(x.shape[0]):
        out[i] = sdf_sample(sdf, x[i], y[i], 0.0)[0]
    return out


class RigidIceWindow:
    """Inflow and outflow of 6-DOF floes through a planar `IceWindow` (module docstring).

    Parameters
    ----------
    window : IceWindow
        The planar window (domain, floe source, thickness); its domain must have no side walls.
        A `PolygonIceWindow` streams prisms of its shape: the models given to `fill` and
        `update` must then have ``prism_sides`` equal to its number of sides.
    """

    def __init__(self, window: IceWindow) -> None:
        if window.domain.side_walls:
            raise FloeflowError(
                "the 6-DOF floes have no tank walls: use a window domain with side_walls=False."
            )
        self.window = window
        self.last_kept = np.zeros(0, dtype=np.int64)
        """Indices (before the last update) of the floes the last update kept, in order."""

    @property
    def prism_sides(self) -> int:
        """Sides of the floes streamed: 0 for cylinders (a disk window), N for N-gon prisms."""
        w = self.window
        return w.shape.sides if isinstance(w, PolygonIceWindow) else 0

    @property
    def dropped(self) -> int:
        """Floes that found no room at the inlet (the planar window's count)."""
        return self.window.dropped

    def fill(
        self, template: RigidFloeModel, time_s: float = 0.0
    ) -> tuple[RigidFloeModel, RigidFloeState]:
        """The floes of the window at ``time_s``, floating level and moving with the water;
        ``template`` gives the hydrodynamics, contact law and hull (its floes are ignored)."""
        empty = template.subset(np.zeros(0, dtype=np.int64))
        state = RigidFloeState(
            position_m=np.zeros((0, 3)),
            time_s=time_s,
            contact_force_n=np.zeros((0, 3)),
            contact_torque_n_m=np.zeros((0, 3)),
        )
        model, state, _, _ = self._update(empty, state, filling=True)
        if model.hull is not None and model.n_floes:
            d = _waterline_distance(model.hull, state.position_m[:, 0], state.position_m[:, 1])
            keep = np.flatnonzero(d > model.outer_radius_m)
            model, state = model.subset(keep), state.subset(keep)
        return model, state

    def update(
        self, model: RigidFloeModel, state: RigidFloeState
    ) -> tuple[RigidFloeModel, RigidFloeState, int, int]:
        """Remove the floes that left, add the strip that entered: (model, state, in, out)."""
        return self._update(model, state, filling=False)

    def _update(
        self, model: RigidFloeModel, state: RigidFloeState, *, filling: bool
    ) -> tuple[RigidFloeModel, RigidFloeState, int, int]:
        sides = self.prism_sides
        if model.prism_sides != sides:
            raise FloeflowError(
                f"the window streams floes of {sides} sides (0: cylinders) but the model's have "
                f"prism_sides = {model.prism_sides}; build the model with "
                "RigidFloeModel.from_prisms of the window's shape (or from_disks for disks)."
            )
        n = state.n_floes
        disks = FloeModel(
            radius_m=model.outer_radius_m,
            thickness_m=model.thickness_m,
            mass_kg=model.mass_kg,
            contact=model.contact,
        )
        flat_model: Any = disks if sides == 0 else planar_prisms(disks, model.radius_m, sides)
        flat = FloeState(
            position_m=state.position_m[:, :2],
            velocity_m_s=state.velocity_m_s[:, :2],
            yaw_rad=np.zeros(n) if sides == 0 else heading_rad(state.orientation),
            time_s=state.time_s,
            contact_force_n=np.zeros((n, 2)),
            contact_torque_n_m=np.arange(1.0, n + 1.0),
        )
        flat_model, flat, n_in, n_out = self.window.update(flat_model, flat, filling=filling)
        assert flat.contact_torque_n_m is not None
        tag = np.rint(flat.contact_torque_n_m).astype(np.int64)
        kept = tag[tag > 0] - 1
        new = np.flatnonzero(tag == 0)
        if np.any(np.diff(kept) <= 0) or (new.size and new[0] != kept.size):
            raise FloeflowError("the planar window reordered kept floes; cannot map it back.")
        self.last_kept = kept
        model, state = model.subset(kept), state.subset(kept)
        if new.size:
            common: dict[str, Any] = {
                "ice_density_kg_m3": self.window.ice_density_kg_m3,
                "hydro": model.hydro,
                "water": model.water,
                "contact": model.contact,
                "hull": model.hull,
                "held": model.held,
            }
            if sides == 0:
                add = RigidFloeModel.from_disks(
                    radius_m=flat_model.radius_m[new],
                    thickness_m=flat_model.thickness_m[new],
                    **common,
                )
                orientation = np.zeros((0, 4))  # level, unturned: the default
            else:
                entering = flat_model.subset(new)
                add = RigidFloeModel.from_prisms(
                    sides,
                    radius_m=np.sqrt(entering.area_m2 / math.pi),
                    thickness_m=entering.floes.thickness_m,
                    **common,
                )
                orientation = level_orientation(flat.yaw_rad[new])
            z = 0.5 * add.thickness_m - add.floating_draft_m()
            vel = np.zeros((new.size, 3))
            vel[:, :2] = flat.velocity_m_s[new]
            add_state = RigidFloeState(
                position_m=np.c_[flat.position_m[new], z],
                orientation=orientation,
                velocity_m_s=vel,
                time_s=state.time_s,
                contact_force_n=np.zeros((new.size, 3)),
                contact_torque_n_m=np.zeros((new.size, 3)),
            )
            model, state = model.append(add), state.append(add_state)
        return model, state, n_in, n_out
