"""The case lifecycle over HTTP: submit, poll, summary, series, cache, coalescing."""

from __future__ import annotations

import asyncio
import csv
import io
import itertools

import httpx
import pytest
from fastapi import FastAPI
from sqlalchemy import text

from tests.api.conftest import poll, solved
from tests.conftest import case_body

pytestmark = pytest.mark.anyio

CRANK_TRAIN_FIELDS = [
    "crank_deg",
    "piston_position_mm",
    "piston_velocity_m_s",
    "piston_acceleration_m_s2",
    "rod_angle_deg",
    "cylinder_pressure_bar",
    "gas_force_N",
    "side_force_N",
    "rod_force_N",
    "conrod_load_x_N",
    "conrod_load_y_N",
    *(f"main{j}_load_N" for j in range(1, 6)),
]


async def test_submit_poll_done(client: httpx.AsyncClient) -> None:
    r = await client.post("/v1/cases", json=case_body(crank_offset_mm=1.0))
    assert r.status_code == 202, r.text
    case_id = r.json()["id"]
    assert len(case_id) == 32
    assert r.headers["location"] == f"/v1/cases/{case_id}"
    assert int(r.headers["retry-after"]) >= 1
    assert r.headers["x-cache"] == "miss"
    assert r.json()["status"] in ("queued", "running")
    assert "summary" not in r.json()

    case = await poll(client, case_id)
    assert case["status"] == "done", case
    assert case["progress"] == 1.0
    assert case["error"] is None
    assert case["created_at"] <= case["started_at"] <= case["finished_at"]
    assert case["request"]["engine"]["crank_train"]["bore_mm"] == 75.5  # preset expanded
    summary = case["summary"]
    assert {"geometry", "side_force", "bearings", "convergence"} <= summary.keys()
    assert summary["geometry"]["crank_offset_mm"] == pytest.approx(1.0)
    assert summary["geometry"]["stroke_mm"] == pytest.approx(83.5)
    assert {"conrod", "main1", "main5"} <= summary["bearings"].keys()


async def test_series_json(client: httpx.AsyncClient) -> None:
    case = await solved(client, case_body(crank_offset_mm=2.0))
    r = await client.get(f"/v1/cases/{case['id']}/series")
    assert r.status_code == 200
    assert r.headers["content-type"].startswith("application/json")
    series = r.json()
    assert next(iter(series)) == "crank_deg"
    assert set(CRANK_TRAIN_FIELDS) <= series.keys()
    deg = series["crank_deg"]
    assert deg[0] == 0.0
    assert max(deg) < 720.0
    assert len(deg) == 720
    assert all(b > a for a, b in itertools.pairwise(deg))
    assert all(len(v) == 720 for v in series.values())
    assert max(series["cylinder_pressure_bar"]) == pytest.approx(
        case["summary"]["pressure"]["peak_pressure_bar"], rel=0.02
    )


async def test_series_fields_and_csv(client: httpx.AsyncClient) -> None:
    case = await solved(client, case_body(crank_offset_mm=2.0))
    url = f"/v1/cases/{case['id']}/series"
    picked = (await client.get(url, params={"fields": "side_force_N,rod_force_N"})).json()
    assert list(picked) == ["crank_deg", "side_force_N", "rod_force_N"]

    r = await client.get(url, params={"fields": "side_force_N,rod_force_N", "format": "csv"})
    assert r.status_code == 200
    assert r.headers["content-type"].startswith("text/csv")
    rows = list(csv.reader(io.StringIO(r.text)))
    assert rows[0] == ["crank_deg", "side_force_N", "rod_force_N"]
    assert len(rows) == 721
    assert [float(x) for x in rows[100]] == [picked[k][99] for k in rows[0]]

    full = list(csv.reader(io.StringIO((await client.get(url, params={"format": "csv"})).text)))
    assert set(CRANK_TRAIN_FIELDS) <= set(full[0])


