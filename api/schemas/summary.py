"""A case's summary as the API returns it: every number with its unit, so that ``/docs``
documents what a case answers (``CasePublic.summary``), and the study maths
(:mod:`api.studies`) reads named fields.

:func:`api.export.summary` writes the summary from the solver's SI result (and each
component's typed extras); the store keeps it as JSON. Each model here allows fields it does
not know, kept as stored (a later solver's, or one an earlier version had), and a
section or figure that a case does not have is absent, never null: an unsolved
component has no figures, a case without an oil no ``oil`` section. A summary stored by
an earlier version that does not fit at all is served as it was stored
(:func:`lenient_summary`), never refused.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from solver.params import Component

log = logging.getLogger("desaxe.api")


def _absent(value: object) -> bool:
    return value is None


def _opt(description: str) -> Any:
    """An optional figure: absent from the JSON when the summary does not have it."""
    return Field(None, exclude_if=_absent, description=description)


class _Section(BaseModel):
    """A part of a stored summary: what it does not name is kept as stored."""

    model_config = ConfigDict(extra="allow")


# ---------------------------------------------------------------------- crank train


class GeometrySummary(_Section):
    """The crank train as solved."""

    rod_length_mm: float = Field(description="Con-rod length, pin to crank pin [mm]")
    crank_radius_mm: float = Field(description="Crank radius [mm]")
    stroke_mm: float = Field(
        description="Piston travel from TDC to BDC; over twice the crank radius with an offset [mm]"
    )
    displacement_cc: float = Field(description="Swept volume of one cylinder [cm^3]")
    compression_ratio: float = Field(description="Compression ratio [-]")
    crank_offset_mm: float = Field(description="Crankshaft offset from the bore axis [mm]")
    pin_offset_mm: float = Field(description="Piston pin offset from the bore axis [mm]")
    tdc_deg: float = Field(description="Crank angle of top dead centre; 0 without offsets [deg]")
    bdc_deg: float = Field(
        description="Crank angle of bottom dead centre; 180 without offsets [deg]"
    )


class SideForceSummary(_Section):
    """The piston's side force on the liner over the cycle."""

    max_thrust_N: float = Field(description="Largest side force towards the thrust side [N]")
    max_antithrust_N: float = Field(
        description="Largest side force towards the anti-thrust side, as a magnitude [N]"
    )
    mean_abs_N: float = Field(description="Cycle mean of the side force's magnitude [N]")


class BearingSummary(_Section):
    """One journal bearing (``conrod``, ``main1``...): its load from the crank train, its
    film and friction when the bearings were solved."""

    max_load_kN: float = Field(description="Largest load on the bearing over the cycle [kN]")
    mean_load_kN: float = Field(description="Cycle mean of the load's magnitude [kN]")
    min_film_um: float | None = _opt("Least film thickness over the cycle [um]")
    mean_friction_torque_Nm: float | None = _opt("Cycle-mean friction torque [N m]")
    mean_power_W: float | None = _opt(
        "Cycle-mean friction power of this bearing, a main's whole (not a cylinder's share) [W]"
    )


class PressureSummary(_Section):
    """The cylinder pressure the case was solved on."""

    peak_pressure_bar: float = Field(description="Peak cylinder pressure, absolute [bar]")
    peak_deg_atdc: float = Field(description="Crank angle of the peak after firing TDC [deg]")
    imep_bar: float = Field(description="Indicated mean effective pressure of the cycle [bar]")
    fuel_energy_J: float | None = _opt(
        "Heat released per cycle by the synthetic burn; absent for a measured trace [J]"
    )
    start_deg_atdc: float | None = _opt(
        "Start of combustion after firing TDC (synthetic loads) [deg]"
    )
    duration_deg: float | None = _opt("Burn duration of the Wiebe law (synthetic loads) [deg]")


# ---------------------------------------------------------------------- losses


class ComponentFigures(_Section):
    """One figure per lubricated component solved, and their sum; a component not
    solved is absent (never zero), and a crank train alone has none (``{}``)."""

    def get(self, name: str) -> float | None:
        """The figure of component ``name`` (or ``total``); ``None`` when absent."""
        value = getattr(self, name, None) if name in type(self).model_fields else None
        if value is None and self.model_extra:
            value = self.model_extra.get(name)
        return None if value is None else float(value)

    def figures(self) -> dict[str, float]:
        """The figures present, by name, as the summary stores them."""
        return self.model_dump()


class PowerLoss(ComponentFigures):
    """Cycle-mean friction power of one cylinder: its skirt, its ring pack, its con-rod
    bearing plus its share of the main bearings (their power over the cylinder count)."""

    skirt: float | None = _opt("Piston skirt [W]")
    rings: float | None = _opt("Ring pack [W]")
    bearings: float | None = _opt("Con-rod bearing plus 1/n of the main bearings [W]")
    total: float | None = _opt("Sum of the components solved [W]")


