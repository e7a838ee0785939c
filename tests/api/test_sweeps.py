"""Sweeps and duty-cycle optimisation: the pure logic (rows, Table 3, the bounded search,
the shares), the HTTP path end to end, and a sweep read back after a restart.

The physical objective with a clear interior minimum that is cheap to brute-force is
the crankshaft bearings by the mobility method at 4000 rpm part load: the loss falls
with the offset to a minimum near 13 mm and rises again (by 0.15 W of 348 W over
0-25 mm, smooth to 1e-5 W). The search routine itself is also checked on analytic
functions, where the answer is exact.
"""

from __future__ import annotations

import asyncio
import math
from datetime import timedelta
from pathlib import Path
from types import SimpleNamespace
from typing import Any
from xml.etree import ElementTree

import httpx
import numpy as np
import pytest
from fastapi import FastAPI
from sqlalchemy import update
from sqlmodel import col

from api import export
from api.jobs import LocalExecutor
from api.main import create_app
from api.schemas import CaseCreate
from api.settings import Settings
from api.sweep_schemas import MAX_SWEEP_CELLS, SweepCreate
from api.sweeps import (
    Cell,
    EvaluationFailed,
    SweepManager,
    duty_shares,
    load_label,
    reduction_table,
    refine,
    snap,
    sweep_rows,
)
from db.models import Sweep, utcnow
from db.store import Store
from solver import SOLVER_VERSION, run_case
from solver.crank_train.kinematics import max_crank_offset
from solver.presets import ENGINES
from tests.api import faulty
from tests.api.conftest import poll, serving

pytestmark = pytest.mark.anyio

MOBILITY = {"components": ["bearings"], "bearing_method": "mobility"}
BASE = {"engine": "paper-l4-1.5", "options": MOBILITY}
HIGH_PART = {"speed_rpm": 4000, "load": "part"}
"""Where the bearings' loss has an interior minimum in the offset (near 13 mm)."""
LIMIT_MM = max_crank_offset(ENGINES["paper-l4-1.5"].crank_train) * 1e3


async def finished(
    client: httpx.AsyncClient, location: str, timeout_s: float = 240.0
) -> dict[str, Any]:
    """GET a sweep or optimisation until it is done or failed."""
    loop = asyncio.get_running_loop()
    deadline = loop.time() + timeout_s
    while True:
        r = await client.get(location)
        assert r.status_code == 200, r.text
        body: dict[str, Any] = r.json()
        if body["status"] in ("done", "failed"):
            return body
        assert loop.time() < deadline, f"{location} still {body['status']} after {timeout_s} s"
        await asyncio.sleep(0.05)


async def submitted(client: httpx.AsyncClient, path: str, body: dict[str, Any]) -> dict[str, Any]:
    r = await client.post(path, json=body)
    assert r.status_code in (200, 202), r.text
    result = await finished(client, r.headers["location"])
    assert result["status"] == "done", result
    return result


# ---------------------------------------------------------------------------
# the search on analytic functions


def test_refine_finds_an_interior_minimum_to_xatol() -> None:
    xs = [0.0, 5.0, 9.0, 12.0, 15.0, 20.0, 25.0]
    calls: list[float] = []

    def f(x: float) -> float:
        calls.append(x)
        return (x - 7.3) ** 2 + 40.0

    ref = refine(f, xs, [f(x) for x in xs], xatol=0.25, max_evaluations=12)
    calls = calls[len(xs) :]
    assert ref.bracket == (5.0, 12.0)  # around the best grid point, 9 mm
    assert abs(ref.x - 7.3) <= 0.25
    assert ref.y <= min((x - 7.3) ** 2 + 40.0 for x in xs)
    assert ref.converged
    assert 1 <= len(calls) <= 12
    assert all(5.0 < x < 12.0 for x in calls)
    assert all(x == snap(x, 5.0, 12.0) for x in calls)  # on the 0.01 mm grid
    assert len(set(calls)) == len(calls)  # each offset solved once
    assert [x for x, _ in ref.evaluations] == calls


