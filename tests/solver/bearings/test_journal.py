"""Steady journal bearing: Raimondi & Boyd's table, Petroff, the load search, the API contract.

Raimondi & Boyd (1958, ASLE Trans. 1:159, Table for the full 360 deg bearing,
L/D = 1) solved the same finite-difference Reynolds problem with the film
starting at the thickest film (an ambient inlet there) and Reynolds' exit;
their table gives three significant figures from relaxation on coarse grids.
We hold their S, friction variable and flows to 1.5 %, the peak-pressure ratio
to 3 % and the attitude angle to 1 deg (observed: 1.1 %, 0.6 %, 0.3 %, 2.2 %
and 0.55 deg at the default 120 x 24 grid).
"""

import math
import time

import numpy as np
import pytest

from solver.bearings import journal as jb
from solver.lubrication import reynolds as rey
from solver.params import InputError

D, L, C, ETA = 0.05, 0.05, 25e-6, 0.01
OMEGA = 2 * math.pi * 3000 / 60
N_REV = OMEGA / (2 * math.pi)
R = D / 2

# eps: (S, attitude [deg], (R/c) f, Q/(R c N L), Qs/Q, P/p_max)
RAIMONDI_BOYD_LD1 = {
    0.2: (0.631, 74.02, 12.8, 3.59, 0.280, 0.529),
    0.4: (0.264, 63.10, 5.79, 3.99, 0.497, 0.484),
    0.6: (0.121, 50.58, 3.22, 4.33, 0.680, 0.415),
    0.8: (0.0446, 36.24, 1.70, 4.62, 0.842, 0.313),
    0.9: (0.0188, 26.45, 1.05, 4.74, 0.919, 0.247),
}


@pytest.mark.parametrize("eps", sorted(RAIMONDI_BOYD_LD1))
def test_raimondi_boyd_full_bearing_l_over_d_1(eps):
    s_rb, phi_rb, f_rb, q_rb, qs_rb, pr_rb = RAIMONDI_BOYD_LD1[eps]
    bearing = jb.JournalBearing(D, L, C, ETA, feed_pressure=0.0, feed_angle_deg=0.0,
                                feed_length_ratio=1.0)  # fmt: skip
    res = jb.steady_journal(bearing, OMEGA, eccentricity_ratio=eps)
    pb, _ = jb.journal_film(bearing, OMEGA, eps, res.grid)
    inflow = rey.face_fluxes(pb, res.solution)[:, 0].sum()  # past the inlet at theta = 0
    unit = R * C * N_REV * L
    got = {
        "S": (res.sommerfeld, s_rb),
        "(R/c) f": (res.friction_coefficient * R / C, f_rb),
        "Q": (inflow / unit, q_rb),
        "Qs": (res.side_flow / unit, q_rb * qs_rb),
        "P/pmax": (res.load_N / (L * D) / res.max_pressure, pr_rb),
    }
    print(f"eps {eps}: attitude {res.attitude_deg:.2f} vs {phi_rb}; "
          + ", ".join(f"{k} {a:.4g} vs {b:.4g}" for k, (a, b) in got.items()))  # fmt: skip
    assert res.attitude_deg == pytest.approx(phi_rb, abs=1.0)
    for key in ("S", "(R/c) f", "Q", "Qs"):
        assert got[key][0] == pytest.approx(got[key][1], rel=0.015), key
    assert got["P/pmax"][0] == pytest.approx(pr_rb, rel=0.03)


def test_load_search_recovers_the_eccentricity():
    bearing = jb.JournalBearing(0.05, 0.018, 25e-6, 0.01)
    for eps in (0.1, 0.5, 0.9):
        direct = jb.steady_journal(bearing, OMEGA, eccentricity_ratio=eps)
        found = jb.steady_journal(bearing, OMEGA, load_N=direct.load_N)
        assert found.eccentricity_ratio == pytest.approx(eps, abs=1e-7)
        assert found.load_N == pytest.approx(direct.load_N, rel=1e-6)
        assert found.attitude_deg == pytest.approx(direct.attitude_deg, abs=1e-5)
        assert found.solves < 25


