"""The HTTP API's names, units and paths of the solver's SI answers and errors: one table
each, looked up, never parsed.

The solver (:mod:`solver`) speaks SI with its own names; everything a client reads is
named and scaled here:

* :data:`SERIES`: each SI series of :data:`solver.result.SERIES` -> its exported name
  (unit in the name) and the factor from SI; :func:`series` applies it.
* :func:`summary`: a :class:`solver.result.Result` (its geometry, loads, pressure
  figures, oil) and each component's typed extras (:mod:`solver.extras`) -> the
  summary the API returns (:class:`api.schemas.summary.CaseSummary` documents it).
* :class:`ApiField` tables: a solver :class:`~solver.errors.InputError`'s path -> the
  request's field (its ``loc``), the factor and offset from SI and the API unit.
  :data:`CASE_FIELDS` holds the case's own paths (offset, speed, load, trace,
  temperatures, options, the oil); :func:`fields_of` reads a section's from its
  :class:`~api.schemas.units.SI` marks, so a new API field needs no entry here.
  :func:`api_error` looks the path up and gives ``(loc, msg, value)``: the value and
  the limit's bounds in the field's API unit. The path's list indices (``rings[1]``)
  are the only thing split off; nothing is parsed by pattern.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from typing import Any, get_args

import numpy as np
from pydantic import BaseModel, ValidationError
from pydantic.fields import FieldInfo
from pydantic_core import InitErrorDetails, PydanticCustomError

from solver.errors import InputError
from solver.extras import (
    BearingOil,
    BearingsExtras,
    CaseOil,
    FilmOil,
    FixedViscosity,
    RingsExtras,
    SkirtExtras,
    Span,
)
from solver.lubrication.oil import CELSIUS
from solver.result import MAX_MAINS, Result

__all__ = [
    "CASE_FIELDS",
    "EXPORT_NAMES",
    "SERIES",
    "SI",
    "STEADY_FIELDS",
    "ApiField",
    "SeriesExport",
    "api_error",
    "fields_of",
    "section_error",
    "series",
    "summary",
]


# ------------------------------------------------------------------ the inputs' marks


@dataclass(frozen=True)
class SI:
    """Marks an API field as the solver attribute ``attr``: ``si = api * scale``.

    ``attr`` may be dotted, ``"geometry.clearance"``: the attribute of a nested solver
    dataclass named in the section's ``groups`` (:class:`api.schemas.units._Section`).
    The marks are the input half of this module's tables: :func:`fields_of` reads the
    error paths of a section from them.
    """

    attr: str
    scale: float = 1.0

    def to_si(self, value: Any) -> Any:
        if isinstance(value, BaseModel):  # a section inside a section
            return getattr(value, "to_solver")()  # noqa: B009 (every section has it)
        if isinstance(value, list):
            return tuple(self.to_si(v) for v in value)
        if isinstance(value, float):
            return value * self.scale
        return value

    def from_si(self, value: Any) -> Any:
        if isinstance(value, tuple):
            return [self.from_si(v) for v in value]
        if isinstance(value, float):
            return _clean(value / self.scale)
        return value


def _clean(x: float, digits: int = 15) -> float:
    """Round off the noise of unit conversion: ``0.018 / 1e-3`` reads back as ``18.0``."""
    return float(f"{x:.{digits}g}")


def _si_of(info: FieldInfo) -> SI | None:
    return next((m for m in info.metadata if isinstance(m, SI)), None)


def _item_section(info: FieldInfo) -> Any:
    """The section model of the items of a ``list[<section>]`` field, else ``None``."""
    args = get_args(info.annotation)
    if args and isinstance(args[0], type) and issubclass(args[0], BaseModel):
        return args[0]
    return None


def _validation_error(
    loc: tuple[str | int, ...], kind: str, msg: str, value: Any
) -> ValidationError:
    """One pydantic error line at ``loc``, as a ValidationError."""
    error = PydanticCustomError(kind, msg.replace("{", "{{").replace("}", "}}"))
    line = InitErrorDetails(type=error, loc=loc, input=value)
    return ValidationError.from_exception_data("CaseCreate", [line])


# ------------------------------------------------------------------------ results


@dataclass(frozen=True)
class SeriesExport:
    """An SI series as the API exports it: ``api = si * scale`` in ``unit``."""

    name: str
    scale: float
    unit: str


_SUFFIX_UNITS = {
    "deg": "deg",
    "atdc": "deg",
    "rpm": "rpm",
    "C": "C",
    "K": "K",
    "kg": "kg",
    "kN": "kN",
    "J": "J",
    "kPa": "kPa",
    "mPa_s": "mPa s",
    "mm2": "mm^2",
    "mm2_s": "mm^2/s",
    "cm3": "cm^3",
    "kg_m3": "kg/m^3",
    "1_GPa": "1/GPa",
    "kg_mm2": "kg mm^2",
    "g_mm2": "g mm^2",
    "mm": "mm",
    "m_s": "m/s",
    "m_s2": "m/s^2",
    "cc": "cm^3",
    "bar": "bar",
    "N": "N",
    "Nm": "N m",
    "um": "um",
    "W": "W",
    "mm3": "mm^3",
    "g_s": "g/s",
    "MPa": "MPa",
    "GPa": "GPa",
}


def unit_of(name: str) -> str:
    """The unit an API name ends with (``radial_clearance_um``: ``um``), "" for none: the
    API's names carry their unit, looked up in one table."""
    parts = name.split("_")
    for n in (2, 1):
        suffix = "_".join(parts[-n:])
        if len(parts) > n and suffix in _SUFFIX_UNITS:
            return _SUFFIX_UNITS[suffix]
    return ""


