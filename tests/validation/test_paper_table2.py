"""The paper's Table 2: max/mean bearing loads, full load, 2000 rpm (Cho et al. 2003).

The paper gives no pressure trace. The ``full`` preset at 2000 rpm was fitted with
two parameters (peak pressure and start of combustion, burn held at 70 deg) to the
zero-offset con-rod load, 18.0 kN max and 2.85 kN mean: that fit is held to 3 %.
The main bearings are then predictions, with crank unbalance and counterweights
from design practice (api.defaults.DEFAULTS): the issue asks for 10 %. The
paper's Table 2 repeats its values to three digits, so 3 % and 10 % are the
tolerances of the fit and of an unknown-input prediction, not of the table.
"""

import pytest

from api import export
from solver.case import run_case
from solver.paper import TABLE2
from tests.solver.conftest import full_load_case

NAMES = ("conrod", "main1", "main2", "main3")


def loads(offset_mm):
    bearings = export.summary(run_case(full_load_case(offset_mm)))["bearings"]
    return {n: (bearings[n]["max_load_kN"], bearings[n]["mean_load_kN"]) for n in NAMES}


def test_the_calibrated_full_load_meets_the_con_rod_load_at_zero_offset():
    got = loads(0)["conrod"]
    assert got[0] == pytest.approx(18.0, rel=0.03)
    assert got[1] == pytest.approx(2.85, rel=0.03)


@pytest.mark.parametrize("offset_mm", sorted(TABLE2))
@pytest.mark.parametrize("bearing", ["main1", "main2", "main3"])
def test_main_bearings_are_predicted_within_ten_percent(offset_mm, bearing):
    got = loads(offset_mm)[bearing]
    paper = TABLE2[offset_mm][NAMES.index(bearing)]
    assert got[0] == pytest.approx(paper[0], rel=0.10)
    assert got[1] == pytest.approx(paper[1], rel=0.10)


@pytest.mark.parametrize("offset_mm", sorted(TABLE2))
def test_the_con_rod_load_follows_the_paper_at_every_offset(offset_mm):
    got = loads(offset_mm)["conrod"]
    paper = TABLE2[offset_mm][0]
    assert got[0] == pytest.approx(paper[0], rel=0.03)
    assert got[1] == pytest.approx(paper[1], rel=0.03)


def test_the_offset_barely_moves_the_max_con_rod_load():
    """The paper's finding: 5-25 mm change the max con-rod load by under 3 %."""
    maxima = [loads(o)["conrod"][0] for o in (5, 9, 12, 15, 20, 25)]
    assert (max(maxima) - min(maxima)) / max(maxima) < 0.03
    assert max(abs(m / loads(0)["conrod"][0] - 1.0) for m in maxima) < 0.03
