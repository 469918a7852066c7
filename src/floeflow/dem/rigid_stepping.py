"""Advance 6-DOF floes: `advance_rigid(model, state, n_steps, dt) -> (state, output)`.

The flow enters as `FlowAtFloes` arrays the caller samples at the floes (water velocity at
the centre, free-surface elevation and slope above it, the dynamic-pressure acceleration below
it), held over the call as the planar model holds its forcing over a forcing interval.
"""

from __future__ import annotations

import functools
import math
import threading
from dataclasses import dataclass, replace

import numba
import numpy as np
from numpy.typing import NDArray

from floeflow.constants import GRAVITY_M_S2
from floeflow.dem.hull_region_grid import single_region
from floeflow.dem.hull_sdf import HullSdf, make_hull_sdf
from floeflow.dem.kernels import rigid_step, rigid_threads
from floeflow.dem.kernels.hydrostatics import submerged_part
from floeflow.dem.kernels.polygon_geometry import polygon_lines
from floeflow.dem.kernels.prism_hydrostatics import prism_submerged_part
from floeflow.dem.kernels.rigid_types import (
    AdvanceInputs,
    ContactParams,
    FlowAtFloes,
    HydroParams,
    PairList,
    RigidArrays,
    RigidBodies,
    RigidTally,
    StepPlan,
)
from floeflow.dem.polygon_model import regular_polygon_m
from floeflow.dem.prism import polygon_quadrature
from floeflow.dem.rigid_model import DEGREES, RigidFloeModel
from floeflow.dem.rigid_state import RigidFloeState
from floeflow.dem.stepping import DemBlowUpError
from floeflow.errors import FloeflowError

FloatArray = NDArray[np.float64]

_NO_HULL = make_hull_sdf(
    origin_m=[1e9, 1e9, 1e9], spacing_m=[1, 1, 1], distance_m=np.ones((2, 2, 2)), far_m=1e9
)
THREADS_FROM_FLOES = 100
"""`advance_rigid` runs on numba's threads from this many floes on: a step costs some 0.3 us
per floe on one thread (docs/dem.md, "6-DOF floes"), its two barriers a few microseconds."""
_ERRORS = {
    rigid_step.ERR_NAN: "a NaN or infinite position or angular momentum",
    rigid_step.ERR_FLOE_OVERLAP: "a floe-floe overlap beyond half the thickness",
    rigid_step.ERR_HULL_OVERLAP: "a floe-hull overlap beyond half the thickness",
    rigid_step.ERR_TUNNEL: "a floe centre inside the hull (it tunnelled through the hull)",
}


def still_water(n_floes: int) -> FlowAtFloes:
    """`FlowAtFloes` of calm water at rest (zero velocity, eta = 0, no slope)."""
    return FlowAtFloes(np.zeros((n_floes, 3)), np.zeros(n_floes), np.zeros((n_floes, 2)),
                       np.zeros((n_floes, 3)))  # fmt: skip


def flow_at_floes(
    *,
    velocity_m_s: object,
    elevation_m: object,
    slope: object,
    acceleration_m_s2: object | None = None,
) -> FlowAtFloes:
    """Validated `FlowAtFloes` from arrays (n, 3), (n,), (n, 2), (n, 3) (the last default 0)."""
    vel = np.ascontiguousarray(np.asarray(velocity_m_s, dtype=np.float64))
    n = vel.shape[0]
    eta = np.ascontiguousarray(np.broadcast_to(np.asarray(elevation_m, dtype=np.float64), (n,)))
    s = np.ascontiguousarray(np.broadcast_to(np.asarray(slope, dtype=np.float64), (n, 2)))
    acc = np.zeros((n, 3)) if acceleration_m_s2 is None else acceleration_m_s2
    a = np.ascontiguousarray(np.broadcast_to(np.asarray(acc, dtype=np.float64), (n, 3)))
    if vel.shape != (n, 3):
        raise FloeflowError(f"flow velocity_m_s must have shape (n, 3), got {vel.shape}.")
    for name, arr in (("velocity", vel), ("elevation", eta), ("slope", s), ("acceleration", a)):
        if not np.all(np.isfinite(arr)):
            raise FloeflowError(f"the flow's {name} at the floes has NaN or infinite values.")
    return FlowAtFloes(vel, eta.copy(), s.copy(), a.copy())


