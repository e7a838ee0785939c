"""The piston skirt's kernels (solver.skirt.kernels) against their plain references.

Tolerances and why:

* the Patir-Cheng fits and phi_f: the same expressions in the same order, numba
  against numpy: 1e-12 relative.
* the mean gap: erfc forms against roughness' erfc/erfcx: 1e-12 relative.
* ``F_5/2``, ``F_3/2``: cubic Hermite on a 1/512 table with the exact slopes,
  error ``h^4 F''''/384``: 1e-8 relative where the asperity pressure matters
  (H < 4), 1e-12 of the largest value everywhere below the contact cut-off.
* the tabulated fits (``skirt_fit_table``): a cubic a cell through four points of
  the fit, error ``5e-4 h^4`` times the fourth derivative: 2e-9 relative (1e-8 on
  the shear flow's exponential tail), 1e-12 of the largest value where a fit is
  nearly zero.
* film, forces: built from those factors, summed in another order: 1e-10 (the
  states' films sit where the tabulated fits are within about 1e-11).
* PSOR: the same sweeps in the same order (fastmath reassociates): same sweep
  count, 1e-10 of the peak.
* Jacobian: banded Cholesky against a sparse LU of the same matrix: 1e-8.
"""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from solver.lubrication import roughness as rough
from solver.skirt import H_FLOOR, PAPER_L4_SKIRT, SkirtNumerics
from solver.skirt import kernels as kern
from solver.skirt import with_changes as skirt_with_changes
from solver.skirt.model import _H_CONTACT, _H_FS, _Model

GAMMAS = (1.0 / 3.0, 1.0, 2.0, 9.0)  # 2: a blend of the rows 1 and 3


