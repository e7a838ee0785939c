"""A reduced reproduction of Cho et al. (2003): the paper's qualitative conclusions.

Two speeds (1500 and 4000 rpm), three offsets (0, 15, 25 mm), full load at both and
part load at 1500 rpm, every component, mobility bearings (within 0.3 % of FD on the
con-rod film and 0.02 % on the torque, README "Engine bearings"), 2 deg crank step
(the skirt at 2 deg is within 1 % of 1 deg, tests/solver/skirt/test_skirt.py). What the
paper concludes, held as orderings, which the step and the method do not move:

* the skirt loss falls with the offset at low speed and part load (its Table 3: 35 %
  less at 15 mm, 17 % at 25 mm, 1500 rpm part load; here 1.6 % and 15 %);
* the offset of least skirt loss moves lower as the speed rises at full load (the
  paper: about 15 mm at 1500 rpm, 5 mm at 4000 rpm; on this grid 15 and 0 mm);
* the offset saves more at low speed and part load than at high speed and full load;
* the ring-pack and bearing losses change by under 5 % across the offsets (the paper's
  Figs. 5 and 7: almost unchanged; here under 1 %).

Nine solves, about 12 s on the 2-core development machine (timed while others worked).
"""

from __future__ import annotations

import math

import pytest

from api import export
from solver.case import run_case
from solver.params import Case, OperatingPoint, Options
from solver.presets import PAPER_L4, load_preset

OFFSETS_MM = (0.0, 15.0, 25.0)
POINTS = ((1500.0, "part"), (1500.0, "full"), (4000.0, "full"))
OPTIONS = Options(
    crank_step_deg=2.0, components=("skirt", "rings", "bearings"), bearing_method="mobility"
)

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def losses() -> dict[tuple[float, str, float], dict[str, float]]:
    """Mean friction power [W] per component, by (rpm, load, offset): nine solves."""
    out = {}
    for rpm, load in POINTS:
        op = OperatingPoint(rpm * math.pi / 30.0, load_preset(load, rpm))
        for offset in OFFSETS_MM:
            result = run_case(Case(PAPER_L4, op, offset * 1e-3, OPTIONS))
            out[(rpm, load, offset)] = export.summary(result)["power_loss_W"]
    return out


def skirt(losses, rpm, load):
    return [losses[(rpm, load, o)]["skirt"] for o in OFFSETS_MM]


def test_the_skirt_loss_falls_with_the_offset_at_low_speed_and_part_load(losses):
    p0, p15, p25 = skirt(losses, 1500.0, "part")
    assert p15 < p0
    assert p25 < p15


def test_the_best_full_load_offset_moves_lower_as_the_speed_rises(losses):
    best = {
        rpm: OFFSETS_MM[min(range(3), key=skirt(losses, rpm, "full").__getitem__)]
        for rpm in (1500.0, 4000.0)
    }
    assert best[1500.0] > 0.0  # an offset helps at low speed
    assert best[4000.0] < best[1500.0]


def test_the_offset_saves_most_at_low_speed_and_part_load(losses):
    def saving(rpm, load):
        p = skirt(losses, rpm, load)
        return (p[0] - p[2]) / p[0]  # reduction rate at 25 mm, as in Table 3

    assert saving(1500.0, "part") > saving(1500.0, "full") > saving(4000.0, "full")
    assert saving(4000.0, "full") < 0.0  # a large offset costs at high speed, full load


@pytest.mark.parametrize("component", ["rings", "bearings"])
@pytest.mark.parametrize("point", POINTS, ids=lambda p: f"{p[0]:g}-{p[1]}")
def test_ring_and_bearing_losses_change_by_under_five_percent(losses, component, point):
    values = [losses[(*point, o)][component] for o in OFFSETS_MM]
    assert (max(values) - min(values)) / min(values) < 0.05
