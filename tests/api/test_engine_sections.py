"""The skirt, rings and bearings sections of an engine: overrides, round trip, cache key."""

from __future__ import annotations

import asyncio
import copy
import dataclasses
import math
from collections.abc import Iterator
from typing import Any

import httpx
import pytest
from pydantic import ValidationError

from api.schemas import CaseCreate, EngineSchema, _preset_engine
from solver.bearings import default_bearings
from solver.presets import PAPER_L4
from solver.rings import PAPER_L4_RINGS, FaceProfile, Land
from solver.skirt import PAPER_L4_SKIRT
from tests.api.conftest import poll
from tests.conftest import case_body

PRESET = "paper-l4-1.5"
ALL = ["skirt", "rings", "bearings"]


def _case(engine: Any, components: list[str] | None = None, **kw: Any) -> CaseCreate:
    options = {"crank_step_deg": 1, "components": ALL if components is None else components}
    return CaseCreate.model_validate(case_body(engine=engine, options=options, **kw))


def _close(a: Any, b: Any) -> bool:
    """Equal solver inputs with floats equal to the rounding of the unit conversion."""
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        return type(a) is type(b) and all(
            _close(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a)
        )
    if isinstance(a, tuple):
        return isinstance(b, tuple) and len(a) == len(b) and all(map(_close, a, b))
    if isinstance(a, float) and isinstance(b, float):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-300)
    return bool(a == b)


def _loc_of(exc: pytest.ExceptionInfo[ValidationError]) -> list[tuple[Any, ...]]:
    return [tuple(e["loc"]) for e in exc.value.errors()]


# ---------------------------------------------------------------------------
# overrides reach the solver, and only the given fields change


def test_the_api_md_style_override_changes_the_skirt_clearance_alone() -> None:
    case = _case({"preset": PRESET, "skirt": {"radial_clearance_um": 30}}).to_case()
    skirt = case.engine.skirt
    assert skirt is not None
    assert skirt.geometry.clearance == pytest.approx(30e-6, rel=1e-12)
    expect = dataclasses.replace(PAPER_L4_SKIRT.geometry, clearance=skirt.geometry.clearance)
    assert _close(skirt.geometry, expect)
    assert _close(skirt, dataclasses.replace(PAPER_L4_SKIRT, geometry=expect))
    assert _close(case.engine.rings, PAPER_L4_RINGS)


def test_the_skirt_land_stiffness_reaches_the_solver_in_si_and_null_is_rigid() -> None:
    skirt = _case({"preset": PRESET, "skirt": {"land_stiffness_N_per_um": 12.5}}).to_case()
    assert skirt.engine.skirt is not None
    assert skirt.engine.skirt.geometry.land_stiffness == pytest.approx(12.5e6, rel=1e-12)
    rigid = _case({"preset": PRESET, "skirt": {"land_stiffness_N_per_um": None}}).to_case()
    assert rigid.engine.skirt is not None
    assert rigid.engine.skirt.geometry.land_stiffness is None


def test_a_compliant_land_goes_with_the_mass_conserving_film() -> None:
    skirt = {"land_stiffness_N_per_um": 10, "film": "mass_conserving"}
    case = _case({"preset": PRESET, "skirt": skirt}).to_case()
    assert case.engine.skirt is not None
    assert case.engine.skirt.geometry.land_stiffness == pytest.approx(10e6, rel=1e-12)
    assert case.engine.skirt.lubricant.mass_conserving


def test_skirt_radius_and_masses_follow_the_engine() -> None:
    engine = {
        "preset": PRESET,
        "crank_train": {"bore_mm": 80.0},
        "masses": {"piston_kg": 0.3, "pin_kg": 0.07},
    }
    skirt = _case(engine, ["skirt"]).to_case().engine.skirt
    assert skirt is not None
    assert skirt.geometry.radius == pytest.approx(0.040, rel=1e-12)
    assert skirt.inertia.piston_mass == 0.3
    assert skirt.inertia.pin_mass == 0.07


def test_a_list_as_long_as_the_presets_overrides_item_by_item() -> None:
    engine = {"preset": PRESET, "rings": {"rings": [{"tension_N": 12.0}, {}, {}]}}
    pack = _case(engine).to_case().engine.rings
    assert pack is not None
    assert pack.rings[0].tension == 12.0
    top = dataclasses.replace(PAPER_L4_RINGS.rings[0], tension=12.0)
    assert _close(pack, dataclasses.replace(PAPER_L4_RINGS, rings=(top, *PAPER_L4_RINGS.rings[1:])))


