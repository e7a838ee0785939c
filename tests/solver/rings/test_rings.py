"""The ring pack (solver.rings): film, friction, blow-by; issue 5's tests.

Tolerances: the kernel interpolates the roughness functions from tables in ln H
(within 2e-5 of the exact functions where they matter) while the reference
(:func:`solver.rings.land_film`, through solver.lubrication.reynolds) evaluates them
exactly on the same grid, so kernel and reference agree to about 1e-5; the radial
balance is solved to 1e-9 of the load scale.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import brentq

from api.defaults import RINGS_DEFAULTS
from solver.case import crank_train_state
from solver.components import ComponentResult, ConvergenceError, CrankTrainState
from solver.extras import FixedViscosity, RingsExtras
from solver.params import Case, InputError
from solver.presets import PAPER_L4
from solver.result import SERIES
from solver.rings import (
    KGF,
    PAPER_L4_RINGS,
    FaceProfile,
    Land,
    Ring,
    RingNumerics,
    land_film,
    liner_passes,
    ring_film,
    ring_offsets,
    rings_component,
    solve_ring_pack,
    solve_rings,
)
from tests.solver.conftest import full_load_case

BORE = PAPER_L4.crank_train.bore


def state_of(case: Case) -> CrankTrainState:
    """The crank-train state exactly as ``solver.case.run_case`` builds it."""
    return crank_train_state(case)[0]


@pytest.fixture(scope="module")
def state() -> CrankTrainState:
    return state_of(full_load_case(0.0))


@pytest.fixture(scope="module")
def base(state):
    return solve_ring_pack(state)


# --------------------------------------------------------------------------- #
# Defaults
# --------------------------------------------------------------------------- #


def test_the_defaults_add_up_to_the_paper_totals():
    pack = PAPER_L4_RINGS
    assert pack.total_tension / KGF == pytest.approx(5.09, abs=1e-12)
    assert pack.total_width == pytest.approx(5.2e-3, abs=1e-15)
    assert [r.name for r in pack.rings] == ["top", "second", "oil"]
    assert len(pack.rings[2].lands) == 2
    pack.validate()
    documented = {d.path.split(".")[1] for d in RINGS_DEFAULTS}
    for topic in ("width", "tension", "gap_area", "land_volumes", "viscosity", "roughness",
                  "asperity", "boundary_friction", "oil_film", "back_pressure"):  # fmt: skip
        assert topic in documented or any(d.path.endswith(topic) for d in RINGS_DEFAULTS)
    assert all(d.source for d in RINGS_DEFAULTS)


def test_the_elastic_pressure_is_the_tangential_tension_over_b_r():
    top = PAPER_L4_RINGS.rings[0]
    assert top.elastic_pressure(BORE) == pytest.approx(top.tension / (top.width * BORE / 2))
    assert 1e5 < top.elastic_pressure(BORE) < 3e5


def test_face_profiles():
    barrel = FaceProfile(8e-6)
    z = np.linspace(0.0, 1.2e-3, 7)
    assert barrel.drop(z, 1.2e-3) == pytest.approx(8e-6 * ((z - 0.6e-3) / 0.6e-3) ** 2)
    taper = FaceProfile(10e-6, 2e-3)  # crown beyond the lower edge: lowest at the edge
    d = taper.drop(z, 1.2e-3)
    assert d[-1] == 0.0
    assert np.all(np.diff(d) < 0.0)
    table = FaceProfile(table=((0.0, 3e-6), (0.5, 1e-6), (1.0, 2e-6)))
    assert table.drop(np.array([0.0, 0.6e-3, 1.2e-3]), 1.2e-3) == pytest.approx([2e-6, 0, 1e-6])
    assert table.crown(1.2e-3) == pytest.approx(0.6e-3)


# --------------------------------------------------------------------------- #
# One ring against the steady kernel
# --------------------------------------------------------------------------- #


def steady_reference(ring: Ring, pack, u: float, p_above: float, p_below: float, cav="reynolds"):
    """The steady film of ``ring`` through the 1-D kernel: brentq on the balance."""
    p_back = max(p_above, p_below) if ring.back_pressure == "max" else p_below
    nl = len(ring.lands)

    def films(h):
        out = []
        for j, land in enumerate(ring.lands):
            pa = p_above if j == 0 else p_back
            pb = p_below if j == nl - 1 else p_back
            out.append(land_film(land, pack, h, u, pa, pb, p_back, cavitation=cav))
        return out

    def residual(h):
        return sum(f.load + f.contact for f in films(h)) - ring.tension / (BORE / 2)

    h = brentq(residual, 1e-8, 1e-4, xtol=1e-18, rtol=1e-14)
    fs = films(h)
    contact = sum(f.contact for f in fs)
    liner = sum(f.friction for f in fs) - pack.boundary_friction * contact * np.sign(u)
    return h, -liner * math.pi * BORE, contact * math.pi * BORE


@pytest.mark.parametrize("ring_index", [0, 1, 2])
@pytest.mark.parametrize("speed", [5.0, -5.0, 0.4])
def test_a_ring_at_constant_speed_and_load_settles_on_the_steady_kernel_film(ring_index, speed):
    """March from three times the film with the squeeze term live: the transient
    settles on the film of the steady 1-D kernel, with the same friction force."""
    pack = PAPER_L4_RINGS
    ring = pack.rings[ring_index]
    h_ref, f_ref, c_ref = steady_reference(ring, pack, -speed, 3e5, 1.5e5)
    n = 300
    film = ring_film(ring, pack, BORE, np.full(n, speed), np.full(n, 3e5), np.full(n, 1.5e5),
                     2e-4, periodic=False, h_start=3 * h_ref)  # fmt: skip
    assert film.min_film[0] > 1.2 * h_ref  # the squeeze holds the film up at first
    assert film.min_film[-1] == pytest.approx(h_ref, rel=2e-5)
    assert film.film_rate[-1] == pytest.approx(0.0, abs=1e-9)
    assert film.friction[-1] == pytest.approx(f_ref, rel=1e-4)
    assert film.contact_force[-1] == pytest.approx(c_ref, rel=1e-3, abs=1e-9)
    assert film.friction[-1] * speed < 0.0  # it opposes the piston's motion


@pytest.mark.parametrize("ring_index", [0, 2])
def test_the_mass_conserving_option_settles_on_the_steady_kernel_film(ring_index):
    pack = PAPER_L4_RINGS
    ring = pack.rings[ring_index]
    h_ref, f_ref, _ = steady_reference(ring, pack, -5.0, 3e5, 1.5e5, "mass_conserving")
    n = 300
    numerics = RingNumerics(cavitation="mass_conserving")
    film = ring_film(ring, pack, BORE, np.full(n, 5.0), np.full(n, 3e5), np.full(n, 1.5e5),
                     2e-4, numerics, periodic=False, h_start=3 * h_ref)  # fmt: skip
    assert film.min_film[-1] == pytest.approx(h_ref, rel=2e-5)
    assert film.friction[-1] == pytest.approx(f_ref, rel=1e-4)


def test_every_step_of_the_cycle_balances_in_the_reference(state, base):
    """At sampled steps, the kernel's film and squeeze rate put into the reference
    land films (exact roughness functions) balance the ring to the table accuracy."""
    pack = PAPER_L4_RINGS
    for i, ring in enumerate(pack.rings):
        film = base.films[i]
        for k in (0, 45, 181, 300, 359, 363, 420, 545, 700):
            pa, pb = base.p_above[i, k], base.p_below[i, k]
            back = max(pa, pb) if ring.back_pressure == "max" else pb
            u = -state.kin.Yd[k]
            total = 0.0
            scale = ring.tension / (BORE / 2)
            for j, land in enumerate(ring.lands):
                a = pa if j == 0 else back
                b = pb if j == len(ring.lands) - 1 else back
                lf = land_film(land, pack, film.min_film[k], u, a, b, back, film.film_rate[k])
                total += lf.load + lf.contact
                scale += abs(a - b) * land.width
            assert total - ring.tension / (BORE / 2) == pytest.approx(0.0, abs=2e-4 * scale)


def test_a_symmetric_face_gives_the_same_film_up_and_down():
    pack = PAPER_L4_RINGS
    ring = pack.rings[0]  # centred barrel
    assert ring.lands[0].profile.crown_offset == 0.0
    n = 200
    p = np.full(n, 2e5)
    down = ring_film(ring, pack, BORE, np.full(n, 6.0), p, p, 2e-4, periodic=False)
    up = ring_film(ring, pack, BORE, np.full(n, -6.0), p, p, 2e-4, periodic=False)
    assert up.min_film == pytest.approx(down.min_film, rel=1e-9)
    assert up.friction == pytest.approx(-down.friction, rel=1e-9)
    # the taper-faced second ring does not: it rides higher one way than the other
    second = pack.rings[1]
    d2 = ring_film(second, pack, BORE, np.full(n, 6.0), p, p, 2e-4, periodic=False)
    u2 = ring_film(second, pack, BORE, np.full(n, -6.0), p, p, 2e-4, periodic=False)
    assert abs(d2.min_film[-1] / u2.min_film[-1] - 1.0) > 0.1


# --------------------------------------------------------------------------- #
# Over the cycle
# --------------------------------------------------------------------------- #


def test_at_the_dead_centres_the_film_falls_and_contact_carries_the_load(base):
    for i, film in enumerate(base.films):
        h = film.min_film
        share = film.contact_share
        off = h.argmin() % 180  # the cycle's thinnest film: within 20 deg of a dead centre
        assert off <= 20 or off >= 160
        for dc in (0, 180, 360, 540):
            near = np.arange(dc - 10, dc + 21) % 720
            mid = np.arange(dc + 60, dc + 121) % 720
            assert h[near].min() < 0.85 * h[mid].min(), (i, dc)
            assert share[near].max() > max(0.1, 2.0 * share[mid].max()), (i, dc)
    # the top ring at firing TDC and the oil ring at every dead centre: mostly contact
    assert base.films[0].contact_share[355:370].max() > 0.95
    for dc in (0, 180, 360, 540):
        assert base.films[2].contact_share[dc : dc + 3].max() > 0.75
    # mid-stroke the compression rings run on a full film
    assert base.films[0].contact_share[80:100].max() < 1e-3


def test_doubling_the_tension_lowers_the_film(state, base):
    pack = replace(
        PAPER_L4_RINGS, rings=tuple(replace(r, tension=2 * r.tension) for r in PAPER_L4_RINGS.rings)
    )
    tight = solve_ring_pack(state, pack)
    for loose, firm in zip(base.films, tight.films, strict=True):
        assert np.all(firm.min_film < loose.min_film)
        assert firm.min_film.mean() < 0.9 * loose.min_film.mean()
        assert firm.power.mean() > loose.power.mean()


def test_friction_opposes_the_piston_motion(state, base):
    for film in base.films:
        assert np.all(film.friction * state.kin.Yd <= 1e-12)
        assert film.power == pytest.approx(np.abs(film.friction * state.kin.Yd))


def test_the_films_repeat_over_the_cycle(base):
    for film in base.films:
        assert film.cycles <= 4
        assert film.residual <= RingNumerics().cycle_tol
        assert film.balance_residual <= RingNumerics().balance_tol


# --------------------------------------------------------------------------- #
# Blow-by
# --------------------------------------------------------------------------- #


def with_gaps(scale: float):
    return replace(
        PAPER_L4_RINGS,
        rings=tuple(replace(r, gap_area=scale * r.gap_area) for r in PAPER_L4_RINGS.rings),
    )


def test_with_zero_gap_area_no_gas_flows(state):
    r = solve_rings(state, with_gaps(0.0))
    assert np.all(r.series["blowby"] == 0.0)
    assert r.extras.blowby_volume_flow == 0.0
    # the lands keep the crankcase pressure they start from
    assert r.series["land1_pressure"] == pytest.approx(state.crankcase_pressure, rel=1e-12)


def test_blowby_rises_with_the_gap_area(state):
    flows = [solve_rings(state, with_gaps(s)).extras.blowby_volume_flow for s in (0.5, 1.0, 2.0)]
    assert 0.0 < flows[0] < flows[1] < flows[2]
    assert 0.5 < flows[1] * 60e3 < 10.0  # l/min per cylinder: a new gasoline engine's order


def test_the_inter_ring_pressures_lie_between_cylinder_and_crankcase(state, base):
    """Every land pressure stays within the range the cylinder and crankcase
    pressures span over the cycle, peaks lower down the pack, and exceeds the
    cylinder pressure only late in the expansion and in the gas exchange (the gas
    stored in the lands flows back, as in real ring packs; the pointwise bound
    holds in the no-volume limit, test_blowby.py)."""
    p = state.pressure
    lo, hi = min(p.min(), state.crankcase_pressure), max(p.max(), state.crankcase_pressure)
    lands = base.labyrinth.pressures
    assert np.all((lands >= lo) & (lands <= hi))
    assert lands[0].max() > lands[1].max() > state.crankcase_pressure
    assert lands[0].max() < 0.5 * p.max()
    above = lands[0] > p
    assert np.all((state.crank_deg[above] > 380.0) | (p[above] < 1.5e5))


# --------------------------------------------------------------------------- #
# Numerics and the paper
# --------------------------------------------------------------------------- #


def test_halving_the_crank_step_keeps_the_mean_power_within_2_percent(base):
    fine = solve_ring_pack(state_of(full_load_case(0.0, step_deg=0.5)))
    assert fine.power.mean() == pytest.approx(base.power.mean(), rel=0.02)
    assert fine.blowby.mean() == pytest.approx(base.blowby.mean(), rel=0.02)


def test_the_offset_barely_moves_the_ring_pack_loss():
    """Paper Fig. 7: at 2000 rpm full load the mean ring-pack power changes by less
    than 5 % across crank offsets of 0-25 mm."""
    power = [solve_rings(state_of(full_load_case(o))).power_loss for o in (0.0, 12.0, 25.0)]
    assert (max(power) - min(power)) / power[0] < 0.05


def test_the_mass_conserving_option_agrees_when_flooded(state, base):
    jfo = solve_ring_pack(state, numerics=RingNumerics(cavitation="mass_conserving"))
    assert jfo.power.mean() == pytest.approx(base.power.mean(), rel=0.05)
    for a, b in zip(jfo.films, base.films, strict=True):
        assert a.min_film.min() == pytest.approx(b.min_film.min(), rel=0.1)


def test_a_starved_inlet_adds_contact_at_the_reversals(state, base):
    starved = solve_ring_pack(state, replace(PAPER_L4_RINGS, oil_film=0.5e-6))
    assert starved.power.mean() > base.power.mean()
    for a, b in zip(starved.films, base.films, strict=True):
        assert a.contact_force.mean() >= b.contact_force.mean()
    # a film thicker than any gap is the flooded case
    ample = solve_ring_pack(state, replace(PAPER_L4_RINGS, oil_film=1e-3))
    assert ample.power == pytest.approx(base.power, rel=1e-12)


def test_a_supply_per_step_is_the_packs_film_where_it_is_the_same(state, base):
    """A supply of the pack's own film at every step is that film; NaN steps take the
    pack's (flooded here)."""
    thin = replace(PAPER_L4_RINGS, oil_film=0.5e-6)
    n = state.crank_deg.size
    speed = np.asarray(state.kin.Yd, float)
    ring = thin.rings[-1]
    args = (
        state.geom.bore,
        speed,
        base.p_above[-1],
        base.p_below[-1],
        state.step / state.kin.omega,
    )
    pack_film = ring_film(ring, thin, *args)
    per_step = ring_film(ring, PAPER_L4_RINGS, *args, supply=np.full(n, 0.5e-6))
    np.testing.assert_allclose(per_step.friction, pack_film.friction, rtol=1e-12)
    unset = ring_film(ring, PAPER_L4_RINGS, *args, supply=np.full(n, np.nan))
    np.testing.assert_allclose(unset.friction, base.films[-1].friction, rtol=1e-12)
    with pytest.raises(InputError, match="supply"):
        ring_film(ring, PAPER_L4_RINGS, *args, supply=np.zeros(n))