@pytest.mark.parametrize("gamma", GAMMAS)
def test_the_factors_equal_the_roughness_functions(gamma):
    H = np.concatenate([np.linspace(-25.0, 7.999, 3001), [0.5, 3.0, 5.0, 6.0, 7.0, -20.0]])
    rows_x, rows_z = kern.skirt_rows(1.0 / gamma), kern.skirt_rows(gamma)
    table = kern.skirt_gt_table()
    got = np.empty((10, H.size))
    ref = np.empty((10, H.size))
    kern.skirt_factors(H, rows_x, rows_z, 0.36, 0.64, table, got)
    kern.skirt_factors_ref(H, rows_x, rows_z, 0.36, 0.64, table, ref)
    # the reference's fits are roughness' own
    np.testing.assert_allclose(ref[0], rough.phi_x(H, gamma), rtol=1e-14)
    np.testing.assert_allclose(ref[1], rough.phi_z(H, gamma), rtol=1e-14)
    np.testing.assert_allclose(ref[2], rough.phi_s(H, gamma, 0.6, 0.8), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(ref[3], rough.phi_fs(H, gamma, 0.6, 0.8), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(ref[4], rough.phi_fp(H, gamma), rtol=1e-14)
    for k in range(8):
        np.testing.assert_allclose(got[k], ref[k], rtol=1e-12, atol=1e-300, err_msg=str(k))
    for k in (8, 9):
        np.testing.assert_allclose(got[k], ref[k], rtol=0, atol=1e-12 * ref[k].max())
        low = H < 4.0
        np.testing.assert_allclose(got[k][low], ref[k][low], rtol=1e-8, err_msg=str(k))


@njit
def _fits_at(fits, H, rows_x, rows_z, out):
    """Every fit of ``SKIRT_FITS`` at ``H`` as the film and forces take them: the
    table's cubic, the fit itself where that is NaN (off the table, on a kink)."""
    for i in range(H.size):
        k, u = kern._sk_cell(H[i])
        for f in range(kern.SKIRT_FITS):
            y = kern._sk_tab(fits, f, k, u)
            out[f, i] = y if y == y else kern._sk_fit_exact(f, rows_x, rows_z, H[i])


@pytest.mark.parametrize("gamma", [1.0 / 9.0, *GAMMAS])
def test_the_tabulated_fits_equal_the_fits(gamma):
    """The cubics of skirt_fit_table against the fits they tabulate, on 4e5 points of
    H = 0.5 .. 300 (the table ends at 272.5): 2e-9 relative (measured 1.2e-9, at
    H = 0.5 on the power-law fits and at H = 3+ on phi_f, where its branch for
    1 < z < 2 has a singular fourth derivative); the shear-flow fit's tail
    ``exp(-H/4)`` on the coarse cells (a quarter of a unit) 1e-8, measured 8e-9:
    ``5e-4 (h/4)^4`` of itself. A row whose fit crosses zero
    (gamma 1/9: phi_z near H = 0.93; gamma 1: phi_fp near 0.51) puts its kink's
    cell off the table."""
    rows_x, rows_z = kern.skirt_rows(1.0 / gamma), kern.skirt_rows(gamma)
    fits = kern.skirt_fit_table(rows_x, rows_z)
    assert kern.skirt_fit_table(rows_x, rows_z) is fits  # built once
    H = np.linspace(0.5, 300.0, 400_001)
    H = H[(H != 5.0) & (H != 7.0)]  # the branch ends: the fits take the lower branch
    got, ref = np.empty((kern.SKIRT_FITS, H.size)), np.empty((kern.SKIRT_FITS, H.size))
    _fits_at(fits, H, rows_x, rows_z, got)
    _fits_at(np.full_like(fits, np.nan), H, rows_x, rows_z, ref)  # every fit as it is
    for f in range(kern.SKIRT_FITS):
        scale = np.abs(ref[f]).max()
        rtol = 1e-8 if f == 2 else 2e-9  # the shear flow's e^(-H/4) on the coarse cells
        np.testing.assert_allclose(got[f], ref[f], rtol=rtol, atol=1e-12 * scale, err_msg=str(f))
    kinks = np.isnan(fits[:, :, 0]).sum(axis=1)
    if gamma == 1.0:
        assert kinks[4] == 1  # phi_fp = 1 - 1.4 exp(-0.66 H) is 0 at H = 0.51
    # the exp-form rows of gamma 1/9 and 1/6 (C > 1) are 0 at H = 0.93 and 0.77: phi_z
    # of those gammas, phi_x of their inverses
    assert (kinks[1], kinks[0]) == (int(gamma <= 1.0 / 6.0), int(gamma >= 6.0))


def test_a_worker_keeps_a_few_fit_tables():
    """One table a surface pattern, the last few kept: a sweep over gamma does not grow
    a worker's memory without bound."""
    for gamma in np.geomspace(0.2, 5.0, 12):
        kern.skirt_fit_table(kern.skirt_rows(1.0 / gamma), kern.skirt_rows(gamma))
    assert len(kern._SK_FIT_CACHE) == kern._SK_FIT_CACHED


def _land(nx=24, nz=16, starved=False, gamma=1.0, side=-1.0):
    params = PAPER_L4_SKIRT
    if starved:
        params = skirt_with_changes(params, oil_film=4e-6)
    if gamma != 1.0:
        params = skirt_with_changes(params, gamma=gamma)
    model = _Model(params, SkirtNumerics(nx, nz), 0.3e-3)
    return model.lands[0 if side < 0 else 1]


def _film_args(land, e, v, speed, p_start):
    nx, nz = land.shape
    outs = [np.zeros((nx, nz)) for _ in range(7)]
    outs += [np.zeros((nx - 1, nz)), np.zeros((nx, nz - 1)), np.zeros((nx - 1, nz))]
    outs += [np.zeros((nx, nz - 1)), np.zeros((nx, nz - 1)), np.zeros((nx, nz - 1))]
    outs += [np.zeros((7, nx, nz)), np.zeros((nx - 1, nz))]
    ins = (
        land.h0, land.dh[0], land.dh[1], np.asarray(e, float), np.asarray(v, float), speed,
        land.sigma, land.vis, land.oil, *land.shares_s, land.rows_x, land.rows_z, land.table,
        land.fits, land.kpc, H_FLOOR, _H_CONTACT, land.dx, land.dz, land.wx, land.wz, p_start,
    )  # fmt: skip
    return ins, outs


# the thrust land pressed into contact at the bottom, squeezing; a tilted, starved one
C = PAPER_L4_SKIRT.geometry.clearance
STATES = [  # eccentricities as fractions of the clearance
    ((0.93 * C, 0.97 * C), (2e-4, 5e-4), -7.0, False, 1.0),
    ((0.53 * C, 1.1 * C), (-3e-4, 1e-4), 9.0, True, 2.0),  # the bottom drop gives room
]
IDS = ["contact", "starved"]


@pytest.mark.parametrize(
    ("e", "v", "speed", "starved", "gamma"), STATES, ids=["contact", "starved"]
)
def test_the_film_and_its_stencil_equal_the_reference(e, v, speed, starved, gamma):
    land = _land(starved=starved, gamma=gamma)
    p_start = np.random.default_rng(1).random(land.shape) * 1e5
    ins, got = _film_args(land, e, v, speed, p_start)
    _, ref = _film_args(land, e, v, speed, p_start)
    kern.skirt_film(*ins, *got)
    kern.skirt_film_ref(*ins, *ref)
    assert np.min(got[1]) < _H_CONTACT  # the state does reach the asperities
    assert np.max(got[6]) > 0.0
    if starved:
        assert np.min(got[4]) < 1.0
    for k, (a, b) in enumerate(zip(got, ref, strict=True)):
        scale = np.max(np.abs(b))
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-10 * scale, err_msg=str(k))


def _solved(land, e, v, speed):
    ins, outs = _film_args(land, e, v, speed, np.zeros(land.shape))
    kern.skirt_film(*ins, *outs)
    st = outs[13]
    return ins, outs, st


@pytest.mark.parametrize(
    ("e", "v", "speed", "starved", "gamma"), STATES, ids=["contact", "starved"]
)
def test_psor_equals_the_reference_sweep_for_sweep(e, v, speed, starved, gamma):
    land = _land(starved=starved, gamma=gamma)
    _, _, st = _solved(land, e, v, speed)
    a, b = st.copy(), st.copy()
    got = kern.skirt_psor(a[6], *a[:6], land.omega, 1e-9, 0.0, 5000, 5)
    ref = kern.skirt_psor_ref(b[6], *b[:6], land.omega, 1e-9, 0.0, 5000, 5)
    assert got[3] == ref[3] == kern.OK
    assert got[0] == ref[0]
    np.testing.assert_allclose(a[6], b[6], rtol=0, atol=1e-10 * b[6].max())
    # a cavitated zone and a pressurised one
    p = a[6]
    assert np.min(p) >= 0.0
    assert np.any(p[1:-1, 1:-1] == 0.0)
    assert np.any(p > 0.0)


@pytest.mark.parametrize(
    ("e", "v", "speed", "starved", "gamma"), STATES, ids=["contact", "starved"]
)
def test_forces_and_jacobian_equal_the_reference(e, v, speed, starved, gamma):
    for nx, nz in ((24, 16), (14, 20)):  # both orderings of the banded factorisation
        land = _land(nx, nz, starved=starved, gamma=gamma)
        _, outs, st = _solved(land, e, v, speed)
        kern.skirt_psor(st[6], *st[:6], land.omega, 1e-12, 0.0, 50000, 5)
        h, H, _, slope, fill, dhdt, pc, hx, hz, cond_x, cond_z, content, eta_z, _, _ = outs
        p = st[6]
        tail = [np.zeros((nx, nz - 1)) for _ in range(3)]
        args = (
            p, h, H, hz, fill, pc, -speed, land.sigma, eta_z, land.oil < 0.0,
            *land.shares_fs, land.rows_z, land.fits, _H_FS, land.mu, land.side, land.cos, land.arm,
            land.farm, land.dz, land.wx, land.wz,
        )  # fmt: skip
        got = kern.skirt_forces(*args, *tail)
        tail_ref = [np.zeros((nx, nz - 1)) for _ in range(3)]
        ref = kern.skirt_forces_ref(*args, *tail_ref)
        scale = max(abs(x) for x in ref)
        np.testing.assert_allclose(got, ref, rtol=1e-10, atol=1e-12 * scale)
        for a, b in zip(tail, tail_ref, strict=True):
            np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12 * np.max(np.abs(b)))
        jargs = (
            p, H, fill, slope, dhdt, land.dh[0], land.dh[1], hx, hz, cond_x, cond_z, content,
            speed, land.sigma, land.table, land.kpc, land.mu, land.side, H_FLOOR, _H_CONTACT,
            land.cos, land.arm, land.farm, land.dx, land.dz, land.wx, land.wz, *tail,
        )  # fmt: skip
        units, jac = np.zeros((5, nx, nz)), np.zeros((4, 4))
        units_ref, jac_ref = np.zeros((5, nx, nz)), np.zeros((4, 4))
        assert kern.skirt_jacobian(*jargs, units, jac) == kern.OK
        assert kern.skirt_jacobian_ref(*jargs, units_ref, jac_ref) == kern.OK
        for k in range(5):
            np.testing.assert_allclose(units[k], units_ref[k], rtol=1e-8,
                                       atol=1e-9 * np.max(np.abs(units_ref[k])))  # fmt: skip
        np.testing.assert_allclose(jac, jac_ref, rtol=1e-8, atol=1e-10 * np.abs(jac_ref).max())


