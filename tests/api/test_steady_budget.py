"""The steady bearing under the solve time limit and off the event loop (issue 19,
finding 5). On main before, it solved inside the API process: the largest grid took
26 s whatever ``DESAXE_SOLVE_TIMEOUT_S`` said, and thirty small ones at once held
``/health`` for 4 s."""

from __future__ import annotations

import asyncio
import time
from pathlib import Path

import pytest

from api.main import create_app
from api.settings import Settings
from tests.api.conftest import serving

pytestmark = pytest.mark.anyio

BEARING = {
    "diameter_mm": 50,
    "length_mm": 20,
    "radial_clearance_um": 25,
    "viscosity_mPa_s": 10,
    "speed_rpm": 3000,
    "eccentricity_ratio": 0.6,
}


async def test_the_largest_grid_stops_at_the_solve_time_limit(tmp_path: Path) -> None:
    # a limit under what the largest grid takes on any machine (0.15 s on a fast 2-core
    # one, 2026-12-24, where 0.2 s let it finish; 0.9 s on a busy one), several times a
    # small grid's few milliseconds, so that it is always met
    settings = Settings(database_url=f"sqlite:///{tmp_path / 's.db'}", workers=1,
                        solve_timeout_s=0.05)  # fmt: skip
    async with serving(create_app(settings)) as c:
        small = await c.post("/v1/bearings/steady", json=BEARING)
        assert small.status_code == 200, small.text
        t0 = time.monotonic()
        r = await c.post(
            "/v1/bearings/steady", json={**BEARING, "n_circumferential": 720, "n_axial": 200}
        )
        took = time.monotonic() - t0
        assert r.status_code == 504, r.text
        assert "0.05 s" in r.json()["detail"]
        assert "720 x 200" in r.json()["detail"]
        assert "coarser grid" in r.json()["detail"]
        assert took < 20.0  # the limit is 0.05 s; generous for a busy machine (was 26 s+)
        again = await c.post("/v1/bearings/steady", json=BEARING)  # the worker is free again
        assert again.status_code == 200


async def test_many_small_ones_leave_health_answering(tmp_path: Path) -> None:
    settings = Settings(database_url=f"sqlite:///{tmp_path / 'h.db'}", workers=1)
    async with serving(create_app(settings)) as c:
        assert (await c.post("/v1/bearings/steady", json=BEARING)).status_code == 200
        many = [
            asyncio.create_task(
                c.post("/v1/bearings/steady", json={**BEARING, "speed_rpm": 1000 + k})
            )
            for k in range(30)
        ]
        await asyncio.sleep(0.2)
        t0 = time.monotonic()
        health = await c.get("/health")
        took = time.monotonic() - t0
        codes = [r.status_code for r in await asyncio.gather(*many)]
        assert health.status_code == 200
        assert took < 3.0, took  # (was 4 s on a quiet machine)
        assert set(codes) <= {200, 503}, codes  # at most 4 per worker wait; the rest 503
        assert 503 in codes
        assert codes.count(200) >= 5
