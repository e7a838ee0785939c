"""Piston skirt (solver.skirt): symmetry, the kernels, energy, convergence, the paper's trends.

Tolerances and why:

* symmetry (zero load, mirror): the two lands are the same problem with the side
  flipped, solved in the same order, so they agree to round-off; 1e-9 C allows
  for summation order.
* steady sliding against the kernels: the same discrete problem built from the
  gap of docs/model.md §Skirt gap with :mod:`solver.lubrication` alone and solved exactly (active
  set), the skirt's PSOR at ``rtol = 1e-12``: 1e-9 relative.
* energy: ``friction_work`` is the periodic trapezoidal integral of the power,
  which on the uniform periodic grid is the mean times the cycle time: 1e-12.
* convergence (slow): 2 % as the issue asks.
* trends (slow): signs and orderings only. They run at 30 x 20 nodes and 2 deg,
  which the convergence test holds within 1 % of the default numerics.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from api.defaults import SKIRT_DEFAULTS
from solver.case import crank_train_state
from solver.components import ComponentResult, ConvergenceError, CrankTrainState
from solver.extras import FixedViscosity
from solver.lubrication import reynolds as rey
from solver.lubrication import roughness as rough
from solver.params import Case, InputError, OperatingPoint, Options
from solver.presets import PAPER_L4, load_preset
from solver.result import SERIES
from solver.skirt import (
    PAPER_L4_SKIRT,
    SkirtGeometry,
    SkirtMarch,
    SkirtNumerics,
    film_forces,
    mass_matrix,
    skirt_component,
    slap_energy,
    solve_skirt,
    with_changes,
)

SKIRT_KEYS = (
    "skirt_e_top",
    "skirt_e_bottom",
    "skirt_tilt",
    "skirt_min_film",
    "skirt_min_film_thrust",
    "skirt_min_film_antithrust",
    "skirt_hydro_force",
    "skirt_contact_force",
    "skirt_friction",
    "skirt_power",
)
FAST = SkirtNumerics(n_circumferential=20, n_axial=12)
"""Coarse numerics for the quick tests (with a 5 deg crank step)."""
TREND = SkirtNumerics(n_circumferential=30, n_axial=20)
"""The trend tests' numerics (with a 2 deg step): within 1 % of the default."""
STARVED = with_changes(PAPER_L4_SKIRT, oil_film=5e-6)
"""A liner carrying 5 um of oil to the skirt."""
C = PAPER_L4_SKIRT.geometry.clearance


@functools.lru_cache(maxsize=64)
def crank_state(
    rpm: float = 2000.0, load: str = "full", offset_mm: float = 0.0, step_deg: float = 1.0
) -> CrankTrainState:
    """The crank-train state ``run_case`` hands the components (built the same way)."""
    op = OperatingPoint(rpm * math.pi / 30.0, load_preset(load, rpm))
    case = Case(PAPER_L4, op, offset_mm * 1e-3, Options(crank_step_deg=step_deg, components=()))
    return crank_train_state(case)[0]


@functools.lru_cache(maxsize=64)
def fast_result(rpm: float = 2000.0, load: str = "full", offset_mm: float = 0.0):
    return solve_skirt(crank_state(rpm, load, offset_mm, 5.0), PAPER_L4_SKIRT, FAST)


# --------------------------------------------------------------------------- #
# Inputs
# --------------------------------------------------------------------------- #


def test_every_default_has_a_source_and_the_masses_are_the_presets():
    paths = {d.path for d in SKIRT_DEFAULTS}
    for group in ("geometry", "inertia", "surfaces", "lubricant"):
        for name in getattr(PAPER_L4_SKIRT, group).__dataclass_fields__:
            if name.startswith("profile_"):
                name = "profile"
            assert f"skirt.{name}" in paths, name
    assert all(d.source for d in SKIRT_DEFAULTS)
    m = PAPER_L4_SKIRT.inertia
    assert m.piston_mass + m.pin_mass == pytest.approx(0.305)
    assert (m.piston_mass, m.pin_mass) == (PAPER_L4.masses.piston, PAPER_L4.masses.pin)
    g = PAPER_L4_SKIRT.geometry
    assert 2 * g.radius == PAPER_L4.crank_train.bore
    assert 10e-6 <= g.clearance <= 30e-6
    assert 10e-6 <= max(g.profile_drop) <= 30e-6
    assert 0.3e-6 <= PAPER_L4_SKIRT.surfaces.sigma <= 0.8e-6


def test_inputs_out_of_range_are_refused():
    g = PAPER_L4_SKIRT.geometry
    with pytest.raises(InputError, match="clearance"):
        replace(g, clearance=-1e-6)
    with pytest.raises(InputError, match="profile_z"):
        SkirtGeometry(g.length, g.radius, g.clearance, g.arc_deg, (0.0, 0.0), (0.0, 0.0),
                      g.ovality, g.pin_height, g.cg_height)  # fmt: skip
    with pytest.raises(InputError, match="gamma"):
        with_changes(PAPER_L4_SKIRT, gamma=0.1)
    with pytest.raises(InputError):
        with_changes(PAPER_L4_SKIRT, no_such_field=1.0)
    with pytest.raises(InputError, match="warmup_tail_deg"):
        SkirtNumerics(warmup_tail_deg=-1.0)
    with pytest.raises(InputError, match="power_tol"):
        SkirtNumerics(power_tol=0.0)


