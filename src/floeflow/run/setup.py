"""Resolve a Case into the pieces of one resistance run (hull, speed, ice, window, DEM step).

`resolve_case` is cheap and does every check that needs no flow solution, so a bad case fails
before anything is written. The flow field (seconds) and the ice route are built afterwards.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from floeflow.case import Case
from floeflow.constants import ICE_DENSITY_KG_M3, Water, froude_to_speed, speed_to_froude
from floeflow.errors import FloeflowError

if TYPE_CHECKING:
    from floeflow.dem import ContactLaw, FloeModel
    from floeflow.dem.hull_region_grid import HullRegionGrid
    from floeflow.dem.hull_sdf import HullSdf
    from floeflow.flow import FlowField
    from floeflow.hull import Hull
    from floeflow.hydro import FloeHydrodynamics
    from floeflow.ice import FloeSizeDistribution, IceRoute, ShapedIceRoute

FloeSource = tuple[np.ndarray, np.ndarray, np.ndarray]
"""Floes of a route between two distances: (x [m], y [m], radius [m]), each of shape (n,)."""
ShapedFloes = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]
"""Shaped floes of a route between two distances: (x [m], y [m], area-equal radius [m],
thickness [m], yaw [rad]), each of shape (n,)."""
ShapedSource = Callable[[float, float], ShapedFloes]

HULL_SECTION_LEVELS_M = np.linspace(-0.04, 0.04, 9)
"""Heights of the hull sections the floes meet [m]: a floe at height eta meets the hull
interpolated between the two sections that bracket it (`floeflow.dem.HullShape`)."""


@dataclass(frozen=True, kw_only=True, eq=False)
class RunSetup:
    """Everything derived from a case before the flow is solved.

    Attributes
    ----------
    case : the resolved case (Froude number, window, transient and DEM step filled in).
    hull : the ship's hull.
    froude, speed_m_s : Fr and U [m/s].
    fsd : the floe-size distribution, scaled by ``ice.diameter_scale``.
    contact : the DEM contact law of the case.
    window_x_min_m, window_x_max_m, half_width_m : the ship-frame window [m].
    dt_s : DEM step [s]; transient_s : time excluded from the R_ice average [s].
    """

    case: Case
    hull: Hull
    froude: float
    speed_m_s: float
    fsd: FloeSizeDistribution
    contact: ContactLaw
    window_x_min_m: float
    window_x_max_m: float
    half_width_m: float
    dt_s: float
    transient_s: float

    @property
    def bow_entry_s(self) -> float:
        """Time at which the ice front reaches the bow [s]."""
        return (self.window_x_max_m - 0.5 * self.hull.lpp_m) / self.speed_m_s


def load_hull(case: Case) -> Hull:
    """The case's hull (`floeflow.hull.Hull.load`): the KCS at ``ship.scale`` or a mesh file
    at ``ship.mesh_scale`` with its bow at ``ship.bow``."""
    from floeflow.hull import Hull

    ship = case.ship
    return Hull.load(ship.hull, kcs_scale=ship.scale, mesh_scale=ship.mesh_scale, bow=ship.bow)


def _speed(case: Case, lpp_m: float) -> tuple[float, float]:
    from floeflow.flow import check_froude

    if case.ship.speed is not None:
        fr = speed_to_froude(case.ship.speed, lpp_m)
    else:
        fr = float(case.ship.froude or 0.0)
    fr = check_froude(fr)
    return fr, froude_to_speed(fr, lpp_m)


def smallest_floe_model(
    fsd: FloeSizeDistribution, thickness_m: float, contact: ContactLaw
) -> FloeModel:
    """A one-floe DEM model of the lightest floe (it sets the stable DEM step)."""
    from floeflow.dem import FloeModel

    r = 0.5 * float(fsd.min_diameter_m)
    return FloeModel.from_disks(radius_m=np.array([r]), thickness_m=thickness_m, contact=contact)


def contact_law(case: Case) -> ContactLaw:
    """The DEM contact law of the case (docs/design.md §7)."""
    from floeflow.dem import ContactLaw

    c = case.contact
    return ContactLaw(
        stiffness_n_m=c.stiffness,
        damping_ratio=c.damping_ratio,
        friction_ice_ice=c.friction_ice_ice,
        friction_ship_ice=c.friction_ship_ice,
    )


def default_inlet_m(lpp_m: float, concentration: float) -> float:
    """Default inlet distance ahead of the bow [m]: max(2 m, Lpp (0.5 + 10 max(0, C - 0.6))),
    Lpp / 2 up to C = 0.6, Lpp at 0.65, 1.5 Lpp at 0.7 (extrapolated above).

    A short inlet lets the ice the bow compacts reach it; the inlet then drops route floes and
    R_ice comes out low. The rule is what validation/window.py measured at C 0.6 and 0.7
    (docs/validation/README.md, "Window size"; docs/design.md §8).
    """
    return max(2.0, lpp_m * (0.5 + 10.0 * max(0.0, concentration - 0.6)))


def resolve_case(case: Case) -> RunSetup:
    """Check the case and fill in everything automatic; no flow is solved here."""
    from floeflow.dem import check_time_step, stable_time_step
    from floeflow.dem.stability import split_interval
    from floeflow.ice import parse_fsd
    from floeflow.resistance.ittc import check_reynolds

    hull = load_hull(case)
    fr, speed = _speed(case, hull.lpp_m)
    check_reynolds(hull.lpp_m, speed, Water().kinematic_viscosity_m2_s)
    fsd = parse_fsd(case.ice.fsd).scaled(case.ice.diameter_scale)
    width = case.ice.field_width
    if width < 2.0 * hull.beam_m:
        raise FloeflowError(
            f"ice.field_width = {width:g} m is narrower than twice the beam "
            f"({2 * hull.beam_m:.3g} m); widen the route (default 7 m)."
        )
    if width < fsd.max_diameter_m:
        raise FloeflowError(
            f"ice.field_width = {width:g} m is smaller than the largest floe "
            f"({fsd.max_diameter_m:.3g} m); widen the route or scale the floes down."
        )
    if case.dem.model == "6dof" and case.window.side_walls:
        raise FloeflowError(
            'window.side_walls = true with dem.model = "6dof": the 6-DOF floes have no tank '
            'walls yet; set window.side_walls = false or use dem.model = "planar".'
        )
    lpp = float(hull.lpp_m)
    ahead = (
        case.window.ahead
        if case.window.ahead is not None
        else default_inlet_m(lpp, case.ice.concentration)
    )
    behind = case.window.behind if case.window.behind is not None else max(0.5, 0.125 * lpp)
    x_max = 0.5 * lpp + ahead
    x_min = -0.5 * lpp - behind
    contact = contact_law(case)
    lightest = smallest_floe_model(fsd, case.ice.thickness, contact)
    if case.run.dt is not None:
        dt = check_time_step(lightest, case.run.dt)
    else:
        dt = stable_time_step(lightest)
    _, dt = split_interval(case.hydro.forcing_interval, dt)
    bow_entry = ahead / speed
    transient = case.run.transient if case.run.transient is not None else bow_entry + lpp / speed
    if transient >= case.run.duration:
        raise FloeflowError(
            f"run.duration = {case.run.duration:g} s ends before the averaging starts "
            f"({transient:.3g} s: bow entry + one ship length); run longer or set run.transient."
        )
    resolved = case.model_copy(
        update={
            "ship": case.ship.model_copy(update={"froude": fr, "speed": None}),
            "window": case.window.model_copy(update={"ahead": ahead, "behind": behind}),
            "run": case.run.model_copy(update={"transient": transient, "dt": dt}),
        }
    )
    return RunSetup(
        case=resolved,
        hull=hull,
        froude=fr,
        speed_m_s=speed,
        fsd=fsd,
        contact=contact,
        window_x_min_m=x_min,
        window_x_max_m=x_max,
        half_width_m=0.5 * width,
        dt_s=dt,
        transient_s=transient,
    )


def build_route(setup: RunSetup, seed: int) -> IceRoute | Callable[[float, float], FloeSource]:
    """The ice route of the case for ``seed`` (an empty source for open water, C = 0)."""
    from floeflow.ice import IceRoute

    ice = setup.case.ice
    if ice.concentration == 0.0:
        return no_ice
    return IceRoute(
        width_m=ice.field_width,
        concentration=ice.concentration,
        fsd=setup.fsd,
        thickness_m=ice.thickness,
        seed=seed,
    )


def build_shaped_route(setup: RunSetup, seed: int) -> ShapedIceRoute | ShapedSource:
    """The ice route of the case for ``seed`` with its floes as ``ice.shape`` polygons of the
    FSD's areas at random orientations: a `floeflow.ice.ShapedIceRoute` whose `IceRoute` packs
    inflated disks (`floeflow.ice.shaped_route.inflated_route`), so the polygons fit; the source
    of a `floeflow.dem.polygon_window.PolygonIceWindow`. An empty source for open water."""
    from floeflow.ice import parse_shape
    from floeflow.ice.shaped_route import inflated_route

    ice = setup.case.ice
    if ice.concentration == 0.0:
        return no_shaped_ice
    return inflated_route(
        parse_shape(ice.shape),
        width_m=ice.field_width,
        concentration=ice.concentration,
        fsd=setup.fsd,
        thickness_m=ice.thickness,
        seed=seed,
    )


def build_flow_field(setup: RunSetup, progress: Callable[[str], None] | None = None) -> FlowField:
    """The steady flow of the case's model at its speed (seconds for `waves`); for 6-DOF floes
    with the flow below the surface (`floeflow.flow.subsurface`)."""
    from floeflow.flow import build_flow

    model = setup.case.flow.model
    if model == "openfoam":
        from floeflow.cfd import openfoam_flow

        return openfoam_flow(str(setup.case.flow.openfoam_case), speed_m_s=setup.speed_m_s)

    return build_flow(
        setup.hull,
        froude=setup.froude,
        mode=model,
        smallest_floe_m=float(setup.fsd.min_diameter_m),
        progress=progress,
        below_surface=setup.case.dem.model == "6dof",
        near_field=setup.case.flow.near_field,
    )


def build_hull_contact(setup: RunSetup) -> tuple[HullSdf, HullRegionGrid]:
    """The 6-DOF floes' hull: its signed-distance grid
    (`floeflow.dem.hull_sdf.hull_sdf_from_hull`, kept for the process) and the bow / sides /
    bottom labels on its nodes (`floeflow.dem.hull_region_grid.bow_sides_bottom_grid`)."""
    from floeflow.dem.hull_region_grid import bow_sides_bottom_grid
    from floeflow.dem.hull_regions import hull_regions
    from floeflow.dem.hull_sdf import hull_sdf_from_hull

    sdf = hull_sdf_from_hull(setup.hull)  # type: ignore[arg-type]  # Hull.mesh is read-only
    return sdf, bow_sides_bottom_grid(sdf, hull_regions(setup.hull))


def build_hydrodynamics(setup: RunSetup, flow: FlowField) -> FloeHydrodynamics:
    """The floes' hydrodynamic forcing from ``flow`` with the case's coefficients."""
    from floeflow.hydro import FloeHydrodynamics, HydroCoefficients

    h = setup.case.hydro
    return FloeHydrodynamics(
        flow,
        coefficients=HydroCoefficients(
            form_drag=h.form_drag, skin_drag=h.skin_drag, added_mass=h.added_mass
        ),
        water=Water(),
        ice_density_kg_m3=ICE_DENSITY_KG_M3,
    )


def no_ice(x_from: float, x_to: float) -> FloeSource:
    """The floe source of open water: no floes anywhere."""
    empty = np.zeros(0)
    return empty, empty, empty


def no_shaped_ice(x_from: float, x_to: float) -> ShapedFloes:
    """The shaped floe source of open water: no floes anywhere."""
    empty = np.zeros(0)
    return empty, empty, empty, empty, empty