def test_refine_keeps_a_grid_point_that_beats_the_search() -> None:
    """Minimum at the bracket's edge (0 mm): bounded Brent never evaluates the ends, so
    the grid point itself must win."""
    xs = [0.0, 5.0, 10.0]
    ref = refine(lambda x: 3.0 + x, xs, [3.0 + x for x in xs], xatol=0.25)
    assert ref.bracket == (0.0, 5.0)
    assert ref.x == 0.0
    assert ref.y == 3.0
    assert all(y > 3.0 for _, y in ref.evaluations)


def test_refine_stops_at_max_evaluations() -> None:
    calls: list[float] = []

    def f(x: float) -> float:
        calls.append(x)
        return abs(x - 3.14159)

    ref = refine(f, [0.0, 10.0, 20.0], [f(0.0), f(10.0), f(20.0)], xatol=0.01, max_evaluations=3)
    assert len(calls) - 3 <= 3
    assert not ref.converged
    assert ref.y <= 3.14159


def test_a_failed_evaluation_ends_the_search_with_the_best_so_far() -> None:
    calls: list[float] = []

    def f(x: float) -> float:
        calls.append(x)
        if len(calls) == 3:
            raise EvaluationFailed(f"no convergence at {x} mm")
        return (x - 4.0) ** 2

    ref = refine(f, [0.0, 5.0, 10.0], [16.0, 1.0, 36.0])
    assert len(calls) == 3
    assert not ref.converged
    assert ref.failure == f"no convergence at {calls[-1]} mm"
    assert ref.y == min([1.0, *(y for _, y in ref.evaluations)])
    assert len(ref.evaluations) == 2


def test_refine_without_a_bracket_returns_the_grid() -> None:
    ref = refine(lambda x: pytest.fail("no search expected"), [0.0], [7.0])
    assert (ref.x, ref.y, ref.bracket, ref.evaluations) == (0.0, 7.0, None, ())


# ---------------------------------------------------------------------------
# rows, the table, shares


def _cell(point: int, x: float) -> Cell:
    return Cell(point, 2000.0, "full", "full", x, f"id-{point}-{x}")


def test_reduction_table_is_table_3() -> None:
    cells = [_cell(0, 0.0), _cell(0, 12.0), _cell(1, 0.0), _cell(1, 12.0)]
    losses = [
        {"skirt": 40.0, "total": 100.0},
        {"skirt": 30.0, "total": 110.0},
        {"skirt": 20.0, "total": 50.0},
        {"skirt": 25.0, "total": 50.0},
    ]
    rows = [{"power_loss_W": loss} for loss in losses]
    table = reduction_table(cells, rows)
    assert [t["loss_at_zero_W"] for t in table] == [losses[0], losses[2]]
    zero, twelve = table[0]["cells"]
    assert zero["reduction_pct"] == {"skirt": 0.0, "total": 0.0}
    assert twelve["reduction_pct"]["skirt"] == pytest.approx(25.0, rel=1e-12)  # 40 -> 30 W
    assert twelve["reduction_pct"]["total"] == pytest.approx(-10.0, rel=1e-12)
    assert table[1]["cells"][1]["reduction_pct"]["skirt"] == pytest.approx(-25.0, rel=1e-12)
    with pytest.raises(ValueError, match="0 mm"):
        reduction_table(cells[1:2], rows[1:2])


def test_rows_of_unfinished_cells_carry_no_numbers() -> None:
    rows = sweep_rows([_cell(0, 0.0)], {})
    assert rows[0]["status"] == "queued"
    assert "power_loss_W" not in rows[0]