@dataclass(frozen=True, kw_only=True, eq=False)
class RigidAdvanceOutput:
    """What `advance_rigid` accumulates (forces on the hull, positive along the world axes).

    duration_s : n_steps dt [s]. n_steps : steps taken.
    hull_impulse_n_s : (3,) contact impulse on the hull [N s]; R_ice = -J_x / duration_s.
    hull_force_n : (3,) its mean force [N] (x: -R_ice; z: the vertical force on the hull).
    floe_hull_impulse_n_s : (n, 3) each floe's share [N s].
    hull_contact_steps : (n,) steps each floe touched the hull.
    floe_contacts_mean, hull_contacts_mean : contacts per step.
    hull_region_impulse_n_s : (k, 3) the hull impulse per hull region (the model's
        ``hull_region_names``) [N s].
    """

    duration_s: float
    n_steps: int
    hull_impulse_n_s: FloatArray
    hull_force_n: FloatArray
    floe_hull_impulse_n_s: FloatArray
    hull_contact_steps: NDArray[np.int64]
    floe_contacts_mean: float
    hull_contacts_mean: float
    hull_region_impulse_n_s: FloatArray


def _bodies(model: RigidFloeModel) -> RigidBodies:
    m = model.mass_kg
    free = np.array([0.0 if d in model.held else 1.0 for d in DEGREES])
    trans = np.c_[m + model.surge_added_mass_kg, m + model.surge_added_mass_kg,
                  m + model.heave_added_mass_kg]  # fmt: skip
    return RigidBodies(
        model.radius_m,
        model.thickness_m,
        m,
        np.ascontiguousarray(trans),
        model.tilt_inertia_kg_m2 + model.tilt_added_inertia_kg_m2,
        model.axial_inertia_kg_m2,
        model.heave_damping_n_s_m,
        model.tilt_damping_n_m_s,
        model.surge_added_mass_kg,
        model.heave_added_mass_kg,
        model.bound_radius_m,
        free,
        *_prism_arrays(model),
    )


def _prism_arrays(
    model: RigidFloeModel,
) -> tuple[int, FloatArray, FloatArray, FloatArray, FloatArray]:
    """The prism fields of `RigidBodies`: sides, circumradii, outlines, half-planes, section."""
    n = model.n_floes
    sides = model.prism_sides
    outer = np.ascontiguousarray(model.outer_radius_m, dtype=np.float64)
    if sides == 0:
        return 0, outer, np.zeros((n, 0, 2)), np.zeros((n, 0, 3)), np.zeros(2)
    unit = regular_polygon_m(sides, 0.5 * sides * math.sin(2.0 * math.pi / sides))  # R = 1
    lines = np.zeros((sides, 3))
    polygon_lines(np.ascontiguousarray(unit.T), sides, lines)
    verts = np.ascontiguousarray(outer[:, None, None] * unit[None, :, :])
    body_lines = np.repeat(lines[None, :, :], n, axis=0)
    body_lines[:, :, 2] *= outer[:, None]
    turn = 2.0 * math.pi / sides
    section = np.array([0.5 * sides * math.sin(turn), (2.0 + math.cos(turn)) / 12.0])
    return sides, outer, verts, np.ascontiguousarray(body_lines), section


def _params(model: RigidFloeModel) -> tuple[ContactParams, HydroParams]:
    law = model.contact
    h = model.hydro
    cp = ContactParams(law.stiffness_n_m, law.kt_n_m, law.damping_ratio, law.friction_ice_ice,
                       law.friction_ship_ice, law.tangential_damping,
                       law.coulomb_normal == "total")  # fmt: skip
    nodes = h.nodes() if model.prism_sides == 0 else _prism_nodes(model.prism_sides)
    hp = HydroParams(model.water.density_kg_m3, GRAVITY_M_S2, h.horizontal.form_drag,
                     h.horizontal.skin_drag, h.vertical_drag, nodes)  # fmt: skip
    return cp, hp