def test_the_mass_matrix_is_the_free_body_diagram():
    """Row 1: m_pin x_P'' + m_pis x_G''; row 2: I psi'' - m_pis (a - b) x_G''."""
    g, m = PAPER_L4_SKIRT.geometry, PAPER_L4_SKIRT.inertia
    L, a, b = g.length, g.pin_height, g.cg_height
    acc = np.array([3.0, -2.0])  # e_t'', e_b''
    x_p = acc[0] + (acc[1] - acc[0]) * a / L
    x_g = acc[0] + (acc[1] - acc[0]) * b / L
    psi = (acc[1] - acc[0]) / L
    expect = [m.pin_mass * x_p + m.piston_mass * x_g,
              m.piston_inertia * psi - m.piston_mass * (a - b) * x_g]  # fmt: skip
    np.testing.assert_allclose(mass_matrix(PAPER_L4_SKIRT) @ acc, expect, rtol=1e-14)


# --------------------------------------------------------------------------- #
# The lands against the kernels alone
# --------------------------------------------------------------------------- #


def _faces(a: np.ndarray, axis: int) -> np.ndarray:
    lo = [slice(None)] * 2
    hi = [slice(None)] * 2
    lo[axis], hi[axis] = slice(None, -1), slice(1, None)
    return 0.5 * (a[tuple(lo)] + a[tuple(hi)])


def kernel_land(e_t, e_b, piston_speed, side, params=PAPER_L4_SKIRT, nx=60, nz=40):
    """One land from docs/model.md §Skirt gap with the lubrication kernels only: lateral force,
    moment about the pin, shear friction on the skirt, asperity force and moment."""
    g, s = params.geometry, params.surfaces
    eta = params.lubricant.viscosity
    half = 0.5 * g.radius * math.radians(g.arc_deg)
    grid = rey.Grid2D(rey.Grid1D.uniform(2 * half, nx, start=-half),
                      rey.Grid1D.uniform(g.length, nz))  # fmt: skip
    th = grid.x.nodes[:, None] / g.radius
    z = grid.z.nodes[None, :]
    tilt = e_t + (e_b - e_t) * z / g.length
    f = np.interp(z, g.profile_z, g.profile_drop)
    h = g.clearance + f + 0.25 * g.ovality * (1 - np.cos(2 * th)) + side * tilt * np.cos(th)
    sig = rough.combined_roughness(s.sigma_skirt, s.sigma_liner)
    H = h / sig
    Hf = np.maximum(H, 0.5)
    with np.errstate(over="ignore"):  # the unused branch of the phi_s fit, at large H
        phi_s = _faces(rough.phi_s(Hf, s.gamma, s.sigma_liner, s.sigma_skirt), 1)
    pb = rey.film_2d(
        grid, sig * Hf, eta, -piston_speed,  # the liner moves in the skirt's frame
        phi_x=_faces(rough.phi_x(Hf, s.gamma), 0),
        phi_z=_faces(rough.phi_z(Hf, s.gamma), 1),
        phi_s=phi_s, sigma=sig, h_t=sig * rough.expected_gap(H),
    )  # fmt: skip
    sol = rey.solve(pb, rey.ReynoldsSettings(method="active_set"))
    cos = np.cos(th) + 0 * z
    arm = (g.pin_height - z) * cos
    hz = _faces(sig * Hf, 1)
    Hz = hz / sig
    skirt = replace(pb, speed=piston_speed)  # the skirt slides at +dY/dt over the liner
    shear = rey.friction(skirt, sol, hz, eta, rough.phi_f(Hz),
                         rough.phi_fs(Hz, s.gamma, s.sigma_skirt, s.sigma_liner),
                         rough.phi_fp(Hz, s.gamma))  # fmt: skip
    pc = rough.asperity_pressure(H, s.asperities())
    boundary = -s.boundary_friction * np.sign(piston_speed) * rey.load(grid, pc)
    return {
        "hydro_force": side * rey.load(grid, sol.p, weight=cos),
        "hydro_moment": -side * rey.load(grid, sol.p, weight=arm),
        "hydro_friction": shear,
        "friction": shear + boundary,
        "contact_force": side * rey.load(grid, pc, weight=cos),
        "contact_moment": -side * rey.load(grid, pc, weight=arm),
        "min_film": float(h.min()),
    }


