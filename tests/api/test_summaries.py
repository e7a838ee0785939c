"""The typed summary (issue 17): ``CaseSummary`` reads what the solver writes without
changing a number or a key, ``/docs`` gives every number of it a unit, the study maths
reads its fields, and a summary stored by an earlier version is still served."""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Any

import pytest

from api import export
from api.schemas import CaseCreate
from api.schemas.summary import CaseSummary
from api.sweeps import bearings_torque, objective_loss
from db.store import Store
from solver import SOLVER_VERSION, run_case
from tests.api.conftest import idle_app, serving
from tests.conftest import case_body

pytestmark = pytest.mark.anyio

BEARINGS_ON_OIL = case_body(
    engine={"preset": "paper-l4-1.5", "oil": {"grade": "5W-30"}},
    options={"crank_step_deg": 5, "components": ["bearings"], "bearing_method": "mobility"},
)

OLD_SUMMARY: dict[str, Any] = {
    "geometry": {
        "rod_length_mm": 131.6,
        "crank_radius_mm": 41.56,
        "stroke_mm": 83.5,
        "displacement_cc": 373.8,
        "compression_ratio": 10.0,
        "crank_offset_mm": 12.0,
        "pin_offset_mm": 0.0,
        "tdc_deg": 3.97,
        "bdc_deg": 187.66,
    },
    "side_force": {"max_thrust_N": 1987.2, "max_antithrust_N": 838.4, "mean_abs_N": 355.2},
    "bearings": {
        "conrod": {"max_load_kN": 17.9, "mean_load_kN": 2.84, "mean_friction_torque_Nm": 0.15},
        "main1": {"max_load_kN": 9.03, "mean_load_kN": 1.36, "mean_friction_torque_Nm": 0.25},
    },
    "power_loss_W": {"bearings": 80.0, "total": 80.0},
    "fmep_kPa": {"bearings": 12.8, "total": 12.8},
    "pressure": {"peak_pressure_bar": 43.9, "peak_deg_atdc": 25.1, "imep_bar": 14.0},
    "components": ["bearings"],
    "components_unavailable": ["skirt", "rings"],
    "convergence": {"wall_s": 0.9, "bearings": {"cycles": 2, "residual": 1e-5}},
}
"""A summary as solver 0.3 stored it: no convergence cycles, no oil, no crankshaft
torque of its own, a field of the time (``legacy_figure``) added below."""


def _round_trip(summary: dict[str, Any]) -> tuple[str, str]:
    """The stored JSON and the JSON of the typed summary, keys sorted."""
    stored = json.loads(json.dumps(summary))
    typed = CaseSummary.model_validate(stored).model_dump(mode="json")
    return json.dumps(stored, sort_keys=True), json.dumps(typed, sort_keys=True)


@pytest.mark.parametrize(
    "body",
    [case_body(), BEARINGS_ON_OIL],
    ids=["crank-train", "bearings-on-oil"],
)
def test_the_typed_summary_is_the_solvers_to_the_digit(body: dict[str, Any]) -> None:
    summary = export.summary(run_case(CaseCreate.model_validate(body).to_case()))
    stored, typed = _round_trip(summary)
    assert typed == stored  # every key, every number, ints stay ints
    model = CaseSummary.model_validate(summary)
    assert not model.model_extra  # nothing of today's solver is left untyped


def test_an_old_summary_validates_and_keeps_what_it_had() -> None:
    old = dict(OLD_SUMMARY, legacy_figure={"unit": "W", "value": 1.0})
    stored, typed = _round_trip(old)
    assert typed == stored
    model = CaseSummary.model_validate(old)
    assert model.oil is None
    assert model.convergence.cycles is None
    # the crankshaft's torque from before it was a figure of its own: the bearings' sum
    assert bearings_torque(model) == pytest.approx(0.40)
    assert objective_loss(model, "bearings") == 80.0
    with pytest.raises(ValueError, match=r"no power_loss_W\.skirt"):
        objective_loss(model, "skirt")


def test_every_number_of_the_summary_has_its_unit_in_the_docs(tmp_path: Path) -> None:
    openapi = idle_app(tmp_path).openapi()
    schemas = openapi["components"]["schemas"]
    summary = schemas["CasePublic"]["properties"]["summary"]
    assert {"$ref": "#/components/schemas/CaseSummary"} in summary["anyOf"]
    seen: set[str] = set()
    undocumented: list[str] = []

    def walk(name: str) -> None:
        if name in seen:
            return
        seen.add(name)
        for field, prop in schemas[name].get("properties", {}).items():
            kinds = [prop, *prop.get("anyOf", []), prop.get("additionalProperties") or {}]
            for kind in kinds:
                ref = kind.get("$ref") or (kind.get("additionalProperties") or {}).get("$ref")
                if ref:
                    walk(ref.rsplit("/", 1)[-1])
            numeric = any(k.get("type") in ("number", "integer") for k in kinds)
            if numeric and "[" not in prop.get("description", ""):
                undocumented.append(f"{name}.{field}")

    walk("CaseSummary")
    assert {"GeometrySummary", "OilSummary", "BearingOil", "SkirtConvergence"} <= seen
    assert undocumented == []


async def test_summaries_of_earlier_versions_are_served_as_stored(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    """Two rows no solver of today writes: one that fits the model (solver 0.3's), one
    that does not (a shape of its own); both are answered 200 with what was stored."""
    url = f"sqlite:///{tmp_path / 'idle.db'}"
    store = Store(url)
    store.create_all()
    foreign = {"side_force": {"mean_abs_N": 1.5}, "losses": [1, 2]}
    for case_id, summary in [("old-fits", OLD_SUMMARY), ("old-foreign", foreign)]:
        store.queue_job(case_id, case_body(), "0.3.0", "a1")
        assert store.finish_job(case_id, "a1", summary, {"crank_deg": [0.0]})
    store.dispose()
    caplog.set_level(logging.WARNING, logger="desaxe")
    async with serving(idle_app(tmp_path)) as c:
        fits = await c.get("/v1/cases/old-fits")
        assert fits.status_code == 200, fits.text
        assert fits.json()["summary"] == OLD_SUMMARY
        assert not any("does not fit" in m for m in caplog.messages)
        odd = await c.get("/v1/cases/old-foreign")
        assert odd.status_code == 200, odd.text
        assert odd.json()["summary"] == foreign
    assert any("does not fit CaseSummary" in m for m in caplog.messages)
    assert SOLVER_VERSION != "0.3.0"
