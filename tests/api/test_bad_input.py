"""Bad input over HTTP (issue 8): each answered 4xx with the field named, none solved.

Every row is one request that the service must refuse before it queues a solve:
422 with the bad field's path in ``errors[].loc`` and in ``detail``, 415 for a body
that is not JSON, 413 for one over the size limit. After all of them the service
still answers ``/health`` and solves a good case.
"""

from __future__ import annotations

import asyncio
import json
from dataclasses import dataclass, field
from typing import Any

import httpx
import pytest

from api.schemas import MAX_PROFILE_POINTS, MAX_TRACE_POINTS
from tests.api.conftest import poll
from tests.conftest import case_body

pytestmark = pytest.mark.anyio

PRESET = "paper-l4-1.5"
GOOD_TRACE = {"crank_deg": [10.0 * k for k in range(72)], "pressure_bar": [1.0] * 72}


@dataclass(frozen=True)
class Bad:
    """One bad request: a JSON body (or raw bytes), the status and the field path."""

    name: str
    body: Any = None
    raw: bytes | None = None
    content_type: str = "application/json"
    status: int = 422
    loc: tuple[Any, ...] = ()
    says: str = ""
    """A piece of the message (value or limit) that must be in the problem's text."""
    path: str = "/v1/cases"
    headers: dict[str, str] = field(default_factory=dict)


def _engine(**sections: Any) -> dict[str, Any]:
    return case_body(engine={"preset": PRESET, **sections})


def _load(load: Any) -> dict[str, Any]:
    return case_body(operating_point={"speed_rpm": 2000, "load": load})


def _with(components: list[str], **changes: Any) -> dict[str, Any]:
    body = case_body(**changes)
    body["options"] = {"crank_step_deg": 1, "components": components}
    return body


def _raw(op: str = '{"speed_rpm": 2000, "load": "full"}', offset: str = "12") -> bytes:
    text = f'{{"engine": "{PRESET}", "operating_point": {op}, "crank_offset_mm": {offset}}}'
    return text.encode()


def _trace(deg: list[float], bar: list[float]) -> dict[str, Any]:
    return _load({"trace": {"crank_deg": deg, "pressure_bar": bar}})


_DEG = [10.0 * k for k in range(72)]
_BACKWARDS = [*_DEG[:10], 85.0, *_DEG[11:]]  # 100 deg replaced by 85, after 90
_OPEN_ENDS = [10.0 * k for k in range(73)]  # 0..720 inclusive
_SPARSE = [40.0 * k for k in range(18)]
_HUGE = MAX_TRACE_POINTS + 1
_RING = {
    "name": "x",
    "width_mm": 1.0,
    "tension_N": 5.0,
    "end_gap_area_mm2": 0.1,
    "lands": [{"width_mm": 1.0}],
}
_STEADY = {
    "diameter_mm": 50,
    "length_mm": 18,
    "radial_clearance_um": 25,
    "viscosity_mPa_s": 10,
    "speed_rpm": 3000,
    "load_N": 5000,
}

BODY = ("body",)
ENG = ("body", "engine")
CT = (*ENG, "crank_train")
OP = ("body", "operating_point")
TRACE = (*OP, "load", "trace")
SKIRT = (*ENG, "skirt")
RINGS = (*ENG, "rings")
BEARINGS = (*ENG, "bearings")