class Fmep(ComponentFigures):
    """Friction mean effective pressure: the friction work of one cylinder per cycle
    over its swept volume."""

    skirt: float | None = _opt("Piston skirt [kPa]")
    rings: float | None = _opt("Ring pack [kPa]")
    bearings: float | None = _opt("Con-rod bearing plus 1/n of the main bearings [kPa]")
    total: float | None = _opt("Sum of the components solved [kPa]")


# ---------------------------------------------------------------------- convergence


class SkirtConvergence(_Section):
    """The skirt's implicit march (counts are given as numbers)."""

    cycles: float | None = _opt("Cycles marched to periodicity [-]")
    residual: float | None = _opt("Periodicity residual of the last cycle [-]")
    power_change: float | None = _opt(
        "Relative change of the cycle's friction power from the cycle before, when two or "
        "more were compared [-]"
    )
    cycles_averaged: float | None = _opt(
        "Mass-conserving film whose motion varies from cycle to cycle: the last cycles "
        "averaged phase by phase into the result [-]"
    )
    power_spread: float | None = _opt(
        "Of those cycles: the range of their friction powers over their mean [-]"
    )
    power_std_error: float | None = _opt(
        "Of those cycles: the standard error of their mean friction power, relative [-]"
    )
    warmup_cycles: float | None = _opt("Cycles of the warm-up pass before them [-]")
    steps: float | None = _opt("Time steps of the last cycle [-]")
    newton_mean: float | None = _opt("Newton iterations per step, mean [-]")
    newton_max: float | None = _opt("Newton iterations of the worst step [-]")
    reynolds_solves: float | None = _opt("Film solves, both lands [-]")
    jacobians: float | None = _opt("Jacobians formed [-]")
    substep_retries: float | None = _opt("Steps retried on a halved step [-]")
    side_changes: float | None = _opt("Crossings of the bore axis (slaps) per cycle [-]")
    wall_s: float | None = _opt("Wall time of the skirt [s]")
    psor_s: float | None = _opt("Of which in the film's relaxation [s]")
    film_s: float | None = _opt("Of which in the film's other work [s]")
    jacobian_s: float | None = _opt("Of which forming Jacobians [s]")
    oil_balance_gap: float | None = _opt(
        "Mass-conserving film: the gap's oil books, |in - back - out - side - stored| "
        "over in, worst land [-]"
    )
    oil_balance_strip: float | None = _opt(
        "Mass-conserving film: the liner strip's books over the oil that came in, worst land [-]"
    )
    oil_throughput: float | None = _opt(
        "Mass-conserving film: the largest oil inflow of a land over the cycle [m^3]"
    )


class RingsConvergence(_Section):
    """The ring films and the blow-by labyrinth (counts are given as numbers)."""

    cycles: float | None = _opt("Cycles to periodicity, worst ring [-]")
    residual: float | None = _opt("Periodicity residual, worst ring [-]")
    balance_residual: float | None = _opt("Residual of a ring's force balance, worst [-]")
    balance_iterations: float | None = _opt("Iterations of a ring's force balance, most [-]")
    blowby_cycles: float | None = _opt("Cycles of the labyrinth to periodicity [-]")
    blowby_residual: float | None = _opt("Periodicity residual of the labyrinth [-]")
    liner_rounds: float | None = _opt(
        "Ring-pack solves on the mass-conserving skirt's liner oil, when the skirt is too [-]"
    )
    liner_residual: float | None = _opt(
        "Change of the ring pack's power in the last of those solves [-]"
    )


class BearingsConvergence(_Section):
    """The journal orbits."""

    cycles: int | None = _opt("Cycles to a periodic orbit, worst bearing [-]")
    residual: float | None = _opt("Periodicity residual, worst bearing [-]")
    wall_s: float | None = _opt("Wall time of the bearings [s]")


class ConvergenceSummary(_Section):
    """How the solve converged: the worst of the components, and each one's own."""

    wall_s: float = Field(description="Wall time of the whole solve [s]")
    cycles: int | None = _opt(
        "Cycles the slowest component needed; 1 for the crank train alone (one exact pass) [-]"
    )
    residual: float | None = _opt("Worst periodicity residual of the components [-]")
    skirt: SkirtConvergence | None = _opt("The skirt's own, when solved")
    rings: RingsConvergence | None = _opt("The ring pack's own, when solved")
    bearings: BearingsConvergence | None = _opt("The bearings' own, when solved")


# ---------------------------------------------------------------------- oil


class Span(_Section):
    """The least and the largest value over the cycle, in the unit its field names."""

    min: float = Field(description="Least [the field's unit]")
    max: float = Field(description="Largest [the field's unit]")


