"""The answers of the routes other than sweeps: a case as shown, the presets, the oils,
health and the problem details."""

from __future__ import annotations

import logging
from datetime import datetime
from typing import Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    SerializeAsAny,
    ValidationError,
    ValidatorFunctionWrapHandler,
    field_validator,
)

from api.defaults import BEARINGS_DEFAULTS, DEFAULTS, RINGS_DEFAULTS, SKIRT_DEFAULTS
from api.schemas.engine import EngineSchema, _preset_engine
from api.schemas.summary import EXAMPLE as SUMMARY_EXAMPLE
from api.schemas.summary import CaseSummary, mismatch
from api.schemas.units import DEFAULT_ENGINE, _clean, _example
from solver.lubrication import oil as lube
from solver.params import Engine, ImepTarget, PeakTarget
from solver.presets import ENGINES, LOAD_PRESETS

log = logging.getLogger("desaxe.api")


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
                    "summary": SUMMARY_EXAMPLE,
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
    # SerializeAsAny: a stored summary that does not fit CaseSummary (an earlier
    # version's) is served as stored (the validator below keeps it a dict)
    summary: SerializeAsAny[CaseSummary] | None = Field(
        None, exclude_if=lambda v: v is None, description="Present when done"
    )
    warnings: list[str] = Field(
        default_factory=list,
        description="What looks like a mistake in a valid request (an offset under "
        "0.1 mm: given in metres?); empty when nothing does",
    )

    @field_validator("summary", mode="wrap")
    @classmethod
    def _stored_as_is(cls, value: Any, handler: ValidatorFunctionWrapHandler) -> Any:
        try:
            return handler(value)
        except ValidationError as exc:
            if not isinstance(value, dict):
                raise
            log.warning("a stored summary does not fit CaseSummary (%s); served as stored",
                        mismatch(exc))  # fmt: skip
            return value


SMALL_OFFSET_MM = 0.1
"""A crank offset this small but not zero is more likely metres than millimetres."""


def offset_warnings(offsets_mm: Any, field: str = "crank_offset_mm") -> list[str]:
    """A warning per offset in (0, 0.1) mm: 0.012 was probably meant as 0.012 m."""
    values = offsets_mm if isinstance(offsets_mm, list) else [offsets_mm]
    out = []
    for value in values:
        if isinstance(value, (int, float)) and 0 < abs(value) < SMALL_OFFSET_MM:
            out.append(
                f"{field} = {value:g} mm is under {SMALL_OFFSET_MM:g} mm: did you give metres? "
                f"{value:g} m would be {value * 1000:g} mm; the offset is in millimetres"
            )
    return out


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


class OilGradePublic(BaseModel):
    """An SAE grade preset of ``engine.oil``, as its datasheet gives it."""

    grade: str
    kinematic_viscosity_40C_mm2_s: float
    kinematic_viscosity_100C_mm2_s: float
    hths_mPa_s: float = Field(description="At 150 C and 10^6 1/s (ASTM D4683)")
    density_kg_m3: float
    density_temperature_C: float = Field(description="Temperature of the density figure")
    pressure_viscosity_1_GPa: float = Field(description="Barus coefficient (not a datasheet's)")
    source: str

    @classmethod
    def from_solver(cls, oil: lube.Oil) -> OilGradePublic:
        (_, nu40), (_, nu100) = oil.points
        return cls(
            grade=oil.name,
            kinematic_viscosity_40C_mm2_s=_clean(nu40 * 1e6),
            kinematic_viscosity_100C_mm2_s=_clean(nu100 * 1e6),
            hths_mPa_s=_clean((oil.hths or 0.0) * 1e3),
            density_kg_m3=_clean(oil.density),
            density_temperature_C=_clean(oil.density_temperature - lube.CELSIUS),
            pressure_viscosity_1_GPa=_clean(oil.pressure_viscosity * 1e9),
            source=oil.source,
        )


class OilList(BaseModel):
    """The SAE grades ``engine.oil`` takes by name."""

    data: list[OilGradePublic]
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
    """Every default with its source: the crank train's, then the skirt's, the rings' and
    the bearings' (paths are the solver's names; the engine object has the API's)."""
    rows = (*DEFAULTS, *SKIRT_DEFAULTS, *RINGS_DEFAULTS, *BEARINGS_DEFAULTS)
    return [DefaultRow(path=d.path, value=d.value, source=d.source) for d in rows]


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
                    "solves": 12,
                    "instance": "3f1c0e9a8b7d4c2e9f0a1b2c3d4e5f60",
                }
            ]
        }
    )

    status: Literal["ok", "starting", "degraded"] = Field(
        default="ok",
        description="`starting` (with HTTP 503) until every worker process is warm; "
        "`degraded` (with HTTP 503) when the pool, its events or the store fail",
    )
    reasons: list[str] = Field(
        default_factory=list, description="Why the status is degraded (pool, events, store)"
    )
    version: str
    solver_version: str
    workers: int
    queued: int
    running: int
    solves: int = Field(description="Solves this process has started since it started")
    instance: str = Field(description="This API process's id (the owner of the jobs it runs)")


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
