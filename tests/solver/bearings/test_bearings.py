"""Engine bearings: steady and rotating loads, film collapse, FD against mobility, step
halving, the paper's Fig. 5 finding, and the component contract.

Tolerances and why:

* constant load against ``steady_journal`` (its default 120 x 24 grid): eccentricity
  ratio to 1e-3, the issue's figure. At the 0.82 of the test the default film grid
  (48 x 7 on half the width) carries 0.6 % less load than a converged grid, which is
  5e-4 of eccentricity; at 0.5 it would be 3e-3, so the light-load case runs on a
  refined grid (96 x 13) to compare the dynamics, not the discretisation.
* rotating loads: the same 1e-3; the FD step is held to 2 deg there because BDF2 has an
  O((w h)^2) phase error on a journal that whirls at the crank speed.
* FD against mobility on the con-rod: the issue's 10 % (least film) and 5 % (mean
  torque); both methods solve the same discrete film and differ by the map's
  interpolation and the time steps (observed 0.3 % and 0.02 %).
* step halving: the issue's 2 % (observed under 0.3 %).
* offsets 0-25 mm: the paper's finding as the issue states it, under 3 % (observed 1.1 %).
"""

import math
from dataclasses import fields, replace

import numpy as np
import pytest

from api.defaults import BEARINGS_DEFAULTS
from solver.bearings import (
    PAPER_L4_BEARINGS,
    Bearing,
    BearingDuty,
    BearingFilm,
    BearingNumerics,
    bearing_duties,
    bearings_component,
    default_bearings,
    solve_bearings,
    solve_orbit,
)
from solver.bearings import journal as jb
from solver.bearings import mobility as mob
from solver.case import crank_train_state as run_crank_train
from solver.components import ComponentResult, ConvergenceError, CrankTrainState
from solver.extras import BearingsExtras
from solver.params import InputError, Options
from solver.presets import PAPER_L4
from solver.result import SERIES
from tests.solver.conftest import full_load_case

FD = BearingNumerics(method="fd")
MOBILITY = BearingNumerics(method="mobility")
W_CRANK = 2000.0 * math.pi / 30.0
MAIN = PAPER_L4_BEARINGS.mains[0]


def crank_train_state(case) -> CrankTrainState:
    """The state ``solver.case.run_case`` hands its components."""
    return run_crank_train(case)[0]


@pytest.fixture(scope="module")
def paper_state():
    return crank_train_state(full_load_case(0.0))


def rotating_duty(load: float, load_speed_ratio: float, n: int = 360) -> BearingDuty:
    """A load of constant magnitude turning at ``ratio`` times the journal speed, on a
    still shell, journal at 2000 rpm (periodic over 720 deg for ratios k/2)."""
    th = 4.0 * math.pi * np.arange(n) / n
    phi = -0.5 * math.pi + load_speed_ratio * th
    zero = np.zeros(n)
    return BearingDuty(
        th, W_CRANK, load * np.cos(phi), load * np.sin(phi), np.full(n, W_CRANK), zero, zero
    )


def steady(load: float, bearing: Bearing = MAIN):
    jbearing = jb.JournalBearing(
        bearing.diameter, bearing.width, bearing.clearance, bearing.viscosity
    )
    return jb.steady_journal(jbearing, W_CRANK, load_N=load)


# --------------------------------------------------------------------------- #
# Kernels and the map
# --------------------------------------------------------------------------- #


@pytest.mark.parametrize(
    ("eps", "gamma_deg", "rel"),
    [(0.27, 17.0, 0.01), (0.71, 133.0, 0.01), (0.93, 251.0, 0.015), (0.975, 1.7, 0.10)],
)
def test_the_map_gives_the_film_velocity_between_its_nodes(eps, gamma_deg, rel):
    """The map's velocity put into the FD film gives back the load: direction to
    0.75 deg, magnitude to 1-1.5 % off the map's nodes (its interpolation error; the
    worst of 400 random points: 0.7 deg, 1.1 %). Within a few degrees of the line of
    centres near the wall the velocity turns fastest: 10 % there (observed 7 % at
    worst), where the squeeze velocity itself is smallest."""
    mm = mob.mobility_map(MAIN.width_ratio, MOBILITY)
    log_m, turn, _, _ = mm.evaluate(eps, math.radians(gamma_deg))[:, 0]
    film = BearingFilm(1.0, 2.0 * MAIN.width_ratio, 1.0, 1.0, MOBILITY)
    alpha = math.radians(gamma_deg) + turn
    speed = math.exp(log_m)  # per unit load
    *_, force = film.solve(eps, speed * math.cos(alpha), speed * math.sin(alpha))
    load_angle = math.degrees(math.atan2(-force[1], -force[0]))
    assert (load_angle - gamma_deg + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=0.75)
    assert math.hypot(*force) == pytest.approx(1.0, rel=rel)