@functools.lru_cache(maxsize=8)
def _prism_nodes(sides: int) -> FloatArray:
    """Section quadrature of the regular ``sides``-gon of circumradius 1 (`polygon_quadrature`)."""
    unit = regular_polygon_m(sides, 0.5 * sides * math.sin(2.0 * math.pi / sides))
    return polygon_quadrature(unit)


def body_momentum(model: RigidFloeModel, state: RigidFloeState) -> FloatArray:
    """(n, 3) body angular momentum (I1' w1, I1' w2, I3 w3), I1' with the added inertia."""
    i1 = model.tilt_inertia_kg_m2 + model.tilt_added_inertia_kg_m2
    w = state.angular_velocity_rad_s
    return np.c_[i1 * w[:, 0], i1 * w[:, 1], model.axial_inertia_kg_m2 * w[:, 2]]


def _pairs_of(model: RigidFloeModel, state: RigidFloeState, skin: float) -> PairList:
    """The pair list of the state, its springs taken from ``state.contact_pairs``."""
    n = state.n_floes
    empty = PairList(np.zeros(n + 1, dtype=np.int64), np.zeros(0, dtype=np.int64),
                     np.zeros(0, dtype=np.int64), np.zeros((0, 3)), np.zeros(0, dtype=np.int8),
                     np.zeros((n, 2)), skin)  # fmt: skip
    bound = model.bound_radius_m
    pairs = rigid_step.build_list(state.position_m, bound, skin, empty)
    if state.contact_pairs.shape[0]:
        _carry_springs(pairs, np.ascontiguousarray(state.contact_pairs, dtype=np.int64),
                       np.ascontiguousarray(state.contact_spring_m, dtype=np.float64))  # fmt: skip
    return pairs


@numba.njit(cache=True)
def _carry_springs(pairs: PairList, touching: NDArray[np.int64], spring: FloatArray) -> None:
    """Spring and touching flag of each listed pair (i, j) that is a row of ``touching`` (k, 2),
    from the same row of ``spring`` (k, 3) [m]."""
    n = pairs.offsets.shape[0] - 1
    for k in range(touching.shape[0]):
        a = touching[k, 0]
        if not 0 <= a < n:
            continue
        for p in range(pairs.offsets[a], pairs.offsets[a + 1]):
            if pairs.pair_j[p] == touching[k, 1]:
                for c in range(3):
                    pairs.spring[p, c] = spring[k, c]
                pairs.touch[p] = 1
                break


