"""The piston skirt's numba kernels, each beside its plain reference.

One land of the skirt (:mod:`solver.skirt.model`, docs/model.md §Piston skirt) on its
(nx, nz) grid: the film from the gap, the PSOR stencil and solve, the mass-conserving
film, the film integrals and the superposition Jacobian; and the nodes' give on a
Winkler bed for the quasi-static study :mod:`solver.skirt.soft_land`. Each ``@njit(cache=True,
nogil=True)`` kernel ``name`` has its plain Python/numpy twin ``name_ref`` beside it
(the references build on :mod:`solver.lubrication.roughness` and
:mod:`solver.lubrication.reynolds`); ``tests/solver/skirt/test_kernels.py`` holds
each pair together.

The generic kernels it calls (``psor_rb``'s convergence test and sweep, the oil's Cross
law) come from :mod:`solver.lubrication.kernels`, with the status codes; numba's cache
keys each kernel on this file alone, so ``GENERIC_SOURCE`` below holds the source of
those it calls (``tests/solver/test_kernel_caches.py``).
"""

from __future__ import annotations

import math
import threading

import numpy as np
from numba import njit

from solver.lubrication import reynolds as rey
from solver.lubrication import roughness as rough
from solver.lubrication.kernels import (
    MAX_ITER,
    OK,
    SINGULAR,
    oil_cross,
    psor_converged,
    psor_rb_ref,
)
from solver.lubrication.oil import cross

GENERIC_SOURCE = "1fc84f3f913ec6ad1e60718334fca8b6322e7894529fed90d5bf80def92b47e0"
"""sha256 of the source of the :mod:`solver.lubrication.kernels` kernels (and their
constants) that these kernels call, as ``tests/solver/test_kernel_caches.py`` computes
it: part of this file, so that a change there rebuilds this file's numba cache."""

# --- piston skirt ---
#
# One land of the piston skirt (solver.skirt, docs/model.md §Piston skirt) on its (nx, nz) grid,
# every edge node at gauge 0: the film from the gap (Patir-Cheng flow factors,
# Gaussian mean gap, Greenwood-Tripp asperity pressure), the PSOR stencil in the
# plain layout of ``skirt_psor``, the film integrals (forces, moments, shear
# friction) and the superposition Jacobian on the cavitated set (a banded
# Cholesky factorisation of the free nodes' SPD matrix). ``skirt_psor`` is
# ``psor_rb`` (same red-black order, same stopping rule, fixed factor) on the
# plain (nx, nz) layout with the edges prescribed: on the skirt's grids of about a
# thousand nodes it sweeps three times faster than the colour-packed layout (no
# per-row views, no wrap nodes; measured at 40 x 24). The Patir-Cheng rows
# come as arrays ``(rows, SKIRT_ROW)`` from ``skirt_rows``: per row the blend
# weight, the pressure form (0 exp, 1 power) and the coefficients of
# solver.lubrication.roughness.PatirChengRow in order. ``F_5/2``, ``F_3/2``
# come from ``skirt_gt_table``: the closed forms of roughness.greenwood_tripp
# tabulated once on a fine grid, cubic Hermite between nodes with the exact
# slopes ``F_n' = -n F_(n-1)``, the binomial expansion below the table. The
# Patir-Cheng fits and phi_f, which the film and its integrals take at every node
# and face of every Newton iteration, come from ``skirt_fit_table``: a cubic a cell,
# within 1e-9 of the fits, at a quarter of their cost (each fit is an exp or a power).

SKIRT_ROW = 15
"""Fields of one Patir-Cheng row: weight, form, C, r, A1, alpha1..3, A2, A3,
alpha4..6, D, s."""
_SK_GT_H0 = -20.0
_SK_GT_H1 = 10.0
_SK_GT_DH = 1.0 / 512.0
_SK_SQRT_2PI = math.sqrt(2.0 * math.pi)


def skirt_rows(gamma: float) -> np.ndarray:
    """The Patir-Cheng rows and weights for ``gamma`` (roughness' ln-gamma blend)."""

    rows = rough.gamma_weights(gamma)
    out = np.zeros((len(rows), SKIRT_ROW))
    for q, (row, w) in enumerate(rows):
        out[q] = (
            w, 0.0 if row.pressure_form == "exp" else 1.0, row.C, row.r,
            row.A1, row.alpha1, row.alpha2, row.alpha3, row.A2,
            row.A3, row.alpha4, row.alpha5, row.alpha6, row.D, row.s,
        )  # fmt: skip
    return out


_SK_GT_CACHE: list[np.ndarray] = []


def skirt_gt_table() -> np.ndarray:
    """``F_5/2, F_3/2, F_1/2`` on ``H = -20 .. 10`` by 1/512 (built once), shape (3, n)."""
    if not _SK_GT_CACHE:
        n = round((_SK_GT_H1 - _SK_GT_H0) / _SK_GT_DH) + 1
        H = _SK_GT_H0 + _SK_GT_DH * np.arange(n)
        _SK_GT_CACHE.append(np.array([rough.greenwood_tripp(k, H) for k in (2.5, 1.5, 0.5)]))
    return _SK_GT_CACHE[0]


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_pressure_fit(rows, H):
    out = 0.0
    for q in range(rows.shape[0]):
        if rows[q, 1] == 0.0:
            phi = 1.0 - rows[q, 2] * math.exp(-rows[q, 3] * H)
        else:
            phi = 1.0 + rows[q, 2] * H ** (-rows[q, 3])
        out = out + rows[q, 0] * max(phi, 0.0)
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_shear_flow_fit(rows, H):
    out = 0.0
    for q in range(rows.shape[0]):
        if H <= 5.0:
            f = rows[q, 4] * H ** rows[q, 5] * math.exp(-rows[q, 6] * H + rows[q, 7] * H * H)
        else:
            f = rows[q, 8] * math.exp(-0.25 * H)
        out = out + rows[q, 0] * f
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_shear_stress_fit(rows, H):
    out = 0.0
    for q in range(rows.shape[0]):
        f = 0.0
        if H <= 7.0:
            f = rows[q, 9] * H ** rows[q, 10] * math.exp(-rows[q, 11] * H + rows[q, 12] * H * H)
        out = out + rows[q, 0] * f
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_pressure_shear_fit(rows, H):
    out = 0.0
    for q in range(rows.shape[0]):
        out = out + rows[q, 0] * max(1.0 - rows[q, 13] * math.exp(-rows[q, 14] * H), 0.0)
    return out


_SK_PHI_F_RATIO = np.array([0.0] + [(j - 0.5) / (j + 3.5) for j in range(1, 41)])
"""Ratios of successive terms of phi_f's series (roughness._phi_f_series)."""


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_phi_f(H):
    """roughness.phi_f with eps* = 1/300: the three branches of its expression."""
    eps = 1.0 / 300.0
    z = max(H, 3.0 * eps) / 3.0
    if z <= 1.0:
        poly = -55.0 + z * (132.0 + z * (345.0 + z * (-160.0 + z * (
            -405.0 + z * (60.0 + 147.0 * z)))))  # fmt: skip
        return 35.0 / 32.0 * z * ((1.0 - z * z) ** 3 * math.log((z + 1.0) / eps) + poly / 60.0)
    if z < 2.0:
        z2 = z * z
        log_part = (1.0 - z2) ** 3 * math.log((z + 1.0) / (z - 1.0))
        return 35.0 / 32.0 * z * (log_part + z / 15.0 * (66.0 + z2 * (30.0 * z2 - 80.0)))
    inv2 = 1.0 / (z * z)
    term = 32.0 / 35.0
    total = term
    for j in range(1, 41):
        term = term * _SK_PHI_F_RATIO[j] * inv2
        total = total + term
        if term < 3e-17 * total:  # the rest is below term/3 (inv2 <= 1/4): round-off
            break
    return 35.0 / 32.0 * total


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_expected_gap(H):
    """``h_T/sigma = F_1(-H)`` (roughness.expected_gap), erfc forms."""
    x = -H
    pdf = math.exp(-0.5 * x * x) / _SK_SQRT_2PI
    if x >= 10.0:
        inv = 1.0 / (2.0 * x * x)
        term = 1.0
        total = 1.0
        for k in range(1, 25):
            term = term * (-(1.0 + 2 * k - 1) * (1.0 + 2 * k) * inv / k)
            total = total + term
        return pdf * x ** (-2.0) * total
    if x < 0.0:
        f0 = 0.5 * math.erfc(x / math.sqrt(2.0))
        return pdf - x * f0
    y = x / math.sqrt(2.0)
    g0 = math.sqrt(0.5 * math.pi) * math.exp(y * y) * math.erfc(y)
    return pdf * (1.0 - x * g0)


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_gt(table, order, H):
    """``F_5/2`` (order 0) or ``F_3/2`` (order 1) of ``H`` from ``skirt_gt_table``."""
    n = 2.5 - order
    if H < _SK_GT_H0:
        # F_n(-a) = E[(a + s)^n] up to exp(-a^2/2): a^n sum_k n..(n-2k+1)/(2^k k!) a^-2k
        a = -H
        inv = 1.0 / (a * a)
        term = 1.0
        total = 1.0
        for k in range(1, 5):
            term = term * (n - 2 * k + 2) * (n - 2 * k + 1) / (2.0 * k) * inv
            total = total + term
        return a**n * total
    m = table.shape[1]
    t = (H - _SK_GT_H0) / _SK_GT_DH
    k = int(t)
    if k >= m - 1:
        return 0.0 if H > _SK_GT_H1 else table[order, m - 1]
    u = t - k
    y0 = table[order, k]
    y1 = table[order, k + 1]
    m0 = -n * table[order + 1, k] * _SK_GT_DH
    m1 = -n * table[order + 1, k + 1] * _SK_GT_DH
    u2 = u * u
    u3 = u2 * u
    return (
        (2.0 * u3 - 3.0 * u2 + 1.0) * y0
        + (u3 - 2.0 * u2 + u) * m0
        + (-2.0 * u3 + 3.0 * u2) * y1
        + (u3 - u2) * m1
    )


