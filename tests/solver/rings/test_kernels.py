"""The ring-pack and blow-by kernels of ``solver/rings/kernels.py`` against their
plain references.

Tolerances: the table read and the orifice are the same arithmetic in another order
(1e-12; 1e-9 for the table, whose rows fall by decades per node). The land kernel
reads the roughness functions from tables in ln H (linear, within 2e-5 of the exact
functions where they matter) while its reference, :func:`solver.rings.land_film`,
evaluates them exactly through solver.lubrication.reynolds on the same grid: loads
agree to 1e-4 of the load scale, films after a march to 1e-4. The labyrinth kernel
and its dense reference take the same Newton steps to 1e-12 of the peak pressure:
1e-9 relative.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from solver.presets import PAPER_L4
from solver.rings import PAPER_L4_RINGS, RingNumerics, land_film
from solver.rings import kernels as k
from solver.rings import model as rings
from solver.rings.blowby import LINEAR_BAND, orifice_mass_flow

PACK = PAPER_L4_RINGS
BORE = PAPER_L4.crank_train.bore
KAPPA = 1.35
NODES = RingNumerics().nodes_per_land


# --------------------------------------------------------------------------- #
# Ring pack
# --------------------------------------------------------------------------- #


def test_the_table_read_is_linear_interpolation_in_ln_h():
    tab, lnh0, inv = rings._pack_tables(PACK)
    rng = np.random.default_rng(3)
    for H in np.exp(rng.uniform(math.log(1e-4), math.log(1e3), 200)):
        i, f = k.ring_locate(lnh0, inv, tab.shape[1], H)
        for row in range(k.RING_TABLE_ROWS):
            ref = k.ring_table_ref(tab, row, lnh0, inv, H)
            # the node positions differ by round-off (1e-15 in ln H) between the two, times
            # the slope of a row that falls by decades per node
            assert k.ring_at(tab, row, i, f) == pytest.approx(ref, rel=1e-9, abs=1e-300)


FIXED = None
THINNING = (7e-3, 5e-3, 2e5, 2.0 / 3.0)
"""A Cross law that thins a ring film by a fifth (eta_0, eta_inf, rate_c, m)."""


def land_kernel(ring, h, u, pa, pb, back, hdot=0.0, model=0, h_oil=-1.0, oil=FIXED):
    """Every land of ``ring`` through the kernels: ``(load, contact, friction)`` summed."""
    cross = (PACK.viscosity, PACK.viscosity, 1.0, 1.0, False) if oil is None else (*oil, True)
    dn, df, wn, dz = rings._ring_arrays(ring, NODES)
    tab, lnh0, inv = rings._pack_tables(PACK)
    total = np.zeros(3)
    nl = len(ring.lands)
    for j in range(nl):
        a, b = (pa if j == 0 else back), (pb if j == nl - 1 else back)
        act = np.zeros(NODES, np.bool_)
        theta, p = np.ones(NODES), np.zeros(NODES)
        cond, cont = np.zeros(NODES - 1), np.zeros(NODES - 1)
        args = (dn[j], df[j], wn[j], dz[j], tab, lnh0, inv, PACK.sigma, *cross)
        load, contact, status = k.ring_land_solve(
            h, hdot, u, a, b, back, *args, h_oil, model, act, theta, p, cond, cont
        )
        assert status == 0
        shear = k.ring_land_friction(
            h, u, dn[j], df[j], dz[j], tab, lnh0, inv, PACK.sigma, *cross, model, act, theta,
            p, cond, cont,
        )  # fmt: skip
        total += (load, contact, shear)
    return total


def land_reference(ring, h, u, pa, pb, back, hdot=0.0, cavitation="reynolds", oil=FIXED):
    total = np.zeros(3)
    nl = len(ring.lands)
    for j, land in enumerate(ring.lands):
        a, b = (pa if j == 0 else back), (pb if j == nl - 1 else back)
        lf = land_film(land, PACK, h, u, a, b, back, hdot, NODES, cavitation, oil)
        total += (lf.load, lf.contact, lf.friction)
    return total


@pytest.mark.parametrize("ring_index", [0, 1, 2])
@pytest.mark.parametrize(
    ("h", "u", "hdot"), [(2e-6, -6.0, 0.0), (0.6e-6, 3.0, -1e-4), (1e-6, 0.0, -2e-4)]
)
@pytest.mark.parametrize("cavitation", ["reynolds", "mass_conserving"])
@pytest.mark.parametrize("oil", [FIXED, THINNING], ids=["fixed", "cross"])
def test_the_land_kernel_is_the_reynolds_film_of_the_reference(
    ring_index, h, u, hdot, cavitation, oil
):
    ring = PACK.rings[ring_index]
    pa, pb = 3e5, 1.5e5
    back = max(pa, pb) if ring.back_pressure == "max" else pb
    model = 0 if cavitation == "reynolds" else 1
    got = land_kernel(ring, h, u, pa, pb, back, hdot, model, oil=oil)
    ref = land_reference(ring, h, u, pa, pb, back, hdot, cavitation, oil)
    scale = ring.tension / (BORE / 2) + abs(pa - pb) * ring.width
    assert got[0] == pytest.approx(ref[0], abs=1e-4 * scale)
    assert got[1] == pytest.approx(ref[1], rel=1e-4, abs=1e-6 * scale)
    assert got[2] == pytest.approx(ref[2], rel=1e-3, abs=1e-9)


def trailing_exit_flux(ring, h, u, pa, pb, back, hdot=0.0, model=0, h_oil=-1.0):
    """The kernel's exit flux of ``ring``'s trailing land (the last one the liner
    passes), along ``+z``, after the solve and the friction's film-fraction sweep."""
    cross = (PACK.viscosity, PACK.viscosity, 1.0, 1.0, False)
    dn, df, wn, dz = rings._ring_arrays(ring, NODES)
    tab, lnh0, inv = rings._pack_tables(PACK)
    nl = len(ring.lands)
    j = nl - 1 if u > 0.0 else 0
    a, b = (pa if j == 0 else back), (pb if j == nl - 1 else back)
    act = np.zeros(NODES, np.bool_)
    theta, p = np.ones(NODES), np.zeros(NODES)
    cond, cont = np.zeros(NODES - 1), np.zeros(NODES - 1)
    args = (dn[j], df[j], wn[j], dz[j], tab, lnh0, inv, PACK.sigma, *cross)
    *_, status = k.ring_land_solve(
        h, hdot, u, a, b, back, *args, h_oil, model, act, theta, p, cond, cont
    )
    assert status == 0
    k.ring_land_friction(
        h, u, dn[j], df[j], dz[j], tab, lnh0, inv, PACK.sigma, *cross, model, act, theta, p,
        cond, cont,
    )  # fmt: skip
    return k.ring_land_exit_flux(u, h_oil, act, theta, p, cond, cont)


