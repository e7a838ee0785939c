"""2-D Reynolds solver on the unwrapped journal bearing: closed forms, limits, convergence.

Film ``h = c (1 + eps cos(theta))``, the journal turning along ``+theta`` at
``U = omega R``, ambient pressure at the axial ends. The closed forms are the
long-bearing (Sommerfeld 1904) and short-bearing (Ocvirk 1952) solutions; each
test states what separates the finite bearing from its limit (end leakage,
circumferential flow) and bounds the error by that, or by the grid error of a
second-order scheme at 120 nodes round (about 1e-3 of the peak pressure).
"""

import math
from itertools import pairwise

import numpy as np
import pytest

from solver.lubrication import reynolds as rey
from solver.params import InputError

R, C, ETA, OMEGA, EPS = 0.025, 25e-6, 0.01, 300.0, 0.6
U = OMEGA * R


def grid(ld, nth=120, nx=24, clustered=False):
    length = ld * 2 * R
    if clustered:  # nodes gathered at the ends, where the end leakage varies fast
        xs = -0.5 * length * np.cos(np.linspace(0.0, np.pi, nx))
    else:
        xs = np.linspace(-0.5 * length, 0.5 * length, nx)
    return rey.Grid2D(rey.Grid1D(xs), rey.Grid1D.uniform(2 * math.pi * R, nth, periodic=True))


def bearing(g, eps=EPS, groove=False, **kw):
    fixed = None
    if groove:  # an ambient axial groove at the thickest film (Raimondi & Boyd's inlet)
        fixed = np.zeros(g.shape, bool)
        fixed[:, 0] = True
    return rey.film_2d(g, lambda x, z: C * (1 + eps * np.cos(z / R)) + 0 * x, ETA, U,
                       fixed=fixed, **kw)  # fmt: skip


def forces(g, p):
    th = g.z.nodes / R
    fr = -rey.load(g, p, weight=np.cos(th)[None, :])
    ft = -rey.load(g, p, weight=np.sin(th)[None, :])
    return fr, ft


def sommerfeld_pressure(th, eps=EPS):
    return (6 * ETA * U * R / C**2 * eps * np.sin(th) * (2 + eps * np.cos(th))
            / ((2 + eps**2) * (1 + eps * np.cos(th)) ** 2))  # fmt: skip


def sommerfeld_load_per_length(eps=EPS):
    """Full-Sommerfeld long bearing: W/L = 12 pi eta U R^2 eps / (c^2 (2+eps^2) sqrt(1-eps^2)),
    perpendicular to the line of centres."""
    return 12 * math.pi * ETA * U * R**2 * eps / (C**2 * (2 + eps**2) * math.sqrt(1 - eps**2))


def ocvirk(ld, eps):
    """Short bearing (Ocvirk & DuBois 1953), half-Sommerfeld: load and attitude."""
    length = ld * 2 * R
    w = (
        ETA
        * U
        * length**3
        * eps
        / (4 * C**2 * (1 - eps**2) ** 2)
        * math.sqrt(16 * eps**2 + math.pi**2 * (1 - eps**2))
    )
    return w, math.degrees(math.atan(math.pi * math.sqrt(1 - eps**2) / (4 * eps)))


def periodic_1d(fixed_first: bool):
    g1 = rey.Grid1D.uniform(2 * math.pi * R, 120, periodic=True)
    fixed = np.zeros(120, bool)
    fixed[0] = fixed_first
    pb = rey.film_1d(g1, lambda z: C * (1 + EPS * np.cos(z / R)), ETA, U, fixed=fixed)
    return g1, rey.solve(pb)


