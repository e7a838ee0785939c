"""What goes wrong in workers: a crash, a timeout (soft and hard), an InputError,
a cancel. One worker, a 2 s limit, solve functions from ``tests.api.faulty``."""

from __future__ import annotations

import asyncio
import os
import signal
from collections.abc import AsyncIterator

import httpx
import pytest
from fastapi import FastAPI

from api.jobs import LocalExecutor
from api.main import create_app
from api.settings import Settings
from tests.api import faulty
from tests.api.conftest import poll, solved
from tests.conftest import case_body

pytestmark = pytest.mark.anyio

TIMEOUT_S = 2.0


@pytest.fixture(scope="module")
async def faulty_app(tmp_path_factory: pytest.TempPathFactory) -> AsyncIterator[FastAPI]:
    db = tmp_path_factory.mktemp("faulty") / "faulty.db"
    settings = Settings(database_url=f"sqlite:///{db}", workers=1, solve_timeout_s=TIMEOUT_S)
    app = create_app(
        settings,
        executor_factory=lambda s: LocalExecutor(
            s.workers, s.solve_timeout_s, solve_fn=faulty.misbehave
        ),
    )
    async with app.router.lifespan_context(app):
        yield app


@pytest.fixture(scope="module")
async def fclient(faulty_app: FastAPI) -> AsyncIterator[httpx.AsyncClient]:
    transport = httpx.ASGITransport(app=faulty_app)
    async with httpx.AsyncClient(transport=transport, base_url="http://test") as c:
        yield c


async def _failed(client: httpx.AsyncClient, offset: float) -> str:
    r = await client.post("/v1/cases", params={"wait": 60}, json=case_body(crank_offset_mm=offset))
    assert r.status_code == 200, r.text
    assert r.json()["status"] == "failed", r.json()
    error: str = r.json()["error"]
    return error


async def test_input_error_text_passes_verbatim(fclient: httpx.AsyncClient) -> None:
    error = await _failed(fclient, faulty.BAD_INPUT)
    assert error == (
        # the solver's SI error in the request's names and units, as a 422 says it
        "crank_offset_mm = 17.0 is outside its limit (|Co| <= 1 mm): made up for a test"
    )


async def test_cancel_a_running_case_discards_its_result(
    fclient: httpx.AsyncClient, faulty_app: FastAPI
) -> None:
    r = await fclient.post("/v1/cases", json=case_body(crank_offset_mm=faulty.SLOW))
    case_id = r.json()["id"]
    assert (await fclient.get(f"/v1/cases/{case_id}/series")).status_code == 409
    for _ in range(200):  # until the worker has picked it up
        if (await fclient.get(f"/v1/cases/{case_id}")).json()["status"] == "running":
            break
        await asyncio.sleep(0.01)
    r = await fclient.delete(f"/v1/cases/{case_id}")
    assert r.status_code == 200
    assert r.json()["status"] == "cancelled"
    assert (await fclient.delete(f"/v1/cases/{case_id}")).status_code == 200  # idempotent
    await asyncio.sleep(1.5)  # the solve finishes in the worker; its result is dropped
    case = (await fclient.get(f"/v1/cases/{case_id}")).json()
    assert case["status"] == "cancelled"
    assert "summary" not in case
    assert (await fclient.get(f"/v1/cases/{case_id}/series")).status_code == 409
    # a cancelled case submitted again is solved again
    again = await solved(fclient, case_body(crank_offset_mm=faulty.SLOW))
    assert again["id"] == case_id


async def test_cancel_a_queued_case(fclient: httpx.AsyncClient) -> None:
    busy = await fclient.post(
        "/v1/cases",
        json=case_body(
            crank_offset_mm=faulty.SLOW, options={"crank_step_deg": 2, "components": []}
        ),
    )
    queued = await fclient.post("/v1/cases", json=case_body(crank_offset_mm=1.5))
    assert queued.json()["status"] == "queued"
    r = await fclient.delete(f"/v1/cases/{queued.json()['id']}")
    assert r.json()["status"] == "cancelled"
    assert (await poll(fclient, busy.json()["id"]))["status"] == "done"
    await asyncio.sleep(0.2)
    assert (await fclient.get(f"/v1/cases/{queued.json()['id']}")).json()["status"] == "cancelled"


