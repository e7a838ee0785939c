"""Request and response models of ``/v1/sweeps`` and ``/v1/optimize`` (README,
"Sweeps, duty-cycle optimisation, plots and events").

A sweep is a grid of ordinary cases: ``base`` (a case without its operating point and
crank offset) at every operating point and every offset. Each cell is built as a
:class:`~api.schemas.CaseCreate`, so it has the same id, and shares the same cache
entry, as the same case posted to ``/v1/cases``. The sweep's own id hashes the resolved
sweep request (presets expanded, offsets sorted) and the solver version, so equal
sweeps coalesce like equal cases.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from datetime import datetime
from typing import Annotated, Any, Literal, Self

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator
from pydantic_core import InitErrorDetails, PydanticCustomError

import solver
from api.schemas.case import CaseCreate, OptionsSchema
from api.schemas.engine import EngineInput, oil_takes_over
from api.schemas.oil import OilGrade
from api.schemas.operating_point import LoadSpec, OperatingPointSchema
from api.schemas.paths import describe_input_error
from api.schemas.responses import CaseStatus
from api.schemas.summary import Fmep, PowerLoss
from api.schemas.units import DEFAULT_ENGINE
from solver.crank_train.kinematics import crank_geometry
from solver.crank_train.pressure import cylinder_pressure
from solver.crank_train.state import crank_angles
from solver.params import ImepTarget, InputError, SyntheticPressure

MAX_SWEEP_CELLS = 400
"""Cases in one sweep: the paper's grid is 56; 400 keeps a sweep under the queue limit."""
MAX_DUTY_POINTS = 20
"""Operating points of one duty cycle; every evaluation solves each of them."""
XATOL_MM = 0.25
"""Default absolute tolerance of the refined optimum [mm]."""
MAX_EVALUATIONS = 12
"""Default bound on the refinement's evaluations (per operating point in a sweep)."""

Objective = Literal["skirt", "rings", "bearings", "total"]
CompareAt = Literal["equal_imep", "as_given"]
SweepStatus = Literal["queued", "running", "done", "failed", "cancelled"]

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)


def _error(loc: tuple[str | int, ...], kind: str, msg: str, value: Any) -> ValidationError:
    error = PydanticCustomError(kind, msg.replace("{", "{{").replace("}", "}}"))
    return ValidationError.from_exception_data(
        "SweepCreate", [InitErrorDetails(type=error, loc=loc, input=value)]
    )