@pytest.mark.parametrize(
    ("e_t", "e_b", "speed"),
    # eccentricities as fractions of the clearance C
    [(0.67 * C, 0.33 * C, 8.0), (0.93 * C, 0.93 * C, -6.0), (-0.8 * C, 0.6 * C, 11.0)],
    ids=["thrust-loaded", "in-contact", "tilted"],
)
def test_steady_sliding_forces_equal_the_kernels(e_t, e_b, speed):
    tight = SkirtNumerics(reynolds_rtol=1e-12)
    ff = film_forces(e_t, e_b, 0.0, 0.0, speed, PAPER_L4_SKIRT, tight)
    for land, side in ((ff.thrust, -1.0), (ff.antithrust, 1.0)):
        ref = kernel_land(e_t, e_b, speed, side, nx=tight.n_circumferential, nz=tight.n_axial)
        scale = max(abs(v) for v in ref.values())
        for name, value in ref.items():
            assert getattr(land, name) == pytest.approx(value, rel=1e-9, abs=1e-9 * scale), name
    # the case in contact does touch; the others keep a film
    assert (ff.thrust.contact_force != 0.0) == (e_t == e_b)


def test_the_superposition_jacobian_matches_finite_differences():
    """The check of the Newton Jacobian: squeeze columns exact on a fixed set; the
    eccentricity columns leave out the flow factors' slopes (a few per cent)."""
    from solver.skirt.model import _Model

    model = _Model(PAPER_L4_SKIRT, SkirtNumerics(reynolds_rtol=1e-12), 0.0)
    land = model.lands[0]
    e, v, speed = np.array([11e-6, 6e-6]), np.array([2e-4, -1e-4]), 7.0
    jac = land.jacobian(land.evaluate(e, v, speed, warm=False))
    steps = [1e-6, 1e-6, 1e-9, 1e-9]
    for k, d in enumerate(steps):
        x = np.concatenate([v, e])
        out = []
        for sgn in (1.0, -1.0):
            y = x.copy()
            y[k] += sgn * d
            lf = land.evaluate(y[2:], y[:2], speed, warm=False).forces
            out.append(np.array([lf.hydro_force + lf.contact_force,
                                 lf.hydro_moment + lf.contact_moment]))  # fmt: skip
        fd = (out[0] - out[1]) / (2 * d)
        tol = 1e-5 if k < 2 else 0.05
        np.testing.assert_allclose(jac[:2, k], fd, rtol=tol, err_msg=f"column {k}")


# --------------------------------------------------------------------------- #
# Symmetry
# --------------------------------------------------------------------------- #


def _without_lateral_load(state: CrankTrainState) -> CrankTrainState:
    kin = replace(state.kin, beta=np.zeros_like(state.kin.beta))
    return replace(state, kin=kin, geom=replace(state.geom, pin_offset=0.0))


def test_zero_lateral_load_and_no_tilt_keep_the_skirt_centred():
    r = solve_skirt(_without_lateral_load(crank_state(2000, "full", 0.0, 5.0)), numerics=FAST)
    s = r.series
    assert np.max(np.abs(s["skirt_e_top"])) <= 1e-9 * C
    assert np.max(np.abs(s["skirt_e_bottom"])) <= 1e-9 * C
    assert np.max(np.abs(s["skirt_tilt"])) <= 1e-9 * C / PAPER_L4_SKIRT.geometry.length
    np.testing.assert_allclose(s["skirt_min_film_thrust"], s["skirt_min_film_antithrust"])
    assert np.max(np.abs(s["skirt_hydro_force"])) <= 1e-6
    assert r.power_loss > 0.0  # centred, it still shears the oil


def test_flipping_every_lateral_force_mirrors_the_eccentricities():
    """beta, the pin offset C_p and the CG offset C_g change sign: e_t, e_b and the
    lateral forces change sign, the thrust and anti-thrust films trade places."""
    base = crank_state(2000, "full", 12.0, 5.0)
    cp, cg = 0.4e-3, 0.3e-3
    a = replace(base, geom=replace(base.geom, pin_offset=cp))
    b = replace(a, kin=replace(a.kin, beta=-a.kin.beta), geom=replace(a.geom, pin_offset=-cp))
    ra = solve_skirt(a, with_changes(PAPER_L4_SKIRT, cg_offset=cg), FAST)
    rb = solve_skirt(b, with_changes(PAPER_L4_SKIRT, cg_offset=-cg), FAST)
    sa, sb = ra.series, rb.series
    assert np.max(np.abs(sa["skirt_e_top"])) > 0.5 * C  # the case does move
    for key in ("skirt_e_top", "skirt_e_bottom", "skirt_tilt"):
        np.testing.assert_allclose(sb[key], -sa[key], rtol=0, atol=1e-9 * C, err_msg=key)
    for key in ("skirt_hydro_force", "skirt_contact_force"):
        scale = np.max(np.abs(sa[key])) + 1.0
        np.testing.assert_allclose(sb[key], -sa[key], rtol=0, atol=1e-9 * scale, err_msg=key)
    np.testing.assert_allclose(sb["skirt_min_film_thrust"], sa["skirt_min_film_antithrust"],
                               rtol=0, atol=1e-9 * C)  # fmt: skip
    np.testing.assert_allclose(sb["skirt_power"], sa["skirt_power"], rtol=1e-9, atol=1e-9)
    assert rb.power_loss == pytest.approx(ra.power_loss, rel=1e-9)


# --------------------------------------------------------------------------- #
# A cycle: shape, energy, convergence
# --------------------------------------------------------------------------- #


