"""Rigid-lid double-body flow by Rankine source panels (Hess & Smith 1964; docs/design.md §5,
step 3).

The wetted hull below z = 0 is reflected in the calm waterline (the double body: a rigid lid at
z = 0) and, for a port-starboard symmetric hull, in the centreplane. Constant source density on
flat triangles, collocation at panel centroids, a dense direct solve. The solution is computed
once per hull for the stream (-1, 0, 0) and scaled by U: the flow is linear in U.

References: J. L. Hess, A. M. O. Smith, "Calculation of non-lifting potential flow about arbitrary
three-dimensional bodies", J. Ship Research 8 (1964) 22-44; J. N. Newman, Marine Hydrodynamics
(1977) §4.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from floeflow.errors import FloeflowError
from floeflow.flow import kernels
from floeflow.flow.base import FloatArray, HullLike
from floeflow.flow.blas import one_blas_thread

SUBDIVISION_RATIO = 2.0
"""Near panels are split until distance / longest edge exceeds this (centroid rule beyond)."""
MAX_DEPTH = 5
"""Deepest subdivision level (4^5 sub-triangles at most, only right at a panel)."""


@dataclass(frozen=True)
class DoubleBodySolution:
    """Source densities of the double body in the unit stream (-1, 0, 0).

    Attributes
    ----------
    triangles : (n, 3, 3) panel corners [m] (only the panels that are not images).
    sigma : (n,) source density for U = 1 m/s [m/s]; scale by U.
    mirror_y, mirror_z : whether images in y = 0 (centreplane) and z = 0 (lid) are included.
    """

    triangles: FloatArray
    sigma: FloatArray
    mirror_y: bool
    mirror_z: bool

    @classmethod
    @one_blas_thread
    def solve(
        cls, triangles: FloatArray, *, mirror_y: bool = False, mirror_z: bool = False
    ) -> DoubleBodySolution:
        """Solve the Neumann problem n . (V_stream + grad phi) = 0 on every panel.

        Parameters
        ----------
        triangles : (n, 3, 3) corners [m], ordered so that (b - a) x (c - a) points into the
            fluid. With mirrors, give only the panels on one side (z < 0, and y > 0 or y < 0).
        mirror_y, mirror_z : include images in the centreplane y = 0 and the lid z = 0.
        """
        tri = np.ascontiguousarray(triangles, dtype=np.float64)
        if tri.ndim != 3 or tri.shape[1:] != (3, 3) or tri.shape[0] < 4:
            raise FloeflowError(
                f"panel triangles must have shape (n >= 4, 3, 3), got {tri.shape}; "
                "pass the hull's underwater mesh."
            )
        cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        area2 = np.linalg.norm(cross, axis=1)
        keep = area2 > 1e-12 * float(np.max(area2))
        tri, cross, area2 = tri[keep], cross[keep], area2[keep]
        normals = cross / area2[:, None]
        centroids = tri.mean(axis=1)
        A = kernels.panel_influence_normal(
            tri, centroids, normals, mirror_y, mirror_z, SUBDIVISION_RATIO, MAX_DEPTH
        )
        rhs = normals[:, 0].copy()  # -n . (-1, 0, 0)
        sigma = np.linalg.solve(A, rhs)
        return cls(triangles=tri, sigma=sigma, mirror_y=mirror_y, mirror_z=mirror_z)

    @property
    def n_panels(self) -> int:
        """Number of solved panels (images not counted)."""
        return int(self.sigma.shape[0])

    def velocity(self, points: FloatArray, speed_m_s: float) -> FloatArray:
        """Total velocity (m, 3) [m/s] at points (m, 3) [m] for the stream (-U, 0, 0).

        Points must lie outside the body; inside, the result is meaningless.
        """
        pts = np.ascontiguousarray(np.atleast_2d(points), dtype=np.float64)
        v = kernels.panel_velocity(
            self.triangles,
            self.sigma,
            pts,
            self.mirror_y,
            self.mirror_z,
            SUBDIVISION_RATIO,
            MAX_DEPTH,
        )
        v[:, 0] -= 1.0
        return speed_m_s * v


def hull_panels(
    hull: HullLike, *, n_x: int = 64, n_z: int = 10, x_pad_fraction: float = 0.02
) -> FloatArray:
    """Port-side underwater panels of a hull from its half-breadth, for mirror_y and mirror_z.

    A structured (x, z) grid over the hull's extent with one extra closing row and column where
    Y = 0 (keel below, ends beyond bow and stern) is mapped to y = Y(x, z); each cell gives two
    triangles. Flat bottoms, bulbs and transoms become the panels joining Y > 0 to Y = 0.
    Points are clustered towards the ends and the waterline (cosine spacing).

    Parameters
    ----------
    hull : any object with lpp_m, draught_m and half_breadth(x_m, z_m) (ship frame).
    n_x, n_z : panels along the length and down the draught (default 64 x 10: 1,280 triangles).
    x_pad_fraction : the grid extends this fraction of Lpp beyond both perpendiculars so that
        overhangs (bulb, transom) are captured; rows with Y = 0 everywhere are dropped.
    """
    lpp = float(hull.lpp_m)
    t = float(hull.draught_m)
    half = 0.5 * lpp * (1.0 + 2.0 * x_pad_fraction)
    s = np.linspace(0.0, np.pi, n_x + 1)
    x = -half * np.cos(s)
    zs = np.linspace(0.0, 0.5 * np.pi, n_z + 1)
    z = -t * np.sin(zs) * (1.0 + 1e-9)
    X, Z = np.meshgrid(x, z, indexing="ij")
    Y = np.asarray(hull.half_breadth(X, Z), dtype=np.float64)
    Y = np.where(np.isfinite(Y), np.maximum(Y, 0.0), 0.0)
    Y[:, -1] = 0.0  # keel row closes the bottom
    Y[0, :] = 0.0
    Y[-1, :] = 0.0
    P = np.stack([X, Y, Z], axis=-1)
    tris = []
    for i in range(n_x):
        for k in range(n_z):
            p00, p10, p01, p11 = P[i, k], P[i + 1, k], P[i, k + 1], P[i + 1, k + 1]
            # outward (towards +y, port side) for x increasing, z decreasing with k
            tris.append((p00, p10, p01))
            tris.append((p10, p11, p01))
    arr = np.asarray(tris)
    cross = np.cross(arr[:, 1] - arr[:, 0], arr[:, 2] - arr[:, 0])
    area = 0.5 * np.linalg.norm(cross, axis=1)
    arr = arr[area > 1e-10 * lpp * lpp]
    if arr.shape[0] < 8:
        raise FloeflowError(
            "the hull's half_breadth is zero everywhere below the waterline; check its units and "
            "frame (docs/design.md §1: midship origin, z up from the calm waterline)."
        )
    return arr


def mesh_triangles(vertices: FloatArray, faces: np.ndarray) -> FloatArray:
    """Corner array (n, 3, 3) from a mesh's vertices (m, 3) and faces (n, 3)."""
    return np.asarray(vertices, dtype=np.float64)[np.asarray(faces)]