OilSource = Literal["fixed", "oil"]
"""``fixed``: the contact's own viscosity; ``oil``: the engine's oil at the operating
point's temperatures."""


class LandDeflectionSummary(_Section):
    """The largest give of each compliant skirt land's lower edge over the cycle [um]."""

    thrust: float = Field(description="Thrust land [um]")
    antithrust: float = Field(description="Anti-thrust land [um]")


class SkirtOil(_Section):
    """What the skirt's film was lubricated with."""

    source: OilSource = Field(
        description="fixed: the skirt's own viscosity; oil: the engine's along the stroke"
    )
    viscosity_mPa_s: float | None = _opt("The skirt's fixed viscosity [mPa s]")
    low_shear_viscosity_mPa_s: Span | None = _opt(
        "The oil's low-shear viscosity at the liner under the skirt over the cycle [mPa s]"
    )
    effective_viscosity_mPa_s: float = Field(
        description="Friction-power-weighted cycle mean of the oil's viscosity at the "
        "skirt's least film and Couette rate (the fixed one without an oil) [mPa s]"
    )
    shear_thinning: bool | None = _opt("The Cross law's shear thinning was applied")
    liner_temperature_C: Span | None = _opt(
        "Liner temperature under the skirt's middle over the cycle [C]"
    )


class RingsOil(_Section):
    """What the ring films were lubricated with."""

    source: OilSource = Field(
        description="fixed: the pack's own viscosity; oil: the engine's along the stroke"
    )
    viscosity_mPa_s: float | None = _opt("The pack's fixed viscosity [mPa s]")
    low_shear_viscosity_mPa_s: Span | None = _opt(
        "The oil's low-shear viscosity under the rings over the cycle [mPa s]"
    )
    effective_viscosity_mPa_s: float = Field(
        description="Friction-power-weighted mean over the pack and the cycle of each "
        "ring's viscosity at its least film and Couette rate [mPa s]"
    )
    shear_thinning: bool | None = _opt("The Cross law's shear thinning was applied")
    liner_temperature_C: Span | None = _opt("Liner temperature under the rings over the cycle [C]")


class BearingOil(_Section):
    """What one bearing's film was lubricated with: its own viscosity, or the engine's
    oil at the temperature of the bearing's heat balance."""

    source: OilSource = Field(
        description="fixed: the bearing's own viscosity; oil: the engine's, heat-balanced"
    )
    viscosity_mPa_s: float | None = _opt("The bearing's fixed viscosity [mPa s]")
    feed_temperature_C: float | None = _opt("Oil feed (gallery) temperature [C]")
    effective_temperature_C: float | None = _opt(
        "Effective film temperature: feed plus the mixing coefficient times the rise [C]"
    )
    temperature_rise_K: float | None = _opt(
        "Rise of the oil from feed to outlet, all friction power into the oil [K]"
    )
    low_shear_viscosity_mPa_s: float | None = _opt(
        "The oil's low-shear viscosity at the effective temperature [mPa s]"
    )
    film_viscosity_mPa_s: float | None = _opt(
        "Cycle mean of the Cross law's viscosity at the least film [mPa s]"
    )
    effective_viscosity_mPa_s: float = Field(
        description="Cycle mean of the viscosity the Couette torque saw [mPa s]"
    )
    pressure_viscosity_1_GPa: float | None = _opt("Barus pressure-viscosity coefficient [1/GPa]")
    side_flow_l_min: float | None = _opt("Cycle-mean side leakage of the film [l/min]")
    feed_flow_l_min: float | None = _opt("Feed flow through the bearing [l/min]")
    mixing_coefficient: float | None = _opt("Share of the rise the effective temperature takes [-]")
    heat_balance_iterations: int | None = _opt(
        "Orbits solved for the heat balance's fixed point [-]"
    )
    heat_balance_residual_K: float | None = _opt(
        "Feed plus mixed rise minus the effective temperature, accepted orbit [K]"
    )


class OilSummary(_Section):
    """The engine's oil and what each contact's film took from it; the case's oil and
    temperatures only when the engine has an oil (``engine.oil``)."""

    name: str | None = _opt("The oil: its SAE grade or the user oil's name")
    law: str | None = _opt("Its viscosity-temperature law (walther: two points, vogel: three)")
    oil_temperature_C: float | None = _opt("Oil feed (gallery) and sump temperature [C]")
    liner_temperature_top_C: float | None = _opt("Liner at the top ring's TDC position [C]")
    liner_temperature_bottom_C: float | None = _opt("Liner at the top ring's BDC position [C]")
    skirt: SkirtOil | None = _opt("The skirt's film, when solved")
    rings: RingsOil | None = _opt("The ring films, when solved")
    bearings: dict[str, BearingOil] | None = _opt("Each bearing's film by name, when solved")


# ---------------------------------------------------------------------- the summary