def test_maps_are_cached_on_disk_and_reread(tmp_path):
    nm = replace(MOBILITY, map_eccentricity_points=8, map_angle_points=16, cache_dir=str(tmp_path))
    first = mob.mobility_map(0.4, nm)
    files = list((tmp_path / "mobility").glob("mobility-*.npz"))
    assert len(files) == 1
    mob._MEMORY.clear()
    again = mob.mobility_map(0.4, nm)
    assert again is not first
    np.testing.assert_array_equal(again.tables(), first.tables())


# --------------------------------------------------------------------------- #
# Constant and rotating loads (Booker's effective speed w_j + w_b - 2 w_load)
# --------------------------------------------------------------------------- #


@pytest.mark.parametrize("numerics", [FD, MOBILITY], ids=["fd", "mobility"])
def test_a_constant_load_gives_the_steady_solution(numerics):
    ref = steady(3000.0)
    orbit = solve_orbit(MAIN, rotating_duty(3000.0, 0.0), numerics)
    assert np.ptp(orbit.eccentricity) < 1e-4  # settled
    assert orbit.eccentricity.mean() == pytest.approx(ref.eccentricity_ratio, abs=1e-3)
    # the load points down (-90 deg); the journal sits the attitude angle further on in
    # the sense of rotation (+z)
    att = np.degrees(orbit.attitude.mean())
    assert att == pytest.approx(-90.0 + ref.attitude_deg, abs=0.5)
    assert orbit.friction_torque.mean() == pytest.approx(ref.friction_torque, rel=0.01)
    assert orbit.power.mean() == pytest.approx(ref.power, rel=0.01)
    assert orbit.min_film.mean() == pytest.approx(ref.min_film, rel=0.01)
    assert orbit.max_pressure.mean() == pytest.approx(ref.max_pressure, rel=0.03)


def test_a_light_constant_load_on_a_refined_grid():
    ref = steady(800.0)
    fine = replace(FD, n_circumferential=96, n_axial=13)
    orbit = solve_orbit(MAIN, rotating_duty(800.0, 0.0), fine)
    assert orbit.eccentricity.mean() == pytest.approx(ref.eccentricity_ratio, abs=1e-3)


@pytest.mark.parametrize(
    "numerics", [replace(FD, max_step_deg=2.0), MOBILITY], ids=["fd", "mobility"]
)
def test_a_load_turning_with_the_journal_settles_to_the_static_eccentricity(numerics):
    static = solve_orbit(MAIN, rotating_duty(3000.0, 0.0), numerics)
    turning = solve_orbit(MAIN, rotating_duty(3000.0, 1.0), numerics)
    # w_eff = w_j - 2 w_j = -w_j: the same magnitude, the mirror attitude
    assert np.ptp(turning.eccentricity) < 1e-3
    assert turning.eccentricity.mean() == pytest.approx(static.eccentricity.mean(), abs=1e-3)


@pytest.mark.parametrize("numerics", [FD, MOBILITY], ids=["fd", "mobility"])
def test_a_load_turning_at_half_the_journal_speed_collapses_the_film(numerics):
    # w_eff = 0: only the squeeze carries the load and the journal reaches the wall
    with pytest.raises(ConvergenceError, match=r"film collapse .* at crank angle \d+\.\d deg"):
        solve_orbit(MAIN, rotating_duty(3000.0, 0.5), numerics)


# --------------------------------------------------------------------------- #
# The engine's bearings
# --------------------------------------------------------------------------- #


