"""1-D Reynolds solver against closed forms, a fine-grid reference and finite differences.

The scheme is second order on smooth data, so the 200-node default grid leaves
relative errors near ``(1/200)^2`` times a problem constant: the brief's bound is
0.5 %; each test also holds the error it actually reaches (with a margin of a
few times) so that a regression shows. Where the finite-volume scheme is exact
(piecewise-constant face data, a parabolic squeeze pressure) the tolerance is
round-off.
"""

import math

import numpy as np
import pytest

from solver.lubrication import reynolds as rey
from solver.params import InputError

ETA = 0.05  # [Pa s]
U = 5.0  # [m/s]


def stretched(length, n):
    """Smoothly non-uniform nodes (spacing ratio 1.9 : 1)."""
    s = np.linspace(0.0, 1.0, n)
    return rey.Grid1D(length * (s + 0.3 * np.sin(2 * np.pi * s) / (2 * np.pi)))


# ---- plane inclined slider ---------------------------------------------------
B, H0, K = 0.01, 10e-6, 1.0  # pad length [m], outlet film [m], h_in/h_out - 1


def slider_gap(z):
    return H0 * (1.0 + K * (1.0 - z / B))


def slider_exact():
    """Load and moving-surface friction per width (Hamrock, Fundamentals of Fluid Film
    Lubrication, 2nd ed., §8.4): W = 6 eta U B^2/(h0 K)^2 [ln(1+K) - 2K/(2+K)],
    F = eta U B/(h0 K) [4 ln(1+K) - 6K/(2+K)]."""
    w = 6 * ETA * U * B**2 / (H0**2 * K**2) * (math.log(1 + K) - 2 * K / (2 + K))
    f = ETA * U * B / (H0 * K) * (4 * math.log(1 + K) - 6 * K / (2 + K))
    return w, f


def slider_errors(grid):
    pb = rey.film_1d(grid, slider_gap, ETA, U)
    sol = rey.solve(pb)
    w = rey.load(grid, sol.p)
    f = -rey.friction(pb, sol, rey.face_values(grid, slider_gap), ETA)
    w_ex, f_ex = slider_exact()
    return abs(w / w_ex - 1), abs(f / f_ex - 1), sol


@pytest.mark.parametrize("kind", ["uniform", "stretched"])
def test_inclined_slider_load_and_friction(kind):
    grid = rey.Grid1D.uniform(B, 200) if kind == "uniform" else stretched(B, 200)
    ew, ef, sol = slider_errors(grid)
    print(f"slider {kind} 200 nodes: load error {ew:.2e}, friction error {ef:.2e}")
    assert not sol.cavitated.any()  # a converging pad: full film
    assert ew < 5e-3
    assert ef < 5e-3
    # second order: about 4e-5 and 5e-6 on the uniform grid
    assert ew < 2e-4
    assert ef < 5e-5


def test_slider_grid_convergence_is_second_order_on_a_non_uniform_grid():
    ns = np.array([25, 50, 100, 200, 400])
    err = np.array([slider_errors(stretched(B, n))[0] for n in ns])
    order = np.polyfit(np.log(1.0 / (ns - 1)), np.log(err), 1)[0]
    print(f"slider load errors {err}, observed order {order:.3f}")
    assert order == pytest.approx(2.0, abs=0.1)


# ---- Rayleigh step --------------------------------------------------------------
def test_rayleigh_step_is_exact_at_the_nodes():
    b1, b2, h1, h2 = 6e-3, 4e-3, 20e-6, 10e-6
    n = 201
    grid = rey.Grid1D.uniform(b1 + b2, n)  # the step sits on node 120
    gap = lambda z: np.where(z < b1, h1, h2)  # noqa: E731  (exact on every face)
    pb = rey.film_1d(grid, gap, ETA, U)
    sol = rey.solve(pb)
    p_max = 6 * ETA * U * (h1 - h2) / (h1**3 / b1 + h2**3 / b2)
    w_ex = 0.5 * p_max * (b1 + b2)
    f_ex = ETA * U * (b1 / h1 + b2 / h2) + 0.5 * (h1 - h2) * p_max
    w = rey.load(grid, sol.p)
    f = -rey.friction(pb, sol, rey.face_values(grid, gap), ETA)
    print(f"Rayleigh step: load error {w / w_ex - 1:.1e}, friction error {f / f_ex - 1:.1e}")
    # piecewise-linear exact pressure with its kink on a node: the scheme, the
    # trapezoidal load and the face-wise friction are all exact (round-off)
    assert sol.p.max() == pytest.approx(p_max, rel=1e-11)
    assert w == pytest.approx(w_ex, rel=1e-11)
    assert f == pytest.approx(f_ex, rel=1e-11)
    # a triangle of pressure: its centroid, and the moment about the step
    (z_cp,) = rey.centre_of_pressure(grid, sol.p)
    assert z_cp == pytest.approx((2 * b1 + b2) / 3, rel=1e-11)
    m_step = rey.moment(grid, sol.p, b1)
    assert m_step == pytest.approx(w_ex * ((2 * b1 + b2) / 3 - b1), rel=1e-9)


