"""The ring pack's numba kernels, each beside its plain reference.

The ring-face film of :mod:`solver.rings.model` (one land's 1-D average Reynolds film
with tabulated roughness functions, the ring's radial balance, the march over a cycle)
and the blow-by labyrinth of :mod:`solver.rings.blowby` (the compressible end-gap
orifice, one implicit cycle of the land pressures). Each ``@njit(cache=True,
nogil=True)`` kernel ``name`` has its plain Python/numpy twin ``name_ref`` in its
section (the land film's own reference is :func:`solver.rings.model.land_film`, which
needs the film assembly of :mod:`solver.lubrication.reynolds`);
``tests/solver/rings/test_kernels.py`` holds each pair together.

The generic kernels (tridiagonal, active-set LCP, mass-conserving cavitation, the oil's
Cross law) come from :mod:`solver.lubrication.kernels`; the status codes are theirs.

numba's cache keys each kernel on the source of this file alone: a change here
recompiles these kernels only, and a change to a generic kernel they call would not be
seen by their cache. :data:`GENERIC_SOURCE` holds a hash of the generic kernels' source in
this file, so that such a change makes ``tests/solver/test_kernel_caches.py`` fail until it
is updated here, which rebuilds this cache.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from solver.lubrication.kernels import (
    STATUS_TEXT,
    lcp_tridiag,
    mass_conserving_tridiag,
    oil_cross,
    tridiag_solve,
)

GENERIC_SOURCE = "1292201788cf85de830a76276abe3c13bab4defb1d4933e308d8cb2f58940bac"
"""sha256 of the source of the :mod:`solver.lubrication.kernels` kernels (and their
constants) that these kernels call, as ``tests/solver/test_kernel_caches.py`` computes
it: part of this file, so that a change there rebuilds this file's numba cache."""

# --- ring pack ---
#
# The ring-face film of solver.rings: one land's 1-D average Reynolds film on its
# uniform grid, with the roughness functions read from tables uniform in ln H (rows
# RING_*), the ring's radial balance and its march in time. Plain references:
# ``ring_table_ref`` (the table read), ``ring_march_ref`` (the march, on any land
# model); the land film itself is :func:`solver.rings.land_film` through
# solver.lubrication.reynolds with the exact roughness functions (it needs the film
# assembly, which lives above this module). tests/solver/rings/test_kernels.py holds
# each pair together.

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
def ring_land_exit_flux(u, h_oil, act, theta, p, a, c):
    """The oil leaving the land at its trailing edge, along ``+z`` per unit
    circumference [m^2/s], at the solution :func:`ring_land_friction` left (its film
    fraction swept): the finite-volume flux ``q = U/2 theta C - A dp/dz`` (the one
    :func:`solver.lubrication.reynolds.face_fluxes` gives) through the last face in the
    sliding direction whose upstream node holds oil. A starved outlet's dry nodes hold
    none: the oil leaves through its meniscus face. A land dry from edge to edge passes
    the liner's layer ``U h_oil`` under it untouched; no sliding (``u = 0``), no edge
    trails and it returns 0."""
    n = p.shape[0]
    full = 1.0 - 1e-12
    if u > 0.0:
        for j in range(n - 2, -1, -1):
            if act[j] or theta[j] >= full:
                return 0.5 * u * c[j] * theta[j] - a[j] * (p[j + 1] - p[j])
    elif u < 0.0:
        for j in range(1, n):
            if act[j] or theta[j] >= full:
                return 0.5 * u * c[j - 1] * theta[j] - a[j - 1] * (p[j] - p[j - 1])
    else:
        return 0.0
    return u * max(h_oil, 0.0)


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

    The liner's oil ahead of the ring per step: ``h_oil[k]`` [m], ``<= 0`` flooded
    (:func:`ring_land_solve`).

    ``hist`` holds ``ln h_m`` at the two steps before the first. ``out`` rows:
    ``h_m, dh_m/dt, hydro, contact, shear friction, boundary friction, residual, exit
    flux`` (forces per unit circumference, frictions on the liner along ``+z``; the
    exit flux is the trailing land's :func:`ring_land_exit_flux`, along ``+z``).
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
        ek, ik, rk, hk = eta[k], einf[k], rc[k], h_oil[k]
        r, hdot, hydro, contact, st = ring_balance(
            x, h1, h2, steady, dt, u, k, pa, pb, pback, load, dn, df, wn, dz, tab, lnh0, inv,
            sigma, ek, ik, rk, m, thin, hk, model, act, theta, p, a, c,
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
            if abs(r / s) < xtol:
                # a slope taken across a jump of the residual (a starved meniscus
                # crossing a node) is steep enough to stall the step: the default one
                s = -2.0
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
                inv, sigma, ek, ik, rk, m, thin, hk, model, act, theta, p, a, c,
            )  # fmt: skip
            if st != 0:
                return 10 + st, k, abs(r), it
            if xn != x:
                sn = (rn - r) / (xn - x)
                # the residual rose where it should fall (a kink at a starved meniscus):
                # the default slope next, or a steep old one creeps at it for ever
                slope = sn if sn < 0.0 else -2.0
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
        jt = nl - 1 if u > 0.0 else 0  # the land the liner leaves last
        out[7, k] = ring_land_exit_flux(u, hk, act[jt], theta[jt], p[jt], a[jt], c[jt])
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
    balance, friction, u_arr, mu_f, hist, steady_first, tol, xtol, max_iter, x_lo, x_hi,
    exit_flux=None,
):  # fmt: skip
    """Reference of :func:`ring_march`: the same bracketed secant iteration on
    ``x = ln h_m`` at each step, in plain Python, on any land model.

    ``balance(x, h1, h2, steady, k)`` returns ``(r, hdot, hydro, contact)`` (the
    residual over the load scale, the squeeze rate, the film and asperity loads per
    unit circumference) at ``h_m = exp(x)``, step ``k`` with the two previous films
    ``h1``, ``h2``; ``friction(h, u, k)`` the hydrodynamic shear on the liner at the
    state the last call of ``balance`` left, and ``exit_flux(h, u, k)`` (optional; 0
    without it) the oil the trailing land passes there. Returns ``(status, step, worst
    residual, most iterations, out)``, ``out`` rows as in :func:`ring_march`.
    """
    nsteps = len(u_arr)
    out = np.zeros((8, nsteps))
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
            s = slope if slope < 0.0 and abs(r / slope) >= xtol else -2.0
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
            if xn != x:
                slope = (rn - r) / (xn - x) if (rn - r) / (xn - x) < 0.0 else -2.0
            x, r = xn, rn
            if r > 0.0:
                xa, have_a = x, True
            elif r < 0.0:
                xb, have_b = x, True
            done = abs(r) <= tol or (have_a and have_b and xb - xa <= xtol)
        worst = max(worst, abs(r))
        most = max(most, it)
        h = math.exp(x)
        shear = friction(h, u, k)
        flux = 0.0 if exit_flux is None else exit_flux(h, u, k)
        out[:, k] = (h, hdot, hydro, contact, shear, -mu_f * contact * np.sign(u), r, flux)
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