def test_fd_and_mobility_agree_on_the_con_rod_at_2000_rpm_full_load(paper_state):
    duty = bearing_duties(paper_state)["conrod"]
    fd = solve_orbit(PAPER_L4_BEARINGS.conrod, duty, FD, "conrod")
    mb = solve_orbit(PAPER_L4_BEARINGS.conrod, duty, MOBILITY, "conrod")
    print(
        f"least film {fd.least_film * 1e6:.4f} / {mb.least_film * 1e6:.4f} um, mean torque "
        f"{fd.mean_friction_torque:.5f} / {mb.mean_friction_torque:.5f} N m"
    )
    assert mb.least_film == pytest.approx(fd.least_film, rel=0.10)
    assert mb.mean_friction_torque == pytest.approx(fd.mean_friction_torque, rel=0.05)
    # and the whole orbit, not only its extremes
    assert np.max(np.abs(mb.eccentricity - fd.eccentricity)) < 0.01
    assert np.mean(mb.power) == pytest.approx(np.mean(fd.power), rel=0.02)


def test_the_fd_newton_matrix_and_start_do_not_change_the_orbit(paper_state):
    """Map or superposition Jacobian, mobility or centred start: the same FD orbit, to
    the time-step and orbit tolerances."""
    duty = bearing_duties(paper_state)["main2"]
    a = solve_orbit(MAIN, duty, FD, "main2")
    b = solve_orbit(MAIN, duty, replace(FD, fd_jacobian="superposition", fd_start="centre"))
    assert np.max(np.abs(a.eccentricity - b.eccentricity)) < 2e-3
    assert b.least_film == pytest.approx(a.least_film, rel=2e-3)
    assert b.mean_friction_torque == pytest.approx(a.mean_friction_torque, rel=1e-3)


def test_the_journal_mass_enters_both_methods_alike(paper_state):
    """The paper's m_j: 0.3 kg moves the con-rod orbit by 1e-4; a thousand times that
    shows the term, and the two methods carry it alike (to their 10 % agreement)."""
    duty = bearing_duties(paper_state)["conrod"]
    rod = PAPER_L4_BEARINGS.conrod
    heavy = replace(rod, journal_mass=300.0)
    light = solve_orbit(rod, duty, MOBILITY)
    fd, mb = solve_orbit(heavy, duty, FD), solve_orbit(heavy, duty, MOBILITY)
    assert abs(mb.least_film / light.least_film - 1.0) > 0.005  # observed 1.2 %
    assert mb.least_film == pytest.approx(fd.least_film, rel=0.10)
    assert np.max(np.abs(mb.eccentricity - fd.eccentricity)) < 0.01
    massless = solve_orbit(replace(rod, journal_mass=0.0), duty, MOBILITY)
    assert massless.least_film == pytest.approx(light.least_film, rel=1e-3)


def halving(duty_coarse, duty_fine, numerics_coarse, numerics_fine):
    a = solve_orbit(PAPER_L4_BEARINGS.conrod, duty_coarse, numerics_coarse, "conrod")
    b = solve_orbit(PAPER_L4_BEARINGS.conrod, duty_fine, numerics_fine, "conrod")
    return (
        abs(a.least_film / b.least_film - 1.0),
        abs(a.mean_friction_torque / b.mean_friction_torque - 1.0),
    )


def test_mobility_orbits_converge_under_step_halving():
    coarse = bearing_duties(crank_train_state(full_load_case(0.0, step_deg=2.0)))["conrod"]
    fine = bearing_duties(crank_train_state(full_load_case(0.0, step_deg=1.0)))["conrod"]
    d_film, d_torque = halving(coarse, fine, MOBILITY, MOBILITY)
    d_film2, d_torque2 = halving(fine, fine, MOBILITY, replace(MOBILITY, substeps=2))
    print(f"2 -> 1 deg: {d_film:.2e} {d_torque:.2e}; 1 -> 0.5 deg: {d_film2:.2e} {d_torque2:.2e}")
    assert max(d_film, d_torque, d_film2, d_torque2) < 0.02
    assert d_film2 < d_film  # and it does converge


