"""Bad input answers 422 problem details naming the field (``loc``), value and limit."""

from __future__ import annotations

from typing import Any

import httpx
import pytest

from tests.conftest import case_body

pytestmark = pytest.mark.anyio

PRESET = "paper-l4-1.5"


async def _errors(client: httpx.AsyncClient, body: Any = None, **kw: Any) -> list[dict[str, Any]]:
    r = (
        await client.post("/v1/cases", json=body, **kw)
        if body is not None
        else await client.post("/v1/cases", **kw)
    )
    assert r.status_code == 422, r.text
    assert r.headers["content-type"] == "application/problem+json"
    problem = r.json()
    assert problem["status"] == 422
    assert problem["title"]
    assert problem["type"]
    assert problem["detail"]
    errors: list[dict[str, Any]] = problem["errors"]
    return errors


def _locs(errors: list[dict[str, Any]]) -> list[list[Any]]:
    return [e["loc"] for e in errors]


async def test_negative_bore(client: httpx.AsyncClient) -> None:
    body = case_body(engine={"preset": PRESET, "crank_train": {"bore_mm": -75.5}})
    [err] = await _errors(client, body)
    assert err["loc"] == ["body", "engine", "crank_train", "bore_mm"]
    assert err["input"] == -75.5
    assert "greater than 0" in err["msg"]


async def test_nan_in_raw_json(client: httpx.AsyncClient) -> None:
    raw = (
        '{"engine": "paper-l4-1.5", "operating_point": {"speed_rpm": 2000, "load": "full"},'
        ' "crank_offset_mm": NaN}'
    )
    errors = await _errors(
        client, content=raw.encode(), headers={"content-type": "application/json"}
    )
    assert _locs(errors) == [["body", "crank_offset_mm"]]
    assert errors[0]["type"] == "finite_number"


async def test_infinity_in_a_trace(client: httpx.AsyncClient) -> None:
    deg = ", ".join(str(10.0 * k) for k in range(72))
    bar = ", ".join(["1.0"] * 71 + ["Infinity"])
    raw = (
        '{"engine": "paper-l4-1.5", "operating_point": {"speed_rpm": 2000, "load": '
        f'{{"trace": {{"crank_deg": [{deg}], "pressure_bar": [{bar}]}}}}}}}}'
    )
    errors = await _errors(
        client, content=raw.encode(), headers={"content-type": "application/json"}
    )
    assert errors[0]["loc"] == ["body", "operating_point", "load", "trace", "pressure_bar", 71]


async def test_unknown_field(client: httpx.AsyncClient) -> None:
    errors = await _errors(client, case_body(crank_ofset_mm=12))
    assert ["body", "crank_ofset_mm"] in _locs(errors)
    assert errors[0]["type"] == "extra_forbidden"


async def test_unknown_section_field(client: httpx.AsyncClient) -> None:
    body = case_body(engine={"preset": PRESET, "masses": {"piston_g": 240}})
    assert _locs(await _errors(client, body)) == [["body", "engine", "masses", "piston_g"]]


async def test_crank_offset_past_feasibility(client: httpx.AsyncClient) -> None:
    [err] = await _errors(client, case_body(crank_offset_mm=40))
    assert err["loc"] == ["body", "crank_offset_mm"]
    assert err["input"] == 40.0
    assert "crank_offset_mm = 40.0" in err["msg"]
    assert "mm" in err["msg"].split("limit")[1]  # the limit, in the API's unit


async def test_offset_locks_a_short_rod(client: httpx.AsyncClient) -> None:
    body = case_body(
        engine={
            "preset": PRESET,
            "crank_train": {
                "rod_length_mm": 60,
                "keep_displacement": False,
                "liner_bottom_height_mm": 200,
            },
        },
        crank_offset_mm=25,
    )
    [err] = await _errors(client, body)
    assert err["loc"] == ["body", "crank_offset_mm"]
    assert "crank locks" in err["msg"]


async def test_rod_shorter_than_crank(client: httpx.AsyncClient) -> None:
    body = case_body(engine={"preset": PRESET, "crank_train": {"rod_length_mm": 40}})
    [err] = await _errors(client, body)
    assert err["loc"] == ["body", "engine", "crank_train", "rod_length_mm"]
    assert "41.75" in err["msg"]