def test_a_cycle_returns_every_skirt_series_in_si():
    r = fast_result()
    assert isinstance(r, ComponentResult)
    assert r.name == "skirt"
    assert set(r.series) == set(SKIRT_KEYS)
    assert set(r.series) <= set(SERIES)
    n = crank_state(2000, "full", 0.0, 5.0).crank_deg.size
    for key in SKIRT_KEYS:
        assert r.series[key].shape == (n,)
        assert np.all(np.isfinite(r.series[key]))
    s = r.series
    np.testing.assert_allclose(
        s["skirt_min_film"], np.minimum(s["skirt_min_film_thrust"], s["skirt_min_film_antithrust"])
    )
    # the skirt stays within its clearance plus the barrel (micrometres)
    assert np.max(np.abs(s["skirt_e_top"])) < 3 * C
    assert r.extras.slap_energy > 0.0


def test_friction_work_is_the_integral_of_a_power_that_is_never_negative():
    r = fast_result()
    state = crank_state(2000, "full", 0.0, 5.0)
    power = r.series["skirt_power"]
    assert np.all(power >= 0.0)
    np.testing.assert_allclose(power, np.abs(r.series["skirt_friction"] * state.kin.Yd))
    dt = state.cycle_time / power.size
    periodic = np.append(power, power[0])
    assert r.friction_work == pytest.approx(np.trapezoid(periodic, dx=dt), rel=1e-12)
    assert r.power_loss == pytest.approx(r.friction_work / state.cycle_time, rel=1e-12)


def test_friction_opposes_the_sliding():
    r = fast_result()
    yd = crank_state(2000, "full", 0.0, 5.0).kin.Yd
    fast = np.abs(yd) > 1.0
    assert np.all(np.sign(r.series["skirt_friction"][fast]) == -np.sign(yd[fast]))


def test_the_cycles_are_bounded_and_reported():
    r = fast_result()
    conv = r.convergence
    assert 2 <= conv["cycles"] <= FAST.max_cycles
    assert conv["residual"] <= FAST.cycle_tol
    assert conv["newton_max"] <= FAST.max_newton
    with pytest.raises(ConvergenceError, match="cycle did not repeat"):
        solve_skirt(crank_state(2000, "full", 0.0, 5.0), numerics=replace(
            FAST, max_cycles=2, cycle_tol=1e-12))  # fmt: skip


def test_the_warm_up_saves_a_cycle_and_changes_the_result_within_the_tolerance():
    state = crank_state(2000, "full", 0.0, 5.0)
    cold = fast_result()  # 5 deg against a 4 deg warm-up step: none
    warm = solve_skirt(state, numerics=replace(FAST, warmup_step_deg=10.0))
    assert cold.convergence["warmup_cycles"] == 0.0
    assert warm.convergence["warmup_cycles"] == 1.0
    assert warm.convergence["cycles"] < cold.convergence["cycles"]
    assert warm.convergence["steps"] < cold.convergence["steps"]
    assert_one_periodic_motion(warm, cold)


def test_a_warm_up_whose_steps_are_too_long_starts_again_at_half_of_them(monkeypatch):
    """The warm-up only finds a start: where its coarse pass fails (the motion's
    Newton iteration, too long a step for it), the solve starts again from rest at half
    that step, says so, and ends as a solve given the shorter warm-up step does; and
    where half would be no warm-up at all, it fails as before."""
    from solver.skirt import model as skirt_model

    state = crank_state(2000, "full", 0.0, 2.5)
    coarse = replace(FAST, warmup_step_deg=10.0)  # stride 4: 10 deg, then 5 deg
    cycle = skirt_model._March.cycle
    failed: list[float] = []

    def first_coarse_pass_fails(self, crank, loads, dt, n):
        if n == 0 and not failed and crank.size > 1 and crank[1] - crank[0] > 9.0:
            failed.append(float(crank[1] - crank[0]))
            raise ConvergenceError("skirt: Newton did not converge (made to fail)")
        return cycle(self, crank, loads, dt, n)

    monkeypatch.setattr(skirt_model._March, "cycle", first_coarse_pass_fails)
    again = solve_skirt(state, numerics=coarse)
    assert failed == [pytest.approx(10.0)]
    assert again.convergence["warmup_retries"] == 1.0
    monkeypatch.setattr(skirt_model._March, "cycle", cycle)
    halved = solve_skirt(state, numerics=replace(FAST, warmup_step_deg=5.0))
    assert "warmup_retries" not in halved.convergence
    assert again.power_loss == halved.power_loss
    np.testing.assert_array_equal(again.series["skirt_e_top"], halved.series["skirt_e_top"])

    def every_coarse_pass_fails(self, crank, loads, dt, n):
        if n == 0 and crank.size > 1 and crank[1] - crank[0] > 4.0:
            raise ConvergenceError("skirt: Newton did not converge (made to fail)")
        return cycle(self, crank, loads, dt, n)

    monkeypatch.setattr(skirt_model._March, "cycle", every_coarse_pass_fails)
    with pytest.raises(ConvergenceError, match="made to fail"):
        solve_skirt(state, numerics=replace(FAST, warmup_step_deg=5.0))