EXAMPLE: dict[str, Any] = {
    "geometry": {
        "rod_length_mm": 131.61,
        "crank_radius_mm": 41.557,
        "stroke_mm": 83.5,
        "displacement_cc": 373.83,
        "compression_ratio": 10.0,
        "crank_offset_mm": 12.0,
        "pin_offset_mm": 0.0,
        "tdc_deg": 3.974,
        "bdc_deg": 187.658,
    },
    "side_force": {
        "max_thrust_N": 531.0,
        "max_antithrust_N": 453.7,
        "mean_abs_N": 147.1,
    },
    "bearings": {
        "conrod": {
            "max_load_kN": 9.167,
            "mean_load_kN": 1.472,
            "min_film_um": 2.77,
            "mean_friction_torque_Nm": 0.156,
            "mean_power_W": 36.3,
        },
        "main1": {
            "max_load_kN": 4.676,
            "mean_load_kN": 0.670,
            "min_film_um": 5.56,
            "mean_friction_torque_Nm": 0.192,
            "mean_power_W": 41.0,
        },
    },
    "power_loss_W": {
        "skirt": 24.05,
        "rings": 99.96,
        "bearings": 88.30,
        "total": 212.30,
    },
    "fmep_kPa": {"skirt": 3.86, "rings": 16.04, "bearings": 14.17, "total": 34.07},
    "pressure": {
        "fuel_energy_J": 324.4,
        "start_deg_atdc": -22.0,
        "duration_deg": 50.0,
        "peak_pressure_bar": 25.15,
        "peak_deg_atdc": 12.26,
        "imep_bar": 3.79,
    },
    "components": ["skirt", "rings", "bearings"],
    "components_unavailable": [],
    "convergence": {
        "wall_s": 10.9,
        "cycles": 3,
        "residual": 9.35e-05,
        "bearings": {"cycles": 2, "residual": 9.35e-05, "wall_s": 3.2},
    },
    "oil": {
        "skirt": {
            "source": "fixed",
            "viscosity_mPa_s": 6.8,
            "effective_viscosity_mPa_s": 6.8,
        },
        "rings": {
            "source": "fixed",
            "viscosity_mPa_s": 6.0,
            "effective_viscosity_mPa_s": 6.0,
        },
    },
    "slap_energy_J": 0.000425,
    "blowby_l_min": 0.788,
    "bearings_mean_friction_torque_Nm": 1.125,
}
"""A summary of the paper's engine at part load, 2000 rpm, 12 mm, every component
(figures rounded; two of the six bearings shown)."""


class CaseSummary(_Section):
    """What a solved case answers: the crank train's geometry, side force, bearing
    loads and pressure; per solved component its friction power and FMEP, and its own
    figures; the convergence; the oil each film used."""

    model_config = ConfigDict(json_schema_extra={"examples": [EXAMPLE]})

    geometry: GeometrySummary
    side_force: SideForceSummary
    bearings: dict[str, BearingSummary] = Field(
        description="Each journal bearing by name: conrod, main1 ... main<n+1>"
    )
    power_loss_W: PowerLoss
    fmep_kPa: Fmep
    pressure: PressureSummary
    components: list[Component] = Field(description="The lubricated components solved")
    components_unavailable: list[str] = Field(
        description="Components asked for that this solver does not have"
    )
    convergence: ConvergenceSummary
    oil: OilSummary | None = _opt(
        "The oil of each film; absent for the crank train alone without an engine oil"
    )
    slap_energy_J: float | None = _opt(
        "Energy of the skirt's lateral impacts per cycle (skirt solved) [J]"
    )
    skirt_land_deflection_um: LandDeflectionSummary | None = _opt(
        "Largest give of each skirt land's lower edge over the cycle (a compliant skirt, "
        "engine.skirt.land_stiffness_N_per_um) [um]"
    )
    blowby_l_min: float | None = _opt(
        "Cycle-mean blow-by of one cylinder at 1 bar and 20 C (rings solved) [l/min]"
    )
    bearings_mean_friction_torque_Nm: float | None = _opt(
        "Cycle-mean friction torque of the crankshaft's bearings: one con-rod bearing plus "
        "every main, the paper's Fig. 5 (bearings solved) [N m]"
    )


def mismatch(exc: ValidationError) -> str:
    """Where and why a stored summary does not fit, its first error, in a line."""
    first = exc.errors()[0]
    return f"{'.'.join(str(p) for p in first['loc'])}: {first['msg']}"


def typed_summary(value: Mapping[str, Any]) -> CaseSummary:
    """A stored summary as a :class:`CaseSummary` for the study maths; ``ValueError``
    (with the first mismatch) when it does not fit."""
    try:
        return CaseSummary.model_validate(value)
    except ValidationError as exc:
        raise ValueError(f"the case summary does not fit ({mismatch(exc)})") from None