async def test_series_unknown_field_is_422(client: httpx.AsyncClient) -> None:
    case = await solved(client, case_body(crank_offset_mm=2.0))
    r = await client.get(f"/v1/cases/{case['id']}/series", params={"fields": "side_force_N,foo_N"})
    assert r.status_code == 422
    assert r.headers["content-type"] == "application/problem+json"
    [err] = r.json()["errors"]
    assert err["loc"] == ["query", "fields"]
    assert "'foo_N'" in err["msg"]


async def test_second_post_is_a_cache_hit(client: httpx.AsyncClient, app: FastAPI) -> None:
    first = await solved(client, case_body(crank_offset_mm=3.0))
    solves = app.state.manager.solves
    r = await client.post("/v1/cases", json=case_body(crank_offset_mm=3.0))
    assert r.status_code == 200
    assert r.headers["x-cache"] == "hit"
    assert r.json()["id"] == first["id"]
    assert r.json()["summary"] == first["summary"]
    assert app.state.manager.solves == solves


async def test_preset_name_and_written_out_engine_share_an_id(client: httpx.AsyncClient) -> None:
    engine = (await client.get("/v1/presets/paper-l4-1.5")).json()["engine"]
    by_name = await client.post("/v1/cases", json=case_body(crank_offset_mm=4.0))
    written = await client.post("/v1/cases", json=case_body(crank_offset_mm=4.0, engine=engine))
    relabelled = {**engine, "name": "my copy"}
    relabelled_r = await client.post(
        "/v1/cases", json=case_body(crank_offset_mm=4.0, engine=relabelled)
    )
    no_op = await client.post(
        "/v1/cases",
        json=case_body(
            crank_offset_mm=4.0,
            engine={"preset": "paper-l4-1.5", "crank_train": {"bore_mm": 75.5}},
            options={"crank_step_deg": 1.0, "components": [], "bearing_method": "fd"},
        ),
    )
    ids = {r.json()["id"] for r in (by_name, written, relabelled_r, no_op)}
    assert len(ids) == 1, [r.text for r in (by_name, written, relabelled_r, no_op)]

    other = await client.post(
        "/v1/cases",
        json=case_body(
            crank_offset_mm=4.0, engine={"preset": "paper-l4-1.5", "crank_train": {"bore_mm": 76}}
        ),
    )
    assert other.json()["id"] not in ids
    assert other.json()["request"]["engine"]["crank_train"]["bore_mm"] == 76.0
    assert other.json()["request"]["engine"]["crank_train"]["stroke_mm"] == 83.5


async def test_twenty_concurrent_posts_make_one_solve(
    client: httpx.AsyncClient, app: FastAPI
) -> None:
    body = case_body(crank_offset_mm=6.5, operating_point={"speed_rpm": 3100, "load": "part"})
    solves = app.state.manager.solves
    responses = await asyncio.gather(*(client.post("/v1/cases", json=body) for _ in range(20)))
    assert {r.status_code for r in responses} <= {200, 202}
    ids = {r.json()["id"] for r in responses}
    assert len(ids) == 1
    case = await poll(client, ids.pop())
    assert case["status"] == "done"
    assert app.state.manager.solves == solves + 1


async def test_wait_answers_the_finished_case(client: httpx.AsyncClient) -> None:
    r = await client.post("/v1/cases", params={"wait": 30}, json=case_body(crank_offset_mm=-5))
    assert r.status_code == 200
    assert r.json()["status"] == "done"
    assert r.json()["summary"]["geometry"]["crank_offset_mm"] == pytest.approx(-5.0)


@pytest.mark.parametrize("wait", [-1, 61])
async def test_wait_is_bounded(client: httpx.AsyncClient, wait: float) -> None:
    r = await client.post("/v1/cases", params={"wait": wait}, json=case_body())
    assert r.status_code == 422
    assert r.json()["errors"][0]["loc"] == ["query", "wait"]