CASES: list[Bad] = [
    # lengths and masses: negative, zero, inconsistent
    Bad("negative bore", _engine(crank_train={"bore_mm": -75.5}), loc=(*CT, "bore_mm")),
    Bad("zero stroke", _engine(crank_train={"stroke_mm": 0}), loc=(*CT, "stroke_mm")),
    Bad("zero rod", _engine(crank_train={"rod_length_mm": 0}), loc=(*CT, "rod_length_mm")),
    Bad(
        "rod shorter than the crank",
        _engine(crank_train={"rod_length_mm": 40}),
        loc=(*CT, "rod_length_mm"),
        says="41.75",
    ),
    Bad(
        "negative piston mass",
        _engine(masses={"piston_kg": -0.2}),
        loc=(*ENG, "masses", "piston_kg"),
    ),
    Bad(
        "zero bearing diameter",
        _engine(conrod_bearing={"diameter_mm": 0}),
        loc=(*ENG, "conrod_bearing", "diameter_mm"),
    ),
    Bad(
        "bore of a ship",
        _engine(crank_train={"bore_mm": 5000}),
        loc=(*CT, "bore_mm"),
        says="500",
    ),
    # geometric feasibility (docs/model.md §Feasibility)
    Bad("offset past the liner", case_body(crank_offset_mm=40), loc=("body", "crank_offset_mm")),
    Bad(
        "offset past it, negative", case_body(crank_offset_mm=-40), loc=("body", "crank_offset_mm")
    ),
    Bad(
        "offset locks the crank",
        _engine(
            crank_train={
                "rod_length_mm": 60,
                "keep_displacement": False,
                "liner_bottom_height_mm": 200,
            }
        )
        | {"crank_offset_mm": 25},
        loc=("body", "crank_offset_mm"),
        says="crank locks",
    ),
    # numbers that are not finite, or not physical
    Bad("NaN offset", raw=_raw(offset="NaN"), loc=("body", "crank_offset_mm"), says="finite"),
    Bad(
        "Infinity speed",
        raw=_raw(op='{"speed_rpm": Infinity, "load": "full"}'),
        loc=(*OP, "speed_rpm"),
        says="finite",
    ),
    Bad("1e400 overflows to inf", raw=_raw(offset="1e400"), loc=("body", "crank_offset_mm")),
    Bad(
        "1e308 speed",
        case_body(operating_point={"speed_rpm": 1e308, "load": "full"}),
        loc=(*OP, "speed_rpm"),
        says="20000",
    ),
    Bad("1e308 offset", case_body(crank_offset_mm=1e308), loc=("body", "crank_offset_mm")),
    Bad(
        "1e308 skirt clearance",
        _engine(skirt={"radial_clearance_um": 1e308}),
        loc=(*SKIRT, "radial_clearance_um"),
    ),
    Bad(
        "-Infinity in a ring",
        raw=(
            f'{{"engine": {{"preset": "{PRESET}", "rings": {{"rings": '
            '[{"tension_N": -Infinity}, {}, {}]}}, '
            '"operating_point": {"speed_rpm": 2000, "load": "full"}}'
        ).encode(),
        loc=(*RINGS, "rings", 0, "tension_N"),
    ),
    Bad(
        "zero speed",
        case_body(operating_point={"speed_rpm": 0, "load": "full"}),
        loc=(*OP, "speed_rpm"),
    ),
    Bad(
        "negative speed",
        case_body(operating_point={"speed_rpm": -2000, "load": "full"}),
        loc=(*OP, "speed_rpm"),
    ),
    Bad(
        "peak pressure of a gun",
        _load({"peak_bar": 900}),
        loc=(*OP, "load", "peak_bar"),
        says="500",
    ),
    Bad(
        "polytropic index 2",
        case_body(
            operating_point={
                "speed_rpm": 2000,
                "load": "full",
                "combustion": {"polytropic_index": 2.0},
            }
        ),
        loc=(*OP, "combustion", "polytropic_index"),
    ),
    # wrong types
    Bad(
        "speed as a word",
        case_body(operating_point={"speed_rpm": "fast", "load": "full"}),
        loc=(*OP, "speed_rpm"),
    ),
    Bad("offset as a list", case_body(crank_offset_mm=[12]), loc=("body", "crank_offset_mm")),
    Bad("engine as a number", case_body(engine=42), loc=ENG),
    Bad(
        "components as a string",
        case_body(options={"components": "skirt"}),
        loc=("body", "options", "components"),
    ),
    Bad(
        "ring width as a string",
        _engine(rings={"rings": [{"width_mm": "wide"}, {}, {}]}),
        loc=(*RINGS, "rings", 0, "width_mm"),
    ),
    Bad("unknown preset", case_body(engine="paper-v8"), loc=ENG, says="paper-v8"),
    Bad("unknown load", _load("half"), loc=(*OP, "load"), says="half"),
    Bad(
        "unknown component",
        case_body(options={"components": ["valves"]}),
        loc=("body", "options", "components", 0),
    ),
    # unknown fields, top level and nested, in the new sections too
    Bad("unknown top-level field", case_body(crank_ofset_mm=12), loc=("body", "crank_ofset_mm")),
    Bad(
        "unknown operating-point field",
        case_body(operating_point={"speed_rpm": 2000, "load": "full", "rpm": 2000}),
        loc=(*OP, "rpm"),
    ),
    Bad(
        "unknown option",
        case_body(options={"step_deg": 1}),
        loc=("body", "options", "step_deg"),
    ),
    Bad("unknown engine section", _engine(valvetrain={"lift_mm": 9}), loc=(*ENG, "valvetrain")),
    Bad("unknown crank-train field", _engine(crank_train={"bore": 75}), loc=(*CT, "bore")),
    Bad(
        "unknown skirt field",
        _engine(skirt={"clearance_um": 25}),
        loc=(*SKIRT, "clearance_um"),
    ),
    Bad(
        "unknown ring field",
        _engine(rings={"rings": [{"tension": 9}, {}, {}]}),
        loc=(*RINGS, "rings", 0, "tension"),
    ),
    Bad(
        "unknown ring-face field",
        _engine(rings={"rings": [{"lands": [{"crown_um": 3}]}, {}, {}]}),
        loc=(*RINGS, "rings", 0, "lands", 0, "crown_um"),
    ),
    Bad(
        "unknown bearing field",
        _engine(bearings={"conrod": {"clearance_um": 30}}),
        loc=(*BEARINGS, "conrod", "clearance_um"),
    ),
    Bad(
        "unknown steady-bearing field",
        {**_STEADY, "temperature_C": 90},
        path="/v1/bearings/steady",
        loc=("body", "temperature_C"),
    ),
    # the new sections' limits
    Bad(
        "zero skirt clearance",
        _engine(skirt={"radial_clearance_um": 0}),
        loc=(*SKIRT, "radial_clearance_um"),
    ),
    Bad(
        "skirt clearance of a millimetre",
        _engine(skirt={"radial_clearance_um": 1000}),
        loc=(*SKIRT, "radial_clearance_um"),
        says="1000",
    ),
    Bad(
        "zero skirt land stiffness",
        _engine(skirt={"land_stiffness_N_per_um": 0}),
        loc=(*SKIRT, "land_stiffness_N_per_um"),
    ),
    Bad(
        "barrel profile going back",
        _engine(skirt={"profile_z_mm": [0, 10, 5, 28], "profile_drop_um": [20, 0, 0, 9]}),
        loc=(*SKIRT, "profile_z_mm", 2),
        says="increase",
    ),
    Bad(
        "barrel profile one drop short",
        _engine(skirt={"profile_z_mm": [0, 14, 28], "profile_drop_um": [20, 0]}),
        loc=(*SKIRT, "profile_drop_um"),
    ),
    Bad(
        "barrel profile too long",
        _engine(
            skirt={
                "profile_z_mm": [0.01 * k for k in range(MAX_PROFILE_POINTS + 1)],
                "profile_drop_um": [1.0] * (MAX_PROFILE_POINTS + 1),
            }
        ),
        loc=(*SKIRT, "profile_z_mm"),
        says=str(MAX_PROFILE_POINTS),
    ),
    Bad(
        "four rings",
        _engine(rings={"rings": [_RING] * 4, "land_volumes_cm3": [0.5] * 3}),
        loc=(*RINGS, "rings"),
    ),
    Bad(
        "faces wider than the ring",
        _engine(rings={"rings": [{"width_mm": 1.0}, {}, {}]}),
        loc=(*RINGS, "rings", 0, "lands"),
        says="ring width 1.0 mm",
    ),
    Bad(
        "a land volume missing",
        _engine(rings={"land_volumes_cm3": [0.5]}),
        loc=(*RINGS, "land_volumes_cm3"),
        says="2 volumes for 3 rings",
    ),
    Bad(
        "a land height missing",
        _engine(rings={"land_heights_mm": [3.5]}),
        loc=(*RINGS, "land_heights_mm"),
        says="2 heights for 3 rings",
    ),
    Bad(
        "a land of 80 mm",
        _engine(rings={"land_heights_mm": [3.5, 80]}),
        loc=(*RINGS, "land_heights_mm", 1),
    ),
    Bad("gamma of 20", _engine(rings={"gamma": 20}), loc=(*RINGS, "gamma")),
    Bad("kappa of 2.5", _engine(rings={"kappa": 2.5}), loc=(*RINGS, "kappa")),
    Bad(
        "face table short of the edge",
        _engine(
            rings={
                "rings": [
                    {"lands": [{"table_z_over_width": [0, 0.5], "table_drop_um": [3, 0]}]},
                    {},
                    {},
                ]
            }
        ),
        loc=(*RINGS, "rings", 0, "lands", 0, "table_z_over_width"),
        says="cover",
    ),
    Bad(
        "face table without drops",
        _engine(rings={"rings": [{"lands": [{"table_z_over_width": [0, 1]}]}, {}, {}]}),
        loc=(*RINGS, "rings", 0, "lands", 0, "table_drop_um"),
    ),
    Bad(
        "con-rod clearance past 0.01 D",
        _with(
            ["bearings"],
            engine={"preset": PRESET, "bearings": {"conrod": {"radial_clearance_um": 500}}},
        ),
        loc=(*BEARINGS, "conrod", "radial_clearance_um"),
        says="450",
    ),
    Bad(
        "three mains for four cylinders",
        _with(
            ["bearings"],
            engine={"preset": PRESET, "bearings": {"mains": [{}, {}, {"viscosity_mPa_s": 5}]}},
        ),
        loc=(*BEARINGS, "mains"),
        says="1 or 5",
    ),
    Bad(
        "negative feed pressure",
        _engine(bearings={"conrod": {"feed_pressure_bar": -1}}),
        loc=(*BEARINGS, "conrod", "feed_pressure_bar"),
    ),
    Bad(
        "massless pin with the skirt",
        _with(["skirt"], engine={"preset": PRESET, "masses": {"pin_kg": 0}}),
        loc=(*ENG, "masses", "pin_kg"),
    ),
    # pressure traces: empty, short, backwards, not periodic, gaps, huge
    Bad("empty trace", _trace([], []), loc=(*TRACE, "crank_deg")),
    Bad("trace of two points", _trace([0, 1], [1, 1]), loc=(*TRACE, "crank_deg")),
    Bad(
        "trace going backwards",
        _trace(_BACKWARDS, [1.0] * 72),
        loc=(*TRACE, "crank_deg"),
        says="strictly increase",
    ),
    Bad(
        "trace not periodic",
        _trace(_OPEN_ENDS, [1.0] * 72 + [3.0]),
        loc=(*TRACE, "pressure_bar"),
        says="periodic",
    ),
    Bad(
        "trace with 40 deg gaps",
        _trace(_SPARSE, [1.0] * 18),
        loc=(*TRACE, "crank_deg"),
        says="cover the cycle",
    ),
    Bad(
        "trace lengths differ",
        _trace(_DEG, [1.0] * 71),
        loc=(*TRACE, "pressure_bar"),
    ),
    Bad(
        "trace past 720 deg", _trace([*_DEG[:-1], 800.0], [1.0] * 72), loc=(*TRACE, "crank_deg", 71)
    ),
    Bad(
        "negative pressure in a trace",
        _trace(_DEG, [1.0] * 40 + [-1.0] + [1.0] * 31),
        loc=(*TRACE, "pressure_bar", 40),
    ),
    Bad(
        "huge trace",
        _trace([720.0 * k / _HUGE for k in range(_HUGE)], [1.0] * _HUGE),
        loc=(*TRACE, "crank_deg"),
        says=str(MAX_TRACE_POINTS),
    ),
    Bad(
        "combustion with a trace",
        case_body(
            operating_point={
                "speed_rpm": 2000,
                "load": {"trace": GOOD_TRACE},
                "combustion": {"wiebe_a": 4},
            }
        ),
        loc=(*OP, "combustion"),
    ),
    # grids and steps: no request asks for an hours-long solve
    Bad(
        "crank step of 0.01 deg",
        case_body(options={"crank_step_deg": 0.01}),
        loc=("body", "options", "crank_step_deg"),
    ),
    Bad(
        "fine step with the skirt",
        _with(["skirt"]) | {"options": {"crank_step_deg": 0.1, "components": ["skirt"]}},
        loc=("body", "options", "crank_step_deg"),
        says="0.25",
    ),
    Bad(
        "crank step of 100 deg",
        case_body(options={"crank_step_deg": 100}),
        loc=("body", "options", "crank_step_deg"),
    ),
    Bad(
        "step not dividing the firing interval",
        case_body(options={"crank_step_deg": 0.7}),
        loc=("body", "options", "crank_step_deg"),
    ),
    Bad(
        "firing order repeats",
        _engine(crankshaft={"firing_order": [1, 3, 3, 2]}),
        loc=(*ENG, "crankshaft", "firing_order"),
    ),
    Bad(
        "twenty cylinders",
        _engine(crankshaft={"firing_order": list(range(1, 21))}),
        loc=(*ENG, "crankshaft", "firing_order"),
    ),
    Bad(
        "steady-bearing grid of a million nodes",
        {**_STEADY, "n_circumferential": 100_000},
        path="/v1/bearings/steady",
        loc=("body", "n_circumferential"),
    ),
    Bad(
        "steady bearing with no clearance",
        {**_STEADY, "radial_clearance_um": 0},
        path="/v1/bearings/steady",
        loc=("body", "radial_clearance_um"),
    ),
    # the body itself
    Bad(
        "text/plain body",
        raw=json.dumps(case_body()).encode(),
        content_type="text/plain",
        status=415,
        says="application/json",
    ),
    Bad(
        "form body",
        raw=b"engine=paper-l4-1.5",
        content_type="application/x-www-form-urlencoded",
        status=415,
        says="application/json",
    ),
    Bad("malformed JSON", raw=b'{"engine": "paper-l4-1.5",', loc=BODY, says="line 1, column 27"),
    Bad("empty body", raw=b"", loc=BODY),
    Bad("JSON array", raw=b"[1, 2, 3]", loc=BODY),
    Bad(
        "body over the size limit",
        raw=b'{"pad": "' + b"x" * (5 * 1024 * 1024) + b'"}',
        status=413,
        says="limit",
    ),
]


