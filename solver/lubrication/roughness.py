"""Rough surfaces: Greenwood–Tripp contact and Patir–Cheng flow factors (docs/model.md
§Mixed lubrication).

Everything here is a pure function of the film ratio ``H = h / sigma`` (nominal gap over
composite RMS roughness), vectorised over arrays of ``H``; SI inside.

- :func:`greenwood_tripp` — the Gaussian tail moments ``F_n(H)``, n = 0, 1/2, ..., 5/2.
- :class:`AsperityParams`, :func:`asperity_pressure`, :func:`contact_area_fraction`,
  :func:`composite_modulus` — Greenwood–Tripp asperity contact.
- :func:`expected_gap`, :func:`expected_gap_slope` — the Gaussian mean gap ``h_T``.
- :data:`PATIR_CHENG` — every published Patir–Cheng fit coefficient, one row per ``gamma``.
- :func:`phi_z`, :func:`phi_x`, :func:`phi_s` — pressure and shear flow factors.
- :func:`phi_f`, :func:`phi_fs`, :func:`phi_fp` — shear-stress factors.

Frame: docs/model.md §Average Reynolds equation writes the equation with the sliding direction ``z``
and the other direction ``x``. Patir & Cheng call the sliding direction ``x``. So
:func:`phi_z` here is Patir–Cheng's ``phi_x`` and :func:`phi_x` here is their ``phi_y``.
``gamma`` is Peklenik's surface-pattern parameter, the ratio of the correlation lengths
along and across the sliding direction: ``gamma > 1`` longitudinal streaks (along the
sliding), ``gamma < 1`` transverse ridges, ``gamma = 1`` isotropic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import special

from solver.params import InputError

__all__ = [
    "GT_ORDERS",
    "PATIR_CHENG",
    "PC_GAMMAS",
    "PC_H_MIN",
    "AsperityParams",
    "PatirChengRow",
    "asperity_pressure",
    "combined_roughness",
    "composite_modulus",
    "contact_area_fraction",
    "expected_gap",
    "expected_gap_slope",
    "greenwood_tripp",
    "phi_f",
    "phi_fp",
    "phi_fs",
    "phi_s",
    "phi_x",
    "phi_z",
    "pressure_flow_factor",
    "shear_flow_factor",
    "shear_stress_factor",
]

Array = NDArray[np.float64]

_SQRT_2PI = math.sqrt(2.0 * math.pi)
_SQRT_PI = math.sqrt(math.pi)


def _as_array(H: ArrayLike) -> Array:
    return np.asarray(H, dtype=np.float64)


def _ret(x: Array, like: ArrayLike) -> Array | float:
    """A float for a scalar input, an array of the input's shape otherwise."""
    return float(x) if np.ndim(like) == 0 else x


def _normal_pdf(H: Array) -> Array:
    return np.exp(-0.5 * H * H) / _SQRT_2PI


# --------------------------------------------------------------------------------------
# Greenwood–Tripp integrals
# --------------------------------------------------------------------------------------

GT_ORDERS: tuple[float, ...] = (0.0, 0.5, 1.0, 1.5, 2.0, 2.5)
"""Orders ``n`` for which :func:`greenwood_tripp` has closed forms."""

_H_KUMMER = 0.5  # half orders: Kummer (hyp1f1) form below, Bessel-K form above
_H_SERIES = 10.0  # every order: asymptotic series above
_N_SERIES = 24  # terms; at H = 10 the 24th is below 1e-17 of the sum for n <= 5/2


def _scaled_series(n: float, H: Array) -> Array:
    """``G_n(H) = F_n(H) / phi(H)`` from its asymptotic series, for ``H >= 10``.

    G_n = Gamma(n+1) H^-(n+1) sum_k (-1)^k (n+1)_(2k) / (k! (2 H^2)^k)
    """
    inv = 1.0 / (2.0 * H * H)
    term = np.ones_like(H)
    total = np.ones_like(H)
    for k in range(1, _N_SERIES + 1):
        term = term * (-(n + 2 * k - 1) * (n + 2 * k) * inv / k)
        total = total + term
    return math.gamma(n + 1.0) * H ** (-(n + 1.0)) * total


def _half_order_kummer(n: float, H: Array) -> Array:
    """``F_n`` for half-integer ``n`` and ``H < 0.5`` from Kummer's M.

    F_n = Gamma(n+1) 2^(-(n+1)/2) / sqrt(2 pi) *
          [ sqrt(pi)/Gamma(n/2+1) M(-n/2, 1/2, -H^2/2)
            - sqrt(2 pi) H / Gamma((n+1)/2) M((1-n)/2, 3/2, -H^2/2) ]

    (D_{-n-1} written with M and Kummer's transformation applied, so no exp(H^2/2)
    growth appears; both terms are positive for H <= 0).
    """
    x = -0.5 * H * H
    pre = math.gamma(n + 1.0) * 2.0 ** (-(n + 1.0) / 2.0) / _SQRT_2PI
    even = _SQRT_PI / math.gamma(n / 2.0 + 1.0) * special.hyp1f1(-n / 2.0, 0.5, x)
    odd = _SQRT_2PI / math.gamma((n + 1.0) / 2.0) * special.hyp1f1((1.0 - n) / 2.0, 1.5, x)
    return pre * (even - H * odd)