def _canonical(value: Any) -> Any:
    """Floats to 12 significant digits, so 0.1 + 0.2 and 0.3 hash alike."""
    if isinstance(value, float):
        return float(f"{value:.12g}") + 0.0  # -0.0 and 0.0 alike
    if isinstance(value, dict):
        return {k: _canonical(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_canonical(v) for v in value]
    return value


def _hash(kind: str, model: BaseModel) -> str:
    data = model.model_dump(mode="json")
    data["base"]["engine"].pop("name", None)  # a label, as in CaseCreate.case_id
    text = json.dumps(_canonical(data), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(f"{kind}\n{text}\nsolver {solver.SOLVER_VERSION}".encode()).hexdigest()[
        :32
    ]


# ---------------------------------------------------------------------------
# requests


class SweepBase(BaseModel):
    """What every cell shares: a case without ``operating_point`` and ``crank_offset_mm``."""

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra={
            "examples": [
                {
                    "engine": DEFAULT_ENGINE,
                    "options": {"components": ["bearings"], "bearing_method": "mobility"},
                }
            ]
        },
    )

    engine: EngineInput
    options: OptionsSchema = Field(default_factory=lambda: OptionsSchema.model_validate({}))

    @model_validator(mode="before")
    @classmethod
    def _no_cell_fields(cls, data: Any) -> Any:
        if isinstance(data, dict):
            for key, source in (
                ("crank_offset_mm", "crank_offsets_mm"),
                ("operating_point", "operating_points"),
            ):
                if key in data:
                    raise PydanticCustomError(
                        "sweep_base",
                        "base.{key} does not belong in the base: each cell takes it from {source}",
                        {"key": key, "source": source},
                    )
        return data

    def case(
        self,
        point: OperatingPointSchema,
        crank_offset_mm: float,
        components: list[str] | None = None,
        compare_at: CompareAt = "as_given",
        grade: str | None = None,
    ) -> CaseCreate:
        """The cell at one operating point and offset, as an ordinary case (with other
        ``components`` if given: ``[]`` is the crank train alone; with ``grade`` that
        SAE grade as the engine's oil, the contacts' fixed viscosities making way for
        it when the base has no oil). With ``compare_at="equal_imep"`` an offset other
        than 0 holds the IMEP the point's load gives at 0 mm (:meth:`held_at_zero`)
        instead of its own target."""
        options = self.options.model_dump(mode="json")
        if components is not None:
            options["components"] = components
        engine = self.engine.model_dump(mode="json")
        if grade is not None:
            if engine.get("oil") is None:
                oil_takes_over(engine)
            engine["oil"] = {"grade": grade}
        op = point.model_dump(mode="json", exclude={"weight"})
        if compare_at == "equal_imep" and crank_offset_mm != 0.0:
            op = self.held_at_zero(op, engine)
        return CaseCreate.model_validate(
            {
                "engine": engine,
                "operating_point": op,
                "crank_offset_mm": crank_offset_mm,
                "options": options,
            }
        )

    def held_at_zero(self, op: dict[str, Any], engine: dict[str, Any]) -> dict[str, Any]:
        """The operating point ``op`` with its load's target replaced by the IMEP that
        load gives at 0 mm, so that offsets are compared at equal work: a peak-held
        full load loses about 2 % of its IMEP from 0 to 25 mm, the size of the
        full-load skirt savings (issue 15). Loads that hold an IMEP already (``part``,
        ``imep_bar``) and measured traces are returned as they are. ``engine`` is the
        cell's engine (API form, its oil included)."""
        load = op["load"]
        if isinstance(load, dict) and ("imep_bar" in load or "trace" in load):
            return op
        zero = CaseCreate.model_validate(
            {
                "engine": engine,
                "operating_point": op,
                "crank_offset_mm": 0.0,
                "options": {**self.options.model_dump(mode="json"), "components": []},
            }
        )
        case = zero.to_case()
        if isinstance(case.operating_point.pressure, SyntheticPressure) and isinstance(
            case.operating_point.pressure.target, ImepTarget
        ):
            return op
        try:
            geom = crank_geometry(case.engine.crank_train, 0.0)
            theta = np.radians(crank_angles(case.options.crank_step_deg))
            trace = cylinder_pressure(case.operating_point.pressure, geom, theta)
        except InputError:
            # the load cannot be met at 0 mm: the 0 mm cell fails with the reason when
            # solved; the others are left as given and say the same
            return op
        held = {"imep_bar": float(f"{trace.info['imep'] * 1e-5:.6g}")}
        try:  # within the IMEP a load may ask for; else as given (it fails at 0 mm too)
            LoadSpec.model_validate(held)
        except ValidationError:
            return op
        return {**op, "load": held}

    def check_points(
        self,
        points: list[tuple[OperatingPointSchema, str | None]],
        crank_offset_mm: float,
        per: int = 1,
    ) -> None:
        """422 unless the base makes a valid case at every ``(operating point, grade)``
        (at ``crank_offset_mm``, the load as given): the checks across sections that
        :class:`CaseCreate` makes (a bearing clearance against its diameter, ...) are
        errors of the request, located in ``base`` or ``operating_points[j]`` (``per``
        consecutive points expand one point of the request, :func:`expand_points`)."""
        for k, (point, grade) in enumerate(points):
            j = k // per
            try:
                self.case(point, crank_offset_mm, grade=grade)
            except ValidationError as exc:
                details = []
                for err in exc.errors():
                    loc = tuple(err["loc"])
                    if loc[:1] == ("operating_point",):
                        loc = ("operating_points", j, *loc[1:])
                    elif loc[:1] != ("crank_offset_mm",):
                        loc = ("base", *loc)
                    msg = err["msg"].replace("{", "{{").replace("}", "}}")
                    details.append(
                        InitErrorDetails(
                            type=PydanticCustomError(err["type"], msg),
                            loc=loc,
                            input=err.get("input"),
                        )
                    )
                raise ValidationError.from_exception_data("SweepCreate", details) from None

    def check_offset(self, loc: tuple[str | int, ...], crank_offset_mm: float) -> None:
        """422 at ``loc`` unless the crank turns and the big end clears the liner there
        (``solver.crank_train.kinematics.max_crank_offset``)."""
        try:
            crank_geometry(self.engine.crank_train.to_solver(), crank_offset_mm * 1e-3)
        except InputError as exc:
            name = ".".join(str(p) for p in loc[:-1]) + f"[{loc[-1]}]"
            _, msg, _ = describe_input_error(exc)
            raise _error(loc, "input_limit", f"{name}: {msg}", crank_offset_mm) from None

    def check_objective(self, objective: Objective | None) -> None:
        solved = self.options.components
        if objective is None:
            return
        if objective == "total" and not solved:
            raise _error(
                ("objective",),
                "objective",
                "objective 'total' needs at least one component in base.options.components",
                objective,
            )
        if objective != "total" and objective not in solved:
            raise _error(
                ("objective",),
                "objective",
                f"objective {objective!r} needs {objective!r} in base.options.components "
                f"(it holds {solved}); add it or choose another objective",
                objective,
            )


def expand_points(
    points: list[dict[str, Any]],
    grades: Sequence[str] | None,
    temperatures: Sequence[float] | None,
) -> list[tuple[dict[str, Any], str | None]]:
    """The sweep's points in row order: each operating point at each oil grade, at each
    oil temperature (the axes given), as ``(point, grade)``; a point of the temperature
    axis carries it as its ``oil_temperature_C``."""
    grade_axis: list[str | None] = [*grades] if grades else [None]
    temperature_axis: list[float | None] = [*temperatures] if temperatures else [None]
    out: list[tuple[dict[str, Any], str | None]] = []
    for point in points:
        for grade in grade_axis:
            for t in temperature_axis:
                p = dict(point)
                if t is not None:
                    p["oil_temperature_C"] = t
                out.append((p, grade))
    return out


def _no_duplicate_points(points: list[Any]) -> None:
    seen: dict[str, int] = {}
    for j, point in enumerate(points):
        key = json.dumps(point.model_dump(mode="json", exclude={"weight"}), sort_keys=True)
        if key in seen:
            raise _error(
                ("operating_points", j),
                "duplicate",
                f"operating_points[{j}] repeats operating_points[{seen[key]}]",
                point.model_dump(mode="json"),
            )
        seen[key] = j


class SweepCreate(BaseModel):
    """A grid of cases: ``base`` at every operating point and crank offset."""

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra={
            "examples": [
                {
                    "base": {
                        "engine": DEFAULT_ENGINE,
                        "options": {"components": ["bearings"], "bearing_method": "mobility"},
                    },
                    "crank_offsets_mm": [0, 12],
                    "operating_points": [
                        {"speed_rpm": 2000, "load": "full"},
                        {"speed_rpm": 4000, "load": "part"},
                    ],
                    "objective": "bearings",
                }
            ]
        },
    )

    base: SweepBase
    crank_offsets_mm: list[Annotated[float, Field(ge=-100, le=100)]] = Field(
        min_length=1,
        max_length=MAX_SWEEP_CELLS,
        description="Crank offsets of the grid, 0 among them (the table's reference) [mm]; "
        "sorted ascending",
    )
    operating_points: list[OperatingPointSchema] = Field(
        min_length=1, max_length=MAX_SWEEP_CELLS, description="Speeds and loads of the grid"
    )
    oil_grades: list[OilGrade] | None = Field(
        None,
        min_length=1,
        max_length=10,
        exclude_if=lambda v: v is None,
        description="An axis: every operating point with each SAE grade as engine.oil (the "
        "base's fixed viscosities make way for it when the base has no oil)",
    )
    oil_temperatures_C: list[Annotated[float, Field(ge=-40, le=200)]] | None = Field(
        None,
        min_length=1,
        max_length=20,
        exclude_if=lambda v: v is None,
        description="An axis: every operating point at each oil temperature [C] (its "
        "oil_temperature_C; the liner's follow by their defaults unless the point gives "
        "them); needs an oil, in the base or oil_grades",
    )
    objective: Objective | None = Field(
        "skirt",
        description="Loss whose minimum over the offset is refined per operating point "
        "(power_loss_W key); null: rows and table only",
    )
    xatol_mm: float = Field(
        XATOL_MM, ge=0.01, le=5, description="Absolute tolerance of the refined optimum [mm]"
    )
    max_evaluations: int = Field(
        MAX_EVALUATIONS,
        ge=1,
        le=40,
        description="Cases the refinement may solve per operating point, beyond the grid",
    )
    compare_at: CompareAt = Field(
        "equal_imep",
        description="equal_imep: every offset of an operating point holds the IMEP its load "
        "gives at 0 mm (a peak-held full load would lose about 2 % of its work at 25 mm); "
        "as_given: each offset solves the load as given (full load holds its peak)",
    )

    @model_validator(mode="after")
    def _grid(self) -> Self:
        offsets = self.crank_offsets_mm
        for i, x in enumerate(offsets):
            if x in offsets[:i]:
                raise _error(
                    ("crank_offsets_mm", i),
                    "duplicate",
                    f"crank_offsets_mm[{i}] = {x} is given twice",
                    x,
                )
        if 0.0 not in offsets:
            raise _error(
                ("crank_offsets_mm",),
                "reference_offset",
                "crank_offsets_mm must include 0: the table's reduction rates are "
                "(L0 - L)/L0 against offset 0",
                offsets,
            )
        n_points = len(self.points())
        cells = len(offsets) * n_points
        if cells > MAX_SWEEP_CELLS:
            raise _error(
                ("operating_points",),
                "too_many_cells",
                f"the sweep has {len(offsets)} offsets x {n_points} "
                f"operating points = {cells} cells, over the limit of {MAX_SWEEP_CELLS}; "
                "split it",
                cells,
            )
        _no_duplicate_points(self.operating_points)
        self._oil_axes()
        for i, x in enumerate(offsets):
            self.base.check_offset(("crank_offsets_mm", i), x)
        per = len(self.oil_grades or [None]) * len(self.oil_temperatures_C or [None])
        self.base.check_points(self.points(), 0.0, per)
        self.base.check_objective(self.objective)
        self.crank_offsets_mm = sorted(offsets)
        return self

    def _oil_axes(self) -> None:
        for name in ("oil_grades", "oil_temperatures_C"):
            axis = getattr(self, name)
            if axis is not None:
                for i, v in enumerate(axis):
                    if v in axis[:i]:
                        raise _error((name, i), "duplicate", f"{name}[{i}] = {v} is given twice", v)
        if self.oil_temperatures_C is None:
            return
        if self.base.engine.oil is None and self.oil_grades is None:
            raise _error(
                ("oil_temperatures_C",),
                "oil_axis",
                "oil_temperatures_C needs an oil: base.engine.oil or oil_grades (without "
                "one every contact runs at its fixed viscosity)",
                self.oil_temperatures_C,
            )
        for j, point in enumerate(self.operating_points):
            if point.oil_temperature_C is not None:
                raise _error(
                    ("operating_points", j, "oil_temperature_C"),
                    "oil_axis",
                    f"operating_points[{j}] gives oil_temperature_C and the sweep varies it "
                    "(oil_temperatures_C); leave one out",
                    point.oil_temperature_C,
                )

    def points(self) -> list[tuple[OperatingPointSchema, str | None]]:
        """The grid's points in row order, ``(operating point, grade)``
        (:func:`expand_points`)."""
        dumps = [p.model_dump(mode="json") for p in self.operating_points]
        return [
            (OperatingPointSchema.model_validate(p), g)
            for p, g in expand_points(dumps, self.oil_grades, self.oil_temperatures_C)
        ]

    def sweep_id(self) -> str:
        """Hash of the resolved sweep and the solver version: equal sweeps, one id."""
        return _hash("sweep", self)

    def cells(self) -> list[tuple[int, float, CaseCreate]]:
        """``(point index, offset, case)`` in row order (:meth:`points`)."""
        return [
            (j, x, self.base.case(point, x, compare_at=self.compare_at, grade=grade))
            for j, (point, grade) in enumerate(self.points())
            for x in self.crank_offsets_mm
        ]