@pytest.mark.parametrize("ring_index", [0, 1, 2])
@pytest.mark.parametrize(("h", "u", "hdot"), [(2e-6, -6.0, 0.0), (0.6e-6, 3.0, -1e-4)])
@pytest.mark.parametrize("cavitation", ["reynolds", "mass_conserving"])
def test_the_exit_flux_is_the_reference_films_flux_through_its_trailing_face(
    ring_index, h, u, hdot, cavitation
):
    """A flooded land passes on the finite-volume flux of its last face, as
    ``solver.lubrication.reynolds.face_fluxes`` gives it for the reference film (its
    film fraction swept as the kernel's): to 1e-3 of the Couette flow ``|U| h / 2``
    (the kernel's roughness tables against the exact functions, and the flux is a
    difference of the pressures those give)."""
    from solver.lubrication.reynolds import face_fluxes

    ring = PACK.rings[ring_index]
    pa, pb = 3e5, 1.5e5
    back = max(pa, pb) if ring.back_pressure == "max" else pb
    model = 0 if cavitation == "reynolds" else 1
    got = trailing_exit_flux(ring, h, u, pa, pb, back, hdot, model)
    nl = len(ring.lands)
    j = nl - 1 if u > 0.0 else 0
    a, b = (pa if j == 0 else back), (pb if j == nl - 1 else back)
    lf = land_film(ring.lands[j], PACK, h, u, a, b, back, hdot, NODES, cavitation)
    q = face_fluxes(lf.problem, lf.solution)
    ref = q[-1] if u > 0.0 else q[0]
    assert got == pytest.approx(ref, abs=1e-3 * abs(u) * h / 2)
    assert got * u > 0.0  # the oil leaves with the liner


