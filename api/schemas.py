"""Request and response models of the HTTP API, in engineering units (``shared/API.md``).

The unit is in every field name and every numeric field carries its physical limits,
so the OpenAPI page documents them. Conversion to the solver's SI dataclasses
happens here and only here: each field of an engine section is marked with
:class:`SI` (the solver attribute and the factor to SI), and the generic
:class:`_Section` converts both ways. Adding an engine section is one class plus
one line in :class:`EngineSchema`.

The cache key (:meth:`CaseCreate.case_id`) hashes the *resolved* request: presets
expanded to full engine objects and every default filled in.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import re
from datetime import datetime
from typing import Annotated, Any, ClassVar, Literal, Self

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    ValidationInfo,
    create_model,
    field_validator,
    model_serializer,
    model_validator,
)
from pydantic.fields import FieldInfo
from pydantic_core import InitErrorDetails, PydanticCustomError

import solver
from solver.case import crank_angles
from solver.kinematics import crank_geometry
from solver.params import (
    BUILT_COMPONENTS,
    KNOWN_COMPONENTS,
    Case,
    Combustion,
    Component,
    Crankshaft,
    CrankTrain,
    Engine,
    FuelEnergy,
    ImepTarget,
    InputError,
    JournalBearingGeometry,
    Masses,
    MeasuredPressure,
    OperatingPoint,
    Options,
    PeakTarget,
    PressureSource,
    SyntheticPressure,
)
from solver.presets import DEFAULTS, ENGINES, LOAD_PRESETS, load_preset
from solver.pressure import measured_spline
from solver.result import SERIES

MAX_TRACE_POINTS = 20_000
DEFAULT_ENGINE = "paper-l4-1.5"
MAX_CYLINDERS = sum(1 for key in SERIES if re.fullmatch(r"main\d+_load", key)) - 1
"""The result exports ``main1..main{n+1}``: an in-line engine of at most this many cylinders."""

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)


# ---------------------------------------------------------------------------
# engineering units <-> SI


@dataclasses.dataclass(frozen=True)
class SI:
    """Marks an API field as the solver attribute ``attr``: ``si = api * scale``."""

    attr: str
    scale: float = 1.0

    def to_si(self, value: Any) -> Any:
        if isinstance(value, list):
            return tuple(value)
        if isinstance(value, float):
            return value * self.scale
        return value

    def from_si(self, value: Any) -> Any:
        if isinstance(value, tuple):
            return list(value)
        if isinstance(value, float):
            return _clean(value / self.scale)
        return value


def _clean(x: float, digits: int = 15) -> float:
    """Round off the noise of unit conversion: ``0.018 / 1e-3`` reads back as ``18.0``."""
    return float(f"{x:.{digits}g}")


def _si_of(info: FieldInfo) -> SI | None:
    return next((m for m in info.metadata if isinstance(m, SI)), None)


def _solver_default(cls: type, attr: str, scale: float = 1.0) -> Any:
    """The solver dataclass's default, in API units: one source for every default."""
    value = next(f for f in dataclasses.fields(cls) if f.name == attr).default
    return SI(attr, scale).from_si(value)


class _Section(BaseModel):
    """An engine section: one solver dataclass, fields marked with :class:`SI`."""

    model_config = _STRICT
    solver_type: ClassVar[type]

    def to_solver(self) -> Any:
        kwargs: dict[str, Any] = {}
        for name, info in type(self).model_fields.items():
            si = _si_of(info)
            if si is not None:
                kwargs[si.attr] = si.to_si(getattr(self, name))
        return self.solver_type(**kwargs)

    @classmethod
    def from_solver(cls, obj: Any) -> Self:
        data: dict[str, Any] = {}
        for name, info in cls.model_fields.items():
            si = _si_of(info)
            if si is not None:
                data[name] = si.from_si(getattr(obj, si.attr))
        return cls.model_validate(data)

    @classmethod
    def api_name(cls, attr: str) -> tuple[str, float] | None:
        """The API field and scale of a solver attribute of this section."""
        for name, info in cls.model_fields.items():
            si = _si_of(info)
            if si is not None and si.attr == attr:
                return name, si.scale
        return None


# ---------------------------------------------------------------------------
# engine


