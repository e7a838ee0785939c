"""A real uvicorn process on 127.0.0.1: submit, poll, series, cache hit."""

from __future__ import annotations

import time

import httpx
import pytest

from tests.conftest import case_body

pytestmark = pytest.mark.server


def test_live_server_round_trip(live_server: str) -> None:
    with httpx.Client(base_url=live_server, timeout=30.0) as http:
        r = http.post("/v1/cases", json=case_body(crank_offset_mm=9))
        assert r.status_code == 202
        location = r.headers["location"]
        deadline = time.monotonic() + 60
        while (case := http.get(location).json())["status"] not in ("done", "failed"):
            assert time.monotonic() < deadline
            time.sleep(0.05)
        assert case["status"] == "done", case
        series = http.get(f"{location}/series", params={"fields": "side_force_N"}).json()
        assert list(series) == ["crank_deg", "side_force_N"]
        assert len(series["crank_deg"]) == 720
        hit = http.post("/v1/cases", json=case_body(crank_offset_mm=9))
        assert hit.status_code == 200
        assert hit.headers["x-cache"] == "hit"
        assert hit.json()["id"] == case["id"]
        assert http.get("/health").json()["workers"] == 1