class DutyPoint(OperatingPointSchema):
    """An operating point of a duty cycle with its share of the time."""

    weight: float = Field(
        1.0,
        gt=0,
        le=1e9,
        description="Share of the time spent here [-]; any scale, the shares are normalised",
    )


class OptimizeCreate(BaseModel):
    """The best single crank offset for a weighted set of operating points."""

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra={
            "examples": [
                {
                    "base": {
                        "engine": DEFAULT_ENGINE,
                        "options": {"components": ["bearings"], "bearing_method": "mobility"},
                    },
                    "operating_points": [
                        {"speed_rpm": 2000, "load": "part", "weight": 3},
                        {"speed_rpm": 4000, "load": "part", "weight": 1},
                    ],
                    "weights": "time",
                    "objective": "bearings",
                    "bounds_mm": [0, 25],
                }
            ]
        },
    )

    base: SweepBase
    operating_points: list[DutyPoint] = Field(min_length=1, max_length=MAX_DUTY_POINTS)
    weights: Literal["time", "fuel"] = Field(
        "time",
        description="time: shares are the weights; fuel: weight x fuel rate, the rate as "
        "speed x fuel energy per cycle (summary.pressure.fuel_energy_J of the crank train "
        "at the reference offset), or speed x IMEP where a load has no fuel figure",
    )
    objective: Objective = Field("total", description="power_loss_W key to minimise")
    compare_at: CompareAt = Field(
        "equal_imep",
        description="equal_imep: every offset holds the IMEP each point's load gives at 0 mm; "
        "as_given: each offset solves the load as given",
    )
    bounds_mm: tuple[float, float] = Field(
        (0.0, 25.0), description="Search interval of the crank offset [mm]"
    )
    grid_points: int = Field(
        6, ge=2, le=26, description="Evenly spaced offsets solved before the refinement"
    )
    xatol_mm: float = Field(
        XATOL_MM, ge=0.01, le=5, description="Absolute tolerance of the optimum [mm]"
    )
    max_evaluations: int = Field(
        MAX_EVALUATIONS, ge=1, le=40, description="Offsets the refinement may evaluate"
    )

    @model_validator(mode="after")
    def _checks(self) -> Self:
        lo, hi = self.bounds_mm
        if not lo < hi:
            raise _error(
                ("bounds_mm",),
                "bounds_order",
                f"bounds_mm = [{lo}, {hi}] must be increasing",
                list(self.bounds_mm),
            )
        for i, x in enumerate(self.bounds_mm):
            self.base.check_offset(("bounds_mm", i), x)
        _no_duplicate_points(self.operating_points)
        self.base.check_points([(p, None) for p in self.operating_points], self.bounds_mm[0])
        self.base.check_objective(self.objective)
        return self

    def optimize_id(self) -> str:
        return _hash("optimize", self)

    @property
    def reference_offset_mm(self) -> float:
        """Offset of the crank-train cases that give the fuel shares: 0 if in bounds."""
        lo, hi = self.bounds_mm
        return 0.0 if lo <= 0.0 <= hi else lo


