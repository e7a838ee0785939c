"""The shared numba kernels of the films, each beside its plain reference.

Each ``@njit(cache=True, nogil=True)`` kernel ``name`` has a plain
Python/numpy twin ``name_ref`` that follows the same algorithm step by step;
``tests/solver/lubrication/test_kernels.py`` holds the two together.

The module has two parts. The first, the Reynolds kernels, know nothing of films
or units: they solve the discrete finite-volume Reynolds problem that
:mod:`solver.lubrication.reynolds` assembles, written in the gauge pressure above
cavitation ``p' = p - p_cav``, so that the complementarity bound is ``p' >= 0``:

* ``tridiag_solve``, ``cyclic_tridiag_solve``: Thomas' algorithm and its periodic
  variant (Sherman-Morrison), for the 1-D problems.
* ``lcp_tridiag``: Reynolds (Swift-Stieber) cavitation in 1-D, the linear
  complementarity problem ``p' >= 0, w = M p' - b >= 0, p'.w = 0`` by a
  primal-dual active-set method (Hintermüller, Ito & Kunisch 2003, SIAM J. Optim.
  13:865), each step one tridiagonal solve, started from
  ``brennan_schwartz``, a one-pass projected elimination.
* ``mass_conserving_tridiag``: Elrod-Adams / JFO cavitation in 1-D in the
  complementarity form of Giacopini, Fowell, Dini & Strozzi (2010, J. Tribol.
  132:041702): ``p' >= 0, r = 1 - theta >= 0, p'.r = 0``, with the Couette
  content upwinded, by the same active-set idea on the mixed unknown.
* ``psor_rb``: projected SOR (Cryer 1971, SIAM J. Control 9:385) for the 2-D
  problem, red-black ordered on a colour-packed layout so that the sweeps
  vectorise, with the relaxation factor adapted from the observed convergence
  rate (Young's relation for consistently ordered matrices; Hageman & Young,
  *Applied Iterative Methods*, 1981, ch. 9).

The second part holds what the components share, in a section headed
``# --- oil ---``: the Cross law at one point, for every film's kernels.

The components' kernels live in their packages (:mod:`solver.rings.kernels`,
:mod:`solver.bearings.kernels`, :mod:`solver.skirt.kernels`), each a numba cache of
its own: a change there recompiles only that package's kernels. numba keys a cached
kernel on its own file, so a change here would not be seen by the caches of the
kernels there that call it (``tridiag_solve``, ``lcp_tridiag``,
``mass_conserving_tridiag``, ``psor_rb``, ``oil_cross``): their ``GENERIC_SOURCE``
holds the source they call, and ``tests/solver/test_kernel_caches.py`` fails until it is
updated with a change here.

Status codes returned by the kernels (the Python layer turns every non-zero code
into an exception): 0 converged, 1 iteration limit, 2 singular or non-finite
linear solve, 3 negative film fraction, 4 cavitated node without transport.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

OK = 0
MAX_ITER = 1
SINGULAR = 2
NEGATIVE_FILM = 3
NO_TRANSPORT = 4

STATUS_TEXT = {
    OK: "converged",
    MAX_ITER: "iteration limit reached",
    SINGULAR: "singular or non-finite linear system",
    NEGATIVE_FILM: "film fraction below zero in the cavitated zone",
    NO_TRANSPORT: "a cavitated node has neither sliding transport nor storage",
}

_SWITCH_TOL = 1e-12
"""Relative dead band of the active-set switches, against round-off cycling."""


# --------------------------------------------------------------------------- #
# Tridiagonal systems
# --------------------------------------------------------------------------- #


@njit(cache=True, nogil=True, error_model="numpy")
def tridiag_solve(lo, di, up, rhs):
    """Solve ``lo[i] x[i-1] + di[i] x[i] + up[i] x[i+1] = rhs[i]`` (Thomas).

    ``lo[0]`` and ``up[-1]`` are not used. No pivoting: the systems here are
    diagonally dominant by rows or by columns (M-matrices), for which Gaussian
    elimination without pivoting is stable.
    """
    n = di.shape[0]
    c = np.empty(n)
    d = np.empty(n)
    x = np.empty(n)
    c[0] = up[0] / di[0]
    d[0] = rhs[0] / di[0]
    for i in range(1, n):
        m = di[i] - lo[i] * c[i - 1]
        c[i] = up[i] / m
        d[i] = (rhs[i] - lo[i] * d[i - 1]) / m
    x[n - 1] = d[n - 1]
    for i in range(n - 2, -1, -1):
        x[i] = d[i] - c[i] * x[i + 1]
    return x


def tridiag_solve_ref(lo, di, up, rhs):
    """Reference: the dense matrix and ``numpy.linalg.solve``."""
    n = len(di)
    a = np.diag(np.asarray(di, float))
    for i in range(1, n):
        a[i, i - 1] = lo[i]
    for i in range(n - 1):
        a[i, i + 1] = up[i]
    return np.linalg.solve(a, np.asarray(rhs, float))


@njit(cache=True, nogil=True, error_model="numpy")
def cyclic_tridiag_solve(lo, di, up, rhs):
    """Periodic tridiagonal system: as :func:`tridiag_solve` plus the corners
    ``lo[0]`` (row 0, column n-1) and ``up[n-1]`` (row n-1, column 0).

    Sherman-Morrison on a modified tridiagonal system (Press et al., *Numerical
    Recipes*, 3rd ed., §2.7.2), n >= 3.
    """
    n = di.shape[0]
    gamma = -di[0]
    alpha = up[n - 1]
    beta = lo[0]
    dm = di.copy()
    dm[0] = di[0] - gamma
    dm[n - 1] = di[n - 1] - alpha * beta / gamma
    x = tridiag_solve(lo, dm, up, rhs)
    u = np.zeros(n)
    u[0] = gamma
    u[n - 1] = alpha
    z = tridiag_solve(lo, dm, up, u)
    fact = (x[0] + beta * x[n - 1] / gamma) / (1.0 + z[0] + beta * z[n - 1] / gamma)
    for i in range(n):
        x[i] -= fact * z[i]
    return x


def cyclic_tridiag_solve_ref(lo, di, up, rhs):
    """Reference: the dense periodic matrix and ``numpy.linalg.solve``."""
    n = len(di)
    a = np.diag(np.asarray(di, float))
    for i in range(n):
        a[i, (i - 1) % n] += lo[i]
        a[i, (i + 1) % n] += up[i]
    return np.linalg.solve(a, np.asarray(rhs, float))


@njit(cache=True, nogil=True, error_model="numpy")
def _solve_tri(lo, di, up, rhs, periodic):
    if periodic:
        return cyclic_tridiag_solve(lo, di, up, rhs)
    return tridiag_solve(lo, di, up, rhs)


def _solve_tri_ref(lo, di, up, rhs, periodic):
    if periodic:
        return cyclic_tridiag_solve_ref(lo, di, up, rhs)
    return tridiag_solve_ref(lo, di, up, rhs)


# --------------------------------------------------------------------------- #
# 1-D Reynolds cavitation: LCP by primal-dual active set
# --------------------------------------------------------------------------- #


@njit(cache=True, nogil=True, error_model="numpy")
def _residual_tri(lo, di, up, rhs, p, i, periodic):
    n = di.shape[0]
    w = di[i] * p[i] - rhs[i]
    if i > 0:
        w += lo[i] * p[i - 1]
    elif periodic:
        w += lo[i] * p[n - 1]
    if i < n - 1:
        w += up[i] * p[i + 1]
    elif periodic:
        w += up[i] * p[0]
    return w


@njit(cache=True, nogil=True, error_model="numpy")
def lcp_tridiag(lo, di, up, rhs, fixed, pfix, periodic, active0, max_iter):
    """Reynolds cavitation in 1-D: ``p >= 0, w = M p - rhs >= 0, p.w = 0``.

    ``M`` is the tridiagonal M-matrix ``(lo, di, up)`` (periodic corners if
    ``periodic``), ``fixed`` marks prescribed nodes with values ``pfix``,
    ``active0`` is the starting cavitated set. Each step solves ``M p = rhs`` on
    the free nodes with ``p = 0`` on the active ones, then frees active nodes
    whose multiplier ``w`` is negative and activates free nodes whose pressure
    is negative; it stops when the set repeats. For an M-matrix the method ends
    in finitely many steps (Hintermüller, Ito & Kunisch 2003). An active node's
    multiplier turns negative only next to a free node, so from a set too large
    each step frees one node per front: start it close (:func:`brennan_schwartz`).

    A periodic film with no prescribed node keeps one active node at least (the
    one whose multiplier is closest to zero): with none its matrix is singular.

    Returns ``(p, active, iterations, status)``.
    """
    n = di.shape[0]
    active = np.empty(n, dtype=np.bool_)
    for i in range(n):
        active[i] = active0[i] and not fixed[i]
    lo2 = np.empty(n)
    di2 = np.empty(n)
    up2 = np.empty(n)
    r2 = np.empty(n)
    p = np.zeros(n)
    for it in range(max_iter):
        for i in range(n):
            if fixed[i] or active[i]:
                lo2[i] = 0.0
                di2[i] = 1.0
                up2[i] = 0.0
                r2[i] = pfix[i] if fixed[i] else 0.0
            else:
                lo2[i] = lo[i]
                di2[i] = di[i]
                up2[i] = up[i]
                r2[i] = rhs[i]
        p = _solve_tri(lo2, di2, up2, r2, periodic)
        scale = 0.0
        for i in range(n):
            if not math.isfinite(p[i]):
                return p, active, it + 1, SINGULAR
            scale = max(scale, abs(p[i]))
        tol = _SWITCH_TOL * scale + 1e-300
        changed = 0
        kept = 0
        best = -1
        wbest = -np.inf
        for i in range(n):
            if fixed[i]:
                kept += 1
                continue
            if active[i]:
                w = _residual_tri(lo, di, up, rhs, p, i, periodic) / di[i]
                if w < -tol:
                    active[i] = False
                    changed += 1
                    if w > wbest:
                        wbest = w
                        best = i
                else:
                    kept += 1
            elif p[i] < -tol:
                active[i] = True
                changed += 1
                kept += 1
        if changed == 0:
            return p, active, it + 1, OK
        if kept == 0:
            active[best] = True
    return p, active, max_iter, MAX_ITER


def lcp_tridiag_ref(lo, di, up, rhs, fixed, pfix, periodic, active0, max_iter):
    """Reference of :func:`lcp_tridiag`: same steps, dense solves, numpy masks."""
    n = len(di)
    fixed = np.asarray(fixed, dtype=bool)
    active = np.array(active0, dtype=bool) & ~fixed
    p = np.zeros(n)
    for it in range(max_iter):
        pinned = fixed | active
        lo2 = np.where(pinned, 0.0, lo)
        di2 = np.where(pinned, 1.0, di)
        up2 = np.where(pinned, 0.0, up)
        r2 = np.where(fixed, pfix, np.where(active, 0.0, rhs))
        p = _solve_tri_ref(lo2, di2, up2, r2, periodic)
        if not np.all(np.isfinite(p)):
            return p, active, it + 1, SINGULAR
        tol = _SWITCH_TOL * np.max(np.abs(p)) + 1e-300
        w = di * p - rhs
        w[1:] += lo[1:] * p[:-1]
        w[:-1] += up[:-1] * p[1:]
        if periodic:
            w[0] += lo[0] * p[-1]
            w[-1] += up[-1] * p[0]
        w = w / di
        release = active & (w < -tol)
        catch = ~active & ~fixed & (p < -tol)
        if not release.any() and not catch.any():
            return p, active, it + 1, OK
        active = (active & ~release) | catch
        if not (active | fixed).any():
            active[np.flatnonzero(release)[np.argmax(w[release])]] = True
    return p, active, max_iter, MAX_ITER


@njit(cache=True, nogil=True, error_model="numpy")
def brennan_schwartz(lo, di, up, rhs, fixed, pfix):
    """One-pass projected elimination for the non-periodic tridiagonal LCP
    (Brennan & Schwartz 1977, J. Finance 32:449): Thomas' forward elimination,
    then back substitution from the last node with ``p_i = max(0, d_i - c_i p_{i+1})``.

    Exact when the contact set lies at the high-index end (a film that ruptures
    towards its outlet: Jaillet, Lamberton & Lapeyre 1990, Acta Appl. Math.
    21:263); otherwise a starting set for :func:`lcp_tridiag`. Prescribed nodes
    are identity rows and are not projected.
    """
    n = di.shape[0]
    c = np.empty(n)
    d = np.empty(n)
    p = np.empty(n)
    for i in range(n):
        a_i = 0.0 if fixed[i] else lo[i]
        b_i = 1.0 if fixed[i] else di[i]
        u_i = 0.0 if fixed[i] else up[i]
        r_i = pfix[i] if fixed[i] else rhs[i]
        if i == 0:
            m = b_i
            d[i] = r_i / m
        else:
            m = b_i - a_i * c[i - 1]
            d[i] = (r_i - a_i * d[i - 1]) / m
        c[i] = u_i / m
    p[n - 1] = d[n - 1] if fixed[n - 1] else max(d[n - 1], 0.0)
    for i in range(n - 2, -1, -1):
        v = d[i] - c[i] * p[i + 1]
        p[i] = v if fixed[i] else max(v, 0.0)
    return p


def brennan_schwartz_ref(lo, di, up, rhs, fixed, pfix):
    """Reference of :func:`brennan_schwartz`, written with the row-by-row recursion."""
    fixed = np.asarray(fixed, bool)
    a = np.where(fixed, 0.0, lo)
    b = np.where(fixed, 1.0, di)
    u = np.where(fixed, 0.0, up)
    r = np.where(fixed, pfix, rhs)
    n = len(b)
    c, d = np.zeros(n), np.zeros(n)
    for i in range(n):
        m = b[i] - (a[i] * c[i - 1] if i else 0.0)
        c[i] = u[i] / m
        d[i] = (r[i] - (a[i] * d[i - 1] if i else 0.0)) / m
    p = np.zeros(n)
    for i in range(n - 1, -1, -1):
        v = d[i] - (c[i] * p[i + 1] if i < n - 1 else 0.0)
        p[i] = v if fixed[i] else max(v, 0.0)
    return p


# --------------------------------------------------------------------------- #
# 1-D mass-conserving cavitation (Elrod-Adams / JFO complementarity)
# --------------------------------------------------------------------------- #


@njit(cache=True, nogil=True, error_model="numpy")
def _mixed_row(i, n, aw, ae, ap, fw, fe, g, up_pos, cav, fixed, periodic):
    """Coefficients of row ``i`` on the mixed unknowns ``u[i-1], u[i], u[i+1]``."""
    im = i - 1 if i > 0 else n - 1
    ip = i + 1 if i < n - 1 else 0
    has_m = i > 0 or periodic
    has_p = i < n - 1 or periodic
    cl = 0.0
    cu = 0.0
    if cav[i]:
        cd = (fe[i] if up_pos else -fw[i]) + g[i]
    else:
        cd = ap[i]
    if has_m and not fixed[im]:
        if cav[im]:
            cl = -fw[i] if up_pos else 0.0
        else:
            cl = -aw[i]
    if has_p and not fixed[ip]:
        if cav[ip]:
            cu = 0.0 if up_pos else fe[i]
        else:
            cu = -ae[i]
    return cl, cd, cu


@njit(cache=True, nogil=True, error_model="numpy")
def mass_conserving_tridiag(
    aw, ae, ap, fw, fe, g, b, up_pos, fixed, pfix, yfix, periodic, cav0, max_iter
):
    """Mass-conserving cavitation in 1-D, on the mixed unknown.

    Node balance (finite volumes, outflow positive), with ``theta = 1 + y``::

        ap p_i - aw p_{i-1} - ae p_{i+1} + fe y_up(i+1/2) - fw y_up(i-1/2) + g y_i = b_i

    ``fw, fe`` are the signed Couette coefficients ``U/2 C`` of the west and east
    faces, upwinded with the sliding direction (``up_pos``: ``U >= 0``), ``g`` the
    storage (squeeze) coefficient multiplying ``theta``, ``b`` the right side with
    ``theta = 1``. A pressurised node carries ``u = p >= 0`` (``y = 0``), a
    cavitated one ``u = y <= 0`` (``p = 0``): the complementarity
    ``p >= 0, r = -y >= 0, p r = 0`` of Giacopini et al. (2010). The matrix of
    the mixed unknowns is a Z-matrix with zero column sums away from the
    boundaries (an M-matrix), so the active-set steps below (pressurised nodes
    with ``p < 0`` cavitate, cavitated nodes with ``theta > 1`` fill) and
    elimination without pivoting are sound. Fixed nodes carry both ``pfix`` and
    ``yfix = theta_fix - 1``.

    Returns ``(p, theta, cavitated, iterations, status)``.
    """
    n = ap.shape[0]
    cav = np.empty(n, dtype=np.bool_)
    for i in range(n):
        cav[i] = cav0[i] and not fixed[i]
    # known contributions of the fixed neighbours
    bb = b.copy()
    for i in range(n):
        if fixed[i]:
            continue
        im = i - 1 if i > 0 else n - 1
        ip = i + 1 if i < n - 1 else 0
        if (i > 0 or periodic) and fixed[im]:
            bb[i] += aw[i] * pfix[im]
            if up_pos:
                bb[i] += fw[i] * yfix[im]
        if (i < n - 1 or periodic) and fixed[ip]:
            bb[i] += ae[i] * pfix[ip]
            if not up_pos:
                bb[i] -= fe[i] * yfix[ip]
    lo2 = np.empty(n)
    di2 = np.empty(n)
    up2 = np.empty(n)
    r2 = np.empty(n)
    u = np.zeros(n)
    p = np.zeros(n)
    theta = np.ones(n)
    for it in range(max_iter):
        for i in range(n):
            if fixed[i]:
                lo2[i] = 0.0
                di2[i] = 1.0
                up2[i] = 0.0
                r2[i] = 0.0
            else:
                cl, cd, cu = _mixed_row(i, n, aw, ae, ap, fw, fe, g, up_pos, cav, fixed, periodic)
                if cav[i] and not cd > 0.0:
                    return p, theta, cav, it + 1, NO_TRANSPORT
                lo2[i] = cl
                di2[i] = cd
                up2[i] = cu
                r2[i] = bb[i]
        u = _solve_tri(lo2, di2, up2, r2, periodic)
        scale = 0.0
        for i in range(n):
            if not math.isfinite(u[i]):
                return p, theta, cav, it + 1, SINGULAR
            if not cav[i]:
                scale = max(scale, abs(u[i]))
        tol_p = _SWITCH_TOL * scale + 1e-300
        changed = 0
        for i in range(n):
            if fixed[i]:
                continue
            if cav[i]:
                if u[i] > _SWITCH_TOL:
                    cav[i] = False
                    changed += 1
            elif u[i] < -tol_p:
                cav[i] = True
                changed += 1
        if changed == 0:
            for i in range(n):
                if fixed[i]:
                    p[i] = pfix[i]
                    theta[i] = 1.0 + yfix[i]
                elif cav[i]:
                    p[i] = 0.0
                    theta[i] = 1.0 + u[i]
                else:
                    p[i] = u[i]
                    theta[i] = 1.0
            for i in range(n):
                if theta[i] < -1e-9:
                    return p, theta, cav, it + 1, NEGATIVE_FILM
            return p, theta, cav, it + 1, OK
    return p, theta, cav, max_iter, MAX_ITER


def mass_conserving_tridiag_ref(
    aw, ae, ap, fw, fe, g, b, up_pos, fixed, pfix, yfix, periodic, cav0, max_iter
):
    """Reference of :func:`mass_conserving_tridiag`: the dense mixed matrix built
    from the node balances directly, ``numpy.linalg.solve``, same switches."""
    n = len(ap)
    fixed = np.asarray(fixed, dtype=bool)
    cav = np.array(cav0, dtype=bool) & ~fixed
    yfix = np.asarray(yfix, float)
    p = np.zeros(n)
    theta = np.ones(n)
    for it in range(max_iter):
        # balance_i = sum_k P[i,k] p_k + Y[i,k] y_k - b_i, written out in full
        pm = np.zeros((n, n))
        ym = np.zeros((n, n))
        for i in range(n):
            pm[i, i] += ap[i]
            ym[i, i] += g[i]
            if i > 0 or periodic:
                pm[i, (i - 1) % n] -= aw[i]
            if i < n - 1 or periodic:
                pm[i, (i + 1) % n] -= ae[i]
            east = i if up_pos else (i + 1) % n
            west = (i - 1) % n if up_pos else i
            if up_pos or i < n - 1 or periodic:
                ym[i, east] += fe[i]
            if (not up_pos) or i > 0 or periodic:
                ym[i, west] -= fw[i]
        unknown = ~fixed
        known = pm[:, fixed] @ np.asarray(pfix, float)[fixed] + ym[:, fixed] @ yfix[fixed]
        cols = np.where(cav[None, :], ym, pm)
        a = cols[np.ix_(unknown, unknown)]
        if np.any(np.diag(a)[cav[unknown]] <= 0.0):
            return p, theta, cav, it + 1, NO_TRANSPORT
        uu = np.linalg.solve(a, (np.asarray(b, float) - known)[unknown])
        u = np.zeros(n)
        u[unknown] = uu
        if not np.all(np.isfinite(u)):
            return p, theta, cav, it + 1, SINGULAR
        scale = np.max(np.abs(np.where(cav, 0.0, u)))
        tol_p = _SWITCH_TOL * scale + 1e-300
        fill = cav & (u > _SWITCH_TOL)
        rupture = ~cav & ~fixed & (u < -tol_p)
        if not fill.any() and not rupture.any():
            p = np.where(fixed, pfix, np.where(cav, 0.0, u))
            theta = np.where(fixed, 1.0 + yfix, np.where(cav, 1.0 + u, 1.0))
            if np.any(theta < -1e-9):
                return p, theta, cav, it + 1, NEGATIVE_FILM
            return p, theta, cav, it + 1, OK
        cav = (cav & ~fill) | rupture
    return p, theta, cav, max_iter, MAX_ITER


# --------------------------------------------------------------------------- #
# 2-D Reynolds cavitation: red-black projected SOR
# --------------------------------------------------------------------------- #
#
# Layout: the node (i, j) of an (nx, nz) grid, nz even, has colour c = (i + j) % 2
# and lives at [c, i + 1, j // 2] of a (2, nx + 2, nz // 2) array; rows 0 and
# nx + 1 are ghosts with zero coefficients. In row i the colour-c nodes sit at
# j = 2k + r with r = (i + c) % 2; their x-neighbours (i +- 1, j) are of the
# other colour at the same k, their z-neighbours j -+ 1 of the other colour at
# k - 1 + r and k + r, wrapping periodically (the wrap coefficients are zero
# for a non-periodic grid). Fixed nodes have zero coefficients, 1/aP = 1 and
# b = their value, so one branch-free update serves every node.


@njit(cache=True, nogil=True, fastmath=True, error_model="numpy")
def _rb_sweep(p, axm, axp, azm, azp, iap, b, omega, measure):
    """One red-black projected SOR sweep; with ``measure`` also the 2-norm and
    max-norm of the update and the max of ``p``."""
    nrow = p.shape[1]
    nk = p.shape[2]
    ss = 0.0
    dmax = 0.0
    pmax = 0.0
    for c in range(2):
        o = 1 - c
        for s in range(1, nrow - 1):
            r = (s - 1 + c) % 2
            pr = p[c, s]
            po = p[o, s]
            pu = p[o, s - 1]
            pd = p[o, s + 1]
            bm = b[c, s]
            xm = axm[c, s]
            xp = axp[c, s]
            zm = azm[c, s]
            zp = azp[c, s]
            ia = iap[c, s]
            # k ranges of the interior loop, wrap nodes done apart
            if r == 0:
                k = 0
                t = bm[k] + xm[k] * pu[k] + xp[k] * pd[k] + zm[k] * po[nk - 1] + zp[k] * po[k]
                v = max(pr[k] + omega * (t * ia[k] - pr[k]), 0.0)
                if measure:
                    d = v - pr[k]
                    ss += d * d
                    dmax = max(dmax, abs(d))
                    pmax = max(pmax, v)
                pr[k] = v
                if measure:
                    for k in range(1, nk):
                        t = bm[k] + xm[k] * pu[k] + xp[k] * pd[k]
                        t += zm[k] * po[k - 1] + zp[k] * po[k]
                        v = max(pr[k] + omega * (t * ia[k] - pr[k]), 0.0)
                        d = v - pr[k]
                        ss += d * d
                        dmax = max(dmax, abs(d))
                        pmax = max(pmax, v)
                        pr[k] = v
                else:
                    for k in range(1, nk):
                        t = bm[k] + xm[k] * pu[k] + xp[k] * pd[k]
                        t += zm[k] * po[k - 1] + zp[k] * po[k]
                        pr[k] = max(pr[k] + omega * (t * ia[k] - pr[k]), 0.0)
            else:
                if measure:
                    for k in range(0, nk - 1):
                        t = bm[k] + xm[k] * pu[k] + xp[k] * pd[k]
                        t += zm[k] * po[k] + zp[k] * po[k + 1]
                        v = max(pr[k] + omega * (t * ia[k] - pr[k]), 0.0)
                        d = v - pr[k]
                        ss += d * d
                        dmax = max(dmax, abs(d))
                        pmax = max(pmax, v)
                        pr[k] = v
                else:
                    for k in range(0, nk - 1):
                        t = bm[k] + xm[k] * pu[k] + xp[k] * pd[k]
                        t += zm[k] * po[k] + zp[k] * po[k + 1]
                        pr[k] = max(pr[k] + omega * (t * ia[k] - pr[k]), 0.0)
                k = nk - 1
                t = bm[k] + xm[k] * pu[k] + xp[k] * pd[k] + zm[k] * po[k] + zp[k] * po[0]
                v = max(pr[k] + omega * (t * ia[k] - pr[k]), 0.0)
                if measure:
                    d = v - pr[k]
                    ss += d * d
                    dmax = max(dmax, abs(d))
                    pmax = max(pmax, v)
                pr[k] = v
    return math.sqrt(ss), dmax, pmax


@njit(cache=True, nogil=True, error_model="numpy")
def _young_omega(lam, omega):
    """Optimal SOR factor from the observed rate ``lam`` at factor ``omega``:
    ``mu^2 = (lam + omega - 1)^2 / (lam omega^2)`` (Young), then
    ``omega_b = 2 / (1 + sqrt(1 - mu^2))``. Returns 0 when not applicable."""
    if not 0.0 < lam < 1.0:
        return 0.0
    mu2 = (lam + omega - 1.0) ** 2 / (lam * omega * omega)
    if mu2 >= 1.0:
        return 0.0
    return 2.0 / (1.0 + math.sqrt(1.0 - mu2))


OMEGA_MAX = 1.99
"""Upper bound of the adapted relaxation factor."""


@njit(cache=True, nogil=True, error_model="numpy")
def psor_converged(hist_prev, hist_curr, dmax, pmax, rtol, atol, check_every):
    """The stopping test after a measured sweep: the error estimated from the largest
    update ``dmax`` and the update norm's decay per sweep ``lam`` over the last
    ``check_every`` sweeps, ``dmax lam / (1 - lam)``, at most ``rtol * max(p) + atol``,
    and ``dmax`` itself. Returns ``(converged, estimated_error_over_pmax)``, the
    estimate -1 where no decay has been seen yet."""
    if dmax == 0.0:
        return True, 0.0
    tol = rtol * pmax + atol
    if dmax <= tol and hist_prev > 0.0:
        rate = (hist_curr / hist_prev) ** (1.0 / check_every)
        if rate < 1.0:
            err = dmax * rate / (1.0 - rate)
            return err <= tol, (err / pmax if pmax > 0.0 else err)
    return False, -1.0


@njit(cache=True, nogil=True, error_model="numpy")
def psor_rb(p, axm, axp, azm, azp, iap, b, omega, adapt, rtol, atol, max_sweeps, check_every):
    """Projected SOR for ``M p = b, p >= 0`` (red-black, colour-packed, in place).

    Stops when the error estimated from the largest update ``d`` of a measured
    sweep and the observed convergence rate ``lam`` (the update norm's decay per
    sweep over the last ``check_every`` sweeps), ``d lam / (1 - lam)``, is at most
    ``rtol * max(p) + atol``, and ``d`` itself is. With ``adapt`` the factor
    starts at ``omega`` and is raised to Young's optimum estimated from the decay
    of the update norm over two consecutive windows of ``check_every`` sweeps
    that agree (the estimate holds below the optimum, where the dominant
    eigenvalue is real).

    Returns ``(sweeps, omega, estimated_error_over_pmax, status)``.
    """
    hist_prev = -1.0
    hist_curr = -1.0
    lam_prev = -1.0
    n_adapt = 0
    last_rel = 0.0
    for it in range(max_sweeps):
        measure = (it + 1) % check_every == 0
        d2, dmax, pmax = _rb_sweep(p, axm, axp, azm, azp, iap, b, omega, measure)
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
        if adapt and hist_prev > 0.0 and n_adapt < 8:
            lam = (hist_curr / hist_prev) ** (1.0 / check_every)
            if lam_prev > 0.0 and abs(lam - lam_prev) < 0.02 * (1.0 - lam) + 1e-3:
                w_new = _young_omega(lam, omega)
                if w_new > omega + 1e-3:
                    omega = min(w_new, OMEGA_MAX)
                    n_adapt += 1
                    lam = -1.0
            lam_prev = lam
    return max_sweeps, omega, last_rel, MAX_ITER


def _rb_sweep_ref(p, axm, axp, azm, azp, iap, b, omega, measure):
    """Reference sweep on the plain (nx, nz) layout: each colour updated at once
    with numpy (a colour's nodes depend only on the other colour)."""
    nx, nz = p.shape
    colour = (np.arange(nx)[:, None] + np.arange(nz)[None, :]) % 2
    ss = 0.0
    dmax = 0.0
    pmax = 0.0
    for c in range(2):
        up_row = np.vstack([np.zeros((1, nz)), p[:-1]])
        down_row = np.vstack([p[1:], np.zeros((1, nz))])
        t = b + axm * up_row + axp * down_row + azm * np.roll(p, 1, axis=1)
        t = t + azp * np.roll(p, -1, axis=1)
        v = np.maximum(p + omega * (t * iap - p), 0.0)
        mask = colour == c
        if measure:
            d = (v - p)[mask]
            ss += float(np.sum(d * d))
            dmax = max(dmax, float(np.max(np.abs(d))))
            pmax = max(pmax, float(np.max(v[mask])))
        p[mask] = v[mask]
    return math.sqrt(ss), dmax, pmax


def psor_rb_ref(p, axm, axp, azm, azp, iap, b, omega, adapt, rtol, atol, max_sweeps, check_every):
    """Reference of :func:`psor_rb` on the plain (nx, nz) layout (same control flow)."""
    hist_prev = hist_curr = lam_prev = -1.0
    n_adapt = 0
    last_rel = 0.0
    for it in range(max_sweeps):
        measure = (it + 1) % check_every == 0
        d2, dmax, pmax = _rb_sweep_ref(p, axm, axp, azm, azp, iap, b, omega, measure)
        if not measure:
            continue
        if not math.isfinite(d2):
            return it + 1, omega, last_rel, SINGULAR
        hist_prev, hist_curr = hist_curr, d2
        if dmax == 0.0:
            return it + 1, omega, 0.0, OK
        tol = rtol * pmax + atol
        if dmax <= tol and hist_prev > 0.0:
            rate = (hist_curr / hist_prev) ** (1.0 / check_every)
            if rate < 1.0:
                err = dmax * rate / (1.0 - rate)
                last_rel = err / pmax if pmax > 0.0 else err
                if err <= tol:
                    return it + 1, omega, last_rel, OK
        if adapt and hist_prev > 0.0 and n_adapt < 8:
            lam = (hist_curr / hist_prev) ** (1.0 / check_every)
            if lam_prev > 0.0 and abs(lam - lam_prev) < 0.02 * (1.0 - lam) + 1e-3:
                w_new = _young_omega_ref(lam, omega)
                if w_new > omega + 1e-3:
                    omega = min(w_new, OMEGA_MAX)
                    n_adapt += 1
                    lam = -1.0
            lam_prev = lam
    return max_sweeps, omega, last_rel, MAX_ITER


def _young_omega_ref(lam, omega):
    if not 0.0 < lam < 1.0:
        return 0.0
    mu2 = (lam + omega - 1.0) ** 2 / (lam * omega * omega)
    if mu2 >= 1.0:
        return 0.0
    return 2.0 / (1.0 + math.sqrt(1.0 - mu2))


def warm() -> None:
    """Compile (or load from cache) every kernel once, on tiny inputs."""
    n = 5
    lo = np.full(n, -1.0)
    up = np.full(n, -1.0)
    di = np.full(n, 2.0)
    rhs = np.array([0.0, 1.0, -1.0, 1.0, 0.0])
    fixed = np.zeros(n, dtype=np.bool_)
    fixed[0] = fixed[-1] = True
    tridiag_solve(lo, di, up, rhs)
    cyclic_tridiag_solve(lo, di + 0.1, up, rhs)
    lcp_tridiag(lo, di, up, rhs, fixed, np.zeros(n), False, np.zeros(n, np.bool_), 10)
    brennan_schwartz(lo, di, up, rhs, fixed, np.zeros(n))
    one = np.ones(n)
    mass_conserving_tridiag(
        one, one, 2 * one, 0.5 * one, 0.5 * one, 0 * one, rhs, True, fixed,
        np.zeros(n), np.zeros(n), False, np.zeros(n, np.bool_), 10,
    )  # fmt: skip
    shape = (2, 4, 2)
    z = np.zeros(shape)
    psor_rb(z.copy(), z, z, z, z, np.ones(shape), z, 1.5, True, 1e-9, 0.0, 10, 5)


# --- oil ---
#
# The Cross law of solver.lubrication.oil.cross at one point, for the films' kernels
# (rings, bearings; the skirt's when it reads the oil per node). Reference:
# solver.lubrication.oil.cross itself; tests/solver/rings/test_kernels.py
# holds the two together.


@njit(cache=True, nogil=True, error_model="numpy")
def oil_cross(eta0, eta_inf, rate, rate_c, m):
    """``eta_inf + (eta0 - eta_inf) / (1 + (|rate|/rate_c)^m)`` [Pa s] (Cross 1965):
    the film's viscosity at the local shear rate ``|U|/h`` [1/s]. The power as
    ``exp(m ln x)``: half the time of ``x ** m`` here, and the films call it per face."""
    x = abs(rate) / rate_c
    if x == 0.0:
        return eta0
    return eta_inf + (eta0 - eta_inf) / (1.0 + math.exp(m * math.log(x)))