THINNING = (6.8e-3, 2.5e-3, 3e5, 2.0 / 3.0)  # eta0, eta_inf, rate_c, m: a 5W-30 hot


@pytest.mark.parametrize(
    ("e", "v", "speed", "starved", "gamma"), STATES, ids=["contact", "starved"]
)
def test_a_shear_thinning_film_equals_the_reference_and_thins_where_the_gap_is_small(
    e, v, speed, starved, gamma
):
    """The Cross law at each face's ``|U|/h``: kernel and reference agree (1e-10, as the
    Newtonian film), every conductance is at least the Newtonian one (a thinner oil
    conducts more) and most so on the smallest gaps, and a Cross law whose plateaus
    are equal is the Newtonian film exactly."""
    land = _land(starved=starved, gamma=gamma)
    p_start = np.zeros(land.shape)
    ins, newton = _film_args(land, e, v, speed, p_start)
    kern.skirt_film(*ins, *newton)
    land.vis[:] = (*THINNING, 1.0)
    ins, got = _film_args(land, e, v, speed, p_start)
    _, ref = _film_args(land, e, v, speed, p_start)
    kern.skirt_film(*ins, *got)
    kern.skirt_film_ref(*ins, *ref)
    for k, (a, b) in enumerate(zip(got, ref, strict=True)):
        scale = np.max(np.abs(b))
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-10 * scale, err_msg=str(k))
    ratio = got[10] / newton[10]  # cond_z
    assert np.all(ratio >= 1.0 - 1e-12)
    hz = got[8]
    assert ratio[hz == hz.min()].max() > ratio[hz == hz.max()].min()
    land.vis[:] = (6.8e-3, 6.8e-3, 3e5, 2.0 / 3.0, 1.0)
    ins, same = _film_args(land, e, v, speed, p_start)
    kern.skirt_film(*ins, *same)
    for a, b in zip(same, newton, strict=True):
        np.testing.assert_array_equal(a, b)