def test_the_oil_ring_reads_the_liner_below_it_on_its_down_stroke_only(state, base):
    """The film below the oil-control ring (the skirt's liner map) starves it where
    that side leads: its down-stroke, where it loses more and touches more; the
    compression rings, which do not read it, are as they were, and a starving film
    given on the up-strokes only changes nothing."""
    n = state.crank_deg.size
    down = np.asarray(state.kin.Yd, float) > 0.0
    starved = solve_ring_pack(state, oil_ring_supply=np.full(n, 0.2e-6))
    for a, b in zip(starved.films[:-1], base.films[:-1], strict=True):
        np.testing.assert_array_equal(a.friction, b.friction)
    oil_ring, flooded = starved.films[-1], base.films[-1]
    assert oil_ring.power[down].mean() > flooded.power[down].mean()
    assert oil_ring.contact_force[down].mean() > flooded.contact_force[down].mean()
    up_only = solve_ring_pack(state, oil_ring_supply=np.where(down, np.nan, 0.2e-6))
    np.testing.assert_array_equal(up_only.power, base.power)


# --------------------------------------------------------------------------- #
# The oil a ring leaves, and the oil carried from ring to ring
# --------------------------------------------------------------------------- #


def test_a_flooded_ring_leaves_at_least_half_its_least_film(state, base):
    """A full film leaves its exit with its Couette content ``U h_T / 2`` at least (it
    ruptures at or past the least gap), and where the gas pushes oil through, more:
    the film left is half the least film or more at nine steps in ten, never below
    0.7 of it (a film closing on a reversal takes oil back in), and never above the
    gap at the trailing edge (the cap)."""
    from solver.rings import model as rings_model

    u = -np.asarray(state.kin.Yd)
    for ring, film in zip(PAPER_L4_RINGS.rings, base.films, strict=True):
        ratio = film.left_film / (0.5 * film.min_film)
        assert np.mean(ratio >= 1.0 - 1e-9) > 0.9
        assert ratio.min() > 0.7
        assert np.median(ratio) > 1.2
        drop = rings_model._ring_arrays(ring, RingNumerics().nodes_per_land)[0]
        exit_gap = film.min_film + np.where(u > 0.0, drop[-1, -1], drop[0, 0])
        assert np.all(film.left_film <= exit_gap * (1.0 + 1e-12))


