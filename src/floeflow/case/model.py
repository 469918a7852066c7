"""The Case: every input of one resistance simulation, with the paper's validation defaults.

Each section is a frozen pydantic model; unknown keys are refused (see `floeflow.case.toml_io`
for the error that names the closest valid key). Defaults follow the reference study's
validation set-up (docs/design.md §2, §3, §7, §11): KCS at 1:52.667, Fr 0.12, C 0.6, h 0.02 m, the
Guo et al. 2018 floe-size distribution, the paper's contact parameters, the `waves` flow model,
40 s of ship motion and seed 1.
"""

from __future__ import annotations

import re
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from floeflow.coefficients import (
    ADDED_MASS,
    DAMPING_RATIO,
    FORM_DRAG,
    FRICTION_ICE_ICE,
    FRICTION_SHIP_ICE,
    SKIN_DRAG,
    STIFFNESS_N_M,
    Coefficient,
)
from floeflow.constants import KCS_DEFAULT_SCALE

_POLYGON = re.compile(r"polygon:(\d+)")


def floe_shape_name(text: str) -> str:
    """The one spelling of a floe shape, ``disk``, ``square`` or ``polygon:N`` (N >= 3; a
    4-gon is ``square``), from any case and surrounding spaces; the grammar of
    `floeflow.ice.parse_shape`, kept here without importing the ice package.

    Raises
    ------
    ValueError
        Any other text (the message names it and the accepted spellings).
    """
    t = text.strip().lower()
    m = _POLYGON.fullmatch(t)
    if t in ("disk", "square"):
        return t
    if m is not None and int(m.group(1)) >= 3:
        n = int(m.group(1))
        return "square" if n == 4 else f"polygon:{n}"
    raise ValueError(
        f'floe shape {text!r} is not known; write "disk", "square" or "polygon:N" '
        'with N >= 3 sides, e.g. "polygon:6"'
    )


def _coefficient(c: Coefficient, description: str) -> Any:
    """A TOML field with the default and range of ``c`` (`floeflow.coefficients`)."""
    ge, gt, le, lt = c.bounds()
    return Field(c.default, ge=ge, gt=gt, le=le, lt=lt, description=description)


class _Section(BaseModel):
    # strict: a quoted "0.02" is not a number and "yes" not a boolean (TOML has both types);
    # NaN and infinity are refused as such before any range check.
    model_config = ConfigDict(
        extra="forbid", frozen=True, validate_default=True, strict=True, allow_inf_nan=False
    )


class ShipConfig(_Section):
    """The ship: hull, scale and speed (give either ``froude`` or ``speed``, not both)."""

    hull: str = Field("kcs", description='"kcs" (parametric KCS-like hull) or a path to STL/OBJ')
    scale: float = Field(KCS_DEFAULT_SCALE, gt=0, description="KCS model scale ratio 1:scale")
    mesh_scale: float = Field(
        1.0, gt=0, description="length factor turning a hull file's units into metres"
    )
    bow: Literal["+x", "-x"] = Field("+x", description="direction of the bow in a hull file")
    froude: float | None = Field(0.12, gt=0, le=0.45, description="Froude number U/sqrt(g Lpp)")
    speed: float | None = Field(None, gt=0, description="ship speed U [m/s]")
    form_factor: float | None = Field(
        None, ge=1.0, le=2.0, description="(1+k) of the friction line; None: the hull's default"
    )

    @model_validator(mode="before")
    @classmethod
    def _speed_replaces_the_default_froude(cls, data: Any) -> Any:
        if isinstance(data, dict) and data.get("speed") is not None and "froude" not in data:
            return {**data, "froude": None}
        return data

    @model_validator(mode="after")
    def _one_speed(self) -> ShipConfig:
        if self.froude is not None and self.speed is not None:
            raise ValueError("give either ship.froude or ship.speed, not both")
        if self.froude is None and self.speed is None:
            raise ValueError("give ship.froude or ship.speed")
        return self


class IceConfig(_Section):
    """The ice route: concentration, thickness and floe sizes."""

    concentration: float = Field(0.6, ge=0.0, lt=1.0, description="ice concentration C [-]")
    thickness: float = Field(0.02, gt=0, le=1.0, description="floe thickness h [m]")
    fsd: str = Field(
        "guo2018", description='"guo2018", "lognormal:MU,SIGMA" or a CSV path of floe sizes'
    )
    diameter_scale: float = Field(1.0, gt=0, le=20.0, description="factor on every diameter [-]")
    field_width: float = Field(7.0, gt=0, description="width of the ice route across it [m]")
    shape: str = Field(
        "disk",
        description='floe outline: "disk", "square" or "polygon:N" (N >= 3), of the area of the '
        'FSD\'s disk, at random orientations (planar DEM only; docs/dem.md, "Polygon floes")',
    )

    @field_validator("shape")
    @classmethod
    def _known_shape(cls, value: str) -> str:
        return floe_shape_name(value)