def assert_one_periodic_motion(a, b):
    """Two answers of one periodic motion: their eccentricities within the tolerance
    of the traces' comparison (twice it: each is that far from the periodic one), the
    power within 1e-3 (the comparison's 1e-3 C moves the films by about 1e-3 of
    themselves)."""
    for key in ("skirt_e_top", "skirt_e_bottom"):
        change = np.max(np.abs(a.series[key] - b.series[key]))
        assert change <= 2 * FAST.cycle_tol * C, key
    assert a.power_loss == pytest.approx(b.power_loss, rel=1e-3)


def test_after_the_warm_up_one_cycle_that_ends_where_it_started_is_the_periodic_one():
    # 2 deg against the 4 deg warm-up step: a warm-up whose last 180 deg are at 2 deg
    state = crank_state(2000, "part", 0.0, 2.0)
    one = solve_skirt(state, numerics=FAST)
    assert one.convergence["warmup_cycles"] == 1.0
    assert one.convergence["cycles"] == 1.0
    assert one.convergence["residual"] <= FAST.cycle_tol
    # without the warm-up's tail at the case's step there is no end to hold the first
    # cycle against, and whole cycles are compared until two agree
    whole = solve_skirt(state, numerics=replace(FAST, warmup_tail_deg=0.0))
    assert whole.convergence["cycles"] >= 2
    assert_one_periodic_motion(one, whole)


def test_a_first_cycle_that_does_not_end_where_it_started_goes_on_to_whole_cycles():
    state = crank_state(2000, "part", 0.0, 2.0)
    end = solve_skirt(state, numerics=FAST).convergence["residual"]
    # a tenth of the first cycle's end change: the first cycle is not kept, and the
    # second, compared whole, cannot agree with it that closely (they differ by about
    # the end change, the steps' Newton tolerance adding up over the cycle)
    strict = replace(FAST, cycle_tol=0.1 * end, max_cycles=2)
    with pytest.raises(ConvergenceError, match="did not repeat within 2 cycles"):
        solve_skirt(state, numerics=strict)


def test_a_newton_iteration_that_cannot_converge_raises():
    with pytest.raises(ConvergenceError, match="Newton did not converge"):
        solve_skirt(crank_state(2000, "full", 0.0, 5.0),
                    numerics=replace(FAST, max_newton=2, newton_tol=1e-12))  # fmt: skip


@pytest.mark.parametrize(("rpm", "load"), [(2000, "part"), (4000, "full")])
def test_the_default_newton_tolerance_is_far_inside_the_cycle_tolerance(rpm, load):
    """Each step taking its last correction (its error about the square of that), the
    default tolerance against one 50 times tighter: the cycle within a tenth of the
    cycles' comparison (measured 6e-5 C at part load, where the tilt is nearly free),
    the power within 1e-4, far under the 2e-4 the step's halving moves it (measured
    3e-6)."""
    state = crank_state(rpm, load, 0.0, 2.0)
    default = solve_skirt(state, numerics=FAST)
    tight = solve_skirt(state, numerics=replace(FAST, newton_tol=1e-7))
    for key in ("skirt_e_top", "skirt_e_bottom"):
        change = np.max(np.abs(default.series[key] - tight.series[key]))
        assert change <= 0.1 * FAST.cycle_tol * C, key
    assert default.power_loss == pytest.approx(tight.power_loss, rel=1e-4)
    # and the tighter tolerance costs more iterations a step
    assert default.convergence["newton_mean"] < tight.convergence["newton_mean"]


def test_slap_energy_takes_the_largest_lateral_energy_of_each_crossing():
    x = np.array([1.0, 1.0, -1.0, -1.0, -1.0, 1.0])
    ke = np.array([0.1, 0.2, 3.0, 0.5, 0.4, 2.0])
    # crossings at 2 (energy until 5: max 3.0) and at 5 (until 2, wrapping: max 2.0)
    assert slap_energy(x, ke) == (pytest.approx(5.0), 2)
    assert slap_energy(np.ones(4), ke[:4]) == (0.0, 0)


def test_the_adapter_reads_the_engine_skirt_or_the_default():
    """``skirt_component`` solves the engine's skirt, else the paper's, with the default
    numerics, on the lubricant's fixed viscosity when the engine has no oil."""
    state = crank_state(2000, "full", 0.0, 5.0)
    r = skirt_component(state, SimpleNamespace(engine=PAPER_L4, options=Options()))
    assert r.power_loss == pytest.approx(solve_skirt(state).power_loss, rel=1e-12)
    assert r.extras.oil == FixedViscosity(PAPER_L4_SKIRT.lubricant.viscosity)
    engine = replace(PAPER_L4, skirt=with_changes(PAPER_L4_SKIRT, viscosity=3.4e-3))
    thin = skirt_component(state, SimpleNamespace(engine=engine, options=Options()))
    assert thin.power_loss < r.power_loss


def test_a_starved_liner_lowers_the_friction_and_plenty_of_oil_is_flooded():
    state = crank_state(2000, "full", 0.0, 5.0)
    plenty = solve_skirt(state, with_changes(PAPER_L4_SKIRT, oil_film=0.5e-3), FAST)
    assert plenty.power_loss == pytest.approx(fast_result().power_loss, rel=1e-12)
    starved = solve_skirt(state, STARVED, FAST)
    assert starved.power_loss < 0.8 * plenty.power_loss