def test_a_shear_thinning_film_shears_less_and_equals_the_reference():
    """The shear at the face viscosities the film kept (``eta_z``, the Cross law at each
    z-face's ``|U|/h``) at one pressure field: kernel and reference agree, and every
    face shears no more than on the Newtonian oil."""
    land = _land()
    e, v, speed = STATES[0][:3]
    _, outs, st = _solved(land, e, v, speed)
    kern.skirt_psor(st[6], *st[:6], land.omega, 1e-12, 0.0, 50000, 5)
    h, H, _, _, fill, _, pc, _, hz, *_ = outs
    nx, nz = land.shape

    def forces(vis, reference=False):
        land.vis[:] = vis
        ins, film = _film_args(land, e, v, speed, np.zeros(land.shape))
        (kern.skirt_film_ref if reference else kern.skirt_film)(*ins, *film)
        np.testing.assert_array_equal(film[8], hz)  # the same faces: only the oil changed
        tail = [np.zeros((nx, nz - 1)) for _ in range(3)]
        args = (
            st[6], h, H, hz, fill, pc, -speed, land.sigma, film[12],
            land.oil < 0.0, *land.shares_fs, land.rows_z, land.fits, _H_FS, land.mu, land.side,
            land.cos, land.arm, land.farm, land.dz, land.wx, land.wz,
        )  # fmt: skip
        f = (kern.skirt_forces_ref if reference else kern.skirt_forces)(*args, *tail)
        return np.asarray(f), tail[0]

    newton, cou_n = forces((6.8e-3, 6.8e-3, 1.0, 1.0, 0.0))
    thin, cou_t = forces((*THINNING, 1.0))
    ref, cou_r = forces((*THINNING, 1.0), reference=True)
    np.testing.assert_allclose(thin, ref, rtol=1e-10, atol=1e-12 * np.abs(ref).max())
    np.testing.assert_allclose(cou_t, cou_r, rtol=1e-10, atol=1e-12 * np.abs(cou_r).max())
    assert np.all(np.abs(cou_t) <= np.abs(cou_n) * (1.0 + 1e-12))
    assert abs(thin[6]) < abs(newton[6])  # the hydrodynamic friction