def test_petroff_torque_at_vanishing_eccentricity():
    bearing = jb.JournalBearing(D, 0.02, C, ETA)
    res = jb.steady_journal(bearing, OMEGA, eccentricity_ratio=1e-4)
    petroff = 2 * math.pi * ETA * OMEGA * R**3 * 0.02 / C
    # Couette on a film c (1 + eps cos) is Petroff / sqrt(1 - eps^2); the pressure
    # term adds e W sin(phi) / 2: both O(eps^2) = 1e-8 here
    assert res.friction_torque == pytest.approx(petroff, rel=1e-6)
    assert res.power == pytest.approx(petroff * OMEGA, rel=1e-6)
    assert res.attitude_deg == pytest.approx(90.0, abs=0.1)


def test_journal_torque_is_couette_plus_e_w_sin_phi_over_two():
    bearing = jb.JournalBearing(D, 0.02, C, ETA)
    eps = 0.7
    res = jb.steady_journal(bearing, OMEGA, eccentricity_ratio=eps)
    couette = 2 * math.pi * ETA * OMEGA * R**3 * 0.02 / (C * math.sqrt(1 - eps**2))
    shift = 0.5 * eps * C * res.load_N * math.sin(math.radians(res.attitude_deg))
    # summation by parts makes the discrete pressure term e W sin(phi) / 2 times
    # sinc(dtheta / 2) = 1 - 1.1e-4 at 120 nodes
    assert res.friction_torque == pytest.approx(couette + shift, rel=2e-4)
    assert res.friction_coefficient == pytest.approx(res.friction_force / res.load_N, rel=1e-14)


def test_load_rises_and_sommerfeld_falls_with_eccentricity():
    bearing = jb.JournalBearing(0.045, 0.016, 20e-6, 0.008)
    out = [jb.steady_journal(bearing, OMEGA, eccentricity_ratio=e) for e in (0.2, 0.4, 0.6, 0.8)]
    loads = [r.load_N for r in out]
    somm = [r.sommerfeld for r in out]
    assert loads == sorted(loads)
    assert somm == sorted(somm, reverse=True)
    for r in out:
        assert r.min_film == pytest.approx(20e-6 * (1 - r.eccentricity_ratio), rel=1e-14)
        p_unit = r.load_N / (0.016 * 0.045)
        assert r.sommerfeld == pytest.approx((0.0225 / 20e-6) ** 2 * 0.008 * N_REV / p_unit)
        assert r.solution.p.min() >= 0.0


def test_feed_groove_supplies_the_film():
    bearing = jb.JournalBearing(D, 0.02, C, ETA, feed_pressure=2e5, feed_angle_deg=-30.0)
    res = jb.steady_journal(bearing, OMEGA, eccentricity_ratio=0.5)
    pb, _ = jb.journal_film(bearing, OMEGA, 0.5, res.grid)
    flows = rey.edge_flows(pb, res.solution)
    assert flows.feed < 0.0  # fluid enters at the groove
    assert res.side_flow > 0.0
    assert res.max_pressure >= 2e5
    plain = jb.steady_journal(jb.JournalBearing(D, 0.02, C, ETA), OMEGA, eccentricity_ratio=0.5)
    assert res.side_flow > plain.side_flow


def test_the_load_search_reports_its_own_time():
    bearing = jb.JournalBearing(0.05, 0.018, 25e-6, 0.01)
    jb.steady_journal(bearing, OMEGA, load_N=5000.0)  # compile and warm
    t0 = time.perf_counter()
    res = jb.steady_journal(bearing, OMEGA, load_N=5000.0)
    wall = time.perf_counter() - t0
    print(f"steady bearing from a load, 120 x 24: {wall * 1e3:.1f} ms, {res.solves} solves")
    assert res.solve_s <= wall
    # speed is measured by benchmarks/reynolds.py (about 11 ms), not asserted here