MASS_CONSERVING = with_changes(
    PAPER_L4_SKIRT, film="mass_conserving", lower_liner_film=10e-6, ring_film=2e-6
)
"""The mass-conserving film, fed 10 um below the skirt and 2 um by the oil ring."""
MC_NUMERICS = SkirtNumerics(8, 12, max_cycles=3, cycle_tol=0.9, warmup_step_deg=0.0)
"""Three cycles on a coarse grid, whatever they change: the books, not the motion."""


@pytest.mark.slow
def test_the_mass_conserving_film_is_done_when_its_power_repeats_three_times_running():
    """Its path can take one of two ways over part of the cycle while its power
    repeats: with the trace's test out of reach (1e-9 C) the cycles end on the
    power's, and a film held to too few cycles says how far its power was."""
    state = crank_state(2000, "part", 0.0, 4.0)
    numerics = replace(MC_NUMERICS, max_cycles=12, cycle_tol=1e-9)
    result = solve_skirt(state, MASS_CONSERVING, numerics)
    conv = result.convergence
    assert 4 <= conv["cycles"] < numerics.max_cycles
    assert conv["residual"] > numerics.cycle_tol
    assert conv["power_change"] <= numerics.power_tol
    with pytest.raises(ConvergenceError, match="its power changed by"):
        solve_skirt(state, MASS_CONSERVING, replace(numerics, max_cycles=3))
    # the Reynolds film's cycles are held to the trace alone
    with pytest.raises(ConvergenceError, match="did not repeat within 3 cycles"):
        solve_skirt(state, PAPER_L4_SKIRT, replace(numerics, max_cycles=3))


@pytest.mark.slow
def test_a_motion_that_varies_from_cycle_to_cycle_is_averaged_over_its_last_cycles():
    """With the trace's and the power's repeat tests out of reach, the result is the
    mean of the last ``average_cycles`` cycles phase by phase, the first two left out:
    its power is the mean trace's, and it says how far those cycles spread; where their
    mean is not good to ``mean_tol`` the solve fails and says by how much."""
    state = crank_state(2000, "part", 0.0, 4.0)
    numerics = replace(
        MC_NUMERICS, max_cycles=9, cycle_tol=1e-9, power_tol=1e-9, average_cycles=4,
        mean_tol=0.05,
    )  # fmt: skip
    result = solve_skirt(state, MASS_CONSERVING, numerics)
    conv = result.convergence
    assert conv["cycles_averaged"] == 4
    assert conv["cycles"] == 6  # two left out, four averaged: the first chance
    assert 0.0 < conv["power_std_error"] <= 0.05
    assert conv["power_spread"] >= conv["power_std_error"]
    assert result.power_loss == pytest.approx(np.mean(result.series["skirt_power"]), rel=1e-12)
    with pytest.raises(ConvergenceError, match="standard error"):
        solve_skirt(state, MASS_CONSERVING, replace(numerics, max_cycles=6, mean_tol=1e-9))
    with pytest.raises(InputError, match="average_cycles"):
        replace(numerics, average_cycles=2)


@pytest.mark.slow
def test_a_solve_given_where_the_last_one_ended_goes_on_from_there():
    """A second mass-conserving solve given the first's :class:`SkirtMarch` starts from
    its end (the lands' film, the liner's oil, the motion and its history) rather than
    from rest: no warm-up, it says it resumed, it needs fewer cycles, its books close,
    and it lands on the same periodic power (both end on the power's repeat test, to
    ``power_tol``). A march of another grid is not taken up."""
    state = crank_state(2000, "part", 0.0, 4.0)
    numerics = replace(MC_NUMERICS, max_cycles=12, cycle_tol=1e-9, warmup_step_deg=8.0)
    march = SkirtMarch()
    first = solve_skirt(state, MASS_CONSERVING, numerics, march=march)
    again = solve_skirt(state, MASS_CONSERVING, numerics, march=march)
    assert first.convergence["warmup_cycles"] == 1
    assert "resumed" not in first.convergence
    assert again.convergence["warmup_cycles"] == 0
    assert again.convergence["resumed"] == 1
    assert again.convergence["cycles"] < first.convergence["cycles"]
    assert again.convergence["steps"] < first.convergence["steps"]  # its own counters
    assert again.convergence["oil_balance_gap"] <= 1e-6
    assert again.convergence["oil_balance_strip"] <= 1e-6
    # each has repeated its power to power_tol three times running
    assert again.power_loss == pytest.approx(first.power_loss, rel=numerics.power_tol)
    other = replace(numerics, n_axial=14)
    fresh = solve_skirt(state, MASS_CONSERVING, other, march=march)
    assert fresh.convergence["warmup_cycles"] == 1
    assert "resumed" not in fresh.convergence