def test_a_list_of_another_length_replaces_the_pack() -> None:
    ring = {
        "name": "only",
        "width_mm": 2.0,
        "tension_N": 15.0,
        "end_gap_area_mm2": 0.2,
        "lands": [{"width_mm": 2.0, "crown_height_um": 6.0}],
    }
    engine = {"preset": PRESET, "rings": {"rings": [ring], "land_volumes_cm3": []}}
    pack = _case(engine).to_case().engine.rings
    assert pack is not None
    assert [r.name for r in pack.rings] == ["only"]
    assert pack.land_volumes == ()
    assert _close(pack.viscosity, PAPER_L4_RINGS.viscosity)  # the rest of the pack kept
    # a replacing list must be complete: a partial ring names its missing fields
    with pytest.raises(ValidationError) as exc:
        _case({"preset": PRESET, "rings": {"rings": [{"tension_N": 15.0}]}})
    locs = _loc_of(exc)
    assert ("engine", "rings", "rings", 0, "width_mm") in locs
    assert ("engine", "rings", "rings", 0, "lands") in locs


def test_the_rings_can_feed_each_other_with_their_own_land_heights() -> None:
    engine = {"preset": PRESET, "rings": {"oil_transport": True, "land_heights_mm": [4.0, 3.0]}}
    pack = _case(engine).to_case().engine.rings
    assert pack is not None
    assert pack.oil_transport is True
    assert _close(pack.land_heights, (4e-3, 3e-3))
    default = _case({"preset": PRESET}).to_case().engine.rings
    assert default is None or (default.oil_transport is False and default.land_heights is None)


def test_every_main_overrides_the_presets_single_item() -> None:
    mains = [{}, {}, {"radial_clearance_um": 30.0}, {}, {}]
    engine = {"preset": PRESET, "bearings": {"mains": mains}}
    bearings = _case(engine).to_case().engine.bearings
    assert bearings is not None
    clearances = [b.clearance for b in bearings.mains]
    assert clearances == pytest.approx([20e-6, 20e-6, 30e-6, 20e-6, 20e-6], rel=1e-12)
    assert {b.journal_mass for b in bearings.mains} == {2.68}  # the preset's, kept
    one = _case({"preset": PRESET, "bearings": {"mains": [{"viscosity_mPa_s": 5.0}]}})
    solved_mains = one.to_case().engine.bearings
    assert solved_mains is not None
    assert len(solved_mains.mains) == 5  # one item: every main of four cylinders
    assert {b.viscosity for b in solved_mains.mains} == {5e-3}


def test_bearing_sizes_come_from_the_bearing_sections() -> None:
    engine = {"preset": PRESET, "conrod_bearing": {"diameter_mm": 48.0}}
    bearings = _case(engine).to_case().engine.bearings
    assert bearings is not None
    assert bearings.conrod.diameter == pytest.approx(0.048, rel=1e-12)
    assert bearings.mains[0].diameter == pytest.approx(0.050, rel=1e-12)


def test_a_tabulated_ring_face() -> None:
    land = {"table_z_over_width": [0.0, 0.5, 1.0], "table_drop_um": [6.0, 0.0, 4.0]}
    engine = {"preset": PRESET, "rings": {"rings": [{"lands": [land]}, {}, {}]}}
    pack = _case(engine).to_case().engine.rings
    assert pack is not None
    profile = pack.rings[0].lands[0].profile
    assert profile.table is not None
    assert [z for z, _ in profile.table] == [0.0, 0.5, 1.0]
    assert [d for _, d in profile.table] == pytest.approx([6e-6, 0.0, 4e-6], rel=1e-12)
    # the face's lowest point is where the table says, not the preset's crown
    width = pack.rings[0].lands[0].width
    assert profile.crown(width) == pytest.approx(0.5 * width, abs=width / 1000)


# ---------------------------------------------------------------------------
# GET a preset, POST it back: the same case