async def test_wrong_type(client: httpx.AsyncClient) -> None:
    body = case_body(operating_point={"speed_rpm": "fast", "load": "full"})
    assert _locs(await _errors(client, body)) == [["body", "operating_point", "speed_rpm"]]


async def test_unknown_preset(client: httpx.AsyncClient) -> None:
    [err] = await _errors(client, case_body(engine="paper-v8"))
    assert err["loc"] == ["body", "engine"]
    assert "paper-v8" in err["msg"]
    assert PRESET in err["msg"]
    [err] = await _errors(client, case_body(engine={"preset": "paper-v8"}))
    assert err["loc"] == ["body", "engine", "preset"]


@pytest.mark.parametrize(
    ("load", "loc"),
    [
        ("half", ["body", "operating_point", "load"]),
        ({"peak_bar": 55, "imep_bar": 9}, ["body", "operating_point", "load"]),
        ({"peak_bar": 900}, ["body", "operating_point", "load", "peak_bar"]),
        (
            {"imep_bar": 9, "peak_deg_atdc": 10},
            ["body", "operating_point", "load", "peak_deg_atdc"],
        ),
        (
            {"trace": {"crank_deg": [0, 1], "pressure_bar": [1, 1]}},
            ["body", "operating_point", "load", "trace", "crank_deg"],
        ),
    ],
)
async def test_bad_load(client: httpx.AsyncClient, load: Any, loc: list[Any]) -> None:
    body = case_body(operating_point={"speed_rpm": 2000, "load": load})
    assert loc in _locs(await _errors(client, body))


async def test_trace_checks_of_the_solver(client: httpx.AsyncClient) -> None:
    deg = [10.0 * k for k in range(72)]
    deg[5] = deg[4]  # not increasing
    load = {"trace": {"crank_deg": deg, "pressure_bar": [1.0] * 72}}
    [err] = await _errors(client, case_body(operating_point={"speed_rpm": 2000, "load": load}))
    assert err["loc"] == ["body", "operating_point", "load", "trace", "crank_deg"]
    assert "strictly increase" in err["msg"]


async def test_combustion_bounds_and_trace(client: httpx.AsyncClient) -> None:
    op = {"speed_rpm": 2000, "load": "full", "combustion": {"polytropic_index": 2.0}}
    assert _locs(await _errors(client, case_body(operating_point=op))) == [
        ["body", "operating_point", "combustion", "polytropic_index"]
    ]
    trace = {"crank_deg": [10.0 * k for k in range(72)], "pressure_bar": [1.0] * 72}
    op = {"speed_rpm": 2000, "load": {"trace": trace}, "combustion": {"wiebe_a": 4}}
    assert _locs(await _errors(client, case_body(operating_point=op))) == [
        ["body", "operating_point", "combustion"]
    ]


async def test_crank_step_must_divide_the_firing_interval(client: httpx.AsyncClient) -> None:
    [err] = await _errors(client, case_body(options={"crank_step_deg": 0.7}))
    assert err["loc"] == ["body", "options", "crank_step_deg"]


async def test_unknown_component(client: httpx.AsyncClient) -> None:
    errors = await _errors(client, case_body(options={"components": ["skirt", "valves"]}))
    assert ["body", "options", "components", 1] in _locs(errors)


async def test_firing_order(client: httpx.AsyncClient) -> None:
    body = case_body(engine={"preset": PRESET, "crankshaft": {"firing_order": [1, 3, 3, 2]}})
    assert _locs(await _errors(client, body)) == [["body", "engine", "crankshaft", "firing_order"]]


async def test_not_json(client: httpx.AsyncClient) -> None:
    errors = await _errors(
        client, content=b"{not json", headers={"content-type": "application/json"}
    )
    assert errors[0]["type"] == "json_invalid"


async def test_body_over_the_limit_is_413(client: httpx.AsyncClient) -> None:
    big = b'{"pad": "' + b"x" * (5 * 1024 * 1024) + b'"}'
    r = await client.post("/v1/cases", content=big, headers={"content-type": "application/json"})
    assert r.status_code == 413
    assert r.headers["content-type"] == "application/problem+json"