def _api(name: str, scale: float) -> SeriesExport:
    """The export of a series, in the unit its name ends with ("-": none)."""
    return SeriesExport(name, scale, unit_of(name) or "-")


DEG = 180.0 / math.pi

SERIES: dict[str, SeriesExport] = {
    "crank_angle": _api("crank_deg", 1.0),
    "piston_position": _api("piston_position_mm", 1e3),
    "piston_velocity": _api("piston_velocity_m_s", 1.0),
    "piston_acceleration": _api("piston_acceleration_m_s2", 1.0),
    "rod_angle": _api("rod_angle_deg", DEG),
    "cylinder_volume": _api("cylinder_volume_cc", 1e6),
    "cylinder_pressure": _api("cylinder_pressure_bar", 1e-5),
    "gas_force": _api("gas_force_N", 1.0),
    "axial_force": _api("axial_force_N", 1.0),
    "side_force": _api("side_force_N", 1.0),
    "rod_force": _api("rod_force_N", 1.0),
    "crank_torque": _api("crank_torque_Nm", 1.0),
    "conrod_load_x": _api("conrod_load_x_N", 1.0),
    "conrod_load_y": _api("conrod_load_y_N", 1.0),
    "conrod_load": _api("conrod_load_N", 1.0),
}
for _j in range(1, MAX_MAINS + 1):
    SERIES[f"main{_j}_load_x"] = _api(f"main{_j}_load_x_N", 1.0)
    SERIES[f"main{_j}_load_y"] = _api(f"main{_j}_load_y_N", 1.0)
    SERIES[f"main{_j}_load"] = _api(f"main{_j}_load_N", 1.0)

# lubricated components (solver.components): present only when solved
SERIES.update(
    {
        "skirt_e_top": _api("skirt_e_top_um", 1e6),
        "skirt_e_bottom": _api("skirt_e_bottom_um", 1e6),
        "skirt_tilt": _api("skirt_tilt_deg", DEG),
        "skirt_min_film": _api("skirt_min_film_um", 1e6),
        "skirt_min_film_thrust": _api("skirt_min_film_thrust_um", 1e6),
        "skirt_min_film_antithrust": _api("skirt_min_film_antithrust_um", 1e6),
        "skirt_hydro_force": _api("skirt_hydro_force_N", 1.0),
        "skirt_contact_force": _api("skirt_contact_force_N", 1.0),
        "skirt_friction": _api("skirt_friction_N", 1.0),
        "skirt_power": _api("skirt_power_W", 1.0),
        "skirt_oil_thrust": _api("skirt_oil_thrust_mm3", 1e9),
        "skirt_oil_antithrust": _api("skirt_oil_antithrust_mm3", 1e9),
        "oil_ring_supply": _api("oil_ring_supply_um", 1e6),
        "rings_power": _api("rings_power_W", 1.0),
        "blowby": _api("blowby_g_s", 1e3),
        "land1_pressure": _api("land1_pressure_bar", 1e-5),
        "land2_pressure": _api("land2_pressure_bar", 1e-5),
        "conrod_eccentricity": _api("conrod_eccentricity", 1.0),
        "conrod_attitude": _api("conrod_attitude_deg", DEG),
        "conrod_min_film": _api("conrod_min_film_um", 1e6),
        "conrod_max_pressure": _api("conrod_max_pressure_MPa", 1e-6),
        "conrod_friction_torque": _api("conrod_friction_torque_Nm", 1.0),
        "bearings_friction_torque": _api("bearings_friction_torque_Nm", 1.0),
        "bearings_power": _api("bearings_power_W", 1.0),
    }
)
for _i in range(1, 4):
    SERIES[f"ring{_i}_min_film"] = _api(f"ring{_i}_min_film_um", 1e6)
    SERIES[f"ring{_i}_friction"] = _api(f"ring{_i}_friction_N", 1.0)
    SERIES[f"ring{_i}_power"] = _api(f"ring{_i}_power_W", 1.0)
    SERIES[f"ring{_i}_contact_force"] = _api(f"ring{_i}_contact_force_N", 1.0)
    SERIES[f"ring{_i}_contact_share"] = _api(f"ring{_i}_contact_share", 1.0)
    SERIES[f"ring{_i}_left_film"] = _api(f"ring{_i}_left_film_um", 1e6)
