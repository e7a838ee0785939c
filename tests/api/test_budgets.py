"""Budgets (issue 19, finding 7).

On main, a 2 kB ``POST /v1/optimize`` with every limit at its maximum (20 points, 26
grid points, 40 evaluations, 0.25 deg, every component) queued 540 heavy solves in
18 s with 800 more to come, and no bound per key or per request stopped it. Now a
sweep or an optimisation is estimated in solve units before anything is queued
(``api.budget``): past ``DESAXE_MAX_REQUEST_COST`` it is refused with a 422 naming the
estimate, the limit and the fix; the estimate is stated in the 202; and a key with
more than ``DESAXE_MAX_KEY_COST`` queued or running gets 429 with ``Retry-After``.

The solve functions are ``tests.api.faulty``'s: nothing heavy is solved, even on main
(where the refused requests were queued), and a case at ``SLOW_FOREVER`` stays in
flight as long as a test needs. No assertion depends on how fast anything runs.
"""

from __future__ import annotations

import asyncio
import math
import sqlite3
from pathlib import Path
from typing import Any

import pytest
from fastapi import FastAPI

from api.jobs import LocalExecutor
from api.main import create_app
from api.settings import Settings
from tests.api import faulty
from tests.api.conftest import serving
from tests.conftest import case_body

pytestmark = pytest.mark.anyio

EVERYTHING = {"crank_step_deg": 0.25, "components": ["skirt", "rings", "bearings"]}
MOBILITY = {"crank_step_deg": 1, "components": ["bearings"], "bearing_method": "mobility"}
A, B = "budget-key-a-0123", "budget-key-b-4567"


def _app(tmp_path: Path, solve: Any = faulty.refuse, **settings: Any) -> FastAPI:
    return create_app(
        Settings(database_url=f"sqlite:///{tmp_path / 'budget.db'}", workers=1, **settings),
        executor_factory=lambda s: LocalExecutor(
            s.workers, s.solve_timeout_s, solve_fn=solve, warm=False
        ),
    )


def the_issue_s_optimisation() -> dict[str, Any]:
    """The request of the report: every limit of /v1/optimize at its maximum."""
    return {
        "base": {"engine": "paper-l4-1.5", "options": EVERYTHING},
        "operating_points": [{"speed_rpm": 1000 + 200 * k, "load": "full"} for k in range(20)],
        "weights": "fuel",
        "objective": "total",
        "bounds_mm": [0, 25],
        "grid_points": 26,
        "max_evaluations": 40,
        "xatol_mm": 0.01,
    }


def nothing_queued(tmp_path: Path) -> tuple[int, int]:
    with sqlite3.connect(tmp_path / "budget.db") as conn:
        jobs = conn.execute("SELECT count(*) FROM job").fetchone()[0]
        sweeps = conn.execute("SELECT count(*) FROM sweep").fetchone()[0]
    return jobs, sweeps


def auth(key: str) -> dict[str, str]:
    return {"Authorization": f"Bearer {key}"}


async def test_the_issue_s_optimisation_is_refused_naming_estimate_limit_and_fix(
    tmp_path: Path,
) -> None:
    async with serving(_app(tmp_path)) as c:
        r = await c.post("/v1/optimize", json=the_issue_s_optimisation())
        assert r.status_code == 422, r.text  # main: 202, 540 solves queued at once
        problem = r.json()
        assert problem["type"] == "/problems/over-budget"
        detail = problem["detail"]
        assert "14788 solve units" in detail  # the estimate
        assert "1340 cases" in detail  # 20 x (26 + 40) + 20 fuel-share cases
        assert "7200" in detail  # the limit
        assert "DESAXE_MAX_REQUEST_COST" in detail
        assert "fewer operating points" in detail  # the fix
        assert "coarser crank_step_deg" in detail
        assert problem["errors"][0]["ctx"]["estimated_solves"] == 1340
        health = (await c.get("/health")).json()
        assert health["queued"] + health["running"] == 0
        assert health["solves"] == 0
    assert nothing_queued(tmp_path) == (0, 0)


