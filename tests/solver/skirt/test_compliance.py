"""The compliant skirt land (docs/model.md §Skirt compliance): its balance, its limits
and what it does to the film.

Tolerances and why:

* the balance ``K q = sum (p + P_c) phi dA`` is settled to a deflection error of
  ``3 reynolds_rtol`` of ``q`` (the film's own accuracy) plus 1e-6 of the least gap,
  and held to that.
* a stiff land (5e11 N/m, the deflection about 1e-4 of the clearance under the cycle's
  largest load) against the rigid skirt over a cycle: the loss moves by the
  deflection's share of the gap, so 2e-3 relative.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from solver.case import crank_train_state
from solver.params import Case, InputError, OperatingPoint, Options
from solver.presets import PAPER_L4, load_preset
from solver.skirt import PAPER_L4_SKIRT, SkirtNumerics, solve_skirt, with_changes
from solver.skirt.model import _Model
from tests.solver.skirt.test_skirt import assert_one_periodic_motion

C = PAPER_L4_SKIRT.geometry.clearance
FAST = SkirtNumerics(n_circumferential=16, n_axial=12)
"""Coarse numerics for cycle tests (with a 5 deg crank step)."""
TIGHT = SkirtNumerics(n_circumferential=20, n_axial=16, reynolds_rtol=1e-10)
"""A tight film for the balance at one state."""
LOADED = (np.array([20e-6, 22e-6]), np.array([0.0, 0.0]), 7.0)
"""The thrust land pressed to within a few microns at the lower edge, sliding at 7 m/s."""


def _land(stiffness: float | None, numerics: SkirtNumerics = TIGHT):
    return _Model(with_changes(PAPER_L4_SKIRT, land_stiffness=stiffness), numerics, 0.0).lands[0]


def _state(step_deg: float = 5.0):
    op = OperatingPoint(2000.0 * math.pi / 30.0, load_preset("full", 2000.0))
    case = Case(PAPER_L4, op, 0.0, Options(crank_step_deg=step_deg, components=()))
    return crank_train_state(case)[0]


def test_the_deflection_balances_the_film_weighted_by_the_mode():
    land = _land(10e6)
    ev = land.evaluate(*LOADED, warm=False)
    q = ev.deflection
    modal_force = float(np.sum((ev.p + ev.pc) * land.mode_area))
    assert q > 0.1 * C  # a soft land gives by a good part of the clearance
    # settled to its stated tolerance: 1e-6 of the least gap plus 3 rtol of the force
    h_least = float(land.h0.min())
    assert abs(10e6 * q - modal_force) <= 1e-6 * 10e6 * h_least + 3e-10 * modal_force
    # the land's gap is the rigid gap opened by q (z/L)^2
    rigid = _land(None).evaluate(*LOADED, warm=False)
    np.testing.assert_allclose(ev.h - rigid.h, q * land.mode, rtol=0, atol=1e-15)


def test_a_compliant_land_spreads_its_load_over_a_thicker_film():
    rigid = _land(None).evaluate(*LOADED, warm=False)
    soft = _land(10e6).evaluate(*LOADED, warm=False)
    assert soft.forces.min_film > rigid.forces.min_film
    assert float(soft.p.max()) < float(rigid.p.max())
    # the softer, the more it gives
    stiffer = _land(30e6).evaluate(*LOADED, warm=False)
    assert 0.0 < stiffer.deflection < soft.deflection


@pytest.mark.parametrize("stiffness", [10e6, 30e6])
def test_the_jacobian_with_the_lands_give_matches_finite_differences(stiffness):
    """The give's part by superposition, against central differences of the settled
    forces; within 6 % (the flow factors' slopes are left out, as in the rigid
    film's Jacobian), where the rigid film's alone is 5-40x too stiff."""
    model = _Model(
        with_changes(PAPER_L4_SKIRT, land_stiffness=stiffness),
        SkirtNumerics(20, 16, reynolds_rtol=1e-11),
        0.0,
    )
    model.dt = 1e-4
    for land in model.lands:
        land.deflection_old = 5e-6
    e, v, speed = np.array([18e-6, 21e-6]), np.array([2e-3, 1e-3]), 7.0
    evals = model.evaluate(e, v, speed)
    jac = model.jacobian(evals)
    x0 = np.concatenate([v, e])
    # eccentricity steps of 1e-8 m: well above the deflection's settling noise (about
    # 1e-6 of the least gap, 2.5e-11 m), which swamps differences of 2e-9 m
    for k, d in enumerate([1e-4, 1e-4, 1e-8, 1e-8]):
        out = []
        for sgn in (1.0, -1.0):
            x = x0.copy()
            x[k] += sgn * d
            for land, ev in zip(model.lands, evals, strict=True):
                land.last, land.deflection, land.predictor = ev, ev.deflection, None
            moved = model.evaluate(x[2:], x[:2], speed)
            out.append(sum(np.array([f.hydro_force + f.contact_force,
                                     f.hydro_moment + f.contact_moment])
                           for f in (m.forces for m in moved)))  # fmt: skip
        fd = (out[0] - out[1]) / (2 * d)
        np.testing.assert_allclose(jac[:2, k], fd, rtol=0.06, err_msg=f"column {k}")


def test_a_stiff_land_is_the_rigid_skirt_over_a_cycle():
    state = _state()
    rigid = solve_skirt(state, PAPER_L4_SKIRT, FAST)
    stiff = solve_skirt(state, with_changes(PAPER_L4_SKIRT, land_stiffness=5e11), FAST)
    assert stiff.power_loss == pytest.approx(rigid.power_loss, rel=2e-3)
    assert rigid.extras.land_deflection is None
    give = stiff.extras.land_deflection
    assert give is not None
    # at full load the thrust land carries the firing stroke's side force
    assert 0.0 < give.antithrust < give.thrust < 1e-3 * C  # about F / K: nanometres


def test_a_compliant_skirt_solves_a_cycle_at_part_load():
    """At part load the lightly loaded land's balance has two roots without the
    deflection's squeeze; with it the march is continuous and converges (a march that
    does not raises ConvergenceError)."""
    op = OperatingPoint(2000.0 * math.pi / 30.0, load_preset("part", 2000.0))
    case = Case(PAPER_L4, op, 0.0, Options(crank_step_deg=5.0, components=()))
    state = crank_train_state(case)[0]
    res = solve_skirt(state, with_changes(PAPER_L4_SKIRT, land_stiffness=30e6), FAST)
    assert math.isfinite(res.power_loss)
    assert res.power_loss > 0.0


def test_a_compliant_land_that_ends_where_its_warm_up_did_takes_one_cycle():
    """The one-cycle test holds the deflections as well as the eccentricities: the
    land's give is state too (its squeeze). 2 deg against the 4 deg warm-up step."""
    state = _state(2.0)
    soft = with_changes(PAPER_L4_SKIRT, land_stiffness=30e6)
    one = solve_skirt(state, soft, FAST)
    assert one.convergence["cycles"] == 1.0
    whole = solve_skirt(state, soft, replace(FAST, warmup_tail_deg=0.0))
    assert whole.convergence["cycles"] >= 2
    assert_one_periodic_motion(one, whole)