def _problem(r: httpx.Response, bad: Bad) -> dict[str, Any]:
    assert r.status_code == bad.status, (bad.name, r.status_code, r.text[:500])
    assert r.headers["content-type"] == "application/problem+json", bad.name
    problem: dict[str, Any] = r.json()
    assert problem["status"] == bad.status
    assert problem["title"]
    assert problem["detail"]
    return problem


async def _send(client: httpx.AsyncClient, bad: Bad) -> httpx.Response:
    headers = {**bad.headers}
    if bad.raw is not None:
        headers["content-type"] = bad.content_type
        return await client.post(bad.path, content=bad.raw, headers=headers)
    return await client.post(bad.path, json=bad.body, headers=headers)


def test_the_table_is_big_enough() -> None:
    assert len(CASES) >= 40
    assert len({bad.name for bad in CASES}) == len(CASES)


@pytest.mark.parametrize("bad", CASES, ids=[bad.name for bad in CASES])
async def test_bad_input_is_refused_naming_the_field(client: httpx.AsyncClient, bad: Bad) -> None:
    before = (await client.get("/health")).json()
    problem = _problem(await _send(client, bad), bad)
    text = problem["detail"] + " ".join(str(e.get("msg")) for e in problem.get("errors", []))
    if bad.says:
        assert bad.says in text, (bad.name, text)
    if bad.status == 422:
        locs = [tuple(e["loc"]) for e in problem["errors"]]
        assert bad.loc in locs, (bad.name, locs)
        # the detail names the field as a dotted path
        assert ".".join(str(p) for p in bad.loc) in problem["detail"], problem["detail"]
    after = (await client.get("/health")).json()
    assert after["queued"] + after["running"] <= before["queued"] + before["running"], bad.name


async def test_the_service_is_healthy_after_all_of_them(client: httpx.AsyncClient) -> None:
    for bad in CASES:
        assert (await _send(client, bad)).status_code == bad.status, bad.name
    # a cold worker pool says "starting" until it is warm (run alone, this test comes
    # before any solve warmed it): wait that out, then it must be ok, not degraded
    deadline = asyncio.get_running_loop().time() + 300.0
    r = await client.get("/health")
    while r.json()["status"] == "starting" and asyncio.get_running_loop().time() < deadline:
        await asyncio.sleep(0.5)
        r = await client.get("/health")
    assert r.status_code == 200, r.json()
    assert r.json()["status"] == "ok"
    r = await client.post("/v1/cases", json=case_body(crank_offset_mm=3.0))
    assert r.status_code in (200, 202), r.text
    case = await poll(client, r.json()["id"], timeout_s=300.0)  # a cold pool compiles first
    assert case["status"] == "done", case
    assert case["summary"]["geometry"]["crank_offset_mm"] == pytest.approx(3.0)
