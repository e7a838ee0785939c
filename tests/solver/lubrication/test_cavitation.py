"""Cavitation: the Reynolds (Swift-Stieber) complementarity and the mass-conserving model.

Reynolds: ``p >= p_cav``, the residual ``>= 0`` where ``p = p_cav``, zero elsewhere.
The projection makes ``p >= p_cav`` hold exactly (not merely to the tolerance),
and the complementary residuals hold to the solver tolerance (exact active set:
round-off; PSOR: its 1e-9 stopping update). Reynolds' exit condition, ``p = dp/dz = 0``
at the rupture, is a property of the converged discrete solution: the slope left
there is of the order of one node's curvature, O(dz), and must shrink with the grid.

Mass-conserving (JFO): the discrete fluxes through every face balance exactly, so
the flow through the film is constant to round-off in steady sliding; the brief's
bound is 1e-6 of the inflow.
"""

import math

import numpy as np
import pytest

from solver.lubrication import reynolds as rey

MC = rey.ReynoldsSettings(cavitation="mass_conserving")


def ring(n, p_cav=0.0, p_in=2e5):
    g = rey.Grid1D.uniform(1.5e-3, n)
    gap = lambda z: 1e-6 + 8e-6 * (2 * z / 1.5e-3 - 1) ** 2  # noqa: E731
    return rey.film_1d(g, gap, 0.01, 10.0, p_start=p_in, p_end=max(p_cav, 0.0)), gap


def two_pads(n, **kw):
    """Two converging-diverging pads in a row, ambient at both ends: the film
    ruptures behind the first pad, re-forms on the second with a second pressure
    zone, and ruptures again towards the outlet."""
    length = 2e-3
    g = rey.Grid1D.uniform(length, n)
    gap = lambda z: 1e-6 + 4e-6 * np.cos(2 * np.pi * z / length) ** 2  # noqa: E731
    return rey.film_1d(g, gap, 0.01, 5.0, **kw), gap


def pocket(n):
    """A parallel land with a pocket, ambient at both ends (after Ausas et al. 2007,
    J. Tribol. 129:868): the film enters the pocket, ruptures, and the content
    ``theta h`` the land lets through fills the land behind the pocket exactly."""
    length = 1e-3
    g = rey.Grid1D.uniform(length, n)
    gap = lambda z: 1e-6 + np.where((z > 0.2 * length) & (z < 0.5 * length), 2e-6, 0.0)  # noqa: E731
    return rey.film_1d(g, gap, 0.01, 5.0), gap