def advance_rigid(
    model: RigidFloeModel,
    state: RigidFloeState,
    n_steps: int,
    dt_s: float,
    *,
    flow: FlowAtFloes | None = None,
    external_force_n: FloatArray | None = None,
    external_torque_n_m: FloatArray | None = None,
    skin_m: float | None = None,
    fluid_every: int = 1,
    n_threads: int | None = None,
) -> tuple[RigidFloeState, RigidAdvanceOutput]:
    """Advance 6-DOF floes ``n_steps`` steps of ``dt_s`` [s] (`floeflow.dem.kernels.rigid_step`).

    Parameters
    ----------
    flow : FlowAtFloes, optional
        The flow at the floes, held over the call; default still water (`still_water`).
    external_force_n, external_torque_n_m : (n, 3), optional
        Extra load held over the call (world axes; torque about the centre) [N], [N m].
    skin_m : float, optional
        Verlet skin [m], default 0.1 of the mean floe diameter; the list is rebuilt when a floe
        has moved more than half of it horizontally.
    fluid_every : int
        Evaluate the fluid load (and gravity) every this many steps, as two half kicks around
        each block (r-RESPA multiple time stepping), default 1 (every step).
    n_threads : int, optional
        Threads (numba) of the loop (`floeflow.dem.kernels.rigid_threads`), default numba's
        current number from `THREADS_FROM_FLOES` floes on, else 1, and 1 in any thread but
        the main one (the loop holds its threads at spin barriers: never nest it inside a
        thread pool). The result is the same to the bit on any number of threads.

    Raises
    ------
    DemBlowUpError
        On a NaN, a floe-floe or floe-hull overlap beyond half the thickness, or a floe centre
        inside the hull; the message names the step and the floe.
    """
    n = state.n_floes
    if model.n_floes != n:
        raise FloeflowError(f"the model has {model.n_floes} floes, the state {n}.")
    if fluid_every < 1:
        raise FloeflowError(f"fluid_every must be >= 1, got {fluid_every!r}.")
    if n_threads is None:
        main = threading.current_thread() is threading.main_thread()
        nt = numba.get_num_threads() if n >= THREADS_FROM_FLOES and main else 1
    else:
        nt = int(n_threads)
    if not 1 <= nt <= numba.config.NUMBA_NUM_THREADS:  # type: ignore[attr-defined]
        raise FloeflowError(
            f"n_threads must be in 1..{numba.config.NUMBA_NUM_THREADS}, "  # type: ignore[attr-defined]
            f"got {n_threads!r}."
        )
    if n_steps < 0 or not (math.isfinite(dt_s) and dt_s > 0.0):
        raise FloeflowError(f"need n_steps >= 0 and dt_s > 0, got {n_steps} and {dt_s}.")
    fl = still_water(n) if flow is None else flow
    if fl.velocity.shape != (n, 3):
        raise FloeflowError(f"the flow is sampled at {fl.velocity.shape[0]} floes, not {n}.")
    ext_f = np.zeros((n, 3)) if external_force_n is None else external_force_n
    ext_t = np.zeros((n, 3)) if external_torque_n_m is None else external_torque_n_m
    ext_f = np.ascontiguousarray(np.broadcast_to(np.asarray(ext_f, dtype=np.float64), (n, 3)))
    ext_t = np.ascontiguousarray(np.broadcast_to(np.asarray(ext_t, dtype=np.float64), (n, 3)))
    skin = 0.2 * float(np.mean(model.radius_m)) if skin_m is None else float(skin_m)
    if not skin > 0.0:
        raise FloeflowError(f"skin_m must be > 0, got {skin_m!r}.")
    fresh = state.contact_force_n is None
    st = RigidArrays(
        state.position_m.copy(),
        state.orientation.copy(),
        state.velocity_m_s.copy(),
        body_momentum(model, state),
        np.zeros((n, 3)) if state.contact_force_n is None else state.contact_force_n.copy(),
        np.zeros((n, 3)) if state.contact_torque_n_m is None else state.contact_torque_n_m.copy(),
        state.hull_spring_m.copy(),
        (np.linalg.norm(state.hull_spring_m, axis=1) > 0).astype(np.int8),
    )
    pairs = _pairs_of(model, state, skin)
    regions = single_region() if model.hull_regions is None else model.hull_regions
    tally = RigidTally(np.zeros(3), np.zeros((n, 3)), np.zeros(n, dtype=np.int64),
                       np.zeros(2, dtype=np.int64),
                       np.zeros((len(model.hull_region_names), 3)))  # fmt: skip
    cp, hp = _params(model)
    hull: HullSdf = _NO_HULL if model.hull is None else model.hull
    inputs = AdvanceInputs(_bodies(model), cp, hp, fl, hull, model.hull is not None, regions,
                           ext_f, ext_t)  # fmt: skip
    plan = StepPlan(0, False, int(n_steps), float(dt_s), int(fluid_every), nt)
    threads = numba.get_num_threads()
    numba.set_num_threads(nt)
    try:
        pairs, err, at, floe = rigid_threads.advance_kernel(inputs, st, pairs, plan, fresh, tally)
    finally:
        numba.set_num_threads(threads)
    if err != rigid_step.ERR_NONE:
        t = state.time_s + at * dt_s
        raise DemBlowUpError(
            f"6-DOF DEM blow-up at step {at} (t = {t:.6g} s), floe {floe}: {_ERRORS[err]}. "
            "Reduce the time step (floeflow.dem.stable_time_step) or check the initial overlaps."
        )
    touching = pairs.touch != 0
    i1 = model.tilt_inertia_kg_m2 + model.tilt_added_inertia_kg_m2
    lb = st.momentum
    omega = np.c_[lb[:, 0] / i1, lb[:, 1] / i1, lb[:, 2] / model.axial_inertia_kg_m2]
    new = replace(
        state,
        position_m=st.position,
        orientation=st.orientation,
        velocity_m_s=st.velocity,
        angular_velocity_rad_s=omega,
        time_s=state.time_s + n_steps * dt_s,
        contact_pairs=np.c_[pairs.pair_i[touching], pairs.pair_j[touching]],
        contact_spring_m=pairs.spring[touching],
        hull_spring_m=st.hull_spring * st.hull_touch[:, None],
        contact_force_n=st.force,
        contact_torque_n_m=st.torque,
    )
    duration = n_steps * dt_s
    steps = max(n_steps, 1)
    out = RigidAdvanceOutput(
        duration_s=duration,
        n_steps=n_steps,
        hull_impulse_n_s=tally.hull_impulse,
        hull_force_n=tally.hull_impulse / duration if duration > 0 else np.zeros(3),
        floe_hull_impulse_n_s=tally.floe_hull_impulse,
        hull_contact_steps=tally.hull_contact_steps,
        floe_contacts_mean=float(tally.counts[0]) / steps,
        hull_contacts_mean=float(tally.counts[1]) / steps,
        hull_region_impulse_n_s=tally.region_impulse,
    )
    return new, out


