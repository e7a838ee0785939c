"""Every numba kernel of the lubrication solvers, each beside its plain reference.

One module so that numba's rules and its one cold start per process live in one
place (STYLE). Each ``@njit(cache=True, nogil=True)`` kernel ``name`` has a plain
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

The second part holds the hot loops of the components, in sections headed
``# --- name ---``, each with its references and a test file of its own
(``tests/solver/lubrication/test_kernels_{skirt,rings,bearings}.py``):

* ring pack: the 1-D face film, the radial balance and the march over a cycle;
* blow-by labyrinth: compressible orifice flow and the cycle of land pressures;
* bearing mobility: map interpolation and Booker's quasi-static orbit;
* piston skirt: Patir-Cheng factors, Greenwood-Tripp integrals, film assembly,
  PSOR, force integrals and the banded Jacobian solve;
* bearing film: the finite-difference journal film, its stiffness and the Newton
  step of the orbit.

Status codes returned by the kernels (the Python layer turns every non-zero code
into an exception): 0 converged, 1 iteration limit, 2 singular or non-finite
linear solve, 3 negative film fraction, 4 cavitated node without transport.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from solver.lubrication.oil import BARUS_HOLD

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
def _psor_converged(hist_prev, hist_curr, dmax, pmax, rtol, atol, check_every):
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
        done, rel = _psor_converged(hist_prev, hist_curr, dmax, pmax, rtol, atol, check_every)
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
    the film's viscosity at the local shear rate ``|U|/h`` [1/s]."""
    return eta_inf + (eta0 - eta_inf) / (1.0 + (abs(rate) / rate_c) ** m)


# --- ring pack ---
#
# The ring-face film of solver.rings: one land's 1-D average Reynolds film on its
# uniform grid, with the roughness functions read from tables uniform in ln H (rows
# RING_*), the ring's radial balance and its march in time. Plain references:
# ``ring_table_ref`` (the table read), ``ring_march_ref`` (the march, on any land
# model); the land film itself is :func:`solver.rings.land_film` through
# solver.lubrication.reynolds with the exact roughness functions (it needs the film
# assembly, which lives above this module). tests/solver/lubrication/
# test_kernels_rings.py holds each pair together.

(
    RING_PHI_Z, RING_PHI_S, RING_F1, RING_SLOPE, RING_PHI_F, RING_PHI_FS, RING_PHI_FP,
    RING_LN_PC,
) = range(8)  # fmt: skip
"""Rows of the ring film's roughness table: pressure and shear flow factors,
``F_1 = h_T/sigma - H``, ``dh_T/dh``, shear-stress factors, ``ln P_c``."""
RING_TABLE_ROWS = 8

RING_MARCH_TEXT = {
    1: "did not converge",
    2: "found no film below max_film (the gas lifts the ring)",
    3: "found no film above min_film (the asperities cannot carry the load)",
    4: "jumps across zero by more than jump_tol",
}
"""Status texts of :func:`ring_march` (4 is set by the caller); ``10 + s`` is a
Reynolds kernel status ``s``."""
RING_MARCH_TEXT.update(
    {10 + code: f"failed in the Reynolds kernel: {text}" for code, text in STATUS_TEXT.items()}
)


@njit(cache=True, nogil=True, error_model="numpy")
def ring_locate(lnh0, inv, n, H):
    """Cell ``i`` and fraction ``f`` of ``ln H`` on a table of ``n`` nodes uniform in
    ``ln H`` from ``lnh0`` at ``inv`` nodes per unit; held at both ends."""
    s = (math.log(H) - lnh0) * inv
    if s <= 0.0:
        return 0, 0.0
    if s >= n - 1:
        return n - 2, 1.0
    i = int(s)
    return i, s - i


@njit(cache=True, nogil=True, error_model="numpy")
def ring_at(tab, row, i, f):
    """Row ``row`` of the table, linear between nodes ``i`` and ``i + 1``."""
    return tab[row, i] + f * (tab[row, i + 1] - tab[row, i])


@njit(cache=True, nogil=True, error_model="numpy")
def ring_land_solve(
    h, hdot, u, pa, pb, pback, dn, df, wn, dz, tab, lnh0, inv, sigma, eta, einf, rc, m,
    thin, h_oil, model, act, theta, p, a, c,
):  # fmt: skip
    """Solve one land at minimum film ``h``: fills ``p`` (absolute), ``theta``,
    ``act`` (cavitated, warm start in and out), face conductances over spacing ``a``
    and contents ``c``. Returns ``(load, contact, status)``.

    The oil: ``eta`` at every face, or with ``thin`` the Cross law
    (:func:`oil_cross`) from ``eta`` to ``einf`` at the face's Couette rate ``|u|/h``.

    Same finite volumes as :func:`solver.lubrication.reynolds.film_1d` and
    ``_stencil_1d``; the Reynolds LCP and the mass-conserving problem are solved by
    the kernels above (:func:`lcp_tridiag`,
    :func:`mass_conserving_tridiag`). A starved inlet under the
    Reynolds model: from either edge up to the meniscus (where the full film's
    Couette content ``h_T + sigma phi_s`` equals twice the available film, by linear
    interpolation between nodes) the nodes are dry at that edge's gas pressure, and
    the face that holds a meniscus conducts over its wetted part only (the inlet one
    carrying the oil layer ``U h_oil`` in), so that the load varies continuously as
    the menisci cross the nodes. Mass-conserving model: the inlet film fraction
    ``2 h_oil / C``.
    """
    n = dn.shape[0]
    nt = tab.shape[1]
    pc = min(pa, pb)
    for j in range(n - 1):
        hf = h + df[j]
        i, f = ring_locate(lnh0, inv, nt, hf / sigma)
        ef = oil_cross(eta, einf, u / hf, rc, m) if thin else eta
        a[j] = ring_at(tab, RING_PHI_Z, i, f) * hf**3 / (12.0 * ef) / dz[j]
        c[j] = hf + sigma * (ring_at(tab, RING_F1, i, f) + ring_at(tab, RING_PHI_S, i, f))
    fixed = np.zeros(n, dtype=np.bool_)
    dry = np.zeros(n, dtype=np.bool_)
    pfix = np.zeros(n)
    wet = np.zeros(n)  # film fraction of a dry node: its downstream face's wetted part
    fixed[0] = True
    fixed[n - 1] = True
    pfix[0] = pa - pc
    pfix[n - 1] = pb - pc
    theta_in = 1.0
    if h_oil > 0.0:
        # the Couette content a full film carries at each node, against the liner's
        # oil layer: it carries U h_oil, a full film U/2 C, so wet where C <= 2 h_oil
        h2 = 2.0 * h_oil
        cn = np.empty(n)
        for k in range(n):
            hn = h + dn[k]
            i, f = ring_locate(lnh0, inv, nt, hn / sigma)
            cn[k] = hn + sigma * (ring_at(tab, RING_F1, i, f) + ring_at(tab, RING_PHI_S, i, f))
        if model == 0:
            kc = 0  # the crown node
            for k in range(n):
                if dn[k] < dn[kc]:
                    kc = k
            # from each edge towards the crown the nodes a full film cannot reach are
            # dry at that edge's gas pressure (inlet: no oil arrives; outlet: the
            # starved film has ruptured and the gas fills the gap)
            k = 0
            while k < kc and cn[k] > h2:
                fixed[k] = True
                dry[k] = True
                pfix[k] = pa - pc
                k += 1
            if 0 < k and cn[k] <= h2:  # meniscus between k - 1 and k, t dz before k
                t = max((h2 - cn[k]) / (cn[k - 1] - cn[k]), 1e-9)
                a[k - 1] /= t
                wet[k - 1] = t
                if u > 0.0:  # the liner's layer comes in; a full face at t = 1
                    c[k - 1] = t * c[k - 1] + (1.0 - t) * h2
            k = n - 1
            while k > kc and cn[k] > h2:
                fixed[k] = True
                dry[k] = True
                pfix[k] = pb - pc
                k -= 1
            if k < n - 1 and cn[k] <= h2:  # meniscus between k and k + 1
                t = max((h2 - cn[k]) / (cn[k + 1] - cn[k]), 1e-9)
                a[k] /= t
                wet[k + 1] = t
                if u < 0.0:
                    c[k] = t * c[k] + (1.0 - t) * h2
            if cn[kc] > h2:  # the whole land is dry: the crown at the inlet side's gas
                fixed[kc] = True
                dry[kc] = True
                pfix[kc] = (pa if u >= 0.0 else pb) - pc
        else:
            theta_in = min(1.0, h2 / (cn[0] if u >= 0.0 else cn[n - 1]))
    lo = np.empty(n)
    di = np.empty(n)
    up = np.empty(n)
    rhs = np.empty(n)
    g = np.empty(n)
    fw = np.zeros(n)
    fe = np.zeros(n)
    aw = np.zeros(n)
    ae = np.zeros(n)
    contact = 0.0
    for k in range(n):
        hn = h + dn[k]
        i, f = ring_locate(lnh0, inv, nt, hn / sigma)
        g[k] = ring_at(tab, RING_SLOPE, i, f) * hdot * wn[k]
        if i < nt - 2 or f < 1.0:
            contact += math.exp(ring_at(tab, RING_LN_PC, i, f)) * wn[k]
        if k < n - 1:
            ae[k] = a[k]
            fe[k] = 0.5 * u * c[k]
        if k > 0:
            aw[k] = a[k - 1]
            fw[k] = fe[k - 1]
    for k in range(n):
        lo[k] = -aw[k]
        up[k] = -ae[k]
        di[k] = aw[k] + ae[k]
        rhs[k] = -(fe[k] - fw[k]) - g[k]
    if model == 0:
        pp, act2, _, status = lcp_tridiag(lo, di, up, rhs, fixed, pfix, False, act, n + 10)
        if status != 0:
            return 0.0, contact, status
        for k in range(n):
            act[k] = act2[k]
            p[k] = (0.0 if act2[k] else pp[k]) + pc
            theta[k] = wet[k] if dry[k] else 1.0
    else:
        yfix = np.zeros(n)
        if u >= 0.0:
            yfix[0] = theta_in - 1.0
        else:
            yfix[n - 1] = theta_in - 1.0
        pp, th, cav, _, status = mass_conserving_tridiag(
            aw, ae, di, fw, fe, g, rhs, u >= 0.0, fixed, pfix, yfix, False, act, n + 10
        )
        if status != 0:
            # the warm cavitated set failed (one a closing squeeze film without
            # sliding cannot keep, or a far move of a starved inlet): start cold,
            # from the full film, then from the Reynolds set as
            # solver.lubrication.reynolds does
            act[:] = False
            pp, th, cav, _, status = mass_conserving_tridiag(
                aw, ae, di, fw, fe, g, rhs, u >= 0.0, fixed, pfix, yfix, False, act, n + 10
            )
        if status != 0:
            _, act2, _, status = lcp_tridiag(lo, di, up, rhs, fixed, pfix, False, act, n + 10)
            if status != 0:
                return 0.0, contact, status
            pp, th, cav, _, status = mass_conserving_tridiag(
                aw, ae, di, fw, fe, g, rhs, u >= 0.0, fixed, pfix, yfix, False, act2, n + 10
            )
        if status != 0:
            return 0.0, contact, status
        for k in range(n):
            act[k] = cav[k]
            p[k] = pp[k] + pc
            theta[k] = th[k]
    load = 0.0
    for k in range(n):
        load += (p[k] - pback) * wn[k]
    return load, contact, 0


@njit(cache=True, nogil=True, error_model="numpy")
def ring_land_friction(
    h, u, dn, df, dz, tab, lnh0, inv, sigma, eta, einf, rc, m, thin, model, act, theta, p, a, c
):  # fmt: skip
    """Hydrodynamic shear on the liner along ``+z`` per unit circumference [N/m]
    at the solution left by :func:`ring_land_solve` (film fraction swept in the
    ruptured zone for the Reynolds model, as :func:`solver.rings.reynolds_film_fraction`),
    the oil as there."""
    n = dn.shape[0]
    nt = tab.shape[1]
    if model == 0 and u != 0.0:
        if u > 0.0:
            for k in range(1, n):
                if act[k]:
                    q = 0.5 * u * c[k - 1] * theta[k - 1] - a[k - 1] * (p[k] - p[k - 1])
                    if k < n - 1:
                        theta[k] = min(1.0, max(q, 0.0) / (0.5 * u * c[k]))
        else:
            for k in range(n - 2, -1, -1):
                if act[k]:
                    q = 0.5 * (-u) * c[k] * theta[k + 1] - a[k] * (p[k] - p[k + 1])
                    if k > 0:
                        theta[k] = min(1.0, max(q, 0.0) / (0.5 * (-u) * c[k - 1]))
    total = 0.0
    for j in range(n - 1):
        hf = h + df[j]
        i, f = ring_locate(lnh0, inv, nt, hf / sigma)
        th = theta[j] if u >= 0.0 else theta[j + 1]
        ef = oil_cross(eta, einf, u / hf, rc, m) if thin else eta
        couette = (
            -ef * u / hf * (ring_at(tab, RING_PHI_F, i, f) + ring_at(tab, RING_PHI_FS, i, f)) * th
        )
        total += couette * dz[j] - ring_at(tab, RING_PHI_FP, i, f) * 0.5 * hf * (p[j + 1] - p[j])
    return total


@njit(cache=True, nogil=True, error_model="numpy")
def ring_balance(
    x, h1, h2, steady, dt, u, k, pa, pb, pback, load, dn, df, wn, dz, tab, lnh0, inv, sigma,
    eta, einf, rc, m, thin, h_oil, model, act, theta, p, a, c,
):  # fmt: skip
    """Radial-balance residual of the ring at ``h_m = exp(x)`` (step ``k``),
    normalised by the load scale; returns ``(r, hdot, hydro, contact, status)``."""
    h = math.exp(x)
    hdot = 0.0 if steady else (3.0 * h - 4.0 * h1 + h2) / (2.0 * dt)
    hydro = 0.0
    contact = 0.0
    scale = load
    for j in range(dn.shape[0]):
        fl, fc, st = ring_land_solve(
            h, hdot, u, pa[j, k], pb[j, k], pback[k], dn[j], df[j], wn[j], dz[j], tab, lnh0,
            inv, sigma, eta, einf, rc, m, thin, h_oil, model, act[j], theta[j], p[j], a[j],
            c[j],
        )  # fmt: skip
        if st != 0:
            return 0.0, hdot, hydro, contact, st
        hydro += fl
        contact += fc
        scale += abs(pa[j, k] - pb[j, k]) * np.sum(wn[j])
    return (hydro + contact - load) / scale, hdot, hydro, contact, 0