def test_duty_shares() -> None:
    shares, basis = duty_shares([3.0, 1.0], [2000.0, 4000.0], [None, None], [None, None], "time")
    assert (shares, basis) == ([0.75, 0.25], "time")
    shares, basis = duty_shares([1.0, 1.0], [2000.0, 4000.0], [500.0, 250.0], [5.0, 2.0], "fuel")
    assert basis == "fuel_energy_J"
    assert shares == pytest.approx([0.5, 0.5], rel=1e-12)  # 2000 x 500 = 4000 x 250
    shares, basis = duty_shares([1.0, 1.0], [2000.0, 4000.0], [None, 250.0], [5.0, 2.0], "fuel")
    assert basis == "imep_bar"
    assert shares == pytest.approx([10.0 / 18.0, 8.0 / 18.0], rel=1e-12)
    with pytest.raises(ValueError, match="fuel"):
        duty_shares([1.0], [2000.0], [None], [None], "fuel")


def test_load_labels() -> None:
    assert load_label("part") == "part"
    assert load_label({"imep_bar": 9.5}) == "imep 9.5 bar"
    assert load_label({"peak_bar": 55, "peak_deg_atdc": 14}) == "peak 55 bar at 14 deg atdc"
    assert load_label({"trace": {"crank_deg": [0] * 8, "pressure_bar": [1] * 8}}) == (
        "trace (8 points)"
    )


async def test_an_orphan_that_cannot_be_resumed_fails_at_start(tmp_path: Path) -> None:
    store = Store(f"sqlite:///{tmp_path / 'orphans.db'}")
    store.create_all()
    store.put_sweep("a" * 32, "sweep", {"not": "a sweep"}, ["c"], "0")
    store.put_sweep("b" * 32, "sweep", {"x": 2}, ["c"], "0")
    assert store.finish_sweep("b" * 32, {"optimum": None})
    jobs = SimpleNamespace(  # no case is submitted
        instance="this-process", lease_s=30.0, on_lease_round=lambda round_: lambda: None
    )
    manager = SweepManager(jobs, store)  # type: ignore[arg-type]
    await manager.start()
    await manager.stop()
    orphan, done = store.get_sweep("a" * 32), store.get_sweep("b" * 32)
    assert orphan is not None
    assert done is not None
    assert orphan.status == "failed"
    assert "could not be resumed" in (orphan.error or "")
    assert done.status == "done"
    store.dispose()


# ---------------------------------------------------------------------------
# validation


def _sweep(**changes: Any) -> dict[str, Any]:
    body = {
        "base": BASE,
        "crank_offsets_mm": [0, 12],
        "operating_points": [{"speed_rpm": 2000, "load": "full"}, HIGH_PART],
        "objective": "bearings",
    }
    body.update(changes)
    return body


@pytest.mark.parametrize(
    ("changes", "where", "words"),
    [
        (
            {
                "crank_offsets_mm": list(range(0, 21)),
                "operating_points": [
                    {"speed_rpm": 1000 + 100 * k, "load": "full"} for k in range(20)
                ],
            },
            ["body", "operating_points"],
            [f"{MAX_SWEEP_CELLS}", "420 cells"],
        ),
        ({"crank_offsets_mm": [5, 12]}, ["body", "crank_offsets_mm"], ["include 0"]),
        ({"crank_offsets_mm": [0, 12, 12]}, ["body", "crank_offsets_mm", 2], ["twice"]),
        (
            {"crank_offsets_mm": [0, 30]},
            ["body", "crank_offsets_mm", 1],
            [f"|Co| <= {LIMIT_MM:.6g} mm"],
        ),
        ({"objective": "skirt"}, ["body", "objective"], ["'skirt'", "components"]),
        (
            {"base": {**BASE, "crank_offset_mm": 12}},
            ["body", "base"],
            ["crank_offsets_mm"],
        ),
        (
            {"operating_points": [HIGH_PART, HIGH_PART]},
            ["body", "operating_points", 1],
            ["repeats"],
        ),
        (  # valid section by section, not as a case: a 422 in the base, not a 500
            {
                "base": {
                    "engine": {"preset": "paper-l4-1.5", "conrod_bearing": {"diameter_mm": 1.0}},
                    "options": MOBILITY,
                }
            },
            ["body", "base", "engine", "bearings", "conrod", "radial_clearance_um"],
            ["0.01 D"],
        ),
    ],
)
async def test_sweep_validation(
    client: httpx.AsyncClient, changes: dict[str, Any], where: list[Any], words: list[str]
) -> None:
    r = await client.post("/v1/sweeps", json=_sweep(**changes))
    assert r.status_code == 422, r.text
    error = r.json()["errors"][0]
    assert error["loc"] == where
    for word in words:
        assert word in error["msg"], error["msg"]


