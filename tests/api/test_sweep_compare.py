"""Offsets compared at equal work: a sweep's cells at offsets other than 0 hold the IMEP
their load gives at 0 mm (issue 15), unless the request asks for the loads as given."""

from __future__ import annotations

import pytest

from api.sweep_schemas import OptimizeCreate, SweepCreate
from solver.case import run_case

BASE = {"engine": "paper-l4-1.5", "options": {"components": [], "crank_step_deg": 2.0}}
POINTS = [{"speed_rpm": 2000, "load": "full"}, {"speed_rpm": 2000, "load": "part"}]


def _sweep(**extra) -> SweepCreate:
    return SweepCreate.model_validate(
        {
            "base": BASE,
            "crank_offsets_mm": [0, 25],
            "operating_points": POINTS,
            "objective": None,
            **extra,
        }
    )


def _imep(case) -> float:
    return run_case(case.to_case()).pressure_info["imep"] * 1e-5  # [Pa] -> bar


def test_a_full_load_cell_holds_the_imep_of_its_zero_offset():
    cells = {(j, x): case for j, x, case in _sweep().cells()}
    zero, offset = cells[(0, 0.0)], cells[(0, 25.0)]
    assert zero.operating_point.model_dump(mode="json")["load"] == "full"
    # the peak-held full load loses work with the offset; the held cell does not
    peak_held = _sweep(compare_at="as_given").cells()[1][2]
    assert _imep(peak_held) < 0.99 * _imep(zero)
    # the IMEP is met to the synthetic model's own tolerance and the grid's quadrature
    assert _imep(offset) == pytest.approx(_imep(zero), rel=2e-3)


def test_part_load_holds_its_imep_already_and_is_left_as_given():
    cells = {(j, x): case for j, x, case in _sweep().cells()}
    assert cells[(1, 25.0)].operating_point == cells[(1, 0.0)].operating_point


def test_the_comparison_is_part_of_the_sweep_and_the_optimisation():
    assert _sweep().sweep_id() != _sweep(compare_at="as_given").sweep_id()
    opt = OptimizeCreate.model_validate(
        {"base": {**BASE, "options": {"components": ["rings"]}}, "operating_points": POINTS}
    )
    assert opt.compare_at == "equal_imep"


@pytest.mark.parametrize(
    "load", [{"peak_bar": 490.0}, {"fuel_energy_J": 99999.0}, {"peak_bar": 1.5}]
)
def test_a_load_that_cannot_be_held_at_equal_imep_is_left_as_given(load):
    """A load whose 0 mm IMEP is past what a load may ask for (or that the synthetic
    cycle cannot meet) keeps its own target at every offset: the sweep is accepted and
    its cells fail or solve as the 0 mm cell does (schemathesis found the 500)."""
    req = SweepCreate.model_validate(
        {
            "base": BASE,
            "crank_offsets_mm": [0, 5],
            "operating_points": [{"speed_rpm": 2000, "load": load}],
            "objective": None,
        }
    )
    loads = [case.operating_point.model_dump(mode="json")["load"] for _, _, case in req.cells()]
    assert loads[0] == loads[1]
