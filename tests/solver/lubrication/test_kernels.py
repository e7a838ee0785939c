"""Each numba kernel against its plain reference in ``solver/lubrication/kernels.py``.

The kernel and its reference follow the same algorithm; they differ in the order
of the arithmetic (numba, with ``fastmath`` in the SOR sweep, against numpy and
dense LAPACK solves). On the small, well-conditioned systems here (condition
numbers below 1e5) that leaves differences of round-off times the condition
number, so the pressures must agree to 1e-10 of their maximum, and the discrete
outcomes (active sets, iteration counts, status codes) exactly.
"""

import math

import numpy as np
import pytest

from solver.lubrication import kernels as k
from solver.lubrication import reynolds as rey

RTOL = 1e-10


def close(a, b, rtol=RTOL):
    a, b = np.asarray(a), np.asarray(b)
    scale = max(np.max(np.abs(b)), 1e-300)
    return np.max(np.abs(a - b)) <= rtol * scale


def random_tridiag(n, rng, periodic=False):
    lo = -rng.uniform(0.1, 1.0, n)
    up = -rng.uniform(0.1, 1.0, n)
    di = -(lo + up) + rng.uniform(0.05, 0.5, n)  # strictly diagonally dominant M-matrix
    rhs = rng.normal(size=n)
    if not periodic:
        lo[0] = up[-1] = 0.0
    return lo, di, up, rhs


def test_tridiag_solve_agrees_with_dense_solve():
    rng = np.random.default_rng(1)
    lo, di, up, rhs = random_tridiag(40, rng)
    assert close(k.tridiag_solve(lo, di, up, rhs), k.tridiag_solve_ref(lo, di, up, rhs))


def test_cyclic_tridiag_solve_agrees_with_dense_solve():
    rng = np.random.default_rng(2)
    lo, di, up, rhs = random_tridiag(40, rng, periodic=True)
    x = k.cyclic_tridiag_solve(lo, di, up, rhs)
    assert close(x, k.cyclic_tridiag_solve_ref(lo, di, up, rhs))


def ring_problem(n, periodic=False):
    """A converging-diverging film that cavitates (parabolic face, inlet pressure)."""
    b, h0, crown = 2e-3, 2e-6, 20e-6
    if periodic:
        g = rey.Grid1D.uniform(2 * math.pi, n, periodic=True)
        return rey.film_1d(g, lambda t: 1e-5 * (1 + 0.6 * np.cos(t)), 0.01, 5.0)
    g = rey.Grid1D.uniform(b, n)
    return rey.film_1d(g, lambda z: h0 + crown * (2 * z / b - 1) ** 2, 0.01, 10.0, p_start=3e5)


@pytest.mark.parametrize("periodic", [False, True])
@pytest.mark.parametrize("start", ["diverging", "empty"])
def test_lcp_tridiag_agrees_with_reference(periodic, start):
    pb = ring_problem(60, periodic)
    s = rey._stencil_1d(pb)
    mask, p_bc, _ = pb.prescribed()
    act0 = (s.b < 0) & ~mask if start == "diverging" else np.zeros(60, bool)
    if periodic and start == "empty":
        act0[0] = False  # the empty start of a periodic film is singular: start from one node
        act0 = (s.b < 0) & (np.arange(60) % 7 == 0)
    args = (-s.aw, s.aw + s.ae, -s.ae, s.b, mask, p_bc, periodic, act0, 100)
    p, act, it, status = k.lcp_tridiag(*args)
    p_r, act_r, it_r, status_r = k.lcp_tridiag_ref(*args)
    assert status == status_r == k.OK
    assert it == it_r
    assert np.array_equal(act, act_r)
    assert act.any()
    assert close(p, p_r)


def test_brennan_schwartz_agrees_with_reference_and_solves_an_outlet_rupture():
    pb = ring_problem(60)
    s = rey._stencil_1d(pb)
    mask, p_bc, _ = pb.prescribed()
    args = (-s.aw, s.aw + s.ae, -s.ae, s.b, mask, p_bc)
    p = k.brennan_schwartz(*args)
    assert close(p, k.brennan_schwartz_ref(*args))
    # the ring ruptures towards its outlet: the one pass is the LCP solution
    exact = k.lcp_tridiag(*args[:4], mask, p_bc, False, np.zeros(60, bool), 100)[0]
    assert close(p, np.maximum(exact, 0.0))


def test_mass_conserving_tridiag_agrees_with_reference():
    # two pads: the film ruptures behind the first and re-forms on the second
    n = 80
    g = rey.Grid1D.uniform(4e-3, n)
    h = lambda z: 2e-6 + 15e-6 * np.abs(np.sin(np.pi * z / 2e-3)) ** 1.0  # noqa: E731
    pb = rey.film_1d(g, h, 0.01, 10.0, p_start=1e5, dhdt=1e-4)
    s = rey._stencil_1d(pb)
    mask, p_bc, th_bc = pb.prescribed()
    cav0 = (s.b < 0) & ~mask
    args = (s.aw, s.ae, s.aw + s.ae, s.fw, s.fe, s.g, s.b, True, mask, p_bc, th_bc - 1.0,
            False, cav0, 100)  # fmt: skip
    p, th, cav, it, status = k.mass_conserving_tridiag(*args)
    p_r, th_r, cav_r, it_r, status_r = k.mass_conserving_tridiag_ref(*args)
    assert status == status_r == k.OK
    assert it == it_r
    assert np.array_equal(cav, cav_r)
    assert cav.any()
    assert th.min() < 0.9
    assert close(p, p_r)
    assert np.max(np.abs(th - th_r)) <= RTOL