def submerged_volume(
    model: RigidFloeModel, state: RigidFloeState, flow: FlowAtFloes | None = None
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per floe: volume below the local free-surface plane [m^3], its centroid relative to the
    centre (n, 3) [m] and the hydrostatic potential rho_w g integral of (eta - z) dV [J]."""
    fl = still_water(state.n_floes) if flow is None else flow
    sides, outer, _, _, section = _prism_arrays(model)
    nodes = model.hydro.nodes() if sides == 0 else _prism_nodes(sides)
    n = state.n_floes
    vol = np.zeros(n)
    cen = np.zeros((n, 3))
    pot = np.zeros(n)
    for i in range(n):
        c = state.position_m[i]
        o = state.orientation[i]
        q = (float(o[0]), float(o[1]), float(o[2]), float(o[3]))
        if sides:
            v, mx, my, mz, head = prism_submerged_part(
                c[0], c[1], c[2], q, outer[i], model.thickness_m[i], fl.elevation[i],
                fl.slope[i, 0], fl.slope[i, 1], nodes, section[0], section[1],
            )  # fmt: skip
        else:
            v, mx, my, mz, head = submerged_part(
                c[0], c[1], c[2], q, model.radius_m[i], model.thickness_m[i], fl.elevation[i],
                fl.slope[i, 0], fl.slope[i, 1], nodes,
            )  # fmt: skip
        vol[i] = v
        cen[i] = (mx / v, my / v, mz / v) if v > 0 else (0.0, 0.0, 0.0)
        pot[i] = model.water.density_kg_m3 * GRAVITY_M_S2 * head
    return vol, cen, pot


def mechanical_energy(
    model: RigidFloeModel, state: RigidFloeState, flow: FlowAtFloes | None = None
) -> float:
    """Kinetic (with added masses) + gravity + hydrostatic energy of still-water floes [J]
    (contact springs excluded: evaluate it away from contacts)."""
    v = state.velocity_m_s
    m = model.mass_kg
    trans = 0.5 * np.sum((m + model.surge_added_mass_kg) * (v[:, 0] ** 2 + v[:, 1] ** 2))
    trans += 0.5 * np.sum((m + model.heave_added_mass_kg) * v[:, 2] ** 2)
    w = state.angular_velocity_rad_s
    i1 = model.tilt_inertia_kg_m2 + model.tilt_added_inertia_kg_m2
    rot = 0.5 * np.sum(
        i1 * (w[:, 0] ** 2 + w[:, 1] ** 2) + model.axial_inertia_kg_m2 * w[:, 2] ** 2
    )
    _, _, pot = submerged_volume(model, state, flow)
    grav = np.sum(m * GRAVITY_M_S2 * state.position_m[:, 2])
    return float(trans + rot + grav + np.sum(pot))