_SK_FIT_H0 = 0.5
_SK_FIT_FINE = 128.0  # cells a unit of H to H = 16.5 (5 and 7, the fits' branch ends,
_SK_FIT_N_FINE = 2048  # are nodes), then 4 a unit to H = 272.5
_SK_FIT_H1 = _SK_FIT_H0 + _SK_FIT_N_FINE / _SK_FIT_FINE
_SK_FIT_COARSE = 4.0
_SK_FIT_N = _SK_FIT_N_FINE + 1024
SKIRT_FITS = 6
"""The tabulated fits: phi_x, phi_z, the shear-flow fit, the shear-stress fit, phi_fp
(of the Patir-Cheng rows given) and phi_f."""
_SK_FIT_CACHE: dict[bytes, np.ndarray] = {}
_SK_FIT_CACHED = 8  # tables kept (0.6 MB each; one per surface pattern gamma in use)
_SK_FIT_LOCK = threading.Lock()  # a Dask worker solves cases in threads


def skirt_fit_table(rows_x: np.ndarray, rows_z: np.ndarray) -> np.ndarray:
    """The skirt's flow and shear factors of ``H >= 0.5`` as cubics, shape
    ``(SKIRT_FITS, cells, 4)`` (built once for each pair of rows, in about 3 ms; the
    last few kept).

    Each cell's cubic in ``u = 0 .. 1`` goes through the kernels' own fits at
    ``u = 0, 1/3, 2/3, 1``, each taken from inside the cell (so a cell at a branch's
    end has that branch's cubic): the error is ``h^4 f4 max|prod(u - u_i)| / 4!``,
    about ``5e-4 h^4 f4`` with ``f4`` the fourth derivative. A cell where a row's fit
    crosses zero (the clamp ``max(phi, 0)``, a kink no cubic follows) holds NaN, and
    there the fits are evaluated as they are, as they are off the table
    (:func:`_sk_tab`, :func:`_sk_fit_exact`)."""
    key = rows_x.tobytes() + b"|" + rows_z.tobytes()
    with _SK_FIT_LOCK:
        table = _SK_FIT_CACHE.get(key)
        if table is None:
            if len(_SK_FIT_CACHE) >= _SK_FIT_CACHED:  # a worker's memory stays bounded
                _SK_FIT_CACHE.pop(next(iter(_SK_FIT_CACHE)))
            table = _SK_FIT_CACHE[key] = _fit_table(rows_x, rows_z)
        return table


def _fit_table(rows_x: np.ndarray, rows_z: np.ndarray) -> np.ndarray:
    k = np.arange(_SK_FIT_N, dtype=float)
    fine = k < _SK_FIT_N_FINE
    left = np.where(
        fine, _SK_FIT_H0 + k / _SK_FIT_FINE, _SK_FIT_H1 + (k - _SK_FIT_N_FINE) / _SK_FIT_COARSE
    )
    width = np.where(fine, 1.0 / _SK_FIT_FINE, 1.0 / _SK_FIT_COARSE)
    right = left + width
    u = np.array([0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0])
    H = left[:, None] + width[:, None] * u[None, :]
    H[:, 0] = np.nextafter(left, np.inf)
    H[:, 3] = np.nextafter(right, -np.inf)
    values = np.empty((SKIRT_FITS, _SK_FIT_N, 4))
    _sk_fit_values(H, rows_x, rows_z, values)
    # the cubic through the four points: its coefficients of 1, u, u^2, u^3
    vander = np.vander(u, 4, increasing=True)
    coefficients = np.linalg.solve(vander, values.reshape(-1, 4).T).T
    table = np.ascontiguousarray(coefficients.reshape(SKIRT_FITS, _SK_FIT_N, 4))
    # the cells where a row's pressure or pressure-shear fit changes sign
    for f, rows in ((0, rows_x), (1, rows_z), (4, rows_z)):
        for row in rows:
            lo, hi = _unclamped(row, left, f == 4), _unclamped(row, right, f == 4)
            table[f, np.sign(lo) != np.sign(hi)] = np.nan
    return table


def _unclamped(row: np.ndarray, H: np.ndarray, pressure_shear: bool) -> np.ndarray:
    """A row's pressure fit (or pressure-shear fit) before ``max(., 0)``."""
    if pressure_shear:
        return 1.0 - row[13] * np.exp(-row[14] * H)
    if row[1] == 0.0:
        return 1.0 - row[2] * np.exp(-row[3] * H)
    return 1.0 + row[2] * H ** (-row[3])


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_fit_values(H, rows_x, rows_z, out):
    """Every fit of :data:`SKIRT_FITS` at the points ``H`` (cells, 4) into ``out``."""
    for c in range(H.shape[0]):
        for q in range(H.shape[1]):
            h = H[c, q]
            out[0, c, q] = _sk_pressure_fit(rows_x, h)
            out[1, c, q] = _sk_pressure_fit(rows_z, h)
            out[2, c, q] = _sk_shear_flow_fit(rows_z, h)
            out[3, c, q] = _sk_shear_stress_fit(rows_z, h)
            out[4, c, q] = _sk_pressure_shear_fit(rows_z, h)
            out[5, c, q] = _sk_phi_f(h)


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_cell(H):
    """The cell of ``H`` in :func:`skirt_fit_table` and ``u`` in it; cell -1 off it."""
    t = (H - _SK_FIT_H0) * _SK_FIT_FINE
    if not t >= 0.0:
        return -1, 0.0
    if t < _SK_FIT_N_FINE:
        k = int(t)
        return k, t - k
    t = _SK_FIT_N_FINE + (H - _SK_FIT_H1) * _SK_FIT_COARSE
    if t < _SK_FIT_N:
        k = int(t)
        return k, t - k
    return -1, 0.0


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_tab(fits, f, k, u):
    """Fit ``f`` of :data:`SKIRT_FITS` in cell ``k`` at ``u`` (:func:`_sk_cell`); NaN
    off the table and on a kink, where the caller evaluates the fit itself."""
    if k < 0:
        return np.nan
    return fits[f, k, 0] + u * (fits[f, k, 1] + u * (fits[f, k, 2] + u * fits[f, k, 3]))


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_fit_exact(f, rows_x, rows_z, H):
    """Fit ``f`` of :data:`SKIRT_FITS` at ``H`` evaluated as it is."""
    if f == 0:
        return _sk_pressure_fit(rows_x, H)
    if f == 1:
        return _sk_pressure_fit(rows_z, H)
    if f == 2:
        return _sk_shear_flow_fit(rows_z, H)
    if f == 3:
        return _sk_shear_stress_fit(rows_z, H)
    if f == 4:
        return _sk_pressure_shear_fit(rows_z, H)
    return _sk_phi_f(H)


@njit(cache=True, nogil=True, error_model="numpy")
def skirt_factors(H, rows_x, rows_z, share1, share2, table, out):
    """Every Patir-Cheng and Greenwood-Tripp factor of the skirt at the film ratios
    ``H`` (1-D), into ``out`` (10, n): phi_x, phi_z, phi_s (surface 1 of share
    ``share1`` moving), Phi_fs blended with the shares, phi_fp, phi_f, h_T/sigma,
    dh_T/dh, F_5/2, F_3/2. The fits at ``max(H, 0.5)``, the rest at ``H``."""
    for k in range(H.size):
        h = H[k]
        hc = max(h, 0.5)
        out[0, k] = _sk_pressure_fit(rows_x, hc)
        out[1, k] = _sk_pressure_fit(rows_z, hc)
        a = _sk_shear_flow_fit(rows_z, hc)
        out[2, k] = share1 * a - share2 * a
        a = _sk_shear_stress_fit(rows_z, hc)
        out[3, k] = share1 * a - share2 * a
        out[4, k] = _sk_pressure_shear_fit(rows_z, hc)
        out[5, k] = _sk_phi_f(h)
        out[6, k] = _sk_expected_gap(h)
        out[7, k] = 0.5 * math.erfc(-h / math.sqrt(2.0))
        out[8, k] = _sk_gt(table, 0, h)
        out[9, k] = _sk_gt(table, 1, h)