def test_limited_faces_take_back_the_oil_the_upwind_film_smears_and_close_their_books():
    """``content_flux="limited"`` (van Albada's face fraction): at full load the upwind
    film's first-order transport smears the partly filled films and loses too little
    (2000 rpm, 0 mm: 5.4 % under the limit at the defaults, docs/validation.md); on a
    coarse grid the limited faces lose more (measured: 19.86 against 17.82 W on 12 x 20
    nodes at 2 deg) and their oil books close as the upwind film's do."""
    state = crank_state(2000, "full", 0.0, 2.0)
    coarse = replace(MC_NUMERICS, n_circumferential=12, n_axial=20)
    upwind = solve_skirt(state, MASS_CONSERVING, coarse)
    limited = solve_skirt(state, MASS_CONSERVING, replace(coarse, content_flux="limited"))
    assert limited.power_loss > 1.05 * upwind.power_loss
    assert limited.convergence["oil_balance_gap"] <= 1e-6
    assert limited.convergence["oil_balance_strip"] <= 1e-6
    with pytest.raises(InputError, match="content_flux"):
        SkirtNumerics(content_flux="central")  # type: ignore[arg-type]


def test_the_mass_conserving_film_takes_no_static_fill():
    with pytest.raises(InputError, match="oil_film"):
        with_changes(PAPER_L4_SKIRT, film="mass_conserving", oil_film=4e-6)
    with pytest.raises(InputError, match="film"):
        with_changes(PAPER_L4_SKIRT, film="elrod")


@pytest.mark.slow
def test_the_mass_conserving_skirt_closes_its_oil_books_over_a_cycle():
    """Over the last cycle the clearance's oil balances to 1e-6 of what came in (the
    film's finite volumes, summed over every step and substep), and the liner strip
    with it: the crank's oil and the oil ring's film in, side leakage out. On the
    coarse grid the path moves by up to 2 C from cycle to cycle: the books are the
    last of five cycles, whose mean over three takes whatever they spread."""
    numerics = replace(MC_NUMERICS, max_cycles=5, average_cycles=3, mean_tol=0.9)
    result = solve_skirt(crank_state(2000, "part", 0.0, 4.0), MASS_CONSERVING, numerics)
    conv = result.convergence
    assert conv["oil_throughput"] > 0.0
    assert conv["oil_balance_gap"] <= 1e-6
    assert conv["oil_balance_strip"] <= 1e-6
    oil = result.series["skirt_oil_thrust"]
    assert np.all(oil >= 0.0)
    assert oil.max() > 0.0
    assert result.power_loss > 0.0


def test_the_film_below_the_oil_ring_is_the_mean_round_the_bore_and_it_passes_its_own():
    """On a down-stroke step the oil ring meets what each strip holds in its path: the
    lands' arcs ``R alpha`` each and the liner between them, ``2 pi R - 2 R alpha``. The
    film below it is their width-weighted mean over the circumference, per unit of its
    travel; under each land it passes its own film on under it, out of the strip's
    books. On an up-stroke step the film below it is the one it lays."""
    from solver.skirt.model import OIL_BOOKS, _Model

    g = MASS_CONSERVING.geometry
    model = _Model(MASS_CONSERVING, SkirtNumerics(8, 12), 0.0)
    model.lay_liner(np.array([0.0, 0.08]))
    d = MASS_CONSERVING.lubricant.ring_distance
    for liner in model.liners:
        liner.lay(-d, 0.0, 1e-6)
    model.off_land.lay(-d, 0.0, 4e-6)
    arc = g.radius * math.radians(g.arc_deg)
    off = 2.0 * math.pi * g.radius - 2.0 * arc
    assert model.off_width == pytest.approx(off, rel=1e-12)
    travel, own = 1e-3, 0.25e-6
    model.begin_step(0.0, travel, 1.0, 1e-3)
    model.end_step(0.0, travel, own)
    expected = (2.0 * arc * 1e-6 + off * 4e-6) / (2.0 * math.pi * g.radius)
    assert model.below_ring == pytest.approx(expected, rel=1e-12)
    for k, land in enumerate(model.lands):
        passed = float(land.wx.sum()) * own * travel
        assert model.books[k, OIL_BOOKS.index("ring_out")] == pytest.approx(passed, rel=1e-12)
    model.begin_step(travel, 0.0, -1.0, 1e-3)
    model.end_step(travel, 0.0, own)
    assert model.below_ring == own


@pytest.mark.slow
def test_the_oil_ring_meets_the_film_it_left_until_it_reaches_the_skirts_trail():
    """The film below the oil-control ring, round the bore: on its up-stroke the film
    it leaves (2 um here); turning at TDC, the film it left on its way up, until it has
    come down the distance to the skirt top (less the bow the skirt's top edge pushed
    there); beyond, the skirt's trail, the crank's oil and the bow of what it scrapes,
    more than its own film."""
    state = crank_state(2000, "part", 0.0, 4.0)
    numerics = replace(MC_NUMERICS, max_cycles=5, average_cycles=3, mean_tol=0.9)
    result = solve_skirt(state, MASS_CONSERVING, numerics)
    below = result.series["oil_ring_supply"]
    y, speed = np.asarray(state.kin.Y), np.asarray(state.kin.Yd)
    lub = MASS_CONSERVING.lubricant
    np.testing.assert_allclose(below[speed < 0.0], lub.ring_film, rtol=1e-9)
    spread = 0.125 * MASS_CONSERVING.geometry.length / (numerics.n_axial - 1)
    own = (speed > 0.0) & (y < lub.ring_distance - 2.0 * spread)
    assert own.sum() >= 4  # a few steps after each TDC
    np.testing.assert_allclose(below[own], lub.ring_film, rtol=1e-9)
    beyond = (speed > 0.0) & (y > lub.ring_distance + MASS_CONSERVING.geometry.length)
    assert np.all(below[beyond] > lub.ring_film)
    off = with_changes(MASS_CONSERVING, rings_read_liner=False)
    assert "oil_ring_supply" not in solve_skirt(state, off, numerics).series