for _j in range(1, MAX_MAINS + 1):
    SERIES[f"main{_j}_eccentricity"] = _api(f"main{_j}_eccentricity", 1.0)
    SERIES[f"main{_j}_min_film"] = _api(f"main{_j}_min_film_um", 1e6)
    SERIES[f"main{_j}_attitude"] = _api(f"main{_j}_attitude_deg", DEG)
    SERIES[f"main{_j}_max_pressure"] = _api(f"main{_j}_max_pressure_MPa", 1e-6)
    SERIES[f"main{_j}_friction_torque"] = _api(f"main{_j}_friction_torque_Nm", 1.0)

EXPORT_NAMES: dict[str, str] = {spec.name: key for key, spec in SERIES.items()}
"""Exported name -> the solver's SI series."""


def series(result: Result, fields: list[str] | None = None) -> dict[str, list[float]]:
    """Columnar series in the exported names and units, ``crank_deg`` first; ``fields``
    (exported names) keeps only those."""
    out: dict[str, list[float]] = {"crank_deg": result.crank_deg.tolist()}
    for key, values in result.series.items():
        spec = SERIES[key]
        if fields is not None and spec.name not in fields:
            continue
        out[spec.name] = (np.asarray(values) * spec.scale).tolist()
    return out


PRESSURE: dict[str, tuple[str, float]] = {
    "fuel_energy": ("fuel_energy_J", 1.0),
    "start_deg_atdc": ("start_deg_atdc", 1.0),
    "duration_deg": ("duration_deg", 1.0),
    "peak_pressure": ("peak_pressure_bar", 1e-5),
    "peak_deg_atdc": ("peak_deg_atdc", 1.0),
    "imep": ("imep_bar", 1e-5),
}
"""The pressure trace's figures (``Result.pressure_info``): API name and factor."""


def _mpa_s(viscosity: float) -> float:
    return viscosity * 1e3


def _celsius(span: Span) -> dict[str, float]:
    return {"min": span.min - CELSIUS, "max": span.max - CELSIUS}


def oil_used(oil: FixedViscosity | FilmOil | BearingOil) -> dict[str, Any]:
    """What a film's oil was, in the API's names and units."""
    if isinstance(oil, FixedViscosity):
        return {
            "source": "fixed",
            "viscosity_mPa_s": _mpa_s(oil.viscosity),
            "effective_viscosity_mPa_s": _mpa_s(oil.viscosity),
        }
    if isinstance(oil, FilmOil):
        out: dict[str, Any] = {
            "source": "oil",
            "low_shear_viscosity_mPa_s": {
                "min": _mpa_s(oil.low_shear_viscosity.min),
                "max": _mpa_s(oil.low_shear_viscosity.max),
            },
            "effective_viscosity_mPa_s": _mpa_s(oil.effective_viscosity),
            "shear_thinning": oil.shear_thinning,
        }
        if oil.liner_temperature is not None:
            out["liner_temperature_C"] = _celsius(oil.liner_temperature)
        return out
    return {
        "source": "oil",
        "feed_temperature_C": oil.feed_temperature - CELSIUS,
        "effective_temperature_C": oil.effective_temperature - CELSIUS,
        "temperature_rise_K": oil.temperature_rise,
        "low_shear_viscosity_mPa_s": _mpa_s(oil.low_shear_viscosity),
        "film_viscosity_mPa_s": _mpa_s(oil.film_viscosity),
        "effective_viscosity_mPa_s": _mpa_s(oil.effective_viscosity),
        "pressure_viscosity_1_GPa": oil.pressure_viscosity * 1e9,
        "side_flow_l_min": oil.side_flow * 6e4,
        "feed_flow_l_min": oil.feed_flow * 6e4,
        "mixing_coefficient": oil.mixing_coefficient,
        "heat_balance_iterations": oil.heat_balance_iterations,
        "heat_balance_residual_K": oil.heat_balance_residual,
    }