# ---- parabolic ring face with Reynolds exit --------------------------------------
RING_B, RING_HMIN, RING_CROWN = 1.5e-3, 1.0e-6, 8e-6


def ring(n):
    g = rey.Grid1D.uniform(RING_B, n)
    gap = lambda z: RING_HMIN + RING_CROWN * (2 * z / RING_B - 1) ** 2  # noqa: E731
    pb = rey.film_1d(g, gap, 0.01, 10.0, p_start=2e5, p_end=0.0)
    sol = rey.solve(pb)
    w = rey.load(g, sol.p)
    f = -rey.friction(pb, sol, rey.face_values(g, gap), 0.01)
    return sol, w, f


def test_parabolic_ring_face_against_an_8x_finer_grid():
    sol, w, f = ring(200)
    _, w_ref, f_ref = ring(1600)
    print(f"ring: load {w:.6g} vs {w_ref:.6g} N/m, friction {f:.6g} vs {f_ref:.6g} N/m")
    assert sol.cavitated.any()  # the film ruptures past the crown
    assert sol.cavitated[-2]  # ... and stays ruptured to the exit
    assert w == pytest.approx(w_ref, rel=5e-3)
    assert f == pytest.approx(f_ref, rel=5e-3)
    # measured: 5e-5 (load) and 3e-6 (friction): the free boundary costs no order here
    assert w == pytest.approx(w_ref, rel=2e-4)
    assert f == pytest.approx(f_ref, rel=2e-5)


# ---- pure squeeze of a flat pad ---------------------------------------------------
@pytest.mark.parametrize("kind", ["uniform", "stretched"])
def test_pure_squeeze_of_a_flat_pad(kind):
    length, h, dhdt = 0.02, 20e-6, -1e-3
    grid = rey.Grid1D.uniform(length, 200) if kind == "uniform" else stretched(length, 200)
    pb = rey.film_1d(grid, h, ETA, 0.0, dhdt=dhdt)
    sol = rey.solve(pb)
    z = grid.nodes
    p_ex = 6 * ETA * (-dhdt) / h**3 * z * (length - z)
    # a quadratic pressure with constant coefficients: the finite volumes are exact
    assert np.max(np.abs(sol.p - p_ex)) <= 1e-11 * p_ex.max()
    w = rey.load(grid, sol.p)
    w_ex = ETA * length**3 * (-dhdt) / h**3  # per unit width
    print(f"squeeze {kind}: load / (eta L^3 (-dh/dt) / h^3) = {w / w_ex:.8f}")
    # the trapezoidal rule on a parabola: -L^3/(12) p'' h^2 -> 1/(n-1)^2 = 2.5e-5
    assert w == pytest.approx(w_ex, rel=1e-4)


# ---- the average equation reduces to the smooth one ---------------------------------
def test_average_equation_with_unit_flow_factors_is_the_smooth_equation():
    grid = rey.Grid1D.uniform(RING_B, 200)
    gap = lambda z: RING_HMIN + RING_CROWN * (2 * z / RING_B - 1) ** 2  # noqa: E731
    nf = grid.spacing.size
    smooth = rey.film_1d(grid, gap, 0.01, 10.0, dhdt=-2e-4, p_start=2e5)
    average = rey.film_1d(grid, gap, 0.01, 10.0, dhdt=-2e-4, p_start=2e5,
                          phi_z=np.ones(nf), phi_s=np.zeros(nf), sigma=0.4e-6, h_t=gap)  # fmt: skip
    assert np.array_equal(smooth.conductance, average.conductance)
    assert np.array_equal(smooth.content, average.content)
    for cav in ("reynolds", "mass_conserving", "none"):
        st = rey.ReynoldsSettings(cavitation=cav)
        p1, p2 = rey.solve(smooth, st).p, rey.solve(average, st).p
        assert np.max(np.abs(p1 - p2)) <= 1e-12 * np.max(np.abs(p1))