@pytest.mark.parametrize("ring_index", [0, 1, 2])
@pytest.mark.parametrize("u", [-6.0, 3.0])
def test_a_starved_steady_land_passes_on_no_more_than_the_layer_it_meets(ring_index, u):
    """Steady and starved (its inlet meniscus inside the land), a land stores nothing:
    every face that holds oil carries the exit flux (to 1e-9 of it: the tridiagonal
    solve's round-off), and that is at most the liner's layer ``U h_oil``, less what
    the inlet wedge's pressure pushes back ahead of the ring (a fifth here). A layer
    too thin to reach any of the land passes under it untouched, exactly."""
    ring = PACK.rings[ring_index]
    h, h_oil, pa = 1.0e-6, 0.8e-6, 1.5e5
    cross = (PACK.viscosity, PACK.viscosity, 1.0, 1.0, False)
    dn, df, wn, dz = rings._ring_arrays(ring, NODES)
    tab, lnh0, inv = rings._pack_tables(PACK)
    exits = []
    for j in range(len(ring.lands)):
        act = np.zeros(NODES, np.bool_)
        theta, p = np.ones(NODES), np.zeros(NODES)
        cond, cont = np.zeros(NODES - 1), np.zeros(NODES - 1)
        args = (dn[j], df[j], wn[j], dz[j], tab, lnh0, inv, PACK.sigma, *cross)
        *_, status = k.ring_land_solve(
            h, 0.0, u, pa, pa, pa, *args, h_oil, 0, act, theta, p, cond, cont
        )
        assert status == 0
        k.ring_land_friction(
            h, u, dn[j], df[j], dz[j], tab, lnh0, inv, PACK.sigma, *cross, 0, act, theta, p,
            cond, cont,
        )  # fmt: skip
        exit_flux = k.ring_land_exit_flux(u, h_oil, act, theta, p, cond, cont)
        held = act | (theta >= 1.0)
        upstream = held[:-1] if u > 0.0 else held[1:]
        th = theta[:-1] if u > 0.0 else theta[1:]
        q = 0.5 * u * cont * th - cond * np.diff(p)
        assert upstream.sum() >= 10  # the film is not a sliver
        assert q[upstream] == pytest.approx(exit_flux, rel=1e-9)
        exits.append(exit_flux / (u * h_oil))
    assert 0.5 < min(exits)
    assert max(exits) < 1.0
    thin = 1e-9  # below every node's Couette content / 2
    assert trailing_exit_flux(ring, h, u, pa, pa, pa, 0.0, 0, thin) == pytest.approx(
        u * thin, rel=1e-14
    )


