"""Sharp convex hull corners inside a 6-DOF square prism's face, between its probes.

The default run with 6-DOF squares stopped at t = 6.997 s (seed 1, floe 279): the hull passed
into a prism between its outline and face probes while its axis and mid-plane outline mapped
onto other parts of the hull, unseen until a probe read more than half the thickness
(docs/dem.md, "6-DOF prisms"). The face search over the prism's mid-plane polygon
(`prism_face_probe`) finds such a corner; the reconstruction is the cylinders' (a cone poking
into the bottom face under a flat ceiling, tests/test_rigid_face_spike.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from floeflow.dem.kernels.polygon_geometry import polygon_lines
from floeflow.dem.kernels.prism_contact import PrismShape, prism_hull_geometry
from floeflow.dem.kernels.quaternion import qexp
from floeflow.dem.polygon_model import regular_polygon_m
from test_rigid_face_spike import GAP, SPACING, H, _cone_and_ceiling, _stem_sdf

SIDE = math.sqrt(math.pi) * 0.05
"""Side of the square [m]: the area of the cylinders' floe of radius 5 cm (8.9 cm)."""


def _square() -> PrismShape:
    v = np.ascontiguousarray(regular_polygon_m(4, SIDE * SIDE), dtype=np.float64)
    lines = np.zeros((4, 3))
    polygon_lines(np.ascontiguousarray(v.T), 4, lines)
    return PrismShape(v, lines, 4, H)


@pytest.mark.parametrize("depth", [0.001, 0.003, 0.006])
@pytest.mark.parametrize("bearing_deg", [10.0, 30.0, 60.0])
def test_a_spike_in_the_face_between_the_probes_has_its_exact_depth(
    depth: float, bearing_deg: float
) -> None:
    # level square at the origin (its sides along x and y, face probes on the diagonals at
    # a quarter of the side); the apex 3 cm from the axis lies `depth` above the bottom face,
    # between every probe: the exact penetration is `depth` (axial), the normal -z into the
    # hull (before the face search: no contact at all)
    b = math.radians(bearing_deg)
    apex = (0.03 * math.cos(b), 0.03 * math.sin(b), -0.5 * H + depth)
    sdf = _cone_and_ceiling(apex, 0.5 * H + GAP)
    found, normal, point = prism_hull_geometry((0.0, 0.0, 0.0), qexp(0.0, 0.0, 0.0), _square(), sdf)
    assert abs(found - depth) < SPACING, found
    assert normal[2] < -math.cos(math.radians(5.0)), normal
    assert math.dist(point, apex) < 2.0 * SPACING


def test_a_square_clear_of_the_spike_has_no_contact() -> None:
    apex = (0.03, 0.0, -0.5 * H - 0.002)
    sdf = _cone_and_ceiling(apex, 0.5 * H + GAP)
    found, _, _ = prism_hull_geometry((0.0, 0.0, 0.0), qexp(0.0, 0.0, 0.0), _square(), sdf)
    assert found == 0.0


@pytest.mark.parametrize("depth", [0.004, 0.008])
@pytest.mark.parametrize("height", [-0.004, 0.0, 0.004])
def test_a_stem_deep_in_a_side_pushes_the_square_off_horizontally(
    depth: float, height: float
) -> None:
    # a square met flat on by the stem, the edge `depth` inside its side and off the probes:
    # the stem crosses the whole thickness, so the floe can only leave it sideways, whatever
    # the stem point's distance to a face (the cylinders' radial rule)
    sdf = _stem_sdf()
    c = (0.5 * SIDE - depth, 0.3 * SIDE / 4.0, height)
    found, normal, _ = prism_hull_geometry(c, qexp(0.0, 0.0, 0.0), _square(), sdf)
    assert abs(found - depth) < SPACING, found
    assert normal[0] < -math.cos(math.radians(10.0)), normal