async def test_a_sweep_past_the_bound_is_refused_and_a_coarser_one_accepted(
    tmp_path: Path,
) -> None:
    def sweep(step: float) -> dict[str, Any]:
        return {
            "base": {"engine": "paper-l4-1.5", "options": {**EVERYTHING, "crank_step_deg": step}},
            "crank_offsets_mm": [0, 5, 10, 15, 20],
            "operating_points": [{"speed_rpm": n, "load": "full"} for n in (1000, 2000, 3000)],
            "objective": "skirt",
            "max_evaluations": 10,
        }

    # 15 cells + 3 x 10 search cases = 45 cases of 2.8 units per cycle at 1 deg
    async with serving(_app(tmp_path, max_request_cost=150)) as c:
        r = await c.post("/v1/sweeps", json=sweep(0.5))
        assert r.status_code == 422, r.text
        detail = r.json()["detail"]
        assert "the sweep would book about 252 solve units" in detail
        assert "3 operating points x 5 offsets + 3 x 10 search evaluations = 45 cases" in detail
        assert "over the limit of 150 per request" in detail
        assert "coarser crank_step_deg" in detail
        assert nothing_queued(tmp_path) == (0, 0)
        r = await c.post("/v1/sweeps", json=sweep(1.0))  # 126 units: within the bound
        assert r.status_code == 202, r.text
        assert r.json()["estimated_solves"] == 45
        assert r.json()["estimated_cost"] == pytest.approx(126.0, abs=0.1)


async def test_the_estimate_is_stated_in_the_202_and_on_get(tmp_path: Path) -> None:
    sweep = {
        "base": {"engine": "paper-l4-1.5", "options": MOBILITY},
        "crank_offsets_mm": [0, 12],
        "operating_points": [{"speed_rpm": 2000, "load": "full"}, {"speed_rpm": 4000,
                                                                   "load": "part"}],
        "objective": "bearings",
    }  # fmt: skip
    optimize = {
        "base": {"engine": "paper-l4-1.5", "options": MOBILITY},
        "operating_points": [{"speed_rpm": 2000, "load": "part", "weight": 3},
                             {"speed_rpm": 4000, "load": "part", "weight": 1}],
        "weights": "fuel",
        "objective": "bearings",
    }  # fmt: skip
    async with serving(_app(tmp_path)) as c:
        r = await c.post("/v1/sweeps", json=sweep)
        assert r.status_code == 202, r.text
        # 4 cells + 2 points x 12 search evaluations, 0.15 units each (crank train and
        # mobility bearings at 1 deg)
        assert (r.json()["estimated_solves"], r.json()["estimated_cost"]) == (28, 4.2)
        got = (await c.get(r.headers["location"])).json()
        assert (got["estimated_solves"], got["estimated_cost"]) == (28, 4.2)
        r = await c.post("/v1/optimize", json=optimize)
        assert r.status_code == 202, r.text
        # 2 x (6 grid + 12 evaluations) x 0.15 + 2 fuel-share cases x 0.05
        assert (r.json()["estimated_solves"], r.json()["estimated_cost"]) == (38, 5.5)