# --------------------------------------------------------------------------- #
# Slow: convergence and the paper's trends
# --------------------------------------------------------------------------- #


@pytest.mark.slow
def test_halving_the_step_and_refining_the_grid_changes_the_power_under_2_percent():
    default = solve_skirt(crank_state(2000, "full", 0.0, 1.0))
    fine = solve_skirt(crank_state(2000, "full", 0.0, 0.5), numerics=SkirtNumerics(90, 60))
    coarse = solve_skirt(crank_state(2000, "full", 0.0, 2.0), numerics=TREND)
    assert fine.power_loss == pytest.approx(default.power_loss, rel=0.02)
    assert coarse.power_loss == pytest.approx(default.power_loss, rel=0.01)


@functools.lru_cache(maxsize=128)
def trend_power(rpm: float, load: str, offset_mm: float, starved: bool) -> float:
    params = STARVED if starved else PAPER_L4_SKIRT
    return solve_skirt(crank_state(rpm, load, offset_mm, 2.0), params, TREND).power_loss


OFFSETS = (0.0, 5.0, 10.0, 15.0, 20.0, 25.0)


def _least_loss_offset(rpm: float, starved: bool) -> float:
    losses = [trend_power(rpm, "full", o, starved) for o in OFFSETS]
    return OFFSETS[int(np.argmin(losses))]


@pytest.mark.slow
@pytest.mark.parametrize("starved", [False, True], ids=["flooded", "starved"])
@pytest.mark.parametrize("rpm", [1500.0, 2000.0])
def test_at_part_load_15_mm_offset_loses_less_than_none(rpm, starved):
    assert trend_power(rpm, "part", 15.0, starved) < trend_power(rpm, "part", 0.0, starved)


@pytest.mark.slow
@pytest.mark.parametrize("starved", [False, True], ids=["flooded", "starved"])
def test_at_zero_offset_the_loss_rises_with_speed(starved):
    losses = [trend_power(rpm, "full", 0.0, starved) for rpm in (1500, 2000, 3000, 4000)]
    assert np.all(np.diff(losses) > 0.0)


@pytest.mark.slow
@pytest.mark.parametrize("starved", [False, True], ids=["flooded", "starved"])
def test_at_4000_rpm_full_load_25_mm_loses_more_than_none(starved):
    assert trend_power(4000, "full", 25.0, starved) > trend_power(4000, "full", 0.0, starved)


@pytest.mark.slow
@pytest.mark.parametrize("starved", [False, True], ids=["flooded", "starved"])
def test_the_best_full_load_offset_is_smaller_at_4000_than_at_1500_rpm(starved):
    assert _least_loss_offset(4000, starved) < _least_loss_offset(1500, starved)


def test_the_rod_small_end_moves_with_the_pin():
    """The two-mass rod's small end rides on the pin (docs/model.md §Skirt equation of
    motion): a skirt whose rod carries 0.15 kg at the small end moves exactly as one
    whose pin is 0.15 kg heavier on a rod with none there, so the skirt is loaded by the
    case's side force (F_gas - m_rec Y'') tan(beta) and not by the piston's and pin's
    share alone."""
    state = crank_state(4000, "full", 0.0, 5.0)
    small_end = state.engine.masses.rod_reciprocating
    assert small_end > 0.1
    bare_rod = dataclasses.replace(state.engine.masses, rod_cg_from_big_end=0.0)
    moved = dataclasses.replace(state, engine=dataclasses.replace(state.engine, masses=bare_rod))
    heavy_pin = dataclasses.replace(
        PAPER_L4_SKIRT,
        inertia=dataclasses.replace(
            PAPER_L4_SKIRT.inertia, pin_mass=PAPER_L4_SKIRT.inertia.pin_mass + small_end
        ),
    )
    with_rod = solve_skirt(state, PAPER_L4_SKIRT, FAST)
    on_pin = solve_skirt(moved, heavy_pin, FAST)
    for key in ("skirt_e_top", "skirt_e_bottom", "skirt_friction"):
        np.testing.assert_allclose(with_rod.series[key], on_pin.series[key], rtol=0, atol=1e-12)
    # and it matters: without the small end the 4000 rpm skirt moves otherwise
    alone = solve_skirt(dataclasses.replace(state, engine=None), PAPER_L4_SKIRT, FAST)
    assert np.max(np.abs(alone.series["skirt_e_top"] - with_rod.series["skirt_e_top"])) > 1e-7