async def test_optimize_bounds_are_checked_against_the_offset_limit(
    client: httpx.AsyncClient,
) -> None:
    body = {"base": BASE, "operating_points": [HIGH_PART], "objective": "bearings"}
    r = await client.post("/v1/optimize", json={**body, "bounds_mm": [0, 40]})
    assert r.status_code == 422, r.text
    error = r.json()["errors"][0]
    assert error["loc"] == ["body", "bounds_mm", 1]
    assert "|Co| <= " in error["msg"]
    assert f"{LIMIT_MM:.6g} mm" in error["msg"]
    r = await client.post("/v1/optimize", json={**body, "bounds_mm": [10, 5]})
    assert r.status_code == 422, r.text
    assert r.json()["errors"][0]["loc"] == ["body", "bounds_mm"]


async def test_unknown_ids_are_404(client: httpx.AsyncClient) -> None:
    for path in ("/v1/sweeps/0123", "/v1/optimize/0123", "/v1/sweeps/0123/events"):
        r = await client.get(path)
        assert r.status_code == 404, (path, r.text)
        assert r.headers["content-type"].startswith("application/problem+json")


# ---------------------------------------------------------------------------
# end to end


async def test_sweep_2x2_end_to_end(client: httpx.AsyncClient) -> None:
    body = _sweep(crank_offsets_mm=[12, 0])
    r = await client.post("/v1/sweeps", json=body)
    assert r.status_code == 202, r.text
    sweep_id = r.json()["id"]
    assert r.headers["location"] == f"/v1/sweeps/{sweep_id}"
    assert r.json()["status"] in ("queued", "running")
    assert r.json()["cells"] == 4
    sweep = await finished(client, r.headers["location"])
    assert sweep["status"] == "done", sweep
    assert sweep["progress"] == 1.0
    assert sweep["request"]["crank_offsets_mm"] == [0.0, 12.0]  # sorted

    rows = sweep["rows"]
    assert [(row["speed_rpm"], row["crank_offset_mm"]) for row in rows] == [
        (2000, 0),
        (2000, 12),
        (4000, 0),
        (4000, 12),
    ]
    for row in rows:
        assert row["status"] == "done"
        assert row["load"] in ("full", "part")
        assert row["load_label"] == row["load"]
        assert set(row["power_loss_W"]) == {"bearings", "total"}
        assert row["fmep_kPa"]["bearings"] > 0
        assert row["side_force_mean_abs_N"] > 0
        assert row["bearings_mean_friction_torque_Nm"] > 0
    # a 12 mm offset takes side force off the piston (the paper's premise)
    assert rows[1]["side_force_mean_abs_N"] < rows[0]["side_force_mean_abs_N"]

    for point, table in enumerate(sweep["table"]):
        zero, twelve = table["cells"]
        l0, l12 = rows[2 * point]["power_loss_W"], rows[2 * point + 1]["power_loss_W"]
        assert table["loss_at_zero_W"] == l0
        assert zero["reduction_pct"] == {"bearings": 0.0, "total": 0.0}  # exactly
        assert twelve["reduction_pct"]["bearings"] == pytest.approx(
            (l0["bearings"] - l12["bearings"]) / l0["bearings"] * 100, rel=1e-9
        )

    for point, opt in enumerate(sweep["optimum"]):
        grid = [rows[2 * point + k]["power_loss_W"]["bearings"] for k in (0, 1)]
        assert opt["objective"] == "bearings"
        assert 0.0 <= opt["crank_offset_mm"] <= 12.0
        assert opt["loss_W"] <= min(grid)
        assert opt["best_grid_loss_W"] == min(grid)
        assert opt["bracket_mm"] == [0.0, 12.0]
        assert 1 <= len(opt["evaluations"]) <= 12
        assert all(0.0 < e["crank_offset_mm"] < 12.0 for e in opt["evaluations"])

    # every cell, and the optimum, is an ordinary cached case; at 12 mm the full-load
    # cell holds the IMEP of 0 mm (compare_at="equal_imep", the default): its load is
    # that IMEP target, not "full"
    stored = (await client.get(f"/v1/cases/{rows[1]['case_id']}")).json()
    assert set(stored["request"]["operating_point"]["load"]) == {"imep_bar"}
    cell = {
        "engine": "paper-l4-1.5",
        "operating_point": stored["request"]["operating_point"],
        "crank_offset_mm": 12,
        "options": MOBILITY,
    }
    r = await client.post("/v1/cases", json=cell)
    assert r.status_code == 200, r.text
    assert r.headers["x-cache"] == "hit"
    assert r.json()["id"] == rows[1]["case_id"]
    opt = sweep["optimum"][1]
    r = await client.post(
        "/v1/cases",
        json={**cell, "operating_point": HIGH_PART, "crank_offset_mm": opt["crank_offset_mm"]},
    )
    assert (r.status_code, r.headers["x-cache"], r.json()["id"]) == (200, "hit", opt["case_id"])

    again = await client.post("/v1/sweeps", json=body)
    assert again.status_code == 200
    assert again.headers["x-cache"] == "hit"
    assert again.json()["id"] == sweep_id
    assert again.json()["optimum"] == sweep["optimum"]

    # the paper's views of it: the side force (Fig. 4) and the bearings' loss (Fig. 5)
    for name, label in (("side-force", "side force"), ("bearings", "bearing")):
        r = await client.get(f"/v1/sweeps/{sweep_id}/plots/{name}.svg")
        assert r.status_code == 200, r.text
        assert r.headers["content-type"].startswith("image/svg+xml")
        text = "".join(ElementTree.fromstring(r.content).itertext())
        assert "Crank offset [mm]" in text
        assert label in text.lower()
    png = await client.get(f"/v1/sweeps/{sweep_id}/plots/side-force.png")
    assert png.content.startswith(b"\x89PNG\r\n\x1a\n")
    # the sweep has no skirt: that figure is refused with the reason
    r = await client.get(f"/v1/sweeps/{sweep_id}/plots/skirt.svg")
    assert r.status_code == 404
    assert "skirt" in r.json()["detail"]
    assert (await client.get(f"/v1/sweeps/{sweep_id}/plots/nonsense.svg")).status_code == 404