# ---- long bearing -------------------------------------------------------------------
def test_long_bearing_without_cavitation_is_the_sommerfeld_solution():
    g = grid(20.0, 120, 41, clustered=True)
    sol = rey.solve(bearing(g), rey.ReynoldsSettings(cavitation="none"))
    th = g.z.nodes / R
    mid = sol.p[g.x.n // 2]
    p_ex = sommerfeld_pressure(th)
    err = np.max(np.abs(mid - p_ex)) / p_ex.max()
    # the mid-plane lies 20 radii from the ends; end effects decay like exp(-x/R)
    w_mid = -rey.load(rey.Grid1D(g.z.nodes, True, 2 * math.pi * R), mid, weight=np.sin(th))
    fr, ft = forces(g, sol.p)
    length = 20.0 * 2 * R
    deficit = 1 + ft / (length * sommerfeld_load_per_length())
    rel_mid = -w_mid / sommerfeld_load_per_length() - 1
    print(f"L/D 20 full Sommerfeld: mid-plane pressure error {err:.1e}, mid-plane load "
          f"{rel_mid:+.1e}, total load deficit {deficit:.4f}")  # fmt: skip
    assert err < 1e-3  # grid error at 120 nodes round: 5.7e-4
    assert -w_mid == pytest.approx(sommerfeld_load_per_length(), rel=1e-3)
    assert abs(fr) < 1e-9 * abs(ft)  # the Sommerfeld force is perpendicular to the line of centres
    # the ends leak: about 0.83 D/L of the load is lost, 4.2 % at L/D = 20
    assert 0.035 < deficit < 0.045


def test_full_sommerfeld_finite_bearing_approaches_the_long_bearing():
    deficits = []
    for ld in (2.0, 5.0, 20.0):
        g = grid(ld, 120, 41, clustered=True)
        sol = rey.solve(bearing(g), rey.ReynoldsSettings(cavitation="none"))
        _, ft = forces(g, sol.p)
        deficits.append(1 + ft / (ld * 2 * R * sommerfeld_load_per_length()))
    scaled = np.array(deficits) * np.array([2.0, 5.0, 20.0])
    print(f"load deficit at L/D 2, 5, 20: {deficits}; times L/D: {scaled}")
    assert deficits[0] > deficits[1] > deficits[2] > 0
    # an end zone of fixed width loses a fixed load: the deficit goes like D/L
    assert np.ptp(scaled) < 0.05 * scaled[-1]


def test_long_bearing_with_reynolds_condition_matches_the_1d_solver():
    # with an ambient groove at the thickest film both problems are well posed and
    # the mid-plane of a long bearing is the 1-D film: agreement to solver tolerance
    g = grid(20.0, 120, 41, clustered=True)
    sol = rey.solve(bearing(g, groove=True))
    _, sol1 = periodic_1d(True)
    mid = sol.p[g.x.n // 2]
    assert sol1.cavitated.any()
    assert np.max(np.abs(mid - sol1.p)) <= 1e-6 * sol1.p.max()
    assert np.array_equal(mid <= 0.0, sol1.p <= 0.0)


def test_long_bearing_without_feed_tends_to_the_shifted_sommerfeld_film():
    """Without a feed the 1-D periodic Reynolds problem has no rupture-and-reform
    solution that conserves the flow through its pressure zone; its solution
    is the Sommerfeld pressure lifted until its minimum touches p_cav (the 1-D
    solver finds it). The 2-D bearing's mid-plane approaches it as the ends recede,
    slowly: 27 % apart at L/D 5, 1.3 % at 20."""
    _, sol1 = periodic_1d(False)
    th = np.arange(120) * 2 * math.pi / 120
    lifted = sommerfeld_pressure(th) - sommerfeld_pressure(th).min()
    assert np.max(np.abs(sol1.p - lifted)) < 1e-3 * lifted.max()
    errs = []
    for ld in (5.0, 20.0):
        g = grid(ld, 120, 41, clustered=True)
        mid = rey.solve(bearing(g)).p[g.x.n // 2]
        errs.append(np.max(np.abs(mid - sol1.p)) / sol1.p.max())
    print(f"no feed: mid-plane against the 1-D film at L/D 5, 20: {errs}")
    assert errs[0] > 10 * errs[1]
    assert errs[1] < 0.02


def test_grooved_finite_bearing_approaches_the_long_bearing_with_reynolds_condition():
    g1, sol1 = periodic_1d(True)
    th1 = g1.nodes / R
    w1 = math.hypot(rey.load(g1, sol1.p, weight=np.cos(th1)),
                    rey.load(g1, sol1.p, weight=np.sin(th1)))  # fmt: skip
    deficits = []
    for ld in (1.0, 2.0, 5.0, 20.0):
        g = grid(ld, 120, 41, clustered=True)
        w = math.hypot(*forces(g, rey.solve(bearing(g, groove=True)).p))
        deficits.append(1 - w / (ld * 2 * R * w1))
    print(f"grooved bearing, load deficit against the 1-D Reynolds-condition film: {deficits}")
    assert all(a > b for a, b in pairwise(deficits))
    assert deficits[-1] < 0.05  # 4.2 %: the D/L end loss again
    assert deficits[-1] * 20 == pytest.approx(deficits[-2] * 5, rel=0.05)


# ---- short bearing ------------------------------------------------------------------
@pytest.mark.parametrize("eps", [0.3, 0.6, 0.8])
def test_short_bearing_approaches_ocvirk(eps):
    errs, att = [], []
    for ld in (0.4, 0.2, 0.1, 0.05):
        g = grid(ld)
        fr, ft = forces(g, rey.solve(bearing(g, eps)).p)
        w_oc, phi_oc = ocvirk(ld, eps)
        errs.append(1 - math.hypot(fr, ft) / w_oc)
        att.append(math.degrees(math.atan2(-ft, fr)) - phi_oc)
    print(f"eps {eps}: 1 - W/W_Ocvirk at L/D 0.4..0.05 = {np.round(errs, 5)}, "
          f"attitude - Ocvirk's [deg] = {np.round(att, 3)}")  # fmt: skip
    # the finite bearing carries less than Ocvirk (who drops the circumferential
    # flow) and approaches it roughly as (L/D)^2 until the grid error (1e-3) shows
    assert all(e > 0 for e in errs)
    assert all(a > b for a, b in pairwise(errs))
    assert errs[0] / errs[2] > 8
    assert errs[-1] < 0.011
    assert abs(att[-1]) < 0.05
    assert all(abs(a) > abs(b) for a, b in pairwise(att))


# ---- grid convergence -----------------------------------------------------------------
def load_on(nth, cav):
    g = rey.Grid2D(rey.Grid1D.uniform(2 * R, nth // 5 + 1, start=-R),
                   rey.Grid1D.uniform(2 * math.pi * R, nth, periodic=True))  # fmt: skip
    sol = rey.solve(bearing(g), rey.ReynoldsSettings(cavitation=cav, rtol=1e-11))
    return math.hypot(*forces(g, sol.p))


@pytest.mark.parametrize("cav", ["none", "reynolds"])
def test_grid_convergence_order(cav):
    ns = np.array([30, 60, 120])
    loads = np.array([load_on(n, cav) for n in ns])
    w240, w480 = load_on(240, cav), load_on(480, cav)
    reference = (4 * w480 - w240) / 3  # Richardson, assuming second order
    err = np.abs(loads / reference - 1)
    order = np.polyfit(np.log(1.0 / ns), np.log(err), 1)[0]
    print(f"L/D 1, eps 0.6, cavitation {cav}: load errors {err}, observed order {order:.3f}")
    # second order, also with the free boundary (the pressure is C1 across it)
    assert order == pytest.approx(2.0, abs=0.15)


# ---- solvers agree ----------------------------------------------------------------------
@pytest.mark.parametrize("ld", [0.36, 1.0])
def test_psor_and_active_set_agree(ld):
    g = grid(ld)
    pb = bearing(g)
    a = rey.solve(pb, rey.ReynoldsSettings(method="psor"))
    b = rey.solve(pb, rey.ReynoldsSettings(method="active_set"))
    # PSOR stops at a largest update of 1e-9 of the peak: about 1e-8 error left
    assert np.max(np.abs(a.p - b.p)) <= 1e-7 * b.p.max()
    differ = a.cavitated != b.cavitated
    assert np.all(np.abs(b.p[differ]) <= 1e-7 * b.p.max())  # only nodes at the edge differ


def test_average_equation_with_unit_flow_factors_is_the_smooth_equation():
    g = grid(0.5)
    shape_z = (g.x.n, g.z.n)
    smooth = bearing(g)
    average = bearing(g, phi_x=np.ones((g.x.n - 1, g.z.n)), phi_z=np.ones(shape_z),
                      phi_s=np.zeros(shape_z), sigma=0.3e-6,
                      h_t=lambda x, z: C * (1 + EPS * np.cos(z / R)) + 0 * x)  # fmt: skip
    for field in ("cond_x", "cond_z", "content"):
        assert np.array_equal(getattr(smooth, field), getattr(average, field))
    for cav in ("reynolds", "none"):
        st = rey.ReynoldsSettings(cavitation=cav)
        p1, p2 = rey.solve(smooth, st).p, rey.solve(average, st).p
        assert np.max(np.abs(p1 - p2)) <= 1e-12 * np.max(np.abs(p1))


def test_symmetry_edge_gives_the_half_bearing():
    full = grid(0.5, 120, 25)
    sol = rey.solve(bearing(full))
    x_cp, _ = rey.centre_of_pressure(full, sol.p)
    assert abs(x_cp) <= 1e-9 * full.x.nodes[-1]  # symmetric about the mid-plane
    half = rey.Grid2D(rey.Grid1D(full.x.nodes[12:]), full.z)
    sol_h = rey.solve(bearing(half, p_x0=None))  # zero flow across the mid-plane
    assert np.max(np.abs(sol_h.p - sol.p[12:])) <= 1e-7 * sol.p.max()


@pytest.mark.parametrize("nz", [40, 41])
def test_non_periodic_land_psor_matches_active_set(nz):
    # a skirt-like land: sliding along z, Dirichlet on all four edges, a barrel gap
    g = rey.Grid2D(rey.Grid1D.uniform(0.03, 60), rey.Grid1D.uniform(0.02, nz))
    gap = lambda x, z: 5e-6 + 20e-6 * ((z - 0.01) / 0.01) ** 2 + 2e-6 * x / 0.03  # noqa: E731
    pb = rey.film_2d(g, gap, 0.01, 8.0, dhdt=-1e-4, p_z0=1e5)
    a = rey.solve(pb)
    b = rey.solve(pb, rey.ReynoldsSettings(method="active_set"))
    assert a.cavitated.any()
    assert np.max(np.abs(a.p - b.p)) <= 1e-7 * b.p.max()


# ---- superposition --------------------------------------------------------------------
def test_superposition_matches_finite_differences():
    g = grid(0.5, 60, 13)
    st = rey.ReynoldsSettings(method="active_set")  # exact solves for the differences
    th = g.z.nodes / R
    cos_t, sin_t = np.cos(th)[None, :], np.sin(th)[None, :]

    def problem(speed, e_dot, phi_dot):
        # journal centre moving: dh/dt = c (e_dot cos(theta) + eps phi_dot sin(theta))
        dhdt = C * (e_dot * cos_t + EPS * phi_dot * sin_t) + 0 * g.x.nodes[:, None]
        pb = bearing(g, dhdt=dhdt)
        return rey.Reynolds2D(g, pb.cond_x, pb.cond_z, pb.content, speed, pb.squeeze)

    v0 = np.array([U, 2.0, 30.0])
    pb = problem(*v0)
    sol = rey.solve(pb, st)
    inputs = [rey.UnitInput(content=pb.content), rey.UnitInput(squeeze=C * cos_t),
              rey.UnitInput(squeeze=C * EPS * sin_t)]  # fmt: skip
    sup = rey.superpose(pb, sol, inputs, weights=(cos_t, sin_t))
    assert np.max(np.abs(sup.pressure(v0) - sol.p)) <= 1e-10 * sol.p.max()
    for k, step in enumerate((1e-6 * U, 1e-6, 1e-5)):
        dv = np.zeros(3)
        dv[k] = step
        plus, minus = rey.solve(problem(*(v0 + dv)), st), rey.solve(problem(*(v0 - dv)), st)
        assert np.array_equal(plus.cavitated, sol.cavitated)
        assert np.array_equal(minus.cavitated, sol.cavitated)
        for m, w in enumerate((cos_t, sin_t)):
            fd = (rey.load(g, plus.p, weight=w) - rey.load(g, minus.p, weight=w)) / (2 * step)
            floor = 1e-9 * np.abs(sup.jacobian[:, k]).max()
            assert sup.jacobian[m, k] == pytest.approx(fd, rel=1e-6, abs=floor)


# ---- warm start and failures --------------------------------------------------------------
def test_warm_start_takes_fewer_sweeps():
    g = grid(0.36)
    cold = rey.solve(bearing(g, 0.6))
    warm = rey.solve(bearing(g, 0.61), warm=cold)
    fresh = rey.solve(bearing(g, 0.61))
    assert warm.iterations < 0.7 * fresh.iterations
    assert np.max(np.abs(warm.p - fresh.p)) <= 1e-7 * fresh.p.max()


def test_failures_raise():
    g = grid(0.36)
    with pytest.raises(rey.ConvergenceError, match="PSOR"):
        rey.solve(bearing(g), rey.ReynoldsSettings(max_sweeps=10))
    with pytest.raises(InputError, match="even"):
        rey.solve(bearing(grid(0.36, nth=121)))
    with pytest.raises(InputError, match="p_cav"):
        rey.solve(bearing(g, p_x0=-1.0))
