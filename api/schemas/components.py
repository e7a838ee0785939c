"""The lubricated components' sections: the piston skirt, the ring pack (rings, their
lands and face profiles) and the journal bearings' films."""

from __future__ import annotations

import operator
from typing import Annotated, Any, ClassVar, Literal, Self

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    model_validator,
)

from api.export import section_error
from api.schemas.crank_train import MAX_CYLINDERS
from api.schemas.units import (
    _PRESET,
    SI,
    _clean,
    _example,
    _limit_error,
    _Section,
    _validation_error,
)
from solver.bearings import (
    CONROD_CLEARANCE,
    CONROD_JOURNAL_MASS,
    FEED_PRESSURE,
    MAIN_CLEARANCE,
    MAIN_JOURNAL_MASS,
    VISCOSITY,
    Bearing,
    EngineBearings,
    default_bearings,
)
from solver.params import InputError, JournalBearingGeometry
from solver.rings import PAPER_L4_RINGS, FaceProfile, Land, Ring, RingPack
from solver.skirt import (
    PAPER_L4_SKIRT,
    Lubricant,
    PistonInertia,
    SkirtGeometry,
    SkirtParams,
    SkirtSurfaces,
)


def _default_of(obj: Any, attr: str, scale: float = 1.0) -> Any:
    """A built-in component's value of ``attr`` (dotted), in API units."""
    return SI(attr, scale).from_si(operator.attrgetter(attr)(obj))


def _check_table(
    z_name: str, z: list[float], v_name: str, v: list[float], cover: tuple[float, float] | None
) -> None:
    """A profile table: as many values as positions, positions strictly increasing."""
    if len(z) != len(v):
        raise _limit_error((v_name,), len(v), f"{len(z)} values, one per {z_name}")
    for i in range(1, len(z)):
        if not z[i] > z[i - 1]:
            raise _limit_error((z_name, i), z[i], f"> {z[i - 1]}", "positions must increase")
    if cover is not None and not (z[0] <= cover[0] and z[-1] >= cover[1]):
        raise _limit_error(
            (z_name,), [z[0], z[-1]], f"from <= {cover[0]:g} to >= {cover[1]:g}", "cover the face"
        )


MAX_PROFILE_POINTS = 200
_SKIRT = PAPER_L4_SKIRT
_RINGS = PAPER_L4_RINGS
_UNIT_CONTEXT = {"geometry.radius": 1.0, "inertia.piston_mass": 1.0, "inertia.pin_mass": 1.0}


