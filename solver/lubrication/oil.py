"""Engine oil as a fluid: viscosity against temperature, shear rate and pressure (SI).

One :class:`Oil` is shared by every contact of an engine (the skirt, the rings, the
bearings); each contact evaluates it at its own temperature, shear rate and pressure.
Everything here is a pure function of frozen inputs, in SI: temperatures in kelvin,
kinematic viscosity in m^2/s, dynamic viscosity in Pa s, density in kg/m^3, shear
rate in 1/s, pressure in Pa.

Module map
----------
Oil                 a lubricant's datasheet: two or three (T, nu) points, HTHS, density,
                    Barus coefficient, specific heat, the Cross law's shape
GRADES              SAE J300 grades as presets, each from a cited typical datasheet
walther_fit         ASTM D341 / Walther through two points: ``(A, B)``
walther             the Walther line's kinematic viscosity
vogel_fit, vogel    Vogel's law through three points
kinematic_viscosity the oil's law (two points: Walther, three: Vogel)
density             the linear thermal expansion from the datasheet density
low_shear_viscosity ``eta_0 = rho nu``, the first Newtonian plateau
cross_parameters    ``(eta_0, eta_inf, rate_c)`` of the Cross law at a temperature
cross               the Cross law ``eta(rate)`` from its parameters
viscosity           the whole law: temperature, shear rate, pressure (Barus)
barus               ``eta exp(alpha p)``
temperature_of      the temperature at which the oil has a low-shear viscosity
FilmViscosity       a film's oil over the steps of a cycle: the Cross law's parameters
                    per step, for the compiled kernels (``film_viscosity`` builds it)
Temperatures        the operating point's temperatures: oil feed, liner top and bottom
liner_temperature   the liner's temperature at a distance below the top ring's TDC
                    position (linear between the two inputs, held beyond)

For a film per node (the skirt's, when it reads the oil): the liner's temperature
under each node at each crank step, ``T = liner_temperature(temps, Y[k] + d, stroke)``
(``Y`` the piston's displacement from TDC, ``d`` the node's distance below the top
ring), then ``vis = film_viscosity(oil, T, effects.shear_thinning)`` (arrays of any
shape: ``(steps, nodes)`` here), and in the film at the local Couette rate ``|U|/h``
either ``vis.at(k, rate)`` in numpy or, inside a compiled kernel,
``kernels.oil_cross(vis.eta0[k, j], vis.eta_inf[k, j], rate, vis.rate_c[k, j],
vis.exponent)`` where ``vis.thinning`` (else ``vis.eta0[k, j]`` exactly).

References
----------
ASTM D341-09, "Standard Practice for Viscosity-Temperature Charts for Liquid
Petroleum Products" (Walther's equation, ``Z = nu + 0.7 + exp(-1.47 - 1.84 nu -
0.51 nu^2)``); Vogel, H. (1921) Phys. Z. 22:645; Cross, M.M. (1965) J. Colloid Sci.
20:417 (the Cross law, exponent 2/3); Barus, C. (1893) Am. J. Sci. 45:87;
SAE J300 (HTHS at 150 C and 10^6 1/s by ASTM D4683); the grades' datasheets are
named in :data:`GRADES`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from solver.params import InputError

__all__ = [
    "CELSIUS",
    "DEFAULT_TEMPERATURES",
    "GRADES",
    "HTHS_RATE",
    "HTHS_TEMPERATURE",
    "FilmViscosity",
    "Oil",
    "Temperatures",
    "barus",
    "cross",
    "cross_parameters",
    "density",
    "film_viscosity",
    "grade",
    "kinematic_viscosity",
    "liner_temperature",
    "low_shear_viscosity",
    "temperature_of",
    "viscosity",
    "vogel",
    "vogel_fit",
    "walther",
    "walther_fit",
]

CELSIUS = 273.15
"""0 degC in kelvin."""
HTHS_TEMPERATURE = 150.0 + CELSIUS
"""Temperature of the HTHS viscosity (SAE J300, ASTM D4683) [K]."""
HTHS_RATE = 1.0e6
"""Shear rate of the HTHS viscosity [1/s]."""
EXPANSION = 6.5e-4
"""Volumetric thermal expansion of engine oils [1/K]: ``rho(T) = rho_ref (1 - beta (T -
T_ref))``. The order of ASTM D1250's tables for lubricating oils of 840-880 kg/m^3
(-0.065 %/K); an assumption, not fitted to the grades below."""
SPECIFIC_HEAT = 2000.0
"""Specific heat of engine oil near 100 C [J/(kg K)] (ROSS's ISO VG 32-68 lubricants
carry 1949-2000 J/(kg K), ``ross.bearings.lubricants``)."""
PRESSURE_VISCOSITY = 15e-9
"""Barus coefficient of the grades [1/Pa]: 15 GPa^-1, mineral oils at 100 C span
13-25 GPa^-1 (Stachowiak & Batchelor, Engineering Tribology, Table 2.3); the
datasheets give none."""
BARUS_HOLD = 3.0
"""Barus's exponent is held beyond ``alpha p = BARUS_HOLD`` (200 MPa at 15 GPa^-1):
Barus's coefficient is the low-pressure slope of ``ln eta``, and a rigid film with the
exponential locks (its reduced pressure cannot exceed ``1/alpha``, so a heavily loaded
con-rod film would need unbounded peaks); held, the law keeps the film's pressure finite
and its peaks grid-independent. A shell's elasticity, not modelled, is what bounds the
peaks of a real con-rod bearing near there."""
CROSS_RATE = 1.0e5
"""Critical shear rate of the Cross law at 150 C [1/s]: a calibration input (no
published critical rate was found for these oils); 10^5 1/s puts the onset of
thinning an order below the HTHS test's rate."""
CROSS_EXPONENT = 2.0 / 3.0
"""Exponent of the Cross law, Cross's own 2/3 (Cross 1965)."""


