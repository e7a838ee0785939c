"""The golden whole cases: their inputs, how they are solved, and what is recorded.

Each case is a request body of ``POST /v1/cases`` (engineering units, the public
contract), solved on the worker's own path: the API's ``CaseCreate`` validates it,
``to_case`` builds the solver's :class:`~solver.params.Case`, and
:func:`solver.case.run_case` solves it. What a golden file records is the summary a
client receives and a few of its series, in the API's names and units.

:func:`outputs` is the one place that turns a result into those names: when the export
moves (issue 17, "the solver speaks SI only"), only it changes and the JSON files stay.

Together the cases cover every component (skirt, rings, bearings), both load presets,
offsets of 0 and 12 mm, the bearings by FD and by mobility, and the engine's oil: a
coarse crank step (5 deg) keeps each of them to a few seconds.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import solver
from api import export
from api.schemas import CaseCreate
from solver.case import run_case

HERE = Path(__file__).resolve().parent

STEP_DEG = 5.0
"""The cases' crank step [deg]: divides the firing interval, 144 steps a cycle."""

COMPONENTS = ["skirt", "rings", "bearings"]


def _case(
    load: str, offset_mm: float, method: str, rpm: float = 2000.0, engine: Any = "paper-l4-1.5"
) -> dict[str, Any]:
    return {
        "engine": engine,
        "operating_point": {"speed_rpm": rpm, "load": load},
        "crank_offset_mm": offset_mm,
        "options": {
            "crank_step_deg": STEP_DEG,
            "components": COMPONENTS,
            "bearing_method": method,
        },
    }


CASES: dict[str, dict[str, Any]] = {
    "full_0mm_fd": _case("full", 0.0, "fd"),
    "full_12mm_mobility": _case("full", 12.0, "mobility"),
    "part_0mm_mobility": _case("part", 0.0, "mobility"),
    "part_12mm_fd": _case("part", 12.0, "fd"),
    "oil_5w30_full_12mm_mobility": _case(
        "full",
        12.0,
        "mobility",
        rpm=3000.0,
        engine={"preset": "paper-l4-1.5", "oil": {"grade": "5W-30"}},
    ),
}
"""Name (the file's stem) -> request body."""

SERIES = [
    "cylinder_pressure_bar",
    "side_force_N",
    "skirt_e_top_um",
    "skirt_friction_N",
    "ring1_min_film_um",
    "rings_power_W",
    "conrod_min_film_um",
    "bearings_friction_torque_Nm",
]
"""The series a golden file keeps (with ``crank_deg``): the gas load, the side force,
the skirt's motion and friction, the top ring's film, the pack's power, the con-rod
film and the bearings' torque."""


def outputs(inputs: dict[str, Any]) -> dict[str, Any]:
    """Solve a request body; ``{summary, series}`` in the API's names and units."""
    result = run_case(CaseCreate.model_validate(inputs).to_case())
    summary = export.summary(result)
    series = export.series(result, ["crank_deg", *SERIES])
    return {"summary": summary, "series": series}


def path(name: str) -> Path:
    return HERE / f"{name}.json"


def record(name: str) -> dict[str, Any]:
    """The golden file's content for one case, solved now (the wall times of
    ``convergence`` left out: they change with every run and are never compared)."""
    inputs = CASES[name]
    out = outputs(inputs)
    out["summary"]["convergence"] = _without_timings(out["summary"]["convergence"])
    return {"solver_version": solver.SOLVER_VERSION, "inputs": inputs, "outputs": out}


def _without_timings(tree: Any) -> Any:
    if isinstance(tree, dict):
        return {k: _without_timings(v) for k, v in tree.items() if not k.endswith("_s")}
    return tree


def load(name: str) -> dict[str, Any]:
    return json.loads(path(name).read_text())