def skirt_factors_ref(H, rows_x, rows_z, share1, share2, table, out):
    """Reference of :func:`skirt_factors`: the numpy fits on the same rows, the
    mean gap and Greenwood-Tripp integrals from solver.lubrication.roughness."""

    hc = np.maximum(H, 0.5)

    def blend(rows, fit):
        acc = np.zeros_like(hc)
        for r in rows:
            acc = acc + r[0] * fit(r)
        return acc

    def pressure(r):
        phi = 1.0 - r[2] * np.exp(-r[3] * hc) if r[1] == 0.0 else 1.0 + r[2] * hc ** (-r[3])
        return np.maximum(phi, 0.0)

    def shear_flow(r):
        lo = np.minimum(hc, 5.0)
        low = r[4] * lo ** r[5] * np.exp(-r[6] * lo + r[7] * lo * lo)
        return np.where(hc <= 5.0, low, r[8] * np.exp(-0.25 * hc))

    def shear_stress(r):
        lo = np.minimum(hc, 7.0)
        return np.where(hc <= 7.0, r[9] * lo ** r[10] * np.exp(-r[11] * lo + r[12] * lo * lo), 0.0)

    out[0] = blend(rows_x, pressure)
    out[1] = blend(rows_z, pressure)
    a = blend(rows_z, shear_flow)
    out[2] = share1 * a - share2 * a
    a = blend(rows_z, shear_stress)
    out[3] = share1 * a - share2 * a
    out[4] = blend(rows_z, lambda r: np.maximum(1.0 - r[13] * np.exp(-r[14] * hc), 0.0))
    out[5] = rough.phi_f(H)
    out[6] = rough.expected_gap(H)
    out[7] = rough.expected_gap_slope(H)
    out[8] = rough.greenwood_tripp(2.5, H)
    out[9] = rough.greenwood_tripp(1.5, H)


@njit(cache=True, nogil=True, error_model="numpy")
def skirt_film(
    h0, dh0, dh1, e, v, speed, sig, vis, oil, share1, share2, rows_x, rows_z, table, fits,
    kpc, h_floor, h_contact, dx, dz, wx, wz, p_start,
    h, H, ht, slope, fill, dhdt, pc, hx, hz, cond_x, cond_z, content, eta_z, st, eta_x,
):  # fmt: skip
    """The film of one land at eccentricities ``e``, rates ``v`` and the liner's speed
    ``speed`` (docs/model.md §Skirt gap, the assembly of ``solver.skirt``), in place.

    Nodes: gap ``h = h0 + e_t dh0 + e_b dh1``, ``H = h/sigma``; below ``h_contact``
    the mean gap ``h_T``, its slope and the asperity pressure ``kpc F_5/2(H)``
    (above: ``h``, 1, 0); the fill ``min(1, 2 h_oil / h_T)`` (``oil < 0``:
    flooded); ``dhdt = v_t dh0 + v_b dh1``. Flow factors at ``max(H, h_floor)``, from
    their table ``fits`` (:func:`skirt_fit_table` of ``rows_x``, ``rows_z``).
    Faces: ``cond = phi h^3/(12 eta)`` and the content ``fill (h_T + sigma phi_s)``
    on the floored gap, ``eta`` the oil ``vis = (eta0, eta_inf, rate_c, m, thin)`` at
    the Couette rate ``|speed|/h`` of the face's two nodes, averaged (:func:`oil_cross`
    once a node; ``thin = 0``: ``eta0``), kept on the faces as ``eta_x``, ``eta_z``
    (``eta_z`` for :func:`skirt_forces`);
    ``thin = 2``: the Cross law's face viscosities already in ``eta_x``, ``eta_z``
    are taken as they are (a step's later film solves reuse its first one's).
    ``st`` (7, nx, nz): the couplings ``a_x-, a_x+, a_z-, a_z+``, ``1/aP``, the right
    side and the start ``p_start`` of :func:`skirt_psor`, every edge node prescribed
    at 0 (couplings 0, ``1/aP = 1``).
    """
    nx, nz = h0.shape
    sq2 = math.sqrt(2.0)
    same = rows_x.shape == rows_z.shape and np.all(rows_x == rows_z)  # gamma = 1
    phx = np.empty((nx, nz))
    phz = np.empty((nx, nz))
    cc = np.empty((nx, nz))
    sq = np.empty((nx, nz))
    hf = np.empty((nx, nz))
    for i in range(nx):
        for j in range(nz):
            hh = h0[i, j] + e[0] * dh0[i, j] + e[1] * dh1[i, j]
            r = hh / sig
            h[i, j] = hh
            H[i, j] = r
            if r < h_contact:
                ht[i, j] = sig * _sk_expected_gap(r)
                slope[i, j] = 0.5 * math.erfc(-r / sq2)
                pc[i, j] = kpc * _sk_gt(table, 0, r)
            else:
                ht[i, j] = hh
                slope[i, j] = 1.0
                pc[i, j] = 0.0
            rf = max(r, h_floor)
            hf[i, j] = sig * rf
            k, u = _sk_cell(rf)  # the fits from their table (skirt_fit_table)
            a = _sk_tab(fits, 1, k, u)
            phz[i, j] = a if a == a else _sk_fit_exact(1, rows_x, rows_z, rf)
            if same:
                phx[i, j] = phz[i, j]
            else:
                a = _sk_tab(fits, 0, k, u)
                phx[i, j] = a if a == a else _sk_fit_exact(0, rows_x, rows_z, rf)
            a = _sk_tab(fits, 2, k, u)
            if not a == a:
                a = _sk_fit_exact(2, rows_x, rows_z, rf)
            phs = share1 * a - share2 * a
            f = 1.0
            if oil >= 0.0:
                f = min(1.0, 2.0 * oil / max(ht[i, j], 1e-3 * sig))
            fill[i, j] = f
            d = v[0] * dh0[i, j] + v[1] * dh1[i, j]
            dhdt[i, j] = d
            cc[i, j] = f * (ht[i, j] + sig * phs)
            sq[i, j] = f * slope[i, j] * d
    eta0, einf, rc, m, thin = vis[0], vis[1], vis[2], vis[3], vis[4] > 0.0
    reuse = vis[4] > 1.5
    u = abs(speed)
    c12 = 12.0 * eta0
    if thin and not reuse:  # the law at each node's rate, each face the mean of its two
        en = np.empty((nx, nz))
        for i in range(nx):
            for j in range(nz):
                en[i, j] = oil_cross(eta0, einf, u / hf[i, j], rc, m)
        for i in range(nx - 1):
            for j in range(nz):
                eta_x[i, j] = 0.5 * (en[i + 1, j] + en[i, j])
        for i in range(nx):
            for j in range(nz - 1):
                eta_z[i, j] = 0.5 * (en[i, j + 1] + en[i, j])
    for i in range(nx - 1):
        for j in range(nz):
            a = 0.5 * (hf[i + 1, j] + hf[i, j])
            hx[i, j] = a
            if thin:
                c12 = 12.0 * eta_x[i, j]
            else:
                eta_x[i, j] = eta0
            cond_x[i, j] = 0.5 * (phx[i + 1, j] + phx[i, j]) * (a * a * a) / c12
    for i in range(nx):
        for j in range(nz - 1):
            a = 0.5 * (hf[i, j + 1] + hf[i, j])
            hz[i, j] = a
            eta = eta0
            if thin:
                eta = eta_z[i, j]
                c12 = 12.0 * eta
            eta_z[i, j] = eta
            cond_z[i, j] = 0.5 * (phz[i, j + 1] + phz[i, j]) * (a * a * a) / c12
            content[i, j] = 0.5 * (cc[i, j + 1] + cc[i, j])
    st[:] = 0.0
    for i in range(nx):
        for j in range(nz):
            if 1 <= i < nx - 1 and 1 <= j < nz - 1:
                axm = cond_x[i - 1, j] * wz[j] / dx[i - 1]
                axp = cond_x[i, j] * wz[j] / dx[i]
                azm = cond_z[i, j - 1] * wx[i] / dz[j - 1]
                azp = cond_z[i, j] * wx[i] / dz[j]
                fe = 0.5 * speed * content[i, j] * wx[i]
                fw = 0.5 * speed * content[i, j - 1] * wx[i]
                st[0, i, j] = axm
                st[1, i, j] = axp
                st[2, i, j] = azm
                st[3, i, j] = azp
                st[4, i, j] = 1.0 / (axm + axp + azm + azp)
                st[5, i, j] = -(fe - fw) - sq[i, j] * (wx[i] * wz[j])
                st[6, i, j] = max(p_start[i, j], 0.0)
            else:
                st[4, i, j] = 1.0