class CrankTrainSchema(_Section):
    """Nominal (zero-offset) crank-train geometry."""

    solver_type = CrankTrain
    model_config = ConfigDict(
        json_schema_extra=lambda s, c: _example(s, lambda: _preset_engine()["crank_train"])
    )

    bore_mm: Annotated[float, SI("bore", 1e-3)] = Field(
        gt=0, le=500, description="Cylinder bore [mm]"
    )
    stroke_mm: Annotated[float, SI("stroke", 1e-3)] = Field(
        gt=0, le=1000, description="Stroke of the zero-offset engine [mm]"
    )
    rod_length_mm: Annotated[float, SI("rod_length", 1e-3)] = Field(
        gt=0, le=3000, description="Con-rod length between pin centres, zero-offset engine [mm]"
    )
    pin_offset_mm: Annotated[float, SI("pin_offset", 1e-3)] = Field(
        _solver_default(CrankTrain, "pin_offset", 1e-3),
        ge=-50,
        le=50,
        description="Wrist-pin offset, positive towards thrust [mm]",
    )
    compression_ratio: Annotated[float, SI("compression_ratio")] = Field(
        _solver_default(CrankTrain, "compression_ratio"),
        gt=1,
        le=40,
        description="Geometric compression ratio [-]",
    )
    keep_displacement: Annotated[bool, SI("keep_displacement")] = Field(
        _solver_default(CrankTrain, "keep_displacement"),
        description="Adjust rod length and crank radius with the offset so that stroke, "
        "displacement and compression ratio stay those of the nominal engine",
    )
    crankcase_pressure_bar: Annotated[float, SI("crankcase_pressure", 1e5)] = Field(
        _solver_default(CrankTrain, "crankcase_pressure", 1e5),
        gt=0,
        le=10,
        description="Absolute pressure below the piston [bar]",
    )
    big_end_clearance_radius_mm: Annotated[float, SI("big_end_clearance_radius", 1e-3)] = Field(
        _solver_default(CrankTrain, "big_end_clearance_radius", 1e-3),
        ge=0,
        le=500,
        description="Radius about the crank-pin centre that must clear the liner's "
        "lower edge (big-end bolt circle) [mm]",
    )
    liner_bottom_height_mm: Annotated[float, SI("liner_bottom_height", 1e-3)] = Field(
        _solver_default(CrankTrain, "liner_bottom_height", 1e-3),
        ge=0,
        le=3000,
        description="Height of the liner's lower edge above the crank axis [mm]",
    )

    @field_validator("rod_length_mm")
    @classmethod
    def _rod_longer_than_crank(cls, value: float, info: ValidationInfo) -> float:
        stroke = info.data.get("stroke_mm")
        if stroke is not None and value <= 0.5 * stroke:
            raise PydanticCustomError(
                "input_limit",
                "rod_length_mm = {value} is outside its limit (> crank radius {limit} mm): "
                "the con-rod must be longer than the crank",
                {"value": value, "limit": 0.5 * stroke},
            )
        return value


class MassesSchema(_Section):
    """Moving masses of one cylinder."""

    solver_type = Masses
    model_config = ConfigDict(
        json_schema_extra=lambda s, c: _example(s, lambda: _preset_engine()["masses"])
    )

    piston_kg: Annotated[float, SI("piston")] = Field(
        gt=0, le=200, description="Piston with rings, without the pin [kg]"
    )
    pin_kg: Annotated[float, SI("pin")] = Field(
        ge=0, le=50, description="Wrist pin with its clips [kg]"
    )
    rod_kg: Annotated[float, SI("rod")] = Field(gt=0, le=200, description="Con-rod [kg]")
    rod_cg_from_big_end: Annotated[float, SI("rod_cg_from_big_end")] = Field(
        _solver_default(Masses, "rod_cg_from_big_end"),
        ge=0,
        le=1,
        description="Distance of the rod's centre of gravity from the big end over the rod "
        "length; that share of the rod mass reciprocates [-]",
    )


class CrankshaftSchema(_Section):
    """In-line crankshaft on one main bearing more than cylinders."""

    solver_type = Crankshaft
    model_config = ConfigDict(
        json_schema_extra=lambda s, c: _example(s, lambda: _preset_engine()["crankshaft"])
    )

    mass_kg: Annotated[float, SI("mass")] = Field(
        gt=0, le=20000, description="Whole crankshaft [kg]"
    )
    bore_pitch_mm: Annotated[float, SI("bore_pitch", 1e-3)] = Field(
        gt=0, le=3000, description="Distance between cylinder axes [mm]"
    )
    firing_order: Annotated[list[int], SI("firing_order")] = Field(
        default_factory=lambda: _solver_default(Crankshaft, "firing_order"),
        min_length=1,
        max_length=MAX_CYLINDERS,
        description=f"Cylinder numbers 1..n (front to rear) in firing order; "
        f"at most {MAX_CYLINDERS} cylinders",
    )
    throw_unbalance_kg_mm: Annotated[float, SI("throw_unbalance", 1e-3)] = Field(
        _solver_default(Crankshaft, "throw_unbalance", 1e-3),
        ge=0,
        le=1e6,
        description="Rotating unbalance m*r of one throw about the crank axis [kg mm]",
    )
    counterweight_ratio: Annotated[float, SI("counterweight_ratio")] = Field(
        _solver_default(Crankshaft, "counterweight_ratio"),
        ge=0,
        le=2,
        description="Counterweight unbalance over the throw's rotating unbalance [-]",
    )

    @field_validator("firing_order")
    @classmethod
    def _permutation(cls, value: list[int]) -> list[int]:
        if sorted(value) != list(range(1, len(value) + 1)):
            raise PydanticCustomError(
                "firing_order",
                "firing_order = {value} must hold each cylinder 1..{n} exactly once",
                {"value": value, "n": len(value)},
            )
        return value


