"""The plan view of 6-DOF prism floes: heading, level orientation and outlines at the waterline.

A prism's outline in its body frame is the regular N-gon of `floeflow.dem.regular_polygon_m` at
the floe's area (first edge's outward normal along body +x, as `RigidFloeModel.prism_sides`
states); seen from above, a prism tilted by a small angle covers that outline turned by its
heading, the angle from world +x to its body x axis projected on the water plane. The ice
window checks entering floes against these outlines and the snapshot draws them; both ignore
the tilt (the floes near the inlet float level; a tilted floe's footprint is smaller than its
outline by the cosine of the tilt).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import NDArray

from floeflow.dem.arrays import unchecked_replace
from floeflow.dem.model import FloeModel
from floeflow.dem.polygon_model import PolygonFloeModel, regular_polygon_m

FloatArray = NDArray[np.float64]


def heading_rad(orientation: FloatArray) -> FloatArray:
    """(n,) heading [rad] of unit quaternions (n, 4) (w, x, y, z): atan2 of the world y and x
    components of the body x axis, 2 (x y + w z) and 1 - 2 (y^2 + z^2)."""
    q = np.asarray(orientation, dtype=np.float64).reshape(-1, 4)
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.arctan2(2.0 * (x * y + w * z), 1.0 - 2.0 * (y * y + z * z))


def level_orientation(heading: FloatArray) -> FloatArray:
    """(n, 4) unit quaternions (w, x, y, z) of level floes turned by ``heading`` (n,) [rad]
    about world z: (cos(a / 2), 0, 0, sin(a / 2))."""
    a = 0.5 * np.asarray(heading, dtype=np.float64).ravel()
    q = np.zeros((a.shape[0], 4))
    q[:, 0] = np.cos(a)
    q[:, 3] = np.sin(a)
    return q


def planar_prisms(floes: FloeModel, area_radius_m: FloatArray, n_sides: int) -> PolygonFloeModel:
    """The prisms as planar `PolygonFloeModel` floes: regular ``n_sides``-gons of area
    pi r^2 (``area_radius_m`` (n,) the area-equal radii r [m]) with ``floes`` as their disk view
    (its ``radius_m`` the circumradii). All outlines are one unit polygon scaled by r, so the
    model is built without the per-floe checks of the constructor (the unit polygon is checked
    once)."""
    r = np.asarray(area_radius_m, dtype=np.float64).ravel()
    unit = _unit_prism(int(n_sides))
    lines = np.repeat(unit.body_lines, r.shape[0], axis=0)
    lines[:, :, 2] *= r[:, None]
    return unchecked_replace(
        unit,
        floes=floes,
        vertices_m=np.ascontiguousarray(r[:, None, None] * unit.vertices_m),
        n_vertices=np.full(r.shape[0], n_sides, dtype=np.int64),
        body_lines=lines,
    )


@functools.cache
def _unit_prism(n_sides: int) -> PolygonFloeModel:
    """One checked regular ``n_sides``-gon of area pi (area-equal radius 1 m)."""
    return PolygonFloeModel(
        floes=FloeModel(radius_m=np.ones(1), thickness_m=np.ones(1), mass_kg=np.ones(1)),
        vertices_m=regular_polygon_m(n_sides, math.pi)[None],
        n_vertices=np.array([n_sides], dtype=np.int64),
    )


def prism_outlines_m(
    n_sides: int, area_radius_m: FloatArray, position_m: FloatArray, orientation: FloatArray
) -> FloatArray:
    """(n, n_sides, 2) outlines [m] in the ship frame of prisms of area-equal radii (n,) [m]
    at centres (n, 2 or 3) [m] with orientations (n, 4), turned by their heading."""
    r = np.asarray(area_radius_m, dtype=np.float64).ravel()
    body = r[:, None, None] * regular_polygon_m(n_sides, math.pi)[None]
    a = heading_rad(orientation)
    c, s = np.cos(a)[:, None], np.sin(a)[:, None]
    pos = np.asarray(position_m, dtype=np.float64)
    x = pos[:, :1] + c * body[:, :, 0] - s * body[:, :, 1]
    y = pos[:, 1:2] + s * body[:, :, 0] + c * body[:, :, 1]
    return np.stack([x, y], axis=2)