def _half_order_bessel(n: float, H: Array) -> Array:
    """``G_n = F_n / phi`` for half-integer ``n`` and ``0.5 <= H < 10`` from K_1/4, K_3/4.

    With x = H^2/4 and exponentially scaled Bessel functions kve(v, x) = e^x K_v(x):
    G_-1/2 = sqrt(H/2) kve(1/4, x),  G_1/2 = sqrt(H/2) (H/2) (kve(3/4, x) - kve(1/4, x)),
    then G_(m+2) = (m+1) G_m - H G_(m+1) for 3/2 and 5/2.
    """
    x = 0.25 * H * H
    root = np.sqrt(0.5 * H)
    g_m = root * special.kve(0.25, x)
    g_p = root * (0.5 * H) * (special.kve(0.75, x) - special.kve(0.25, x))
    if n == 0.5:
        return g_p
    g_3 = 0.5 * g_m - H * g_p
    if n == 1.5:
        return g_3
    return 1.5 * g_p - H * g_3


def _integer_order(n: float, H: Array) -> Array:
    """``F_n`` for n = 0, 1, 2 and ``H < 10`` from erfc (erfcx-scaled for H >= 0).

    F_0 = erfc(H/sqrt 2)/2,  F_1 = phi - H F_0,  F_2 = F_0 - H F_1 = (1 + H^2) F_0 - H phi.
    For H >= 0 the same recurrence runs on G_n = F_n/phi with G_0 = sqrt(pi/2) erfcx(H/sqrt 2),
    so nothing underflows before the final product.
    """
    out = np.empty_like(H)
    neg = H < 0.0
    if neg.any():
        h = H[neg]
        f0 = 0.5 * special.erfc(h / math.sqrt(2.0))
        f1 = _normal_pdf(h) - h * f0
        out[neg] = f0 if n == 0.0 else (f1 if n == 1.0 else f0 - h * f1)
    pos = ~neg
    if pos.any():
        h = H[pos]
        g0 = math.sqrt(0.5 * math.pi) * special.erfcx(h / math.sqrt(2.0))
        g1 = 1.0 - h * g0
        g = g0 if n == 0.0 else (g1 if n == 1.0 else g0 - h * g1)
        out[pos] = _normal_pdf(h) * g
    return out


def greenwood_tripp(order: float, H: ArrayLike) -> Array | float:
    r"""Greenwood–Tripp integral :math:`F_n(H)`, the Gaussian tail moment.

    .. math::
        F_n(H) = \frac{1}{\sqrt{2\pi}} \int_H^\infty (s - H)^n e^{-s^2/2}\, ds
               = \frac{\Gamma(n+1)}{\sqrt{2\pi}} e^{-H^2/4} D_{-n-1}(H)

    Closed forms, no fits: erfc for n = 0, 1, 2 (``F_0 = erfc(H/√2)/2``,
    ``F_1 = φ(H) − H F_0``, ``F_2 = (1 + H²) F_0 − H φ(H)``); for n = 1/2, 3/2, 5/2 the
    modified Bessel functions ``K_1/4``, ``K_3/4`` of ``H²/4`` (0.5 ≤ H < 10) and Kummer's
    function (H < 0.5, including the negative films of hard contact). Above H = 10 all
    orders use the asymptotic series of ``F_n/φ``, summed to below round-off. The
    recurrences ``F_n' = −n F_{n−1}`` and ``F_{n+2} = (n+1) F_n − H F_{n+1}`` hold.

    Parameters
    ----------
    order : float
        n, one of :data:`GT_ORDERS` (0, 1/2, 1, 3/2, 2, 5/2) [-]
    H : array_like
        Film ratio h/σ, nominal gap over composite RMS roughness [-]

    Returns
    -------
    F : float or ndarray
        F_n(H) [-], same shape as ``H``

    Notes
    -----
    Relative error below 1e-9 against adaptive quadrature for H in [-12, 30]. Positive
    and decreasing wherever it is representable; it underflows to exactly 0 beyond
    H ≈ 38 (true value below 1e-308), never to NaN. For H → −∞ it grows like (−H)^n.

    References
    ----------
    Greenwood, J. A., Tripp, J. H., "The contact of two nominally flat rough surfaces",
    Proc. Inst. Mech. Eng. 185 (1970-71) 625-633.
    """
    n = float(order)
    if n not in GT_ORDERS:
        raise InputError("order", order, f"one of {GT_ORDERS}")
    h = _as_array(H)
    flat = np.atleast_1d(h).ravel()
    out = np.full(flat.shape, np.nan)
    big = flat >= _H_SERIES
    if big.any():
        out[big] = _normal_pdf(flat[big]) * _scaled_series(n, flat[big])
    if n in (0.0, 1.0, 2.0):
        mid = flat < _H_SERIES
        if mid.any():
            out[mid] = _integer_order(n, flat[mid])
    else:
        low = flat < _H_KUMMER
        if low.any():
            out[low] = _half_order_kummer(n, flat[low])
        mid = (flat >= _H_KUMMER) & (flat < _H_SERIES)
        if mid.any():
            out[mid] = _normal_pdf(flat[mid]) * _half_order_bessel(n, flat[mid])
    return _ret(out.reshape(h.shape), H)


# --------------------------------------------------------------------------------------
# Asperity contact
# --------------------------------------------------------------------------------------