class SkirtSchema(_Section):
    """Piston skirt (docs/model.md §Piston skirt): geometry with the barrel profile,
    inertia, surfaces, oil.

    Unset fields keep the built-in skirt's (``GET /v1/presets/{name}`` lists them). The
    skirt radius is half of ``crank_train.bore_mm`` and the piston and pin masses are
    those of ``masses``: one value each for the whole engine.
    """

    solver_type = SkirtParams
    groups: ClassVar[dict[str, type]] = {
        "geometry": SkirtGeometry,
        "inertia": PistonInertia,
        "surfaces": SkirtSurfaces,
        "lubricant": Lubricant,
    }
    model_config = ConfigDict(
        json_schema_extra=lambda s, c: _example(
            s,
            lambda: SkirtSchema.from_solver(_PRESET.skirt or PAPER_L4_SKIRT).model_dump(
                mode="json"
            ),
        )
    )

    length_mm: Annotated[float, SI("geometry.length", 1e-3)] = Field(
        _default_of(_SKIRT, "geometry.length", 1e-3),
        gt=0,
        le=500,
        description="Skirt length L along the bore [mm]",
    )
    radial_clearance_um: Annotated[float, SI("geometry.clearance", 1e-6)] = Field(
        _default_of(_SKIRT, "geometry.clearance", 1e-6),
        gt=0,
        lt=1000,
        description="Radial clearance C at the barrel crown on the thrust axis [um]",
    )
    land_arc_deg: Annotated[float, SI("geometry.arc_deg")] = Field(
        _default_of(_SKIRT, "geometry.arc_deg"),
        gt=0,
        lt=180,
        description="Angular width of each land, thrust and anti-thrust [deg]",
    )
    profile_z_mm: Annotated[
        list[Annotated[float, Field(ge=-500, le=500)]], SI("geometry.profile_z", 1e-3)
    ] = Field(
        default_factory=lambda: _default_of(_SKIRT, "geometry.profile_z", 1e-3),
        min_length=2,
        max_length=MAX_PROFILE_POINTS,
        description="Barrel profile table: heights from the skirt top, strictly increasing "
        "[mm]; linear between points, held beyond. A list replaces the preset's whole",
    )
    profile_drop_um: Annotated[
        list[Annotated[float, Field(ge=0, le=1000)]], SI("geometry.profile_drop", 1e-6)
    ] = Field(
        default_factory=lambda: _default_of(_SKIRT, "geometry.profile_drop", 1e-6),
        min_length=2,
        max_length=MAX_PROFILE_POINTS,
        description="Barrel profile table: radial drop below the crown at those heights, "
        "one per height [um]",
    )
    ovality_um: Annotated[float, SI("geometry.ovality", 1e-6)] = Field(
        _default_of(_SKIRT, "geometry.ovality", 1e-6),
        ge=0,
        le=2000,
        description="Diametral ovality D_thrust - D_pin; radial drop (ovality/4)(1 - cos 2th) [um]",
    )
    pin_height_mm: Annotated[float, SI("geometry.pin_height", 1e-3)] = Field(
        _default_of(_SKIRT, "geometry.pin_height", 1e-3),
        ge=-100,
        le=500,
        description="Pin axis below the skirt top, a [mm]",
    )
    cg_height_mm: Annotated[float, SI("geometry.cg_height", 1e-3)] = Field(
        _default_of(_SKIRT, "geometry.cg_height", 1e-3),
        ge=-500,
        le=500,
        description="Piston centre of gravity below the skirt top, b (negative: above) [mm]",
    )
    cg_offset_mm: Annotated[float, SI("geometry.cg_offset", 1e-3)] = Field(
        _default_of(_SKIRT, "geometry.cg_offset", 1e-3),
        ge=-50,
        le=50,
        description="Centre of gravity beside the pin, C_g, positive towards thrust [mm]",
    )
    land_stiffness_N_per_um: Annotated[float | None, SI("geometry.land_stiffness", 1e6)] = Field(
        _default_of(_SKIRT, "geometry.land_stiffness", 1e6),
        gt=0,
        le=1e6,
        description="Generalised stiffness K of each land's first flexible mode, which moves "
        "the skirt's open lower edge by q and the land by q (z/L)^2: K q is the film's and "
        "the asperities' pressure weighted by (z/L)^2 [N/um]; null: a rigid skirt. A "
        "2.5 mm aluminium skirt wall's hoop stiffness gives about 27 N/um, an upper bound; "
        "a compliant skirt takes 3-5x the time of a rigid one",
    )
    piston_inertia_kg_m2: Annotated[float, SI("inertia.piston_inertia")] = Field(
        _default_of(_SKIRT, "inertia.piston_inertia"),
        gt=0,
        le=10,
        description="Piston moment of inertia about its centre of gravity and the pin "
        "direction [kg m^2]",
    )
    sigma_skirt_um: Annotated[float, SI("surfaces.sigma_skirt", 1e-6)] = Field(
        _default_of(_SKIRT, "surfaces.sigma_skirt", 1e-6),
        gt=0,
        lt=10,
        description="RMS roughness of the skirt [um]",
    )
    sigma_liner_um: Annotated[float, SI("surfaces.sigma_liner", 1e-6)] = Field(
        _default_of(_SKIRT, "surfaces.sigma_liner", 1e-6),
        gt=0,
        lt=10,
        description="RMS roughness of the liner [um]",
    )
    gamma: Annotated[float, SI("surfaces.gamma")] = Field(
        _default_of(_SKIRT, "surfaces.gamma"),
        ge=1 / 3,
        le=9,
        description="Peklenik surface-pattern parameter of both surfaces, 1/3 to 9 [-]",
    )
    n_beta_sigma: Annotated[float, SI("surfaces.n_beta_sigma")] = Field(
        _default_of(_SKIRT, "surfaces.n_beta_sigma"),
        gt=0,
        lt=1,
        description="Greenwood-Tripp asperity group n beta sigma [-]",
    )
    sigma_over_beta: Annotated[float, SI("surfaces.sigma_over_beta")] = Field(
        _default_of(_SKIRT, "surfaces.sigma_over_beta"),
        gt=0,
        lt=1,
        description="Greenwood-Tripp sigma / beta [-]",
    )
    composite_modulus_GPa: Annotated[float, SI("surfaces.composite_modulus", 1e9)] = Field(
        _default_of(_SKIRT, "surfaces.composite_modulus", 1e9),
        gt=0,
        le=1000,
        description="Composite elastic modulus E', 2/E' = sum (1 - nu^2)/E [GPa]",
    )
    boundary_friction: Annotated[float, SI("surfaces.boundary_friction")] = Field(
        _default_of(_SKIRT, "surfaces.boundary_friction"),
        ge=0,
        lt=1,
        description="Boundary friction coefficient on the asperity load [-]",
    )
    viscosity_mPa_s: Annotated[float | None, SI("lubricant.viscosity", 1e-3)] = Field(
        _default_of(_SKIRT, "lubricant.viscosity", 1e-3),
        gt=0,
        lt=10000,
        description="Oil viscosity at the liner temperature, fixed [mPa s]; null with "
        "engine.oil: the oil's at the operating point (a number keeps it fixed)",
    )
    oil_film_um: Annotated[float | None, SI("lubricant.oil_film", 1e-6)] = Field(
        _default_of(_SKIRT, "lubricant.oil_film", 1e-6),
        gt=0,
        lt=1000,
        description="Reynolds film only: oil film available on the liner, a static fill "
        "[um]; null: fully flooded",
    )
    film: Annotated[Literal["reynolds", "mass_conserving"], SI("lubricant.film")] = Field(
        _default_of(_SKIRT, "lubricant.film"),
        description="Skirt film model: 'reynolds' (ruptures at 0 gauge, flooded or a static "
        "fill) or 'mass_conserving' (Elrod-Adams film fraction carried from step to step, "
        "fed by the oil on the liner; 10-70x slower, the skirt alone 20-43 s at 1 deg and "
        "a case with the rings 1.6-2.4 times that (rings_read_liner), so a case finer "
        "than the solve timeout allows is refused (422 too-long); its path can "
        "alternate over part of the cycle, so its cycles end when the trace repeats, "
        "when the cycle's friction power has repeated to 1e-3 three times running, or "
        "else as the mean of the last 8 cycles once that mean is good to 0.5 % (the "
        "convergence section says so); its power moves by 0.1-1.7 % with each halving "
        "of the crank step from 2 deg, and on its default grid at 1 deg it is about 7 % "
        "low at full load and 8 % high at part load against finer numerics)",
    )
    lower_liner_film_um: Annotated[float, SI("lubricant.lower_liner_film", 1e-6)] = Field(
        _default_of(_SKIRT, "lubricant.lower_liner_film", 1e-6),
        gt=0,
        lt=1000,
        description="Mass-conserving film: oil film the crank's oil keeps on the liner below "
        "the skirt, each down-stroke's inlet [um]",
    )
    ring_film_um: Annotated[float, SI("lubricant.ring_film", 1e-6)] = Field(
        _default_of(_SKIRT, "lubricant.ring_film", 1e-6),
        gt=0,
        lt=1000,
        description="Mass-conserving film: film the oil-control ring leaves below it on its "
        "up-stroke when the case does not solve the rings [um]",
    )
    ring_distance_mm: Annotated[float, SI("lubricant.ring_distance", 1e-3)] = Field(
        _default_of(_SKIRT, "lubricant.ring_distance", 1e-3),
        ge=0,
        lt=100,
        description="Mass-conserving film: from the oil-control ring's lower edge to the skirt "
        "top [mm]",
    )
    rings_read_liner: Annotated[bool, SI("lubricant.rings_read_liner")] = Field(
        _default_of(_SKIRT, "lubricant.rings_read_liner"),
        description="Mass-conserving film, with the rings in the case: the oil-control ring "
        "reads the oil this film leaves on the liner below it on its down-stroke, the rings "
        "and the skirt solved in turn until the ring pack's power repeats to 0.5 % (two or "
        "three rounds, each a skirt solve going on from the last: a case takes 1.6-2.4 "
        "times as long); false: the ring "
        "pack's own oil_film_um there",
    )

    @model_validator(mode="after")
    def _profile(self) -> Self:
        _check_table(
            "profile_z_mm", self.profile_z_mm, "profile_drop_um", self.profile_drop_um, None
        )
        try:  # the solver's own checks; radius and masses come with the engine
            self.to_solver(**_UNIT_CONTEXT, **self.oil_context())
        except InputError as exc:
            raise section_error(type(self), exc) from None
        return self

    def oil_context(self) -> dict[str, float]:
        """The solver's placeholder for a viscosity the engine's oil sets (null)."""
        if self.viscosity_mPa_s is not None:
            return {}
        return {"lubricant.viscosity": _SKIRT.lubricant.viscosity}


