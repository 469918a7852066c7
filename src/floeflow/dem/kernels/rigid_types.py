"""Named, typed structures that the 6-DOF kernels take (numba compiles each as one argument).

Built by `floeflow.dem.rigid_stepping` from a `floeflow.dem.rigid_model.RigidFloeModel` and a
`floeflow.dem.rigid_state.RigidFloeState`; every array is contiguous float64 (int64 / int8 where
said), n floes, m listed pairs.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from floeflow.dem.hull_region_grid import HullRegionGrid
from floeflow.dem.hull_sdf import HullSdf

F64 = NDArray[np.float64]
I64 = NDArray[np.int64]
I8 = NDArray[np.int8]


class RigidBodies(NamedTuple):
    """Floe properties.

    radius, thickness, mass : (n,) [m], [m], [kg] (mass is physical: it sets M_eq and gravity).
    translational_mass : (n, 3) mass plus added mass along world x, y, z [kg].
    tilt_inertia : (n,) I1 = I2 plus the roll/pitch added inertia [kg m^2].
    axial_inertia : (n,) I3 [kg m^2].
    heave_damping : (n,) linear heave (radiation) damping B33 [N s/m].
    tilt_damping : (n,) linear roll/pitch (radiation) damping B44 = B55 [N m s].
    surge_added_mass, heave_added_mass : (n,) [kg], for the flow's inertia forces.
    bound_radius : (n,) radius of the floe's bounding sphere sqrt(R^2 + h^2/4) [m].
    free : (6,) 1.0 where a degree of freedom moves under its forces, 0.0 where its velocity
        is held (world x, y, z; body roll, pitch, yaw).
    prism_sides : 0 for cylinders; N >= 3 for regular N-gon prisms of area pi r^2
        (`floeflow.dem.prism`), whose contacts and hydrostatics take the prism's shape.
    outer_radius : (n,) the cross-section's circumradius R [m] (r for cylinders).
    prism_vertices : (n, N, 2) body-frame vertices of each prism's outline [m] ((n, 0, 2) for
        cylinders); prism_lines : (n, N, 3) its edges' half-planes (unit normal, offset [m]).
    section : (2,) A / R^2 and S_xx / (A R^2) of the prism's section (the hydrostatics' fast
        path, `floeflow.dem.kernels.prism_hydrostatics`); unused for cylinders.
    """

    radius: F64
    thickness: F64
    mass: F64
    translational_mass: F64
    tilt_inertia: F64
    axial_inertia: F64
    heave_damping: F64
    tilt_damping: F64
    surge_added_mass: F64
    heave_added_mass: F64
    bound_radius: F64
    free: F64
    prism_sides: int
    outer_radius: F64
    prism_vertices: F64
    prism_lines: F64
    section: F64


class ContactParams(NamedTuple):
    """The contact law (paper Eq. 11-12; `floeflow.dem.contact_law.ContactLaw`).

    k_n, k_t : stiffnesses [N/m]; zeta : C_damp [-]; mu_ice, mu_hull : C_f ice-ice, ship-ice [-];
    tangential_damping : include eta v_t; total_normal_cap : cap friction by C_f |F_n| (LAMMPS)
    instead of C_f k d_n.
    """

    k_n: float
    k_t: float
    zeta: float
    mu_ice: float
    mu_hull: float
    tangential_damping: bool
    total_normal_cap: bool


class HydroParams(NamedTuple):
    """Water and drag coefficients (`floeflow.dem.rigid_hydro.RigidHydroCoefficients`).

    rho : water density [kg/m^3]; g : gravity [m/s^2]; c_form, c_skin : horizontal form and skin
    drag [-]; c_vertical : drag of a disk broadside [-]; nodes : (k, 3) cross-section quadrature.
    """

    rho: float
    g: float
    c_form: float
    c_skin: float
    c_vertical: float
    nodes: F64


class FlowAtFloes(NamedTuple):
    """The flow sampled by the caller at each floe, held over an `advance` call.

    velocity : (n, 3) water velocity at the floe centre [m/s].
    elevation : (n,) free-surface elevation eta above the floe centre [m].
    slope : (n, 2) free-surface slope (d eta/dx, d eta/dy) [-] (under a rigid lid, the surface
        pressure head's gradient, as in the planar model).
    acceleration : (n, 3) -grad(p_dyn) / rho of the flow's dynamic pressure below the surface
        [m/s^2] (zero where the flow gives none).
    """

    velocity: F64
    elevation: F64
    slope: F64
    acceleration: F64


class RigidArrays(NamedTuple):
    """The evolving state, changed in place by the kernel.

    position : (n, 3) [m]; orientation : (n, 4) unit quaternions (body to world, scalar first);
    velocity : (n, 3) [m/s]; momentum : (n, 3) body angular momentum [kg m^2/s];
    force, torque : (n, 3) contact force and torque (world, about the centre) of the last
    evaluation [N], [N m]; hull_spring : (n, 3) tangential spring of each floe's hull contact [m];
    hull_touch : (n,) int8, whether it touched the hull at the last evaluation.
    """

    position: F64
    orientation: F64
    velocity: F64
    momentum: F64
    force: F64
    torque: F64
    hull_spring: F64
    hull_touch: I8


class PairList(NamedTuple):
    """Half Verlet list (each pair once, i < j) with its tangential springs.

    offsets : (n + 1,) int64; pair_i, pair_j : (m,) int64; spring : (m, 3) [m]; touch : (m,)
    int8; reference : (n, 2) floe (x, y) at the build [m]; skin : list margin [m].
    """

    offsets: I64
    pair_i: I64
    pair_j: I64
    spring: F64
    touch: I8
    reference: F64
    skin: float


class RigidTally(NamedTuple):
    """What a call accumulates (forces on the hull, positive along the world axes).

    hull_impulse : (3,) sum over steps of the contact force on the hull times dt [N s].
    floe_hull_impulse : (n, 3) the same per floe [N s].
    hull_contact_steps : (n,) int64 steps each floe touched the hull.
    counts : (2,) int64 floe-floe and floe-hull contacts summed over the steps.
    region_impulse : (k, 3) the hull impulse per hull region [N s]
        (`floeflow.dem.hull_region_grid`).
    """

    hull_impulse: F64
    floe_hull_impulse: F64
    hull_contact_steps: I64
    counts: I64
    region_impulse: F64


class AdvanceInputs(NamedTuple):
    """What an `floeflow.dem.kernels.rigid_threads.advance_kernel` call holds fixed over its steps.

    bodies : the floes; law : the contact law; hydro : water and drag coefficients; flow : the
    flow at the floes; hull : the hull's signed distance (`floeflow.dem.hull_sdf.HullSdf`), read
    only when has_hull; has_hull : whether the floes meet a hull; regions : the hull regions of
    the contact points (`floeflow.dem.hull_region_grid.HullRegionGrid`); external_force,
    external_torque : (n, 3) extra load, world axes, torque about the centre [N], [N m].
    """

    bodies: RigidBodies
    law: ContactParams
    hydro: HydroParams
    flow: FlowAtFloes
    hull: HullSdf
    has_hull: bool
    regions: HullRegionGrid
    external_force: F64
    external_torque: F64


class StepPlan(NamedTuple):
    """The steps of an `floeflow.dem.kernels.rigid_threads.advance_kernel` call.

    first_step : the step the loop starts at (0 for a call; a thread region re-entered after a
    list rebuild starts at the step it left); at_contacts : that step's kick and drift are done
    (the re-entered region); n_steps : steps of the call; dt : step [s]; fluid_every : steps per
    evaluation of the static fluid load (1: every step); n_threads : threads of the loop.
    """

    first_step: int
    at_contacts: bool
    n_steps: int
    dt: float
    fluid_every: int
    n_threads: int