async def test_crashed_worker_fails_the_case_and_the_pool_recovers(
    fclient: httpx.AsyncClient,
) -> None:
    error = await _failed(fclient, faulty.CRASH)
    assert "process died" in error
    await solved(fclient, case_body(crank_offset_mm=2.5))


async def test_a_case_waiting_behind_a_crash_is_solved_by_the_new_pool(
    fclient: httpx.AsyncClient,
) -> None:
    """The one worker takes the crashing case; the next waits in the pool's queue and
    so fails with it when the pool breaks. It never started, so the manager hands it
    to the rebuilt pool instead of failing it with the crash's reason."""
    crash = case_body(
        crank_offset_mm=faulty.CRASH, operating_point={"speed_rpm": 2200, "load": "full"}
    )
    r = await fclient.post("/v1/cases", json=crash)
    assert r.status_code == 202, r.text
    crash_id = r.json()["id"]
    r = await fclient.post("/v1/cases", json=case_body(crank_offset_mm=7.5))
    assert r.status_code == 202, r.text
    waiting = await poll(fclient, r.json()["id"], timeout_s=60)
    assert waiting["status"] == "done", waiting["error"]
    crashed = await poll(fclient, crash_id, timeout_s=60)
    assert crashed["status"] == "failed"
    assert "process died" in crashed["error"]


async def test_a_worker_killed_from_outside_mid_solve(
    fclient: httpx.AsyncClient, faulty_app: FastAPI
) -> None:
    """SIGKILL of the worker's pid while it solves (the OOM killer, an operator): the
    case fails with the reason, the pool is rebuilt, the next case is solved."""
    r = await fclient.post(
        "/v1/cases",
        json=case_body(
            crank_offset_mm=faulty.SLOW, operating_point={"speed_rpm": 2100, "load": "full"}
        ),
    )
    case_id = r.json()["id"]
    executor = faulty_app.state.manager._executor
    for _ in range(3000):  # until the worker has announced its start, with its pid
        pids = [pid for (job, _), pid in executor._pids.items() if job == case_id]
        if pids:
            break
        await asyncio.sleep(0.01)
    assert pids, "the solve never started"
    os.kill(pids[0], signal.SIGKILL)
    failed = await poll(fclient, case_id, timeout_s=60)
    assert failed["status"] == "failed"
    assert "process died" in failed["error"]
    await solved(fclient, case_body(crank_offset_mm=6.5))


async def test_timeout_inside_the_worker(fclient: httpx.AsyncClient) -> None:
    assert await _failed(fclient, faulty.SLOW_FOREVER) == f"timed out after {TIMEOUT_S:g} s"
    await solved(fclient, case_body(crank_offset_mm=3.5))  # the same worker goes on


async def test_a_worker_deaf_to_its_alarm_is_killed(fclient: httpx.AsyncClient) -> None:
    assert await _failed(fclient, faulty.DEAF_FOREVER) == f"timed out after {TIMEOUT_S:g} s"
    await solved(fclient, case_body(crank_offset_mm=4.5))


async def test_full_queue_is_503(faulty_app: FastAPI, fclient: httpx.AsyncClient) -> None:
    manager = faulty_app.state.manager
    manager._max_queue, saved = 1, manager._max_queue
    try:
        first = await fclient.post(
            "/v1/cases",
            json=case_body(
                crank_offset_mm=faulty.SLOW, options={"crank_step_deg": 5, "components": []}
            ),
        )
        assert first.status_code == 202
        r = await fclient.post("/v1/cases", json=case_body(crank_offset_mm=5.5))
        assert r.status_code == 503
        assert r.headers["retry-after"]
        assert r.headers["content-type"] == "application/problem+json"
        await poll(fclient, first.json()["id"])
    finally:
        manager._max_queue = saved