# --------------------------------------------------------------------------- #
# Temperature laws
# --------------------------------------------------------------------------- #


def _z(nu_cst):
    """ASTM D341's ``Z = nu + 0.7 + exp(-1.47 - 1.84 nu - 0.51 nu^2)``, ``nu`` in cSt."""
    nu = np.asarray(nu_cst, float)
    return nu + 0.7 + np.exp(-1.47 - 1.84 * nu - 0.51 * nu * nu)


def _nu_of_z(z):
    """Inverse of :func:`_z` (Newton from ``Z - 0.7``; the exponential term is below
    1e-3 cSt above 2 cSt, so two steps are exact to machine precision there)."""
    z = np.asarray(z, float)
    nu = np.maximum(z - 0.7, 1e-3)
    for _ in range(30):
        e = np.exp(-1.47 - 1.84 * nu - 0.51 * nu * nu)
        f = nu + 0.7 + e - z
        df = 1.0 - (1.84 + 1.02 * nu) * e
        step = f / df
        nu = np.maximum(nu - step, 1e-6)
        if np.all(np.abs(step) <= 1e-14 * np.maximum(nu, 1.0)):
            break
    return nu


def walther_fit(points: tuple[tuple[float, float], ...]) -> tuple[float, float]:
    """Walther's line (ASTM D341) through two points:

    .. math:: \\log_{10}\\log_{10} Z(\\nu) = A - B \\log_{10} T

    with ``nu`` in cSt (mm^2/s), ``T`` in K. Returns ``(A, B)``.

    points : ``((T1, nu1), (T2, nu2))`` [K, m^2/s], ``T1 != T2``
    """
    (t1, n1), (t2, n2) = points
    y1 = math.log10(math.log10(float(_z(n1 * 1e6))))
    y2 = math.log10(math.log10(float(_z(n2 * 1e6))))
    b = (y1 - y2) / (math.log10(t2) - math.log10(t1))
    return y1 + b * math.log10(t1), b


def walther(a: float, b: float, temperature):
    """Kinematic viscosity [m^2/s] on Walther's line ``(A, B)`` at ``temperature`` [K]
    (ASTM D341; valid over the liquid range of the oil, the standard's charts run
    from -30 to 300 C)."""
    t = np.asarray(temperature, float)
    z = 10.0 ** (10.0 ** (a - b * np.log10(t)))
    return _nu_of_z(z) * 1e-6


