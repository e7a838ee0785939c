"""Crank-train forces: free-body balances, energy, signs and the main-bearing statics."""

import math
from dataclasses import replace

import numpy as np
import pytest

from solver.case import run_case
from solver.crank_train.dynamics import cylinder_forces, main_bearing_loads
from solver.crank_train.kinematics import crank_geometry, cylinder_volume, kinematics
from solver.params import Case, Combustion, FuelEnergy, OperatingPoint, Options, SyntheticPressure
from tests.solver.conftest import full_load_case

OMEGA = 2000.0 * math.pi / 30.0


def forces_at(engine, offset_mm=12.0, step_deg=1.0, p=None):
    geom = crank_geometry(engine.crank_train, offset_mm * 1e-3)
    theta = np.radians(np.arange(0.0, 720.0, step_deg))
    kin = kinematics(geom, theta, OMEGA)
    if p is None:
        p = 1e5 + 40e5 * np.exp(-(((np.degrees(theta) - 375.0) / 20.0) ** 2))
    f = cylinder_forces(geom, kin, engine.masses, p, engine.crank_train.crankcase_pressure)
    return geom, kin, f


@pytest.mark.parametrize("offset_mm", [0.0, 12.0, 25.0])
def test_piston_rod_and_crank_are_each_in_balance(engine, offset_mm):
    geom, kin, f = forces_at(engine, offset_mm)
    m = engine.masses
    # piston, pin and small end: vertical and lateral (the liner takes -side)
    np.testing.assert_allclose(
        f.gas_force - m.reciprocating * kin.Ydd - f.rod_force * np.cos(kin.beta), 0.0, atol=1e-8
    )
    np.testing.assert_allclose(f.side_force - f.rod_force * np.sin(kin.beta), 0.0, atol=1e-8)
    # big end: the pin's force on it plus the rod's push equals m_rot times its acceleration
    rc = geom.crank_radius
    ax, ay = -rc * OMEGA**2 * -np.sin(kin.theta), -rc * OMEGA**2 * np.cos(kin.theta)
    cb, sb = np.cos(kin.beta), np.sin(kin.beta)
    big_x = f.conrod_load_x * cb + f.conrod_load_y * sb  # back from the rod frame
    big_y = -f.conrod_load_x * sb + f.conrod_load_y * cb
    np.testing.assert_allclose(big_x - f.rod_force * sb, m.rod_rotating * ax, atol=1e-8)
    np.testing.assert_allclose(big_y - f.rod_force * cb, m.rod_rotating * ay, atol=1e-8)
    # the rod frame only turns the load: magnitudes agree
    np.testing.assert_allclose(
        np.hypot(f.conrod_load_x, f.conrod_load_y), np.hypot(f.pin_load_x, f.pin_load_y)
    )


def test_the_crank_torque_does_the_gas_work(engine):
    """Over a cycle the inertia torque does no work: int T dtheta = closed int (p - p_cc) dV."""
    geom, kin, f = forces_at(engine, 15.0, step_deg=0.1)
    vol = cylinder_volume(geom, kin.Y)
    p = f.gas_force / geom.piston_area + engine.crank_train.crankcase_pressure
    gas_work = np.sum(0.5 * (p + np.roll(p, -1)) * np.diff(np.append(vol, vol[0])))
    torque_work = np.sum(f.crank_torque) * math.radians(0.1)
    assert gas_work > 50.0  # the bump after TDC does real work
    # both quadratures are second order on a 0.1 deg grid
    assert torque_work == pytest.approx(gas_work, rel=1e-4)