# ---------------------------------------------------------------------------
# responses

LoadOut = str | dict[str, Any]


class SweepRow(BaseModel):
    """One cell: its case and the figures of its summary (absent until it is done)."""

    case_id: str
    status: CaseStatus
    error: str | None = Field(None, exclude_if=lambda v: v is None)
    speed_rpm: float
    load: LoadOut = Field(description="As requested")
    load_label: str
    oil_grade: str | None = Field(None, exclude_if=lambda v: v is None)
    oil_temperature_C: float | None = Field(None, exclude_if=lambda v: v is None)
    crank_offset_mm: float
    power_loss_W: PowerLoss | None = Field(None, description="The cell's, when done")
    fmep_kPa: Fmep | None = Field(None, description="The cell's, when done")
    side_force_mean_abs_N: float | None = Field(
        None, description="Cycle mean of the side force's magnitude [N]"
    )
    bearings_mean_friction_torque_Nm: float | None = Field(
        None,
        description="Cycle-mean friction torque of the crankshaft system: the con-rod "
        "bearing plus every main [N m]",
    )
    slap_energy_J: float | None = Field(
        None, description="Energy of the skirt's lateral impacts per cycle [J]"
    )


class TableCell(BaseModel):
    crank_offset_mm: float
    reduction_pct: dict[str, float | None] = Field(
        description="(L0 - L)/L0 x 100 per power_loss_W key; positive: less loss than at 0 mm"
    )