async def test_a_key_with_too_much_queued_gets_429_with_retry_after(tmp_path: Path) -> None:
    """The sweep books 0.1 units (two crank-train cells), 0.05 once its first cell is
    done; a case 0.05: with the key's bound at 0.08, a second request does not fit
    while the sweep runs (its cell at SLOW_FOREVER for a minute)."""
    app = _app(tmp_path, faulty.misbehave, api_keys=f"{A},{B}", max_key_cost=0.08)
    sweep = {
        "base": {"engine": "paper-l4-1.5", "options": {"crank_step_deg": 1, "components": []}},
        "crank_offsets_mm": [0, faulty.SLOW_FOREVER],
        "operating_points": [{"speed_rpm": 2000, "load": "full"}],
        "objective": None,
    }
    async with serving(app) as c:
        r = await c.post("/v1/sweeps", json=sweep, headers=auth(A))
        assert r.status_code == 202, r.text
        sweep_id = r.json()["id"]
        r = await c.post("/v1/cases", json=case_body(crank_offset_mm=3.0), headers=auth(A))
        assert r.status_code == 429, r.text  # main: 202, no bound per key
        assert r.headers["retry-after"] == "30"
        problem = r.json()
        assert problem["type"] == "/problems/key-busy"
        assert "this API key already has" in problem["detail"]
        assert "over the limit of 0.08 (DESAXE_MAX_KEY_COST)" in problem["detail"]
        assert "cancel some" in problem["detail"]
        r = await c.post("/v1/sweeps", json={**sweep, "crank_offsets_mm": [0, 1]}, headers=auth(A))
        assert r.status_code == 429, r.text
        # another key has a budget of its own
        r = await c.post("/v1/cases", json=case_body(crank_offset_mm=3.0), headers=auth(B))
        assert r.status_code in (200, 202), r.text
        # once A cancels its sweep, its budget is free again
        r = await c.delete(f"/v1/sweeps/{sweep_id}", headers=auth(A))
        assert r.status_code == 200, r.text
        r = await c.post("/v1/cases", json=case_body(crank_offset_mm=4.0), headers=auth(A))
        assert r.status_code in (200, 202), r.text


async def test_single_cases_count_against_the_key_and_free_it_when_finished(
    tmp_path: Path,
) -> None:
    """An open service: every client is one key. Each case books 0.05 units; the bound
    is 0.08, so one case at a time fits, a second one while the first waits does not."""
    app = _app(tmp_path, faulty.misbehave, max_key_cost=0.08)
    async with serving(app) as c:
        for x in (1.0, 2.0, 3.0):  # a finished case frees its units: one after another
            r = await c.post("/v1/cases", json=case_body(crank_offset_mm=x))
            assert r.status_code in (200, 202), r.text
            await finished(c, r.json()["id"])
        r = await c.post("/v1/cases", json=case_body(crank_offset_mm=faulty.SLOW_FOREVER))
        assert r.status_code == 202, r.text  # the worker is busy with it for a minute
        slow_id = r.json()["id"]
        r = await c.post("/v1/cases", json=case_body(crank_offset_mm=4.0))
        assert r.status_code == 429, r.text
        assert "no API keys: one budget for all" in r.json()["detail"]
        r = await c.post("/v1/cases", json=case_body(crank_offset_mm=faulty.SLOW_FOREVER))
        assert r.status_code == 202, r.text  # the same case again: coalesced, not booked
        r = await c.delete(f"/v1/cases/{slow_id}")
        assert r.json()["status"] == "cancelled"
        r = await c.post("/v1/cases", json=case_body(crank_offset_mm=4.0))
        assert r.status_code == 202, r.text


async def finished(client: Any, case_id: str) -> None:
    for _ in range(2400):  # bounded: 120 s
        r = await client.get(f"/v1/cases/{case_id}")
        if r.json()["status"] in ("done", "failed", "cancelled"):
            assert r.json()["status"] == "done", r.text
            return
        await asyncio.sleep(0.05)
    raise AssertionError(f"case {case_id} not finished within 120 s")


def test_the_estimates_by_hand() -> None:
    from api.budget import CRANK_TRAIN_UNITS, case_units, optimize_estimate, sweep_estimate

    assert case_units({"options": {"crank_step_deg": 1.0, "components": []}}) == CRANK_TRAIN_UNITS
    assert case_units({"options": EVERYTHING}) == pytest.approx((0.05 + 1.5 + 0.25 + 1) / 0.25)
    assert case_units({"options": MOBILITY}) == pytest.approx(0.15)
    est = optimize_estimate(the_issue_s_optimisation() | {"base": {"options": EVERYTHING}})
    assert est.solves == 20 * (26 + 40) + 20  # 540 queued at once on main, 800 to come
    assert est.cost == pytest.approx(20 * 66 * 11.2 + 20 * 0.2)
    sweep = {
        "base": {"options": MOBILITY},
        "crank_offsets_mm": [0.0],
        "operating_points": [{}, {}],
        "objective": "bearings",
        "max_evaluations": 12,
    }
    assert sweep_estimate(sweep).solves == 2  # one offset: nothing to search
    assert math.isclose(sweep_estimate({**sweep, "objective": None}).cost, 0.3)