def test_the_liner_map_keeps_the_oils_books(state):
    """Every film laid on the map is met by a ring or swept off below the pack by the
    oil-control ring's down-stroke: whatever the films, the books close and the map
    repeats over the cycle, to round-off (1e-12 of the oil laid)."""
    rng = np.random.default_rng(5)
    n = state.crank_deg.size
    left = rng.uniform(0.1e-6, 3e-6, (3, n))
    passes = liner_passes(np.asarray(state.kin.Y), ring_offsets(PAPER_L4_RINGS), left)
    total = passes.left_volume.sum()
    books = passes.met_volume.sum() + passes.below + passes.stored
    assert books == pytest.approx(total, rel=1e-12)
    assert abs(passes.stored) < 1e-12 * total


def test_each_ring_meets_what_the_ring_ahead_of_it_left(state):
    """Mid-stroke, going down, the oil-control ring leads: the second ring meets what
    it left and the top ring what the second left; going up the top ring leads and
    meets what it left itself on the way down, and each ring below meets the one above.
    Uniform films per ring make each of these exact."""
    n = state.crank_deg.size
    y = np.asarray(state.kin.Y)
    f = np.array([1e-6, 2e-6, 3e-6])
    passes = liner_passes(y, ring_offsets(PAPER_L4_RINGS), np.repeat(f[:, None], n, axis=1))
    stroke = y.max() - y.min()
    mid = np.abs(y - (y.min() + 0.5 * stroke)) < 0.2 * stroke
    speed = np.asarray(state.kin.Yd)
    down, up = mid & (speed > 0.0), mid & (speed < 0.0)
    np.testing.assert_allclose(passes.met[1, down], f[2], rtol=1e-12)
    np.testing.assert_allclose(passes.met[0, down], f[1], rtol=1e-12)
    np.testing.assert_allclose(passes.met[0, up], f[0], rtol=1e-12)
    np.testing.assert_allclose(passes.met[1, up], f[0], rtol=1e-12)
    np.testing.assert_allclose(passes.met[2, up], f[1], rtol=1e-12)
    assert np.all(np.isnan(passes.met[2, speed > 0.0]))  # its oil comes from below


