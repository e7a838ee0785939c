"""Kinematics with offset: closed forms, finite differences, dead centres, volume kept."""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from solver.crank_train.kinematics import crank_geometry, kinematics, max_crank_offset
from solver.params import InputError

OFFSETS_MM = [0.0, 5.0, 9.0, 12.0, 15.0, 20.0, 25.0]
OMEGA = 2000.0 * math.pi / 30.0


def pin_height_by_vector_loop(geom, theta):
    """Independent closed form: crank pin at (Co - rc sin t, rc cos t), pin on x = Cp."""
    xc = geom.crank_offset - geom.crank_radius * np.sin(theta)
    yc = geom.crank_radius * np.cos(theta)
    return yc + np.sqrt(geom.rod_length**2 - (geom.pin_offset - xc) ** 2)


@pytest.mark.parametrize("offset_mm", OFFSETS_MM)
@pytest.mark.parametrize("pin_offset_mm", [0.0, -1.0])
def test_position_matches_the_vector_loop(train, offset_mm, pin_offset_mm):
    geom = crank_geometry(replace(train, pin_offset=pin_offset_mm * 1e-3), offset_mm * 1e-3)
    theta = np.linspace(0.0, 4.0 * math.pi, 1441)
    top = -minimize_scalar(
        lambda t: -pin_height_by_vector_loop(geom, t),
        bounds=(-0.5, 0.5),
        method="bounded",
        options={"xatol": 1e-12},
    ).fun
    expected = top - pin_height_by_vector_loop(geom, theta)
    np.testing.assert_allclose(kinematics(geom, theta, OMEGA).Y, expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("offset_mm", OFFSETS_MM)
def test_velocity_and_acceleration_are_derivatives_of_position(train, offset_mm):
    """Central differences in time, step 1e-4 rad: truncation and round-off < 1e-8."""
    geom = crank_geometry(train, offset_mm * 1e-3)
    theta = np.linspace(0.0, 4.0 * math.pi, 721)
    h = 1e-4
    dt = h / OMEGA

    def Y(t):
        return kinematics(geom, t, OMEGA).Y

    kin = kinematics(geom, theta, OMEGA)
    fd_v = (Y(theta + h) - Y(theta - h)) / (2 * dt)
    fd_a = (Y(theta + h) - 2 * Y(theta) + Y(theta - h)) / dt**2
    assert np.max(np.abs(kin.Yd - fd_v)) / np.max(np.abs(kin.Yd)) < 1e-6
    assert np.max(np.abs(kin.Ydd - fd_a)) / np.max(np.abs(kin.Ydd)) < 1e-6

    def beta(t):
        return kinematics(geom, t, OMEGA).beta

    fd_b = (beta(theta + h) - beta(theta - h)) / (2 * dt)
    fd_bb = (beta(theta + h) - 2 * beta(theta) + beta(theta - h)) / dt**2
    assert np.max(np.abs(kin.beta_d - fd_b)) / np.max(np.abs(kin.beta_d)) < 1e-6
    assert np.max(np.abs(kin.beta_dd - fd_bb)) / np.max(np.abs(kin.beta_dd)) < 1e-6


def test_zero_offset_gives_the_textbook_slider_crank(train):
    """Heywood eq. 2.4: Y = r(1 - cos t) + l(1 - sqrt(1 - (r/l)^2 sin^2 t)) and its rate."""
    geom = crank_geometry(train, 0.0)
    r, l = train.crank_radius, train.rod_length
    assert geom.rod_length == pytest.approx(l, rel=1e-15)
    assert geom.crank_radius == pytest.approx(r, rel=1e-15)
    t = np.linspace(0.0, 4.0 * math.pi, 1441)
    lam = r / l
    root = np.sqrt(1.0 - lam**2 * np.sin(t) ** 2)
    kin = kinematics(geom, t, OMEGA)
    np.testing.assert_allclose(kin.Y, r * (1 - np.cos(t)) + l * (1 - root), atol=1e-13)
    v = r * OMEGA * (np.sin(t) + lam * np.sin(2 * t) / (2 * root))
    np.testing.assert_allclose(kin.Yd, v, atol=1e-12)
    a = r * OMEGA**2 * (np.cos(t) + lam * (np.cos(2 * t) + lam**2 * np.sin(t) ** 4) / root**3)
    np.testing.assert_allclose(kin.Ydd, a, atol=1e-9)
    assert geom.tdc == 0.0
    assert geom.bdc == pytest.approx(math.pi, abs=1e-15)


@pytest.mark.parametrize("keep", [True, False])
@pytest.mark.parametrize("offset_mm", OFFSETS_MM)
def test_dead_centres_are_the_extremes_of_the_pin_height(train, offset_mm, keep):
    # a liner edge out of the way: this is about the kinematics, not the clearance
    free = replace(train, keep_displacement=keep, liner_bottom_height=1.0)
    geom = crank_geometry(free, offset_mm * 1e-3)
    opt = {"xatol": 1e-12}
    tdc = minimize_scalar(
        lambda t: -pin_height_by_vector_loop(geom, t),
        bounds=(-0.5, 0.5),
        method="bounded",
        options=opt,
    )
    bdc = minimize_scalar(
        lambda t: pin_height_by_vector_loop(geom, t),
        bounds=(2.5, 3.8),
        method="bounded",
        options=opt,
    )
    # the extremum is flat: 1e-12 in height is ~1e-5 rad in angle
    assert geom.tdc == pytest.approx(tdc.x, abs=2e-5)
    assert geom.bdc == pytest.approx(bdc.x, abs=2e-5)
    assert geom.stroke == pytest.approx(-tdc.fun - bdc.fun, rel=1e-10)
    # a positive offset makes the down stroke (TDC to BDC) longer than 180 deg
    if offset_mm > 0:
        assert geom.tdc > 0.0
        assert geom.bdc - geom.tdc > math.pi


@pytest.mark.parametrize("offset_mm", OFFSETS_MM)
def test_keep_displacement_keeps_stroke_displacement_and_compression_ratio(train, offset_mm):
    nominal = crank_geometry(train, 0.0)
    geom = crank_geometry(train, offset_mm * 1e-3)
    assert geom.stroke == pytest.approx(train.stroke, rel=1e-9)
    assert geom.displacement == pytest.approx(nominal.displacement, rel=1e-9)
    v_max = geom.clearance_volume + geom.displacement
    assert v_max / geom.clearance_volume == pytest.approx(train.compression_ratio, rel=1e-9)
    assert geom.tdc_height == pytest.approx(train.rod_length + train.crank_radius, rel=1e-12)


@pytest.mark.parametrize("offset_mm", [5.0, 15.0, 25.0])
def test_without_keep_displacement_the_stroke_grows(train, offset_mm):
    free = replace(train, keep_displacement=False, liner_bottom_height=1.0)
    geom = crank_geometry(free, offset_mm * 1e-3)
    e, l, r = offset_mm * 1e-3, train.rod_length, train.crank_radius
    expected = math.sqrt((l + r) ** 2 - e**2) - math.sqrt((l - r) ** 2 - e**2)
    assert geom.stroke == pytest.approx(expected, rel=1e-12)
    assert geom.stroke > train.stroke


def test_the_offset_limit_is_where_the_big_end_meets_the_liner(train):
    limit = max_crank_offset(train)
    assert 0.025 < limit < 0.035  # the paper's 25 mm turns; the preset's defaults
    crank_geometry(train, 0.999 * limit)
    crank_geometry(train, -0.999 * limit)
    with pytest.raises(InputError) as err:
        crank_geometry(train, 1.001 * limit)
    assert err.value.path == "crank_offset"
    assert err.value.bounds == (limit,)  # SI, the unit beside it
    assert err.value.unit == "m"
    assert "liner" in str(err.value)


def test_a_rod_shorter_than_the_crank_is_refused(train):
    with pytest.raises(InputError) as err:
        crank_geometry(replace(train, rod_length=0.040), 0.0)
    assert err.value.path == "engine.crank_train.rod_length"


def test_a_lever_reaching_the_rod_length_is_refused(train):
    short = replace(train, rod_length=0.060, keep_displacement=False, liner_bottom_height=1.0)
    with pytest.raises(InputError) as err:
        crank_geometry(short, 0.020)
    assert err.value.path == "crank_offset"