def _face_eta_ref(vis, speed, gap):
    """The skirt film's viscosity on faces of gap ``gap`` (numpy, the oil's own Cross
    law): ``vis = (eta0, eta_inf, rate_c, m, thin)`` at ``|speed|/gap``."""

    eta0, einf, rc, m, thin = vis
    if thin <= 0.0:
        return np.full(np.shape(gap), eta0)
    return cross(eta0, einf, abs(speed) / gap, rc, m)


def skirt_film_ref(
    h0, dh0, dh1, e, v, speed, sig, vis, oil, share1, share2, rows_x, rows_z, table, fits,
    kpc, h_floor, h_contact, dx, dz, wx, wz, p_start,
    h, H, ht, slope, fill, dhdt, pc, hx, hz, cond_x, cond_z, content, eta_z, st, eta_x,
):  # fmt: skip
    """Reference of :func:`skirt_film`: the numpy assembly of ``solver.skirt`` with
    the factors of :func:`skirt_factors_ref`, the stencil of
    ``solver.lubrication.reynolds`` (``_stencil_2d``, ``_psor_fields``)."""

    h[:] = h0 + e[0] * dh0 + e[1] * dh1
    H[:] = h / sig
    near = H < h_contact
    fac = np.empty((10, H.size))
    skirt_factors_ref(H.ravel(), rows_x, rows_z, share1, share2, table, fac)
    fac = fac.reshape(10, *H.shape)
    ht[:] = np.where(near, sig * fac[6], h)
    slope[:] = np.where(near, fac[7], 1.0)
    pc[:] = np.where(near, kpc * fac[8], 0.0)
    Hf = np.maximum(H, h_floor)
    ff = np.empty((10, H.size))
    skirt_factors_ref(Hf.ravel(), rows_x, rows_z, share1, share2, table, ff)
    phx, phz, phs = (a.reshape(H.shape) for a in ff[:3])
    hf = sig * Hf
    fill[:] = 1.0 if oil < 0.0 else np.minimum(1.0, 2.0 * oil / np.maximum(ht, 1e-3 * sig))
    dhdt[:] = v[0] * dh0 + v[1] * dh1
    hx[:] = 0.5 * (hf[1:] + hf[:-1])
    hz[:] = 0.5 * (hf[:, 1:] + hf[:, :-1])
    if vis[4] > 1.5:  # the face viscosities given
        ex = eta_x.copy()
    elif vis[4] > 0.0:  # the law at the nodes, the faces their means
        en = _face_eta_ref(vis, speed, hf)
        ex = 0.5 * (en[1:] + en[:-1])
        eta_z[:] = 0.5 * (en[:, 1:] + en[:, :-1])
        eta_x[:] = ex
    else:
        ex = _face_eta_ref(vis, speed, hx)
        eta_z[:] = _face_eta_ref(vis, speed, hz)
        eta_x[:] = ex
    cond_x[:] = 0.5 * (phx[1:] + phx[:-1]) * hx**3 / (12.0 * ex)
    cond_z[:] = 0.5 * (phz[:, 1:] + phz[:, :-1]) * hz**3 / (12.0 * eta_z)
    c = fill * (ht + sig * phs)
    content[:] = 0.5 * (c[:, 1:] + c[:, :-1])
    x = np.concatenate([[0.0], np.cumsum(dx)])
    z = np.concatenate([[0.0], np.cumsum(dz)])
    grid = rey.Grid2D(rey.Grid1D(x), rey.Grid1D(z))
    pb = rey.Reynolds2D(grid, cond_x, cond_z, content, speed, fill * slope * dhdt)
    mask = pb.prescribed()[0]
    fields = rey._psor_fields(rey._stencil_2d(pb), mask, np.zeros(H.shape), p_start)
    for k, a in enumerate(fields):
        st[k] = a


@njit(cache=True, nogil=True, fastmath=True, error_model="numpy")
def _sk_sweep(p, axm, axp, azm, azp, iap, b, omega, measure):
    """One red-black projected SOR sweep over the interior nodes (colour
    ``(i + j) % 2``, 0 first, as :func:`_rb_sweep`); with ``measure`` also the 2-norm
    and max-norm of the update and the max of ``p``."""
    nx, nz = p.shape
    ss = 0.0
    dmax = 0.0
    pmax = 0.0
    for c in range(2):
        for i in range(1, nx - 1):
            for j in range(1 + (i + 1 + c) % 2, nz - 1, 2):
                t = b[i, j] + axm[i, j] * p[i - 1, j] + axp[i, j] * p[i + 1, j]
                t += azm[i, j] * p[i, j - 1] + azp[i, j] * p[i, j + 1]
                v = max(p[i, j] + omega * (t * iap[i, j] - p[i, j]), 0.0)
                if measure:
                    d = v - p[i, j]
                    ss += d * d
                    dmax = max(dmax, abs(d))
                    pmax = max(pmax, v)
                p[i, j] = v
    return math.sqrt(ss), dmax, pmax


@njit(cache=True, nogil=True, error_model="numpy")
def skirt_psor(p, axm, axp, azm, azp, iap, b, omega, rtol, atol, max_sweeps, check_every):
    """:func:`psor_rb` with a fixed factor on the plain layout, every edge node
    prescribed (its value in ``p`` is kept): ``M p = b, p >= 0`` in place. Returns
    ``(sweeps, omega, estimated_error_over_pmax, status)`` as :func:`psor_rb`."""
    hist_prev = -1.0
    hist_curr = -1.0
    last_rel = 0.0
    for it in range(max_sweeps):
        measure = (it + 1) % check_every == 0
        d2, dmax, pmax = _sk_sweep(p, axm, axp, azm, azp, iap, b, omega, measure)
        if not measure:
            continue
        if not math.isfinite(d2):
            return it + 1, omega, last_rel, SINGULAR
        hist_prev = hist_curr
        hist_curr = d2
        done, rel = psor_converged(hist_prev, hist_curr, dmax, pmax, rtol, atol, check_every)
        if rel >= 0.0:
            last_rel = rel
        if done:
            return it + 1, omega, last_rel, OK
    return max_sweeps, omega, last_rel, MAX_ITER


def skirt_psor_ref(p, axm, axp, azm, azp, iap, b, omega, rtol, atol, max_sweeps, check_every):
    """Reference of :func:`skirt_psor`: :func:`psor_rb_ref` (plain layout) without
    adaptation."""
    return psor_rb_ref(p, axm, axp, azm, azp, iap, b, omega, False, rtol, atol, max_sweeps,
                       check_every)  # fmt: skip


# The mass-conserving skirt film (Elrod-Adams / JFO complementarity, solved as Ausas,
# Jai & Buscaglia 2009 do for transient lubrication): besides the pressure a film
# fraction ``theta`` per node, carried from step to step. A node is either full
# (``p >= 0, theta = 1``) or partly filled (``p = 0, theta <= 1``); the Couette flux
# of a z-face carries ``U/2 C theta`` of its upwind node, or with ``limited`` van
# Albada's face fraction (``C`` the full film's face content ``h_T + sigma phi_s``, so
# a full film is the central scheme of ``skirt_film`` either way), the storage is
# ``theta h_T`` in backward Euler. The liner brings the film ``h_in`` of each column
# to the leading edge, ``U h_in``: the inlet face takes at most its full content,
# ``min(C, 2 h_in)``.
SKIRT_FLOWS = 5
"""Rows of the per-column flows of :func:`skirt_mc_solve`: Couette inflow through the
inlet face, pressure backflow out through it, outflow through the trailing face,
leakage through the two side faces, and the rate of change of the column's stored
oil, each per unit time [m^3/s]."""


SKIRT_LIMITER_EPS2 = 1e-6
"""``eps^2`` of :func:`_sk_van_albada`: differences of the fraction below about 1e-3
are taken centrally rather than limited [-]."""


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_van_albada(d_up, d_down):
    """Van Albada's limited slope, in two parts: ``s = a d_up + b`` with ``a = (d_down^2
    + eps^2)/D``, ``b = (d_up^2 + eps^2) d_down/D``, ``D = d_up^2 + d_down^2 + 2 eps^2``
    (van Albada, van Leer & Roberts 1982), of a face's upwind and downwind differences
    of the fraction; the face carries ``theta_up + s/2``. Second order where the
    fraction is smooth (``s = d`` for equal differences), zero for equal and opposite
    ones, and smooth in both (the motion's Newton iteration sees no kink, where a
    switching limiter's made it stall on coarse grids). Returns ``(a, b)``."""
    den = d_up * d_up + d_down * d_down + 2.0 * SKIRT_LIMITER_EPS2
    return (d_down * d_down + SKIRT_LIMITER_EPS2) / den, (
        d_up * d_up + SKIRT_LIMITER_EPS2
    ) * d_down / den