class TableRow(BaseModel):
    """The paper's Table 3 for one operating point."""

    speed_rpm: float
    load: LoadOut
    load_label: str
    oil_grade: str | None = Field(None, exclude_if=lambda v: v is None)
    oil_temperature_C: float | None = Field(None, exclude_if=lambda v: v is None)
    loss_at_zero_W: PowerLoss = Field(description="The 0 mm cell's losses, the reference")
    cells: list[TableCell]


class Evaluation(BaseModel):
    crank_offset_mm: float
    loss_W: float
    case_id: str


class OptimumRow(BaseModel):
    """The offset minimising the objective at one operating point, refined off the grid."""

    speed_rpm: float
    load: LoadOut
    load_label: str
    oil_grade: str | None = Field(None, exclude_if=lambda v: v is None)
    oil_temperature_C: float | None = Field(None, exclude_if=lambda v: v is None)
    objective: Objective
    crank_offset_mm: float
    loss_W: float
    case_id: str
    reduction_pct: float | None = Field(description="Against the 0 mm cell [%]")
    best_grid_offset_mm: float
    best_grid_loss_W: float
    bracket_mm: list[float] | None = Field(
        description="Grid neighbours of the best cell, searched between; null: not refined"
    )
    converged: bool = Field(description="The search met xatol_mm within max_evaluations")
    search_error: str | None = Field(
        None,
        exclude_if=lambda v: v is None,
        description="A case of the search that failed (a solver that did not converge "
        "there): the search stopped and the optimum is the best found before it",
    )
    evaluations: list[Evaluation] = Field(description="The search's own cases, by offset")