def test_stiffness_out_of_range_is_refused():
    with pytest.raises(InputError, match="land_stiffness"):
        with_changes(PAPER_L4_SKIRT, land_stiffness=-1.0)
    with pytest.raises(InputError, match="land_stiffness"):
        with_changes(PAPER_L4_SKIRT, land_stiffness=math.inf)


# --- the compliant land on the mass-conserving film ---

MC = with_changes(PAPER_L4_SKIRT, film="mass_conserving")


def test_on_the_mass_conserving_film_the_deflection_balances_the_film_and_opens_the_gap():
    """One step of 1e-4 s from a full clearance: the same balance, settled to the same
    tolerance, and the gap the rigid one opened by ``q (z/L)^2``."""
    soft = _Model(with_changes(MC, land_stiffness=10e6), TIGHT, 0.0).lands[0]
    ev = soft.evaluate(*LOADED, warm=False, dt=1e-4)
    q = ev.deflection
    modal_force = float(np.sum((ev.p + ev.pc) * soft.mode_area))
    assert q > 0.01 * C
    h_least = float(soft.h0.min())
    assert abs(10e6 * q - modal_force) <= 1e-6 * 10e6 * h_least + 3e-10 * modal_force
    rigid = _Model(MC, TIGHT, 0.0).lands[0].evaluate(*LOADED, warm=False, dt=1e-4)
    np.testing.assert_allclose(ev.h - rigid.h, q * soft.mode, rtol=0, atol=1e-15)
    assert float(ev.p.max()) < float(rigid.p.max())


def test_on_the_mass_conserving_film_a_stiff_land_steps_as_the_rigid_one():
    """Ten steps of 1e-4 s closing the gap, each from the last accepted film: a land of
    5e11 N/m gives by nanometres, so its forces stay as near the rigid land's as the
    give moves the squeeze and the wedge, step after step: its storage steps the gap,
    the give with it, from the accepted one. (Over whole cycles the
    comparison needs the default numerics: on coarse grids the rigid film's own motion
    varies from cycle to cycle by a few per cent.)"""
    rigid = _Model(MC, TIGHT, 0.0).lands[0]
    stiff = _Model(with_changes(MC, land_stiffness=5e11), TIGHT, 0.0).lands[0]
    _, v, speed = LOADED
    for k in range(10):
        e = np.array([1.8e-6, 2.2e-6]) * (k + 1)  # towards LOADED, 2 um a step
        pair = [land.evaluate(e, v, speed, warm=k > 0, dt=1e-4) for land in (rigid, stiff)]
        forces = [ev.forces.hydro_force + ev.forces.contact_force for ev in pair]
        q = pair[1].deflection
        assert 0.0 < q < 1e-3 * C
        # the squeeze: the give's change against the gap's (1.8-2.2 um a step); the
        # wedge: the give over the least film, times the film's h^-3
        tol = abs(q - stiff.deflection_old) / 1.8e-6 + 3.0 * q / pair[1].forces.min_film
        assert forces[1] == pytest.approx(forces[0], rel=tol), f"step {k}"
        assert forces[1] != forces[0]  # it does give
        for land in (rigid, stiff):
            land.accept_film(1e-4)
        stiff.accept_deflection()


def test_on_the_mass_conserving_film_a_compliant_skirt_closes_its_oil_books():
    """Issue 15's 1e-6 of the throughput, with a soft land at part load: the gap's
    change by the give is oil the clearance holds, stepped through the storage."""
    op = OperatingPoint(2000.0 * math.pi / 30.0, load_preset("part", 2000.0))
    case = Case(PAPER_L4, op, 0.0, Options(crank_step_deg=5.0, components=()))
    state = crank_train_state(case)[0]
    res = solve_skirt(state, with_changes(MC, land_stiffness=10e6), FAST)
    conv = res.convergence
    assert conv["oil_balance_gap"] <= 1e-6
    assert conv["oil_balance_strip"] <= 1e-6
    give = res.extras.land_deflection
    assert give is not None
    assert give.thrust > 0.01 * C