@njit(cache=True, nogil=True, fastmath=True, error_model="numpy")
def _sk_mc_sweep(p, th, axm, axp, azm, azp, iap, content, ht, th_old, ht_old, inv_dt,
                 speed, c_in, wx, wz, omega, theta_only, limited):  # fmt: skip
    """One Gauss-Seidel sweep of the mass-conserving film, along the liner's motion
    (upwind first, so a partly filled zone is transported in one sweep), over-relaxed
    on the full nodes. Node ``(i, j)``: ``aP p - nb + cown theta - cin + store (theta
    h_T - theta_old h_T,old) = 0`` with ``nb`` the neighbours' pressure coupling,
    ``cown theta`` its Couette outflow, ``cin`` the upwind Couette inflow and
    ``store`` its area over ``dt``; full (``theta = 1``) where that gives ``p > 0``,
    else ``p = 0`` and ``theta`` from it (at most 1). With ``theta_only`` the
    pressures stay and only the partly filled nodes' fractions are brought to their
    equations. With ``limited`` each interior face carries van Albada's limited face
    fraction (:func:`_sk_van_albada`) instead of its upwind node's, taken from the
    present fractions with the part in the node's own upwind difference kept in its
    equation: that stays linear with a positive diagonal, and the fixed point is the
    limited scheme's. Returns the largest pressure and fraction updates and the
    largest pressure."""
    nx, nz = p.shape
    u2 = 0.5 * speed
    dmax = 0.0
    tmax = 0.0
    pmax = 0.0
    for i in range(1, nx - 1):
        w = wx[i]
        for jj in range(1, nz - 1):
            j = jj if speed >= 0.0 else nz - 1 - jj
            nb = axm[i, j] * p[i - 1, j] + axp[i, j] * p[i + 1, j]
            nb += azm[i, j] * p[i, j - 1] + azp[i, j] * p[i, j + 1]
            if u2 > 0.0:
                cown = u2 * content[i, j] * w
                cin = u2 * (content[i, j - 1] * th[i, j - 1] if j > 1 else c_in[i]) * w
            elif u2 < 0.0:
                cown = -u2 * content[i, j - 1] * w
                cin = -u2 * (content[i, j] * th[i, j + 1] if j < nz - 2 else c_in[i]) * w
            else:
                cown = 0.0
                cin = 0.0
            if limited and u2 != 0.0:
                # the interior faces; the inlet face carries the liner's film, the
                # trailing face its upwind node's (the edge node's fraction is a copy),
                # and the inlet edge's fraction is the liner's fill
                uw = abs(u2) * w
                if u2 > 0.0:
                    jm, jmm, jp, c_out, c_up = j - 1, j - 2, j + 1, content[i, j], content[i, j - 1]
                    has_out, has_in = j <= nz - 3, j >= 2
                else:
                    jm, jmm, jp, c_out, c_up = j + 1, j + 2, j - 1, content[i, j - 1], content[i, j]
                    has_out, has_in = j >= 2, j <= nz - 3
                if has_out:  # out: theta_j + (a (theta_j - theta_jm) + b)/2
                    sa, sb = _sk_van_albada(th[i, j] - th[i, jm], th[i, jp] - th[i, j])
                    k = 0.5 * uw * c_out * sa
                    cown += k
                    cin += k * th[i, jm] - 0.5 * uw * c_out * sb
                if has_in:  # in: theta_jm + s/2
                    d_up = th[i, jm] - th[i, jmm]
                    sa, sb = _sk_van_albada(d_up, th[i, j] - th[i, jm])
                    cin += 0.5 * uw * c_up * (sa * d_up + sb)
            store = w * wz[j] * inv_dt
            old_store = store * th_old[i, j] * ht_old[i, j]
            denom = cown + store * ht[i, j]
            if theta_only:
                if p[i, j] > 0.0:
                    continue
                t = min(max((nb + cin + old_store) / denom, 0.0), 1.0)
                tmax = max(tmax, abs(t - th[i, j]))
                th[i, j] = t
                continue
            pstar = (nb - cown + cin - store * ht[i, j] + old_store) * iap[i, j]
            # over-relaxed only where the node was full: a node coming out of the
            # partly filled zone takes its Gauss-Seidel value (an over-relaxed one
            # flips it back and forth across the boundary)
            pn = p[i, j] + omega * (pstar - p[i, j]) if p[i, j] > 0.0 else pstar
            if pn > 0.0:
                t = 1.0
            else:
                pn = 0.0
                # at least 0: a no-op on upwind faces (every term is >= 0); were the
                # limited faces' outflow ever to exceed what a node holds, the clamp
                # would show in the column's books (skirt_mc_flows), not pass unseen
                t = min(max((nb + cin + old_store) / denom, 0.0), 1.0)
            dmax = max(dmax, abs(pn - p[i, j]))
            tmax = max(tmax, abs(t - th[i, j]))
            pmax = max(pmax, pn)
            p[i, j] = pn
            th[i, j] = t
    return dmax, tmax, pmax


@njit(cache=True, nogil=True, error_model="numpy")
def skirt_mc_flows(p, th, axm, axp, azm, azp, content, ht, th_old, ht_old, inv_dt, speed, c_in,
                   wx, wz, flows):  # fmt: skip
    """The flows of each interior column at the solved state into ``flows``
    (:data:`SKIRT_FLOWS`, nx): inflow, backflow, outflow, side leakage, storage rate
    [m^3/s]; their balance ``in - back - out - side - storage`` is the column's
    residual."""
    nx, nz = p.shape
    u2 = 0.5 * speed
    flows[:] = 0.0
    j_in, j_first, j_last, j_out = (0, 1, nz - 2, nz - 1) if speed >= 0.0 else (
        nz - 1, nz - 2, 1, 0)  # fmt: skip
    for i in range(1, nx - 1):
        f_in = abs(u2) * c_in[i] * wx[i]
        # pressure flow out through the inlet face, and through the trailing face
        a_in = azm[i, j_first] if speed >= 0.0 else azp[i, j_first]
        a_out = azp[i, j_last] if speed >= 0.0 else azm[i, j_last]
        back = a_in * (p[i, j_first] - p[i, j_in])
        out = a_out * (p[i, j_last] - p[i, j_out])
        if speed > 0.0:
            out += u2 * content[i, j_last] * th[i, j_last] * wx[i]
        elif speed < 0.0:
            out += -u2 * content[i, j_last - 1] * th[i, j_last] * wx[i]
        else:
            f_in = 0.0
        side = 0.0
        if i == 1:
            for j in range(1, nz - 1):
                side += axm[1, j] * (p[1, j] - p[0, j])
        if i == nx - 2:
            for j in range(1, nz - 1):
                side += axp[nx - 2, j] * (p[nx - 2, j] - p[nx - 1, j])
        store = 0.0
        for j in range(1, nz - 1):
            store += wx[i] * wz[j] * inv_dt * (th[i, j] * ht[i, j] - th_old[i, j] * ht_old[i, j])
        flows[0, i] = f_in
        flows[1, i] = back
        flows[2, i] = out
        flows[3, i] = side
        flows[4, i] = store


@njit(cache=True, nogil=True, error_model="numpy")
def skirt_mc_solve(p, th, axm, axp, azm, azp, iap, content, ht, th_old, ht_old, inv_dt,
                   speed, h_in, wx, wz, omega, rtol, theta_tol, max_sweeps, check_every,
                   flows, limited):  # fmt: skip
    """The mass-conserving film of one land in place (``p``, ``th`` hold the start):
    couplings and ``1/aP`` of :func:`skirt_film` (its edges prescribed, ``p = 0``),
    the full film's z-face content ``content``, the mean gap ``ht`` now and
    ``ht_old``, ``th_old`` at the last step, ``1/dt``, the liner speed ``speed`` and
    the liner's film ``h_in`` ahead of each column's leading edge. Sweeps
    (:func:`_sk_mc_sweep`) until the pressure error estimated as
    :func:`psor_converged` is at most ``rtol`` of the peak and the fractions move by
    at most ``theta_tol``; then one fraction-only sweep, and the flows
    (:func:`skirt_mc_flows`). Returns ``(sweeps, estimated_error_over_pmax, status)``.
    """
    nx, nz = p.shape
    c_in = np.zeros(nx)
    j_in = 0 if speed >= 0.0 else nz - 2  # the inlet face
    j_edge = 0 if speed >= 0.0 else nz - 1
    for i in range(nx):
        c_in[i] = min(content[i, j_in], 2.0 * max(h_in[i], 0.0))
        th[i, j_edge] = c_in[i] / content[i, j_in]
        p[i, 0] = p[i, nz - 1] = 0.0
    for j in range(nz):
        p[0, j] = p[nx - 1, j] = 0.0
    hist_prev = -1.0
    hist_curr = -1.0
    last_rel = 0.0
    status = MAX_ITER
    sweeps = max_sweeps
    for it in range(max_sweeps):
        dmax, tmax, pmax = _sk_mc_sweep(
            p, th, axm, axp, azm, azp, iap, content, ht, th_old, ht_old, inv_dt, speed,
            c_in, wx, wz, omega, False, limited,
        )  # fmt: skip
        if not (math.isfinite(dmax) and math.isfinite(tmax)):
            return it + 1, last_rel, SINGULAR
        if (it + 1) % check_every != 0:
            continue
        hist_prev = hist_curr
        hist_curr = dmax
        done, rel = psor_converged(hist_prev, hist_curr, dmax, pmax, rtol, 0.0, check_every)
        if rel >= 0.0:
            last_rel = rel
        if done and tmax <= theta_tol:
            status = OK
            sweeps = it + 1
            break
    _sk_mc_sweep(p, th, axm, axp, azm, azp, iap, content, ht, th_old, ht_old, inv_dt, speed,
                 c_in, wx, wz, omega, True, limited)  # fmt: skip
    for i in range(nx):  # the edges: the trailing one carries its upwind neighbour's fill
        th[i, nz - 1 - j_edge] = th[i, nz - 2 if j_edge == 0 else 1]
    for j in range(nz):
        th[0, j] = th[1, j]
        th[nx - 1, j] = th[nx - 2, j]
    skirt_mc_flows(p, th, axm, axp, azm, azp, content, ht, th_old, ht_old, inv_dt, speed, c_in,
                   wx, wz, flows)  # fmt: skip
    return sweeps, last_rel, status