@pytest.fixture(scope="module")
def brute_force_minimum() -> tuple[float, float]:
    """The bearings' loss at 4000 rpm part load on a 0.1 mm grid over 8-24 mm, solved
    directly with ``solver.run_case``: ``(argmin, min)``."""
    xs = np.round(np.arange(8.0, 24.0 + 1e-9, 0.1), 2)
    losses = []
    for x in xs:
        case = CaseCreate.model_validate(
            {**BASE, "operating_point": HIGH_PART, "crank_offset_mm": float(x)}
        )
        summary = export.summary(run_case(case.to_case()))
        losses.append(summary["power_loss_W"]["bearings"])
    k = int(np.argmin(losses))
    assert 0 < k < len(xs) - 1, "the brute-force grid must hold the minimum inside"
    return float(xs[k]), float(losses[k])


@pytest.mark.slow
async def test_optimum_matches_a_brute_force_grid(
    client: httpx.AsyncClient, brute_force_minimum: tuple[float, float]
) -> None:
    sweep = await submitted(
        client,
        "/v1/sweeps",
        _sweep(crank_offsets_mm=[0, 8, 16, 24], operating_points=[HIGH_PART]),
    )
    (opt,) = sweep["optimum"]
    x_true, loss_true = brute_force_minimum
    assert opt["bracket_mm"] == [8.0, 24.0]
    assert abs(opt["crank_offset_mm"] - x_true) <= 0.5, (opt, x_true)
    # within the 1e-4 relative noise of the orbit's convergence
    assert opt["loss_W"] == pytest.approx(loss_true, rel=1e-5)
    assert opt["converged"]