def test_without_gas_the_mean_torque_vanishes_and_forces_scale_with_speed_squared(engine):
    geom = crank_geometry(engine.crank_train, 0.010)
    theta = np.radians(np.arange(0.0, 720.0, 0.5))
    p_cc = engine.crank_train.crankcase_pressure
    out = []
    for w in (OMEGA, 2 * OMEGA):
        f = cylinder_forces(
            geom, kinematics(geom, theta, w), engine.masses, np.full(theta.size, p_cc), p_cc
        )
        out.append(f)
        assert abs(np.mean(f.crank_torque)) < 1e-9 * np.max(np.abs(f.crank_torque))
    np.testing.assert_allclose(out[1].side_force, 4.0 * out[0].side_force, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("offset_mm", [0.0, 12.0, 25.0])
def test_the_side_force_changes_sign_with_the_rod_angle(engine, offset_mm):
    geom, kin, f = forces_at(engine, offset_mm, step_deg=0.5)
    away = (np.abs(kin.beta) > 1e-9) & (np.abs(f.axial_force) > 1e-6)
    assert np.all(
        np.sign(f.side_force[away]) == np.sign(kin.beta[away]) * np.sign(f.axial_force[away])
    )
    # the rod is upright where M = 0: sin(theta) = (Co - Cp)/rc; there the side force is nil
    theta0 = math.asin(geom.total_offset / geom.crank_radius)
    g0 = kinematics(geom, np.array([theta0, math.pi - theta0]), OMEGA)
    f0 = cylinder_forces(geom, g0, engine.masses, np.array([1e5, 1e5]), 1e5)
    np.testing.assert_allclose(f0.side_force, 0.0, atol=1e-9)


def test_a_positive_offset_lowers_the_thrust_side_force_in_expansion(engine):
    """Paper Fig. 3: the offset cuts the expansion-stroke thrust, raises compression anti-thrust."""
    base = run_case(full_load_case(0.0)).series["side_force"]
    off = run_case(full_load_case(15.0)).series["side_force"]
    expansion, compression = slice(360, 540), slice(180, 360)
    assert off[expansion].max() < base[expansion].max()
    assert off[compression].min() < base[compression].min()


def test_main_bearing_reactions_carry_the_applied_loads(engine):
    case = full_load_case(12.0)
    geom = crank_geometry(engine.crank_train, case.crank_offset)
    theta = np.radians(np.arange(720.0))
    kin = kinematics(geom, theta, case.operating_point.speed)
    p = run_case(case).series["cylinder_pressure"]
    f = cylinder_forces(geom, kin, engine.masses, p, 1e5)
    mains = main_bearing_loads(geom, engine.masses, engine.crankshaft, theta, kin.omega, f)
    # applied: each cylinder's pin load at its own phase; unbalance and counterweights of
    # the four throws cancel for the 0-180-180-0 crank
    applied_x = sum(np.roll(f.pin_load_x, k * 180) for k in range(4))
    applied_y = sum(np.roll(f.pin_load_y, k * 180) for k in range(4))
    np.testing.assert_allclose(mains.x.sum(axis=0), applied_x, atol=1e-7)
    np.testing.assert_allclose(mains.y.sum(axis=0), applied_y, atol=1e-7)
    np.testing.assert_allclose(np.mean(mains.x.sum(axis=0)), np.mean(applied_x), atol=1e-9)


def test_the_crank_is_mirror_symmetric_and_main_two_ignores_counterweights(engine):
    r = run_case(full_load_case(0.0))
    s = r.series
    # throws 1-4 share a direction, as do 2-3: mains 1 and 5, 2 and 4 carry equal loads
    np.testing.assert_allclose(s["main1_load"].mean(), s["main5_load"].mean(), rtol=1e-12)
    np.testing.assert_allclose(s["main2_load"].mean(), s["main4_load"].mean(), rtol=1e-12)
    heavy = replace(engine, crankshaft=replace(engine.crankshaft, counterweight_ratio=1.5))
    case = full_load_case(0.0)
    r2 = run_case(replace(case, engine=heavy)).series
    # throws 1 and 2 point opposite ways: their counterweights cancel at main 2
    np.testing.assert_allclose(r2["main2_load"], s["main2_load"], rtol=1e-12)
    assert r2["main1_load"].mean() != pytest.approx(s["main1_load"].mean(), rel=1e-3)


def test_firing_order_phases_the_cylinders(engine):
    """Main 1 peaks when cylinder 1 fires; main 5 too (cyl 4 shares its throw, fires 360 later)."""
    r = run_case(full_load_case(0.0))
    s = r.series
    assert 355 <= int(np.argmax(s["main1_load"])) <= 400
    peak5 = int(np.argmax(s["main5_load"]))
    assert 355 <= (peak5 + 360) % 720 <= 400


def test_the_step_must_divide_the_firing_interval(engine):
    from solver.params import InputError

    case = full_load_case(0.0)
    with pytest.raises(InputError) as err:
        run_case(replace(case, options=Options(crank_step_deg=0.7)))
    assert err.value.path == "options.crank_step_deg"


def test_a_motored_engine_still_loads_its_bearings_by_inertia(engine):
    op = OperatingPoint(OMEGA, SyntheticPressure(Combustion(), FuelEnergy(0.0)))
    r = run_case(Case(engine, op, 0.0, Options(components=())))
    rc = engine.crank_train.crank_radius
    m = engine.masses
    # at gas-exchange TDC the rod pulls: recip inertia (1 + rc/l) plus the rotating mass
    expected = (
        (m.reciprocating * (1 + rc / engine.crank_train.rod_length) + m.rod_rotating)
        * rc
        * OMEGA**2
    )
    p_gas = (r.series["cylinder_pressure"][0] - 1e5) * math.pi / 4 * engine.crank_train.bore**2
    assert r.series["conrod_load"][0] == pytest.approx(expected - p_gas, rel=1e-6)