def skirt_mc_solve_ref(p, th, axm, axp, azm, azp, iap, content, ht, th_old, ht_old, inv_dt,
                       speed, h_in, wx, wz, omega, rtol, theta_tol, max_sweeps, check_every,
                       flows, limited):  # fmt: skip
    """Reference of :func:`skirt_mc_solve`: the same complementarity, solved by a plain
    projected Gauss-Seidel in Python on the residual written flux by flux (no shared
    node helper), to a fixed tight tolerance; the limited face fraction written out
    as van Albada's slope in one piece."""
    nx, nz = p.shape
    u2 = 0.5 * speed
    j_in = 0 if speed >= 0.0 else nz - 2
    j_edge = 0 if speed >= 0.0 else nz - 1
    c_in = np.minimum(content[:, j_in], 2.0 * np.maximum(h_in, 0.0))
    th[:, j_edge] = c_in / content[:, j_in]
    p[:, 0] = p[:, -1] = p[0, :] = p[-1, :] = 0.0
    order = range(1, nz - 1) if speed >= 0.0 else range(nz - 2, 0, -1)

    def face_flux(i, jf):  # Couette flux through z-face jf (between jf and jf+1), +z
        if u2 == 0.0:
            return 0.0
        if jf == j_in:
            return u2 * c_in[i] * wx[i]
        up = jf if speed > 0.0 else jf + 1
        return u2 * content[i, jf] * th[i, up] * wx[i]

    def face_step(i, jf):  # the limited face fraction's step from its upwind node's
        if not limited or u2 == 0.0:
            return 0.0
        up, upup, down = (jf, jf - 1, jf + 1) if speed > 0.0 else (jf + 1, jf + 2, jf)
        if min(up, down) < 1 or max(up, down) > nz - 2:  # the inlet and trailing faces
            return 0.0
        d_up, d_down = th[i, up] - th[i, upup], th[i, down] - th[i, up]
        eps2 = SKIRT_LIMITER_EPS2
        slope = (d_up * (d_down**2 + eps2) + d_down * (d_up**2 + eps2)) / (
            d_up**2 + d_down**2 + 2.0 * eps2
        )
        return 0.5 * slope

    def corrections(i, j):  # the limited part of the node's net outflow, held
        return u2 * wx[i] * (content[i, j] * face_step(i, j)
                             - content[i, j - 1] * face_step(i, j - 1))  # fmt: skip

    sweeps = 0
    while sweeps < max_sweeps:
        sweeps += 1
        change = 0.0
        for i in range(1, nx - 1):
            for j in order:
                a = wx[i] * wz[j] * inv_dt
                nb = (axm[i, j] * p[i - 1, j] + axp[i, j] * p[i + 1, j]
                      + azm[i, j] * p[i, j - 1] + azp[i, j] * p[i, j + 1])  # fmt: skip
                keep = th[i, j]
                corr = corrections(i, j)
                th[i, j] = 1.0
                net = face_flux(i, j) - face_flux(i, j - 1) + corr  # outflow, theta = 1
                pstar = (nb - net - a * (ht[i, j] - th_old[i, j] * ht_old[i, j])) * iap[i, j]
                if pstar > 0.0:
                    change = max(change, abs(pstar - p[i, j]) / max(abs(pstar), 1e-300))
                    p[i, j] = pstar
                    continue
                p[i, j] = 0.0
                th[i, j] = 0.0
                c0 = face_flux(i, j) - face_flux(i, j - 1)  # the flows with theta = 0
                th[i, j] = 1.0
                c1 = face_flux(i, j) - face_flux(i, j - 1) - c0
                t = (nb - c0 - corr + a * th_old[i, j] * ht_old[i, j]) / (c1 + a * ht[i, j])
                th[i, j] = min(max(t, 0.0), 1.0)
                change = max(change, abs(th[i, j] - keep))
        if change < 1e-13:
            break
    th[:, nz - 1 - j_edge] = th[:, nz - 2 if j_edge == 0 else 1]
    th[0, :], th[-1, :] = th[1, :], th[-2, :]
    skirt_mc_flows(p, th, axm, axp, azm, azp, content, ht, th_old, ht_old, inv_dt, speed, c_in,
                   wx, wz, flows)  # fmt: skip
    return sweeps, 0.0, OK


@njit(cache=True, nogil=True, error_model="numpy")
def skirt_forces(
    p, h, H, hz, fill, pc, piston_speed, sig, eta_z, flooded, share1, share2, rows_z, fits,
    h_fs, mu, side, cos, arm, farm, dz, wx, wz, couette, poiseuille, dp,
):  # fmt: skip
    """Film integrals of one land at the pressure ``p``: the shear on the skirt per
    z-face (docs/model.md §Average Reynolds equation)
    ``couette = -eta dY/dt/h (phi_f + phi_fs) dz wx`` (times the face fill when
    starved; ``phi_fs`` only below ``h_fs``, shares of the skirt first; ``eta_z`` the
    face's oil (its nodes' Cross law at ``|dY/dt|/h``) as :func:`skirt_film` left it) and
    ``poiseuille = -phi_fp h/2 wx`` times ``dp``, on the floored face gap ``hz``;
    boundary friction ``-mu sign(dY/dt) P_c dA``. Returns (hydro force, hydro
    moment, contact force, contact moment, friction, friction moment, hydro
    friction, least gap) with the signs of ``solver.skirt.LandForces``."""
    nx, nz = h.shape
    sgn = 0.0
    if piston_speed > 0.0:
        sgn = 1.0
    elif piston_speed < 0.0:
        sgn = -1.0
    fh = mh = fc = mc = ffh = fmh = fb = fmb = 0.0
    hmin = np.inf
    for i in range(nx):
        for j in range(nz):
            a = wx[i] * wz[j]
            pw = p[i, j] * (cos[i] * a)
            cw = pc[i, j] * (cos[i] * a)
            fh += pw
            mh += pw * arm[j]
            fc += cw
            mc += cw * arm[j]
            b = -mu * sgn * pc[i, j] * a
            fb += b
            fmb += farm[i] * b
            hmin = min(hmin, h[i, j])
        for j in range(nz - 1):
            hzz = hz[i, j]
            r = hzz / sig
            rc = max(r, 0.5)
            k, u = _sk_cell(rc)  # the fits from their table (skirt_fit_table)
            fs = 0.0
            if r < h_fs:
                a = _sk_tab(fits, 3, k, u)
                if not a == a:
                    a = _sk_fit_exact(3, rows_z, rows_z, rc)
                fs = share1 * a - share2 * a
            phf = _sk_tab(fits, 5, k, u) if r >= 0.5 else np.nan
            if not phf == phf:
                phf = _sk_phi_f(r)
            cou = -eta_z[i, j] * piston_speed / hzz * (phf + fs) * dz[j] * wx[i]
            if not flooded:
                cou = cou * 0.5 * (fill[i, j + 1] + fill[i, j])
            a = _sk_tab(fits, 4, k, u)
            if not a == a:
                a = _sk_fit_exact(4, rows_z, rows_z, rc)
            poi = -a * 0.5 * hzz * wx[i]
            d = p[i, j + 1] - p[i, j]
            couette[i, j] = cou
            poiseuille[i, j] = poi
            dp[i, j] = d
            s = cou + poi * d
            ffh += s
            fmh += farm[i] * s
    return side * fh, -side * mh, side * fc, -side * mc, ffh + fb, fmh + fmb, ffh, hmin