def composite_modulus(E1: float, nu1: float, E2: float, nu2: float) -> float:
    r"""Composite elastic modulus in the paper's convention.

    .. math::
        \frac{2}{E'} = \frac{1-\nu_1^2}{E_1} + \frac{1-\nu_2^2}{E_2}

    This ``E'`` goes with the coefficient ``8√2π/15`` of :func:`asperity_pressure`.
    (Papers writing ``16√2π/15`` use ``1/E* = (1-ν1²)/E1 + (1-ν2²)/E2 = 2/E'``: the
    same pressure.) Two equal materials give ``E' = E/(1-ν²)``.

    Parameters
    ----------
    E1, E2 : float
        Young's moduli of the two surfaces [Pa]
    nu1, nu2 : float
        Poisson's ratios [-], in (-1, 0.5]

    Returns
    -------
    E_prime : float
        Composite modulus E' [Pa]

    References
    ----------
    Cho, Kim, Oh & Han 2003 (paper Eqs. 9-10); Greenwood & Tripp 1970-71.
    """
    for name, E in (("E1", E1), ("E2", E2)):
        if not (math.isfinite(E) and E > 0.0):
            raise InputError(name, E, "> 0 Pa")
    for name, nu in (("nu1", nu1), ("nu2", nu2)):
        if not (-1.0 < nu <= 0.5):
            raise InputError(name, nu, "(-1, 0.5]")
    return 2.0 / ((1.0 - nu1**2) / E1 + (1.0 - nu2**2) / E2)