def test_inputs_out_of_range_raise():
    bearing = jb.JournalBearing(0.05, 0.018, 25e-6, 0.01)
    with pytest.raises(InputError, match="exactly one"):
        jb.steady_journal(bearing, OMEGA)
    with pytest.raises(InputError, match="exactly one"):
        jb.steady_journal(bearing, OMEGA, eccentricity_ratio=0.5, load_N=100.0)
    with pytest.raises(InputError, match="eccentricity_ratio"):
        jb.steady_journal(bearing, OMEGA, eccentricity_ratio=0.99)
    with pytest.raises(InputError, match="load_N"):
        jb.steady_journal(bearing, OMEGA, load_N=1e9)  # beyond the film at eps_max
    with pytest.raises(InputError, match="speed"):
        jb.steady_journal(bearing, -1.0, eccentricity_ratio=0.5)
    with pytest.raises(InputError, match="clearance"):
        jb.JournalBearing(0.05, 0.018, 0.01, 0.01)
    with pytest.raises(InputError, match="n_circumferential"):
        jb.JournalSettings(n_circumferential=121)


def test_grid_size_is_a_setting():
    bearing = jb.JournalBearing(0.05, 0.018, 25e-6, 0.01)
    coarse = jb.steady_journal(bearing, OMEGA, eccentricity_ratio=0.6)
    fine = jb.steady_journal(bearing, OMEGA, eccentricity_ratio=0.6,
                             settings=jb.JournalSettings(240, 48))  # fmt: skip
    assert fine.solution.p.shape == (48, 240)
    assert coarse.solution.p.shape == (24, 120)
    # second order: the default grid's load is within 0.5 % of the twice finer one
    assert coarse.load_N == pytest.approx(fine.load_N, rel=5e-3)
    assert np.isfinite(fine.friction_torque)


@pytest.mark.parametrize(("eps", "grid"), [(0.3, (120, 24)), (0.8, (80, 21)), (0.95, (64, 9))])
def test_the_compiled_steady_film_is_the_reference_film(eps, grid):
    """The steady solve's compiled film (every ``/v1/bearings/steady`` request) against
    the same film through solver.lubrication.reynolds (a reference path taken by
    giving the settings a fixed SOR factor, which the kernel does not take): both
    solved to 1e-11, the same figures to 1e-8."""
    b = jb.JournalBearing(D, 0.018, C, ETA)
    tight = rey.ReynoldsSettings(rtol=1e-11)
    fast = jb.steady_journal(b, OMEGA, eccentricity_ratio=eps,
                             settings=jb.JournalSettings(*grid, reynolds=tight))  # fmt: skip
    ref_settings = rey.ReynoldsSettings(rtol=1e-11, method="active_set")
    ref = jb.steady_journal(b, OMEGA, eccentricity_ratio=eps,
                            settings=jb.JournalSettings(*grid, reynolds=ref_settings))  # fmt: skip
    assert not jb._compiled(b, jb.JournalSettings(*grid, reynolds=ref_settings))
    for name in ("load_N", "attitude_deg", "max_pressure", "friction_force", "side_flow",
                 "radial_force", "tangential_force", "sommerfeld"):  # fmt: skip
        assert getattr(fast, name) == pytest.approx(getattr(ref, name), rel=1e-8), name
    np.testing.assert_allclose(fast.solution.p, ref.solution.p, rtol=0,
                               atol=1e-8 * ref.max_pressure)  # fmt: skip
    # and from the load, through the same search
    back = jb.steady_journal(b, OMEGA, load_N=fast.load_N,
                             settings=jb.JournalSettings(*grid, reynolds=tight))  # fmt: skip
    assert back.eccentricity_ratio == pytest.approx(eps, abs=1e-7)
