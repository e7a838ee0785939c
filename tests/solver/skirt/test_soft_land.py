"""A skirt land on a Winkler bed, quasi-static (solver.skirt.soft_land): its rigid
limit, its give and its film's books.

Tolerances and why:

* rigid against the project's own 2-D Reynolds solver (PSOR, Reynolds cavitation) on
  the same discrete problem: both solve the same finite-volume equations, one by
  semi-smooth Newton to 1e-9 of the peak, the other by PSOR to ``rtol`` 1e-10, so
  1e-6 of the peak is loose for either;
* a stiff bed (``k`` 1e17 Pa/m, a give of 1e-10 m under 10 MPa, 1e-5 of the least
  gap) against the rigid land: 1e-4 relative in the load;
* the film's books: where the pressure is above 1e-6 of the peak (Newton's residual
  is 1e-9 of the peak, in pressure units) the net outflow of a node's cell is zero to
  1e-6 of the Couette flow through a face; at the other free nodes it is >= 0 to the
  same;
* the give: ``h = h_r + (p + P_c)/k`` per node to 1e-12 m (its bracketed Newton
  stops at a step of 1e-15 m).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from solver.errors import InputError
from solver.lubrication import reynolds as rey
from solver.lubrication import roughness as rough
from solver.skirt import PAPER_L4_SKIRT, with_changes
from solver.skirt import soft_land as sl

C = PAPER_L4_SKIRT.geometry.clearance
NX, NZ = 21, 19
LOADED = (0.8 * C, 0.85 * C, 6.0)
"""The thrust land a few microns from the liner at the crown, sliding at 6 m/s."""


def _land() -> sl._LandGrid:
    return sl._LandGrid(PAPER_L4_SKIRT, NX, NZ)


def test_the_rigid_land_is_the_reynolds_film_of_its_gap():
    """k = inf is the smooth Reynolds film with Swift-Stieber cavitation, as the
    project's 2-D solver finds it on the same faces."""
    e_t, e_b, u = LOADED
    film = sl.land_film(PAPER_L4_SKIRT, e_t, e_b, u, math.inf, NX, NZ)
    land = _land()
    h = land.rigid_gap(e_t, e_b)
    eta = PAPER_L4_SKIRT.lubricant.viscosity
    g = PAPER_L4_SKIRT.geometry
    half = 0.5 * g.radius * math.radians(g.arc_deg)
    grid = rey.Grid2D(
        rey.Grid1D.uniform(2 * half, NX, start=-half), rey.Grid1D.uniform(g.length, NZ)
    )
    hx, hz = 0.5 * (h[1:] + h[:-1]), 0.5 * (h[:, 1:] + h[:, :-1])
    problem = rey.Reynolds2D(grid, hx**3 / (12 * eta), hz**3 / (12 * eta), hz, speed=u)
    ref = rey.solve(problem, rey.ReynoldsSettings(rtol=1e-10)).p
    assert film.peak_pressure > 1e6  # a loaded film, not a trivial one
    assert np.max(np.abs(film.p - ref)) <= 1e-6 * film.peak_pressure


def test_a_land_of_uniform_gap_shears_as_couette_flow():
    """No wedge, no pressure: the land's friction is ``eta U A / h`` exactly (the
    land's area ``R alpha L`` from the nodes' control areas), on any bed."""
    flat = with_changes(
        PAPER_L4_SKIRT, profile_drop=(0.0,) * len(PAPER_L4_SKIRT.geometry.profile_z), ovality=0.0
    )
    g = flat.geometry
    area = g.radius * math.radians(g.arc_deg) * g.length
    u = 6.0
    for k in (math.inf, sl.HOOP_STIFFNESS):
        film = sl.land_film(flat, 0.0, 0.0, u, k, NX, NZ)
        assert film.peak_pressure == 0.0
        couette = flat.lubricant.viscosity * u * area / g.clearance
        assert film.friction == pytest.approx(couette, rel=1e-12)


def test_a_stiff_bed_gives_the_rigid_land():
    e_t, e_b, u = LOADED
    rigid = sl.land_film(PAPER_L4_SKIRT, e_t, e_b, u, math.inf, NX, NZ)
    stiff = sl.land_film(PAPER_L4_SKIRT, e_t, e_b, u, 1e17, NX, NZ)
    assert stiff.load == pytest.approx(rigid.load, rel=1e-4)
    assert stiff.friction == pytest.approx(rigid.friction, rel=1e-4)