def skirt_forces_ref(
    p, h, H, hz, fill, pc, piston_speed, sig, eta_z, flooded, share1, share2, rows_z, fits,
    h_fs, mu, side, cos, arm, farm, dz, wx, wz, couette, poiseuille, dp,
):  # fmt: skip
    """Reference of :func:`skirt_forces`: the numpy integrals of ``solver.skirt``."""
    Hz = hz / sig
    fac = np.empty((10, Hz.size))
    skirt_factors_ref(Hz.ravel(), np.zeros((0, SKIRT_ROW)), rows_z, share1, share2, None, fac)
    phfs, phfp, phf = (a.reshape(Hz.shape) for a in fac[3:6])
    phfs = np.where(Hz < h_fs, phfs, 0.0)
    couette[:] = -eta_z * piston_speed / hz * (phf + phfs) * dz[None, :] * wx[:, None]
    if not flooded:
        couette[:] = couette * 0.5 * (fill[:, 1:] + fill[:, :-1])
    poiseuille[:] = -phfp * 0.5 * hz * wx[:, None]
    dp[:] = np.diff(p, axis=1)
    shear = couette + poiseuille * dp
    area = np.outer(wx, wz)
    wcos = cos[:, None] * area
    boundary = -mu * float(np.sign(piston_speed)) * pc * area
    pw, cw = p * wcos, pc * wcos
    ffh = float(np.sum(shear))
    return (
        side * float(np.sum(pw)),
        -side * float(np.sum(pw * arm[None, :])),
        side * float(np.sum(cw)),
        -side * float(np.sum(cw * arm[None, :])),
        ffh + float(np.sum(boundary)),
        float(np.sum(farm[:, None] * shear) + np.sum(farm[:, None] * boundary)),
        ffh,
        float(h.min()),
    )


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_band_cholesky(band, m, live):
    """In-place Cholesky of an SPD band matrix, rows ``band[r, t] = A[r, r - m + t]``
    (lower band, ``t = m`` the diagonal). Returns False on a non-positive pivot.

    A row that is not ``live`` is the identity's, and no live row couples to it: its
    row and column of the factor are the identity's too (every product into them has
    a zero factor), so they are skipped (the cavitated nodes, about half a land)."""
    n = band.shape[0]
    for r in range(n):
        if not live[r]:
            continue
        c0 = max(0, r - m)
        for c in range(c0, r + 1):
            if not live[c]:
                continue
            s = band[r, c - r + m]
            q0 = max(c0, c - m)
            for q in range(q0, c):
                s -= band[r, q - r + m] * band[c, q - c + m]
            if c == r:
                if not s > 0.0:
                    return False
                band[r, m] = math.sqrt(s)
            else:
                band[r, c - r + m] = s / band[c, m]
    return True


@njit(cache=True, nogil=True, error_model="numpy")
def _sk_band_solve(band, m, x, live):
    """Solve ``L L^T x = b`` in place with the factor of :func:`_sk_band_cholesky`
    (``b`` zero on the rows that are not ``live``, which stay zero)."""
    n = band.shape[0]
    for r in range(n):
        if not live[r]:
            continue
        s = x[r]
        for q in range(max(0, r - m), r):
            s -= band[r, q - r + m] * x[q]
        x[r] = s / band[r, m]
    for r in range(n - 1, -1, -1):
        if not live[r]:
            continue
        s = x[r]
        for q in range(r + 1, min(n, r + m + 1)):
            s -= band[q, r - q + m] * x[q]
        x[r] = s / band[r, m]


@njit(cache=True, nogil=True, error_model="numpy")
def skirt_jacobian(
    p, H, fill, slope, dhdt, dh0, dh1, hx, hz, cond_x, cond_z, content, speed, sig,
    table, kpc, mu, side, h_floor, h_contact, cos, arm, farm, dx, dz, wx, wz,
    couette, poiseuille, dp, units, jac,
):  # fmt: skip
    """Superposition Jacobian of one land (``solver.skirt._Land.jacobian``).

    On the cavitated set of ``p`` (interior nodes at 0, the edges prescribed) the
    discrete problem is linear: ``units`` (5, nx, nz) receives the pressure per
    unit liner speed (content ``content``), per unit squeeze velocity ``v_t, v_b``
    (squeeze ``fill dh_T/dh dh_k``) and per unit eccentricity (the change of the
    conductances ``3 cond/h dh``, of the content ``U dh_T/dh dh`` where full, and
    of the squeeze ``fill pdf/sigma dh dhdt``, at the present pressure; floored
    nodes carry no conductance change). The free nodes' SPD matrix is factorised
    once (banded Cholesky, ordered along z). ``jac`` (4, 4) receives d(F, M, F_f,
    M_f)/d(v_t, v_b, e_t, e_b), the asperity pressure's slope
    ``-5/2 kpc/sigma F_3/2`` and the shear's change with the gap included.
    Returns 0, or SINGULAR when a pivot is not positive or a field not finite.
    """
    nx, nz = p.shape
    mi, mj = nx - 2, nz - 2
    n = mi * mj
    # interior node (i, j) is unknown (i - 1) si + (j - 1) sj, ordered along the
    # longer side so that the band, m = min(mi, mj), is the narrower
    si, sj = (mj, 1) if mj <= mi else (1, mi)
    m = min(mi, mj)
    band = np.zeros((n, m + 1))
    free = np.zeros((nx, nz), np.bool_)
    live = np.zeros(n, np.bool_)
    for i in range(1, nx - 1):
        for j in range(1, nz - 1):
            free[i, j] = p[i, j] > 0.0
            live[(i - 1) * si + (j - 1) * sj] = free[i, j]
    for i in range(1, nx - 1):
        for j in range(1, nz - 1):
            r = (i - 1) * si + (j - 1) * sj
            if not free[i, j]:
                band[r, m] = 1.0
                continue
            axm = cond_x[i - 1, j] * wz[j] / dx[i - 1]
            axp = cond_x[i, j] * wz[j] / dx[i]
            azm = cond_z[i, j - 1] * wx[i] / dz[j - 1]
            azp = cond_z[i, j] * wx[i] / dz[j]
            band[r, m] = axm + axp + azm + azp
            if j > 1 and free[i, j - 1]:
                band[r, m - sj] = -azm
            if i > 1 and free[i - 1, j]:
                band[r, m - si] = -axm
    if not _sk_band_cholesky(band, m, live):
        return SINGULAR
    # right sides: -(fe - fw) - g per input, fe = content wx / 2 per unit speed
    rhs = np.zeros((5, n))
    div = np.zeros((2, nx, nz))
    dhz = np.zeros((2, nx, nz - 1))
    for k in range(2):
        dh = dh0 if k == 0 else dh1
        for i in range(nx):
            for j in range(nz - 1):
                a = dh[i, j] if H[i, j] > h_floor else 0.0
                b = dh[i, j + 1] if H[i, j + 1] > h_floor else 0.0
                dhz[k, i, j] = 0.5 * (b + a)
                q = 3.0 * cond_z[i, j] / hz[i, j] * dhz[k, i, j]
                q = q * (p[i, j] - p[i, j + 1]) / dz[j] * wx[i]
                div[k, i, j] += q
                div[k, i, j + 1] -= q
        for i in range(nx - 1):
            for j in range(nz):
                a = dh[i, j] if H[i, j] > h_floor else 0.0
                b = dh[i + 1, j] if H[i + 1, j] > h_floor else 0.0
                q = 3.0 * cond_x[i, j] / hx[i, j] * (0.5 * (b + a))
                q = q * (p[i, j] - p[i + 1, j]) / dx[i] * wz[j]
                div[k, i, j] += q
                div[k, i + 1, j] -= q
    inv_s2pi = 1.0 / math.sqrt(2.0 * math.pi)
    for i in range(1, nx - 1):
        for j in range(1, nz - 1):
            if not free[i, j]:
                continue
            r = (i - 1) * si + (j - 1) * sj
            a = wx[i] * wz[j]
            rhs[0, r] = -(0.5 * content[i, j] * wx[i] - 0.5 * content[i, j - 1] * wx[i])
            pdf = math.exp(-0.5 * H[i, j] ** 2) * inv_s2pi
            for k in range(2):
                dh = dh0 if k == 0 else dh1
                rhs[1 + k, r] = -(fill[i, j] * slope[i, j] * dh[i, j]) * a
                ce = 0.0
                cw = 0.0
                if fill[i, j + 1] >= 1.0:
                    ce += slope[i, j + 1] * dh[i, j + 1]
                if fill[i, j] >= 1.0:
                    ce += slope[i, j] * dh[i, j]
                    cw += slope[i, j] * dh[i, j]
                if fill[i, j - 1] >= 1.0:
                    cw += slope[i, j - 1] * dh[i, j - 1]
                fe = 0.5 * (speed * 0.5 * ce) * wx[i]
                fw = 0.5 * (speed * 0.5 * cw) * wx[i]
                g = div[k, i, j] + fill[i, j] * pdf / sig * dh[i, j] * dhdt[i, j] * a
                rhs[3 + k, r] = -(fe - fw) - g
    units[:] = 0.0
    for q in range(5):
        x = rhs[q]
        _sk_band_solve(band, m, x, live)
        for i in range(1, nx - 1):
            for j in range(1, nz - 1):
                val = x[(i - 1) * si + (j - 1) * sj]
                if not math.isfinite(val):
                    return SINGULAR
                units[q, i, j] = val
    jac[:] = 0.0
    for k in range(4):
        u = units[1 + k]
        f = mo = ff = fm = 0.0
        for i in range(nx):
            for j in range(nz):
                uw = u[i, j] * (cos[i] * (wx[i] * wz[j]))
                f += uw
                mo += uw * arm[j]
            for j in range(nz - 1):
                du = poiseuille[i, j] * (u[i, j + 1] - u[i, j])
                ff += du
                fm += farm[i] * du
        jac[0, k] = side * f
        jac[1, k] = -side * mo
        jac[2, k] = ff
        jac[3, k] = fm
    sgn = 0.0
    if -speed > 0.0:
        sgn = 1.0
    elif -speed < 0.0:
        sgn = -1.0
    for k in range(2):
        dh = dh0 if k == 0 else dh1
        f = mo = ff = fm = 0.0
        for i in range(nx):
            for j in range(nz):
                if H[i, j] < h_contact:
                    a = wx[i] * wz[j]
                    dpc = -2.5 * kpc / sig * _sk_gt(table, 1, H[i, j]) * dh[i, j]
                    cw = dpc * (cos[i] * a)
                    f += cw
                    mo += cw * arm[j]
                    db = -mu * sgn * dpc * a
                    ff += db
                    fm += farm[i] * db
            for j in range(nz - 1):
                full = 0.5 * ((1.0 if fill[i, j + 1] >= 1.0 else 0.0)
                              + (1.0 if fill[i, j] >= 1.0 else 0.0))  # fmt: skip
                d = dhz[k, i, j] / hz[i, j]
                ds = -couette[i, j] * (2.0 - full) * d + poiseuille[i, j] * d * dp[i, j]
                ff += ds
                fm += farm[i] * ds
        jac[0, 2 + k] += side * f
        jac[1, 2 + k] += -side * mo
        jac[2, 2 + k] += ff
        jac[3, 2 + k] += fm
    return OK