def test_rings_fed_by_each_other_run_starved_and_lose_more(state, base):
    """With the oil carried from ring to ring the compression rings meet what the oil
    ring passes, tenths of a micron, not a flooded liner: they touch more and the pack
    loses more, the oil ring least (its down-stroke is still flooded from below)."""
    moved = solve_ring_pack(state, replace(PAPER_L4_RINGS, oil_transport=True))
    assert 1 < moved.rounds <= 30
    assert moved.passes is not None
    for i in (0, 1):
        assert np.nanmedian(moved.passes.met[i]) < 1e-6
        assert moved.films[i].contact_force.mean() > base.films[i].contact_force.mean()
    gains = [a.power.mean() / b.power.mean() for a, b in zip(moved.films, base.films, strict=True)]
    assert min(gains) > 1.0
    assert gains[2] < min(gains[:2])


def test_land_heights_give_one_per_pair_of_rings():
    assert ring_offsets(PAPER_L4_RINGS) == pytest.approx([0.0, 4.85e-3, 10.35e-3], abs=1e-12)
    with pytest.raises(InputError, match="land_heights"):
        replace(PAPER_L4_RINGS, land_heights=(3e-3,)).validate()
    with pytest.raises(InputError, match="land_heights"):
        replace(PAPER_L4_RINGS, land_heights=(3e-3, -1.0)).validate()