@njit(cache=True, nogil=True, error_model="numpy")
def ring_march(
    u_arr, pa, pb, pback, dt, load, dn, df, wn, dz, tab, lnh0, inv, sigma, eta, einf, rc, m,
    thin, mu_f, h_oil, model, hist, steady_first, tol, xtol, max_iter, x_lo, x_hi, out,
):  # fmt: skip
    """March one ring over the steps of ``u_arr`` (liner speed in the ring frame).

    The oil per step ``k``: ``eta[k]`` on every face, or with ``thin`` the Cross law
    from ``eta[k]`` to ``einf[k]`` (critical rate ``rc[k]``, exponent ``m``) at each
    face's ``|u|/h`` (:class:`solver.lubrication.oil.FilmViscosity`).

    ``hist`` holds ``ln h_m`` at the two steps before the first. ``out`` rows:
    ``h_m, dh_m/dt, hydro, contact, shear friction, boundary friction, spare``
    (forces per unit circumference, frictions on the liner along ``+z``).
    Returns ``(status, step, worst residual, most iterations)``: status 0 ok,
    1 no convergence, 2 no film below ``x_hi``, 3 none above ``x_lo``, ``10 +`` a
    Reynolds kernel status.
    """
    nl, n = dn.shape
    nsteps = u_arr.shape[0]
    act = np.zeros((nl, n), dtype=np.bool_)
    theta = np.ones((nl, n))
    p = np.zeros((nl, n))
    a = np.zeros((nl, n - 1))
    c = np.zeros((nl, n - 1))
    x1 = hist[0]
    x2 = hist[1]
    slope = -2.0
    worst = 0.0
    most = 0
    for k in range(nsteps):
        u = u_arr[k]
        steady = steady_first and k == 0
        h1 = math.exp(x1)
        h2 = math.exp(x2)
        x = x1 if steady else min(max(2.0 * x1 - x2, x_lo), x_hi)
        ek, ik, rk = eta[k], einf[k], rc[k]
        r, hdot, hydro, contact, st = ring_balance(
            x, h1, h2, steady, dt, u, k, pa, pb, pback, load, dn, df, wn, dz, tab, lnh0, inv,
            sigma, ek, ik, rk, m, thin, h_oil, model, act, theta, p, a, c,
        )  # fmt: skip
        if st != 0:
            return 10 + st, k, 0.0, most
        xa = x_lo
        xb = x_hi
        have_a = False  # a point with r > 0 (film too thin)
        have_b = False  # a point with r < 0
        if r > 0.0:
            xa, have_a = x, True
        elif r < 0.0:
            xb, have_b = x, True
        it = 0
        done = abs(r) <= tol
        width1 = np.inf  # the bracket's width one iteration ago
        while not done:
            it += 1
            if it > max_iter:
                return 1, k, abs(r), it
            s = slope if slope < 0.0 else -2.0
            dx = -r / s
            dx = min(max(dx, -1.0), 1.0)
            xn = x + dx
            if have_a and have_b:
                width = xb - xa
                # bisect when the step leaves the bracket or the last one did not
                # halve it (a steep or broken residual: the starved inlet)
                if not (xa < xn < xb) or width > 0.5 * width1:
                    xn = 0.5 * (xa + xb)
                width1 = width
            else:
                if xn <= x_lo:
                    if x <= x_lo:
                        return 3, k, abs(r), it
                    xn = x_lo
                if xn >= x_hi:
                    if x >= x_hi:
                        return 2, k, abs(r), it
                    xn = x_hi
            rn, hdot, hydro, contact, st = ring_balance(
                xn, h1, h2, steady, dt, u, k, pa, pb, pback, load, dn, df, wn, dz, tab, lnh0,
                inv, sigma, ek, ik, rk, m, thin, h_oil, model, act, theta, p, a, c,
            )  # fmt: skip
            if st != 0:
                return 10 + st, k, abs(r), it
            if xn != x:
                sn = (rn - r) / (xn - x)
                if sn < 0.0:
                    slope = sn
            x = xn
            r = rn
            if r > 0.0:
                xa, have_a = x, True
            elif r < 0.0:
                xb, have_b = x, True
            if abs(r) <= tol:
                done = True
            elif have_a and have_b and xb - xa <= xtol:
                done = True
        worst = max(worst, abs(r))
        most = max(most, it)
        h = math.exp(x)
        shear = 0.0
        for j in range(nl):
            shear += ring_land_friction(
                h, u, dn[j], df[j], dz[j], tab, lnh0, inv, sigma, ek, ik, rk, m, thin, model,
                act[j], theta[j], p[j], a[j], c[j],
            )  # fmt: skip
        out[0, k] = h
        out[1, k] = hdot
        out[2, k] = hydro
        out[3, k] = contact
        out[4, k] = shear
        out[5, k] = -mu_f * contact * (1.0 if u > 0.0 else (-1.0 if u < 0.0 else 0.0))
        out[6, k] = r
        if steady:
            x2 = x
        else:
            x2 = x1
        x1 = x
    return 0, nsteps, worst, most


def ring_table_ref(tab, row, lnh0, inv, H):
    """Reference of :func:`ring_locate` with :func:`ring_at`: ``numpy.interp`` in
    ``ln H`` on the table's nodes, held at both ends."""
    n = tab.shape[1]
    nodes = lnh0 + np.arange(n) / inv
    return float(np.interp(math.log(H), nodes, tab[row]))


def ring_march_ref(
    balance, friction, u_arr, mu_f, hist, steady_first, tol, xtol, max_iter, x_lo, x_hi
):
    """Reference of :func:`ring_march`: the same bracketed secant iteration on
    ``x = ln h_m`` at each step, in plain Python, on any land model.

    ``balance(x, h1, h2, steady, k)`` returns ``(r, hdot, hydro, contact)`` (the
    residual over the load scale, the squeeze rate, the film and asperity loads per
    unit circumference) at ``h_m = exp(x)``, step ``k`` with the two previous films
    ``h1``, ``h2``; ``friction(h, u, k)`` the hydrodynamic shear on the liner at the
    state the last call of ``balance`` left. Returns ``(status, step, worst residual,
    most iterations, out)``, ``out`` rows as in :func:`ring_march`.
    """
    nsteps = len(u_arr)
    out = np.zeros((7, nsteps))
    x1, x2 = hist[0], hist[1]
    slope = -2.0
    worst = 0.0
    most = 0
    for k in range(nsteps):
        u = u_arr[k]
        steady = steady_first and k == 0
        h1, h2 = math.exp(x1), math.exp(x2)
        x = x1 if steady else min(max(2.0 * x1 - x2, x_lo), x_hi)
        r, hdot, hydro, contact = balance(x, h1, h2, steady, k)
        xa, xb = x_lo, x_hi
        have_a = r > 0.0
        have_b = r < 0.0
        if have_a:
            xa = x
        if have_b:
            xb = x
        it = 0
        done = abs(r) <= tol
        width1 = math.inf
        while not done:
            it += 1
            if it > max_iter:
                return 1, k, abs(r), it, out
            s = slope if slope < 0.0 else -2.0
            xn = x + min(max(-r / s, -1.0), 1.0)
            if have_a and have_b:
                width = xb - xa
                if not (xa < xn < xb) or width > 0.5 * width1:
                    xn = 0.5 * (xa + xb)
                width1 = width
            else:
                if xn <= x_lo:
                    if x <= x_lo:
                        return 3, k, abs(r), it, out
                    xn = x_lo
                if xn >= x_hi:
                    if x >= x_hi:
                        return 2, k, abs(r), it, out
                    xn = x_hi
            rn, hdot, hydro, contact = balance(xn, h1, h2, steady, k)
            if xn != x and (rn - r) / (xn - x) < 0.0:
                slope = (rn - r) / (xn - x)
            x, r = xn, rn
            if r > 0.0:
                xa, have_a = x, True
            elif r < 0.0:
                xb, have_b = x, True
            done = abs(r) <= tol or (have_a and have_b and xb - xa <= xtol)
        worst = max(worst, abs(r))
        most = max(most, it)
        h = math.exp(x)
        out[:, k] = (h, hdot, hydro, contact, friction(h, u, k), -mu_f * contact * np.sign(u), r)
        x2 = x if steady else x1
        x1 = x
    return 0, nsteps, worst, most, out


# --- blow-by labyrinth ---
#
# The orifice-volume chain of solver.rings.blowby: the end-gap orifice (isentropic,
# choked, a straight line to zero flow near equal pressures) and one cycle of
# backward Euler on the land pressures. Plain references: ``blowby_psi_ref``,
# ``blowby_orifice_ref``, ``labyrinth_cycle_ref`` (dense Newton solves);
# tests/solver/rings/test_kernels.py holds each pair together.

BLOWBY_LINEAR_BAND = 1.0e-4
"""Pressure ratios within this of 1 use a straight line to zero flow instead of the
isentropic law, whose slope is infinite at equal pressures (Newton needs a finite
Jacobian). The flow there is below 1.5 % of the choked flow."""


@njit(cache=True, nogil=True, error_model="numpy")
def blowby_psi(r, kappa):
    """The orifice's dimensionless mass flux ``psi(r)``, ``r = p_down/p_up <= 1``, and
    ``dpsi/dr`` (:func:`solver.rings.blowby.orifice_mass_flow`). Reference:
    :func:`blowby_psi_ref`."""
    rc = (2.0 / (kappa + 1.0)) ** (kappa / (kappa - 1.0))
    k = 2.0 * kappa / (kappa - 1.0)
    a = 2.0 / kappa
    c = (kappa + 1.0) / kappa
    if r <= rc:
        choked = math.sqrt(kappa) * (2.0 / (kappa + 1.0)) ** ((kappa + 1.0) / (2.0 * (kappa - 1.0)))
        return choked, 0.0
    if r >= 1.0 - BLOWBY_LINEAR_BAND:
        x = 1.0 - BLOWBY_LINEAR_BAND
        edge = math.sqrt(max(k * (x**a - x**c), 0.0))
        return edge * (1.0 - r) / BLOWBY_LINEAR_BAND, -edge / BLOWBY_LINEAR_BAND
    psi = math.sqrt(max(k * (r**a - r**c), 0.0))
    return psi, k * (a * r ** (a - 1.0) - c * r ** (c - 1.0)) / (2.0 * psi)


@njit(cache=True, nogil=True, error_model="numpy")
def blowby_orifice(p1, p2, coef, kappa):
    """Flow from side 1 to side 2 and its derivatives ``(m, dm/dp1, dm/dp2)``;
    ``coef = Cd A / sqrt(R T)``. References: :func:`blowby_orifice_ref`,
    :func:`solver.rings.blowby.orifice_mass_flow`."""
    if coef == 0.0:
        return 0.0, 0.0, 0.0
    if p1 >= p2:
        hi, lo, sign = p1, p2, 1.0
    else:
        hi, lo, sign = p2, p1, -1.0
    r = lo / hi
    psi, dpsi = blowby_psi(r, kappa)
    m = coef * hi * psi
    d_hi = coef * (psi - r * dpsi)
    d_lo = coef * dpsi
    if sign > 0.0:
        return m, d_hi, d_lo
    return -m, -d_lo, -d_hi


@njit(cache=True, nogil=True, error_model="numpy")
def labyrinth_cycle(p_top, p_bottom, coef, cap, dt, kappa, p0, pressures, flows):
    """One cycle of backward Euler from the land pressures ``p0``; fills
    ``pressures`` and ``flows``. Returns ``(status, step)``, status 1 if Newton
    failed at ``step``. Reference: :func:`labyrinth_cycle_ref`."""
    n = p_top.shape[0]
    m = cap.shape[0]
    nr = coef.shape[0]
    p = p0.copy()
    ext = np.empty(nr + 1)
    fl = np.empty(nr)
    da = np.empty(nr)
    db = np.empty(nr)
    lo = np.empty(max(m, 1))
    di = np.empty(max(m, 1))
    up = np.empty(max(m, 1))
    g = np.empty(max(m, 1))
    for step in range(n):
        old = p.copy()
        ext[0] = p_top[step]
        ext[nr] = p_bottom
        pmin = min(p_top[step], p_bottom)
        pmax = max(p_top[step], p_bottom)
        for k in range(m):
            pmin = min(pmin, old[k])
            pmax = max(pmax, old[k])
        converged = m == 0
        for _ in range(100):
            if m == 0:
                break
            for k in range(m):
                ext[k + 1] = p[k]
            for i in range(nr):
                fl[i], da[i], db[i] = blowby_orifice(ext[i], ext[i + 1], coef[i], kappa)
            gmax = 0.0
            for k in range(m):
                # land k lies between ring k (inflow) and ring k + 1 (outflow)
                g[k] = cap[k] * (p[k] - old[k]) / dt - fl[k] + fl[k + 1]
                di[k] = cap[k] / dt - db[k] + da[k + 1]
                lo[k] = -da[k] if k > 0 else 0.0
                up[k] = db[k + 1] if k < m - 1 else 0.0
                gmax = max(gmax, abs(g[k]) * dt / cap[k])
            dp = tridiag_solve(lo[:m], di[:m], up[:m], -g[:m])
            worst = 0.0
            for k in range(m):
                new = min(max(p[k] + dp[k], pmin), pmax)
                worst = max(worst, abs(new - p[k]))
                p[k] = new
            if worst <= 1e-12 * pmax and gmax <= 1e-9 * pmax:
                converged = True
                break
        if not converged:
            return 1, step
        for k in range(m):
            ext[k + 1] = p[k]
            pressures[k, step] = p[k]
        for i in range(nr):
            flows[i, step] = blowby_orifice(ext[i], ext[i + 1], coef[i], kappa)[0]
    return 0, n


def blowby_psi_ref(r, kappa):
    """Reference of :func:`blowby_psi`: the three branches of the flux written out,
    the derivative by the chain rule."""
    rc = (2.0 / (kappa + 1.0)) ** (kappa / (kappa - 1.0))
    if r <= rc:
        return math.sqrt(kappa) * (2.0 / (kappa + 1.0)) ** (
            (kappa + 1.0) / (2.0 * (kappa - 1.0))
        ), 0.0

    def psi2(x):
        return 2.0 * kappa / (kappa - 1.0) * (x ** (2.0 / kappa) - x ** ((kappa + 1.0) / kappa))

    def dpsi2(x):
        k = 2.0 * kappa / (kappa - 1.0)
        return k * (
            2.0 / kappa * x ** (2.0 / kappa - 1.0) - (kappa + 1.0) / kappa * x ** (1.0 / kappa)
        )

    band = BLOWBY_LINEAR_BAND
    if r >= 1.0 - band:
        edge = math.sqrt(max(psi2(1.0 - band), 0.0))
        return edge * (1.0 - r) / band, -edge / band
    psi = math.sqrt(max(psi2(r), 0.0))
    return psi, dpsi2(r) / (2.0 * psi)