class JournalBearingSchema(_Section):
    """Nominal size of a journal bearing."""

    solver_type = JournalBearingGeometry
    model_config = ConfigDict(
        json_schema_extra=lambda s, c: _example(s, lambda: _preset_engine()["main_bearing"])
    )

    diameter_mm: Annotated[float, SI("diameter", 1e-3)] = Field(
        gt=0, le=1000, description="Journal diameter [mm]"
    )
    width_mm: Annotated[float, SI("width", 1e-3)] = Field(
        gt=0, le=1000, description="Bearing width [mm]"
    )


class EngineSchema(BaseModel):
    """A full engine in engineering units; ``GET /v1/presets/{name}`` returns one."""

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra=lambda s, c: _example(s, _preset_engine),
    )

    name: str = Field("custom", min_length=1, max_length=100, description="A label")
    crank_train: CrankTrainSchema
    masses: MassesSchema
    crankshaft: CrankshaftSchema
    conrod_bearing: JournalBearingSchema
    main_bearing: JournalBearingSchema

    @classmethod
    def sections(cls) -> dict[str, type[_Section]]:
        """Section name -> its model: every field that converts to a solver dataclass."""
        out: dict[str, type[_Section]] = {}
        for name, info in cls.model_fields.items():
            ann = info.annotation
            if isinstance(ann, type) and issubclass(ann, _Section):
                out[name] = ann
        return out

    def to_solver(self) -> Engine:
        parts = {name: getattr(self, name).to_solver() for name in self.sections()}
        return Engine(name=self.name, **parts)

    @classmethod
    def from_solver(cls, engine: Engine) -> EngineSchema:
        parts = {
            name: model.from_solver(getattr(engine, name)) for name, model in cls.sections().items()
        }
        return cls.model_validate({"name": engine.name, **parts})


def _preset_engine(name: str = DEFAULT_ENGINE) -> dict[str, Any]:
    return EngineSchema.from_solver(ENGINES[name]).model_dump(mode="json")


def _deep_merge(base: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _deep_merge(out[key], value)
        else:
            out[key] = value
    return out


def _unknown_preset(name: object, loc: tuple[str, ...] = ()) -> ValidationError:
    return _validation_error(
        loc,
        "unknown_preset",
        f"engine preset {name!r} does not exist; one of {sorted(ENGINES)}",
        name,
    )


def _resolve_engine(value: Any) -> Any:
    """A preset name, or ``{"preset": name, <section>: {overrides}}``, to a full engine."""
    if isinstance(value, str):
        if value not in ENGINES:
            raise _unknown_preset(value)
        return _preset_engine(value)
    if isinstance(value, dict) and "preset" in value:
        overrides = dict(value)
        name = overrides.pop("preset")
        if not isinstance(name, str) or name not in ENGINES:
            raise _unknown_preset(name, ("preset",))
        return _deep_merge(_preset_engine(name), overrides)
    return value


EngineOverride = create_model(
    "EngineOverride",
    __config__=ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [{"preset": DEFAULT_ENGINE, "crank_train": {"rod_length_mm": 140}}]
        },
    ),
    __doc__="A preset with some fields overridden: each section a partial object.",
    preset=(str, Field(description=f"Preset name, one of {sorted(ENGINES)}")),
    name=(str | None, None),
    **{  # type: ignore[call-overload]
        section: (dict[str, Any] | None, Field(None, description=f"Partial {section}"))
        for section in EngineSchema.sections()
    },
)

EngineInput = Annotated[
    EngineSchema,
    BeforeValidator(_resolve_engine, json_schema_input_type=str | EngineSchema | EngineOverride),
    Field(description="A preset name, a full engine object, or a preset with overrides"),
]


# ---------------------------------------------------------------------------
# operating point


