"""POST /v1/bearings/steady: the route answers what the solver computes, in API units."""

from __future__ import annotations

import math

import httpx
import pytest

from solver.bearings.journal import JournalBearing, steady_journal

pytestmark = pytest.mark.anyio

BEARING = {
    "diameter_mm": 50,
    "length_mm": 18,
    "radial_clearance_um": 25,
    "viscosity_mPa_s": 10,
    "speed_rpm": 3000,
}


async def test_a_load_gives_the_eccentricity_the_solver_finds(client: httpx.AsyncClient) -> None:
    r = await client.post("/v1/bearings/steady", json={**BEARING, "load_N": 5000})
    assert r.status_code == 200, r.text
    body = r.json()
    ref = steady_journal(
        JournalBearing(0.050, 0.018, 25e-6, 0.010), 3000 * math.pi / 30, load_N=5000.0
    )
    assert body["load_N"] == pytest.approx(5000.0, rel=1e-3)
    assert body["eccentricity_ratio"] == pytest.approx(ref.eccentricity_ratio, rel=1e-9)
    assert body["min_film_um"] == pytest.approx(25.0 * (1 - ref.eccentricity_ratio), rel=1e-9)
    # Raimondi-Boyd: S = (R/c)^2 mu N / P
    s = (25e-3 / 25e-6) ** 2 * 0.010 * 50.0 / (5000 / (0.018 * 0.050))
    assert body["sommerfeld"] == pytest.approx(s, rel=1e-3)
    assert body["power_W"] == pytest.approx(body["friction_torque_Nm"] * 3000 * math.pi / 30)
    assert body["solve_ms"] > 0.0  # speed is a benchmark (benchmarks/reynolds.py), not a test


async def test_the_eccentricity_round_trips_to_the_load(client: httpx.AsyncClient) -> None:
    r1 = await client.post("/v1/bearings/steady", json={**BEARING, "eccentricity_ratio": 0.6})
    load = r1.json()["load_N"]
    r2 = await client.post("/v1/bearings/steady", json={**BEARING, "load_N": load})
    assert r2.json()["eccentricity_ratio"] == pytest.approx(0.6, abs=1e-3)


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"load_N": 5000, "eccentricity_ratio": 0.5}, None),
        ({}, None),
        ({"load_N": -1}, "load_N"),
        ({"load_N": 1e7}, "load_N"),
        ({"load_N": 100, "diameter_mm": 20, "radial_clearance_um": 1500}, "radial_clearance_um"),
        ({"load_N": 100, "unknown": 1}, "unknown"),
    ],
)
async def test_bad_bearings_are_422_naming_the_field(
    client: httpx.AsyncClient, change: dict[str, float], field: str | None
) -> None:
    r = await client.post("/v1/bearings/steady", json={**BEARING, **change})
    assert r.status_code == 422, r.text
    if field is not None:
        locs = [e["loc"][-1] for e in r.json()["errors"]]
        assert field in locs