def test_the_greenwood_tripp_table_reaches_hard_contact():
    """Below the table (H < -20) the binomial expansion of E[(a + s)^n]; the slope
    used by the Jacobian is -n F_(n-1)."""
    H = np.array([-40.0, -25.0, -20.5, -19.99])
    got = np.empty((10, H.size))
    r = kern.skirt_rows(1.0)
    kern.skirt_factors(H, r, r, 0.5, 0.5, kern.skirt_gt_table(), got)
    np.testing.assert_allclose(got[8], rough.greenwood_tripp(2.5, H), rtol=1e-10)
    np.testing.assert_allclose(got[9], rough.greenwood_tripp(1.5, H), rtol=1e-10)


def test_the_winkler_gaps_equal_the_reference():
    """A node's give on a Winkler bed, ``h = b + P_c(h)/k``, from clear of the
    asperities to 60 roughness heights of overlap: the kernel's bracketed Newton on
    the table against brentq on the closed forms, to 1e-13 m (the table's 1e-8 of
    ``P_c/k``, at most 1e-5 m here) and its slope ``dh/dp`` to 1e-7."""
    asp = PAPER_L4_SKIRT.surfaces.asperities()
    kpc = asp.pressure_coefficient * asp.composite_modulus
    sig = PAPER_L4_SKIRT.surfaces.sigma
    b = np.linspace(-30e-6, 6e-6, 97)
    kk = np.where(np.arange(b.size) % 2 == 0, 1.2e11, 4e10)
    got = [np.empty_like(b) for _ in range(2)]
    ref = [np.empty_like(b) for _ in range(2)]
    table = kern.skirt_gt_table()
    assert kern.skirt_winkler_gaps(table, kpc, sig, kk, b, *got) == kern.OK
    assert kern.skirt_winkler_gaps_ref(table, kpc, sig, kk, b, *ref) == kern.OK
    np.testing.assert_allclose(got[0], ref[0], rtol=0, atol=1e-13)
    np.testing.assert_allclose(got[1], ref[1], rtol=1e-7)
    assert np.all(got[0] >= b)  # the asperities only open the gap


# --- the mass-conserving film (skirt_mc_solve) ---
#
# Tolerances: the kernel and its reference solve the same complementarity problem by
# different sweeps (over-relaxed along the sliding against plain Gauss-Seidel to
# 1e-13): pressures 1e-7 of the peak, fractions 1e-8, with the kernel at rtol 1e-10.
# Conservation is the discrete identity of the finite volumes: 1e-12 of the inflow.


def _wedge(nx=7, nz=41, h_top=20e-6, h_bottom=10e-6, eta=0.01):
    """A land of uniform width with a gap closing linearly along z, its couplings as
    skirt_film lays them out, and the full film's face content (smooth: h_T = h)."""
    length, width = 0.02, 0.01
    dz = np.full(nz - 1, length / (nz - 1))
    dx = np.full(nx - 1, width / (nx - 1))
    wz = np.r_[dz[0] / 2, 0.5 * (dz[1:] + dz[:-1]), dz[-1] / 2]
    wx = np.r_[dx[0] / 2, 0.5 * (dx[1:] + dx[:-1]), dx[-1] / 2]
    z = np.linspace(0.0, length, nz)
    h = np.tile(h_top + (h_bottom - h_top) * z / length, (nx, 1))
    hz, hx = 0.5 * (h[:, 1:] + h[:, :-1]), 0.5 * (h[1:] + h[:-1])
    cz, cx = hz**3 / (12 * eta), hx**3 / (12 * eta)
    st = np.zeros((5, nx, nz))
    st[4] = 1.0
    for i in range(1, nx - 1):
        for j in range(1, nz - 1):
            a = (cx[i - 1, j] * wz[j] / dx[i - 1], cx[i, j] * wz[j] / dx[i],
                 cz[i, j - 1] * wx[i] / dz[j - 1], cz[i, j] * wx[i] / dz[j])  # fmt: skip
            st[:4, i, j] = a
            st[4, i, j] = 1.0 / sum(a)
    return h, hz.copy(), st, wx, wz