MC_SKIRT = {"film": "mass_conserving"}
WITH_RINGS = {"crank_step_deg": 1.0, "components": ["skirt", "rings"]}


def test_the_skirt_is_booked_by_its_film_its_compliance_and_its_rounds_with_the_rings() -> None:
    """Measured at 1 deg (api.budget): the mass-conserving skirt alone 26-43 s against the
    Reynolds film's 0.7 s, a compliant Reynolds skirt 2.6 s; with the rings reading its
    liner oil, the case 1.6-2.4 times the skirt alone (one skirt solve a round)."""
    from api.budget import case_units

    def units(skirt: dict[str, Any], options: dict[str, Any]) -> float:
        return case_units({"engine": {"skirt": skirt}, "options": options})

    alone = {"crank_step_deg": 1.0, "components": ["skirt"]}
    assert units({}, alone) == pytest.approx(0.05 + 1.5)
    assert units({"film": "reynolds"}, WITH_RINGS) == pytest.approx(0.05 + 1.5 + 0.25)
    assert units({"land_stiffness_N_per_um": 10}, alone) == pytest.approx(0.05 + 6)
    assert units(MC_SKIRT, alone) == pytest.approx(0.05 + 60)
    assert units(MC_SKIRT, WITH_RINGS) == pytest.approx(0.05 + 3 * 60 + 0.25)
    uncoupled = {**MC_SKIRT, "rings_read_liner": False}
    assert units(uncoupled, WITH_RINGS) == pytest.approx(0.05 + 60 + 0.25)
    assert units(MC_SKIRT, {"crank_step_deg": 1.0, "components": ["rings"]}) == 0.3
    assert units(MC_SKIRT, {**alone, "crank_step_deg": 0.5}) == pytest.approx(2 * 60.05)
    # compliant lands on the mass-conserving film: four rigid ones (measured 2.2-3.1x)
    soft_mc = {**MC_SKIRT, "land_stiffness_N_per_um": 10}
    assert units(soft_mc, alone) == pytest.approx(0.05 + 4 * 60)
    assert units(soft_mc, WITH_RINGS) == pytest.approx(0.05 + 3 * 4 * 60 + 0.25)


def test_rings_that_feed_each_other_are_booked_by_their_rounds() -> None:
    """Measured at 1 deg (api.budget): 1.9-4.0 s for the 12-15 ring-pack solves, against
    0.12 s flooded; with the mass-conserving skirt's liner oil, once more a round."""
    from api.budget import case_units

    def units(skirt: dict[str, Any], rings: dict[str, Any], options: dict[str, Any]) -> float:
        return case_units({"engine": {"skirt": skirt, "rings": rings}, "options": options})

    moved = {"oil_transport": True}
    alone = {"crank_step_deg": 1.0, "components": ["rings"]}
    assert units({}, moved, alone) == pytest.approx(0.05 + 8)
    assert units({}, {"oil_transport": False}, alone) == pytest.approx(0.05 + 0.25)
    assert units({}, moved, WITH_RINGS) == pytest.approx(0.05 + 1.5 + 8)
    assert units(MC_SKIRT, moved, WITH_RINGS) == pytest.approx(0.05 + 3 * 60 + 4 * 8)


def mc_case(step: float, **skirt: Any) -> dict[str, Any]:
    return case_body(
        engine={"preset": "paper-l4-1.5", "skirt": {**MC_SKIRT, **skirt}},
        options={**WITH_RINGS, "crank_step_deg": step},
    )


