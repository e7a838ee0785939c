"""The engineering-unit models: conversion to the solver, canonical ids, error paths."""

from __future__ import annotations

import dataclasses
import math

import pytest
from pydantic import ValidationError

from api.export import api_field, fields_of
from api.schemas import (
    BearingsSchema,
    CaseCreate,
    EngineSchema,
    RingsSchema,
    SkirtSchema,
)
from api.schemas.paths import CASE_TABLE
from solver.bearings import default_bearings
from solver.params import FuelEnergy, ImepTarget, MeasuredPressure, PeakTarget, SyntheticPressure
from solver.presets import ENGINES, PAPER_L4, load_preset
from solver.rings import PAPER_L4_RINGS
from solver.skirt import PAPER_L4_SKIRT
from tests.conftest import case_body


def _assert_close(a: object, b: object, where: str) -> None:
    """Equal solver inputs, floats to rounding: dataclasses and tuples field by field."""
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        assert type(a) is type(b), where
        for f in dataclasses.fields(a):
            _assert_close(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
    elif isinstance(a, tuple):
        assert isinstance(b, tuple), where
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _assert_close(x, y, f"{where}[{i}]")
    elif isinstance(a, float):
        assert b == pytest.approx(a, rel=1e-12, abs=1e-300), where
    else:
        assert a == b, where


def test_engine_round_trip_is_exact_to_rounding() -> None:
    for engine in ENGINES.values():
        back = EngineSchema.from_solver(engine).to_solver()
        # what the solver uses when the engine leaves a component to its defaults
        expect = dataclasses.replace(
            engine,
            skirt=engine.skirt or PAPER_L4_SKIRT,
            rings=engine.rings or PAPER_L4_RINGS,
            bearings=engine.bearings or default_bearings(engine),
        )
        _assert_close(expect, back, engine.name)


def test_preset_case_matches_the_solver_preset() -> None:
    case = CaseCreate.model_validate(case_body()).to_case()
    assert case.crank_offset == pytest.approx(0.012)
    assert case.engine.crank_train == PAPER_L4.crank_train
    assert case.operating_point.speed == pytest.approx(2000 * math.pi / 30)
    assert case.operating_point.pressure == load_preset("full", 2000.0)


def test_combustion_overrides_sit_on_top_of_the_preset() -> None:
    op = {
        "speed_rpm": 2000,
        "load": "part",
        "combustion": {"start_deg_atdc": -5, "intake_pressure_bar": 0.6},
    }
    pressure = CaseCreate.model_validate(case_body(operating_point=op)).to_case()
    source = pressure.operating_point.pressure
    assert isinstance(source, SyntheticPressure)
    preset = load_preset("part", 2000.0)
    assert source.target == preset.target
    assert source.combustion.start_deg == -5.0
    assert source.combustion.intake_pressure == pytest.approx(0.6e5)
    assert source.combustion.duration_deg == preset.combustion.duration_deg


@pytest.mark.parametrize(
    ("load", "target"),
    [
        ({"peak_bar": 55, "peak_deg_atdc": 14}, PeakTarget(55e5, 14.0)),
        ({"imep_bar": 9.5}, ImepTarget(9.5e5)),
        ({"fuel_energy_J": 900}, FuelEnergy(900.0)),
    ],
)
def test_targets_use_the_full_load_burn(load: dict[str, float], target: object) -> None:
    op = {"speed_rpm": 3000, "load": load}
    source = CaseCreate.model_validate(case_body(operating_point=op)).to_case()
    pressure = source.operating_point.pressure
    assert isinstance(pressure, SyntheticPressure)
    assert pressure.combustion == load_preset("full", 3000.0).combustion
    got = pressure.target
    assert type(got) is type(target)
    assert vars(got) == pytest.approx(vars(target))


def test_trace_in_bar_to_pascal() -> None:
    trace = {
        "crank_deg": [10.0 * k for k in range(72)],
        "pressure_bar": [1.0 + k for k in range(72)],
    }
    op = {"speed_rpm": 2000, "load": {"trace": trace}}
    pressure = CaseCreate.model_validate(case_body(operating_point=op)).to_case()
    source = pressure.operating_point.pressure
    assert isinstance(source, MeasuredPressure)
    assert source.pressure[3] == pytest.approx(4.0e5)
    assert len(source.crank_deg) == 72


def test_trace_length_is_bounded() -> None:
    n = 20_001
    trace = {"crank_deg": [720.0 * k / n for k in range(n)], "pressure_bar": [1.0] * n}
    with pytest.raises(ValidationError, match="at most 20000"):
        CaseCreate.model_validate(
            case_body(operating_point={"speed_rpm": 2000, "load": {"trace": trace}})
        )


def test_canonical_id_ignores_spelling_not_physics() -> None:
    base = CaseCreate.model_validate(case_body()).case_id()
    same = [
        case_body(crank_offset_mm=12.0000000000001),
        case_body(operating_point={"load": {"preset": "full"}, "speed_rpm": 2000.0}),
        case_body(options={"components": []}),
        case_body(options={"crank_step_deg": 1.0, "components": []}),
    ]
    for body in same:
        assert CaseCreate.model_validate(body).case_id() == base, body
    different = [
        case_body(crank_offset_mm=12.001),
        case_body(options={"components": ["skirt"]}),
        # no options: every built component is solved, which is other physics
        {k: v for k, v in case_body().items() if k != "options"},
        case_body(
            operating_point={"speed_rpm": 2000, "load": "full", "combustion": {"wiebe_m": 2.5}}
        ),
    ]
    for body in different:
        assert CaseCreate.model_validate(body).case_id() != base, body


def test_components_are_ordered_and_unique() -> None:
    case = CaseCreate.model_validate(case_body(options={"components": ["rings", "skirt", "rings"]}))
    assert case.options.components == ["skirt", "rings"]


def test_resolved_request_validates_again_to_the_same_id() -> None:
    case = CaseCreate.model_validate(
        case_body(engine={"preset": "paper-l4-1.5", "masses": {"piston_kg": 0.25}})
    )
    dumped = case.model_dump(mode="json")
    assert dumped["engine"]["masses"]["piston_kg"] == 0.25
    assert dumped["operating_point"]["load"] == "full"
    assert CaseCreate.model_validate(dumped).case_id() == case.case_id()


@pytest.mark.parametrize(
    ("path", "loc", "scale"),
    [
        ("crank_offset", ("crank_offset_mm",), 1e3),
        ("engine.crank_train.rod_length", ("engine", "crank_train", "rod_length_mm"), 1e3),
        ("engine.crank_train.bore", ("engine", "crank_train", "bore_mm"), 1e3),
        ("engine.masses.piston", ("engine", "masses", "piston_kg"), 1.0),
        (
            "operating_point.pressure.combustion.duration_deg",
            ("operating_point", "combustion", "duration_deg"),
            1.0,
        ),
        (
            "operating_point.pressure.combustion.intake_pressure",
            ("operating_point", "combustion", "intake_pressure_bar"),
            1e-5,
        ),
        (
            "operating_point.pressure.pressure",
            ("operating_point", "load", "trace", "pressure_bar"),
            1e-5,
        ),
        ("operating_point.speed", ("operating_point", "speed_rpm"), 30.0 / math.pi),
        ("options.crank_step_deg", ("options", "crank_step_deg"), 1.0),
        ("engine.skirt.geometry.clearance", ("engine", "skirt", "radial_clearance_um"), 1e6),
        ("engine.skirt.lubricant.viscosity", ("engine", "skirt", "viscosity_mPa_s"), 1e3),
        (
            "engine.rings.rings[1].lands[0].width",
            ("engine", "rings", "rings", 1, "lands", 0, "width_mm"),
            1e3,
        ),
        (
            "engine.bearings.mains[2].clearance",
            ("engine", "bearings", "mains", 2, "radial_clearance_um"),
            1e6,
        ),
    ],
)
def test_solver_paths_map_to_api_paths(path: str, loc: tuple[str, ...], scale: float) -> None:
    got_loc, field = api_field(path, CASE_TABLE)
    assert got_loc == loc
    assert field.scale == pytest.approx(scale)


@pytest.mark.parametrize(
    ("field", "loc", "scale"),
    [
        (
            "rings[1].lands[0].profile.crown_height",
            ("rings", 1, "lands", 0, "crown_height_um"),
            1e6,
        ),
        ("rings[2].gap_area", ("rings", 2, "end_gap_area_mm2"), 1e6),
        ("land_volumes[1]", ("land_volumes_cm3", 1), 1e6),
        ("kappa", ("kappa",), 1.0),
    ],
)
def test_ring_pack_fields_map_to_api_paths(
    field: str, loc: tuple[str | int, ...], scale: float
) -> None:
    got_loc, api = api_field(field, fields_of(RingsSchema))
    assert got_loc == loc
    assert api.scale == pytest.approx(scale)


def test_component_limits_are_in_the_openapi_schema() -> None:
    skirt = SkirtSchema.model_json_schema()["properties"]["radial_clearance_um"]
    assert (skirt["exclusiveMinimum"], skirt["exclusiveMaximum"]) == (0, 1000)
    assert skirt["default"] == pytest.approx(PAPER_L4_SKIRT.geometry.clearance * 1e6)
    ring = RingsSchema.model_json_schema()["$defs"]["RingSchema"]["properties"]["tension_N"]
    assert (ring["minimum"], ring["maximum"]) == (0, 2000)
    mains = BearingsSchema.model_json_schema()["properties"]["mains"]
    assert mains["maxItems"] >= 5