class CombustionSchema(BaseModel):
    """Overrides of the single-zone gas model; unset fields keep the load preset's."""

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra={"examples": [{"start_deg_atdc": -12.0, "duration_deg": 55.0}]},
    )

    intake_pressure_bar: Annotated[float | None, SI("intake_pressure", 1e5)] = Field(
        None, ge=0.1, le=4, description="Intake manifold pressure, absolute [bar]"
    )
    exhaust_pressure_bar: Annotated[float | None, SI("exhaust_pressure", 1e5)] = Field(
        None, ge=0.5, le=4, description="Exhaust pressure, absolute [bar]"
    )
    polytropic_index: Annotated[float | None, SI("polytropic_index")] = Field(
        None, ge=1.05, le=1.45, description="Polytropic index of compression and expansion [-]"
    )
    start_deg_atdc: Annotated[float | None, SI("start_deg")] = Field(
        None, ge=-90, le=60, description="Start of heat release after firing TDC [deg]"
    )
    duration_deg: Annotated[float | None, SI("duration_deg")] = Field(
        None, ge=5, le=150, description="Wiebe burn duration [deg]"
    )
    wiebe_a: Annotated[float | None, SI("wiebe_a")] = Field(
        None, gt=0, le=50, description="Wiebe efficiency factor [-]"
    )
    wiebe_m: Annotated[float | None, SI("wiebe_m")] = Field(
        None, ge=0, le=20, description="Wiebe form factor [-]"
    )
    ivc_deg_atdc: Annotated[float | None, SI("ivc_deg")] = Field(
        None, ge=-260, le=-100, description="Intake valve closing after firing TDC [deg]"
    )
    evo_deg_atdc: Annotated[float | None, SI("evo_deg")] = Field(
        None, ge=90, le=200, description="Exhaust valve opening after firing TDC [deg]"
    )
    blowdown_deg: Annotated[float | None, SI("blowdown_deg")] = Field(
        None, ge=5, le=150, description="Crank angle of the blow-down to exhaust pressure [deg]"
    )

    def apply(self, base: Combustion) -> Combustion:
        changes: dict[str, Any] = {}
        for name, info in type(self).model_fields.items():
            si, value = _si_of(info), getattr(self, name)
            if si is not None and value is not None:
                changes[si.attr] = si.to_si(value)
        return dataclasses.replace(base, **changes)


class TraceSchema(BaseModel):
    """A measured cylinder pressure over one cycle, firing TDC at 360 deg."""

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra=lambda s, c: _example(s, example_trace),
    )

    crank_deg: list[Annotated[float, Field(ge=0, le=720)]] = Field(
        min_length=8,
        max_length=MAX_TRACE_POINTS,
        description="Crank angles, strictly increasing, within [0, 720], firing TDC at 360 "
        "[deg]; gaps of at most 30 deg",
    )
    pressure_bar: list[Annotated[float, Field(gt=0, le=2000)]] = Field(
        min_length=8,
        max_length=MAX_TRACE_POINTS,
        description="Absolute cylinder pressure at those angles [bar]",
    )

    @model_validator(mode="after")
    def _usable(self) -> Self:
        if len(self.crank_deg) != len(self.pressure_bar):
            raise _validation_error(
                ("pressure_bar",),
                "trace_length",
                f"pressure_bar has {len(self.pressure_bar)} values for "
                f"{len(self.crank_deg)} angles; give one pressure per angle",
                len(self.pressure_bar),
            )
        try:
            measured_spline(self.to_solver())
        except InputError as exc:
            raise input_validation_error(exc, strip=("operating_point", "load", "trace")) from None
        return self

    def to_solver(self) -> MeasuredPressure:
        return MeasuredPressure(
            crank_deg=tuple(self.crank_deg), pressure=tuple(p * 1e5 for p in self.pressure_bar)
        )


def example_trace() -> dict[str, Any]:
    deg = [10.0 * k for k in range(72)]
    bar = [1.0 + 39.0 * math.exp(-(((d - 375.0) / 25.0) ** 2)) for d in deg]
    return {"crank_deg": deg, "pressure_bar": [round(p, 3) for p in bar]}


LoadName = Literal["full", "part"]
_TARGETS = ("preset", "peak_bar", "imep_bar", "fuel_energy_J", "trace")


