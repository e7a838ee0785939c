"""The engine's oil: an SAE grade preset or a user oil (two or three points, HTHS,
density, Barus coefficient)."""

from __future__ import annotations

import dataclasses
from typing import Any, Literal, Self, get_args

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    model_validator,
)

from api.export import CASE_FIELDS, api_error
from api.schemas.units import _STRICT, _limit_error, _validation_error
from solver.lubrication import oil as lube
from solver.params import InputError


class OilPointSchema(BaseModel):
    """One point of a user oil's viscosity-temperature line."""

    model_config = _STRICT

    temperature_C: float = Field(ge=-40, le=250, description="Temperature [C]")
    kinematic_viscosity_mm2_s: float = Field(
        gt=0.1, le=1e6, description="Kinematic viscosity (ASTM D445) [mm^2/s]"
    )


OilGrade = Literal["0W-20", "5W-30", "10W-30", "10W-40", "15W-40"]
assert set(get_args(OilGrade)) == set(lube.GRADES), "OilGrade must list solver's GRADES"


class OilSchema(BaseModel):
    """The oil every contact shares: an SAE grade (``GET /v1/oils``) or a user oil.

    A grade brings its datasheet; ``hths_mPa_s``, ``density_kg_m3`` and
    ``pressure_viscosity_1_GPa`` given beside it replace the grade's. A user oil gives
    two points (Walther, ASTM D341) or three (Vogel) and its density; without
    ``hths_mPa_s`` it does not shear-thin. With an oil, a contact's own
    ``viscosity_mPa_s`` left out (null) takes the oil's; a number keeps it fixed.
    """

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra={
            "examples": [
                {"grade": "5W-30"},
                {
                    "points": [
                        {"temperature_C": 40, "kinematic_viscosity_mm2_s": 64.0},
                        {"temperature_C": 100, "kinematic_viscosity_mm2_s": 10.6},
                    ],
                    "hths_mPa_s": 3.1,
                    "density_kg_m3": 860,
                    "pressure_viscosity_1_GPa": 15,
                },
            ]
        },
    )

    grade: OilGrade | None = Field(None, description="SAE J300 grade preset")
    points: list[OilPointSchema] | None = Field(
        None, min_length=2, max_length=3, description="User oil: two (Walther) or three "
        "(Vogel) viscosity-temperature points",
    )  # fmt: skip
    hths_mPa_s: float | None = Field(
        None, gt=0, le=100, description="HTHS viscosity at 150 C and 10^6 1/s [mPa s]"
    )
    density_kg_m3: float | None = Field(
        None, gt=500, lt=1500, description="Density at 15 C [kg/m^3]"
    )
    pressure_viscosity_1_GPa: float | None = Field(
        None, ge=0, le=100, description="Barus pressure-viscosity coefficient [1/GPa]"
    )

    @model_validator(mode="after")
    def _grade_or_points(self) -> Self:
        if (self.grade is None) == (self.points is None):
            raise _validation_error(
                ("grade",),
                "oil",
                "give a grade or points (a user oil), one of the two",
                self.grade,
            )
        if self.points is not None and self.density_kg_m3 is None:
            raise _limit_error(("density_kg_m3",), None, "given with points", "a user oil")
        try:
            self.to_solver()
        except InputError as exc:
            loc, msg, value = api_error(exc.within("engine"), CASE_FIELDS, ("engine", "oil"))
            raise _validation_error(loc, "input_limit", msg, value) from None
        return self

    def to_solver(self) -> lube.Oil:
        c0 = lube.CELSIUS
        if self.grade is not None:
            base = lube.grade(self.grade)
            changes: dict[str, Any] = {}
            if self.hths_mPa_s is not None:
                changes["hths"] = self.hths_mPa_s * 1e-3
            if self.density_kg_m3 is not None:
                changes["density"] = self.density_kg_m3
                changes["density_temperature"] = 15.0 + c0
            if self.pressure_viscosity_1_GPa is not None:
                changes["pressure_viscosity"] = self.pressure_viscosity_1_GPa * 1e-9
            return dataclasses.replace(base, **changes) if changes else base
        assert self.points is not None
        assert self.density_kg_m3 is not None
        alpha = self.pressure_viscosity_1_GPa
        return lube.Oil(
            name="user",
            points=tuple(
                (p.temperature_C + c0, p.kinematic_viscosity_mm2_s * 1e-6) for p in self.points
            ),
            density=self.density_kg_m3,
            hths=None if self.hths_mPa_s is None else self.hths_mPa_s * 1e-3,
            pressure_viscosity=lube.PRESSURE_VISCOSITY if alpha is None else alpha * 1e-9,
            source="user",
        )