def vogel_fit(points: tuple[tuple[float, float], ...]) -> tuple[float, float, float]:
    """Vogel's law through three points:

    .. math:: \\nu = a \\exp\\Big(\\frac{b}{T - c}\\Big)

    closed form: with ``y = ln nu`` and ``r = (y1 - y2)/(y2 - y3)``,
    ``c = ((T2 - T1) T3 - r (T3 - T2) T1) / ((T2 - T1) - r (T3 - T2))``, then ``b`` and
    ``a`` from two points. Returns ``(a [m^2/s], b [K], c [K])``; raises
    :class:`~solver.params.InputError` unless the points give ``b > 0`` and
    ``c`` below the lowest temperature (a viscosity falling with temperature).

    points : three ``(T, nu)`` [K, m^2/s], temperatures distinct
    """
    pts = sorted(points)
    (t1, n1), (t2, n2), (t3, n3) = pts
    y1, y2, y3 = math.log(n1), math.log(n2), math.log(n3)
    if not (y1 > y2 > y3):
        raise InputError(
            "oil.points.kinematic_viscosity",
            [n for _, n in pts],
            "viscosities falling with temperature",
        )
    r = (y1 - y2) / (y2 - y3)
    den = (t2 - t1) - r * (t3 - t2)
    if den == 0.0:
        raise InputError("oil.points", "collinear in 1/T", "three points Vogel can pass through")
    c = ((t2 - t1) * t3 - r * (t3 - t2) * t1) / den
    if not c < t1:
        raise InputError(
            "oil.points.temperature",
            c,
            "< {}, the coldest point",
            "the pole of the Vogel law through these points, where the viscosity is infinite",
            bounds=(t1,),
            unit="K",
        )
    b = (y1 - y2) / (1.0 / (t1 - c) - 1.0 / (t2 - c))
    a = math.exp(y1 - b / (t1 - c))
    return a, b, c


def vogel(a: float, b: float, c: float, temperature):
    """Kinematic viscosity [m^2/s] of Vogel's law ``(a, b, c)`` at ``temperature`` [K]."""
    t = np.asarray(temperature, float)
    return a * np.exp(b / (t - c))


# --------------------------------------------------------------------------- #
# The oil
# --------------------------------------------------------------------------- #


