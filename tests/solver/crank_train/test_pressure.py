"""Cylinder pressure: targets met, the trace periodic, measured traces round-trip."""

import math

import numpy as np
import pytest

from solver.crank_train.kinematics import crank_geometry, cylinder_volume, kinematics
from solver.crank_train.pressure import cylinder_pressure
from solver.params import (
    Combustion,
    FuelEnergy,
    ImepTarget,
    InputError,
    MeasuredPressure,
    PeakTarget,
    SyntheticPressure,
)

THETA = np.radians(np.arange(720.0))


def imep_from_pdv(geom, p, theta=THETA):
    """Net IMEP from the 1 deg series: closed trapezoid of p dV over the displacement."""
    vol = cylinder_volume(geom, kinematics(geom, theta, 1.0).Y)
    dv = np.diff(np.append(vol, vol[0]))
    return np.sum(0.5 * (p + np.roll(p, -1)) * dv) / geom.displacement


@pytest.mark.parametrize("offset_mm", [0.0, 12.0, 25.0])
@pytest.mark.parametrize("peak_bar", [30.0, 45.0, 70.0])
def test_a_peak_target_is_met_on_the_output_grid(train, offset_mm, peak_bar):
    geom = crank_geometry(train, offset_mm * 1e-3)
    src = SyntheticPressure(Combustion(), PeakTarget(peak_bar * 1e5))
    p = cylinder_pressure(src, geom, THETA).p
    assert p.max() == pytest.approx(peak_bar * 1e5, rel=0.01)


@pytest.mark.parametrize("offset_mm", [0.0, 20.0])
@pytest.mark.parametrize("angle", [8.0, 15.0])
def test_a_peak_angle_target_places_the_peak_after_the_true_tdc(train, offset_mm, angle):
    geom = crank_geometry(train, offset_mm * 1e-3)
    src = SyntheticPressure(Combustion(), PeakTarget(55e5, angle))
    theta = np.radians(np.arange(0.0, 720.0, 0.25))
    trace = cylinder_pressure(src, geom, theta)
    assert trace.p.max() == pytest.approx(55e5, rel=0.01)
    firing_tdc = 360.0 + math.degrees(geom.tdc)
    assert np.degrees(theta[np.argmax(trace.p)]) - firing_tdc == pytest.approx(angle, abs=0.3)
    assert trace.info["peak_deg_atdc"] == pytest.approx(angle, abs=0.05)


@pytest.mark.parametrize("imep_bar", [3.0, 9.5, 12.0])
@pytest.mark.parametrize("offset_mm", [0.0, 15.0])
def test_an_imep_target_is_met_by_p_dv(train, imep_bar, offset_mm):
    geom = crank_geometry(train, offset_mm * 1e-3)
    src = SyntheticPressure(Combustion(), ImepTarget(imep_bar * 1e5))
    p = cylinder_pressure(src, geom, THETA).p
    assert imep_from_pdv(geom, p) == pytest.approx(imep_bar * 1e5, rel=0.01)


def test_the_motored_cycle_compresses_polytropically(train):
    """Without fuel and IVC at BDC: p_TDC = p_int CR^n (zero offset: BDC 180 deg before)."""
    geom = crank_geometry(train, 0.0)
    comb = Combustion(ivc_deg=-180.0, polytropic_index=1.3)
    p = cylinder_pressure(SyntheticPressure(comb, FuelEnergy(0.0)), geom, THETA).p
    assert p[360] == pytest.approx(comb.intake_pressure * train.compression_ratio**1.3, rel=1e-6)
    # compression and expansion are the same polytrope: symmetric about TDC
    np.testing.assert_allclose(p[360 - 100 : 360], p[361 : 361 + 100][::-1], rtol=1e-9)


def test_more_fuel_raises_the_work_linearly(train):
    geom = crank_geometry(train, 0.0)
    imeps = [
        imep_from_pdv(
            geom, cylinder_pressure(SyntheticPressure(Combustion(), FuelEnergy(q)), geom, THETA).p
        )
        for q in (0.0, 400.0, 800.0)
    ]
    assert imeps[2] - imeps[1] == pytest.approx(imeps[1] - imeps[0], rel=1e-9)
    assert imeps[1] > imeps[0]


def test_the_synthetic_trace_is_continuous_and_periodic(train):
    geom = crank_geometry(train, 0.012)
    theta = np.radians(np.arange(0.0, 720.0, 0.1))
    p = cylinder_pressure(SyntheticPressure(Combustion(), PeakTarget(50e5)), geom, theta).p
    jumps = np.abs(np.diff(np.append(p, p[0])))
    # the steepest rise of a 50 bar cycle is ~2 bar/deg: under 0.3 bar per 0.1 deg
    assert jumps.max() < 0.3e5
    assert p.min() > 0.3e5


def test_a_measured_trace_round_trips(train):
    geom = crank_geometry(train, 0.0)
    fine = np.radians(np.arange(0.0, 720.0, 0.5))
    truth = cylinder_pressure(SyntheticPressure(Combustion(), PeakTarget(45e5)), geom, fine).p
    nodes = truth[::2]  # every 1 deg
    trace = MeasuredPressure(tuple(np.arange(720.0)), tuple(nodes))
    again = cylinder_pressure(trace, geom, fine).p
    np.testing.assert_allclose(again[::2], nodes, rtol=1e-12)
    # between the nodes the spline stays within 0.5 % of the peak
    assert np.max(np.abs(again - truth)) < 5e-3 * truth.max()


def test_a_measured_trace_is_phased_to_the_true_firing_tdc(train):
    geom = crank_geometry(train, 0.020)
    deg = np.arange(0.0, 720.0, 2.0)
    bump = 1e5 + 40e5 * np.exp(-(((deg - 370.0) / 15.0) ** 2))
    theta = np.radians(np.arange(0.0, 720.0, 0.1))
    p = cylinder_pressure(MeasuredPressure(tuple(deg), tuple(bump)), geom, theta).p
    peak_deg = np.degrees(theta[np.argmax(p)])
    assert peak_deg == pytest.approx(370.0 + math.degrees(geom.tdc), abs=0.15)


def test_a_trace_with_both_ends_given_must_be_periodic(train):
    geom = crank_geometry(train, 0.0)
    deg = np.linspace(0.0, 720.0, 73)
    p = 1e5 + 1e5 * np.sin(np.radians(deg) / 2) ** 2
    cylinder_pressure(MeasuredPressure(tuple(deg), tuple(p)), geom, THETA)
    p_bad = p.copy()
    p_bad[-1] = 3e5
    with pytest.raises(InputError, match="periodic"):
        cylinder_pressure(MeasuredPressure(tuple(deg), tuple(p_bad)), geom, THETA)


@pytest.mark.parametrize(
    ("deg", "p", "field"),
    [
        ([0, 10, 5, *range(20, 720, 10)], None, "operating_point.pressure.crank_deg"),
        (list(range(0, 720, 10)), -1.0, "operating_point.pressure.pressure"),
        (list(range(0, 400, 10)), None, "operating_point.pressure.crank_deg"),
        ([0, 10, 20], None, "operating_point.pressure.crank_deg"),
    ],
)
def test_bad_traces_are_refused_naming_the_field(train, deg, p, field):
    geom = crank_geometry(train, 0.0)
    pressures = [2e5 if p is None else p * 1e5] * len(deg)
    with pytest.raises(InputError) as err:
        cylinder_pressure(MeasuredPressure(tuple(map(float, deg)), tuple(pressures)), geom, THETA)
    assert err.value.path == field