@dataclass(frozen=True)
class AsperityParams:
    """Greenwood–Tripp asperity model of a contact pair; built once per engine.

    density : summit density n [1/m²]
    summit_radius : mean summit radius of curvature β [m]
    sigma : composite RMS roughness σ = sqrt(σ1² + σ2²) [m] (the summit-height spread
        is taken equal to it, as in the paper)
    composite_modulus : E' with 2/E' = (1-ν1²)/E1 + (1-ν2²)/E2 [Pa]
        (see :func:`composite_modulus`)

    Typical values: nβσ ≈ 0.03–0.05 and σ/β ≈ 1e-4–1e-2 are the ranges Greenwood &
    Tripp (1970-71) quote for engineering surfaces; ring-pack and skirt models commonly
    take nβσ = 0.04 and σ/β ≈ 1e-4–1e-3 for plateau-honed liners (the defaults of
    :meth:`from_roughness`: 0.04 and 1e-3). These ranges are as quoted in that
    literature, not re-checked against the original papers here. Grey cast iron on cast
    iron or steel: E' ≈ 1.2e11–2.3e11 Pa in this convention.
    """

    density: float
    summit_radius: float
    sigma: float
    composite_modulus: float

    def __post_init__(self) -> None:
        for name in ("density", "summit_radius", "sigma", "composite_modulus"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise InputError(name, value, "> 0 and finite")

    @classmethod
    def from_roughness(
        cls,
        sigma: float,
        composite_modulus: float,
        n_beta_sigma: float = 0.04,
        sigma_over_beta: float = 1.0e-3,
    ) -> AsperityParams:
        """Build from σ [m], E' [Pa] and the dimensionless groups nβσ [-] and σ/β [-]."""
        beta = sigma / sigma_over_beta
        return cls(n_beta_sigma / (beta * sigma), beta, sigma, composite_modulus)

    @property
    def n_beta_sigma(self) -> float:
        """nβσ [-]."""
        return self.density * self.summit_radius * self.sigma

    @property
    def sigma_over_beta(self) -> float:
        """σ/β [-]."""
        return self.sigma / self.summit_radius

    @property
    def pressure_coefficient(self) -> float:
        """K = (8√2π/15) (nβσ)² √(σ/β) [-], so that P_c = K E' F_5/2(H)."""
        return (
            8.0
            * math.sqrt(2.0)
            * math.pi
            / 15.0
            * self.n_beta_sigma**2
            * math.sqrt(self.sigma_over_beta)
        )


def asperity_pressure(H: ArrayLike, params: AsperityParams) -> Array | float:
    r"""Greenwood–Tripp nominal asperity contact pressure (paper Eq. 9).

    .. math::
        P_c(H) = \frac{8\sqrt{2}\,\pi}{15} (n\beta\sigma)^2 \sqrt{\frac{\sigma}{\beta}}
                 \, E' F_{5/2}(H), \qquad \frac{2}{E'} = \frac{1-\nu_1^2}{E_1}
                 + \frac{1-\nu_2^2}{E_2}

    Parameters
    ----------
    H : array_like
        Film ratio h/σ [-]
    params : AsperityParams
        Summit density, radius, σ and E' (paper's modulus convention)

    Returns
    -------
    P_c : float or ndarray
        Contact pressure on the nominal area [Pa]

    Notes
    -----
    Valid for any H (Gaussian summit heights); it falls like φ(H) H^-3.5, below 1e-16
    of its H = 0 value by H = 8, and is exactly 0 past H ≈ 38.

    References
    ----------
    Greenwood & Tripp 1970-71; Cho, Kim, Oh & Han 2003, Eq. 9.
    """
    f = _as_array(greenwood_tripp(2.5, H))
    return _ret(params.pressure_coefficient * params.composite_modulus * f, H)


def contact_area_fraction(H: ArrayLike, params: AsperityParams) -> Array | float:
    r"""Real over nominal contact area (paper Eq. 10).

    .. math::
        A_c / A = \pi^2 (n\beta\sigma)^2 F_2(H)

    Parameters
    ----------
    H : array_like
        Film ratio h/σ [-]
    params : AsperityParams
        Only nβσ enters

    Returns
    -------
    fraction : float or ndarray
        A_c/A [-]

    References
    ----------
    Greenwood & Tripp 1970-71; Cho, Kim, Oh & Han 2003, Eq. 10.
    """
    f = _as_array(greenwood_tripp(2.0, H))
    return _ret(math.pi**2 * params.n_beta_sigma**2 * f, H)


def combined_roughness(sigma1: float, sigma2: float) -> float:
    """Composite RMS roughness σ = sqrt(σ1² + σ2²) [m] of two surfaces σ1, σ2 [m]."""
    return math.hypot(sigma1, sigma2)


# --------------------------------------------------------------------------------------
# Mean gap
# --------------------------------------------------------------------------------------


def expected_gap(H: ArrayLike) -> Array | float:
    r"""Mean gap over σ, ``h_T/σ``, between surfaces with Gaussian composite heights.

    .. math::
        \frac{h_T}{\sigma} = \int_{-\infty}^{H} (H - s)\,\varphi(s)\, ds
          = \frac{H}{2}\left(1 + \operatorname{erf}\frac{H}{\sqrt 2}\right)
            + \frac{e^{-H^2/2}}{\sqrt{2\pi}} = H + F_1(H) = F_1(-H)

    (where the local gap h − δ would be negative the surfaces touch and the gap is 0).
    ``h_T → h`` for large H (``h_T/σ − H = F_1(H)``, 3.8e-4 at H = 3) and ``h_T → 0``
    as H → −∞.

    Parameters
    ----------
    H : array_like
        Film ratio h/σ [-]

    Returns
    -------
    hT : float or ndarray
        h_T/σ [-]

    Notes
    -----
    Patir & Cheng (1978) state h_T for a polynomial approximation of the Gaussian; the
    model (docs/model.md §Average Reynolds equation) takes the Gaussian itself, used here
    for every H (no switch at H = 3).

    References
    ----------
    Patir & Cheng, J. Lubr. Technol. 100 (1978) 12-17; docs/model.md §Average Reynolds equation.
    """
    return _ret(_as_array(greenwood_tripp(1.0, -_as_array(H))), H)


def expected_gap_slope(H: ArrayLike) -> Array | float:
    r"""``dh_T/dh`` of :func:`expected_gap`: the probability that a point is not in contact.

    .. math::
        \frac{dh_T}{dh} = 1 - F_0(H) = \frac{1}{2}\operatorname{erfc}\left(-\frac{H}{\sqrt 2}\right)

    Parameters
    ----------
    H : array_like
        Film ratio h/σ [-]

    Returns
    -------
    slope : float or ndarray
        dh_T/dh [-], in (0, 1)
    """
    h = _as_array(H)
    return _ret(0.5 * special.erfc(-h / math.sqrt(2.0)), H)


# --------------------------------------------------------------------------------------
# Patir–Cheng coefficient table
# --------------------------------------------------------------------------------------

PC_H_MIN = 0.5
"""Lower end of the range of every Patir–Cheng fit [-]; below it the fits are held."""

_PHI_S_SWITCH = 5.0  # phi_s: power-exponential fit up to here, A2 exp(-H/4) beyond
_PHI_FS_CUTOFF = 7.0  # phi_fs: fit up to here, 0 beyond (as published)


@dataclass(frozen=True)
class PatirChengRow:
    """Published fit coefficients for one surface-pattern parameter gamma.

    Pressure flow factor along the sliding direction (Patir & Cheng 1978):
        gamma <= 1:  phi = 1 - C exp(-r H)      (``pressure_form = "exp"``)
        gamma >  1:  phi = 1 + C H^-r           (``pressure_form = "power"``)
    Shear flow factor of one rough surface (Patir & Cheng 1978):
        H <= 5:  Phi_s = A1 H^alpha1 exp(-alpha2 H + alpha3 H^2);  H > 5:  A2 exp(-0.25 H)
    Shear-stress factors (Patir & Cheng 1979):
        Phi_fs = A3 H^alpha4 exp(-alpha5 H + alpha6 H^2) for H <= 7, 0 beyond
        phi_fp = 1 - D exp(-s H)
    All for H >= 0.5.
    """

    pressure_form: Literal["exp", "power"]
    C: float
    r: float
    A1: float
    alpha1: float
    alpha2: float
    alpha3: float
    A2: float
    A3: float
    alpha4: float
    alpha5: float
    alpha6: float
    D: float
    s: float
    source: str


_SRC_1978 = "Patir & Cheng 1978, J. Lubr. Technol. 100:12-17 (phi_x: C, r; Phi_s: A1..A2)"
_SRC_1979 = "Patir & Cheng 1979, J. Lubr. Technol. 101:220-229 (Phi_fs: A3..alpha6; phi_fp: D, s)"

# One row per gamma, every coefficient as printed in the two papers. What was checked
# here (no copy of the papers was at hand; each check is independent of the others):
#  * phi_x, all rows: C and r agree within 0.02 with a least-squares fit in ln(gamma)
#    of this table found in public code (rboman/progs apps/EHD/EHD/ehd_flow_factors.c:
#    C = 0.89679 - 0.26591 ln g, r = 0.43006 - 0.10828 g + 0.23821 g^2 for g < 1,
#    C = -0.10667 + 0.1075 g with r = 1.5 for g > 1); gamma = 1 (0.90, 0.56) also in a
#    second public code.
#  * Phi_s, all rows: the two published branches meet at H = 5 to 0.1 % in every row
#    (A2 exp(-1.25) = A1 5^alpha1 exp(-5 alpha2 + 25 alpha3)), which a mistyped
#    coefficient would break; A2 is also near the same public code's ln(gamma) fit.
#  * Phi_fs and phi_fp, gamma = 1 (11.1, 2.31, 2.38, 0.11; 1.40, 0.66): match
#    rboman/progs apps/EHD/EHD/ehd_flow_cisail.c. The other six rows of Phi_fs and
#    phi_fp are NOT confirmed against a source: they are transcribed from the 1979
#    tables as recalled, with no internal check available. Treat gamma != 1 shear-stress
#    factors as provisional.
PATIR_CHENG: dict[float, PatirChengRow] = {
    1.0 / 9.0: PatirChengRow(
        "exp", 1.48, 0.42, 2.046, 1.12, 0.78, 0.03, 1.856,
        14.1, 2.45, 2.30, 0.10, 1.51, 0.52,
        f"{_SRC_1978}; {_SRC_1979} [Phi_fs, phi_fp unconfirmed]",
    ),
    1.0 / 6.0: PatirChengRow(
        "exp", 1.38, 0.42, 1.962, 1.08, 0.77, 0.03, 1.754,
        13.4, 2.42, 2.30, 0.10, 1.51, 0.54,
        f"{_SRC_1978}; {_SRC_1979} [Phi_fs, phi_fp unconfirmed]",
    ),
    1.0 / 3.0: PatirChengRow(
        "exp", 1.18, 0.42, 1.858, 1.01, 0.76, 0.03, 1.561,
        12.3, 2.32, 2.30, 0.10, 1.47, 0.58,
        f"{_SRC_1978}; {_SRC_1979} [Phi_fs, phi_fp unconfirmed]",
    ),
    1.0: PatirChengRow(
        "exp", 0.90, 0.56, 1.899, 0.98, 0.92, 0.05, 1.126,
        11.1, 2.31, 2.38, 0.11, 1.40, 0.66,
        f"{_SRC_1978}; {_SRC_1979}",
    ),
    3.0: PatirChengRow(
        "power", 0.225, 1.5, 1.560, 0.85, 1.13, 0.08, 0.556,
        9.8, 2.25, 2.80, 0.18, 0.98, 0.79,
        f"{_SRC_1978}; {_SRC_1979} [Phi_fs, phi_fp unconfirmed]",
    ),
    6.0: PatirChengRow(
        "power", 0.520, 1.5, 1.290, 0.62, 1.09, 0.08, 0.388,
        10.1, 2.25, 2.90, 0.18, 0.97, 0.91,
        f"{_SRC_1978}; {_SRC_1979} [Phi_fs, phi_fp unconfirmed]",
    ),
    9.0: PatirChengRow(
        "power", 0.870, 1.5, 1.011, 0.54, 1.07, 0.08, 0.295,
        8.7, 2.15, 2.97, 0.18, 0.73, 0.91,
        f"{_SRC_1978}; {_SRC_1979} [Phi_fs, phi_fp unconfirmed]",
    ),
}  # fmt: skip

PC_GAMMAS: tuple[float, ...] = tuple(sorted(PATIR_CHENG))
_LN_GAMMAS = np.log(np.array(PC_GAMMAS))


def gamma_weights(gamma: float) -> list[tuple[PatirChengRow, float]]:
    """Rows and weights for ``gamma``: linear interpolation in ln(gamma) of the values.

    The *factor values* of the two bracketing rows are blended, not the coefficients
    (the pressure fit changes form at gamma = 1). Tabulated gammas return their row.
    """
    g = float(gamma)
    if not (math.isfinite(g) and g > 0.0):
        raise InputError("gamma", gamma, "> 0")
    lg = math.log(g)
    lo, hi = float(_LN_GAMMAS[0]), float(_LN_GAMMAS[-1])
    tol = 1e-9
    if lg < lo - tol or lg > hi + tol:
        raise InputError(
            "gamma", gamma, "[1/9, 9]", "Patir-Cheng fits exist only for 1/9 <= gamma <= 9"
        )
    near = np.flatnonzero(np.abs(_LN_GAMMAS - lg) <= tol)
    if near.size:
        return [(PATIR_CHENG[PC_GAMMAS[int(near[0])]], 1.0)]
    i = int(np.searchsorted(_LN_GAMMAS, lg)) - 1
    w = (lg - float(_LN_GAMMAS[i])) / float(_LN_GAMMAS[i + 1] - _LN_GAMMAS[i])
    return [(PATIR_CHENG[PC_GAMMAS[i]], 1.0 - w), (PATIR_CHENG[PC_GAMMAS[i + 1]], w)]


def _blend(gamma: float, H: Array, fit) -> Array:
    out = np.zeros_like(H)
    for row, w in gamma_weights(gamma):
        out = out + w * fit(row, H)
    return out


def _clamped(H: ArrayLike) -> Array:
    return np.maximum(_as_array(H), PC_H_MIN)


def _pressure_fit(row: PatirChengRow, H: Array) -> Array:
    if row.pressure_form == "exp":
        phi = 1.0 - row.C * np.exp(-row.r * H)
    else:
        phi = 1.0 + row.C * H ** (-row.r)
    return np.maximum(phi, 0.0)


def _shear_flow_fit(row: PatirChengRow, H: Array) -> Array:
    Hl = np.minimum(H, _PHI_S_SWITCH)  # keeps exp(alpha3 H^2) of the unused branch finite
    low = row.A1 * Hl**row.alpha1 * np.exp(-row.alpha2 * Hl + row.alpha3 * Hl * Hl)
    high = row.A2 * np.exp(-0.25 * H)
    return np.where(H <= _PHI_S_SWITCH, low, high)


def _shear_stress_fit(row: PatirChengRow, H: Array) -> Array:
    Hc = np.minimum(H, _PHI_FS_CUTOFF)  # keeps exp(alpha6 H^2) from overflowing
    fit = row.A3 * Hc**row.alpha4 * np.exp(-row.alpha5 * Hc + row.alpha6 * Hc * Hc)
    return np.where(H <= _PHI_FS_CUTOFF, fit, 0.0)


def _pressure_shear_fit(row: PatirChengRow, H: Array) -> Array:
    return np.maximum(1.0 - row.D * np.exp(-row.s * H), 0.0)


# --------------------------------------------------------------------------------------
# Flow factors
# --------------------------------------------------------------------------------------


def pressure_flow_factor(H: ArrayLike, gamma: float = 1.0) -> Array | float:
    r"""Patir–Cheng pressure flow factor along the sliding direction (their ``phi_x``).

    .. math::
        \phi = 1 - C e^{-rH} \;(\gamma \le 1), \qquad \phi = 1 + C H^{-r} \;(\gamma > 1)

    Coefficients C, r from :data:`PATIR_CHENG`; between tabulated gammas the values of
    the two neighbouring rows are interpolated linearly in ln γ.

    Parameters
    ----------
    H : array_like
        Film ratio h/σ [-]
    gamma : float
        Peklenik number, correlation length along / across the sliding direction [-],
        1/9 to 9

    Returns
    -------
    phi : float or ndarray
        Pressure flow factor [-], ≥ 0

    Notes
    -----
    Fitted for H ≥ 0.5: below, H is clamped to 0.5 (the factor is held at its H = 0.5
    value). The exponential rows cross zero above 0.5 for γ = 1/9 (H < 0.93) and γ = 1/6
    (H < 0.77) — transverse ridges percolate and block the flow — so the factor is
    floored at 0 there. Tends to 1 as H grows: exponentially for γ ≤ 1, only like
    C H^-1.5 for γ > 1.

    References
    ----------
    Patir, N., Cheng, H. S., "An average flow model for determining effects of
    three-dimensional roughness on partial hydrodynamic lubrication", J. Lubr. Technol.
    100 (1978) 12-17.
    """
    return _ret(_blend(gamma, _clamped(H), _pressure_fit), H)


def phi_z(H: ArrayLike, gamma: float = 1.0) -> Array | float:
    """Pressure flow factor along the sliding direction z (docs/model.md §Average Reynolds
    equation) [-].

    Patir–Cheng's ``phi_x(H, gamma)``; see :func:`pressure_flow_factor` (H [-], gamma [-]).
    """
    return pressure_flow_factor(H, gamma)


def phi_x(H: ArrayLike, gamma: float = 1.0) -> Array | float:
    """Pressure flow factor across the sliding direction (x of docs/model.md §Average Reynolds
    equation) [-].

    Patir–Cheng's ``phi_y(H, gamma) = phi_x(H, 1/gamma)``: the surface seen from the
    transverse direction has the reciprocal pattern parameter. Hence
    ``phi_x(H, gamma) == phi_z(H, 1/gamma)`` exactly, and the two agree for gamma = 1.
    H [-], gamma [-] as in :func:`pressure_flow_factor`.
    """
    g = float(gamma)
    if not (math.isfinite(g) and g > 0.0):
        raise InputError("gamma", gamma, "> 0")
    return pressure_flow_factor(H, 1.0 / g)


def shear_flow_factor(H: ArrayLike, gamma: float = 1.0) -> Array | float:
    r"""Patir–Cheng shear flow factor :math:`\Phi_s(H, \gamma)` of one rough surface.

    .. math::
        \Phi_s = A_1 H^{\alpha_1} e^{-\alpha_2 H + \alpha_3 H^2} \;(H \le 5), \qquad
        \Phi_s = A_2 e^{-0.25 H} \;(H > 5)

    Parameters
    ----------
    H : array_like
        Film ratio h/σ [-]
    gamma : float
        Peklenik number of that surface [-], 1/9 to 9

    Returns
    -------
    Phi_s : float or ndarray
        [-], positive, → 0 as H grows

    Notes
    -----
    Valid for H ≥ 0.5; below, H is clamped to 0.5. Interpolation in γ as in
    :func:`pressure_flow_factor`.

    References
    ----------
    Patir & Cheng 1978 (see :func:`pressure_flow_factor`).
    """
    return _ret(_blend(gamma, _clamped(H), _shear_flow_fit), H)


def _roughness_shares(sigma1: float, sigma2: float) -> tuple[float, float]:
    for name, value in (("sigma1", sigma1), ("sigma2", sigma2)):
        if not (math.isfinite(value) and value >= 0.0):
            raise InputError(name, value, ">= 0 m")
    total = sigma1**2 + sigma2**2
    if total == 0.0:
        raise InputError("sigma1, sigma2", (sigma1, sigma2), "not both 0")
    return sigma1**2 / total, sigma2**2 / total


def phi_s(
    H: ArrayLike,
    gamma: float,
    sigma1: float,
    sigma2: float,
    gamma2: float | None = None,
) -> Array | float:
    r"""Shear flow factor of a pair of rough surfaces (Patir & Cheng 1978).

    .. math::
        \phi_s = V_{r1}\,\Phi_s(H, \gamma_1) - V_{r2}\,\Phi_s(H, \gamma_2), \qquad
        V_{ri} = \sigma_i^2 / \sigma^2, \quad \sigma^2 = \sigma_1^2 + \sigma_2^2

    Sign convention: surface 1 is the one whose speed is U in the average Reynolds
    equation (docs/model.md §Average Reynolds equation), ``... = U/2 dh_T/dz + U/2 σ
    dφ_s/dz`` (Patir–Cheng's
    ``(U1 − U2)/2 σ ∂φ_s/∂x`` with the other surface, 2, at rest): the piston skirt or
    ring against the liner, the journal against the bearing shell. Rough surface 1 only
    gives φ_s = Φ_s > 0; swapping the surfaces flips the sign; equal surfaces give 0.

    Parameters
    ----------
    H : array_like
        Film ratio h/σ [-]
    gamma : float
        Peklenik number of surface 1 [-], 1/9 to 9
    sigma1, sigma2 : float
        RMS roughness of surface 1 (moving, speed U) and surface 2 [m]
    gamma2 : float, optional
        Peklenik number of surface 2 [-]; defaults to ``gamma``

    Returns
    -------
    phi_s : float or ndarray
        [-]

    Notes
    -----
    Valid for H ≥ 0.5 (clamped below, see :func:`shear_flow_factor`).
    """
    v1, v2 = _roughness_shares(sigma1, sigma2)
    g2 = gamma if gamma2 is None else gamma2
    out = v1 * _as_array(shear_flow_factor(H, gamma)) - v2 * _as_array(shear_flow_factor(H, g2))
    return _ret(out, H)


# --------------------------------------------------------------------------------------
# Shear-stress factors
# --------------------------------------------------------------------------------------

_PHI_F_SERIES_Z = 2.0  # z = H/3 above which phi_f uses its 1/z^2 series
_PHI_F_TERMS = 40  # 4^-40 < 1e-24: the series is converged at z = 2


def _phi_f_series(z: Array) -> Array:
    """phi_f = (35/32) sum_j B(j + 1/2, 4) z^-2j, for z > 1 (exact, no cancellation).

    B(j + 1/2, 4) = integral of (1-u^2)^3 u^2j over [-1, 1]; ratio of successive terms
    (j - 1/2)/(j + 7/2).
    """
    inv2 = 1.0 / (z * z)
    beta = 32.0 / 35.0  # B(1/2, 4)
    term = np.full_like(z, beta)
    total = term.copy()
    for j in range(1, _PHI_F_TERMS + 1):
        term = term * ((j - 0.5) / (j + 3.5)) * inv2
        total = total + term
    return 35.0 / 32.0 * total


def phi_f(H: ArrayLike, eps_star: float = 1.0 / 300.0) -> Array | float:
    r"""Patir–Cheng shear-stress factor for the Couette shear, :math:`\phi_f = h\,E(1/h_T)`.

    With z = H/3 and the polynomial approximation of the Gaussian height density,
    ``f(δ) ∝ (1 − δ²/9σ²)³`` on |δ| < 3σ, Patir & Cheng (1979) give

    .. math::
        z > 1:\; \phi_f = \tfrac{35}{32} z \left[(1-z^2)^3 \ln\frac{z+1}{z-1}
            + \frac{z}{15}\left(66 + z^2 (30 z^2 - 80)\right)\right]

        z \le 1:\; \phi_f = \tfrac{35}{32} z \left[(1-z^2)^3 \ln\frac{z+1}{\varepsilon^*}
            + \tfrac{1}{60}\left(-55 + z(132 + z(345 + z(-160 + z(-405 + z(60 + 147 z)))))
            \right)\right]

    where gaps thinner than ε = 3σε* carry no viscous shear (they are in contact). For
    z ≥ 2 the first form is summed as its convergent series in 1/z² instead (the
    same function; the log form loses digits to cancellation there). φ_f = 7/6 at H = 3
    from both sides, and ``φ_f = 1 + 1/H² + O(H⁻⁴)`` → 1 as H grows.

    Parameters
    ----------
    H : array_like
        Film ratio h/σ [-]
    eps_star : float
        Cut-off gap over 3σ [-]; 1/300 as used with this expression (the value in the
        public implementation rboman/progs ehd_flow_cisail.c)

    Returns
    -------
    phi_f : float or ndarray
        [-], > 0

    Notes
    -----
    Exact (not a fit) for H > 3ε*; below that every gap is under the cut-off and the
    expression loses its meaning, so H is clamped to 3ε* (φ_f ≈ 5.2 ε*, nearly 0: no
    fluid shear at full contact; the boundary friction of docs/model.md §Shear stress and
    friction takes over).

    References
    ----------
    Patir, N., Cheng, H. S., "Application of average flow model to lubrication between
    rough sliding surfaces", J. Lubr. Technol. 101 (1979) 220-229.
    """
    if not (0.0 < eps_star < 1.0):
        raise InputError("eps_star", eps_star, "(0, 1)")
    h = _as_array(H)
    z = np.maximum(np.atleast_1d(h).ravel(), 3.0 * eps_star) / 3.0
    out = np.empty_like(z)
    low = z <= 1.0
    if low.any():
        zl = z[low]
        poly = -55.0 + zl * (132.0 + zl * (345.0 + zl * (-160.0 + zl * (
            -405.0 + zl * (60.0 + 147.0 * zl)))))  # fmt: skip
        out[low] = (
            35.0 / 32.0 * zl * ((1.0 - zl * zl) ** 3 * np.log((zl + 1.0) / eps_star) + poly / 60.0)
        )
    mid = (z > 1.0) & (z < _PHI_F_SERIES_Z)
    if mid.any():
        zm = z[mid]
        z2 = zm * zm
        log_part = (1.0 - z2) ** 3 * np.log((zm + 1.0) / (zm - 1.0))
        out[mid] = 35.0 / 32.0 * zm * (log_part + zm / 15.0 * (66.0 + z2 * (30.0 * z2 - 80.0)))
    high = z >= _PHI_F_SERIES_Z
    if high.any():
        out[high] = _phi_f_series(z[high])
    return _ret(out.reshape(h.shape), H)


def shear_stress_factor(H: ArrayLike, gamma: float = 1.0) -> Array | float:
    r"""Patir–Cheng shear-stress factor :math:`\Phi_{fs}(H, \gamma)` of one rough surface.

    .. math::
        \Phi_{fs} = A_3 H^{\alpha_4} e^{-\alpha_5 H + \alpha_6 H^2} \;(0.5 \le H \le 7),
        \qquad \Phi_{fs} = 0 \;(H > 7)

    Parameters
    ----------
    H : array_like
        Film ratio h/σ [-]
    gamma : float
        Peklenik number of that surface [-], 1/9 to 9

    Returns
    -------
    Phi_fs : float or ndarray
        [-]

    Notes
    -----
    H clamped to 0.5 below the fit's range. The published cut-off at H = 7 is kept: the
    fit's value there (0.013 for γ = 1) drops to 0, a small step. Rows other than γ = 1
    are unconfirmed (see :data:`PATIR_CHENG`).

    References
    ----------
    Patir & Cheng 1979 (see :func:`phi_f`).
    """
    return _ret(_blend(gamma, _clamped(H), _shear_stress_fit), H)


def phi_fs(
    H: ArrayLike,
    gamma: float,
    sigma1: float,
    sigma2: float,
    gamma2: float | None = None,
) -> Array | float:
    r"""Shear-stress factor of the roughness shear for a pair of surfaces.

    .. math::
        \phi_{fs} = V_{r1}\,\Phi_{fs}(H, \gamma_1) - V_{r2}\,\Phi_{fs}(H, \gamma_2),
        \qquad V_{ri} = \sigma_i^2/\sigma^2

    entering the shear stress ``τ = −η U/h (φ_f + φ_fs) − φ_fp (h/2) dp/dz`` of
    docs/model.md §Shear stress and friction. Surfaces and
    sign as in :func:`phi_s` (surface 1 moves at U).

    Parameters
    ----------
    H : array_like
        Film ratio h/σ [-]
    gamma : float
        Peklenik number of surface 1 [-]
    sigma1, sigma2 : float
        RMS roughness of surface 1 (moving) and surface 2 [m]
    gamma2 : float, optional
        Peklenik number of surface 2 [-]; defaults to ``gamma``

    Returns
    -------
    phi_fs : float or ndarray
        [-]

    References
    ----------
    Patir & Cheng 1979 (see :func:`phi_f`).
    """
    v1, v2 = _roughness_shares(sigma1, sigma2)
    g2 = gamma if gamma2 is None else gamma2
    out = v1 * _as_array(shear_stress_factor(H, gamma)) - v2 * _as_array(shear_stress_factor(H, g2))
    return _ret(out, H)


def phi_fp(H: ArrayLike, gamma: float = 1.0) -> Array | float:
    r"""Patir–Cheng shear-stress factor of the Poiseuille (pressure-driven) shear.

    .. math::
        \phi_{fp} = 1 - D e^{-sH}

    Parameters
    ----------
    H : array_like
        Film ratio h/σ [-]
    gamma : float
        Peklenik number of the composite surface [-], 1/9 to 9

    Returns
    -------
    phi_fp : float or ndarray
        [-], in [0, 1)

    Notes
    -----
    Fitted for H ≥ 0.5, clamped below; the fit dips below 0 near H = 0.5 for γ ≤ 1
    (γ = 1: −0.006) and is floored at 0. Rows other than γ = 1 are unconfirmed (see
    :data:`PATIR_CHENG`).

    References
    ----------
    Patir & Cheng 1979 (see :func:`phi_f`).
    """
    return _ret(_blend(gamma, _clamped(H), _pressure_shear_fit), H)