class FlowConfig(_Section):
    """The fluid model the floes sample (docs/design.md §5)."""

    model: Literal["waves", "rigid-lid", "uniform", "openfoam"] = "waves"
    openfoam_case: str | None = Field(
        None,
        description='model = "openfoam": an OpenFOAM case folder that has run (written by '
        "`floeflow cfd prepare`) or the flow.nc written by `floeflow cfd import`",
    )
    near_field: Literal["thin-ship", "panel"] = Field(
        "thin-ship",
        description='model = "waves": the field near the hull, "thin-ship" (the double body '
        'plus the thin ship\'s Kelvin waves) or "panel" (the Rankine-source panel solution '
        "with Dawson's free surface, `floeflow.flow.rankine`; docs/flow.md)",
    )

    @model_validator(mode="after")
    def _openfoam_needs_a_case(self) -> FlowConfig:
        if self.model == "openfoam" and not self.openfoam_case:
            raise ValueError('flow.model = "openfoam" needs flow.openfoam_case = DIR or flow.nc')
        if self.model != "openfoam" and self.openfoam_case:
            raise ValueError('flow.openfoam_case is used only with flow.model = "openfoam"')
        if self.near_field == "panel" and self.model != "waves":
            raise ValueError(
                f'flow.near_field = "panel" is the wave solution near the hull, for flow.model = '
                f'"waves"; flow.model = "{self.model}" takes no near field (drop the key or '
                'set it to "thin-ship")'
            )
        return self


class HydroConfig(_Section):
    """Floe hydrodynamic coefficients (docs/design.md §6; defaults, ranges and sources in
    `floeflow.coefficients`)."""

    form_drag: float = _coefficient(FORM_DRAG, "C_form on the submerged edge [-]")
    skin_drag: float = _coefficient(SKIN_DRAG, "C_skin on the bottom [-]")
    added_mass: float = _coefficient(ADDED_MASS, "C_a on the submerged volume [-]")
    forcing_interval: float = Field(
        0.01, gt=0, le=0.1, description="interval at which the flow forces are updated [s]"
    )


class ContactConfig(_Section):
    """Spring-dashpot contact law (paper Eq. 11-12, docs/design.md §7; defaults, ranges and
    sources in `floeflow.coefficients`)."""

    stiffness: float = _coefficient(STIFFNESS_N_M, "spring stiffness k [N/m]")
    damping_ratio: float = _coefficient(DAMPING_RATIO, "C_damp [-]")
    friction_ice_ice: float = _coefficient(FRICTION_ICE_ICE, "Coulomb C_f ice-ice [-]")
    friction_ship_ice: float = _coefficient(FRICTION_SHIP_ICE, "Coulomb C_f ship-ice [-]")


class DemConfig(_Section):
    """The floe model of the DEM (docs/dem.md): planar floes on the surface or 6-DOF floes."""

    model: Literal["planar", "6dof"] = Field(
        "planar",
        description='"planar" (floes ride the surface, 3 DOF) or "6dof" (rigid thin cylinders '
        'with buoyancy, the 3-D hull and rafting; docs/dem.md, "6-DOF floes")',
    )
    hydrostatics_interval: float = Field(
        0.001,
        gt=0,
        le=0.01,
        description="6-DOF only: interval at which the hydrostatic and fluid forces are "
        "re-evaluated inside the DEM steps [s] (multiple time stepping); 0.001 s is a fifth of "
        "the contact period of a 5 cm floe on the hull",
    )


class WindowConfig(_Section):
    """The window around the ship through which the ice route streams (docs/design.md §8)."""

    ahead: float | None = Field(
        None,
        gt=0,
        description="inlet distance ahead of the bow [m]; None: max(2 m, "
        "Lpp (0.5 + 10 max(0, C - 0.6))), Lpp / 2 up to C 0.6, 1.5 Lpp at C 0.7",
    )
    behind: float | None = Field(
        None, gt=0, description="outlet distance behind the stern [m]; None: max(0.5 m, Lpp / 8)"
    )
    side_walls: bool = Field(False, description="towing-tank walls at the route's edges")


class RunConfig(_Section):
    """Clock, seeds and stop rules."""

    name: str = Field("case", min_length=1, description="run name, used in the output folder")
    duration: float = Field(40.0, gt=0, le=3600, description="simulated time [s]")
    seed: int = Field(1, ge=0, description="random seed of the ice route")
    seeds: int = Field(1, ge=1, le=64, description="independent ice fields to run")
    dt: float | None = Field(None, gt=0, description="DEM step [s]; None: from stability")
    output_interval: float = Field(0.05, gt=0, description="time-series interval [s]")
    transient: float | None = Field(
        None, ge=0, description="time excluded before averaging [s]; None: bow entry + 1 Lpp"
    )
    until_converged: bool = False
    ci_target: float = Field(0.05, gt=0, lt=1, description="relative 95 % CI to stop at [-]")


class Case(_Section):
    """A complete simulation case; `Case()` is the paper's validation default."""

    ship: ShipConfig = ShipConfig()
    ice: IceConfig = IceConfig()
    flow: FlowConfig = FlowConfig()
    hydro: HydroConfig = HydroConfig()
    contact: ContactConfig = ContactConfig()
    dem: DemConfig = DemConfig()
    window: WindowConfig = WindowConfig()
    run: RunConfig = RunConfig()