def skirt_jacobian_ref(
    p, H, fill, slope, dhdt, dh0, dh1, hx, hz, cond_x, cond_z, content, speed, sig,
    table, kpc, mu, side, h_floor, h_contact, cos, arm, farm, dx, dz, wx, wz,
    couette, poiseuille, dp, units, jac,
):  # fmt: skip
    """Reference of :func:`skirt_jacobian`: the unit inputs of ``solver.skirt`` on a
    ``Reynolds2D`` solved by ``solver.lubrication.reynolds.superpose`` (sparse LU),
    the asperity slope from roughness.greenwood_tripp."""

    x = np.concatenate([[0.0], np.cumsum(dx)])
    z = np.concatenate([[0.0], np.cumsum(dz)])
    grid = rey.Grid2D(rey.Grid1D(x), rey.Grid1D(z))
    area = grid.areas
    pb = rey.Reynolds2D(grid, cond_x, cond_z, content, speed, fill * slope * dhdt)
    mask = pb.prescribed()[0]
    sol = rey.ReynoldsSolution(p, (p <= 0.0) & ~mask, np.ones(p.shape), "reynolds", 0.0, "psor", 0)
    pdf = np.exp(-0.5 * H**2) / math.sqrt(2.0 * math.pi)
    full = fill >= 1.0
    dhs = (dh0, dh1)
    inputs = [rey.UnitInput(content=content)]
    inputs += [rey.UnitInput(squeeze=fill * slope * dh) for dh in dhs]
    dhz = []
    for dh in dhs:
        dhf = np.where(H > h_floor, dh, 0.0)
        dhz.append(0.5 * (dhf[:, 1:] + dhf[:, :-1]))
        dhx = 0.5 * (dhf[1:] + dhf[:-1])
        qz = 3.0 * cond_z / hz * dhz[-1] * (p[:, :-1] - p[:, 1:]) / dz[None, :] * wx[:, None]
        qx = 3.0 * cond_x / hx * dhx * (p[:-1] - p[1:]) / dx[:, None] * wz[None, :]
        div = np.zeros_like(p)
        div[:, :-1] += qz
        div[:, 1:] -= qz
        div[:-1] += qx
        div[1:] -= qx
        dht = np.where(full, slope * dh, 0.0)
        inputs.append(rey.UnitInput(content=speed * 0.5 * (dht[:, 1:] + dht[:, :-1]),
                                    squeeze=div / area + fill * pdf / sig * dh * dhdt))  # fmt: skip
    sup = rey.superpose(pb, sol, inputs)
    units[:] = sup.unit
    wcos = cos[:, None] * area
    for k in range(4):
        u = sup.unit[1 + k]
        du = poiseuille * np.diff(u, axis=1)
        jac[:, k] = (side * np.sum(u * wcos), -side * np.sum(u * wcos * arm[None, :]),
                     np.sum(du), np.sum(farm[:, None] * du))  # fmt: skip
    sgn = float(np.sign(-speed))
    near = H < h_contact
    dpc = np.where(near, -2.5 * kpc / sig * rough.greenwood_tripp(1.5, H), 0.0)
    fullf = full.astype(float)  # (bool + bool would be a logical or)
    power = 1.0 + (1.0 - 0.5 * (fullf[:, 1:] + fullf[:, :-1]))
    for k, dh in enumerate(dhs):
        ds = -couette * power / hz * dhz[k] + poiseuille / hz * dhz[k] * dp
        dcw = dpc * dh * wcos
        db = -mu * sgn * dpc * dh * area
        jac[:, 2 + k] += (side * np.sum(dcw), -side * np.sum(dcw * arm[None, :]),
                          np.sum(ds) + np.sum(db),
                          np.sum(farm[:, None] * ds) + np.sum(farm[:, None] * db))  # fmt: skip
    return OK


# --- a land on a Winkler bed (solver.skirt.soft_land) ---


@njit(cache=True, nogil=True, error_model="numpy")
def skirt_winkler_gaps(table, kpc, sig, kk, b, h, dhdp):
    """Each node's gap on a Winkler bed of modulus ``k`` [Pa/m] (``kk``, a node's
    each), where the film's pressure ``p`` and the asperities' ``P_c = kpc
    F_5/2(h/sigma)`` both give:
    ``h = b + P_c(h)/k`` with ``b = h_rigid + p/k``, and ``dh/dp = 1/(k - dP_c/dh)``,
    ``dP_c/dh = -2.5 kpc F_3/2 / sigma`` (flat arrays ``b``, ``h``, ``dhdp``). Below
    eight roughness heights the root of ``ln P_c(h) = ln k + ln(h - b)`` (nearly
    linear in ``h``) by Newton's method inside its bracket ``(b, max(b, 0) + 8
    sigma)``, bisected where a step would leave it or not halve it (rtsafe's rule),
    to a step of 1e-15 m; above, ``h = b + P_c(b)/k`` (a give below 1e-12 m).
    Returns ``OK`` or ``MAX_ITER``."""
    for i in range(b.size):
        bi = b[i]
        k = kk[i]
        if bi >= 8.0 * sig:
            x = bi + kpc * _sk_gt(table, 0, bi / sig) / k
        else:
            lo = bi
            hi = max(bi, 0.0) + 8.0 * sig
            x = 0.5 * (lo + hi)
            settled = False
            for _ in range(200):
                f52 = _sk_gt(table, 0, x / sig)
                f32 = _sk_gt(table, 1, x / sig)
                if f52 <= 1e-300:
                    hi = x  # no contact this far out: the root is below
                    xn = 0.5 * (lo + hi)
                else:
                    g = math.log(kpc * f52) - math.log(k * (x - bi))
                    if g > 0.0:
                        lo = x  # g falls with h
                    else:
                        hi = x
                    dg = -2.5 * f32 / (sig * f52) - 1.0 / (x - bi)
                    xn = x - g / dg
                    if not (lo < xn < hi and abs(xn - x) < 0.5 * (hi - lo)):
                        xn = 0.5 * (lo + hi)
                step = abs(xn - x)
                x = xn
                if step <= 1e-15:
                    settled = True
                    break
            if not settled:
                return MAX_ITER
        h[i] = x
        dhdp[i] = 1.0 / (k + 2.5 * kpc * _sk_gt(table, 1, x / sig) / sig)
    return OK


def skirt_winkler_gaps_ref(table, kpc, sig, kk, b, h, dhdp):
    """:func:`skirt_winkler_gaps` by ``scipy.optimize.brentq`` on ``h - b - P_c(h)/k``
    with :func:`solver.lubrication.roughness.greenwood_tripp` (the table unused)."""
    from scipy.optimize import brentq

    for i in range(b.size):
        bi, k = float(b[i]), float(kk[i])

        def residual(x, bi=bi, k=k):
            return x - bi - kpc * float(rough.greenwood_tripp(2.5, x / sig)) / k

        hi = max(bi, 0.0) + 8.0 * sig
        x = hi if residual(hi) <= 0.0 else brentq(residual, bi, hi, xtol=1e-16, rtol=1e-15)
        h[i] = x
        dhdp[i] = 1.0 / (k + 2.5 * kpc * float(rough.greenwood_tripp(1.5, x / sig)) / sig)
    return OK