def extras(value: object) -> dict[str, Any]:
    """A component's typed extras as the summary fields it adds (merged into the
    summary: ``bearings`` into the loads' section, ``oil`` into the case's)."""
    if isinstance(value, SkirtExtras):
        out: dict[str, Any] = {"slap_energy_J": value.slap_energy}
        if value.land_deflection is not None:
            d = value.land_deflection
            out["skirt_land_deflection_um"] = {
                "thrust": d.thrust * 1e6,
                "antithrust": d.antithrust * 1e6,
            }
        if value.oil is not None:
            out["oil"] = {"skirt": oil_used(value.oil)}
        return out
    if isinstance(value, RingsExtras):
        return {
            "blowby_l_min": value.blowby_volume_flow * 60e3,
            "oil": {"rings": oil_used(value.oil)},
        }
    if isinstance(value, BearingsExtras):
        return {
            "bearings_mean_friction_torque_Nm": value.mean_friction_torque,
            "bearings": {
                name: {
                    "min_film_um": b.least_film * 1e6,
                    "mean_friction_torque_Nm": b.mean_friction_torque,
                    "mean_power_W": b.mean_power,
                }
                for name, b in value.bearings.items()
            },
            "oil": {"bearings": {name: oil_used(o) for name, o in value.oil.items()}},
        }
    if value is None:
        return {}
    raise TypeError(f"no export for the extras {type(value).__name__}")


def case_oil(oil: CaseOil) -> dict[str, Any]:
    return {
        "name": oil.name,
        "law": oil.law,
        "oil_temperature_C": oil.oil_temperature - CELSIUS,
        "liner_temperature_top_C": oil.liner_temperature_top - CELSIUS,
        "liner_temperature_bottom_C": oil.liner_temperature_bottom - CELSIUS,
    }


def summary(result: Result) -> dict[str, Any]:
    """The summary in the API's shape and units (docs/model.md §What a case returns;
    the fields on the OpenAPI page ``/docs``)."""
    g = result.geometry
    side = np.asarray(result.series["side_force"])
    power = {name: cr.power_loss for name, cr in result.component_results.items()}
    fmep = {
        name: cr.friction_work / g.displacement * 1e-3
        for name, cr in result.component_results.items()
    }
    if power:
        power["total"] = sum(power.values())
        fmep["total"] = sum(fmep.values())
    bearings: dict[str, Any] = {
        name: {"max_load_kN": b.max_load * 1e-3, "mean_load_kN": b.mean_load * 1e-3}
        for name, b in result.bearings.items()
    }
    pressure: dict[str, float] = {}
    for key, value in result.pressure_info.items():
        name, scale = PRESSURE[key]
        pressure[name] = value * scale if scale != 1.0 else value
    out: dict[str, Any] = {
        "geometry": {
            "rod_length_mm": g.rod_length * 1e3,
            "crank_radius_mm": g.crank_radius * 1e3,
            "stroke_mm": g.stroke * 1e3,
            "displacement_cc": g.displacement * 1e6,
            "compression_ratio": g.compression_ratio,
            "crank_offset_mm": g.crank_offset * 1e3,
            "pin_offset_mm": g.pin_offset * 1e3,
            "tdc_deg": g.tdc_deg,
            "bdc_deg": g.bdc_deg,
        },
        "side_force": {
            "max_thrust_N": float(max(side.max(), 0.0)),
            "max_antithrust_N": float(max(-side.min(), 0.0)),
            "mean_abs_N": float(np.mean(np.abs(side))),
        },
        "bearings": bearings,
        # per component once solved; an unsolved component is absent, never zero
        "power_loss_W": power,
        "fmep_kPa": fmep,
        "pressure": pressure,
        "components": list(result.components),
        "components_unavailable": list(result.components_unavailable),
        "convergence": dict(result.convergence),
    }
    if result.oil is not None:
        out["oil"] = case_oil(result.oil)
    conv = out["convergence"]
    # the crank train is one exact pass; the iterated components set the figures
    conv["cycles"] = 1
    conv["residual"] = 0.0
    for name, cr in result.component_results.items():
        _deep_merge(out, extras(cr.extras))
        conv[name] = dict(cr.convergence)
        conv["cycles"] = max(conv["cycles"], int(cr.convergence.get("cycles", 1)))
        conv["residual"] = max(conv["residual"], float(cr.convergence.get("residual", 0.0)))
    return out


