import math

import pytest

from solver.params import Case, OperatingPoint
from solver.presets import PAPER_L4, load_preset


@pytest.fixture
def engine():
    return PAPER_L4


@pytest.fixture
def train():
    return PAPER_L4.crank_train


def full_load_case(offset_mm: float = 0.0, rpm: float = 2000.0, step_deg: float = 1.0) -> Case:
    from solver.params import Options

    op = OperatingPoint(speed=rpm * math.pi / 30.0, pressure=load_preset("full", rpm))
    # the crank train alone: these tests are about kinematics, pressure and loads
    return Case(PAPER_L4, op, offset_mm * 1e-3, Options(crank_step_deg=step_deg, components=()))