class RingLandSchema(_Section):
    """One face of a ring on the liner: its width and its profile, a parabolic crown or a
    table (docs/model.md §Ring pack)."""

    solver_type = Land
    groups: ClassVar[dict[str, type]] = {"profile": FaceProfile}

    width_mm: Annotated[float, SI("width", 1e-3)] = Field(
        gt=0, le=20, description="Axial width of the face [mm]"
    )
    crown_height_um: Annotated[float, SI("profile.crown_height", 1e-6)] = Field(
        0.0,
        ge=0,
        le=500,
        description="Parabolic face: drop at half the width from the crown [um]",
    )
    crown_offset_mm: Annotated[float, SI("profile.crown_offset", 1e-3)] = Field(
        0.0,
        ge=-20,
        le=20,
        description="Parabolic face: crown from mid-width, positive towards the crank; past "
        "an edge the face is a taper [mm]",
    )
    table_z_over_width: list[Annotated[float, Field(ge=-1, le=2)]] | None = Field(
        None,
        min_length=2,
        max_length=MAX_PROFILE_POINTS,
        description="Tabulated face, replacing the crown: positions from the head-side "
        "edge over the width, strictly increasing and covering 0..1 [-]",
    )
    table_drop_um: list[Annotated[float, Field(ge=-1000, le=1000)]] | None = Field(
        None,
        min_length=2,
        max_length=MAX_PROFILE_POINTS,
        description="Tabulated face: radial drop at those positions, measured from its "
        "lowest value [um]",
    )

    @model_validator(mode="after")
    def _table(self) -> Self:
        z, drop = self.table_z_over_width, self.table_drop_um
        if (z is None) != (drop is None):
            missing = "table_drop_um" if drop is None else "table_z_over_width"
            raise _validation_error(
                (missing,), "profile_table", f"{missing} goes with the other table field", None
            )
        if z is not None and drop is not None:
            _check_table("table_z_over_width", z, "table_drop_um", drop, (0.0, 1.0))
        return self

    def to_solver(self, **context: Any) -> Any:
        table = None
        if self.table_z_over_width is not None and self.table_drop_um is not None:
            table = tuple(
                (z, d * 1e-6)
                for z, d in zip(self.table_z_over_width, self.table_drop_um, strict=True)
            )
        return super().to_solver(**{"profile.table": table, **context})

    @classmethod
    def from_solver(cls, obj: Any, **extra: Any) -> Self:
        table = obj.profile.table
        if table is not None:
            extra = {
                "table_z_over_width": [float(z) for z, _ in table],
                "table_drop_um": [_clean(d / 1e-6) for _, d in table],
                **extra,
            }
        return super().from_solver(obj, **extra)