def _mc(solve, h, content, st, wx, wz, speed, h_in, th_old=None, h_old=None, inv_dt=0.0,
        rtol=1e-10, limited=False):  # fmt: skip
    nx = h.shape[0]
    p, th = np.zeros(h.shape), np.ones(h.shape)
    flows = np.zeros((kern.SKIRT_FLOWS, nx))
    th_old = np.ones(h.shape) if th_old is None else th_old
    h_old = h if h_old is None else h_old
    status = solve(p, th, *st, content, h, th_old, h_old, inv_dt, speed, np.full(nx, h_in),
                   wx, wz, 1.7, rtol, 1e-12, 100_000, 5, flows, limited)[-1]  # fmt: skip
    assert status == kern.OK
    return p, th, flows


@pytest.mark.parametrize("limited", [False, True])
@pytest.mark.parametrize("speed", [5.0, -5.0])
@pytest.mark.parametrize("h_in", [1.0, 3e-6])
def test_the_mass_conserving_film_equals_its_reference(speed, h_in, limited):
    h, content, st, wx, wz = _wedge(nz=21)
    # a step from a partly filled, wider gap: storage, filling and transport at once
    th_old = np.linspace(0.3, 1.0, h.size).reshape(h.shape)
    args = (h, content, st, wx, wz, speed, h_in, th_old, 1.1 * h, 2e3)
    p, th, flows = _mc(kern.skirt_mc_solve, *args, limited=limited)
    p_ref, th_ref, flows_ref = _mc(kern.skirt_mc_solve_ref, *args, limited=limited)
    scale = max(p_ref.max(), 1.0)
    np.testing.assert_allclose(p, p_ref, rtol=0, atol=1e-7 * scale)
    np.testing.assert_allclose(th, th_ref, rtol=0, atol=1e-8)
    np.testing.assert_allclose(flows, flows_ref, rtol=0, atol=1e-7 * np.abs(flows_ref).max())


def test_a_flooded_converging_film_is_the_reynolds_film():
    """With more oil than the gap takes and no rupture, the mass-conserving film is
    the full film: the Reynolds film of skirt_psor on the same couplings."""
    h, content, st, wx, wz = _wedge()
    speed = 5.0
    p, th, _ = _mc(kern.skirt_mc_solve, h, content, st, wx, wz, speed, 1.0)
    b = np.zeros(h.shape)
    b[1:-1, 1:-1] = -0.5 * speed * (content[1:-1, 1:] - content[1:-1, :-1]) * wx[1:-1, None]
    reynolds = np.zeros(h.shape)
    kern.skirt_psor(reynolds, *st, b, 1.7, 1e-12, 0.0, 200_000, 5)
    assert np.all(th[1:-1, 1:-1] == 1.0)
    np.testing.assert_allclose(p, reynolds, rtol=0, atol=1e-8 * reynolds.max())


def test_a_starved_uniform_gap_carries_its_inlet_fill():
    """A parallel gap builds no pressure; the liner's film h_in fills it to 2 h_in/h
    all the way along (the Couette flux U h/2 theta equals the liner's U h_in)."""
    h, content, st, wx, wz = _wedge(h_top=10e-6, h_bottom=10e-6)
    for speed in (5.0, -5.0):
        p, th, flows = _mc(kern.skirt_mc_solve, h, content, st, wx, wz, speed, 2e-6)
        assert p.max() == 0.0
        np.testing.assert_allclose(th[1:-1, 1:-1], 0.4, rtol=1e-12)
        np.testing.assert_allclose(flows[2], flows[0], rtol=1e-12)  # out = in


@pytest.mark.parametrize("limited", [False, True])
@pytest.mark.parametrize("speed", [5.0, -5.0, 0.0])
def test_the_mass_conserving_film_conserves_oil(speed, limited):
    """What comes in at the leading edge leaves at the trailing edge, at the sides,
    back out of the inlet or stays: to 1e-12 of the inflow (of the storage when the
    liner stands), whatever the state and whichever face fraction."""
    h, content, st, wx, wz = _wedge()
    th_old = np.linspace(0.2, 1.0, h.size).reshape(h.shape)
    _, _, flows = _mc(kern.skirt_mc_solve, h, content, st, wx, wz, speed, 4e-6, th_old,
                      1.3 * h, 5e3, limited=limited)  # fmt: skip
    inflow, back, out, side, storage = flows.sum(axis=1)
    scale = max(inflow, abs(storage))
    assert abs(inflow - back - out - side - storage) <= 1e-12 * scale


