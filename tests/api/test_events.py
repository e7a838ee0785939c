"""Server-sent events of cases and sweeps against a live uvicorn: one worker, so what is
submitted behind a slower case is seen queued, then running, then done (the events
come from JobManager.subscribe and the SweepManager's own listeners)."""

from __future__ import annotations

import asyncio
import json
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from api.routes.sweeps import _events
from tests.conftest import case_body, start_server, stop_server, wait_healthy

pytestmark = pytest.mark.server

BLOCKER = case_body(
    crank_offset_mm=3.0, options={"components": ["rings", "bearings"], "bearing_method": "fd"}
)
"""About 2.5 s of solving (and the worker's warm-up before it): what the others queue behind."""
RINGS = {"components": ["rings"]}
"""About 1 s of solving: long enough to be seen running."""


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    proc, url = start_server(tmp_path_factory.mktemp("events") / "events.db", workers=1)
    try:
        wait_healthy(proc, url)
        yield url
    finally:
        stop_server(proc)


def read_events(
    http: httpx.Client, path: str, params: dict[str, Any] | None = None
) -> tuple[list[dict[str, Any]], list[str], httpx.Response]:
    """The ``status`` events of a stream (read to its end) and its comment lines."""
    events: list[dict[str, Any]] = []
    comments: list[str] = []
    with http.stream("GET", path, params=params, timeout=180.0) as r:
        kind = None
        for line in r.iter_lines():
            if line.startswith(":"):
                comments.append(line)
            elif line.startswith("event: "):
                kind = line.removeprefix("event: ")
            elif line.startswith("data: "):
                assert kind == "status", line
                events.append({**json.loads(line.removeprefix("data: ")), "_at": time.monotonic()})
    return events, comments, r