class RingSchema(_Section):
    """One ring of the pack, head side first."""

    solver_type = Ring

    name: Annotated[str, SI("name")] = Field(min_length=1, max_length=40, description="A label")
    width_mm: Annotated[float, SI("width", 1e-3)] = Field(
        gt=0, le=20, description="Axial width of the ring [mm]"
    )
    tension_N: Annotated[float, SI("tension")] = Field(
        ge=0, le=2000, description="Tangential tension F_t that closes the end gap [N]"
    )
    end_gap_area_mm2: Annotated[float, SI("gap_area", 1e-6)] = Field(
        ge=0, le=100, description="Flow area of the end gap, the blow-by orifice [mm^2]"
    )
    lands: Annotated[list[RingLandSchema], SI("lands")] = Field(
        min_length=1,
        max_length=4,
        description="Faces on the liner, head side first, widths summing to at most the "
        "ring width. In a preset override a list as long as the preset's (or any list "
        "when the preset has one face) overrides face by face; another length replaces",
    )
    back_pressure: Annotated[Literal["max", "above", "below"], SI("back_pressure")] = Field(
        "max",
        description="Gas pressure behind the ring: the higher side (compression rings), "
        "or the side above or below (an oil ring draining to the crankcase)",
    )

    @model_validator(mode="after")
    def _lands_fit(self) -> Self:
        total = sum(land.width_mm for land in self.lands)
        if total > self.width_mm * (1 + 1e-9):
            raise _limit_error(
                ("lands",),
                total,
                f"<= ring width {self.width_mm} mm",
                "the faces' widths add up to more than the ring",
            )
        return self


