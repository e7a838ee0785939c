"""The bearings kernels of ``solver/bearings/kernels.py`` against their plain
references.

Tolerances: the interpolation is the same Catmull-Rom arithmetic as the padded numpy
reference (1e-12). The orbit kernel and its reference take the same BDF2 steps; the
kernel keeps a chord Newton (the Jacobian refreshed only where the iteration
contracts slowly) where the reference refreshes it every iteration, so they stop at
different iterates within the Newton tolerance 1e-11: 1e-9 in ``e``, 1e-7 in ``de/dt``.
The FD film kernels against :class:`solver.bearings.BearingFilm` through
solver.lubrication.reynolds: the same finite volumes and PSOR, both solved to 1e-11,
agree to 1e-9 of the peak pressure; the stiffness (a direct block solve against
``splu``) to 1e-12. The map's Newton matrix: 1e-8 (one-sided differences of 1e-6).
"""

import math

import numpy as np
import pytest

from solver.bearings import PAPER_L4_BEARINGS, BearingDuty, BearingFilm, BearingNumerics
from solver.bearings import kernels as k
from solver.bearings import mobility as mob

MAIN = PAPER_L4_BEARINGS.mains[0]
W_CRANK = 2000.0 * math.pi / 30.0


def test_the_map_interpolation_kernel_agrees_with_its_reference():
    rng = np.random.default_rng(1)
    tables = rng.normal(size=(4, 9, 16))
    for _ in range(50):
        xi, g = rng.uniform(-0.2, 2.2), rng.uniform(-7.0, 7.0)
        for q in range(4):
            assert k.map_interp(tables, q, xi, g, 2.0) == pytest.approx(
                k.map_interp_ref(tables, q, xi, g, 2.0), rel=1e-12, abs=1e-12
            )
    # Catmull-Rom reproduces the nodes, uniform in xi and in the stretched angle
    gamma = mob._gamma_of_eta(np.array([2 * math.pi * 3 / 16]), k.map_stretch(1 - math.exp(-0.5)))
    assert k.map_interp(tables, 2, 0.5, gamma[0], 2.0) == pytest.approx(tables[2, 2, 3])


def test_the_many_point_interpolation_is_the_reference_at_each_point():
    rng = np.random.default_rng(2)
    tables = rng.normal(size=(4, 11, 20))
    xi, g = rng.uniform(-0.2, 3.2, 40), rng.uniform(-7.0, 7.0, 40)
    got = k.map_interp_many(tables, xi, g, 3.0)
    for q in range(4):
        ref = [k.map_interp_ref(tables, q, a, b, 3.0) for a, b in zip(xi, g, strict=True)]
        np.testing.assert_allclose(got[q], ref, rtol=1e-12, atol=1e-12)


def test_the_stretched_angle_inverts_the_tabulation_angle():
    eta = np.linspace(0.0, 2 * math.pi, 37)[:-1]
    for eps in (0.0, 0.3, 0.9, 0.99):
        kk = k.map_stretch(eps)
        assert 0.0 < kk <= 1.0
        gamma = mob._gamma_of_eta(eta, kk)
        back = [k.map_eta_of_gamma(g, kk) for g in gamma]
        np.testing.assert_allclose(back, eta, atol=1e-12)