def test_api_form_round_trip_of_a_solver_engine_with_every_section() -> None:
    face = FaceProfile(table=((0.0, 3e-6), (0.4, 0.0), (1.0, 5e-6)))
    rings = PAPER_L4_RINGS.rings
    top = type(rings[0])(
        "top", rings[0].width, rings[0].tension, rings[0].gap_area, (Land(rings[0].width, face),)
    )
    bearings = default_bearings(PAPER_L4)
    mains = tuple(
        type(b)(b.diameter, b.width, (18 + j) * 1e-6, b.viscosity, b.journal_mass)
        for j, b in enumerate(bearings.mains)
    )
    engine = type(PAPER_L4)(
        **{
            **vars(PAPER_L4),
            "skirt": PAPER_L4_SKIRT,
            "rings": type(PAPER_L4_RINGS)(**{**vars(PAPER_L4_RINGS), "rings": (top, *rings[1:])}),
            "bearings": type(bearings)(bearings.conrod, mains),
        }
    )
    schema = EngineSchema.from_solver(engine)
    again = EngineSchema.model_validate(schema.model_dump(mode="json"))
    assert again == schema
    back = again.to_solver()
    assert back.rings is not None
    assert back.bearings is not None
    got = back.rings.rings[0].lands[0].profile.table
    assert got is not None
    assert [d for _, d in got] == pytest.approx([3e-6, 0.0, 5e-6], rel=1e-12)
    assert [b.clearance for b in back.bearings.mains] == pytest.approx(
        [b.clearance for b in mains], rel=1e-12
    )


@pytest.mark.anyio
async def test_get_preset_and_post_it_back_gives_the_same_case(
    client: httpx.AsyncClient,
) -> None:
    r = await client.get(f"/v1/presets/{PRESET}")
    assert r.status_code == 200, r.text
    engine = r.json()["engine"]
    assert {"skirt", "rings", "bearings"} <= engine.keys()
    assert engine["skirt"]["radial_clearance_um"] == pytest.approx(
        PAPER_L4_SKIRT.geometry.clearance * 1e6
    )
    assert len(engine["skirt"]["profile_z_mm"]) == len(PAPER_L4_SKIRT.geometry.profile_z)
    assert [ring["name"] for ring in engine["rings"]["rings"]] == ["top", "second", "oil"]
    assert engine["bearings"]["conrod"]["radial_clearance_um"] == pytest.approx(20.0)

    options = {"crank_step_deg": 1, "components": []}
    by_name = await client.post("/v1/cases", json=case_body(options=options))
    by_object = await client.post("/v1/cases", json=case_body(engine=engine, options=options))
    assert by_name.status_code in (200, 202), by_name.text
    assert by_object.status_code in (200, 202), by_object.text
    assert by_object.json()["id"] == by_name.json()["id"]
    # and the same holds for a case that solves every component (not submitted: a
    # full solve takes half a minute)
    assert _case(engine).case_id() == _case(PRESET).case_id()


# ---------------------------------------------------------------------------
# the cache key sees every field


def _leaves(data: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[tuple[Any, ...], Any]]:
    if isinstance(data, dict):
        for key, value in data.items():
            yield from _leaves(value, (*path, key))
    elif isinstance(data, list) and data and isinstance(data[0], (dict, list)):
        for i, value in enumerate(data):
            yield from _leaves(value, (*path, i))
    else:
        yield path, data


def _set(data: dict[str, Any], path: tuple[Any, ...], value: Any) -> dict[str, Any]:
    out = copy.deepcopy(data)
    node: Any = out
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return out


def _get(data: Any, path: tuple[Any, ...]) -> Any:
    for key in path:
        data = data[key]
    return data


def _nudged(value: Any) -> Iterator[Any]:
    """Small changes of a value, for a field whose neighbours may bound it either way."""
    if isinstance(value, bool):
        yield not value
    elif isinstance(value, float):
        if value == 0.0:
            yield from (1e-3, -1e-3)
        else:
            yield from (value * (1 + 1e-3), value * (1 - 1e-3))
    elif isinstance(value, str):
        yield from ("above", "below", "max", "renamed", "mass_conserving", "reynolds")
    elif value is None:
        yield 1.0
        yield [3.0, 3.0]  # a list field left null (the rings' land heights)
    elif isinstance(value, list):  # a list of numbers: nudge its first item
        for first in _nudged(value[0]):
            yield [first, *value[1:]]


def test_every_component_field_changes_the_case_id() -> None:
    preset = _preset_engine()
    base = _case(PRESET).case_id()
    leaves = [
        (path, value)
        for section in ("skirt", "rings", "bearings")
        for path, value in _leaves(preset[section], (section,))
    ]
    assert len(leaves) > 60  # skirt 19, rings 15 + 3 rings x 5 + 4 faces x 5, bearings 8
    ids = {base}
    for path, value in leaves:
        if path[-1] == "table_drop_um":
            continue  # goes with table_z_over_width
        if path[-1] == "table_z_over_width" and value is None:
            face = {"table_z_over_width": [0.0, 1.0], "table_drop_um": [0.0, 1.0]}
            engine = _set(preset, path[:-1], {**_get(preset, path[:-1]), **face})
            case_id = _case(engine).case_id()
            assert case_id not in ids, path
            ids.add(case_id)
            continue
        for candidate in _nudged(value):
            if candidate == value:
                continue
            try:
                case = _case(_set(preset, path, candidate))
            except ValidationError:
                continue  # out of a limit that way: try the other
            break
        else:
            pytest.fail(f"no valid change of {path} = {value!r}")
        case_id = case.case_id()
        assert case_id not in ids, path
        ids.add(case_id)