class RingsSchema(_Section):
    """The ring pack (docs/model.md §Ring pack): rings, the gas volumes between them,
    oil, surfaces, gas.

    Unset fields keep the built-in pack's (``GET /v1/presets/{name}`` lists them).
    """

    solver_type = RingPack
    model_config = ConfigDict(
        json_schema_extra=lambda s, c: _example(
            s,
            lambda: RingsSchema.from_solver(_PRESET.rings or PAPER_L4_RINGS).model_dump(
                mode="json"
            ),
        )
    )

    rings: Annotated[list[RingSchema], SI("rings")] = Field(
        default_factory=lambda: [RingSchema.from_solver(r) for r in _RINGS.rings],
        min_length=1,
        max_length=3,
        description="Top compression ring first, 1 to 3 rings. In a preset override a list "
        "as long as the preset's overrides ring by ring (each item's given fields; {} keeps "
        "a ring); a list of another length replaces the pack, each ring complete",
    )
    land_volumes_cm3: Annotated[
        list[Annotated[float, Field(gt=0, le=100)]], SI("land_volumes", 1e-6)
    ] = Field(
        default_factory=lambda: _default_of(_RINGS, "land_volumes", 1e-6),
        max_length=2,
        description="Gas volume between ring k and k+1 (land annulus and the groove behind "
        "the lower ring), one fewer than rings [cm^3]",
    )
    viscosity_mPa_s: Annotated[float | None, SI("viscosity", 1e-3)] = Field(
        _default_of(_RINGS, "viscosity", 1e-3),
        gt=0,
        lt=10000,
        description="Oil viscosity on the liner, fixed [mPa s]; null with engine.oil: the "
        "oil's at the liner temperature under the rings and the film's shear rate",
    )
    liner_roughness_um: Annotated[float, SI("liner_roughness", 1e-6)] = Field(
        _default_of(_RINGS, "liner_roughness", 1e-6),
        ge=0,
        lt=10,
        description="RMS roughness of the liner [um]",
    )
    ring_roughness_um: Annotated[float, SI("ring_roughness", 1e-6)] = Field(
        _default_of(_RINGS, "ring_roughness", 1e-6),
        ge=0,
        lt=10,
        description="RMS roughness of the ring faces; not 0 with the liner's [um]",
    )
    gamma: Annotated[float, SI("gamma")] = Field(
        _default_of(_RINGS, "gamma"),
        ge=1 / 9,
        le=9,
        description="Peklenik surface-pattern parameter of both surfaces, 1/9 to 9 [-]",
    )
    n_beta_sigma: Annotated[float, SI("n_beta_sigma")] = Field(
        _default_of(_RINGS, "n_beta_sigma"),
        gt=0,
        lt=1,
        description="Greenwood-Tripp asperity group n beta sigma [-]",
    )
    sigma_over_beta: Annotated[float, SI("sigma_over_beta")] = Field(
        _default_of(_RINGS, "sigma_over_beta"),
        gt=0,
        lt=1,
        description="Greenwood-Tripp sigma / beta [-]",
    )
    composite_modulus_GPa: Annotated[float, SI("composite_modulus", 1e9)] = Field(
        _default_of(_RINGS, "composite_modulus", 1e9),
        gt=0,
        le=1000,
        description="Composite elastic modulus E', 2/E' = sum (1 - nu^2)/E [GPa]",
    )
    boundary_friction: Annotated[float, SI("boundary_friction")] = Field(
        _default_of(_RINGS, "boundary_friction"),
        ge=0,
        lt=1,
        description="Boundary friction coefficient of the asperity contact [-]",
    )
    oil_film_um: Annotated[float | None, SI("oil_film", 1e-6)] = Field(
        _default_of(_RINGS, "oil_film", 1e-6),
        gt=0,
        lt=1000,
        description="Oil film available on the liner [um]; null: every face flooded. "
        "With oil_transport only the oil-control ring's down-stroke meets it",
    )
    oil_transport: Annotated[bool, SI("oil_transport")] = Field(
        _default_of(_RINGS, "oil_transport"),
        description="The rings feed each other through the liner: each meets the film "
        "the last ring to pass that height left, and only the oil-control ring's "
        "down-stroke meets oil_film_um (or the mass-conserving skirt's liner oil); "
        "false: every ring meets oil_film_um",
    )
    land_heights_mm: Annotated[
        list[Annotated[float, Field(gt=0, le=50)]] | None, SI("land_heights", 1e-3)
    ] = Field(
        _default_of(_RINGS, "land_heights", 1e-3),
        max_length=2,
        description="Axial height of the piston land between ring k and k+1, one fewer "
        "than rings [mm]: how far apart the rings run on the liner (oil_transport); "
        "null: 3.5 mm each",
    )
    gas_temperature_K: Annotated[float, SI("gas_temperature")] = Field(
        _default_of(_RINGS, "gas_temperature"),
        ge=200,
        le=2000,
        description="Temperature of the gas in the lands and end gaps [K]",
    )
    gas_constant_J_kg_K: Annotated[float, SI("gas_constant")] = Field(
        _default_of(_RINGS, "gas_constant"),
        ge=100,
        le=5000,
        description="Specific gas constant of the blow-by gas [J/(kg K)]",
    )
    kappa: Annotated[float, SI("kappa")] = Field(
        _default_of(_RINGS, "kappa"),
        gt=1,
        lt=2,
        description="Ratio of specific heats of the blow-by gas [-]",
    )
    discharge_coefficient: Annotated[float, SI("discharge_coefficient")] = Field(
        _default_of(_RINGS, "discharge_coefficient"),
        gt=0,
        le=1,
        description="Discharge coefficient of the end gaps [-]",
    )

    @model_validator(mode="after")
    def _pack(self) -> Self:
        n = len(self.rings)
        if len(self.land_volumes_cm3) != n - 1:
            raise _limit_error(
                ("land_volumes_cm3",),
                self.land_volumes_cm3,
                f"{n - 1} volumes for {n} rings",
                "one volume between each pair of rings",
            )
        if self.land_heights_mm is not None and len(self.land_heights_mm) != n - 1:
            raise _limit_error(
                ("land_heights_mm",),
                self.land_heights_mm,
                f"{n - 1} heights for {n} rings",
                "one height between each pair of rings, or null for 3.5 mm each",
            )
        if self.liner_roughness_um == 0 and self.ring_roughness_um == 0:
            raise _limit_error(
                ("ring_roughness_um",), 0.0, "> 0 when liner_roughness_um is 0", "no roughness"
            )
        try:
            self.to_solver().validate()
        except InputError as exc:
            raise section_error(type(self), exc) from None
        return self