# --------------------------------------------------------------------------- #
# The component contract
# --------------------------------------------------------------------------- #


def test_the_component_result_follows_the_contract(state):
    r = rings_component(state, full_load_case(0.0))
    assert isinstance(r, ComponentResult)
    assert r.name == "rings"
    assert set(r.series) <= set(SERIES)
    for i in (1, 2, 3):
        for what in ("min_film", "friction", "power"):
            assert f"ring{i}_{what}" in r.series
    for key in ("rings_power", "blowby", "land1_pressure", "land2_pressure"):
        assert r.series[key].shape == (720,)
    assert r.power_loss == pytest.approx(np.mean(r.series["rings_power"]))
    assert r.friction_work == pytest.approx(r.power_loss * state.cycle_time)
    assert isinstance(r.extras, RingsExtras)
    assert r.extras.blowby_volume_flow > 0.0
    assert r.extras.oil == FixedViscosity(pytest.approx(6e-3))
    assert {"cycles", "residual"} <= set(r.convergence)
    assert all(isinstance(v, float) for v in r.convergence.values())


def test_inputs_outside_their_range_are_refused(state):
    rings = PAPER_L4_RINGS.rings
    with pytest.raises(InputError):
        solve_rings(state, replace(PAPER_L4_RINGS, rings=(*rings, rings[0])))
    with pytest.raises(InputError):
        solve_rings(state, replace(PAPER_L4_RINGS, land_volumes=(1e-6,)))
    wide = replace(rings[0], lands=(Land(2e-3, FaceProfile(5e-6)),))
    with pytest.raises(InputError):
        solve_rings(state, replace(PAPER_L4_RINGS, rings=(wide, *rings[1:])))
    with pytest.raises(InputError):
        solve_rings(state, replace(PAPER_L4_RINGS, viscosity=-1.0))