@pytest.mark.parametrize(("limited", "order"), [(False, 1.0), (True, 2.0)])
@pytest.mark.parametrize("speed", [5.0, -5.0])
def test_a_ruptured_film_carries_its_fill_to_the_order_of_its_faces(speed, limited, order):
    """A starved gap opening along the sliding builds no pressure and carries the
    liner's oil through: the fill is ``2 h_in / h(z)`` (the Couette flux ``U h theta /
    2`` the same at every height). Upwind faces take it to first order in the node
    spacing, van Albada's limited faces to second: the slope of the mean error over the
    land's nodes, over two halvings, within 0.2 of the order (measured: 0.98, 0.99 and
    1.91, 1.94). The mean, because the trailing face stays upwind (its downwind node
    is the edge): the last node's error is first order, its share of the mean the
    spacing."""
    h_in, errors = 3e-6, []
    for nz in (21, 41, 81):
        up, down = (10e-6, 20e-6) if speed > 0.0 else (20e-6, 10e-6)
        h, content, st, wx, wz = _wedge(nz=nz, h_top=up, h_bottom=down)
        p, th, _ = _mc(kern.skirt_mc_solve, h, content, st, wx, wz, speed, h_in,
                       limited=limited)  # fmt: skip
        assert p.max() == 0.0
        errors.append(np.abs(th[3, 1:-1] - 2.0 * h_in / h[3, 1:-1]).mean())
    slopes = -np.diff(np.log(errors)) / np.log(2.0)
    np.testing.assert_allclose(slopes, order, atol=0.2)


@pytest.mark.parametrize("limited", [False, True])
@pytest.mark.parametrize("speed", [5.0, -5.0])
def test_a_ragged_fill_carried_far_in_one_step_converges_and_conserves(speed, limited):
    """A step in which the liner carries the oil 40 node spacings (``|U|/2 dt / dz``,
    far past the Courant number of one that an explicit scheme would need), from a
    fill that jumps between 0.2 and 0.8 every few nodes (the limiter switching at
    every jump): the sweeps converge, the fraction stays in [0, 1] and the books close
    to 1e-11 of the inflow (measured: 1e-12 and below)."""
    h, content, st, wx, wz = _wedge(nz=81, h_top=20e-6, h_bottom=8e-6)
    z = np.linspace(0.0, 1.0, h.shape[1])
    th_old = np.tile(0.2 + 0.6 * (np.sin(12.0 * np.pi * z) > 0.0), (h.shape[0], 1))
    _, th, flows = _mc(kern.skirt_mc_solve, h, content, st, wx, wz, speed, 2e-6, th_old,
                       1.2 * h, 250.0, limited=limited)  # fmt: skip
    assert th.min() >= 0.0
    assert th.max() <= 1.0
    inflow, back, out, side, storage = flows.sum(axis=1)
    assert abs(inflow - back - out - side - storage) <= 1e-11 * max(inflow, abs(storage))


def test_a_film_on_given_face_viscosities_equals_the_reference_and_its_own_step():
    """``thin = 2``: the face viscosities a first solve left are taken as they are (a
    crank step's later solves): at that solve's own state the film is that solve's
    exactly, at another state kernel and reference agree (1e-10, as above)."""
    land = _land()
    p_start = np.zeros(land.shape)
    e, v, speed = (0.9 * C, 0.95 * C), (2e-4, 5e-4), -7.0
    land.vis[:] = (*THINNING, 1.0)
    ins, first = _film_args(land, e, v, speed, p_start)
    kern.skirt_film(*ins, *first)
    land.vis[4] = 2.0
    for state in (e, (0.85 * C, 0.97 * C)):
        ins, got = _film_args(land, state, v, speed, p_start)
        _, ref = _film_args(land, state, v, speed, p_start)
        for outs in (got, ref):
            outs[12][:] = first[12]  # eta_z
            outs[14][:] = first[14]  # eta_x
        kern.skirt_film(*ins, *got)
        kern.skirt_film_ref(*ins, *ref)
        for k, (a, b) in enumerate(zip(got, ref, strict=True)):
            scale = np.max(np.abs(b))
            np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-10 * scale, err_msg=str(k))
        if state == e:
            for a, b in zip(got, first, strict=True):
                np.testing.assert_array_equal(a, b)