def test_a_soft_bed_spreads_the_load_and_opens_the_film():
    """At the same eccentricities the hoop-stiff land gives: a lower peak, a thicker
    least film and a smaller load than the rigid one."""
    e_t, e_b, u = LOADED
    rigid = sl.land_film(PAPER_L4_SKIRT, e_t, e_b, u, math.inf, NX, NZ)
    soft = sl.land_film(PAPER_L4_SKIRT, e_t, e_b, u, sl.HOOP_STIFFNESS, NX, NZ)
    assert soft.peak_pressure < 0.5 * rigid.peak_pressure
    assert soft.least_gap > rigid.least_gap
    assert 0.0 < soft.load < rigid.load


def test_each_node_gives_by_its_pressure_over_the_bed_modulus():
    e_t, e_b, u = 1.4 * C, 1.1 * C, 6.0  # overlapped: the asperities carry part of it
    k = sl.HOOP_STIFFNESS
    film = sl.land_film(PAPER_L4_SKIRT, e_t, e_b, u, k, NX, NZ)
    land = _land()
    hr = land.rigid_gap(e_t, e_b)
    assert float(hr.min()) < -5e-6
    pc = rough.asperity_pressure(film.h / land.sigma, land.asperities)
    assert np.max(np.abs(film.h - hr - (film.p + pc) / k)) <= 1e-12
    assert film.contact_load > 0.0
    assert np.all(film.h > 0.0)


@pytest.mark.parametrize("stiffness", [math.inf, sl.HOOP_STIFFNESS])
def test_the_film_conserves_its_oil(stiffness):
    """Reynolds conditions: no net outflow where the film is pressurised, a net
    outflow (rupture) only where it is not."""
    e_t, e_b, u = LOADED
    film = sl.land_film(PAPER_L4_SKIRT, e_t, e_b, u, stiffness, NX, NZ)
    land = _land()
    g = sl._outflow(land, film.p, land.rigid_gap(e_t, e_b), land.moduli(stiffness, "uniform"), u)[0]
    couette = 0.5 * u * land.dx * C
    # a node whose pressure is within Newton's residual of zero is on the rupture
    inner = land.free & (film.p > 1e-6 * film.peak_pressure)
    ruptured = land.free & ~inner
    assert inner.sum() > 10
    assert ruptured.sum() > 10
    assert np.max(np.abs(g[inner])) <= 1e-6 * couette
    assert np.min(g[ruptured]) >= -1e-6 * couette


def test_the_land_is_symmetric_about_the_thrust_axis():
    e_t, e_b, u = LOADED
    film = sl.land_film(PAPER_L4_SKIRT, e_t, e_b, u, sl.HOOP_STIFFNESS, NX, NZ)
    assert np.max(np.abs(film.p - film.p[::-1])) <= 1e-9 * film.peak_pressure


def test_the_balance_carries_the_side_force_at_the_pin():
    both = sl.carry_side_force(PAPER_L4_SKIRT, 300.0, 5.0, sl.HOOP_STIFFNESS, NX, NZ)
    assert both.load == pytest.approx(300.0, rel=1e-6)
    moment = both.thrust.moment - both.anti_thrust.moment
    assert abs(moment) <= 1e-6 * 300.0 * PAPER_L4_SKIRT.geometry.length
    assert both.friction > 0.0
    assert both.contact_load == pytest.approx(0.0, abs=1e-3)


def test_a_side_force_to_anti_thrust_is_the_mirror_image():
    there = sl.carry_side_force(PAPER_L4_SKIRT, 300.0, 5.0, math.inf, NX, NZ)
    back = sl.carry_side_force(PAPER_L4_SKIRT, -300.0, 5.0, math.inf, NX, NZ)
    assert back.e_top == pytest.approx(-there.e_top, rel=1e-6)
    assert back.e_bottom == pytest.approx(-there.e_bottom, rel=1e-6)
    assert back.friction == pytest.approx(there.friction, rel=1e-6)


def test_a_side_force_that_is_not_a_number_is_refused_by_name():
    with pytest.raises(InputError) as err:
        sl.carry_side_force(PAPER_L4_SKIRT, math.nan, 5.0)
    assert "soft_land.side_force" in str(err.value)