def test_the_march_kernel_follows_its_reference_on_the_reference_films():
    """The kernel's march against the plain march of ``ring_march_ref`` whose balance
    is the reference land film (exact roughness functions): the same films over a
    series that slows through a reversal, with the squeeze term live."""
    ring = PACK.rings[0]
    n = 24
    speed = np.linspace(6.0, -2.0, n)
    u_arr = -speed
    pa_s, pb_s = np.full(n, 3e5), np.full(n, 1.5e5)
    back = np.maximum(pa_s, pb_s)
    dt, load = 2e-4, ring.tension / (BORE / 2)
    nm = RingNumerics()
    x_lo, x_hi = math.log(nm.min_film), math.log(nm.max_film)
    hist = np.full(2, math.log(2e-6))
    scale = load + abs(3e5 - 1.5e5) * ring.lands[0].width
    state = {}

    def balance(x, h1, h2, steady, step):
        h = math.exp(x)
        hdot = 0.0 if steady else (3.0 * h - 4.0 * h1 + h2) / (2.0 * dt)
        lf = land_film(ring.lands[0], PACK, h, u_arr[step], 3e5, 1.5e5, 3e5, hdot, NODES)
        state["film"] = lf
        return (lf.load + lf.contact - load) / scale, hdot, lf.load, lf.contact

    def friction(h, u, step):
        return state["film"].friction

    *ref_status, ref = k.ring_march_ref(
        balance, friction, u_arr, PACK.boundary_friction, hist, False, nm.balance_tol,
        nm.film_tol, nm.max_balance_iter, x_lo, x_hi,
    )  # fmt: skip
    assert ref_status[0] == 0
    dn, df, wn, dz = rings._ring_arrays(ring, NODES)
    tab, lnh0, inv = rings._pack_tables(PACK)
    out = np.empty((8, n))
    status, *_ = k.ring_march(
        u_arr, pa_s[None], pb_s[None], back, dt, load, dn, df, wn, dz, tab, lnh0, inv,
        PACK.sigma, np.full(n, PACK.viscosity), np.full(n, PACK.viscosity), np.ones(n), 1.0,
        False, PACK.boundary_friction, np.full(n, -1.0), 0, hist, False, nm.balance_tol,
        nm.film_tol, nm.max_balance_iter, x_lo, x_hi, out,
    )  # fmt: skip
    assert status == 0
    assert out[0] == pytest.approx(ref[0], rel=1e-4)  # film
    assert out[1] == pytest.approx(ref[1], rel=1e-3, abs=1e-3 * np.max(np.abs(ref[1])))
    assert out[4] + out[5] == pytest.approx(ref[4] + ref[5], rel=1e-3)  # friction
    assert np.ptp(ref[0]) > 0.3 * ref[0].max()  # the film did move


def test_the_march_climbs_out_of_a_kink_of_its_residual():
    """A starved meniscus crossing a node makes the balance residual steep in one step
    and, in the next, rise a little where it should fall. The secant slope of the
    first (-1e7) must not be kept through the second: at 2e-9 a step it would creep at
    the kink until ``max_iter``. The march takes the default slope when the residual
    rises, steps off the kink and finds the root (0.3 above it)."""
    x0 = math.log(1e-6)

    def balance(x, h1, h2, steady, step):
        if step == 0:
            r = 1e7 * (x0 - x)
        elif x < x0 + 0.01:
            r = 0.05 + 1e-3 * (x - x0)  # rises: the kink
        else:
            r = 0.3 - (x - x0)
        return r, 0.0, 0.0, 0.0

    nm = RingNumerics()
    status, *_, out = k.ring_march_ref(
        balance, lambda h, u, step: 0.0, np.array([1.0, 1.0]), 0.1,
        np.array([x0 + 1e-6, x0 + 2e-6]), False, nm.balance_tol, nm.film_tol, 200,
        math.log(nm.min_film), math.log(nm.max_film),
    )  # fmt: skip
    assert status == 0
    assert math.log(out[0, 1]) == pytest.approx(x0 + 0.3, abs=1e-8)


def test_the_kernels_cross_law_is_the_oil_modules():
    from solver.lubrication.oil import cross

    for rate in (0.0, 1e3, 2e5, 1e6, 3e7, -4e5):
        assert k.oil_cross(*THINNING[:2], rate, *THINNING[2:]) == pytest.approx(
            cross(THINNING[0], THINNING[1], rate, THINNING[2], THINNING[3]), rel=1e-14
        )


def test_a_thinning_film_carries_less_and_shears_less():
    """The Cross law in the land film: at the same film the load and the shear fall
    (the pressure flow's conductance and the Couette stress both take the thinner
    oil), and not by more than eta_inf/eta_0."""
    ring = PACK.rings[0]
    newtonian = (THINNING[0], THINNING[0], 1.0, 1.0)
    thick = land_reference(ring, 1e-6, -8.0, 3e5, 1.5e5, 3e5, oil=newtonian)
    thin = land_reference(ring, 1e-6, -8.0, 3e5, 1.5e5, 3e5, oil=THINNING)
    ratio = THINNING[1] / THINNING[0]
    assert ratio * thick[0] * 0.999 < thin[0] < thick[0]
    assert ratio * abs(thick[2]) * 0.999 < abs(thin[2]) < abs(thick[2])