@pytest.mark.slow
async def test_a_one_point_duty_cycle_gives_that_points_optimum(
    client: httpx.AsyncClient, brute_force_minimum: tuple[float, float]
) -> None:
    result = await submitted(
        client,
        "/v1/optimize",
        {
            "base": BASE,
            "operating_points": [{**HIGH_PART, "weight": 1}],
            "objective": "bearings",
            "bounds_mm": [0, 25],
        },
    )
    x_true, _ = brute_force_minimum
    assert abs(result["optimum_mm"] - x_true) <= 0.5, (result["optimum_mm"], x_true)
    (point,) = result["per_point"]
    assert point["share"] == 1.0
    assert point["loss_W"] == result["loss_W"]
    assert result["share_basis"] == "time"
    offsets = [e["crank_offset_mm"] for e in result["evaluations"]]
    assert offsets == sorted(offsets)
    assert {0.0, 5.0, 10.0, 15.0, 20.0, 25.0} <= set(offsets)  # the starting grid
    assert result["loss_W"] == min(e["loss_W"] for e in result["evaluations"])


async def test_duty_cycle_weights(client: httpx.AsyncClient) -> None:
    points = [
        {"speed_rpm": 2000, "load": "part", "weight": 3},
        {"speed_rpm": 4000, "load": "part", "weight": 1},
    ]
    body = {
        "base": BASE,
        "operating_points": points,
        "objective": "bearings",
        "bounds_mm": [0, 20],
        "grid_points": 5,
        "max_evaluations": 6,
    }
    timed = await submitted(client, "/v1/optimize", body)
    assert [p["share"] for p in timed["per_point"]] == [0.75, 0.25]
    assert 0.0 <= timed["optimum_mm"] <= 20.0
    assert timed["loss_W"] == pytest.approx(
        sum(p["share"] * p["loss_W"] for p in timed["per_point"]), rel=1e-12
    )
    for e in timed["evaluations"]:
        assert e["loss_W"] == pytest.approx(
            0.75 * e["per_point_loss_W"][0] + 0.25 * e["per_point_loss_W"][1], rel=1e-12
        )
        assert e["loss_W"] >= timed["loss_W"]
    assert len(timed["evaluations"]) <= 5 + 6

    fuel = await submitted(client, "/v1/optimize", {**body, "weights": "fuel"})
    assert fuel["id"] != timed["id"]
    assert fuel["share_basis"] == "fuel_energy_J"
    q = []
    for p in points:  # the crank train alone at 0 mm gives the fuel figures
        case = {
            "engine": "paper-l4-1.5",
            "operating_point": {k: p[k] for k in ("speed_rpm", "load")},
        }
        r = await client.post("/v1/cases", json={**case, "options": {**MOBILITY, "components": []}})
        assert r.headers["x-cache"] == "hit"
        q.append(p["weight"] * p["speed_rpm"] * r.json()["summary"]["pressure"]["fuel_energy_J"])
    shares = [p["share"] for p in fuel["per_point"]]
    assert shares == pytest.approx([q[0] / sum(q), q[1] / sum(q)], rel=1e-12)
    assert math.isclose(sum(shares), 1.0, rel_tol=1e-12)


# ---------------------------------------------------------------------------
# failures and restarts


def _faulty_app(db: Path) -> FastAPI:
    settings = Settings(database_url=f"sqlite:///{db}", workers=1)
    return create_app(
        settings,
        executor_factory=lambda s: LocalExecutor(
            s.workers, s.solve_timeout_s, solve_fn=faulty.misbehave, warm=False
        ),
    )