# ---- periodic film: full Sommerfeld ----------------------------------------------------
def test_periodic_film_without_cavitation_is_the_sommerfeld_solution():
    r, c, eps, omega = 0.025, 25e-6, 0.6, 300.0
    n = 240
    grid = rey.Grid1D.uniform(2 * math.pi * r, n, periodic=True)
    ref = np.zeros(n, bool)
    ref[0] = True  # the Sommerfeld pressure is zero at the thickest film
    pb = rey.film_1d(grid, lambda z: c * (1 + eps * np.cos(z / r)), 0.01, omega * r, fixed=ref)
    sol = rey.solve(pb, rey.ReynoldsSettings(cavitation="none"))
    th = grid.nodes / r
    p_ex = (6 * 0.01 * omega * r**2 / c**2 * eps * np.sin(th) * (2 + eps * np.cos(th))
            / ((2 + eps**2) * (1 + eps * np.cos(th)) ** 2))  # fmt: skip
    err = np.max(np.abs(sol.p - p_ex)) / p_ex.max()
    print(f"Sommerfeld 1-D, 240 nodes: max pressure error {err:.2e}")
    assert err < 5e-4  # second order: about 1.4e-4 here


# ---- superposition ------------------------------------------------------------------
def test_superposition_matches_finite_differences():
    grid = rey.Grid1D.uniform(RING_B, 200)
    gap = lambda z: RING_HMIN + RING_CROWN * (2 * z / RING_B - 1) ** 2  # noqa: E731
    hdot = -3e-4

    def problem(speed, v):
        return rey.film_1d(grid, gap, 0.01, speed, dhdt=v, p_start=2e5)

    pb = problem(10.0, hdot)
    sol = rey.solve(pb)
    inputs = [rey.UnitInput(content=pb.content), rey.UnitInput(squeeze=1.0)]
    sup = rey.superpose(pb, sol, inputs, weights=(1.0, grid.nodes - 0.5 * RING_B))
    # on its own set, the superposition is the solution
    assert np.max(np.abs(sup.pressure([10.0, hdot]) - sol.p)) <= 1e-10 * sol.p.max()
    # force and moment Jacobians against central differences of full solves; the
    # set does not move for these small steps, so the difference is exact but for
    # round-off over the step (1e-7 relative steps: 1e-8 left)
    w0 = sup.integrals([10.0, hdot])
    for k, (du, dv) in enumerate([(1e-6, 0.0), (0.0, 1e-10)]):
        plus = rey.solve(problem(10.0 + du, hdot + dv))
        minus = rey.solve(problem(10.0 - du, hdot - dv))
        assert np.array_equal(plus.cavitated, sol.cavitated)
        assert np.array_equal(minus.cavitated, sol.cavitated)
        step = du + dv
        for m, wgt in enumerate((1.0, grid.nodes - 0.5 * RING_B)):
            fd = (rey.load(grid, plus.p, weight=wgt) - rey.load(grid, minus.p, weight=wgt)) / (
                2 * step
            )
            assert sup.jacobian[m, k] == pytest.approx(fd, rel=1e-6)
    assert w0[0] == pytest.approx(rey.load(grid, sol.p), rel=1e-12)


# ---- warm start and failure policy -----------------------------------------------------
def test_warm_start_repeats_the_answer_in_one_step():
    sol, _, _ = ring(200)
    pb = rey.film_1d(rey.Grid1D.uniform(RING_B, 200),
                     lambda z: RING_HMIN + RING_CROWN * (2 * z / RING_B - 1) ** 2, 0.01, 10.0,
                     p_start=2e5)  # fmt: skip
    again = rey.solve(pb, warm=sol)
    assert again.iterations == 1
    assert np.array_equal(again.p, sol.p)


def test_failures_raise():
    grid = rey.Grid1D.uniform(RING_B, 200)
    gap = lambda z: RING_HMIN + RING_CROWN * (2 * z / RING_B - 1) ** 2  # noqa: E731
    pb = rey.film_1d(grid, gap, 0.01, 10.0, p_start=2e5)
    # two pads, two cavitated zones: the one-pass start is not exact, one step is too few
    pad_gap = lambda z: 1e-6 + 4e-6 * np.cos(np.pi * z / 1e-3) ** 2  # noqa: E731
    pads = rey.film_1d(rey.Grid1D.uniform(2e-3, 200), pad_gap, 0.01, 5.0)
    assert rey.solve(pads).iterations > 1
    with pytest.raises(rey.ConvergenceError, match="iteration limit"):
        rey.solve(pads, rey.ReynoldsSettings(max_active_set_iter=1))
    with pytest.raises(InputError, match="p_cav"):
        rey.solve(pb, rey.ReynoldsSettings(p_cav=3e5))
    periodic = rey.film_1d(rey.Grid1D.uniform(1.0, 20, periodic=True),
                           lambda z: 2 + np.cos(2 * np.pi * z), 1.0, 1.0)  # fmt: skip
    with pytest.raises(InputError, match="reference pressure"):
        rey.solve(periodic, rey.ReynoldsSettings(cavitation="none"))
    with pytest.raises(InputError):
        rey.film_1d(grid, lambda z: z - 1.0, 0.01, 1.0)  # negative gap