def test_mass_conserving_tridiag_with_negative_speed_agrees_with_reference():
    n = 50
    g = rey.Grid1D.uniform(2e-3, n)
    pb = rey.film_1d(g, lambda z: 2e-6 + 20e-6 * (2 * z / 2e-3 - 1) ** 2, 0.01, -10.0,
                     p_end=3e5)  # fmt: skip
    s = rey._stencil_1d(pb)
    mask, p_bc, th_bc = pb.prescribed()
    args = (s.aw, s.ae, s.aw + s.ae, s.fw, s.fe, s.g, s.b, False, mask, p_bc, th_bc - 1.0,
            False, (s.b < 0) & ~mask, 100)  # fmt: skip
    p, th, cav, it, status = k.mass_conserving_tridiag(*args)
    p_r, th_r, cav_r, it_r, status_r = k.mass_conserving_tridiag_ref(*args)
    assert status == status_r == k.OK
    assert it == it_r
    assert np.array_equal(cav, cav_r)
    assert cav.any()
    assert close(p, p_r)
    assert np.max(np.abs(th - th_r)) <= RTOL


def psor_case(nx=7, nz=10, periodic=True):
    r, c = 0.02, 2e-5
    if periodic:
        gz = rey.Grid1D.uniform(2 * math.pi * r, nz, periodic=True)
    else:
        gz = rey.Grid1D.uniform(0.01, nz)
    g = rey.Grid2D(rey.Grid1D.uniform(0.01, nx, start=-0.005), gz)
    pb = rey.film_2d(g, lambda x, z: c * (1 + 0.6 * np.cos(z / r)) + 0 * x, 0.01, 5.0)
    s = rey._stencil_2d(pb)
    mask, p_bc, _ = pb.prescribed()
    return rey._psor_fields(s, mask, p_bc, np.zeros(g.shape))


@pytest.mark.parametrize("periodic", [True, False])
def test_psor_fixed_sweeps_agree_with_reference(periodic):
    fields = psor_case(7, 10 if periodic else 9, periodic)
    p_ref = fields[-1].copy()
    packed = [rey._pack(a) for a in fields]
    out = k.psor_rb(packed[-1], *packed[:-1], 1.6, False, 1e-300, 0.0, 37, 4)
    ref = k.psor_rb_ref(p_ref, *fields[:-1], 1.6, False, 1e-300, 0.0, 37, 4)
    assert out[3] == ref[3] == k.MAX_ITER  # the tolerance cannot be met: all 37 sweeps run
    assert close(rey._unpack(packed[-1]), p_ref)
    assert p_ref.max() > 0
    assert (p_ref == 0).any()


def test_psor_adaptive_run_agrees_with_reference():
    fields = psor_case(9, 16)
    p_ref = fields[-1].copy()
    packed = [rey._pack(a) for a in fields]
    it, om, _rel, status = k.psor_rb(packed[-1], *packed[:-1], 1.0, True, 1e-11, 0.0, 5000, 5)
    it_r, om_r, _rel_r, status_r = k.psor_rb_ref(p_ref, *fields[:-1], 1.0, True, 1e-11, 0.0,
                                                5000, 5)  # fmt: skip
    assert status == status_r == k.OK
    assert it == it_r
    assert om == pytest.approx(om_r, rel=1e-9)
    assert om > 1.2
    assert close(rey._unpack(packed[-1]), p_ref)


def test_pack_round_trip():
    a = np.arange(6 * 8, dtype=float).reshape(6, 8)
    pk = rey._pack(a)
    assert pk.shape == (2, 8, 4)
    assert np.all(pk[:, 0] == 0)
    assert np.all(pk[:, -1] == 0)
    assert np.array_equal(rey._unpack(pk), a)
    # colour of node (i, j) is (i + j) % 2
    assert pk[0, 1 + 1, 0] == a[1, 1]
    assert pk[1, 1 + 1, 0] == a[1, 0]


def test_young_omega_recovers_the_model_problem_optimum():
    # Gauss-Seidel (omega = 1) on a consistently ordered matrix converges at
    # lam = mu^2, with mu the Jacobi radius; the optimum is 2/(1 + sqrt(1 - mu^2)).
    mu = math.cos(math.pi / 40)
    expected = 2 / (1 + math.sqrt(1 - mu**2))
    assert k._young_omega(mu**2, 1.0) == pytest.approx(expected, rel=1e-12)
    assert k._young_omega_ref(mu**2, 1.0) == pytest.approx(expected, rel=1e-12)
    assert k._young_omega(1.2, 1.0) == 0.0  # no estimate from a diverging rate