def _deep_merge(into: dict[str, Any], extra: Mapping[str, Any]) -> None:
    for key, value in extra.items():
        if isinstance(value, Mapping) and isinstance(into.get(key), dict):
            _deep_merge(into[key], value)
        else:
            into[key] = value


# ------------------------------------------------------------------ errors and paths


@dataclass(frozen=True)
class ApiField:
    """Where a solver input sits in the request and its units there.

    loc : the request's path of the field; ``"[]"`` where the solver path's next list
        index goes (``("engine", "rings", "rings", "[]", "width_mm")``)
    scale, offset : ``api = si * scale + offset``
    unit : the API unit the limit's bounds are shown in ("": the solver's SI unit)
    """

    loc: tuple[str, ...]
    scale: float = 1.0
    offset: float = 0.0
    unit: str = ""

    def value(self, value: Any) -> Any:
        """A value in the API's units (rounded to 6 digits, the noise of conversion off);
        numbers inside lists too, anything else as it is."""
        if (self.scale, self.offset) == (1.0, 0.0):
            return value
        if isinstance(value, float):
            return float(f"{value * self.scale + self.offset:.6g}")
        if isinstance(value, (list, tuple)):
            return [self.value(v) for v in value]
        return value


def _field(*loc: str, scale: float = 1.0, offset: float = 0.0) -> ApiField:
    return ApiField(tuple(loc), scale, offset, unit_of(loc[-1]))


_OP = "operating_point"
_P = f"{_OP}.pressure"
_LOAD = (_OP, "load")
_TRACE = (*_LOAD, "trace")
_OIL = ("engine", "oil")

CASE_FIELDS: dict[str, ApiField] = {
    "crank_offset": _field("crank_offset_mm", scale=1e3),
    "engine": _field("engine"),
    "options.crank_step_deg": _field("options", "crank_step_deg"),
    f"{_OP}.speed": _field(_OP, "speed_rpm", scale=30.0 / math.pi),
    _P: _field(*_LOAD),
    f"{_P}.crank_deg": _field(*_TRACE, "crank_deg"),
    f"{_P}.pressure": _field(*_TRACE, "pressure_bar", scale=1e-5),
    f"{_P}.target.peak_pressure": _field(*_LOAD, "peak_bar", scale=1e-5),
    f"{_P}.target.peak_deg_atdc": _field(*_LOAD, "peak_deg_atdc"),
    f"{_P}.target.imep": _field(*_LOAD, "imep_bar", scale=1e-5),
    f"{_P}.target.energy": _field(*_LOAD, "fuel_energy_J"),
    f"{_OP}.temperatures.oil": _field(_OP, "oil_temperature_C", offset=-CELSIUS),
    f"{_OP}.temperatures.liner_top": _field(_OP, "liner_temperature_top_C", offset=-CELSIUS),
    f"{_OP}.temperatures.liner_bottom": _field(_OP, "liner_temperature_bottom_C", offset=-CELSIUS),
    "engine.oil": _field(*_OIL),
    "engine.oil.grade": _field(*_OIL, "grade"),
    "engine.oil.points": _field(*_OIL, "points"),
    # the solver sorts the points by temperature: the index may not be the request's
    "engine.oil.points[].temperature": ApiField((*_OIL, "points"), 1.0, -CELSIUS, "C"),
    "engine.oil.points[].kinematic_viscosity": ApiField((*_OIL, "points"), 1e6, 0.0, "mm^2/s"),
    # a figure of every point: the list of their temperatures or their viscosities
    "engine.oil.points.temperature": ApiField((*_OIL, "points"), 1.0, -CELSIUS, "C"),
    "engine.oil.points.kinematic_viscosity": ApiField((*_OIL, "points"), 1e6, 0.0, "mm^2/s"),
    "engine.oil.density": _field(*_OIL, "density_kg_m3"),
    "engine.oil.hths": _field(*_OIL, "hths_mPa_s", scale=1e3),
    "engine.oil.pressure_viscosity": _field(*_OIL, "pressure_viscosity_1_GPa", scale=1e9),
}
"""The case's paths that no section's :class:`~api.schemas.units.SI` marks name."""