# --------------------------------------------------------------------------- #
# Blow-by labyrinth
# --------------------------------------------------------------------------- #

PAIRS = [(40e5, 1e5), (2e5, 1.5e5), (1e5, 3e5), (1.00001e5, 1e5), (1e5, 1e5), (1.2e5, 2e5)]


def test_the_flux_kernel_is_its_reference():
    for r in (0.1, 0.5, 0.537, 0.6, 0.9, 0.99995, 1.0 - LINEAR_BAND, 1.0):
        assert k.blowby_psi(r, KAPPA) == pytest.approx(k.blowby_psi_ref(r, KAPPA), rel=1e-12)


def test_the_kernel_orifice_is_its_reference():
    coef = 0.65 * 1e-7 / math.sqrt(287.0 * 400.0)
    for p1, p2 in PAIRS:
        ref = float(orifice_mass_flow(p1, p2, 1e-7, 0.65, 287.0, 400.0, KAPPA))
        got = k.blowby_orifice(p1, p2, coef, KAPPA)
        assert got[0] == pytest.approx(ref, rel=1e-12, abs=1e-30)
        assert got == pytest.approx(k.blowby_orifice_ref(p1, p2, coef, KAPPA), rel=1e-12)
    assert k.blowby_orifice(2e5, 1e5, 0.0, KAPPA) == (0.0, 0.0, 0.0)


def test_the_orifice_derivatives_are_the_finite_differences():
    coef = 1.0
    for p1, p2 in [(2e5, 1.5e5), (1.2e5, 2e5), (1e5, 1.00005e5), (4e5, 1e5)]:
        _, d1, d2 = k.blowby_orifice(p1, p2, coef, KAPPA)
        e = 1e-3

        def m(a, b):
            return k.blowby_orifice(a, b, coef, KAPPA)[0]

        fd1 = (m(p1 + e, p2) - m(p1 - e, p2)) / (2 * e)
        fd2 = (m(p1, p2 + e) - m(p1, p2 - e)) / (2 * e)
        assert d1 == pytest.approx(fd1, rel=1e-5, abs=1e-12)
        assert d2 == pytest.approx(fd2, rel=1e-5, abs=1e-12)


@pytest.mark.parametrize("n_rings", [1, 2, 3])
def test_the_labyrinth_cycle_kernel_is_its_reference(n_rings):
    n = 180
    deg = np.arange(n) * 720.0 / n
    p_top = 1e5 + 30e5 * np.exp(-(((deg - 370.0) / 25.0) ** 2))
    coef = 0.65 * np.array([1e-7, 1.5e-7, 5e-7][:n_rings]) / math.sqrt(287.0 * 400.0)
    cap = np.array([0.5e-6, 0.6e-6][: n_rings - 1]) / (287.0 * 400.0)
    dt = 4 * 8.3e-5
    p0 = np.full(n_rings - 1, 1e5)
    got = (np.zeros((n_rings - 1, n)), np.zeros((n_rings, n)))
    ref = (np.zeros((n_rings - 1, n)), np.zeros((n_rings, n)))
    assert k.labyrinth_cycle(p_top, 1e5, coef, cap, dt, KAPPA, p0, *got) == (0, n)
    assert k.labyrinth_cycle_ref(p_top, 1e5, coef, cap, dt, KAPPA, p0, *ref) == (0, n)
    np.testing.assert_allclose(got[0], ref[0], rtol=1e-9)
    np.testing.assert_allclose(got[1], ref[1], rtol=1e-8, atol=1e-9 * np.max(np.abs(ref[1])))
    if n_rings > 1:
        assert got[0].max() > 1.5e5  # the lands did fill