class LoadSpec(BaseModel):
    """The cylinder pressure: a named load, a target for the synthetic model, or a trace.

    Exactly one of ``preset`` (also given as the bare string ``"full"``/``"part"``),
    ``peak_bar`` (with ``peak_deg_atdc`` optional), ``imep_bar``, ``fuel_energy_J``
    or ``trace``.
    """

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra={"examples": [{"peak_bar": 55.0, "peak_deg_atdc": 14.0}]},
    )

    preset: LoadName | None = Field(None, description="A named load preset")
    peak_bar: float | None = Field(
        None, gt=1, le=500, description="Peak cylinder pressure, absolute [bar]"
    )
    peak_deg_atdc: float | None = Field(
        None, ge=-30, le=90, description="Crank angle of the peak after firing TDC [deg]"
    )
    imep_bar: float | None = Field(
        None, gt=0, le=100, description="Net indicated mean effective pressure [bar]"
    )
    fuel_energy_J: float | None = Field(
        None, gt=0, le=1e5, description="Heat released per cycle and cylinder [J]"
    )
    trace: TraceSchema | None = Field(None, description="A measured pressure trace")

    @model_validator(mode="after")
    def _exactly_one(self) -> Self:
        given = [name for name in _TARGETS if getattr(self, name) is not None]
        if len(given) != 1:
            raise PydanticCustomError(
                "load_target",
                "load needs exactly one of full, part, peak_bar, imep_bar, fuel_energy_J "
                "or trace; got {given}",
                {"given": given},
            )
        if self.peak_deg_atdc is not None and self.peak_bar is None:
            raise _validation_error(
                ("peak_deg_atdc",),
                "load_target",
                "peak_deg_atdc goes with peak_bar",
                self.peak_deg_atdc,
            )
        return self

    @model_serializer(mode="wrap")
    def _compact(self, handler: Any) -> str | dict[str, Any]:
        if self.preset is not None:
            return self.preset
        data: dict[str, Any] = handler(self)
        return {k: v for k, v in data.items() if v is not None}

    def to_solver(self, speed_rpm: float, combustion: CombustionSchema | None) -> PressureSource:
        if self.trace is not None:
            return self.trace.to_solver()
        preset = load_preset(self.preset or "full", speed_rpm)
        comb = combustion.apply(preset.combustion) if combustion else preset.combustion
        if self.preset is not None:
            return SyntheticPressure(comb, preset.target)
        target: PeakTarget | ImepTarget | FuelEnergy
        if self.peak_bar is not None:
            target = PeakTarget(self.peak_bar * 1e5, self.peak_deg_atdc)
        elif self.imep_bar is not None:
            target = ImepTarget(self.imep_bar * 1e5)
        else:
            target = FuelEnergy(float(self.fuel_energy_J or 0.0))
        return SyntheticPressure(comb, target)


def _load_name(value: Any) -> Any:
    if isinstance(value, str):
        if value not in LOAD_PRESETS:
            raise PydanticCustomError(
                "load_name",
                "load '{value}' is not one of {names}",
                {"value": value, "names": sorted(LOAD_PRESETS)},
            )
        return {"preset": value}
    return value


LoadInput = Annotated[
    LoadSpec,
    BeforeValidator(_load_name, json_schema_input_type=LoadName | LoadSpec),
    Field(description="'full', 'part', or a pressure object"),
]


class OperatingPointSchema(BaseModel):
    """Speed and load of one operating point."""

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra={"examples": [{"speed_rpm": 2000.0, "load": "full"}]},
    )

    speed_rpm: float = Field(gt=0, le=20000, description="Crank speed [rpm]")
    load: LoadInput
    combustion: CombustionSchema | None = Field(
        None,
        description="Overrides on top of the load preset (full, part) or of the full-load "
        "preset's combustion at this speed (peak, IMEP and fuel targets)",
    )

    @model_validator(mode="after")
    def _combustion_fits_load(self) -> Self:
        if self.combustion is not None and not self.combustion.model_fields_set:
            self.combustion = None  # {} says the same as nothing; keep one cache key
        if self.combustion is not None and self.load.trace is not None:
            raise _validation_error(
                ("combustion",),
                "combustion_with_trace",
                "combustion does not apply to a measured trace; leave it out",
                None,
            )
        return self

    def to_solver(self) -> OperatingPoint:
        return OperatingPoint(
            speed=self.speed_rpm * math.pi / 30.0,
            pressure=self.load.to_solver(self.speed_rpm, self.combustion),
        )


# ---------------------------------------------------------------------------
# case


class OptionsSchema(BaseModel):
    """Numerics and the components to solve."""

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra={
            "examples": [{"crank_step_deg": 1.0, "components": [], "bearing_method": "fd"}]
        },
    )

    crank_step_deg: float = Field(
        1.0,
        ge=0.05,
        le=10,
        description="Crank-angle step; must divide the firing interval 720/n [deg]",
    )
    components: list[Component] = Field(
        default_factory=lambda: list(BUILT_COMPONENTS),
        max_length=len(KNOWN_COMPONENTS),
        description="Lubricated components to solve; default every one the solver has. "
        "[] solves the crank train alone. Components not built yet are listed in "
        "summary.components_unavailable",
    )
    bearing_method: Literal["fd", "mobility"] = Field(
        "fd", description="Journal bearing method: finite-difference Reynolds or mobility"
    )

    @field_validator("components")
    @classmethod
    def _canonical_order(cls, value: list[Component]) -> list[Component]:
        return [c for c in KNOWN_COMPONENTS if c in value]

    def to_solver(self) -> Options:
        return Options(
            crank_step_deg=self.crank_step_deg,
            components=tuple(self.components),
            bearing_method=self.bearing_method,
        )