class _JournalFilmSchema(_Section):
    """The film of one journal bearing; its diameter and width are those of the engine's
    ``conrod_bearing`` or ``main_bearing``."""

    solver_type = Bearing

    radial_clearance_um: Annotated[float, SI("clearance", 1e-6)] = Field(
        _clean(CONROD_CLEARANCE * 1e6),
        gt=0,
        le=1000,
        description="Radial clearance C_R, less than 0.01 of the diameter [um]",
    )
    viscosity_mPa_s: Annotated[float | None, SI("viscosity", 1e-3)] = Field(
        _clean(VISCOSITY * 1e3),
        gt=0,
        lt=10000,
        description="Effective oil viscosity in the film, fixed [mPa s]; null with "
        "engine.oil: the oil's at the bearing's heat-balance temperature, shear-thinned "
        "and piezoviscous",
    )
    journal_mass_kg: Annotated[float, SI("journal_mass")] = Field(
        CONROD_JOURNAL_MASS, ge=0, le=10000, description="Journal mass m_j (paper Eqs. 5-6) [kg]"
    )
    feed_pressure_bar: Annotated[float, SI("feed_pressure", 1e5)] = Field(
        _clean(FEED_PRESSURE * 1e-5),
        ge=0,
        le=50,
        description="Oil supply pressure, gauge [bar]",
    )