def bearing_2d(groove=True, nth=120, nx=24, feed=0.0):
    r, c = 0.025, 25e-6
    g = rey.Grid2D(rey.Grid1D.uniform(0.018, nx, start=-0.009),
                   rey.Grid1D.uniform(2 * math.pi * r, nth, periodic=True))  # fmt: skip
    fixed = np.zeros(g.shape, bool)
    if groove:
        fixed[nx // 4 : nx - nx // 4, 0] = True
    return rey.film_2d(g, lambda x, z: c * (1 + 0.7 * np.cos(z / r)) + 0 * x, 0.01, 7.5,
                       fixed=fixed, p_fixed=feed)  # fmt: skip


# ---- Reynolds cavitation -----------------------------------------------------------------
@pytest.mark.parametrize("p_cav", [0.0, 3e4])
def test_reynolds_1d_is_complementary(p_cav):
    pb, _ = ring(200, p_cav)
    st = rey.ReynoldsSettings(p_cav=p_cav)
    sol = rey.solve(pb, st)
    assert sol.cavitated.any()
    assert sol.p.min() >= p_cav  # exactly: cavitated nodes are set, free ones come out above
    assert np.all(sol.p[sol.cavitated] == p_cav)
    bal = rey.node_balance(pb, sol)  # the LCP residual w of each node [m^2/s]
    scale = np.max(np.abs(rey.face_fluxes(pb, sol)))
    free = ~sol.cavitated
    free[[0, -1]] = False
    assert np.max(np.abs(bal[free])) <= 1e-10 * scale
    assert np.all(bal[sol.cavitated] >= -1e-12 * scale)


@pytest.mark.parametrize("method", ["psor", "active_set"])
def test_reynolds_2d_is_complementary(method):
    pb = bearing_2d(groove=False)
    sol = rey.solve(pb, rey.ReynoldsSettings(method=method, p_cav=-5e4, rtol=1e-10))
    assert sol.cavitated.any()
    assert sol.p.min() >= -5e4  # the ambient ends (0 Pa) sit above p_cav here
    bal = rey.node_balance(pb, sol)
    q = np.max(np.abs(rey.face_fluxes(pb, sol)))
    inner = np.ones(pb.grid.shape, bool)
    inner[[0, -1], :] = False
    free = inner & ~sol.cavitated
    # PSOR leaves residuals of its stopping update times the couplings: 1e-8 of the flux
    tol = 1e-6 if method == "psor" else 1e-10
    assert np.max(np.abs(bal[free])) <= tol * q
    assert np.all(bal[inner & sol.cavitated] >= -tol * q)


def exact_rupture(pb, gap, p_in, eta=0.01):
    """Reynolds' exit in 1-D: in the full film the flow is constant, and with
    p = dp/dz = 0 at the rupture it is ``U h_r / 2``; so ``z_r`` solves
    ``p_in + integral_0^z_r 6 eta U (h - h_r)/h^3 dz = 0``."""
    from scipy.integrate import quad
    from scipy.optimize import brentq

    u = pb.speed

    def p_at(zr):
        hr = gap(zr)
        return p_in + quad(lambda z: 6 * eta * u * (gap(z) - hr) / gap(z) ** 3, 0.0, zr,
                           epsabs=1e-6, epsrel=1e-11, limit=200)[0]  # fmt: skip

    return brentq(p_at, 0.5 * 1.5e-3, 1.5e-3, xtol=1e-14)


def test_reynolds_exit_condition_is_met_and_grid_converges():
    ns = np.array([100, 200, 400, 800])
    flux_err = []
    for n in ns:
        pb, gap = ring(n)
        sol = rey.solve(pb)
        z = pb.grid.nodes
        dz = pb.grid.spacing[0]
        z_r = exact_rupture(pb, gap, 2e5)
        k = int(np.argmax(sol.cavitated))  # first cavitated node
        # the discrete rupture lies within a node of the exact one
        assert z[k - 1] - dz <= z_r <= z[k] + dz
        # near the rupture p ~ p''(z_r) (z_r - z)^2 / 2 with p'' = 6 eta U h'(z_r) / h_r^3:
        # the slope left on the face into the cavitated zone is at most p'' dz
        h_prime = 8e-6 * 2 * (2 * z_r / 1.5e-3 - 1) * 2 / 1.5e-3
        curvature = 6 * 0.01 * pb.speed * h_prime / gap(z_r) ** 3
        assert abs(sol.p[k] - sol.p[k - 1]) / dz <= 1.05 * curvature * dz
        # the full-film flow is U h_r / 2 (dp/dz = 0 at the rupture), second order
        q_in = rey.face_fluxes(pb, sol)[0]
        flux_err.append(abs(q_in / (0.5 * pb.speed * gap(z_r)) - 1))
    order = np.polyfit(np.log(1.0 / ns), np.log(flux_err), 1)[0]
    print(f"flow against U h_r/2: {np.array(flux_err)}, observed order {order:.2f}")
    assert order > 1.7
    assert flux_err[-1] < 2e-6


# ---- mass-conserving --------------------------------------------------------------------
def test_mass_conserving_conserves_the_flow_through_rupture_and_reformation():
    pb, _ = two_pads(400)
    sol = rey.solve(pb, MC)
    ruptured = sol.theta < 1.0
    edges = np.flatnonzero(np.diff(ruptured.astype(int)))
    assert edges.size == 4  # rupture, reformation, rupture, outlet
    assert sol.theta.min() < 0.3
    assert sol.p[edges[1] + 1 : edges[2]].max() > 0.2 * sol.p.max()  # a second pressure zone
    q = rey.face_fluxes(pb, sol)
    q_in = q[0]
    assert np.max(np.abs(q - q_in)) <= 1e-6 * abs(q_in)
    flows = rey.edge_flows(pb, sol)
    assert abs(flows.z0 + flows.z1) <= 1e-6 * abs(q_in)
    assert abs(flows.cavitation) <= 1e-6 * abs(q_in)
    # the Reynolds condition on the same film re-forms the film from nothing: it
    # creates about three times the inflow at its cavitated nodes, and carries
    # twice the load
    rey_sol = rey.solve(pb)
    assert rey.edge_flows(pb, rey_sol).cavitation < -2.0 * abs(q_in)
    assert rey.load(pb.grid, rey_sol.p) > 2.0 * rey.load(pb.grid, sol.p)


def test_mass_conserving_pocket_in_a_parallel_land_carries_no_load():
    pb, _ = pocket(300)
    sol = rey.solve(pb, MC)
    assert np.all(sol.p == 0.0)
    assert sol.theta.min() == pytest.approx(1.0 / 3.0, rel=1e-12)  # theta h = h_land in the pocket
    q = rey.face_fluxes(pb, sol)
    assert np.max(np.abs(q - q[0])) <= 1e-12 * q[0]
    assert rey.load(pb.grid, rey.solve(pb).p) > 0.0  # the Reynolds condition finds a load


def test_mass_conserving_with_squeeze_and_starved_inlet_balances():
    pb, _ = two_pads(300, dhdt=2e-4, theta_start=0.8)
    sol = rey.solve(pb, MC)
    assert sol.cavitated.any()
    flows = rey.edge_flows(pb, sol)
    storage = float(np.sum(pb.squeeze * pb.grid.widths * sol.theta))
    inflow = -flows.z0
    assert inflow > 0.0
    assert abs(flows.z0 + flows.z1 + storage) <= 1e-6 * abs(inflow)
    assert abs(flows.cavitation) <= 1e-6 * abs(inflow)
    q = rey.face_fluxes(pb, sol)
    assert q[0] <= 0.5 * pb.speed * pb.content[0]  # the starved inlet lets less in


def test_mass_conserving_equals_reynolds_without_rupture():
    g = rey.Grid1D.uniform(0.01, 200)
    pb = rey.film_1d(g, lambda z: 10e-6 * (2 - z / 0.01), 0.05, 5.0, dhdt=-1e-5)
    a, b = rey.solve(pb), rey.solve(pb, MC)
    assert not b.cavitated.any()
    assert np.all(b.theta == 1.0)
    assert np.max(np.abs(a.p - b.p)) <= 1e-12 * a.p.max()
    # a converging pad, ambient on its four edges: full film everywhere
    g2 = rey.Grid2D(rey.Grid1D.uniform(0.01, 15), rey.Grid1D.uniform(0.01, 40))
    pb2 = rey.film_2d(g2, lambda x, z: 10e-6 * (2 - z / 0.01) + 0 * x, 0.05, 5.0)
    a2 = rey.solve(pb2, rey.ReynoldsSettings(method="active_set"))
    b2 = rey.solve(pb2, MC)
    assert not a2.cavitated.any()
    assert not b2.cavitated.any()
    assert np.max(np.abs(a2.p - b2.p)) <= 1e-10 * a2.p.max()


def test_mass_conserving_2d_bearing_balances():
    pb = bearing_2d(groove=True, feed=2e4)
    sol = rey.solve(pb, MC)
    assert sol.cavitated.any()
    assert sol.theta.min() < 0.9
    flows = rey.edge_flows(pb, sol)
    feed = -flows.feed
    assert feed > 0  # the groove feeds the film
    total = flows.x0 + flows.x1 + flows.feed + flows.cavitation
    assert abs(total) <= 1e-6 * feed
    assert abs(flows.cavitation) <= 1e-6 * feed
    # the Reynolds condition on the same bearing leaks flow at its rupture boundary
    rs = rey.solve(pb, rey.ReynoldsSettings(method="active_set"))
    assert abs(rey.edge_flows(pb, rs).cavitation) > 1e-2 * feed
    # p >= p_cav, 0 <= theta <= 1, and theta < 1 only where p = p_cav
    assert sol.p.min() >= 0.0
    assert sol.theta.max() <= 1.0
    assert sol.theta.min() >= 0.0
    assert np.all(sol.p[sol.theta < 1.0] == 0.0)


def test_mass_conserving_load_converges_with_the_grid():
    ns = np.array([100, 200, 400])
    loads = [rey.load(two_pads(n)[0].grid, rey.solve(two_pads(n)[0], MC).p) for n in ns]
    ref = rey.load(two_pads(1600)[0].grid, rey.solve(two_pads(1600)[0], MC).p)
    err = np.abs(np.array(loads) / ref - 1)
    order = np.polyfit(np.log(1.0 / ns), np.log(err), 1)[0]
    print(f"two pads, mass-conserving: load errors {err}, observed order {order:.2f}")
    # first-order upwinding acts only where the film is ruptured and carries no
    # pressure: the load converges at second order all the same (1.9 here)
    assert order > 1.5
    assert err[-1] < 1e-3


def test_mass_conserving_warm_start_reuses_the_set():
    pb, _ = two_pads(300)
    first = rey.solve(pb, MC)
    again = rey.solve(pb, MC, warm=first)
    assert again.iterations == 1
    assert np.array_equal(again.p, first.p)