class CaseCreate(BaseModel):
    """One operating point of one engine at one crank offset."""

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra={
            "examples": [
                {
                    "engine": DEFAULT_ENGINE,
                    "operating_point": {"speed_rpm": 2000, "load": "full"},
                    "crank_offset_mm": 12,
                    "options": {
                        "crank_step_deg": 1,
                        "components": ["skirt", "rings", "bearings"],
                        "bearing_method": "fd",
                    },
                }
            ]
        },
    )

    engine: EngineInput
    operating_point: OperatingPointSchema
    crank_offset_mm: float = Field(
        0.0,
        ge=-100,
        le=100,
        description="Crank offset (desaxe), crank axis towards thrust positive [mm]; the "
        "big end must clear the liner and the crank must turn",
    )
    options: OptionsSchema = Field(default_factory=lambda: OptionsSchema.model_validate({}))

    @model_validator(mode="after")
    def _feasible(self) -> Self:
        try:
            crank_angles(self.options.crank_step_deg, len(self.engine.crankshaft.firing_order))
            crank_geometry(self.engine.crank_train.to_solver(), self.crank_offset_mm * 1e-3)
        except InputError as exc:
            raise input_validation_error(exc) from None
        return self

    def to_case(self) -> Case:
        return Case(
            engine=self.engine.to_solver(),
            operating_point=self.operating_point.to_solver(),
            crank_offset=self.crank_offset_mm * 1e-3,
            options=self.options.to_solver(),
        )

    def canonical_json(self) -> str:
        """The resolved request as sorted, compact JSON; the engine's label left out."""
        data = self.model_dump(mode="json")
        data["engine"].pop("name", None)
        return json.dumps(_rounded(data), sort_keys=True, separators=(",", ":"), allow_nan=False)

    def case_id(self) -> str:
        """Hash of the canonical request and the solver version: equal cases, one id."""
        text = f"{self.canonical_json()}\nsolver {solver.SOLVER_VERSION}"
        return hashlib.sha256(text.encode()).hexdigest()[:32]


def _rounded(value: Any) -> Any:
    if isinstance(value, float):
        return _clean(value, 12)
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_rounded(v) for v in value]
    return value


# ---------------------------------------------------------------------------
# solver InputError -> the API's field path


_PREFIXES: dict[str, tuple[str, ...]] = {
    "engine": ("engine",),
    "operating_point": ("operating_point",),
    "options": ("options",),
    "combustion": ("operating_point", "combustion"),
    "load": ("operating_point", "load"),
    "trace": ("operating_point", "load", "trace"),
}
_TOP_LEVEL: dict[str, tuple[tuple[str, ...], float]] = {
    "crank_offset": (("crank_offset_mm",), 1e3),
}


def api_field(field: str) -> tuple[tuple[str, ...], float]:
    """The API path of a solver field name and the factor from its SI value to API units."""
    if field in _TOP_LEVEL:
        return _TOP_LEVEL[field]
    head, _, rest = field.partition(".")
    sections = EngineSchema.sections()
    if head in sections and rest:
        found = sections[head].api_name(rest)
        if found:
            return ("engine", head, found[0]), 1.0 / found[1]
    if head in _PREFIXES:
        return _PREFIXES[head] + (tuple(rest.split(".")) if rest else ()), 1.0
    if not rest:
        for section, model in sections.items():
            found = model.api_name(field)
            if found:
                return ("engine", section, found[0]), 1.0 / found[1]
    return tuple(field.split(".")), 1.0


def _in_api_units(value: Any, scale: float) -> Any:
    if isinstance(value, float) and scale != 1.0:
        return float(f"{value * scale:.6g}")
    return value


def _limit_in_api_units(limit: str, scale: float) -> str:
    if scale != 1e3:
        return limit
    return re.sub(
        r"(-?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?) m\b",
        lambda m: f"{float(m[1]) * 1e3:.6g} mm",
        limit,
    )


def describe_input_error(exc: InputError) -> tuple[tuple[str, ...], str, Any]:
    """``(loc, msg, value)`` of a solver InputError in API names and units."""
    loc, scale = api_field(exc.field)
    name = loc[-1] if loc else exc.field
    value = _in_api_units(exc.value, scale)
    msg = f"{name} = {value!r} is outside its limit ({_limit_in_api_units(exc.limit, scale)})"
    if exc.reason:
        msg += f": {exc.reason}"
    return loc, msg, value


def _validation_error(loc: tuple[str, ...], kind: str, msg: str, value: Any) -> ValidationError:
    error = PydanticCustomError(kind, msg.replace("{", "{{").replace("}", "}}"))
    line = InitErrorDetails(type=error, loc=loc, input=value)
    return ValidationError.from_exception_data("CaseCreate", [line])


