"""A case: the engine, the operating point, the offset and the options, and its cache
key (:meth:`CaseCreate.case_id` hashes the *resolved* request: presets expanded to full
engine objects and every default filled in)."""

from __future__ import annotations

import hashlib
import json
from typing import Any, Literal, Self

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    field_validator,
    model_validator,
)

import solver
from api.schemas.engine import EngineInput
from api.schemas.operating_point import OperatingPointSchema
from api.schemas.paths import input_validation_error
from api.schemas.units import DEFAULT_ENGINE, _clean, _limit_error
from solver.crank_train.kinematics import crank_geometry
from solver.crank_train.state import crank_angles
from solver.params import (
    KNOWN_COMPONENTS,
    Case,
    Component,
    InputError,
    Options,
)

MIN_STEP_WITH_COMPONENTS_DEG = 0.25
"""Finest crank step with a lubricated component. A full case on the defaults takes
about 1 s at 1 deg (Reynolds skirt 0.6-0.7 s, FD bearings 0.2 s; 2-core machine) and
grows linearly with the steps, so 0.25 deg bounds it near 4 s, and near 10 s on a
loaded machine. Slower options (the mass-conserving skirt, 26-43 s at 1 deg alone) are
bounded by the solve timeout instead: a case estimated past it is refused before it is
queued (``api.budget.TooLong``)."""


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
        description="Crank-angle step; must divide the firing interval 720/n [deg]; "
        f"at least {MIN_STEP_WITH_COMPONENTS_DEG} deg with any lubricated component",
    )
    components: list[Component] = Field(
        default_factory=lambda: list(KNOWN_COMPONENTS),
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

    @model_validator(mode="after")
    def _bounded_work(self) -> Self:
        if self.components and self.crank_step_deg < MIN_STEP_WITH_COMPONENTS_DEG:
            raise _limit_error(
                ("crank_step_deg",),
                self.crank_step_deg,
                f">= {MIN_STEP_WITH_COMPONENTS_DEG} deg with {', '.join(self.components)}",
                "a finer step multiplies a lubricated solve of 1-100 s at 1 deg; "
                "finer steps are for the crank train alone (components [])",
            )
        return self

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
        self.engine.check_components(self.options.components)
        self._oil_temperatures()
        return self

    def _oil_temperatures(self) -> None:
        """Temperatures only with an oil (the fixed viscosities take none), and then all
        of them, the defaults filled in: they are part of the cache key."""
        op = self.operating_point
        given = op.temperature_fields()
        if self.engine.oil is None:
            if given:
                raise _limit_error(
                    ("operating_point", given[0]),
                    getattr(op, given[0]),
                    "given with engine.oil",
                    "without an oil every contact runs at its fixed viscosity, which no "
                    "temperature changes; add engine.oil (a grade or a user oil)",
                )
            return
        op.fill_temperatures()  # within lube.Temperatures' range by the fields' limits

    def to_case(self) -> Case:
        return Case(
            engine=self.engine.to_solver(self.options.components),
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
        return _clean(value, 12) + 0.0  # + 0.0: -0.0 and 0.0 are one case
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_rounded(v) for v in value]
    return value