async def test_a_failed_cell_fails_the_sweep(tmp_path: Path) -> None:
    body = _sweep(
        base={"engine": "paper-l4-1.5", "options": {"components": []}},
        crank_offsets_mm=[0, faulty.BAD_INPUT],
        operating_points=[{"speed_rpm": 2000, "load": "full"}],
        objective=None,
    )
    async with serving(_faulty_app(tmp_path / "f.db")) as client:
        r = await client.post("/v1/sweeps", json=body)
        sweep = await finished(client, r.headers["location"], timeout_s=60)
        assert sweep["status"] == "failed"
        assert sweep["error"].startswith("cell 2000 rpm full at 17 mm (case ")
        assert "made up for a test" in sweep["error"]
        good, bad = sweep["rows"]
        assert good["status"] != "failed"  # fail-fast: it may still be solving
        assert (await poll(client, good["case_id"]))["status"] == "done"
        good = (await client.get(r.headers["location"])).json()["rows"][0]
        assert good["status"] == "done"
        assert good["side_force_mean_abs_N"] > 0
        assert bad["status"] == "failed"
        assert "made up for a test" in bad["error"]
        assert "table" not in sweep
        assert "optimum" not in sweep


async def test_a_sweep_survives_a_restart(tmp_path: Path) -> None:
    """Stopped mid-way, the next process resumes it from the store and finishes it; a
    later process reads the same rows, table and optimum."""
    db = tmp_path / "restart.db"
    body = _sweep(
        crank_offsets_mm=[0, faulty.SLOW], operating_points=[{"speed_rpm": 2000, "load": "full"}]
    )
    async with serving(_faulty_app(db)) as client:
        r = await client.post("/v1/sweeps", json=body)
        assert r.status_code == 202
        location = r.headers["location"]
    async with serving(_faulty_app(db)) as client:
        done = await finished(client, location, timeout_s=120)
        assert done["status"] == "done", done
        again = await client.post("/v1/sweeps", json=body)
        assert (again.status_code, again.headers["x-cache"]) == (200, "hit")
    async with serving(_faulty_app(db)) as client:
        later = (await client.get(location)).json()
        assert later == done
        assert 0.0 <= later["optimum"][0]["crank_offset_mm"] <= faulty.SLOW


async def test_a_live_replicas_sweep_is_followed_and_a_dead_ones_taken_over(
    app: FastAPI, client: httpx.AsyncClient
) -> None:
    """Posted while another replica runs it, the sweep is followed (not run twice);
    once that replica's lease runs out (it died), this one takes the sweep over and
    finishes it. The other replica is played by writing its row with the store."""
    store, sweeps = app.state.store, app.state.sweeps
    body = _sweep(
        crank_offsets_mm=[0, 1.25], operating_points=[{"speed_rpm": 2500, "load": "full"}]
    )
    req = SweepCreate.model_validate(body)
    sweep_id = req.sweep_id()
    cells = [case.case_id() for _, _, case in req.cells()]
    held = await asyncio.to_thread(
        store.put_sweep, sweep_id, "sweep", req.model_dump(mode="json"), cells,
        SOLVER_VERSION, "another-replica", 300.0,
    )  # fmt: skip
    assert held is not None
    r = await client.post("/v1/sweeps", json=body)
    assert r.status_code == 202, r.text
    assert sweep_id not in sweeps._runs  # followed through the database
    row = await asyncio.to_thread(store.get_sweep, sweep_id)
    assert row is not None
    assert (row.owner, row.status) == ("another-replica", "queued")
    with store._write() as s:  # the other replica dies: its lease runs out
        s.exec(
            update(Sweep)
            .where(col(Sweep.id) == sweep_id)
            .values(lease_until=utcnow() - timedelta(seconds=1))
        )
        s.commit()
    await sweeps._adopt(any_lease=False)  # what the lease keeper does every lease_s / 3
    done = await finished(client, r.headers["location"], timeout_s=120)
    assert done["status"] == "done", done
    row = await asyncio.to_thread(store.get_sweep, sweep_id)
    assert row is not None
    assert row.owner == app.state.manager.instance