class ConrodFilmSchema(_JournalFilmSchema):
    """The con-rod big-end bearing's film (one per cylinder, all alike)."""


class MainFilmSchema(_JournalFilmSchema):
    """A main bearing's film."""

    radial_clearance_um: Annotated[float, SI("clearance", 1e-6)] = Field(
        _clean(MAIN_CLEARANCE * 1e6),
        gt=0,
        le=1000,
        description="Radial clearance C_R, less than 0.01 of the diameter [um]",
    )
    journal_mass_kg: Annotated[float, SI("journal_mass")] = Field(
        MAIN_JOURNAL_MASS, ge=0, le=10000, description="Journal mass m_j (paper Eqs. 5-6) [kg]"
    )


class BearingsSchema(BaseModel):
    """Films of the journal bearings (docs/model.md §Journal bearings): clearance,
    viscosity, journal mass and feed pressure; sizes from ``conrod_bearing`` and
    ``main_bearing``."""

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra=lambda s, c: _example(
            s,
            lambda: BearingsSchema.from_solver(
                _PRESET.bearings or default_bearings(_PRESET)
            ).model_dump(mode="json"),
        ),
    )

    conrod: ConrodFilmSchema = Field(
        default_factory=lambda: ConrodFilmSchema.model_validate({}),
        description="The con-rod big ends",
    )
    mains: list[MainFilmSchema] = Field(
        default_factory=lambda: [MainFilmSchema.model_validate({})],
        min_length=1,
        max_length=MAX_CYLINDERS + 1,
        description="One item for every main alike, or one per main front to rear (one "
        "more than cylinders). In a preset override each item overrides the preset's item "
        "at its index, or its only item; a list of another length replaces",
    )

    @model_validator(mode="after")
    def _canonical(self) -> Self:
        if len(self.mains) > 1 and all(m == self.mains[0] for m in self.mains):
            self.mains = self.mains[:1]  # every main alike: one item, one cache key
        return self

    def to_solver(
        self, conrod: JournalBearingGeometry, main: JournalBearingGeometry, n_mains: int
    ) -> EngineBearings:
        def size(g: JournalBearingGeometry) -> dict[str, float]:
            return {"diameter": g.diameter, "width": g.width}

        mains = self.mains * n_mains if len(self.mains) == 1 else self.mains
        return EngineBearings(
            conrod=self.conrod.to_solver(**size(conrod)),
            mains=tuple(m.to_solver(**size(main)) for m in mains),
        )

    @classmethod
    def from_solver(cls, bearings: EngineBearings) -> BearingsSchema:
        return cls(
            conrod=ConrodFilmSchema.from_solver(bearings.conrod),
            mains=[MainFilmSchema.from_solver(b) for b in bearings.mains],
        )