def input_validation_error(exc: InputError, strip: tuple[str, ...] = ()) -> ValidationError:
    """A solver InputError as a pydantic error at the field's path (relative to ``strip``)."""
    loc, msg, value = describe_input_error(exc)
    if strip and loc[: len(strip)] == strip:
        loc = loc[len(strip) :]
    return _validation_error(loc, "input_limit", msg, value)


# ---------------------------------------------------------------------------
# responses

CaseStatus = Literal["queued", "running", "done", "failed", "cancelled"]
TERMINAL: frozenset[str] = frozenset({"done", "failed", "cancelled"})


class CasePublic(BaseModel):
    """A case as the API shows it; ``summary`` only when done."""

    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {
                    "id": "3f0c2d8a9b1e4c5d6e7f8091a2b3c4d5",
                    "status": "done",
                    "progress": 1.0,
                    "created_at": "2026-01-01T12:00:00Z",
                    "started_at": "2026-01-01T12:00:00.050000Z",
                    "finished_at": "2026-01-01T12:00:00.090000Z",
                    "error": None,
                    "request": {
                        "engine": {"name": DEFAULT_ENGINE, "crank_train": {"bore_mm": 75.5}},
                        "operating_point": {"speed_rpm": 2000.0, "load": "full"},
                        "crank_offset_mm": 12.0,
                    },
                    "summary": {
                        "geometry": {"rod_length_mm": 131.6, "stroke_mm": 83.5},
                        "side_force": {"max_thrust_N": 2113.0, "mean_abs_N": 362.2},
                        "bearings": {"conrod": {"max_load_kN": 18.0, "mean_load_kN": 2.85}},
                        "components_unavailable": ["skirt", "rings", "bearings"],
                    },
                }
            ]
        }
    )

    id: str = Field(description="Hash of the canonical request and the solver version")
    status: CaseStatus
    progress: float = Field(ge=0, le=1, description="Fraction of the solve done [-]")
    created_at: datetime
    started_at: datetime | None = None
    finished_at: datetime | None = None
    error: str | None = None
    request: dict[str, Any] = Field(description="The resolved request: presets expanded")
    summary: dict[str, Any] | None = Field(
        None, exclude_if=lambda v: v is None, description="Present when done"
    )


class PresetSummary(BaseModel):
    """A built-in engine by name."""

    model_config = ConfigDict(
        json_schema_extra=lambda s, c: _example(
            s,
            lambda: {
                "name": DEFAULT_ENGINE,
                "description": engine_description(ENGINES[DEFAULT_ENGINE]),
            },
        )
    )

    name: str
    description: str


class PresetList(BaseModel):
    """Every built-in engine."""

    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {
                    "data": [
                        {
                            "name": DEFAULT_ENGINE,
                            "description": "4-cylinder in-line, bore 75.5 x stroke 83.5 mm, "
                            "rod 131 mm, 1495 cc",
                        }
                    ],
                    "count": 1,
                }
            ]
        }
    )

    data: list[PresetSummary]
    count: int


class LoadPresetRow(BaseModel):
    """One named load at one speed; between speeds the numbers are interpolated."""

    model_config = ConfigDict(
        json_schema_extra=lambda s, c: _example(s, lambda: load_preset_rows()[0].model_dump())
    )

    load: str
    speed_rpm: float
    intake_pressure_bar: float
    start_deg_atdc: float
    duration_deg: float
    peak_bar: float | None = None
    imep_bar: float | None = None


class DefaultRow(BaseModel):
    """An input the paper does not give, its default and the reason for it."""

    model_config = ConfigDict(
        json_schema_extra=lambda s, c: _example(s, lambda: default_rows()[0].model_dump())
    )

    path: str
    value: str
    source: str


class PresetDetail(BaseModel):
    """A built-in engine (usable as ``engine`` in a case), the load presets, the defaults."""

    model_config = ConfigDict(
        json_schema_extra=lambda s, c: _example(
            s,
            lambda: {
                "name": DEFAULT_ENGINE,
                "engine": _preset_engine(),
                "load_presets": [r.model_dump() for r in load_preset_rows()[:1]],
                "defaults": [r.model_dump() for r in default_rows()[:1]],
            },
        )
    )

    name: str
    engine: EngineSchema
    load_presets: list[LoadPresetRow]
    defaults: list[DefaultRow]