def test_fd_orbits_converge_under_step_halving(paper_state):
    duty = bearing_duties(paper_state)["conrod"]
    # BDF2 is second order: halving the step is a quarter of the local tolerance
    half = replace(FD, max_step_deg=FD.max_step_deg / 2, step_rtol=FD.step_rtol / 4)
    d_film, d_torque = halving(duty, duty, FD, half)
    print(f"FD step halving: least film {d_film:.2e}, mean torque {d_torque:.2e}")
    assert max(d_film, d_torque) < 0.02


def test_the_con_rod_journal_rides_towards_the_rod_under_the_firing_load(paper_state):
    orbit = solve_orbit(
        PAPER_L4_BEARINGS.conrod, bearing_duties(paper_state)["conrod"], MOBILITY, "conrod"
    )
    f = paper_state.forces
    k = int(np.argmax(np.hypot(f.conrod_load_x, f.conrod_load_y)))
    assert 340.0 < paper_state.crank_deg[k] < 400.0  # the firing peak
    # the pin presses the big end along +y (to the small end): the thinnest film is
    # in the rod-side half of the big end, lagging the load by the attitude angle
    assert math.sin(orbit.attitude[k]) > 0.5
    assert orbit.eccentricity[k] > 0.8
    assert 360.0 < orbit.least_film_deg < 480.0


def offset_torque(offset_mm: float, numerics: BearingNumerics) -> float:
    res = solve_bearings(crank_train_state(full_load_case(offset_mm)), numerics=numerics)
    return float(np.mean(res.series["bearings_friction_torque"]))


def test_the_offset_barely_moves_the_bearing_friction_torque():
    """The paper's Fig. 5: gas pressure dominates the bearing loads, so 0-25 mm of crank
    offset leave the mean friction torque of the crankshaft bearings almost unchanged."""
    torques = [offset_torque(o, MOBILITY) for o in (0, 5, 9, 12, 15, 20, 25)]
    spread = (max(torques) - min(torques)) / max(torques)
    print("mean bearing torque [N m]:", np.round(torques, 4), f"spread {spread:.2%}")
    assert spread < 0.03


def test_the_offset_barely_moves_the_bearing_friction_torque_by_fd():
    a, b = offset_torque(0.0, FD), offset_torque(25.0, FD)
    assert abs(b / a - 1.0) < 0.03


# --------------------------------------------------------------------------- #
# The component contract
# --------------------------------------------------------------------------- #


def test_the_component_result_follows_the_contract(paper_state):
    res = solve_bearings(paper_state, numerics=MOBILITY)
    assert isinstance(res, ComponentResult)
    assert res.name == "bearings"
    assert set(res.series) <= set(SERIES)
    for key in (
        "conrod_eccentricity",
        "conrod_attitude",
        "conrod_min_film",
        "conrod_max_pressure",
        "conrod_friction_torque",
        "bearings_friction_torque",
        "bearings_power",
        *[
            f"main{j}_{q}"
            for j in range(1, 6)
            for q in ("eccentricity", "min_film", "friction_torque")
        ],
    ):
        assert res.series[key].shape == (720,), key
        assert np.all(np.isfinite(res.series[key])), key
    names = ["conrod", *[f"main{j}" for j in range(1, 6)]]
    assert isinstance(res.extras, BearingsExtras)
    assert list(res.extras.bearings) == names
    for name in names:
        got = res.extras.bearings[name]
        assert 0.1e-6 < got.least_film < 20e-6
        assert got.mean_friction_torque > 0.0
        assert got.mean_power > 0.0
    # the series sum the crankshaft system: one con-rod bearing plus every main
    total = sum(res.extras.bearings[n].mean_power for n in names)
    assert np.mean(res.series["bearings_power"]) == pytest.approx(total, rel=1e-12)
    # the power loss is one cylinder's share: its con-rod bearing and 1/4 of the mains
    mains = total - res.extras.bearings["conrod"].mean_power
    share = res.extras.bearings["conrod"].mean_power + mains / 4
    assert res.power_loss == pytest.approx(share, rel=1e-12)
    assert res.friction_work == pytest.approx(res.power_loss * paper_state.cycle_time)
    torque = res.series["conrod_friction_torque"] + sum(
        res.series[f"main{j}_friction_torque"] for j in range(1, 6)
    )
    np.testing.assert_allclose(res.series["bearings_friction_torque"], torque)
    assert res.convergence["cycles"] >= 1
    assert res.convergence["residual"] < MOBILITY.orbit_tol