STEADY_FIELDS: dict[str, ApiField] = {
    "diameter": _field("diameter_mm", scale=1e3),
    "length": _field("length_mm", scale=1e3),
    "clearance": _field("radial_clearance_um", scale=1e6),
    "viscosity": _field("viscosity_mPa_s", scale=1e3),
    "speed": _field("speed_rpm", scale=30.0 / math.pi),
    "load_N": _field("load_N"),
    "eccentricity_ratio": _field("eccentricity_ratio"),
}
"""``POST /v1/bearings/steady``: the steady journal solver's arguments -> the request's."""


@cache
def fields_of(
    model: type[BaseModel], solver_prefix: str = "", api_prefix: tuple[str, ...] = ()
) -> dict[str, ApiField]:
    """The solver paths of a section's fields (its ``SI`` marks) -> their API fields,
    items of ``list[<section>]`` fields through ``[]``: ``rings[].lands[].width`` ->
    ``("rings", "[]", "lands", "[]", "width_mm")``."""
    out: dict[str, ApiField] = {}
    for name, info in model.model_fields.items():
        si = _si_of(info)
        if si is None:
            continue
        path = f"{solver_prefix}.{si.attr}" if solver_prefix else si.attr
        loc = (*api_prefix, name)
        out[path] = ApiField(loc, 1.0 / si.scale, 0.0, unit_of(name))
        out[f"{path}[]"] = ApiField((*loc, "[]"), 1.0 / si.scale, 0.0, unit_of(name))  # an item
        item = _item_section(info)
        if item is not None:
            out.update(fields_of(item, f"{path}[]", (*loc, "[]")))
    return out


def _split(path: str) -> tuple[str, list[int]]:
    """``rings[1].lands[0].width`` -> (``rings[].lands[].width``, [1, 0])."""
    key: list[str] = []
    indices: list[int] = []
    for part in path.split("."):
        name, bracket, rest = part.partition("[")
        while bracket:
            number, _, rest = rest.partition("]")
            indices.append(int(number))
            name += "[]"
            _, bracket, rest = rest.partition("[")
        key.append(name)
    return ".".join(key), indices


def api_field(path: str, fields: Mapping[str, ApiField]) -> tuple[tuple[str | int, ...], ApiField]:
    """The request's ``loc`` of a solver path and its :class:`ApiField`. A path no table
    names keeps the solver's names (and SI units)."""
    key, indices = _split(path)
    found = fields.get(key)
    if found is None:
        loc: list[str | int] = []
        for part in path.split("."):
            name, _, _ = part.partition("[")
            loc.extend([name, *_split(part)[1]])
        return tuple(loc), ApiField(tuple(str(p) for p in loc))
    filled: list[str | int] = []
    rest = iter(indices)
    for part in found.loc:
        if part == "[]":
            index = next(rest, None)
            if index is not None:
                filled.append(index)
        else:
            filled.append(part)
    return tuple(filled), found


def api_error(
    exc: InputError, fields: Mapping[str, ApiField] = CASE_FIELDS, strip: tuple[str, ...] = ()
) -> tuple[tuple[str | int, ...], str, Any]:
    """``(loc, msg, value)`` of a solver InputError in the API's names and units; ``loc``
    relative to ``strip`` (the section or model the error is raised in)."""
    loc, field = api_field(exc.path, fields)
    if loc[: len(strip)] == strip:
        loc = loc[len(strip) :]
    elif strip[: len(loc)] == loc:
        loc = ()
    name = loc[-1] if loc else exc.path
    value = field.value(exc.value)
    limit = exc.rule(field.scale, field.offset, field.unit or None)
    msg = f"{name} = {value!r} is outside its limit ({limit})"
    if exc.reason:
        msg += f": {exc.reason}"
    return loc, msg, value


def section_error(
    model: type[BaseModel], exc: InputError, prefix: tuple[str | int, ...] = ()
) -> ValidationError:
    """A solver InputError raised while building a section (its dataclass's path) as a
    pydantic error at the section's field, under ``prefix``."""
    loc, msg, value = api_error(exc, fields_of(model))
    return _validation_error((*prefix, *loc), "input_limit", msg, value)