def load_preset_rows() -> list[LoadPresetRow]:
    rows = []
    for load, table in LOAD_PRESETS.items():
        for speed, lp in sorted(table.items()):
            target = getattr(lp, "target", None)
            rows.append(
                LoadPresetRow(
                    load=load,
                    speed_rpm=speed,
                    intake_pressure_bar=_clean(lp.intake_pressure * 1e-5),
                    start_deg_atdc=lp.start_deg,
                    duration_deg=lp.duration_deg,
                    peak_bar=_clean(target.peak_pressure * 1e-5)
                    if isinstance(target, PeakTarget)
                    else None,
                    imep_bar=_clean(target.imep * 1e-5) if isinstance(target, ImepTarget) else None,
                )
            )
    return rows


def default_rows() -> list[DefaultRow]:
    return [DefaultRow(path=d.path, value=d.value, source=d.source) for d in DEFAULTS]


def engine_description(engine: Engine) -> str:
    train = engine.crank_train
    n = engine.crankshaft.n_cylinders
    cc = n * train.piston_area * train.stroke * 1e6
    return (
        f"{n}-cylinder in-line, bore {train.bore * 1e3:g} x stroke {train.stroke * 1e3:g} mm, "
        f"rod {train.rod_length * 1e3:g} mm, {cc:.0f} cc"
    )


class HealthPublic(BaseModel):
    """Liveness and the load on the pool."""

    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {
                    "status": "ok",
                    "version": "0.1.0",
                    "solver_version": "0.1.0",
                    "workers": 2,
                    "queued": 0,
                    "running": 0,
                }
            ]
        }
    )

    status: Literal["ok"] = "ok"
    version: str
    solver_version: str
    workers: int
    queued: int
    running: int


class Problem(BaseModel):
    """RFC 9457 problem details; ``errors`` (422 only) is pydantic's list with ``loc``."""

    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {
                    "type": "/problems/validation-error",
                    "title": "Unprocessable Content",
                    "status": 422,
                    "detail": "body.crank_offset_mm: crank_offset_mm = 40.0 is outside its limit "
                    "(|Co| <= 27.6 mm): the big end would strike the cylinder liner's "
                    "lower edge",
                    "errors": [
                        {
                            "type": "input_limit",
                            "loc": ["body", "crank_offset_mm"],
                            "msg": "crank_offset_mm = 40.0 is outside its limit ...",
                            "input": 40.0,
                        }
                    ],
                }
            ]
        }
    )

    type: str = "about:blank"
    title: str
    status: int
    detail: str
    instance: str | None = None
    errors: list[dict[str, Any]] | None = None


def _example(schema: dict[str, Any], make: Any) -> None:
    """Fill ``examples`` from the live presets when the OpenAPI schema is built."""
    schema["examples"] = [make()]


# ---------------------------------------------------------------------------
# steady journal bearing (POST /v1/bearings/steady)


class SteadyBearingRequest(BaseModel):
    """A plain journal bearing at one speed, with its load or its eccentricity ratio."""

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra={
            "examples": [
                {
                    "diameter_mm": 50,
                    "length_mm": 18,
                    "radial_clearance_um": 25,
                    "viscosity_mPa_s": 10,
                    "speed_rpm": 3000,
                    "load_N": 5000,
                }
            ]
        },
    )

    diameter_mm: float = Field(gt=1, le=2000, description="Journal diameter [mm]")
    length_mm: float = Field(gt=0.1, le=2000, description="Bearing length [mm]")
    radial_clearance_um: float = Field(gt=0.5, le=2000, description="Radial clearance [um]")
    viscosity_mPa_s: float = Field(gt=0.01, le=1e5, description="Dynamic viscosity [mPa s]")
    speed_rpm: float = Field(gt=0, le=100000, description="Journal speed, shell still [rpm]")
    load_N: float | None = Field(None, gt=0, le=1e8, description="Applied load [N]")
    eccentricity_ratio: float | None = Field(
        None, gt=0, le=0.95, description="Eccentricity ratio e/c, instead of the load [-]"
    )
    n_circumferential: int = Field(120, ge=16, le=720, multiple_of=2, description="Grid nodes")
    n_axial: int = Field(24, ge=4, le=200, description="Grid nodes across the length")

    @model_validator(mode="after")
    def _load_or_eccentricity(self) -> Self:
        if (self.load_N is None) == (self.eccentricity_ratio is None):
            raise PydanticCustomError(
                "load_or_eccentricity", "give exactly one of load_N and eccentricity_ratio"
            )
        return self


class SteadyBearingPublic(BaseModel):
    """The steady operating point: Raimondi and Boyd's figures and the friction."""

    load_N: float
    eccentricity_ratio: float
    attitude_deg: float = Field(description="From the load line to the line of centres")
    sommerfeld: float = Field(description="(R/c)^2 mu N / P, N in rev/s, P = W/(L D)")
    min_film_um: float
    max_pressure_MPa: float
    friction_coefficient: float = Field(description="Friction force at the journal over load")
    friction_torque_Nm: float
    power_W: float
    side_flow_l_min: float
    solve_ms: float