def test_a_ring_the_gas_lifts_off_the_liner_is_an_error_not_a_number(state):
    """With the groove behind the top ring vented below, the cylinder gas on its face
    pushes it off the liner: no radial equilibrium, so the solver raises."""
    top = replace(PAPER_L4_RINGS.rings[0], back_pressure="below")
    pack = replace(PAPER_L4_RINGS, rings=(top, *PAPER_L4_RINGS.rings[1:]))
    with pytest.raises(ConvergenceError, match="lifts the ring"):
        solve_rings(state, pack)


def test_the_contact_force_and_share_are_exported_and_physical(state):
    """``ring{i}_contact_force`` [N] and ``ring{i}_contact_share`` [-]: the asperity
    force is never negative, its share of the radial load lies in [0, 1], is zero
    exactly where there is no contact, and is large at the dead centres (the
    contact-share test above) while the compression rings ride a full film mid-stroke."""
    r = solve_rings(state)
    for i in (1, 2, 3):
        force, share = r.series[f"ring{i}_contact_force"], r.series[f"ring{i}_contact_share"]
        assert SERIES[f"ring{i}_contact_force"].si_unit == "N"
        assert SERIES[f"ring{i}_contact_share"].si_unit == "-"
        assert force.shape == share.shape == (720,)
        assert np.all(force >= 0.0)
        assert np.all((share >= 0.0) & (share <= 1.0))
        assert np.array_equal(share > 0.0, force > 0.0)
        assert share.max() > 0.5
    # the ring's load (tension) is what contact and film share: the contact force stays
    # below it plus the gas force on the ring's face
    top = PAPER_L4_RINGS.rings[0]
    cap = top.tension * 2.0 * math.pi + state.pressure.max() * top.width * math.pi * BORE
    assert r.series["ring1_contact_force"].max() < cap
    assert r.series["ring1_contact_share"][80:100].max() < 1e-3