def blowby_orifice_ref(p1, p2, coef, kappa):
    """Reference of :func:`blowby_orifice`: ``m = coef p_up psi(p_down/p_up)`` signed
    from side 1 to side 2, and its derivatives by the quotient rule."""
    if coef == 0.0:
        return 0.0, 0.0, 0.0
    hi, lo = max(p1, p2), min(p1, p2)
    r = lo / hi
    psi, dpsi = blowby_psi_ref(r, kappa)
    m = coef * hi * psi
    d_hi = coef * psi + coef * hi * dpsi * (-lo / hi**2)
    d_lo = coef * hi * dpsi / hi
    if p1 >= p2:
        return m, d_hi, d_lo
    return -m, -d_lo, -d_hi


def labyrinth_cycle_ref(p_top, p_bottom, coef, cap, dt, kappa, p0, pressures, flows):
    """Reference of :func:`labyrinth_cycle`: the same backward-Euler Newton steps with
    the land balances as numpy vectors and a dense ``numpy.linalg.solve``."""
    n = len(p_top)
    m = len(cap)
    nr = len(coef)
    p = np.array(p0, float)
    cap = np.asarray(cap, float)
    for step in range(n):
        old = p.copy()
        pmin = min(p_top[step], p_bottom, *old)
        pmax = max(p_top[step], p_bottom, *old)
        converged = m == 0
        for _ in range(100 if m else 0):
            ext = np.concatenate([[p_top[step]], p, [p_bottom]])
            fl, da, db = np.array(
                [blowby_orifice_ref(ext[i], ext[i + 1], coef[i], kappa) for i in range(nr)]
            ).T
            g = cap * (p - old) / dt - fl[:m] + fl[1:]
            jac = np.diag(cap / dt - db[:m] + da[1:])
            jac += np.diag(-da[1:m], -1) + np.diag(db[1:m], 1)
            new = np.clip(p + np.linalg.solve(jac, -g), pmin, pmax)
            worst = float(np.max(np.abs(new - p)))
            p = new
            if worst <= 1e-12 * pmax and np.max(np.abs(g) * dt / cap) <= 1e-9 * pmax:
                converged = True
                break
        if not converged:
            return 1, step
        ext = np.concatenate([[p_top[step]], p, [p_bottom]])
        pressures[:, step] = p
        flows[:, step] = [
            blowby_orifice_ref(ext[i], ext[i + 1], coef[i], kappa)[0] for i in range(nr)
        ]
    return 0, n


# --- bearing mobility ---
#
# Booker's mobility method of solver.bearings.mobility: the map's stretched angle, its
# periodic Catmull-Rom bicubic interpolation, the squeeze velocity it gives and the
# fixed-step BDF2 orbit. Plain references: ``map_interp_ref`` (padded numpy tables)
# and ``mobility_cycles_ref`` (numpy Newton); tests/solver/lubrication/
# test_kernels_bearings.py holds each pair together.

MAP_STRETCH_POWER = 0.5
"""``k = tan(phi_s/2)^MAP_STRETCH_POWER`` of :func:`map_stretch` (part of every
map's cache key, solver.bearings.mobility.STRETCH_POWER)."""
MAP_LOG_M, MAP_TURN, MAP_LOG_P, MAP_TORQUE, MAP_COUETTE, MAP_SIDE, MAP_COUETTE_FULL = range(7)
"""Tables of a mobility map, stacked in this order (solver.bearings.mobility.MobilityMap); the
oil's maps (solver.bearings.mobility.OilMap) add the Couette integrals with the film fraction
and of the full film, and the side flow."""


@njit(cache=True, nogil=True, error_model="numpy")
def map_stretch(eps):
    """``k`` of the map's angular coordinate ``eta``: ``tan(gamma/2) = k tan(eta/2)``.

    Towards the wall the load angle is squeezed into a few degrees either side of
    the line of centres (a radial squeeze needs the load almost along it), so the
    map's nodes crowd there: ``k = sqrt(tan(phi_s/2))`` with ``phi_s`` the short-bearing
    attitude angle, ``tan phi_s = pi sqrt(1 - eps^2) / (4 eps)``; 1 (uniform) at the
    centre, 0.31 at ``eps = 0.98`` (nodes 1.5 deg apart at ``gamma = 0``, 16 deg at pi).
    """
    e = min(max(eps, 0.0), 1.0)
    phi = math.atan2(math.pi * math.sqrt(1.0 - e * e), 4.0 * e)
    return math.tan(0.5 * phi) ** MAP_STRETCH_POWER


@njit(cache=True, nogil=True, error_model="numpy")
def map_eta_of_gamma(gamma, k):
    """The map's angle ``eta`` in ``[0, 2 pi)`` of the load angle ``gamma``:
    ``tan(gamma/2) = k tan(eta/2)`` (inverse: solver.bearings.mobility._gamma_of_eta)."""
    g = gamma % (2.0 * math.pi)
    return 2.0 * math.atan2(math.sin(0.5 * g), k * math.cos(0.5 * g))


@njit(cache=True, nogil=True, error_model="numpy")
def _map_cr(t):
    """Catmull-Rom weights of the nodes -1, 0, 1, 2 at ``t`` in [0, 1]."""
    t2 = t * t
    t3 = t2 * t
    return (
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    )


@njit(cache=True, nogil=True, error_model="numpy")
def map_stencil(xi, gamma, xi_max, n_xi, n_g):
    """Row, column and weights of the bicubic stencil at ``(xi, gamma)``."""
    x = min(max(xi, 0.0), xi_max)
    fx = x / xi_max * (n_xi - 1)
    i = min(int(fx), n_xi - 2)
    eps = 1.0 - math.exp(-x)
    fg = map_eta_of_gamma(gamma, map_stretch(eps)) / (2.0 * math.pi) * n_g
    j = int(fg)
    return i, j, _map_cr(fx - i), _map_cr(fg - j)


@njit(cache=True, nogil=True, error_model="numpy")
def map_apply(tables, q, i, j, wx, wg):
    """The 4 x 4 stencil of :func:`map_stencil` on ``tables[q]``: periodic in the
    angle, linear ghost rows beyond both ends of ``xi``."""
    n_xi = tables.shape[1]
    n_g = tables.shape[2]
    out = 0.0
    for a in range(4):
        ii = i - 1 + a
        row = 0.0
        for b in range(4):
            jj = (j - 1 + b) % n_g
            if ii < 0:
                v = 2.0 * tables[q, 0, jj] - tables[q, 1, jj]
            elif ii >= n_xi:
                v = 2.0 * tables[q, n_xi - 1, jj] - tables[q, n_xi - 2, jj]
            else:
                v = tables[q, ii, jj]
            row += wg[b] * v
        out += wx[a] * row
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def map_interp(tables, q, xi, gamma, xi_max):
    """Catmull-Rom bicubic interpolation of ``tables[q]`` at ``(xi, gamma)``: the
    table is uniform in ``xi`` and in the stretched angle ``eta`` (:func:`map_stretch`),
    periodic over ``[0, 2 pi)``; ``xi`` clamped to the table with linear ghost rows
    at both ends."""
    i, j, wx, wg = map_stencil(xi, gamma, xi_max, tables.shape[1], tables.shape[2])
    return map_apply(tables, q, i, j, wx, wg)


def map_interp_ref(tables, q, xi, gamma, xi_max):
    """Reference of :func:`map_interp`: the same Catmull-Rom weights, padded numpy tables."""
    tab = np.asarray(tables[q], float)
    pad = np.vstack([2 * tab[:1] - tab[1:2], tab, 2 * tab[-1:] - tab[-2:-1]])
    n_xi, n_g = tab.shape
    fx = min(max(xi, 0.0), xi_max) / xi_max * (n_xi - 1)
    i = min(int(fx), n_xi - 2)
    t = fx - i
    eps = 1.0 - math.exp(-min(max(xi, 0.0), xi_max))
    k = math.tan(0.5 * math.atan2(math.pi * math.sqrt(1 - eps * eps), 4 * eps)) ** MAP_STRETCH_POWER
    g = gamma % (2 * math.pi)
    fg = 2 * math.atan2(math.sin(g / 2), k * math.cos(g / 2)) / (2 * math.pi) * n_g
    j = int(fg)
    s = fg - j

    def w(x):
        return 0.5 * np.array(
            [-(x**3) + 2 * x**2 - x, 3 * x**3 - 5 * x**2 + 2, -3 * x**3 + 4 * x**2 + x, x**3 - x**2]
        )

    rows = pad[i : i + 4][:, [(j - 1 + b) % n_g for b in range(4)]]
    return float(w(t) @ rows @ w(s))


@njit(cache=True, nogil=True, error_model="numpy")
def map_interp_many(tables, xi, gamma, xi_max):
    """Every table at each point ``(xi[k], gamma[k])``, ``(n_tables, n)``; one
    :func:`map_stencil` per point, as :func:`map_interp` each."""
    out = np.empty((tables.shape[0], xi.size))
    for k in range(xi.size):
        i, j, wx, wg = map_stencil(xi[k], gamma[k], xi_max, tables.shape[1], tables.shape[2])
        for q in range(tables.shape[0]):
            out[q, k] = map_apply(tables, q, i, j, wx, wg)
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_velocity(tables, xi_max, scale, ex, ey, wx, wy, w_rel):
    """``de/dt`` [1/s] at ``e`` under the load ``(wx, wy)``: the mean surface speed's
    rotation plus the map's squeeze velocity, ``scale = c^2 / (eta R^4)``."""
    vx = -0.5 * w_rel * ey
    vy = 0.5 * w_rel * ex
    wm = math.hypot(wx, wy)
    if wm == 0.0:
        return vx, vy
    eps = math.hypot(ex, ey)
    psi = math.atan2(ey, ex) if eps > 1e-14 else 0.0
    phi = math.atan2(wy, wx)
    xi = -math.log1p(-min(eps, 1.0 - 1e-12))
    gamma = phi - psi
    i, j, cx, cg = map_stencil(xi, gamma, xi_max, tables.shape[1], tables.shape[2])
    mag = scale * wm * math.exp(map_apply(tables, MAP_LOG_M, i, j, cx, cg))
    ang = phi + map_apply(tables, MAP_TURN, i, j, cx, cg)
    return vx + mag * math.cos(ang), vy + mag * math.sin(ang)


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_residual(tables, xi_max, p, ex, ey):
    """BDF residual ``(e - h_e)/bdt - de/dt(e, W - m c a(e))`` of one step, with the
    step's constants ``p = (scale, c, m, hx, hy, hdx, hdy, bdt, wx, wy, w_rel, om, omd)``."""
    scale, c, m, hx, hy, hdx, hdy, bdt, wx, wy, w_rel, om, omd = p
    edx = (ex - hx) / bdt
    edy = (ey - hy) / bdt
    ax = (edx - hdx) / bdt - 2.0 * om * edy - omd * ey - om * om * ex
    ay = (edy - hdy) / bdt + 2.0 * om * edx + omd * ex - om * om * ey
    vx, vy = mobility_velocity(
        tables, xi_max, scale, ex, ey, wx - m * c * ax, wy - m * c * ay, w_rel
    )
    return edx - vx, edy - vy


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_cycles(tables, xi_max, scale, c, m, load_x, load_y, w_rel, om, omd, dt, substeps,
                    eps_max, cap, orbit_tol, max_cycles, newton_tol, max_newton):  # fmt: skip
    """Fixed-step BDF2 orbit from the centred journal, whole cycles until it repeats.

    The duty arrays hold one cycle on the step grid (``substeps`` steps per output
    point, the first at the cycle's start); ``dt`` is the step [s]. Each step is a
    chord Newton iteration (the difference Jacobian of the predictor, refreshed
    where the iteration contracts slowly). Returns ``(e, de/dt, cycles, residual,
    status, where)`` with ``e``, ``de/dt`` at the output points; ``status`` 0
    converged, 1 film collapse (``residual`` is then the eccentricity ratio
    reached), 2 Newton failure, 3 no repeat; ``where`` the step index of a failure.
    """
    n = load_x.size
    n_out = n // substeps
    e_out = np.zeros((n_out, 2))
    d_out = np.zeros((n_out, 2))
    prev = np.full((n_out, 2), np.inf)
    e0x = e0y = e1x = e1y = d0x = d0y = d1x = d1y = 0.0
    started = False
    residual = np.inf
    h = 1e-7
    for cycle in range(1, max_cycles + 1):
        for k in range(n):
            if k % substeps == 0:
                o = k // substeps
                e_out[o, 0] = e1x
                e_out[o, 1] = e1y
                d_out[o, 0] = d1x
                d_out[o, 1] = d1y
            kk = (k + 1) % n
            a1, a2, b = (4.0 / 3.0, -1.0 / 3.0, 2.0 / 3.0) if started else (1.0, 0.0, 1.0)
            hx = a1 * e1x + a2 * e0x
            hy = a1 * e1y + a2 * e0y
            p = (scale, c, m, hx, hy, a1 * d1x + a2 * d0x, a1 * d1y + a2 * d0y, b * dt,
                 load_x[kk], load_y[kk], w_rel[kk], om[kk], omd[kk])  # fmt: skip
            # predictor: linear extrapolation
            x = 2.0 * e1x - e0x if started else e1x
            y = 2.0 * e1y - e0y if started else e1y
            ok = False
            fresh = True
            last = np.inf
            i11 = i12 = i21 = i22 = 0.0
            for _ in range(max_newton):
                r = math.hypot(x, y)
                if r > cap:
                    x *= cap / r
                    y *= cap / r
                fx, fy = mobility_residual(tables, xi_max, p, x, y)
                if fresh:
                    gx1, gy1 = mobility_residual(tables, xi_max, p, x + h, y)
                    gx2, gy2 = mobility_residual(tables, xi_max, p, x, y + h)
                    j11 = (gx1 - fx) / h
                    j21 = (gy1 - fy) / h
                    j12 = (gx2 - fx) / h
                    j22 = (gy2 - fy) / h
                    det = j11 * j22 - j12 * j21
                    if det == 0.0 or not math.isfinite(det):
                        break
                    i11, i12, i21, i22 = j22 / det, -j12 / det, -j21 / det, j11 / det
                    fresh = False
                dx = -(i11 * fx + i12 * fy)
                dy = -(i21 * fx + i22 * fy)
                x += dx
                y += dy
                size = math.hypot(dx, dy)
                if size < newton_tol:
                    ok = True
                    break
                fresh = size > 0.25 * last
                last = size
            if not ok:
                return e_out, d_out, cycle, residual, 2, k
            if math.hypot(x, y) > eps_max:
                return e_out, d_out, cycle, math.hypot(x, y), 1, k
            e0x, e0y, d0x, d0y = e1x, e1y, d1x, d1y
            d1x = (x - hx) / p[7]
            d1y = (y - hy) / p[7]
            e1x, e1y = x, y
            started = True
        residual = 0.0
        for o in range(n_out):
            residual = max(residual, abs(e_out[o, 0] - prev[o, 0]), abs(e_out[o, 1] - prev[o, 1]))
        if residual < orbit_tol:
            return e_out, d_out, cycle, residual, 0, 0
        prev[:, :] = e_out
    return e_out, d_out, max_cycles, residual, 3, 0