def test_the_adapter_takes_the_case_method(paper_state):
    case = replace(full_load_case(0.0), options=Options(bearing_method="mobility"))
    res = bearings_component(paper_state, case)
    direct = solve_bearings(paper_state, PAPER_L4_BEARINGS, MOBILITY)
    np.testing.assert_array_equal(res.series["bearings_power"], direct.series["bearings_power"])


def test_the_paper_engine_bearings_and_their_defaults():
    assert default_bearings(PAPER_L4) == PAPER_L4_BEARINGS
    assert (PAPER_L4_BEARINGS.conrod.diameter, PAPER_L4_BEARINGS.conrod.width) == (0.045, 0.016)
    assert len(PAPER_L4_BEARINGS.mains) == 5
    assert all((b.diameter, b.width) == (0.050, 0.018) for b in PAPER_L4_BEARINGS.mains)
    documented = " ".join(d.path for d in BEARINGS_DEFAULTS)
    for f in fields(Bearing):
        if f.name not in ("diameter", "width"):
            assert f.name in documented, f.name
    assert all(d.source for d in BEARINGS_DEFAULTS)


@pytest.mark.parametrize(
    "change",
    [
        {"clearance": 0.0},
        {"clearance": 1e-3},
        {"viscosity": -1.0},
        {"journal_mass": -1.0},
        {"width": 0.001},
    ],
)
def test_bearing_inputs_outside_their_range_are_refused(change):
    with pytest.raises(InputError):
        replace(MAIN, **change)


def test_numerics_outside_their_range_are_refused():
    with pytest.raises(InputError):
        BearingNumerics(method="explicit")  # type: ignore[arg-type]
    with pytest.raises(InputError):
        BearingNumerics(eccentricity_max=0.999)
    with pytest.raises(InputError):
        BearingNumerics(n_circumferential=47)


def test_the_mains_attitude_and_peak_pressure_are_exported_and_physical(paper_state):
    """Every main's attitude (block frame, in (-180, 180] deg) and peak film pressure
    are series with their units. The peak pressure is positive and at least half the
    specific load ``W/(B D)`` at every angle: the film force is at most ``p_max``
    times ``integral |cos| dA = 2 B D``."""
    res = solve_bearings(paper_state, numerics=MOBILITY)
    mains = paper_state.mains
    for j in range(1, 6):
        att, pmax = res.series[f"main{j}_attitude"], res.series[f"main{j}_max_pressure"]
        assert SERIES[f"main{j}_attitude"].si_unit == "rad"
        assert SERIES[f"main{j}_max_pressure"].si_unit == "Pa"
        assert att.shape == pmax.shape == (720,)
        deg = np.degrees(att)
        assert np.all((deg > -180.0) & (deg <= 180.0))
        assert np.ptp(deg) > 10.0  # the journal moves round under the turning load
        assert np.all(pmax > 0.0)
        bearing = PAPER_L4_BEARINGS.mains[j - 1]
        specific = mains.magnitude[j - 1] / (bearing.width * bearing.diameter)
        assert np.all(pmax >= 0.5 * specific * (1.0 - 1e-3))
        # a thin film carries the peak load: the pressure then is many times the mean
        k = int(np.argmax(mains.magnitude[j - 1]))
        assert pmax[k] > 2.0 * specific[k]


@pytest.mark.parametrize("numerics", [MOBILITY, FD], ids=["mobility", "fd"])
def test_the_summary_carries_the_mean_friction_torque_of_the_crankshaft(paper_state, numerics):
    res = solve_bearings(paper_state, numerics=numerics)
    assert isinstance(res.extras, BearingsExtras)
    mean = res.extras.mean_friction_torque
    assert isinstance(mean, float)
    assert mean == pytest.approx(float(np.mean(res.series["bearings_friction_torque"])), rel=1e-12)
    # the series is one con-rod bearing plus every main: so is its mean
    per_bearing = sum(b.mean_friction_torque for b in res.extras.bearings.values())
    assert mean == pytest.approx(per_bearing, rel=1e-12)
    assert 0.5 < mean < 5.0  # N m: six bearings of 0.19-0.27 N m each (README)