async def test_components_not_asked_for_are_absent_not_zero(client: httpx.AsyncClient) -> None:
    body = case_body(crank_offset_mm=8, options={"crank_step_deg": 2, "components": ["rings"]})
    case = await solved(client, body)
    summary = case["summary"]
    assert summary["components"] == ["rings"]
    assert set(summary["power_loss_W"]) == {"rings", "total"}
    assert summary["power_loss_W"]["total"] == summary["power_loss_W"]["rings"]
    assert "slap_energy_J" not in summary
    series = (await client.get(f"/v1/cases/{case['id']}/series")).json()
    assert not [k for k in series if k.startswith(("skirt", "conrod_eccentricity"))]
    assert "ring1_min_film_um" in series
    assert "side_force_N" in series


async def test_solver_input_error_fails_the_case_verbatim(
    client: httpx.AsyncClient, app: FastAPI
) -> None:
    body = case_body(operating_point={"speed_rpm": 2000, "load": {"peak_bar": 5}})
    r = await client.post("/v1/cases", params={"wait": 30}, json=body)
    assert r.status_code == 200
    case = r.json()
    assert case["status"] == "failed"
    assert case["error"].startswith("peak_bar = 5.0 is outside its limit (above the motored")
    assert "summary" not in case
    series = await client.get(f"/v1/cases/{case['id']}/series")
    assert series.status_code == 409

    solves = app.state.manager.solves
    again = await client.post("/v1/cases", json=body)  # a failed case is queued again
    assert again.status_code == 202
    assert again.json()["id"] == case["id"]
    assert app.state.manager.solves == solves + 1
    assert (await poll(client, case["id"]))["status"] == "failed"


async def test_corrupt_result_is_a_miss(client: httpx.AsyncClient, app: FastAPI) -> None:
    case = await solved(client, case_body(crank_offset_mm=10.5))
    with app.state.store.engine.begin() as conn:
        blob = conn.execute(
            text("SELECT series FROM case_result WHERE id = :id"), {"id": case["id"]}
        ).scalar_one()
        conn.execute(
            text("UPDATE case_result SET series = :s WHERE id = :id"),
            {"s": bytes([blob[0] ^ 0xFF]) + blob[1:], "id": case["id"]},
        )
    r = await client.get(f"/v1/cases/{case['id']}/series")
    assert r.status_code == 409  # detected, being solved again
    assert "checksum" in r.json()["detail"]
    again = await poll(client, case["id"])
    assert again["status"] == "done"
    assert (await client.get(f"/v1/cases/{case['id']}/series")).status_code == 200

    with app.state.store.engine.begin() as conn:
        conn.execute(
            text("UPDATE case_result SET checksum = 'bad' WHERE id = :id"), {"id": case["id"]}
        )
    r = await client.post("/v1/cases", json=case_body(crank_offset_mm=10.5))
    assert r.status_code == 202
    assert r.headers["x-cache"] == "miss"
    assert (await poll(client, case["id"]))["status"] == "done"


async def test_unknown_id_is_404(client: httpx.AsyncClient) -> None:
    for r in (
        await client.get("/v1/cases/0123456789abcdef0123456789abcdef"),
        await client.get("/v1/cases/0123456789abcdef0123456789abcdef/series"),
        await client.delete("/v1/cases/0123456789abcdef0123456789abcdef"),
    ):
        assert r.status_code == 404
        assert r.headers["content-type"] == "application/problem+json"
        assert r.json()["status"] == 404


async def test_delete_a_finished_case_is_409(client: httpx.AsyncClient) -> None:
    case = await solved(client, case_body(crank_offset_mm=11))
    r = await client.delete(f"/v1/cases/{case['id']}")
    assert r.status_code == 409
    assert "done" in r.json()["detail"]
    assert (await client.get(f"/v1/cases/{case['id']}")).json()["status"] == "done"
