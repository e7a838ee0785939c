"""The operating point: speed, the load (a preset, a peak, IMEP or fuel target, or a
measured trace), combustion overrides and the oil's temperatures."""

from __future__ import annotations

import dataclasses
import math
from typing import Annotated, Any, Literal, Self

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    model_serializer,
    model_validator,
)
from pydantic_core import PydanticCustomError

from api.export import CASE_FIELDS, api_error
from api.schemas.units import SI, _clean, _example, _si_of, _validation_error
from api.traces import convention_mistake
from solver.crank_train.pressure import measured_spline
from solver.lubrication import oil as lube
from solver.params import (
    Combustion,
    FuelEnergy,
    ImepTarget,
    InputError,
    MeasuredPressure,
    OperatingPoint,
    PeakTarget,
    PressureSource,
    SyntheticPressure,
)
from solver.presets import LOAD_PRESETS, load_preset

MAX_TRACE_POINTS = 20_000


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

    @model_validator(mode="before")
    @classmethod
    def _convention(cls, data: Any) -> Any:
        """One error with the fix for an array in another convention (-360..360, several
        cycles), not one per angle."""
        angles = data.get("crank_deg") if isinstance(data, dict) else None
        if isinstance(angles, list) and all(
            isinstance(a, (int, float)) and not isinstance(a, bool) and math.isfinite(a)
            for a in angles
        ):
            mistake = convention_mistake(angles)
            if mistake is not None:
                raise _validation_error(("crank_deg",), "trace_convention", mistake, None)
        return data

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
            loc, msg, value = api_error(exc, CASE_FIELDS, ("operating_point", "load", "trace"))
            raise _validation_error(loc, "input_limit", msg, value) from None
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
    oil_temperature_C: float | None = Field(
        None,
        ge=-40,
        le=200,
        exclude_if=lambda v: v is None,
        description="Oil feed (gallery) and sump temperature [C], with engine.oil; default "
        f"{lube.OIL_TEMPERATURE - lube.CELSIUS:g} C",
    )
    liner_temperature_C: float | None = Field(
        None,
        ge=-40,
        le=240,
        exclude_if=lambda v: v is None,
        description="One liner temperature along the whole stroke [C]; or the two below",
    )
    liner_temperature_top_C: float | None = Field(
        None,
        ge=-40,
        le=240,
        exclude_if=lambda v: v is None,
        description="Liner at the top ring's TDC position [C], linear to the bottom one; "
        f"default the oil's + {lube.LINER_TOP_RISE:g} K",
    )
    liner_temperature_bottom_C: float | None = Field(
        None,
        ge=-40,
        le=240,
        exclude_if=lambda v: v is None,
        description="Liner at the top ring's BDC position [C]; default the oil's + "
        f"{lube.LINER_BOTTOM_RISE:g} K",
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

    def temperature_fields(self) -> list[str]:
        """The temperature fields given."""
        return [n for n in TEMPERATURE_FIELDS if getattr(self, n) is not None]

    def fill_temperatures(self) -> None:
        """The canonical temperatures for an engine with an oil: the defaults for those
        not given, one liner temperature as its top and bottom."""
        if self.oil_temperature_C is None:
            self.oil_temperature_C = _clean(lube.OIL_TEMPERATURE - lube.CELSIUS)
        if self.liner_temperature_C is not None:
            if self.liner_temperature_top_C is not None or (
                self.liner_temperature_bottom_C is not None
            ):
                raise _validation_error(
                    ("operating_point", "liner_temperature_C"),
                    "liner_temperature",
                    "give liner_temperature_C or liner_temperature_top_C/_bottom_C, not both",
                    self.liner_temperature_C,
                )
            self.liner_temperature_top_C = self.liner_temperature_C
            self.liner_temperature_bottom_C = self.liner_temperature_C
            self.liner_temperature_C = None
        if self.liner_temperature_top_C is None:
            self.liner_temperature_top_C = _clean(self.oil_temperature_C + lube.LINER_TOP_RISE)
        if self.liner_temperature_bottom_C is None:
            self.liner_temperature_bottom_C = _clean(
                self.oil_temperature_C + lube.LINER_BOTTOM_RISE
            )

    def to_solver(self) -> OperatingPoint:
        temps = None
        if self.oil_temperature_C is not None:
            c0 = lube.CELSIUS
            top = self.liner_temperature_top_C
            bottom = self.liner_temperature_bottom_C
            temps = lube.Temperatures(
                self.oil_temperature_C + c0,
                (top if top is not None else self.oil_temperature_C + lube.LINER_TOP_RISE) + c0,
                (bottom if bottom is not None else self.oil_temperature_C + lube.LINER_BOTTOM_RISE)
                + c0,
            )
        return OperatingPoint(
            speed=self.speed_rpm * math.pi / 30.0,
            pressure=self.load.to_solver(self.speed_rpm, self.combustion),
            temperatures=temps,
        )


TEMPERATURE_FIELDS = (
    "oil_temperature_C",
    "liner_temperature_C",
    "liner_temperature_top_C",
    "liner_temperature_bottom_C",
)
"""The operating point's temperatures: read by the contacts that take ``engine.oil``."""