async def test_a_case_that_would_outlast_the_solve_timeout_is_refused_naming_the_finest_step(
    tmp_path: Path,
) -> None:
    """The mass-conserving skirt with the rings on its oil, at 0.5 deg: about 360 units
    (3 skirt solves of 60 units a cycle, twice the cycles), past the default timeout of
    300 s. Before, it was queued and could be stopped unfinished after 300 s of a
    worker's time (measured: 66-104 s at 1 deg on a fast day)."""
    async with serving(_app(tmp_path)) as c:
        r = await c.post("/v1/cases", json=mc_case(0.5))
        assert r.status_code == 422, r.text
        problem = r.json()
        assert problem["type"] == "/problems/too-long"
        detail = problem["detail"]
        assert "about 361 solve units" in detail
        assert "skirt (mass-conserving, 3 solves with the rings on its oil), rings" in detail
        assert "longer than the solve timeout of 300 s (DESAXE_SOLVE_TIMEOUT_S)" in detail
        assert "a crank_step_deg of at least 0.6 deg" in detail  # 180.3 units / 300 s
        assert "skirt.rings_read_liner false (one skirt solve, not 3)" in detail
        assert "skirt.film 'reynolds'" in detail
        (error,) = problem["errors"]
        assert error["loc"] == ["body", "options", "crank_step_deg"]
        assert error["ctx"]["timeout_s"] == 300
        assert error["ctx"]["finest_step_deg"] == pytest.approx(180.3 / 300)
        health = (await c.get("/health")).json()
        assert health["queued"] + health["running"] + health["solves"] == 0
        # at 1 deg it fits; so does 0.5 deg with the rings on their own oil
        for body in (mc_case(1.0), mc_case(0.5, rings_read_liner=False)):
            r = await c.post("/v1/cases", json=body)
            assert r.status_code == 202, r.text
    assert nothing_queued(tmp_path)[1] == 0


async def test_a_compliant_mass_conserving_skirt_with_the_rings_names_the_rigid_skirt_as_a_fix(
    tmp_path: Path,
) -> None:
    """720 units a cycle at 1 deg (three solves of a compliant 60-unit skirt): refused,
    with every fix that applies, the rigid skirt among them."""
    async with serving(_app(tmp_path)) as c:
        r = await c.post("/v1/cases", json=mc_case(1.0, land_stiffness_N_per_um=10))
        assert r.status_code == 422, r.text
        detail = r.json()["detail"]
        assert "skirt (mass-conserving, compliant, 3 solves with the rings on its oil)" in detail
        assert "a crank_step_deg of at least 2.4 deg" in detail  # 720.3 units / 300 s
        assert "a rigid skirt (skirt.land_stiffness_N_per_um null)" in detail
        r = await c.post("/v1/cases", json=mc_case(2.5, land_stiffness_N_per_um=10))
        assert r.status_code == 202, r.text


async def test_a_longer_timeout_admits_the_finer_step(tmp_path: Path) -> None:
    async with serving(_app(tmp_path, solve_timeout_s=600)) as c:
        r = await c.post("/v1/cases", json=mc_case(0.5))
        assert r.status_code == 202, r.text


async def test_a_sweep_whose_cells_would_outlast_the_timeout_is_refused_before_any_is_queued(
    tmp_path: Path,
) -> None:
    base = mc_case(0.5)
    sweep = {
        "base": {"engine": base["engine"], "options": base["options"]},
        "crank_offsets_mm": [0, 10],
        "operating_points": [{"speed_rpm": 2000, "load": "full"}],
        "objective": None,
    }
    async with serving(_app(tmp_path)) as c:
        for path in ("/v1/sweeps", "/v1/optimize"):
            body = sweep if path == "/v1/sweeps" else {
                "base": sweep["base"], "operating_points": sweep["operating_points"],
                "objective": "skirt", "bounds_mm": [0, 10],
            }  # fmt: skip
            r = await c.post(path, json=body)
            assert r.status_code == 422, r.text
            problem = r.json()
            assert problem["type"] == "/problems/too-long"
            assert problem["errors"][0]["loc"] == ["body", "base", "options", "crank_step_deg"]
    assert nothing_queued(tmp_path) == (0, 0)