def test_equal_physics_one_id() -> None:
    base = _case(PRESET).case_id()
    mains = _preset_engine()["bearings"]["mains"] * 5  # every main spelled out, alike
    assert _case({"preset": PRESET, "bearings": {"mains": mains}}).case_id() == base
    assert _case({"preset": PRESET, "skirt": {}, "rings": {}, "bearings": {}}).case_id() == base
    full = {k: v for k, v in _preset_engine().items() if k not in ALL}
    assert _case(full).case_id() == base  # sections left out: the built-in components


# ---------------------------------------------------------------------------
# limits that tie a component to the rest of the engine


def test_limits_of_the_components_solved() -> None:
    fat = {"preset": PRESET, "bearings": {"conrod": {"radial_clearance_um": 500}}}
    with pytest.raises(ValidationError, match=r"< 0.01 D = 450 um") as exc:
        _case(fat, ["bearings"])
    assert _loc_of(exc) == [("engine", "bearings", "conrod", "radial_clearance_um")]
    _case(fat, [])  # a crank-train case does not use the film

    narrow = {"preset": PRESET, "main_bearing": {"width_mm": 1.0}}
    with pytest.raises(ValidationError) as exc:
        _case(narrow, ["bearings"])
    assert _loc_of(exc) == [("engine", "main_bearing", "width_mm")]

    three = {"preset": PRESET, "bearings": {"mains": [{}, {}, {"viscosity_mPa_s": 5.0}]}}
    with pytest.raises(ValidationError, match="1 or 5 items") as exc:
        _case(three, ["bearings"])
    assert _loc_of(exc) == [("engine", "bearings", "mains")]

    no_pin = {"preset": PRESET, "masses": {"pin_kg": 0.0}}
    with pytest.raises(ValidationError) as exc:
        _case(no_pin, ["skirt"])
    assert _loc_of(exc) == [("engine", "masses", "pin_kg")]
    assert _case(no_pin, ["rings"]).to_case().engine.skirt is None


# ---------------------------------------------------------------------------
# the overrides change the physics the solver returns


async def _finished(client: httpx.AsyncClient, body: dict[str, Any]) -> dict[str, Any]:
    r = await client.post("/v1/cases", json=body)
    assert r.status_code in (200, 202), r.text
    case = await poll(client, r.json()["id"], timeout_s=300.0)  # a cold pool compiles first
    assert case["status"] == "done", case
    return case


@pytest.mark.anyio
async def test_ring_tension_and_bearing_clearance_change_the_losses(
    client: httpx.AsyncClient,
) -> None:
    """More ring tension, more ring friction; another con-rod clearance, another least
    film; the rings solve as before under another bearing, and the bearings feel the
    rings' extra friction only through the rod force (the piston's friction is in its
    axial balance): a change of the least film, but a small one."""
    options = {"crank_step_deg": 4, "components": ["rings", "bearings"]}
    tense = {"preset": PRESET, "rings": {"rings": [{"tension_N": 30.0}, {}, {}]}}
    loose = {"preset": PRESET, "bearings": {"conrod": {"radial_clearance_um": 40.0}}}
    base, more, wide = await asyncio.gather(
        *(
            _finished(client, case_body(engine=engine, options=options))
            for engine in (PRESET, tense, loose)
        )
    )
    power = base["summary"]["power_loss_W"]
    assert more["summary"]["power_loss_W"]["rings"] > 1.05 * power["rings"]
    film = base["summary"]["bearings"]["conrod"]["min_film_um"]
    assert math.isfinite(film)
    assert wide["summary"]["bearings"]["conrod"]["min_film_um"] != pytest.approx(film, rel=1e-3)
    assert wide["summary"]["power_loss_W"]["rings"] == pytest.approx(power["rings"], rel=1e-9)
    tense_film = more["summary"]["bearings"]["conrod"]["min_film_um"]
    assert tense_film != film
    assert tense_film == pytest.approx(film, rel=1e-3)