def test_the_mobility_orbit_kernel_agrees_with_its_reference():
    mm = mob.mobility_map(MAIN.width_ratio, BearingNumerics(method="mobility"))
    n = 48
    th = 4.0 * math.pi * np.arange(n) / n
    zero = np.zeros(n)
    duty = BearingDuty(th, W_CRANK, zero, np.full(n, -2500.0), np.full(n, W_CRANK), zero, zero)
    scale = MAIN.clearance**2 / (MAIN.viscosity * MAIN.radius**4)
    args = (
        mm.tables(), mm.xi_max, scale, MAIN.clearance, MAIN.journal_mass, duty.load_x,
        duty.load_y, duty.relative_speed, duty.frame_speed + 30.0, duty.frame_acceleration,
        duty.step / W_CRANK, 1, 0.985, 0.99, 1e-14, 3, 1e-11, 50,
    )  # fmt: skip
    fast = k.mobility_cycles(*args)
    ref = k.mobility_cycles_ref(*args)
    np.testing.assert_allclose(fast[0], ref[0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(fast[1], ref[1], rtol=1e-7, atol=1e-6)
    assert fast[2:5] == pytest.approx(ref[2:5])


# --------------------------------------------------------------------------- #
# The FD film of the bearings
# --------------------------------------------------------------------------- #

TIGHT = BearingNumerics(reynolds_rtol=1e-11)
STATES = [(0.3, 0.004, -0.1), (0.82, -0.02, -0.5), (0.97, 0.05, 0.01), (0.6, 0.0, 0.0)]


def film_of(numerics):
    return BearingFilm(MAIN.radius, MAIN.width, MAIN.clearance, MAIN.viscosity, numerics)


@pytest.mark.parametrize(("eps", "u_r", "u_t"), STATES)
def test_the_film_kernel_is_the_reynolds_film_of_the_reference(eps, u_r, u_t):
    """Solved to 1e-11 both ways (PSOR), from cold and from a warm start: the same
    pressure (1e-9 of its peak), force, peak and pressure torque."""
    film = film_of(TIGHT)
    pb, hz, sol, force = film.solve(eps, u_r, u_t)
    p = np.zeros(film.grid.shape)
    got, p_max, t_p, omega, *_ = film.solve_compiled(eps, u_r, u_t, p, math.nan)
    scale = max(float(np.max(sol.p)), 1e-300)
    assert np.max(np.abs(p - sol.p)) <= 1e-9 * scale
    np.testing.assert_allclose(got, force, rtol=1e-9, atol=1e-9 * np.max(np.abs(force)))
    assert p_max == pytest.approx(float(sol.p.max()), rel=1e-9, abs=1e-300)
    t_ref = film.poiseuille_torque(pb, sol, hz)
    assert t_p == pytest.approx(t_ref, rel=1e-8, abs=1e-12)
    # warm: from the solution of a nearby state, as the orbit does
    *_, force2 = film.solve(eps * 0.99, 1.1 * u_r, 1.1 * u_t, sol)
    got2, *_ = film.solve_compiled(eps * 0.99, 1.1 * u_r, 1.1 * u_t, p, omega)
    np.testing.assert_allclose(got2, force2, rtol=1e-9, atol=1e-9 * np.max(np.abs(force2)))
    if u_r or u_t:
        assert np.hypot(*force) > 0.0


@pytest.mark.parametrize(("eps", "u_r", "u_t"), STATES[:3])
def test_the_stiffness_kernel_is_the_superposition_of_the_reference(eps, u_r, u_t):
    film = film_of(BearingNumerics())
    pb, _, sol, _ = film.solve(eps, u_r, u_t)
    ref = film.stiffness(pb, sol)
    got = film.stiffness_compiled(eps, sol.p)
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * np.max(np.abs(ref)))
    # and at another eccentricity on the same set (the stiffness derivative)
    pb2, _ = film.problem(eps + 1e-4, 0.0, 0.0)
    np.testing.assert_allclose(
        film.stiffness_compiled(eps + 1e-4, sol.p), film.stiffness(pb2, sol), rtol=1e-12,
        atol=1e-12 * np.max(np.abs(ref)),
    )  # fmt: skip


def test_the_map_newton_matrix_kernel_is_its_reference():
    mm = mob.mobility_map(MAIN.width_ratio, BearingNumerics(method="mobility"))
    scale = MAIN.clearance**3 / (MAIN.viscosity * MAIN.radius**4)
    rng = np.random.default_rng(4)
    for _ in range(20):
        eps = rng.uniform(0.0, 0.99)
        f = rng.normal(size=2) * 3000.0
        args = (mm.tables(), mm.xi_max, scale, mm.eccentricity_max, eps, f[0], f[1])
        ok, kk, dfe = k.mobility_newton_parts(*args)
        ok_r, kk_r, dfe_r = k.mobility_newton_parts_ref(*args)
        assert ok
        assert ok_r
        # one-sided differences over 1e-6 of the load: round-off 1e-16 becomes 1e-10
        np.testing.assert_allclose(kk, kk_r, rtol=1e-8, atol=1e-9 * np.max(np.abs(kk_r)))
        np.testing.assert_allclose(dfe, dfe_r, rtol=1e-8, atol=1e-9 * np.max(np.abs(dfe_r)))
    assert not k.mobility_newton_parts(mm.tables(), mm.xi_max, scale, 0.995, 0.5, 0.0, 0.0)[0]


def test_the_fd_step_kernel_follows_its_reference_over_an_orbit():
    """The con-rod's FD orbit at 2000 rpm full load stepped by the compiled Newton
    step and by its numpy reference on the film of solver.lubrication.reynolds: the
    same steps and solves (the two differ by round-off, below the Newton tolerance
    1e-4 that ends each step), the same orbit to 1e-6."""
    from solver.bearings.model import _fd_orbit, bearing_duties
    from solver.case import crank_train_state
    from tests.solver.conftest import full_load_case

    duty = bearing_duties(crank_train_state(full_load_case(0.0))[0])["conrod"]
    rod = PAPER_L4_BEARINGS.conrod
    nm = BearingNumerics()
    fast = _fd_orbit("conrod", rod, duty, nm)
    ref = _fd_orbit("conrod", rod, duty, nm, reference=True)
    assert (fast.steps, fast.cycles, fast.solves) == (ref.steps, ref.cycles, ref.solves)
    np.testing.assert_allclose(fast.eccentricity, ref.eccentricity, rtol=0, atol=1e-6)
    np.testing.assert_allclose(fast.friction_torque, ref.friction_torque, rtol=1e-5)
    np.testing.assert_allclose(fast.max_pressure, ref.max_pressure, rtol=1e-4)


# --------------------------------------------------------------------------- #
# The engine's oil in the bearing kernels
# --------------------------------------------------------------------------- #

CROSS = (8e-3, 6.5e-3, 1e5, 2.0 / 3.0)
"""A Cross law (eta_0, eta_inf, rate_c, m) that thins the film by up to a fifth."""


def _barus_ref(q, alpha):
    hold = k.BARUS_HOLD
    aq = alpha * q
    aq_hold = -math.expm1(-hold)
    ap = np.where(aq <= aq_hold, -np.log1p(-np.minimum(aq, aq_hold)),
                  hold + (aq - aq_hold) * math.exp(hold))  # fmt: skip
    return ap / alpha


@pytest.mark.parametrize(("eps", "u_r", "u_t"), STATES[:3])
@pytest.mark.parametrize("alpha", [0.0, 15e-9])
def test_the_oil_film_kernel_is_the_reference_film_with_the_oils_conductances(eps, u_r, u_t, alpha):
    """The oil's film kernel against the reference film: the Cross law's conductances
    (:func:`~solver.bearings.kernels.bearing_conductances`) in
    solver.lubrication.reynolds, the same reduced pressure; Barus's pressure, its forces
    and peak from it; the Couette integral and side flow of ``BearingFilm.oil_integrals``."""
    from solver.lubrication import reynolds as rey

    film = film_of(TIGHT)
    w_abs = W_CRANK
    hz, cz, cx, etaz = k.bearing_conductances(eps, MAIN.clearance, MAIN.radius, *CROSS, True,
                                              w_abs, film.cos_faces, film.cos_nodes)  # fmt: skip
    nx = film.grid.x.n
    pb = rey.Reynolds2D(film.grid, np.broadcast_to(cx, (nx - 1, cx.size)),
                        np.broadcast_to(cz, (nx, cz.size)), np.broadcast_to(hz, (nx, hz.size)),
                        0.0, u_r * film._sq_cos + u_t * film._sq_sin, None, 0.0)  # fmt: skip
    sol = rey.solve(pb, film.settings)
    q = np.zeros(film.grid.shape)
    out = k.bearing_film_solve_oil(eps, u_r, u_t, MAIN.clearance, MAIN.radius, *CROSS, True,
                                   w_abs, alpha, True, *film._kernel_args, q, 1.5, 1e-11,
                                   film.settings.max_sweeps, film.settings.check_every)  # fmt: skip
    assert out[7] == k.OK
    scale = float(np.max(sol.p))
    assert np.max(np.abs(q - sol.p)) <= 1e-9 * scale
    p = _barus_ref(sol.p, alpha) if alpha > 0.0 else sol.p
    force = film.forces(p)
    np.testing.assert_allclose(out[:2], force, rtol=1e-8, atol=1e-8 * np.max(np.abs(force)))
    assert out[2] == pytest.approx(float(p.max()), rel=1e-8)
    # the pressure torque of Barus's pressure on the same faces
    t_ref = -2.0 * film.radius * float(np.sum(film.grid.x.widths[:, None] * (
        -0.5 * hz[None, :] * (np.roll(p, -1, axis=1) - p))))  # fmt: skip
    assert out[3] == pytest.approx(t_ref, rel=1e-8)
    c_ref, q_ref = film.oil_integrals(sol.p, eps, u_t, etaz, _eta_nodes(eps, film), alpha)
    assert out[8] == pytest.approx(c_ref, rel=1e-9)
    assert out[9] == pytest.approx(q_ref, rel=1e-8)


def _eta_nodes(eps, film):
    from solver.lubrication.oil import cross

    hn = MAIN.clearance * (1.0 + eps * film.cos_nodes)
    return cross(CROSS[0], CROSS[1], W_CRANK * MAIN.radius / hn, CROSS[2], CROSS[3])


def test_the_film_fraction_kernel_is_its_reference():
    film = film_of(BearingNumerics())
    for eps, u_r, u_t in STATES[:3]:
        _, _, sol, _ = film.solve(eps, u_r, u_t)
        hn = MAIN.clearance * (1.0 + eps * film.cos_nodes)
        for direction in (1, -1):
            got = k.bearing_film_fraction(sol.p, hn, direction)
            ref = film.film_fraction(sol.p, eps, direction)
            np.testing.assert_array_equal(got, ref)
            assert np.all((got > 0.0) & (got <= 1.0))
            assert np.all(got[sol.p > 0.0] == 1.0)


def test_the_oil_stiffness_is_the_superposition_of_the_oils_film():
    """On a fixed cavitated set the reduced pressure is linear in ``u``; the Cross law's
    conductances and Barus's ``dp/dq`` weights give the force's Jacobian: against
    central differences of the film's force in ``u`` on that set."""
    film = film_of(TIGHT)
    eps, u_r, u_t = STATES[1]
    alpha = 15e-9
    q = np.zeros(film.grid.shape)
    args = (MAIN.clearance, MAIN.radius, *CROSS, True, W_CRANK, alpha, True, *film._kernel_args)
    base = k.bearing_film_solve_oil(eps, u_r, u_t, *args, q, 1.5, 1e-12, 100000, 10)
    weight = np.array([[k.barus_slope(v, alpha) for v in row] for row in q])
    kk = k.bearing_film_stiffness_oil(eps, MAIN.clearance, MAIN.radius, *CROSS, True, W_CRANK,
                                      *film._kernel_args, q <= 0.0, weight)  # fmt: skip
    h = 1e-4 * abs(u_r)
    for col, (dr, dt) in enumerate(((h, 0.0), (0.0, h))):
        qa, qb = q.copy(), q.copy()
        fa = k.bearing_film_solve_oil(eps, u_r + dr, u_t + dt, *args, qa, 1.5, 1e-12,
                                      100000, 10)  # fmt: skip
        fb = k.bearing_film_solve_oil(eps, u_r - dr, u_t - dt, *args, qb, 1.5, 1e-12,
                                      100000, 10)  # fmt: skip
        fd = (np.array(fa[:2]) - np.array(fb[:2])) / (2 * h)
        np.testing.assert_allclose(kk[:, col], fd, rtol=2e-3, atol=2e-3 * np.max(np.abs(kk)))
    assert base[7] == k.OK


def test_the_barus_amplitude_kernel_is_its_reference():
    film = film_of(BearingNumerics())
    fields = np.stack([film.solve(0.7, math.cos(a), math.sin(a))[2].p
                       for a in (0.3, 1.2, 2.5)])  # fmt: skip
    areas = film.grid.areas
    wcos = np.ascontiguousarray(np.broadcast_to(2.0 * film.cos_nodes, areas.shape) * areas)
    wsin = np.ascontiguousarray(np.broadcast_to(2.0 * np.sin(film.theta), areas.shape) * areas)
    f0 = np.hypot(*film.forces(fields[0]))
    qmax = fields[0].max()
    # abar spanning the film's isoviscous load at peaks alpha q of 0.3 to well beyond hold
    abars = np.array([0.0, 0.3, 1.0, 3.0]) * f0 / qmax
    got = k.oil_map_barus_amplitude(fields, wcos, wsin, abars)
    ref = k.oil_map_barus_amplitude_ref(fields, wcos, wsin, abars)
    np.testing.assert_allclose(got, ref, rtol=1e-10, atol=1e-14)
    assert np.all(got[:, 0] == 0.0)
    assert np.all(np.diff(got[:, 1:], axis=1) > 0.0)


def test_the_oil_map_without_barus_is_the_plain_map_and_its_velocity_kernel_its_reference():
    nm = BearingNumerics(method="mobility")
    mm = mob.mobility_map(MAIN.width_ratio, nm)
    om = mob.oil_map(MAIN.width_ratio, nm)
    np.testing.assert_array_equal(om.tables[0, :4], mm.tables())
    assert om.tables.shape[0] == mob.ABAR_LAYERS
    rng = np.random.default_rng(7)
    for thin in (0.0, 1.0):
        oil = (*CROSS[:2], CROSS[2], CROSS[3], thin, MAIN.radius, MAIN.clearance, 15e-9)
        for _ in range(20):
            e = rng.uniform(-0.7, 0.7, 2)
            w = rng.normal(size=2) * 8000.0
            got = k.mobility_velocity_oil(om.tables, om.xi_max, om.da, oil, *e, *w, W_CRANK)
            ref = k.mobility_velocity_oil_ref(om.tables, om.xi_max, om.da, oil, *e, *w, W_CRANK)
            np.testing.assert_allclose(got, ref, rtol=1e-11, atol=1e-14)


def test_the_oil_mobility_orbit_without_the_oils_effects_is_the_plain_orbit():
    nm = BearingNumerics(method="mobility")
    mm = mob.mobility_map(MAIN.width_ratio, nm)
    om = mob.oil_map(MAIN.width_ratio, nm)
    n = 48
    th = 4.0 * math.pi * np.arange(n) / n
    zero = np.zeros(n)
    load_y = -2500.0 - 1500.0 * np.cos(th)
    scale = MAIN.clearance**2 / (MAIN.viscosity * MAIN.radius**4)
    rest = (MAIN.clearance, MAIN.journal_mass, zero, load_y, np.full(n, W_CRANK), zero, zero,
            4.0 * math.pi / n / W_CRANK, 1, 0.985, 0.99, 1e-12, 20, 1e-11, 50)  # fmt: skip
    plain = k.mobility_cycles(mm.tables(), mm.xi_max, scale, *rest)
    oil = (MAIN.viscosity, MAIN.viscosity, 1.0, 1.0, 0.0, MAIN.radius, MAIN.clearance, 0.0)
    layered = k.mobility_cycles_oil(om.tables, om.xi_max, om.da, oil, *rest)
    # the same steps and iterates, to round-off (the scale formed in another order)
    np.testing.assert_allclose(layered[0], plain[0], rtol=1e-13, atol=1e-15)
    assert layered[2] == plain[2]
    assert layered[4] == plain[4]