def _statuses(events: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The events without their arrival times."""
    return [{k: v for k, v in e.items() if k != "_at"} for e in events]


def _collapsed(events: list[dict[str, Any]]) -> list[str]:
    out: list[str] = []
    for e in events:
        if not out or out[-1] != e["status"]:
            out.append(e["status"])
    return out


def test_a_case_is_seen_queued_running_done(server: str, tmp_path: Path) -> None:
    with httpx.Client(base_url=server, timeout=30.0) as http:
        assert http.post("/v1/cases", json=BLOCKER).status_code in (200, 202)
        r = http.post("/v1/cases", json=case_body(crank_offset_mm=4.0, options=RINGS))
        assert r.status_code == 202, r.text
        path = r.headers["location"] + "/events"
        events, comments, response = read_events(http, path, {"heartbeat_s": 0.3})
        assert response.status_code == 200
        assert response.headers["content-type"].startswith("text/event-stream")
        assert response.headers["cache-control"] == "no-cache"
        assert _collapsed(events) == ["queued", "running", "done"], events
        progress = [e["progress"] for e in events]
        assert progress == sorted(progress)
        assert _statuses(events)[-1] == {"status": "done", "progress": 1.0}
        # queued behind the blocker with nothing else to say: a heartbeat where that wait
        # was longer than two of them (a fast machine can end the blocker sooner; the
        # heartbeat itself is held in test_a_quiet_stream_sends_heartbeats)
        waited = events[1]["_at"] - events[0]["_at"]
        assert ": heartbeat" in comments or waited < 0.6, (waited, comments)
        # a finished case: its one terminal event, and the stream ends
        events, _, _ = read_events(http, path)
        assert _statuses(events) == [{"status": "done", "progress": 1.0}]


def test_a_quiet_stream_sends_heartbeats() -> None:
    """Longer than ``heartbeat_s`` without news, the stream says ``: heartbeat``; the
    stream's generator alone, on a state that stays queued for 0.35 s from its first
    read, so no machine is too fast for it."""

    async def stream() -> list[Any]:
        loop = asyncio.get_running_loop()
        first: list[float] = []

        async def read() -> tuple[str, float]:
            first.append(loop.time())
            return ("queued", 0.0) if loop.time() - first[0] < 0.35 else ("done", 1.0)

        return [e async for e in _events(read, lambda _wake: lambda: None, heartbeat_s=0.1)]

    sent = asyncio.run(stream())
    assert [e.event for e in sent if e.event] == ["status", "status"]  # queued, done
    assert any(e.comment == "heartbeat" for e in sent)  # at 0.1 s (later on a busy machine)


def test_a_sweep_is_seen_in_order(server: str) -> None:
    with httpx.Client(base_url=server, timeout=30.0) as http:
        assert http.post("/v1/cases", json={**BLOCKER, "crank_offset_mm": 5.0}).status_code == 202
        r = http.post(
            "/v1/sweeps",
            json={
                "base": {"engine": "paper-l4-1.5", "options": RINGS},
                "crank_offsets_mm": [0, 10],
                "operating_points": [{"speed_rpm": 2000, "load": "full"}],
                "objective": "rings",
                "max_evaluations": 3,
            },
        )
        assert r.status_code == 202, r.text
        events, _, response = read_events(http, r.headers["location"] + "/events")
        assert response.headers["content-type"].startswith("text/event-stream")
        assert _collapsed(events) == ["queued", "running", "done"], events
        progress = [e["progress"] for e in events]
        assert progress == sorted(progress)
        assert len(events) >= 4  # progress between: two cells, then the refinement
        assert _statuses(events)[-1] == {"status": "done", "progress": 1.0}
        assert http.get(r.headers["location"]).json()["status"] == "done"


def test_many_listeners_of_one_case(server: str) -> None:
    """Two clients on one case each see it through to the end; a missing id is 404."""
    with httpx.Client(base_url=server, timeout=30.0) as http:
        r = http.post("/v1/cases", json=case_body(crank_offset_mm=6.0, options=RINGS))
        path = r.headers["location"] + "/events"
        seen: list[list[str]] = []

        def listen() -> None:
            with httpx.Client(base_url=server) as own:
                seen.append(_collapsed(read_events(own, path)[0]))

        threads = [threading.Thread(target=listen) for _ in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=180)
        assert len(seen) == 2
        assert all(s[-1] == "done" for s in seen), seen
        assert http.get("/v1/cases/0123456789abcdef/events").status_code == 404


def _frames(http: httpx.Client, path: str, headers: dict[str, str], stop_after: int | None):
    """The raw events of a stream as dicts of their fields; closed after ``stop_after``."""
    frames: list[dict[str, str]] = []
    with http.stream("GET", path, headers=headers, timeout=180.0) as r:
        status = r.status_code
        frame: dict[str, str] = {}
        for line in r.iter_lines():
            if not line:
                if frame:
                    frames.append(frame)
                    frame = {}
                    if stop_after is not None and len(frames) >= stop_after:
                        break  # the client goes away mid-stream
                continue
            if line.startswith(":"):
                continue
            key, _, value = line.partition(": ")
            frame[key] = value
    return status, frames


def test_a_client_reconnecting_mid_stream_resumes_after_its_last_event(server: str) -> None:
    """sse-starlette framing: ``id:`` on every event, ``retry:`` on the first; a client
    that drops the connection and comes back with ``Last-Event-ID`` is not sent the state
    it had, and one that had the terminal event is told 204 (stop reconnecting)."""
    with httpx.Client(base_url=server, timeout=30.0) as http:
        assert http.post("/v1/cases", json={**BLOCKER, "crank_offset_mm": 7.0}).status_code in (
            200,
            202,
        )
        r = http.post("/v1/cases", json=case_body(crank_offset_mm=7.5, options=RINGS))
        path = r.headers["location"] + "/events"
        status, [first] = _frames(http, path, {}, stop_after=1)
        assert status == 200
        assert first["event"] == "status"
        assert first["retry"] == "2000"
        state = json.loads(first["data"])
        assert first["id"] == f"{state['status']}:{state['progress']:.6f}"

        status, rest = _frames(http, path, {"Last-Event-ID": first["id"]}, stop_after=None)
        assert status == 200
        assert rest, "the resumed stream ends with the terminal event"
        assert rest[0]["id"] != first["id"]  # not the state the client already had
        assert all("id" in f for f in rest)
        assert json.loads(rest[-1]["data"])["status"] == "done"

        status, after = _frames(http, path, {"Last-Event-ID": rest[-1]["id"]}, stop_after=None)
        assert (status, after) == (204, [])