@dataclass(frozen=True)
class Oil:
    """A lubricant as the contacts see it (SI), built once per engine.

    name : label (the grade's name for a preset)
    points : two or three ``(temperature [K], kinematic viscosity [m^2/s])``; two:
        Walther's line (ASTM D341), three: Vogel's law
    density : at ``density_temperature`` [kg/m^3]
    hths : high-temperature high-shear viscosity at 150 C and 10^6 1/s [Pa s]; the
        Cross law passes through it. ``None``: a Newtonian oil (no shear thinning)
    pressure_viscosity : Barus coefficient ``alpha`` [1/Pa]
    density_temperature : temperature of the datasheet density [K]
    specific_heat : ``c_p`` [J/(kg K)] (the bearings' heat balance)
    cross_rate : the Cross law's critical shear rate at 150 C [1/s]; at other
        temperatures it scales with ``eta_0(150 C)/eta_0(T)`` (time-temperature
        superposition: a polymer's relaxation time follows the solvent's viscosity)
    cross_exponent : the Cross law's exponent ``m`` [-]
    source : where the figures come from
    """

    name: str
    points: tuple[tuple[float, float], ...]
    density: float
    hths: float | None = None
    pressure_viscosity: float = PRESSURE_VISCOSITY
    density_temperature: float = 15.0 + CELSIUS
    specific_heat: float = SPECIFIC_HEAT
    cross_rate: float = CROSS_RATE
    cross_exponent: float = CROSS_EXPONENT
    source: str = ""

    def __post_init__(self) -> None:
        pts = tuple(sorted((float(t), float(n)) for t, n in self.points))
        object.__setattr__(self, "points", pts)
        if len(pts) not in (2, 3):
            raise InputError("oil.points", len(pts), "2 (Walther) or 3 (Vogel) points")
        for k, (t, n) in enumerate(pts):
            if not (math.isfinite(t) and 200.0 < t < 600.0):
                raise InputError(
                    f"oil.points[{k}].temperature", t, "{} < T < {}", bounds=(200, 600), unit="K"
                )
            if not (math.isfinite(n) and 1e-7 < n < 1.0):
                raise InputError(
                    f"oil.points[{k}].kinematic_viscosity",
                    n,
                    "{} to {}",
                    bounds=(1e-7, 1.0),
                    unit="m^2/s",
                )
        if any(pts[k + 1][0] - pts[k][0] < 1.0 for k in range(len(pts) - 1)):
            raise InputError("oil.points.temperature", [t for t, _ in pts], "1 K apart or more")
        if not all(pts[k + 1][1] < pts[k][1] for k in range(len(pts) - 1)):
            raise InputError(
                "oil.points.kinematic_viscosity",
                [n for _, n in pts],
                "viscosities falling with temperature",
            )
        if not (math.isfinite(self.density) and 500.0 < self.density < 1500.0):
            raise InputError(
                "oil.density", self.density, "{} to {}", bounds=(500, 1500), unit="kg/m^3"
            )
        for name in ("specific_heat", "cross_rate", "cross_exponent", "density_temperature"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise InputError(f"oil.{name}", v, "> 0")
        if not (math.isfinite(self.pressure_viscosity) and 0.0 <= self.pressure_viscosity < 1e-7):
            raise InputError(
                "oil.pressure_viscosity",
                self.pressure_viscosity,
                "{} to {}",
                bounds=(0.0, 1e-7),
                unit="1/Pa",
            )
        if len(pts) == 3:
            vogel_fit(pts)  # raises if the points make no Vogel law
        if self.hths is not None:
            h = self.hths
            if not (math.isfinite(h) and h > 0.0):
                raise InputError("oil.hths", h, "> 0")
            eta0 = float(low_shear_viscosity(self, HTHS_TEMPERATURE))
            if not 0.3 * eta0 < h:
                raise InputError(
                    "oil.hths",
                    h,
                    "> 0.3 of the low-shear viscosity at the HTHS temperature, {}",
                    "a second plateau below that makes the Cross law negative",
                    bounds=(0.3 * eta0,),
                    unit="Pa s",
                )

    @property
    def law(self) -> str:
        """``"walther"`` (two points) or ``"vogel"`` (three)."""
        return "walther" if len(self.points) == 2 else "vogel"

    @property
    def newtonian(self) -> bool:
        """No shear thinning: no HTHS figure, or one at or above the low-shear viscosity."""
        return self.hths is None or self.hths >= float(low_shear_viscosity(self, HTHS_TEMPERATURE))


def kinematic_viscosity(oil: Oil, temperature):
    """Low-shear kinematic viscosity [m^2/s] at ``temperature`` [K]: Walther's line
    through the oil's two points (ASTM D341) or Vogel's law through its three."""
    if oil.law == "walther":
        return walther(*walther_fit(oil.points), temperature)
    return vogel(*vogel_fit(oil.points), temperature)


def density(oil: Oil, temperature):
    """Density [kg/m^3] at ``temperature`` [K]:
    ``rho = rho_ref (1 - beta (T - T_ref))`` with ``beta`` = :data:`EXPANSION`."""
    t = np.asarray(temperature, float)
    return oil.density * (1.0 - EXPANSION * (t - oil.density_temperature))


def low_shear_viscosity(oil: Oil, temperature):
    """``eta_0 = rho(T) nu(T)`` [Pa s], the first Newtonian plateau."""
    return density(oil, temperature) * kinematic_viscosity(oil, temperature)


def cross_parameters(oil: Oil, temperature):
    """``(eta_0, eta_inf, rate_c)`` of the Cross law at ``temperature`` [K] (arrays
    like ``temperature``).

    The second plateau is anchored on the HTHS figure: at 150 C the law passes
    through it at 10^6 1/s,

    .. math:: \\eta_\\infty(150) = \\frac{\\eta_{HTHS}(1 + x) - \\eta_0(150)}{x}, \\qquad
              x = (10^6/\\dot\\gamma_c)^m

    and at other temperatures ``eta_inf/eta_0`` keeps its 150 C ratio while the
    critical rate shifts as ``rate_c(T) = rate_c(150) eta_0(150)/eta_0(T)``
    (time-temperature superposition). A Newtonian oil has ``eta_inf = eta_0``.
    """
    eta0 = np.asarray(low_shear_viscosity(oil, temperature), float)
    e150 = float(low_shear_viscosity(oil, HTHS_TEMPERATURE))
    rate_c = oil.cross_rate * e150 / eta0
    if oil.newtonian:
        return eta0, eta0.copy(), rate_c
    x = (HTHS_RATE / oil.cross_rate) ** oil.cross_exponent
    inf150 = (oil.hths * (1.0 + x) - e150) / x
    return eta0, eta0 * (inf150 / e150), rate_c


def cross(eta0, eta_inf, rate, rate_c, m):
    """The Cross law (Cross 1965):

    .. math:: \\eta = \\eta_\\infty + \\frac{\\eta_0 - \\eta_\\infty}
              {1 + (\\dot\\gamma/\\dot\\gamma_c)^m}

    eta0, eta_inf : the low- and high-shear plateaus [Pa s]
    rate : shear rate ``|U|/h`` (Couette) [1/s], ``>= 0``
    rate_c : critical shear rate [1/s]; m : exponent [-]

    With ``eta_inf == eta0`` it returns ``eta0`` exactly.
    """
    r = np.abs(np.asarray(rate, float))
    return eta_inf + (eta0 - eta_inf) / (1.0 + (r / rate_c) ** m)


def barus(eta, alpha: float, pressure):
    """Barus's piezoviscosity (Barus 1893): ``eta exp(alpha p)``, gauge pressure [Pa]
    floored at 0 (cavitated film), the exponent held beyond ``alpha p =``
    :data:`BARUS_HOLD`.

    The bearings take it in the pressure flow (their load capacity, through the
    reduced pressure, exact for this law) and not in the Couette shear: at the film's
    Couette rates (``|U|/h`` near 10^6 1/s) the Newtonian stress ``eta U/h`` of a con-rod
    film's peak is already some 20 MPa, the order of an oil's limiting shear stress,
    and Barus's factor would multiply it several-fold (no limiting shear stress is
    modelled)."""
    ap = alpha * np.maximum(np.asarray(pressure, float), 0.0)
    return eta * np.exp(np.minimum(ap, BARUS_HOLD))


def viscosity(oil: Oil, temperature, shear_rate=0.0, pressure=0.0):
    """Dynamic viscosity [Pa s] of ``oil`` at ``temperature`` [K], ``shear_rate``
    [1/s] and gauge ``pressure`` [Pa]: the Cross law of :func:`cross_parameters`
    times Barus's factor. Broadcasts its array arguments.

    The skirt, the rings and the bearings all read their oil through this law (the
    compiled kernels through its pieces, :func:`cross_parameters` per temperature and
    :func:`solver.lubrication.kernels.oil_cross` at the film's local shear rate).
    """
    eta0, eta_inf, rate_c = cross_parameters(oil, temperature)
    eta = cross(eta0, eta_inf, shear_rate, rate_c, oil.cross_exponent)
    return barus(eta, oil.pressure_viscosity, pressure)


def temperature_of(oil: Oil, eta: float, lo: float = 230.0, hi: float = 520.0) -> float:
    """The temperature [K] at which the oil's low-shear viscosity is ``eta`` [Pa s]
    (bisection on the monotone law between ``lo`` and ``hi``, to adjacent floats)."""
    f_lo = float(low_shear_viscosity(oil, lo)) - eta
    f_hi = float(low_shear_viscosity(oil, hi)) - eta
    if f_lo * f_hi > 0.0:
        raise InputError("viscosity", eta, f"between the oil's values at {lo:g} and {hi:g} K")
    a, b = lo, hi
    # to adjacent floats: the law at the temperature returned gives ``eta`` to its own
    # round-off (the limit tests compare whole cycles on it to 1e-9)
    for _ in range(200):
        mid = 0.5 * (a + b)
        if mid in (a, b):
            break
        f = float(low_shear_viscosity(oil, mid)) - eta
        if f == 0.0:
            return mid
        if (f > 0.0) == (f_lo > 0.0):
            a = mid
        else:
            b = mid
    fa = abs(float(low_shear_viscosity(oil, a)) - eta)
    fb = abs(float(low_shear_viscosity(oil, b)) - eta)
    return a if fa <= fb else b


@dataclass(frozen=True, eq=False)
class FilmViscosity:
    """The oil of one film over the steps of a cycle, as the compiled kernels take it:
    at step ``k`` and local shear rate ``rate`` the film's viscosity is
    ``cross(eta0[k], eta_inf[k], rate, rate_c[k], exponent)`` (:func:`cross`).

    eta0, eta_inf, rate_c : per step [Pa s, Pa s, 1/s]
    exponent : the Cross law's ``m`` [-]
    thinning : whether the kernels evaluate the Cross law at all; without it every
        face takes ``eta0[k]`` exactly (a fixed viscosity: today's model)
    """

    eta0: np.ndarray
    eta_inf: np.ndarray
    rate_c: np.ndarray
    exponent: float = CROSS_EXPONENT
    thinning: bool = False

    @classmethod
    def fixed(cls, eta: float, n: int) -> FilmViscosity:
        """One viscosity at every step, no shear thinning."""
        a = np.full(n, float(eta))
        return cls(a, a.copy(), np.ones(n), 1.0, False)

    def at(self, k, rate):
        """The viscosity at step(s) ``k`` and shear rate(s) ``rate`` [Pa s]."""
        if not self.thinning:
            return np.broadcast_to(self.eta0[k], np.shape(rate)).astype(float)
        return cross(self.eta0[k], self.eta_inf[k], rate, self.rate_c[k], self.exponent)


def film_viscosity(oil: Oil, temperature, shear_thinning: bool = True) -> FilmViscosity:
    """The :class:`FilmViscosity` of ``oil`` at a temperature per step [K] (array),
    with or without its shear thinning."""
    t = np.atleast_1d(np.asarray(temperature, float))
    eta0, eta_inf, rate_c = cross_parameters(oil, t)
    thin = bool(shear_thinning and not oil.newtonian)
    if not thin:
        eta_inf = eta0.copy()
    return FilmViscosity(
        np.ascontiguousarray(eta0),
        np.ascontiguousarray(eta_inf),
        np.ascontiguousarray(rate_c),
        oil.cross_exponent,
        thin,
    )


# --------------------------------------------------------------------------- #
# Grades
# --------------------------------------------------------------------------- #


def _grade(name, kv40, kv100, hths, rho, rho_t, source) -> Oil:
    return Oil(
        name=name,
        points=((40.0 + CELSIUS, kv40 * 1e-6), (100.0 + CELSIUS, kv100 * 1e-6)),
        density=rho,
        hths=hths * 1e-3,
        density_temperature=rho_t + CELSIUS,
        source=source,
    )


_EXXON = (
    "{}: ExxonMobil Asia-Pacific product page, about 2012 (archived in GitHub "
    "khwsab/Documentum, AP-English-LCW/{}): KV by ASTM D445, HTHS by ASTM D4683, "
    "density by ASTM D4052"
)
_DATASHEETS = (
    # grade, KV40 [cSt], KV100 [cSt], HTHS [mPa s], density [kg/m^3] at [C], product, page
    ("0W-20", 44.8, 8.7, 2.7, 841.0, 15.6, "Mobil 1 0W-20",
     "carengineoils_au_products_mobil-1-0W-20.aspx"),
    ("5W-30", 64.0, 10.6, 3.1, 860.0, 15.0, "Mobil Super 2000 5W-30",
     "carengineoils_au_products_mobil-super-2000-5w30.aspx"),
    ("10W-30", 63.2, 10.1, 3.0, 859.0, 15.6, "Mobil 1 10W-30",
     "carengineoils_au_products_mobil-1-10w30.aspx"),
    ("10W-40", 96.0, 14.4, 3.8, 877.0, 15.0, "Mobil Super 2000 X2 10W-40",
     "carengineoils_au_products_mobil-super-2000-x2-10w40.aspx"),
    ("15W-40", 114.0, 15.0, 4.3, 876.0, 15.0, "Mobil Delvac MX ESP 15W-40",
     "heavydutyoils_au_engine-oil-products_mobil-delvac-mx-esp-15w40.aspx"),
)  # fmt: skip
GRADES: dict[str, Oil] = {
    row[0]: _grade(*row[:6], _EXXON.format(row[6], row[7])) for row in _DATASHEETS
}
"""SAE J300 grades as presets: kinematic viscosity at 40 and 100 C, HTHS and density of
one typical product each; the Barus coefficient, specific heat and Cross shape are
the module's defaults (:data:`PRESSURE_VISCOSITY`, :data:`SPECIFIC_HEAT`,
:data:`CROSS_RATE`, :data:`CROSS_EXPONENT`)."""


def grade(name: str) -> Oil:
    """The preset of an SAE grade (:data:`GRADES`)."""
    try:
        return GRADES[name]
    except KeyError:
        raise InputError("oil.grade", name, f"one of {list(GRADES)}") from None


# --------------------------------------------------------------------------- #
# Temperatures of an operating point
# --------------------------------------------------------------------------- #


@dataclass(frozen=True)
class Temperatures:
    """The temperatures of one operating point [K].

    oil : oil feed (gallery) and sump: what the bearings are fed with
    liner_top : the liner at the top ring's position at TDC
    liner_bottom : the liner at the top ring's position at BDC; between the two
        :func:`liner_temperature` is linear in the distance along the stroke
    """

    oil: float
    liner_top: float
    liner_bottom: float

    def __post_init__(self) -> None:
        for name in ("oil", "liner_top", "liner_bottom"):
            v = getattr(self, name)
            if not (math.isfinite(v) and 230.0 <= v <= 520.0):
                raise InputError(
                    f"operating_point.temperatures.{name}",
                    v,
                    "{} to {}",
                    bounds=(230.0, 520.0),
                    unit="K",
                )

    @property
    def liner_mid(self) -> float:
        """The liner at mid-stroke [K]."""
        return 0.5 * (self.liner_top + self.liner_bottom)

    @classmethod
    def from_oil(cls, oil: float) -> Temperatures:
        """The defaults for an oil temperature: the liner :data:`LINER_TOP_RISE` and
        :data:`LINER_BOTTOM_RISE` above it."""
        return cls(oil, oil + LINER_TOP_RISE, oil + LINER_BOTTOM_RISE)


OIL_TEMPERATURE = 90.0 + CELSIUS
"""Default oil feed temperature [K]: a warm engine's gallery."""
LINER_TOP_RISE = 40.0
LINER_BOTTOM_RISE = 10.0
"""Default liner temperatures above the oil's [K]: 130 C at the top ring's TDC
position and 100 C at its BDC position with the oil at 90 C, the liner temperatures
today's fixed skirt (110 C at mid-stroke) and ring (near 120 C) viscosities were
worked out for. A choice, not a measured profile."""
DEFAULT_TEMPERATURES = Temperatures.from_oil(OIL_TEMPERATURE)


def liner_temperature(temps: Temperatures, distance, stroke: float):
    """The liner's temperature [K] at ``distance`` [m] below the top ring's TDC
    position (array): linear from ``liner_top`` at 0 to ``liner_bottom`` at
    ``stroke``, held beyond both ends.

    A point of a piston part ``d`` below the top ring at piston displacement ``Y``
    (from TDC) sits at ``distance = Y + d``.
    """
    s = np.clip(np.asarray(distance, float) / stroke, 0.0, 1.0)
    return temps.liner_top + (temps.liner_bottom - temps.liner_top) * s


# --------------------------------------------------------------------------- #
# The defaults, for the README and ``desaxe presets --table``
# --------------------------------------------------------------------------- #