class SweepPublic(BaseModel):
    """A sweep: status and progress; rows when finished (or cancelled); table and
    optimum when done."""

    id: str = Field(description="Hash of the resolved sweep request and the solver version")
    status: SweepStatus
    progress: float = Field(
        ge=0,
        le=1,
        description="Solved cells (a running cell by its own progress) plus refined "
        "operating points, over the cells plus the operating points to refine [-]",
    )
    created_at: datetime
    finished_at: datetime | None = None
    error: str | None = None
    cells: int
    request: dict[str, Any] = Field(description="The resolved request: presets expanded")
    estimated_solves: int = Field(
        0, description="Cases the sweep may solve at most: its cells and its search"
    )
    estimated_cost: float = Field(
        0.0,
        description="What it books, in solve units (about a solver-second each; "
        "bounded by DESAXE_MAX_REQUEST_COST, booked on the key against DESAXE_MAX_KEY_COST)",
    )
    rows: list[SweepRow] | None = Field(None, exclude_if=lambda v: v is None)
    table: list[TableRow] | None = Field(None, exclude_if=lambda v: v is None)
    optimum: list[OptimumRow] | None = Field(None, exclude_if=lambda v: v is None)
    warnings: list[str] = Field(
        default_factory=list, description="Offsets under 0.1 mm: given in metres?"
    )


class PointLoss(BaseModel):
    """One operating point of the duty cycle at the optimum."""

    speed_rpm: float
    load: LoadOut
    load_label: str
    weight: float
    share: float = Field(description="Normalised weight the loss enters with [-]")
    loss_W: float = Field(description="The objective's loss at the optimum [W]")
    power_loss_W: PowerLoss
    case_id: str


class DutyEvaluation(BaseModel):
    crank_offset_mm: float
    loss_W: float = Field(description="Share-weighted loss over the operating points [W]")
    per_point_loss_W: list[float]


class OptimizePublic(BaseModel):
    """A duty-cycle optimisation: status and progress; the optimum when done."""

    id: str
    status: SweepStatus
    progress: float = Field(ge=0, le=1)
    created_at: datetime
    finished_at: datetime | None = None
    error: str | None = None
    request: dict[str, Any]
    estimated_solves: int = Field(
        0, description="Cases the optimisation may solve at most: grid, search, fuel shares"
    )
    estimated_cost: float = Field(
        0.0,
        description="What it books, in solve units (about a solver-second each; "
        "bounded by DESAXE_MAX_REQUEST_COST, booked on the key against DESAXE_MAX_KEY_COST)",
    )
    optimum_mm: float | None = Field(None, exclude_if=lambda v: v is None)
    loss_W: float | None = Field(
        None, exclude_if=lambda v: v is None, description="Share-weighted loss at the optimum"
    )
    share_basis: str | None = Field(
        None,
        exclude_if=lambda v: v is None,
        description="time, fuel_energy_J or imep_bar: what the shares weigh",
    )
    converged: bool | None = Field(None, exclude_if=lambda v: v is None)
    search_error: str | None = Field(
        None,
        exclude_if=lambda v: v is None,
        description="A case of the search that failed: the search stopped there",
    )
    bracket_mm: list[float] | None = Field(None, exclude_if=lambda v: v is None)
    per_point: list[PointLoss] | None = Field(None, exclude_if=lambda v: v is None)
    evaluations: list[DutyEvaluation] | None = Field(None, exclude_if=lambda v: v is None)