def mobility_cycles_ref(
    tables,
    xi_max,
    scale,
    c,
    m,
    load_x,
    load_y,
    w_rel,
    om,
    omd,
    dt,
    substeps,
    eps_max,
    cap,
    orbit_tol,
    max_cycles,
    newton_tol,
    max_newton,
):
    """Plain-Python reference of :func:`mobility_cycles` (same scheme, numpy Newton
    with the same difference Jacobian, :func:`map_interp_ref`)."""

    def vel(ex, ey, wx, wy, wr):
        v = np.array([-0.5 * wr * ey, 0.5 * wr * ex])
        wm = math.hypot(wx, wy)
        if wm == 0.0:
            return v
        eps = math.hypot(ex, ey)
        psi = math.atan2(ey, ex) if eps > 1e-14 else 0.0
        phi = math.atan2(wy, wx)
        xi = -math.log1p(-min(eps, 1.0 - 1e-12))
        g = phi - psi
        mag = scale * wm * math.exp(map_interp_ref(tables, MAP_LOG_M, xi, g, xi_max))
        ang = phi + map_interp_ref(tables, MAP_TURN, xi, g, xi_max)
        return v + mag * np.array([math.cos(ang), math.sin(ang)])

    n = len(load_x)
    n_out = n // substeps
    e_out = np.zeros((n_out, 2))
    d_out = np.zeros((n_out, 2))
    prev = np.full((n_out, 2), np.inf)
    e0 = np.zeros(2)
    e1 = np.zeros(2)
    d0 = np.zeros(2)
    d1 = np.zeros(2)
    started = False
    residual = math.inf
    for cycle in range(1, max_cycles + 1):
        for k in range(n):
            if k % substeps == 0:
                e_out[k // substeps] = e1
                d_out[k // substeps] = d1
            kk = (k + 1) % n
            a1, a2, b = (4 / 3, -1 / 3, 2 / 3) if started else (1.0, 0.0, 1.0)
            he, hd, bdt = a1 * e1 + a2 * e0, a1 * d1 + a2 * d0, b * dt

            def res(e, he=he, hd=hd, bdt=bdt, kk=kk):
                ed = (e - he) / bdt
                a = (ed - hd) / bdt
                a = a + np.array(
                    [
                        -2 * om[kk] * ed[1] - omd[kk] * e[1] - om[kk] ** 2 * e[0],
                        2 * om[kk] * ed[0] + omd[kk] * e[0] - om[kk] ** 2 * e[1],
                    ]
                )
                w = np.array([load_x[kk], load_y[kk]]) - m * c * a
                return ed - vel(e[0], e[1], w[0], w[1], w_rel[kk])

            x = 2 * e1 - e0 if started else e1.copy()
            ok = False
            for _ in range(max_newton):
                r = math.hypot(*x)
                if r > cap:
                    x = x * cap / r
                f = res(x)
                dx1, dx2 = np.array([1e-7, 0.0]), np.array([0.0, 1e-7])
                jac = np.column_stack([(res(x + dx1) - f) / 1e-7, (res(x + dx2) - f) / 1e-7])
                dx = -np.linalg.solve(jac, f)
                x = x + dx
                if math.hypot(*dx) < newton_tol:
                    ok = True
                    break
            if not ok:
                return e_out, d_out, cycle, residual, 2, k
            if math.hypot(*x) > eps_max:
                return e_out, d_out, cycle, math.hypot(*x), 1, k
            e0, d0 = e1, d1
            d1 = (x - he) / bdt
            e1 = x
            started = True
        residual = float(np.max(np.abs(e_out - prev)))
        if residual < orbit_tol:
            return e_out, d_out, cycle, residual, 0, 0
        prev = e_out.copy()
    return e_out, d_out, max_cycles, residual, 3, 0


@njit(cache=True, nogil=True, error_model="numpy")
def _barus_load(field, qmax, a, wcos, wsin):
    """``|integral barus_ap(a q/q_max) (wcos, wsin)|`` of one unit film."""
    fr = 0.0
    ft = 0.0
    for i in range(field.shape[0]):
        for j in range(field.shape[1]):
            x = field[i, j]
            if x > 0.0:
                v = barus_ap(a * x / qmax)
                fr += v * wcos[i, j]
                ft += v * wsin[i, j]
    return math.hypot(fr, ft)


@njit(cache=True, nogil=True, error_model="numpy")
def oil_map_barus_amplitude(fields, wcos, wsin, abars):
    """The Barus amplitude of each unit film and load of the oil's map: for field
    ``fields[k]`` (``(n_dir, nx, nz)``, the dimensionless reduced pressure of a unit
    squeeze, peak ``Q_k``) and each ``abars[l] = alpha |W|/R^2 > 0``, the peak's
    ``a = alpha q_max`` with ``|integral barus_ap(a q/Q_k) (wcos, wsin)| = abars[l]``
    (:func:`barus_ap`; the load grows without bound in ``a``): bracketed by doubling,
    bisected to 1e-13. Returns ``(n_dir, n_abar)``. Reference:
    :func:`oil_map_barus_amplitude_ref`."""
    n_dir = fields.shape[0]
    out = np.zeros((n_dir, abars.size))
    for k in range(n_dir):
        field = fields[k]
        qmax = field.max()
        if qmax <= 0.0:
            continue
        for ll in range(abars.size):
            target = abars[ll]
            if target <= 0.0:
                continue
            lo = 0.0
            hi = 1.0
            while _barus_load(field, qmax, hi, wcos, wsin) < target:
                lo = hi
                hi *= 2.0
            for _ in range(200):
                if hi - lo <= 1e-13 * hi:
                    break
                mid = 0.5 * (lo + hi)
                if _barus_load(field, qmax, mid, wcos, wsin) < target:
                    lo = mid
                else:
                    hi = mid
            out[k, ll] = 0.5 * (lo + hi)
    return out


def oil_map_barus_amplitude_ref(fields, wcos, wsin, abars):
    """Reference of :func:`oil_map_barus_amplitude`: scipy's Brent root in ``a``, the
    held Barus law written out in numpy."""
    from scipy.optimize import brentq

    aq_hold = -math.expm1(-BARUS_HOLD)

    def ap(aq):
        return np.where(aq <= aq_hold, -np.log1p(-np.minimum(aq, aq_hold)),
                        BARUS_HOLD + (aq - aq_hold) * math.exp(BARUS_HOLD))  # fmt: skip

    out = np.zeros((fields.shape[0], len(abars)))
    for k, q in enumerate(fields):
        qmax = q.max()
        if qmax <= 0.0:
            continue
        x = np.where(q > 0.0, q / qmax, 0.0)

        def load(a, x=x):
            v = np.where(x > 0.0, ap(a * x), 0.0)
            return math.hypot(float(np.sum(v * wcos)), float(np.sum(v * wsin)))

        for ll, target in enumerate(abars):
            if target <= 0.0:
                continue
            hi = 1.0
            while load(hi) < target:
                hi *= 2.0
            out[k, ll] = brentq(lambda a, t=target: load(a) - t, 0.0, hi, xtol=1e-14)
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def oil_map_layer(abar, da, n_a):
    """Layers ``(i, i + 1)`` and the weight of the upper one at ``abar = alpha |W|/R^2``
    on layers ``da`` apart from 0; ``abar`` beyond the last layer is held there (the
    caller checks the reach, :class:`solver.bearings.mobility.OilMap`)."""
    if n_a == 1:
        return 0, 0, 0.0
    f = min(max(abar / da, 0.0), n_a - 1.0)
    i = min(int(f), n_a - 2)
    return i, i + 1, f - i


@njit(cache=True, nogil=True, error_model="numpy")
def oil_map_apply(tables, q, ia, ib, wa, i, j, wx, wg):
    """:func:`map_apply` of table ``q`` on the layered map ``tables`` ``(n_a, n_q, n_xi,
    n_g)``, linear between layers ``ia`` and ``ib`` (weight ``wa`` on ``ib``); one
    layer's value exactly when ``wa`` is 0."""
    va = map_apply(tables[ia], q, i, j, wx, wg)
    if wa == 0.0:
        return va
    return (1.0 - wa) * va + wa * map_apply(tables[ib], q, i, j, wx, wg)


@njit(cache=True, nogil=True, error_model="numpy")
def oil_map_interp_many(tables, xi, gamma, abar, xi_max, da):
    """Every table of the layered map at each point ``(xi[k], gamma[k], abar[k])``,
    ``(n_q, n)`` (:func:`map_interp_many` with the layers)."""
    nq = tables.shape[1]
    out = np.empty((nq, xi.size))
    for k in range(xi.size):
        i, j, wx, wg = map_stencil(xi[k], gamma[k], xi_max, tables.shape[2], tables.shape[3])
        ia, ib, wa = oil_map_layer(abar[k], da, tables.shape[0])
        for q in range(nq):
            out[q, k] = oil_map_apply(tables, q, ia, ib, wa, i, j, wx, wg)
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def oil_film_viscosity(eta0, einf, rc, m, thin, w_abs, radius, clearance, eps):
    """The one viscosity of the mobility method's film: the Cross law at the Couette
    rate of the least film, ``|w_rel| R / (c (1 - eps))`` (``eta0`` without ``thin``)."""
    if not thin:
        return eta0
    h_min = clearance * (1.0 - min(eps, 0.999))
    return oil_cross(eta0, einf, w_abs * radius / h_min, rc, m)


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_velocity_oil(tables, xi_max, da, oil, ex, ey, wx, wy, w_rel):
    """:func:`mobility_velocity` with the engine's oil: the map's layer at ``abar =
    alpha |W| / R^2`` (Barus) and the scale ``c^2/(eta R^4)`` with the film's Cross
    viscosity at the least film (:func:`oil_film_viscosity`). ``oil = (eta0, einf,
    rc, m, thin, radius, clearance, alpha)``."""
    eta0, einf, rc, m, thin, radius, clearance, alpha = oil
    vx = -0.5 * w_rel * ey
    vy = 0.5 * w_rel * ex
    wm = math.hypot(wx, wy)
    if wm == 0.0:
        return vx, vy
    eps = math.hypot(ex, ey)
    psi = math.atan2(ey, ex) if eps > 1e-14 else 0.0
    phi = math.atan2(wy, wx)
    xi = -math.log1p(-min(eps, 1.0 - 1e-12))
    gamma = phi - psi
    eta = oil_film_viscosity(eta0, einf, rc, m, thin > 0.0, abs(w_rel), radius, clearance, eps)
    scale = clearance * clearance / (eta * radius**4)
    i, j, cx, cg = map_stencil(xi, gamma, xi_max, tables.shape[2], tables.shape[3])
    ia, ib, wa = oil_map_layer(alpha * wm / (radius * radius), da, tables.shape[0])
    mag = scale * wm * math.exp(oil_map_apply(tables, MAP_LOG_M, ia, ib, wa, i, j, cx, cg))
    ang = phi + oil_map_apply(tables, MAP_TURN, ia, ib, wa, i, j, cx, cg)
    return vx + mag * math.cos(ang), vy + mag * math.sin(ang)


def mobility_velocity_oil_ref(tables, xi_max, da, oil, ex, ey, wx, wy, w_rel):
    """Reference of :func:`mobility_velocity_oil`: :func:`map_interp_ref` on the two
    layers, blended in numpy; the Cross law of solver.lubrication.oil."""
    from solver.lubrication.oil import cross

    eta0, einf, rc, m, thin, radius, clearance, alpha = oil
    v = np.array([-0.5 * w_rel * ey, 0.5 * w_rel * ex])
    wm = math.hypot(wx, wy)
    if wm == 0.0:
        return tuple(v)
    eps = math.hypot(ex, ey)
    psi = math.atan2(ey, ex) if eps > 1e-14 else 0.0
    phi = math.atan2(wy, wx)
    xi = -math.log1p(-min(eps, 1.0 - 1e-12))
    g = phi - psi
    eta = eta0
    if thin:
        eta = float(cross(eta0, einf, abs(w_rel) * radius / (clearance * (1 - min(eps, 0.999))),
                          rc, m))  # fmt: skip
    n_a = tables.shape[0]
    f = min(max(alpha * wm / radius**2 / da, 0.0), n_a - 1.0) if n_a > 1 else 0.0
    ia = min(int(f), max(n_a - 2, 0))
    wa = f - ia

    def read(q):
        va = map_interp_ref(tables[ia], q, xi, g, xi_max)
        if wa == 0.0:
            return va
        return (1 - wa) * va + wa * map_interp_ref(tables[ia + 1], q, xi, g, xi_max)

    mag = clearance**2 / (eta * radius**4) * wm * math.exp(read(MAP_LOG_M))
    ang = phi + read(MAP_TURN)
    return tuple(v + mag * np.array([math.cos(ang), math.sin(ang)]))


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_residual_oil(tables, xi_max, da, oil, p, ex, ey):
    """:func:`mobility_residual` with :func:`mobility_velocity_oil` (``p`` without its
    first entry, the scale, which the oil sets)."""
    _, c, m, hx, hy, hdx, hdy, bdt, wx, wy, w_rel, om, omd = p
    edx = (ex - hx) / bdt
    edy = (ey - hy) / bdt
    ax = (edx - hdx) / bdt - 2.0 * om * edy - omd * ey - om * om * ex
    ay = (edy - hdy) / bdt + 2.0 * om * edx + omd * ex - om * om * ey
    vx, vy = mobility_velocity_oil(
        tables, xi_max, da, oil, ex, ey, wx - m * c * ax, wy - m * c * ay, w_rel
    )
    return edx - vx, edy - vy


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_cycles_oil(tables, xi_max, da, oil, c, m, load_x, load_y, w_rel, om, omd, dt,
                        substeps, eps_max, cap, orbit_tol, max_cycles, newton_tol,
                        max_newton):  # fmt: skip
    """:func:`mobility_cycles` with the engine's oil (:func:`mobility_velocity_oil`):
    the same fixed-step BDF2, chord Newton and cycle test; the same returns.
    Reference: :func:`mobility_cycles` itself, which it equals on a one-layer map
    without shear thinning (``tests/solver/bearings/test_kernels.py``)."""
    n = load_x.size
    n_out = n // substeps
    e_out = np.zeros((n_out, 2))
    d_out = np.zeros((n_out, 2))
    prev = np.full((n_out, 2), np.inf)
    e0x = e0y = e1x = e1y = d0x = d0y = d1x = d1y = 0.0
    started = False
    residual = np.inf
    h = 1e-7
    for cycle in range(1, max_cycles + 1):
        for k in range(n):
            if k % substeps == 0:
                o = k // substeps
                e_out[o, 0] = e1x
                e_out[o, 1] = e1y
                d_out[o, 0] = d1x
                d_out[o, 1] = d1y
            kk = (k + 1) % n
            a1, a2, b = (4.0 / 3.0, -1.0 / 3.0, 2.0 / 3.0) if started else (1.0, 0.0, 1.0)
            hx = a1 * e1x + a2 * e0x
            hy = a1 * e1y + a2 * e0y
            p = (0.0, c, m, hx, hy, a1 * d1x + a2 * d0x, a1 * d1y + a2 * d0y, b * dt,
                 load_x[kk], load_y[kk], w_rel[kk], om[kk], omd[kk])  # fmt: skip
            x = 2.0 * e1x - e0x if started else e1x
            y = 2.0 * e1y - e0y if started else e1y
            ok = False
            fresh = True
            last = np.inf
            i11 = i12 = i21 = i22 = 0.0
            for _ in range(max_newton):
                r = math.hypot(x, y)
                if r > cap:
                    x *= cap / r
                    y *= cap / r
                fx, fy = mobility_residual_oil(tables, xi_max, da, oil, p, x, y)
                if fresh:
                    gx1, gy1 = mobility_residual_oil(tables, xi_max, da, oil, p, x + h, y)
                    gx2, gy2 = mobility_residual_oil(tables, xi_max, da, oil, p, x, y + h)
                    j11 = (gx1 - fx) / h
                    j21 = (gy1 - fy) / h
                    j12 = (gx2 - fx) / h
                    j22 = (gy2 - fy) / h
                    det = j11 * j22 - j12 * j21
                    if det == 0.0 or not math.isfinite(det):
                        break
                    i11, i12, i21, i22 = j22 / det, -j12 / det, -j21 / det, j11 / det
                    fresh = False
                dx = -(i11 * fx + i12 * fy)
                dy = -(i21 * fx + i22 * fy)
                x += dx
                y += dy
                size = math.hypot(dx, dy)
                if size < newton_tol:
                    ok = True
                    break
                fresh = size > 0.25 * last
                last = size
            if not ok:
                return e_out, d_out, cycle, residual, 2, k
            if math.hypot(x, y) > eps_max:
                return e_out, d_out, cycle, math.hypot(x, y), 1, k
            e0x, e0y, d0x, d0y = e1x, e1y, d1x, d1y
            d1x = (x - hx) / p[7]
            d1y = (y - hy) / p[7]
            e1x, e1y = x, y
            started = True
        residual = 0.0
        for o in range(n_out):
            residual = max(residual, abs(e_out[o, 0] - prev[o, 0]), abs(e_out[o, 1] - prev[o, 1]))
        if residual < orbit_tol:
            return e_out, d_out, cycle, residual, 0, 0
        prev[:, :] = e_out
    return e_out, d_out, max_cycles, residual, 3, 0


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
# slopes ``F_n' = -n F_(n-1)``, the binomial expansion below the table.

SKIRT_ROW = 15
"""Fields of one Patir-Cheng row: weight, form, C, r, A1, alpha1..3, A2, A3,
alpha4..6, D, s."""
_SK_GT_H0 = -20.0
_SK_GT_H1 = 10.0
_SK_GT_DH = 1.0 / 512.0
_SK_SQRT_2PI = math.sqrt(2.0 * math.pi)


def skirt_rows(gamma: float) -> np.ndarray:
    """The Patir-Cheng rows and weights for ``gamma`` (roughness' ln-gamma blend)."""
    from solver.lubrication import roughness as rough

    rows = rough._gamma_weights(gamma)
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
        from solver.lubrication import roughness as rough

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
    from solver.lubrication import roughness as rough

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
    h0, dh0, dh1, e, v, speed, sig, vis, oil, share1, share2, rows_x, rows_z, table, kpc,
    h_floor, h_contact, dx, dz, wx, wz, p_start,
    h, H, ht, slope, fill, dhdt, pc, hx, hz, cond_x, cond_z, content, st,
):  # fmt: skip
    """The film of one land at eccentricities ``e``, rates ``v`` and the liner's speed
    ``speed`` (docs/model.md §Skirt gap, the assembly of ``solver.skirt``), in place.

    Nodes: gap ``h = h0 + e_t dh0 + e_b dh1``, ``H = h/sigma``; below ``h_contact``
    the mean gap ``h_T``, its slope and the asperity pressure ``kpc F_5/2(H)``
    (above: ``h``, 1, 0); the fill ``min(1, 2 h_oil / h_T)`` (``oil < 0``:
    flooded); ``dhdt = v_t dh0 + v_b dh1``. Flow factors at ``max(H, h_floor)``.
    Faces: ``cond = phi h^3/(12 eta)`` and the content ``fill (h_T + sigma phi_s)``
    on the floored gap, ``eta`` the oil ``vis = (eta0, eta_inf, rate_c, m, thin)`` at
    the face's Couette rate ``|speed|/h`` (:func:`oil_cross`; ``thin = 0``: ``eta0``).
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
            phz[i, j] = _sk_pressure_fit(rows_z, rf)
            phx[i, j] = phz[i, j] if same else _sk_pressure_fit(rows_x, rf)
            a = _sk_shear_flow_fit(rows_z, rf)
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
    u = abs(speed)
    c12 = 12.0 * eta0
    for i in range(nx - 1):
        for j in range(nz):
            a = 0.5 * (hf[i + 1, j] + hf[i, j])
            hx[i, j] = a
            if thin:
                c12 = 12.0 * oil_cross(eta0, einf, u / a, rc, m)
            cond_x[i, j] = 0.5 * (phx[i + 1, j] + phx[i, j]) * (a * a * a) / c12
    for i in range(nx):
        for j in range(nz - 1):
            a = 0.5 * (hf[i, j + 1] + hf[i, j])
            hz[i, j] = a
            if thin:
                c12 = 12.0 * oil_cross(eta0, einf, u / a, rc, m)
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
    from solver.lubrication.oil import cross

    eta0, einf, rc, m, thin = vis
    if thin <= 0.0:
        return np.full(np.shape(gap), eta0)
    return cross(eta0, einf, abs(speed) / gap, rc, m)


def skirt_film_ref(
    h0, dh0, dh1, e, v, speed, sig, vis, oil, share1, share2, rows_x, rows_z, table, kpc,
    h_floor, h_contact, dx, dz, wx, wz, p_start,
    h, H, ht, slope, fill, dhdt, pc, hx, hz, cond_x, cond_z, content, st,
):  # fmt: skip
    """Reference of :func:`skirt_film`: the numpy assembly of ``solver.skirt`` with
    the factors of :func:`skirt_factors_ref`, the stencil of
    ``solver.lubrication.reynolds`` (``_stencil_2d``, ``_psor_fields``)."""
    from solver.lubrication import reynolds as rey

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
    cond_x[:] = 0.5 * (phx[1:] + phx[:-1]) * hx**3 / (12.0 * _face_eta_ref(vis, speed, hx))
    cond_z[:] = 0.5 * (phz[:, 1:] + phz[:, :-1]) * hz**3 / (12.0 * _face_eta_ref(vis, speed, hz))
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
        done, rel = _psor_converged(hist_prev, hist_curr, dmax, pmax, rtol, atol, check_every)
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
# of a z-face carries ``U/2 C theta`` of its upwind node (``C`` the full film's face
# content ``h_T + sigma phi_s``, so a full film is the central scheme of
# ``skirt_film``), the storage is ``theta h_T`` in backward Euler. The liner brings
# the film ``h_in`` of each column to the leading edge, ``U h_in``: the inlet face
# takes at most its full content, ``min(C, 2 h_in)``.
SKIRT_FLOWS = 5
"""Rows of the per-column flows of :func:`skirt_mc_solve`: Couette inflow through the
inlet face, pressure backflow out through it, outflow through the trailing face,
leakage through the two side faces, and the rate of change of the column's stored
oil, each per unit time [m^3/s]."""


@njit(cache=True, nogil=True, fastmath=True, error_model="numpy")
def _sk_mc_sweep(p, th, axm, axp, azm, azp, iap, content, ht, th_old, ht_old, inv_dt,
                 speed, c_in, wx, wz, omega, theta_only):  # fmt: skip
    """One Gauss-Seidel sweep of the mass-conserving film, along the liner's motion
    (upwind first, so a partly filled zone is transported in one sweep), over-relaxed
    on the full nodes. Node ``(i, j)``: ``aP p - nb + cown theta - cin + store (theta
    h_T - theta_old h_T,old) = 0`` with ``nb`` the neighbours' pressure coupling,
    ``cown theta`` its Couette outflow, ``cin`` the upwind Couette inflow and
    ``store`` its area over ``dt``; full (``theta = 1``) where that gives ``p > 0``,
    else ``p = 0`` and ``theta`` from it (at most 1). With ``theta_only`` the
    pressures stay and only the partly filled nodes' fractions are brought to their
    equations. Returns the largest pressure and fraction updates and the largest
    pressure."""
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
            store = w * wz[j] * inv_dt
            old_store = store * th_old[i, j] * ht_old[i, j]
            denom = cown + store * ht[i, j]
            if theta_only:
                if p[i, j] > 0.0:
                    continue
                t = min((nb + cin + old_store) / denom, 1.0)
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
                t = min((nb + cin + old_store) / denom, 1.0)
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
                   flows):  # fmt: skip
    """The mass-conserving film of one land in place (``p``, ``th`` hold the start):
    couplings and ``1/aP`` of :func:`skirt_film` (its edges prescribed, ``p = 0``),
    the full film's z-face content ``content``, the mean gap ``ht`` now and
    ``ht_old``, ``th_old`` at the last step, ``1/dt``, the liner speed ``speed`` and
    the liner's film ``h_in`` ahead of each column's leading edge. Sweeps
    (:func:`_sk_mc_sweep`) until the pressure error estimated as
    :func:`_psor_converged` is at most ``rtol`` of the peak and the fractions move by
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
            c_in, wx, wz, omega, False,
        )  # fmt: skip
        if not (math.isfinite(dmax) and math.isfinite(tmax)):
            return it + 1, last_rel, SINGULAR
        if (it + 1) % check_every != 0:
            continue
        hist_prev = hist_curr
        hist_curr = dmax
        done, rel = _psor_converged(hist_prev, hist_curr, dmax, pmax, rtol, 0.0, check_every)
        if rel >= 0.0:
            last_rel = rel
        if done and tmax <= theta_tol:
            status = OK
            sweeps = it + 1
            break
    _sk_mc_sweep(p, th, axm, axp, azm, azp, iap, content, ht, th_old, ht_old, inv_dt, speed,
                 c_in, wx, wz, omega, True)  # fmt: skip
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
                       flows):  # fmt: skip
    """Reference of :func:`skirt_mc_solve`: the same complementarity, solved by a plain
    projected Gauss-Seidel in Python on the residual written flux by flux (no shared
    node helper), to a fixed tight tolerance."""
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
                th[i, j] = 1.0
                net = face_flux(i, j) - face_flux(i, j - 1)  # outflow with theta = 1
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
                t = (nb - c0 + a * th_old[i, j] * ht_old[i, j]) / (c1 + a * ht[i, j])
                th[i, j] = min(t, 1.0)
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
    p, h, H, hz, fill, pc, piston_speed, sig, vis, flooded, share1, share2, rows_z,
    h_fs, mu, side, cos, arm, farm, dz, wx, wz, couette, poiseuille, dp,
):  # fmt: skip
    """Film integrals of one land at the pressure ``p``: the shear on the skirt per
    z-face (docs/model.md §Average Reynolds equation)
    ``couette = -eta dY/dt/h (phi_f + phi_fs) dz wx`` (times the face fill when
    starved; ``phi_fs`` only below ``h_fs``, shares of the skirt first; ``eta`` the
    oil ``vis`` at the face's ``|dY/dt|/h``, as in :func:`skirt_film`) and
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
    eta0, einf, rc, m, thin = vis[0], vis[1], vis[2], vis[3], vis[4] > 0.0
    u = abs(piston_speed)
    eta = eta0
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
            fs = 0.0
            if r < h_fs:
                a = _sk_shear_stress_fit(rows_z, max(r, 0.5))
                fs = share1 * a - share2 * a
            if thin:
                eta = oil_cross(eta0, einf, u / hzz, rc, m)
            cou = -eta * piston_speed / hzz * (_sk_phi_f(r) + fs) * dz[j] * wx[i]
            if not flooded:
                cou = cou * 0.5 * (fill[i, j + 1] + fill[i, j])
            poi = -_sk_pressure_shear_fit(rows_z, max(r, 0.5)) * 0.5 * hzz * wx[i]
            d = p[i, j + 1] - p[i, j]
            couette[i, j] = cou
            poiseuille[i, j] = poi
            dp[i, j] = d
            s = cou + poi * d
            ffh += s
            fmh += farm[i] * s
    return side * fh, -side * mh, side * fc, -side * mc, ffh + fb, fmh + fmb, ffh, hmin


def skirt_forces_ref(
    p, h, H, hz, fill, pc, piston_speed, sig, vis, flooded, share1, share2, rows_z,
    h_fs, mu, side, cos, arm, farm, dz, wx, wz, couette, poiseuille, dp,
):  # fmt: skip
    """Reference of :func:`skirt_forces`: the numpy integrals of ``solver.skirt``."""
    Hz = hz / sig
    fac = np.empty((10, Hz.size))
    skirt_factors_ref(Hz.ravel(), np.zeros((0, SKIRT_ROW)), rows_z, share1, share2, None, fac)
    phfs, phfp, phf = (a.reshape(Hz.shape) for a in fac[3:6])
    phfs = np.where(Hz < h_fs, phfs, 0.0)
    eta = _face_eta_ref(vis, piston_speed, hz)
    couette[:] = -eta * piston_speed / hz * (phf + phfs) * dz[None, :] * wx[:, None]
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
def _sk_band_cholesky(band, m):
    """In-place Cholesky of an SPD band matrix, rows ``band[r, t] = A[r, r - m + t]``
    (lower band, ``t = m`` the diagonal). Returns False on a non-positive pivot."""
    n = band.shape[0]
    for r in range(n):
        c0 = max(0, r - m)
        for c in range(c0, r + 1):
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
def _sk_band_solve(band, m, x):
    """Solve ``L L^T x = b`` in place with the factor of :func:`_sk_band_cholesky`."""
    n = band.shape[0]
    for r in range(n):
        s = x[r]
        for q in range(max(0, r - m), r):
            s -= band[r, q - r + m] * x[q]
        x[r] = s / band[r, m]
    for r in range(n - 1, -1, -1):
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
    for i in range(1, nx - 1):
        for j in range(1, nz - 1):
            free[i, j] = p[i, j] > 0.0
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
    if not _sk_band_cholesky(band, m):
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
        _sk_band_solve(band, m, x)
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
    from solver.lubrication import reynolds as rey
    from solver.lubrication import roughness as rough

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


# --- steady journal ---
#
# The steady journal bearing of solver.bearings.journal (POST /v1/bearings/steady):
# its full-width film on a uniform grid, ambient at both ends, periodic round the
# journal, the journal turning, assembled, solved by ``psor_rb`` and integrated in one
# call. Plain reference: the same film through solver.lubrication.reynolds
# (``journal_film``, ``solve``, ``load``, ``friction``, ``edge_flows(method="wall")``);
# tests/solver/bearings/test_journal.py holds the two together.


@njit(cache=True, nogil=True, error_model="numpy")
def _wall_flux(p, cx, wz, x, row, inward):
    """Wall flux out of the edge ``row`` (0 or nx - 1): ``-A dp/dn`` with the pressure's
    second-order one-sided slope on the non-uniform ``x`` (``_wall_slope``) and the
    conductance of each column (uniform in ``x``), integrated over the edge."""
    nz = p.shape[1]
    if row == 0:
        d1, d2 = x[1] - x[0], x[2] - x[1]
        i0, i1, i2 = 0, 1, 2
    else:
        n = x.shape[0]
        d1, d2 = x[n - 1] - x[n - 2], x[n - 2] - x[n - 3]
        i0, i1, i2 = n - 1, n - 2, n - 3
    c0 = -(2.0 * d1 + d2) / (d1 * (d1 + d2))
    c1 = (d1 + d2) / (d1 * d2)
    c2 = -d1 / (d2 * (d1 + d2))
    q = 0.0
    for j in range(nz):
        slope = inward * (c0 * p[i0, j] + c1 * p[i1, j] + c2 * p[i2, j])
        q += -cx[j] * slope * wz[j]
    return q


@njit(cache=True, nogil=True, error_model="numpy")
def journal_steady_film(
    eps, clearance, viscosity, radius, speed, x, wx, dx, cos_faces, cos_nodes, sin_nodes, wz,
    dz, p, omega, rtol, max_sweeps, check_every,
):  # fmt: skip
    """The steady journal's film at eccentricity ratio ``eps``, the journal turning at
    ``speed`` [rad/s]: ``h = c (1 + eps cos theta)`` exact on every face, conductances
    ``h^3/(12 eta)``, Couette content ``h``, ambient (0) at both axial ends, Reynolds
    cavitation at 0, by :func:`psor_rb` from the warm ``p`` (``(nx, nz)``, out: the
    solution). Returns ``(F_r, F_t, p_max, F_f, Q, omega, sweeps, error, status)``: the
    film force on the journal along and across the line of centres (``-integral p (cos,
    sin) dA``), the peak, the friction force on the journal surface against its
    motion (Couette over the full film plus ``integral (h/2) dp/dz dA``) and the side
    flow through both ends by the wall fluxes."""
    nx = wx.shape[0]
    nz = wz.shape[0]
    nk = nz // 2
    u = speed * radius
    k = 1.0 / (12.0 * viscosity)
    hz = np.empty(nz)
    cz = np.empty(nz)
    cx = np.empty(nz)
    for j in range(nz):
        hz[j] = clearance * (1.0 + eps * cos_faces[j])
        cz[j] = hz[j] ** 3 * k
        hn = clearance * (1.0 + eps * cos_nodes[j])
        cx[j] = hn**3 * k
    shape = (2, nx + 2, nk)
    axm = np.zeros(shape)
    axp = np.zeros(shape)
    azm = np.zeros(shape)
    azp = np.zeros(shape)
    iap = np.zeros(shape)
    b = np.zeros(shape)
    pk = np.zeros(shape)
    for i in range(nx):
        for j in range(nz):
            c = (i + j) % 2
            s = j // 2
            if i == 0 or i == nx - 1:  # the ends: prescribed ambient, uncoupled
                iap[c, i + 1, s] = 1.0
                continue
            xm = cx[j] * wz[j] / dx[i - 1]
            xp = cx[j] * wz[j] / dx[i]
            jm = (j - 1) % nz
            zm = cz[jm] * wx[i] / dz[jm]
            zp = cz[j] * wx[i] / dz[j]
            axm[c, i + 1, s] = xm
            axp[c, i + 1, s] = xp
            azm[c, i + 1, s] = zm
            azp[c, i + 1, s] = zp
            iap[c, i + 1, s] = 1.0 / (xm + xp + zm + zp)
            fe = 0.5 * u * hz[j] * wx[i]
            fw = 0.5 * u * hz[jm] * wx[i]
            b[c, i + 1, s] = -(fe - fw)
            pk[c, i + 1, s] = max(p[i, j], 0.0)
    sweeps, omega, rel, status = psor_rb(
        pk, axm, axp, azm, azp, iap, b, omega, True, rtol, 0.0, max_sweeps, check_every
    )
    f_r = 0.0
    f_t = 0.0
    p_max = -np.inf
    for i in range(nx):
        for j in range(nz):
            v = pk[(i + j) % 2, i + 1, j // 2]
            p[i, j] = v
            a = wx[i] * wz[j]
            f_r -= v * cos_nodes[j] * a
            f_t -= v * sin_nodes[j] * a
            p_max = max(p_max, v)
    fric = 0.0
    for i in range(nx):
        row = 0.0
        for j in range(nz):
            row += viscosity * u / hz[j] * dz[j] + 0.5 * hz[j] * (p[i, (j + 1) % nz] - p[i, j])
        fric += row * wx[i]
    q = -_wall_flux(p, cx, wz, x, 0, 1.0) + _wall_flux(p, cx, wz, x, nx - 1, -1.0)
    return f_r, f_t, p_max, fric, q, omega, sweeps, rel, status


# --- bearing film ---
#
# The finite-difference film of solver.bearings (FD method): the dynamically loaded
# journal's half-width film in the line-of-centres frame, assembled, solved by
# ``psor_rb`` and integrated in one call, so that a Newton iteration of the orbit
# costs the red-black sweeps and little else; and the Newton matrix the mobility map
# gives. Plain references: :meth:`solver.bearings.BearingFilm.solve` (the film
# through solver.lubrication.reynolds) and ``mobility_newton_parts_ref``;
# tests/solver/bearings/test_kernels.py holds each pair together.


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_film_solve(
    eps, u_r, u_t, clearance, viscosity, radius, cos_faces, cos_nodes, sin_nodes, wx, wz, dx,
    dz, p, omega, rtol, max_sweeps, check_every,
):  # fmt: skip
    """The film of :class:`solver.bearings.BearingFilm` at eccentricity ratio ``eps``
    and squeeze velocity ``(u_r, u_t)``: Reynolds cavitation at ambient (gauge 0),
    symmetry at the mid-plane ``x = 0``, ambient at the edge (the last ``x`` row),
    periodic round the journal.

    .. math:: \\nabla\\cdot\\Big(\\frac{h^3}{12\\eta}\\nabla p\\Big)
              = u_r\\cos\\theta + u_t\\sin\\theta, \\qquad h = c(1 + \\varepsilon\\cos\\theta)

    The 5-point finite volumes of :func:`solver.lubrication.reynolds._stencil_2d`
    (conductances ``h^3/(12 eta)`` on the faces times the face width over the node
    spacing), packed for :func:`psor_rb` as ``_pack`` does. ``p`` ``(nx, nz)`` is the
    warm start in and the solution out; ``omega`` the starting SOR factor. Returns
    ``(F_r, F_t, p_max, T_p, omega, sweeps, error, status)``: the film force on the
    journal along and across the line of centres (``integral p (cos, sin) dA`` over
    the whole width), the peak pressure, the pressure-gradient torque
    ``-2 R integral -(h/2) dp dx`` (the ``friction`` of the kernels with no sliding),
    and PSOR's figures. No motion, no pressure: zeros, ``omega`` nan.

    The fixed-viscosity case of :func:`bearing_film_solve_oil`.
    """
    out = bearing_film_solve_oil(
        eps, u_r, u_t, clearance, radius, viscosity, viscosity, 1.0, 1.0, False, 0.0, 0.0,
        False, cos_faces, cos_nodes, sin_nodes, wx, wz, dx, dz, p, omega, rtol, max_sweeps,
        check_every,
    )  # fmt: skip
    return out[0], out[1], out[2], out[3], out[4], out[5], out[6], out[7]


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_conductances(eps, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces,
                         cos_nodes):  # fmt: skip
    """The film's gaps and conductances: ``(hz, cz, cx, etaz)``, the gap and
    ``h^3/(12 eta)`` on the z-faces, ``h^3/(12 eta)`` at the nodes (the x-faces take
    their node's), and the viscosity on the z-faces: ``eta0``, or with ``thin`` the
    Cross law (:func:`oil_cross`) at the Couette rate ``|w_rel| R / h``."""
    nz = cos_faces.shape[0]
    hz = np.empty(nz)
    cz = np.empty(nz)
    cx = np.empty(nz)
    etaz = np.empty(nz)
    k = 1.0 / (12.0 * eta0)
    for j in range(nz):
        hz[j] = clearance * (1.0 + eps * cos_faces[j])
        hn = clearance * (1.0 + eps * cos_nodes[j])
        if thin:
            ef = oil_cross(eta0, einf, w_abs * radius / hz[j], rc, m)
            en = oil_cross(eta0, einf, w_abs * radius / hn, rc, m)
            etaz[j] = ef
            cz[j] = hz[j] ** 3 / (12.0 * ef)
            cx[j] = hn**3 / (12.0 * en)
        else:
            etaz[j] = eta0
            cz[j] = k * hz[j] ** 3
            cx[j] = k * hn**3
    return hz, cz, cx, etaz


_BARUS_AQ = -math.expm1(-BARUS_HOLD)
_BARUS_GAIN = math.exp(BARUS_HOLD)


@njit(cache=True, nogil=True, error_model="numpy")
def barus_ap(aq):
    """``alpha p`` of the reduced pressure ``alpha q`` (dimensionless) under Barus's law
    held beyond ``alpha p = BARUS_HOLD``: ``-ln(1 - alpha q)`` up to ``alpha q = 1 -
    exp(-BARUS_HOLD)``, then linear with the slope ``exp(BARUS_HOLD)``; the inverse of
    ``alpha q = integral_0^p alpha exp(-alpha min(p', p_L)) dp'``."""
    if aq <= _BARUS_AQ:
        return -math.log1p(-aq)
    return BARUS_HOLD + (aq - _BARUS_AQ) * _BARUS_GAIN


@njit(cache=True, nogil=True, error_model="numpy")
def barus_pressure(q, alpha):
    """The pressure from the reduced pressure ``q`` the film equation solves for (exact
    for ``eta = eta_s exp(alpha min(p, p_L))``, ``p_L = BARUS_HOLD/alpha``):
    :func:`barus_ap` over ``alpha``; ``q`` itself without piezoviscosity."""
    if alpha == 0.0:
        return q
    return barus_ap(alpha * q) / alpha


@njit(cache=True, nogil=True, error_model="numpy")
def barus_slope(q, alpha):
    """``dp/dq = exp(alpha min(p, p_L))`` at the reduced pressure ``q``."""
    if alpha == 0.0:
        return 1.0
    aq = alpha * q
    if aq <= _BARUS_AQ:
        return 1.0 / (1.0 - aq)
    return _BARUS_GAIN


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_film_fraction(p, hn, direction):
    """Film fraction of the cavitated zone, ``(nx, nz)``: per axial row, walking round
    the journal in the ``direction`` (+1, -1) of the oil's transport from a full-film
    node (``p > 0``), a cavitated node carries the Couette flow of the last full one,
    ``theta = min(1, h_r/h)``; full nodes 1. A row without any full node is a full
    film; the edge row (ambient, prescribed) takes the row inside it."""
    nx = p.shape[0]
    nz = p.shape[1]
    theta = np.ones((nx, nz))
    for i in range(nx - 1):
        js = -1
        for j in range(nz):
            if p[i, j] > 0.0:
                js = j
                break
        if js < 0:
            continue
        h_r = hn[js]
        for t in range(1, nz + 1):
            j = (js + direction * t) % nz
            if p[i, j] > 0.0:
                h_r = hn[j]
            else:
                theta[i, j] = min(1.0, h_r / hn[j])
    if nx >= 2:
        for j in range(nz):
            theta[nx - 1, j] = theta[nx - 2, j]
    return theta


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_film_solve_oil(
    eps, u_r, u_t, clearance, radius, eta0, einf, rc, m, thin, w_abs, alpha, frac, cos_faces,
    cos_nodes, sin_nodes, wx, wz, dx, dz, p, omega, rtol, max_sweeps, check_every,
):  # fmt: skip
    """:func:`bearing_film_solve` with the engine's oil: the viscosity on the faces by
    the Cross law at ``|w_rel| R/h`` (``thin``; ``w_abs = |w_rel|``), Barus
    piezoviscosity ``alpha`` by the reduced pressure (``p`` holds ``q``, the forces,
    the peak and the pressure torque take :func:`barus_pressure`), and the Couette
    integral ``C = integral theta eta_face / h dA`` over the whole width (the Couette
    torque is ``w_rel R^2 C``; the shear takes no pressure factor, see
    solver.lubrication.oil.barus) with the film fraction of the cavitated zone
    (``frac``; :func:`bearing_film_fraction`, transport along ``-sign(u_t)``) or the
    full film, and the side flow out of both edges ``Q`` [m^3/s].

    Returns ``(F_r, F_t, p_max, T_p, omega, sweeps, error, status, C, Q)``.
    """
    nx = wx.shape[0]
    nz = wz.shape[0]
    nk = nz // 2
    if u_r == 0.0 and u_t == 0.0:
        p[:, :] = 0.0
        hz, cz, cx, etaz = bearing_conductances(
            eps, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces, cos_nodes
        )
        c0 = 0.0
        for i in range(nx):
            for j in range(nz):
                c0 += etaz[j] / hz[j] * dz[j] * wx[i]
        return 0.0, 0.0, 0.0, 0.0, np.nan, 0, 0.0, OK, 2.0 * c0, 0.0
    hz, cz, cx, etaz = bearing_conductances(
        eps, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces, cos_nodes
    )
    shape = (2, nx + 2, nk)
    axm = np.zeros(shape)
    axp = np.zeros(shape)
    azm = np.zeros(shape)
    azp = np.zeros(shape)
    iap = np.zeros(shape)
    b = np.zeros(shape)
    pk = np.zeros(shape)
    for i in range(nx):
        for j in range(nz):
            c = (i + j) % 2
            s = j // 2
            if i == nx - 1:  # the edge: prescribed ambient, uncoupled
                iap[c, i + 1, s] = 1.0
                continue
            xm = cx[j] * wz[j] / dx[i - 1] if i > 0 else 0.0
            xp = cx[j] * wz[j] / dx[i]
            zm = cz[(j - 1) % nz] * wx[i] / dz[(j - 1) % nz]
            zp = cz[j] * wx[i] / dz[j]
            axm[c, i + 1, s] = xm
            axp[c, i + 1, s] = xp
            azm[c, i + 1, s] = zm
            azp[c, i + 1, s] = zp
            iap[c, i + 1, s] = 1.0 / (xm + xp + zm + zp)
            g = (u_r * cos_nodes[j] + u_t * sin_nodes[j]) * (wx[i] * wz[j])
            b[c, i + 1, s] = -g
            pk[c, i + 1, s] = max(p[i, j], 0.0)
    sweeps, omega, rel, status = psor_rb(
        pk, axm, axp, azm, azp, iap, b, omega, True, rtol, 0.0, max_sweeps, check_every
    )
    f_r = 0.0
    f_t = 0.0
    p_max = -np.inf
    pp = np.empty((nx, nz))  # the pressure (Barus's from the reduced one)
    for i in range(nx):
        for j in range(nz):
            v = pk[(i + j) % 2, i + 1, j // 2]
            p[i, j] = v
            pv = barus_pressure(v, alpha)
            pp[i, j] = pv
            a = wx[i] * wz[j]
            f_r += pv * (2.0 * cos_nodes[j]) * a
            f_t += pv * (2.0 * sin_nodes[j]) * a
            p_max = max(p_max, pv)
    strip = 0.0
    for i in range(nx):
        row = 0.0
        for j in range(nz):
            row += -0.5 * hz[j] * (pp[i, (j + 1) % nz] - pp[i, j])
        strip += row * wx[i]
    # the Couette integral and the side flow
    direction = -1 if u_t >= 0.0 else 1
    couette = 0.0
    if frac:
        hn = np.empty(nz)
        for j in range(nz):
            hn[j] = clearance * (1.0 + eps * cos_nodes[j])
        theta = bearing_film_fraction(p, hn, direction)
    else:
        theta = np.ones((nx, nz))
    for i in range(nx):
        for j in range(nz):
            th = theta[i, j] if direction > 0 else theta[i, (j + 1) % nz]
            couette += th * etaz[j] / hz[j] * dz[j] * wx[i]
    side = 0.0
    if nx >= 2:
        for j in range(nz):
            side += cx[j] * wz[j] / dx[nx - 2] * (p[nx - 2, j] - p[nx - 1, j])
    return (
        f_r, f_t, p_max, -2.0 * radius * strip, omega, sweeps, rel, status, 2.0 * couette,
        2.0 * side,
    )  # fmt: skip


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_newton_parts(tables, xi_max, scale, eps_map_max, eps, f_r, f_t):
    """Newton matrix of the FD orbit from the mobility map of the same film, in the
    line-of-centres frame: the map gives ``u = g(W, eps)`` with ``W = -F``, so
    ``dF/du = -(dg/dW)^-1`` and ``dF/d eps = (dg/dW)^-1 dg/d eps`` (one-sided
    differences, ``1e-6 |W|`` and ``1e-6``). ``scale = c^3/(eta R^4)``. Returns
    ``(ok, K (2, 2), dF/d eps (2,))``; not ok without a load or with a singular
    ``dg/dW``. Reference: :func:`mobility_newton_parts_ref`."""
    kmat = np.zeros((2, 2))
    dfe = np.zeros(2)
    wx0 = -f_r
    wy0 = -f_t
    wm = math.hypot(wx0, wy0)
    if wm == 0.0:
        return False, kmat, dfe
    dw = 1e-6 * wm
    e3 = min(eps + 1e-6, eps_map_max)
    de = e3 - eps
    ux = np.empty(4)
    uy = np.empty(4)
    for n in range(4):
        wx = wx0 + (dw if n == 1 else 0.0)
        wy = wy0 + (dw if n == 2 else 0.0)
        e = e3 if n == 3 else eps
        xi = -math.log1p(-min(e, 1.0 - 1e-15))
        gam = math.atan2(wy, wx)
        i, j, cxw, cgw = map_stencil(xi, gam, xi_max, tables.shape[1], tables.shape[2])
        mag = scale * math.hypot(wx, wy) * math.exp(map_apply(tables, MAP_LOG_M, i, j, cxw, cgw))
        ang = gam + map_apply(tables, MAP_TURN, i, j, cxw, cgw)
        ux[n] = mag * math.cos(ang)
        uy[n] = mag * math.sin(ang)
    a11 = (ux[1] - ux[0]) / dw
    a21 = (uy[1] - uy[0]) / dw
    a12 = (ux[2] - ux[0]) / dw
    a22 = (uy[2] - uy[0]) / dw
    det = a11 * a22 - a12 * a21
    if det == 0.0 or not math.isfinite(det):
        return False, kmat, dfe
    i11, i12, i21, i22 = a22 / det, -a12 / det, -a21 / det, a11 / det
    kmat[0, 0], kmat[0, 1], kmat[1, 0], kmat[1, 1] = -i11, -i12, -i21, -i22
    gx = (ux[3] - ux[0]) / de
    gy = (uy[3] - uy[0]) / de
    dfe[0] = i11 * gx + i12 * gy
    dfe[1] = i21 * gx + i22 * gy
    return True, kmat, dfe


def mobility_newton_parts_ref(tables, xi_max, scale, eps_map_max, eps, f_r, f_t):
    """Reference of :func:`mobility_newton_parts`: the four map reads by
    :func:`map_interp_ref`, numpy's inverse."""
    w = -np.array([f_r, f_t])
    wm = math.hypot(w[0], w[1])
    if wm == 0.0:
        return False, np.zeros((2, 2)), np.zeros(2)
    dw = 1e-6 * wm
    ws = np.vstack([w, w + np.array([dw, 0.0]), w + np.array([0.0, dw]), w])
    es = [eps, eps, eps, min(eps + 1e-6, eps_map_max)]
    u = []
    for (wx, wy), e in zip(ws, es, strict=True):
        xi = -math.log1p(-min(e, 1.0 - 1e-15))
        gam = math.atan2(wy, wx)
        mag = (
            scale
            * math.hypot(wx, wy)
            * math.exp(map_interp_ref(tables, MAP_LOG_M, xi, gam, xi_max))
        )
        ang = gam + map_interp_ref(tables, MAP_TURN, xi, gam, xi_max)
        u.append([mag * math.cos(ang), mag * math.sin(ang)])
    u = np.array(u)
    inv = np.linalg.inv(np.column_stack([(u[1] - u[0]) / dw, (u[2] - u[0]) / dw]))
    return True, -inv, inv @ ((u[3] - u[0]) / (es[3] - eps))


@njit(cache=True, nogil=True, error_model="numpy")
def mobility_newton_parts_oil(tables, da, xi_max, scale, eps_map_max, eps, f_r, f_t,
                              abar_per_load):  # fmt: skip
    """:func:`mobility_newton_parts` on a layered map (:func:`oil_map_apply`), each
    perturbed load reading its own layer ``abar = abar_per_load |W|``; on a one-layer
    map with ``abar_per_load`` 0 the same numbers."""
    kmat = np.zeros((2, 2))
    dfe = np.zeros(2)
    wx0 = -f_r
    wy0 = -f_t
    wm = math.hypot(wx0, wy0)
    if wm == 0.0:
        return False, kmat, dfe
    dw = 1e-6 * wm
    e3 = min(eps + 1e-6, eps_map_max)
    de = e3 - eps
    ux = np.empty(4)
    uy = np.empty(4)
    for n in range(4):
        wx = wx0 + (dw if n == 1 else 0.0)
        wy = wy0 + (dw if n == 2 else 0.0)
        e = e3 if n == 3 else eps
        xi = -math.log1p(-min(e, 1.0 - 1e-15))
        gam = math.atan2(wy, wx)
        w = math.hypot(wx, wy)
        i, j, cxw, cgw = map_stencil(xi, gam, xi_max, tables.shape[2], tables.shape[3])
        ia, ib, wa = oil_map_layer(abar_per_load * w, da, tables.shape[0])
        mag = scale * w * math.exp(oil_map_apply(tables, MAP_LOG_M, ia, ib, wa, i, j, cxw, cgw))
        ang = gam + oil_map_apply(tables, MAP_TURN, ia, ib, wa, i, j, cxw, cgw)
        ux[n] = mag * math.cos(ang)
        uy[n] = mag * math.sin(ang)
    a11 = (ux[1] - ux[0]) / dw
    a21 = (uy[1] - uy[0]) / dw
    a12 = (ux[2] - ux[0]) / dw
    a22 = (uy[2] - uy[0]) / dw
    det = a11 * a22 - a12 * a21
    if det == 0.0 or not math.isfinite(det):
        return False, kmat, dfe
    i11, i12, i21, i22 = a22 / det, -a12 / det, -a21 / det, a11 / det
    kmat[0, 0], kmat[0, 1], kmat[1, 0], kmat[1, 1] = -i11, -i12, -i21, -i22
    gx = (ux[3] - ux[0]) / de
    gy = (uy[3] - uy[0]) / de
    dfe[0] = i11 * gx + i12 * gy
    dfe[1] = i21 * gx + i22 * gy
    return True, kmat, dfe


@njit(cache=True, nogil=True, error_model="numpy")
def _dense_solve(a, b):
    """``a x = b`` for a small dense ``a`` and several columns ``b`` (Gaussian
    elimination with partial pivoting; ``a`` and ``b`` are overwritten)."""
    n = a.shape[0]
    m = b.shape[1]
    for c in range(n):
        piv = c
        for r in range(c + 1, n):
            if abs(a[r, c]) > abs(a[piv, c]):
                piv = r
        if piv != c:
            for q in range(n):
                a[c, q], a[piv, q] = a[piv, q], a[c, q]
            for q in range(m):
                b[c, q], b[piv, q] = b[piv, q], b[c, q]
        d = a[c, c]
        for r in range(c + 1, n):
            f = a[r, c] / d
            if f != 0.0:
                for q in range(c, n):
                    a[r, q] -= f * a[c, q]
                for q in range(m):
                    b[r, q] -= f * b[c, q]
    for c in range(n - 1, -1, -1):
        for q in range(m):
            s = b[c, q]
            for r in range(c + 1, n):
                s -= a[c, r] * b[r, q]
            b[c, q] = s / a[c, c]
    return b


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_film_stiffness(
    eps, clearance, viscosity, cos_faces, cos_nodes, sin_nodes, wx, wz, dx, dz, cavitated
):  # fmt: skip
    """The fixed-viscosity case of :func:`bearing_film_stiffness_oil`."""
    ones = np.ones((wx.shape[0], wz.shape[0]))
    return bearing_film_stiffness_oil(
        eps, clearance, 1.0, viscosity, viscosity, 1.0, 1.0, False, 0.0, cos_faces,
        cos_nodes, sin_nodes, wx, wz, dx, dz, cavitated, ones,
    )  # fmt: skip


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_film_stiffness_oil(
    eps, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces, cos_nodes, sin_nodes,
    wx, wz, dx, dz, cavitated, weight,
):  # fmt: skip
    """``dF/du`` (2 x 2) of the film of :func:`bearing_film_solve` on a fixed cavitated
    set (``(nx, nz)`` mask; the edge row is ambient): on that set the pressure is
    linear in the squeeze velocity, ``p = u_r P_r + u_t P_t`` with ``M P_k = -s_k dA``
    on the free nodes (``s = cos, sin``), and ``K[m, k] = integral P_k w_m dA`` with
    ``w = 2 (cos, sin)``, the superposition of
    :func:`solver.lubrication.reynolds.superpose` without finite differences.

    ``M`` is periodic block tridiagonal round the journal (one block of the
    ``nx - 1`` free rows per column); the last column is eliminated by its Schur
    complement after a block Thomas sweep over the others. Pinned nodes (edge,
    cavitated) are identity rows with their couplings dropped (their pressure is 0).
    Returns the 2 x 2 matrix; non-finite entries if ``M`` is singular.

    With the oil (:func:`bearing_film_solve_oil`) the conductances are the Cross law's
    (:func:`bearing_conductances`) and each node's response is weighted by ``weight``,
    ``dp/dq`` under Barus (:func:`barus_slope`; ones without).
    """
    nx = wx.shape[0]
    nz = wz.shape[0]
    nb = nx - 1
    _, cz, cx, _ = bearing_conductances(
        eps, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces, cos_nodes
    )
    free = np.empty((nb, nz), dtype=np.bool_)
    for i in range(nb):
        for j in range(nz):
            free[i, j] = not cavitated[i, j]
    # blocks: D[j] (nb x nb), couplings to the previous and next column (diagonal)
    dia = np.zeros((nz, nb, nb))
    lo = np.zeros((nz, nb))  # -M[(i, j), (i, j - 1)]
    up = np.zeros((nz, nb))  # -M[(i, j), (i, j + 1)]
    rhs = np.zeros((nz, nb, 2))
    for j in range(nz):
        jm = (j - 1) % nz
        jp = (j + 1) % nz
        for i in range(nb):
            if not free[i, j]:
                dia[j, i, i] = 1.0
                continue
            xm = cx[j] * wz[j] / dx[i - 1] if i > 0 else 0.0
            xp = cx[j] * wz[j] / dx[i]
            zm = cz[jm] * wx[i] / dz[jm]
            zp = cz[j] * wx[i] / dz[j]
            dia[j, i, i] = xm + xp + zm + zp
            if i > 0 and free[i - 1, j]:
                dia[j, i, i - 1] = -xm
            if i < nb - 1 and free[i + 1, j]:
                dia[j, i, i + 1] = -xp
            if free[i, jm]:
                lo[j, i] = -zm
            if free[i, jp]:
                up[j, i] = -zp
            a = wx[i] * wz[j]
            rhs[j, i, 0] = -cos_nodes[j] * a
            rhs[j, i, 1] = -sin_nodes[j] * a
    # block Thomas on columns 0..nz-2 with two extra right sides per block column:
    # the coupling to the last column (B) and the loads
    n1 = nz - 1
    ncol = nb + 2
    dmod = np.empty((n1, nb, nb))
    y = np.zeros((n1, nb, ncol))  # (D'^-1) [B | r] per block after elimination
    sup = np.zeros((n1, nb, nb))  # D'^-1 U
    for j in range(n1):
        a = dia[j].copy()
        r = np.zeros((nb, nb + ncol))
        for i in range(nb):
            if j < n1 - 1:
                r[i, i] = up[j, i]  # U_j couples to column j + 1
            if j == 0:
                r[i, nb + i] += lo[0, i]  # row 0 couples to the last column
            if j == n1 - 1:
                r[i, nb + i] += up[j, i]  # row n1 - 1 couples to the last column
            r[i, 2 * nb] = rhs[j, i, 0]
            r[i, 2 * nb + 1] = rhs[j, i, 1]
        if j > 0:
            # subtract L_j (diag lo[j]) times the previous block's solution
            for i in range(nb):
                li = lo[j, i]
                if li != 0.0:
                    for q in range(nb):
                        a[i, q] -= li * sup[j - 1, i, q]
                    for q in range(ncol):
                        r[i, nb + q] -= li * y[j - 1, i, q]
        _dense_solve(a, r)
        dmod[j] = a
        for i in range(nb):
            for q in range(nb):
                sup[j, i, q] = r[i, q]
            for q in range(ncol):
                y[j, i, q] = r[i, nb + q]
    # back substitution: Y_j -= (D'^-1 U_j) Y_{j+1}
    for j in range(n1 - 2, -1, -1):
        for i in range(nb):
            for q in range(ncol):
                s = 0.0
                for t in range(nb):
                    s += sup[j, i, t] * y[j + 1, t, q]
                y[j, i, q] -= s
    # Schur complement of the last column: S = D_n - C Y_B, z = S^-1 (r_n - C Y_r)
    last = nz - 1
    s_mat = dia[last].copy()
    r_last = np.zeros((nb, 2))
    for i in range(nb):
        r_last[i, 0] = rhs[last, i, 0]
        r_last[i, 1] = rhs[last, i, 1]
        cu = up[last, i]  # couples to column 0
        cl = lo[last, i]  # couples to column n1 - 1
        for q in range(nb):
            s_mat[i, q] -= cu * y[0, i, q] + cl * y[n1 - 1, i, q]
        for q in range(2):
            r_last[i, q] -= cu * y[0, i, nb + q] + cl * y[n1 - 1, i, nb + q]
    zsol = _dense_solve(s_mat, r_last)
    kmat = np.zeros((2, 2))
    for j in range(nz):
        for i in range(nb):
            a = wx[i] * wz[j]
            for q in range(2):
                if j == last:
                    v = zsol[i, q]
                else:
                    v = y[j, i, nb + q]
                    for t in range(nb):
                        v -= y[j, i, t] * zsol[t, q]
                v = v * weight[i, j]
                kmat[0, q] += v * (2.0 * cos_nodes[j]) * a
                kmat[1, q] += v * (2.0 * sin_nodes[j]) * a
    return kmat


FD_STEP_STATE = 9
"""Length of the state vector of :func:`bearing_fd_step`: ``omega, k_eps, stale,
have_k, have_dk, solves, sweeps, error, film status``."""


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_fd_step(
    ex, ey, hex_, hey, hdx, hdy, bdt, lx, ly, w_rel, om, omd, mass, newton_tol, max_newton, cap,
    clearance, viscosity, radius, cos_faces, cos_nodes, sin_nodes, wx, wz, dx, dz, rtol,
    max_sweeps, check_every, omega_start, p, state, kmat, dkmat, use_map, tables, xi_max,
    map_scale, eps_map_max,
):  # fmt: skip
    """One implicit BDF2 step of the FD orbit: Newton on ``e`` for
    ``F(e, u) + W - m c a(e) = 0`` with ``de/dt = (e - h_e)/bdt``, each residual one
    film (:func:`bearing_film_solve`), the Newton matrix from the mobility map
    (:func:`mobility_newton_parts`) or, where that stops contracting, from the
    superposition (:func:`bearing_film_stiffness`). Reference:
    :meth:`solver.bearings._FdStepper.step_ref` (the same iteration in numpy on the
    film of solver.lubrication.reynolds).

    ``(ex, ey)`` is the predictor, ``(hex_, hey)``, ``(hdx, hdy)`` the BDF history of
    ``e`` and ``de/dt``, ``(lx, ly)`` the load, ``w_rel, om, omd`` the relative speed
    and the shell frame's speed and acceleration. Carried from step to step: ``p``
    (the warm pressure), ``state`` (:data:`FD_STEP_STATE` values), ``kmat``, ``dkmat``
    (the superposition's ``dF/du`` and its ``eps`` derivative). Returns
    ``(status, e_x, e_y, de_x/dt, de_y/dt, p_max, T_p)``: status 0 converged, 1 Newton
    did not (the step is to be retried shorter), 2 a film solve failed (its status,
    sweeps and error in ``state[8], state[6], state[7]``).

    The fixed-viscosity case of :func:`bearing_fd_step_oil`.
    """
    out = bearing_fd_step_oil(
        ex, ey, hex_, hey, hdx, hdy, bdt, lx, ly, w_rel, om, omd, mass, newton_tol, max_newton,
        cap, clearance, radius, viscosity, viscosity, 1.0, 1.0, False, 0.0, False, cos_faces,
        cos_nodes, sin_nodes, wx, wz, dx, dz, rtol, max_sweeps, check_every, omega_start, p,
        state, kmat, dkmat, use_map,
        tables.reshape(1, tables.shape[0], tables.shape[1], tables.shape[2]), 1.0, xi_max,
        map_scale, eps_map_max,
    )  # fmt: skip
    return out[0], out[1], out[2], out[3], out[4], out[5], out[6]


@njit(cache=True, nogil=True, error_model="numpy")
def bearing_fd_step_oil(
    ex, ey, hex_, hey, hdx, hdy, bdt, lx, ly, w_rel, om, omd, mass, newton_tol, max_newton, cap,
    clearance, radius, eta0, einf, rc, m, thin, alpha, frac, cos_faces, cos_nodes, sin_nodes,
    wx, wz, dx, dz, rtol, max_sweeps, check_every, omega_start, p, state, kmat, dkmat, use_map,
    tables, da, xi_max, map_scale, eps_map_max,
):  # fmt: skip
    """One implicit BDF2 step of the FD orbit: Newton on ``e`` for
    ``F(e, u) + W - m c a(e) = 0`` with ``de/dt = (e - h_e)/bdt``, each residual one
    film (:func:`bearing_film_solve`), the Newton matrix from the mobility map
    (:func:`mobility_newton_parts`) or, where that stops contracting, from the
    superposition (:func:`bearing_film_stiffness`). Reference:
    :meth:`solver.bearings._FdStepper.step_ref` (the same iteration in numpy on the
    film of solver.lubrication.reynolds).

    ``(ex, ey)`` is the predictor, ``(hex_, hey)``, ``(hdx, hdy)`` the BDF history of
    ``e`` and ``de/dt``, ``(lx, ly)`` the load, ``w_rel, om, omd`` the relative speed
    and the shell frame's speed and acceleration. Carried from step to step: ``p``
    (the warm pressure), ``state`` (:data:`FD_STEP_STATE` values), ``kmat``, ``dkmat``
    (the superposition's ``dF/du`` and its ``eps`` derivative). Returns
    ``(status, e_x, e_y, de_x/dt, de_y/dt, p_max, T_p)``: status 0 converged, 1 Newton
    did not (the step is to be retried shorter), 2 a film solve failed (its status,
    sweeps and error in ``state[8], state[6], state[7]``).

    The oil as in :func:`bearing_film_solve_oil` (Cross ``thin``, Barus ``alpha``, the
    film fraction ``frac``); ``p`` then holds the reduced pressure. The Newton matrix
    from the layered map of :func:`oil_map_apply` (``tables`` ``(n_abar, 4+, n_xi,
    n_g)``, layers ``da`` apart in ``alpha |W| / R^2``) with ``map_scale =
    c^3/(eta0 R^4)`` scaled to the Cross viscosity at the least film; the
    superposition weighted by ``dp/dq`` (:func:`barus_slope`). Returns also the Couette
    integral ``C`` and the side flow ``Q`` of the accepted film: ``(status, e_x, e_y,
    de_x/dt, de_y/dt, p_max, T_p, C, Q)``.
    """
    w_abs = abs(w_rel)
    abar_per_load = alpha / (radius * radius)
    c = clearance
    a_acc = c * (1.0 / bdt**2 - om * om)  # d(acc)/de = [[a, -b], [b, a]]
    b_acc = c * (2.0 * om / bdt + omd)
    du_a = c / bdt  # d(U)/de = [[du_a, du_b], [-du_b, du_a]]
    du_b = 0.5 * c * w_rel
    last = np.inf
    for it in range(max_newton):
        edx = (ex - hex_) / bdt
        edy = (ey - hey) / bdt
        ux = c * (edx + 0.5 * w_rel * ey)
        uy = c * (edy - 0.5 * w_rel * ex)
        eps = math.hypot(ex, ey)
        psi = math.atan2(ey, ex) if eps > 1e-14 else 0.0
        cq = math.cos(psi)
        sq = math.sin(psi)
        u_r = cq * ux + sq * uy
        u_t = -sq * ux + cq * uy
        omega = state[0] if math.isfinite(state[0]) else omega_start
        fr, ft, p_max, t_p, omega, sweeps, rel, st, c_int, q_side = bearing_film_solve_oil(
            eps, u_r, u_t, clearance, radius, eta0, einf, rc, m, thin, w_abs, alpha, frac,
            cos_faces, cos_nodes, sin_nodes, wx, wz, dx, dz, p, omega, rtol, max_sweeps,
            check_every,
        )  # fmt: skip
        state[0] = omega
        state[6] = sweeps
        state[7] = rel
        if st != OK:
            state[8] = st
            return 2, ex, ey, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        state[5] += 1.0
        fx = cq * fr - sq * ft
        fy = sq * fr + cq * ft
        accx = c * ((edx - hdx) / bdt - 2.0 * om * edy - omd * ey - om * om * ex)
        accy = c * ((edy - hdy) / bdt + 2.0 * om * edx + omd * ex - om * om * ey)
        rx = fx + lx - mass * accx
        ry = fy + ly - mass * accy
        ok = False
        if use_map and not (state[2] > 0.0 and it > 0):
            scale = map_scale
            if thin:
                h_min = clearance * (1.0 - min(eps, 0.999))
                scale = map_scale * eta0 / oil_cross(eta0, einf, w_abs * radius / h_min, rc, m)
            ok, k_loc, dfdeps = mobility_newton_parts_oil(
                tables, da, xi_max, scale, eps_map_max, eps, fr, ft, abar_per_load
            )
        if not ok:
            if it == 0 or state[2] > 0.0 or state[3] == 0.0:
                k_eps = state[1]
                drift = abs(eps - k_eps) > 0.05 * (1.0 - k_eps) + 0.01
                weight = np.ones(p.shape)
                if alpha > 0.0:
                    for i in range(p.shape[0]):
                        for j in range(p.shape[1]):
                            weight[i, j] = barus_slope(p[i, j], alpha)
                kk = bearing_film_stiffness_oil(
                    eps, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces,
                    cos_nodes, sin_nodes, wx, wz, dx, dz, p <= 0.0, weight,
                )  # fmt: skip
                kmat[:, :] = kk
                state[3] = 1.0
                if drift or it >= 2 or state[4] == 0.0:
                    d = 1e-5 * (1.0 - eps) + 1e-8
                    k2 = bearing_film_stiffness_oil(
                        eps + d, clearance, radius, eta0, einf, rc, m, thin, w_abs, cos_faces,
                        cos_nodes, sin_nodes, wx, wz, dx, dz, p <= 0.0, weight,
                    )  # fmt: skip
                    dkmat[:, :] = (k2 - kk) / d
                    state[4] = 1.0
                    state[1] = eps
            k_loc = kmat.copy()
            dfdeps = np.empty(2)
            dfdeps[0] = dkmat[0, 0] * u_r + dkmat[0, 1] * u_t
            dfdeps[1] = dkmat[1, 0] * u_r + dkmat[1, 1] * u_t
        state[2] = 0.0
        # k_s = q k_loc q^T, q = [[cq, -sq], [sq, cq]]
        t11 = cq * k_loc[0, 0] - sq * k_loc[1, 0]
        t12 = cq * k_loc[0, 1] - sq * k_loc[1, 1]
        t21 = sq * k_loc[0, 0] + cq * k_loc[1, 0]
        t22 = sq * k_loc[0, 1] + cq * k_loc[1, 1]
        s11 = t11 * cq - t12 * sq
        s12 = t11 * sq + t12 * cq
        s21 = t21 * cq - t22 * sq
        s22 = t21 * sq + t22 * cq
        # dF/de: the eps derivative along q[:, 0], the turn of the frame along q[:, 1]
        gx = cq * dfdeps[0] - sq * dfdeps[1]
        gy = sq * dfdeps[0] + cq * dfdeps[1]
        j11 = gx * cq
        j12 = gx * sq
        j21 = gy * cq
        j22 = gy * sq
        if eps > 1e-9:
            vx = -fy - (s11 * (-uy) + s12 * ux)  # z x F - k_s (z x U)
            vy = fx - (s21 * (-uy) + s22 * ux)
            j11 += vx * (-sq) / eps
            j12 += vx * cq / eps
            j21 += vy * (-sq) / eps
            j22 += vy * cq / eps
        j11 += s11 * du_a + s12 * (-du_b) - mass * a_acc
        j12 += s11 * du_b + s12 * du_a - mass * (-b_acc)
        j21 += s21 * du_a + s22 * (-du_b) - mass * b_acc
        j22 += s21 * du_b + s22 * du_a - mass * a_acc
        det = j11 * j22 - j12 * j21
        if det == 0.0 or not math.isfinite(det):
            break
        dex = -(j22 * rx - j12 * ry) / det
        dey = -(-j21 * rx + j11 * ry) / det
        nx_ = ex + dex
        ny_ = ey + dey
        n_new = math.hypot(nx_, ny_)
        if n_new > cap:
            f = max(0.0, cap - eps) / max(n_new - eps, 1e-300) * 0.9
            nx_ = ex + dex * f
            ny_ = ey + dey * f
        size = math.hypot(dex, dey)
        if size < newton_tol:
            return 0, nx_, ny_, (nx_ - hex_) / bdt, (ny_ - hey) / bdt, p_max, t_p, c_int, q_side
        # a Jacobian that no longer contracts fast is refreshed at the next iterate
        state[2] = 1.0 if size > 0.3 * last else 0.0
        last = size
        ex = nx_
        ey = ny_
    state[2] = 1.0
    return 1, ex, ey, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
