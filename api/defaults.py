"""The defaults tables: every input the API takes, its default as the API shows it, and
its source or the reason for it.

The values themselves are the solver's (SI, in each part's package: the paper engine in
:mod:`solver.presets`, the skirt's, rings', bearings' and oil's defaults in theirs);
these rows document them in the API's field names and units, which api/ owns. The README
prints them (``desaxe presets --table``; ``tests/test_readme.py`` holds the two equal)
and ``GET /v1/presets`` returns them with each engine.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from solver.crank_train.kinematics import crank_geometry
from solver.crank_train.pressure import cylinder_pressure
from solver.lubrication.oil import (
    BARUS_HOLD,
    CELSIUS,
    CROSS_EXPONENT,
    CROSS_RATE,
    EXPANSION,
    GRADES,
    LINER_BOTTOM_RISE,
    LINER_TOP_RISE,
    OIL_TEMPERATURE,
    PRESSURE_VISCOSITY,
    SPECIFIC_HEAT,
    cross_parameters,
)
from solver.params import Engine, PeakTarget
from solver.presets import LOAD_PRESETS, PAPER_L4, load_preset


@dataclass(frozen=True)
class Default:
    """One row of a defaults table: the input, its value and its source or reason."""

    path: str
    value: str
    source: str


# --- the paper engine ---

DEFAULTS: tuple[Default, ...] = (
    Default("crank_train.bore", "75.5 mm", "paper Table 1"),
    Default("crank_train.stroke", "83.5 mm", "paper Table 1"),
    Default("crank_train.rod_length", "131 mm", "paper Table 1"),
    Default("crank_train.pin_offset", "0 mm", "the paper studies the crank offset alone"),
    Default(
        "crank_train.compression_ratio",
        "10",
        "docs/model.md §Defaults; typical of a 1.5 L port-injected gasoline engine of the 1990s",
    ),
    Default(
        "crank_train.keep_displacement",
        "true",
        "the paper keeps the cylinder volume; docs/model.md §Keeping the displacement "
        "keeps both dead-centre pin heights",
    ),
    Default("crank_train.crankcase_pressure", "1.0 bar", "atmospheric crankcase"),
    Default(
        "crank_train.big_end_clearance_radius",
        "35 mm",
        "big-end bolt circle of a 45 mm "
        "crank pin; with the liner edge below it puts the offset limit at 26.6 mm, "
        "just past the paper's largest offset, 25 mm",
    ),
    Default(
        "crank_train.liner_bottom_height",
        "75 mm",
        "liner's lower edge above the crank axis; see the line above",
    ),
    Default("masses.piston", "0.240 kg", "paper Table 1 piston assembly 0.305 kg less the pin"),
    Default("masses.pin", "0.065 kg", "hollow steel pin of about 18 x 60 mm for a 75 mm bore"),
    Default("masses.rod", "0.450 kg", "paper Table 1"),
    Default(
        "masses.rod_cg_from_big_end",
        "1/3",
        "docs/model.md §Gas and inertia forces: the usual two-mass split, 1/3 "
        "reciprocating and 2/3 rotating",
    ),
    Default("crankshaft.mass", "13.4 kg", "paper Table 1"),
    Default("crankshaft.bore_pitch", "82 mm", "paper Table 1"),
    Default(
        "crankshaft.firing_order",
        "1-3-4-2",
        "docs/model.md §Bearing loads, the in-line four's usual order",
    ),
    Default(
        "crankshaft.throw_unbalance",
        "0.020 kg m",
        "crank pin 45 x 18 mm (0.22 kg at 41.75 mm) "
        "plus the webs' pin-side mass (about 2 x 0.25 kg at 22 mm)",
    ),
    Default(
        "crankshaft.counterweight_ratio",
        "0.75",
        "counterweights balance 50-100 % of a "
        "throw's rotating mass in in-line fours (design practice); the middle of that range",
    ),
    Default("conrod_bearing", "45 x 16 mm", "paper Table 1"),
    Default("main_bearing", "50 x 18 mm", "paper Table 1"),
)


# --- the skirt ---

SKIRT_DEFAULTS: tuple[Default, ...] = (
    Default(
        "skirt.length",
        "28 mm",
        "0.37 bore: skirt of a 75.5 mm gasoline piston of about "
        "2000 (compression height about 30 mm, total height about 50 mm)",
    ),
    Default("skirt.radius", "37.75 mm", "half the paper's bore, 75.5 mm (Table 1)"),
    Default(
        "skirt.clearance",
        "25 um",
        "radial (0.05 mm diametral) at the barrel crown, the top of the 0.025-0.05 mm "
        "diametral piston-to-bore clearances of service manuals for 75-80 mm gasoline "
        "engines; the paper gives none. The paper's offset trends (Table 3, Fig. 8) need "
        "22.5 um or more with these defaults: at 20 um the 4000 rpm full-load penalty of a "
        "large offset turns into a saving (README, Piston skirt)",
    ),
    Default(
        "skirt.arc_deg",
        "60 deg",
        "each land; slipper skirts of the period span 50-80 deg either side of the thrust axis",
    ),
    Default(
        "skirt.profile",
        "parabola, crown at 0.6 L, 20 um drop at the top (8.9 um at the bottom)",
        "barrel drops of 10-30 um with the largest diameter below the "
        "pin are usual; the paper gives no profile",
    ),
    Default(
        "skirt.ovality",
        "0.10 mm diametral",
        "g = ovality/4 (1 - cos 2th): 12.5 um radial at the land edges, 30 deg off the thrust axis",
    ),
    Default("skirt.pin_height", "11 mm", "pin bore in the upper part of the skirt, 0.4 L"),
    Default(
        "skirt.cg_height",
        "6 mm",
        "centre of gravity 5 mm above the pin: crown and ring belt outweigh the skirt",
    ),
    Default("skirt.cg_offset", "0 mm", "symmetric piston"),
    Default(
        "skirt.land_stiffness",
        "rigid",
        "the paper's skirt is rigid; as an option, the stiffness of each land's first "
        "flexible mode (docs/model.md §Skirt compliance), of the order of the hoop stiffness "
        "E t / R^2 of a 2.5 mm aluminium wall over the land, about 27 N/um",
    ),
    Default(
        "skirt.piston_mass",
        "0.240 kg",
        "solver.presets: paper Table 1 assembly 0.305 kg less the pin",
    ),
    Default("skirt.pin_mass", "0.065 kg", "solver.presets"),
    Default(
        "skirt.piston_inertia",
        "1.3e-4 kg m^2",
        "0.240 kg with a radius of gyration of 23 mm (0.3 bore) about the pin direction",
    ),
    Default("skirt.sigma_skirt", "0.4 um", "fine-turned, coated aluminium skirt (RMS)"),
    Default(
        "skirt.sigma_liner", "0.3 um", "plateau-honed cast-iron liner (RMS); composite sigma 0.5 um"
    ),
    Default(
        "skirt.gamma",
        "1",
        "isotropic; the only row of the Patir-Cheng shear-stress "
        "fits confirmed in solver.lubrication.roughness",
    ),
    Default(
        "skirt.n_beta_sigma",
        "0.04",
        "Greenwood-Tripp's range for engineering "
        "surfaces, 0.03-0.05 (solver.lubrication.roughness)",
    ),
    Default("skirt.sigma_over_beta", "1e-3", "honed liners, 1e-4-1e-3 (same source)"),
    Default(
        "skirt.composite_modulus",
        "98 GPa",
        "aluminium skirt (75 GPa, 0.33) on grey "
        "cast iron (110 GPa, 0.26), paper convention 2/E' = sum (1-nu^2)/E",
    ),
    Default(
        "skirt.boundary_friction", "0.1", "lubricated aluminium on cast iron in boundary contact"
    ),
    Default(
        "skirt.viscosity",
        "6.8 mPa s",
        "SAE 5W-30 (65 cSt at 40 C, 10.5 cSt at 100 C, "
        "Walther fit) at a 110 C liner: 8.5 cSt, 0.79 g/cm3",
    ),
    Default(
        "skirt.oil_film", "flooded", "docs/model.md §Skirt oil supply: fully flooded by default"
    ),
    Default(
        "skirt.film",
        "reynolds",
        "the Reynolds film (flooded) stays the default: the mass-conserving film "
        "(Elrod-Adams, fed from the liner) is an option, 10-70x slower (the skirt alone "
        "in 20-43 s at 1 deg, a case with the rings 1.6-2.4 times that, as they share "
        "its liner oil), whose path can alternate over part of the cycle, so its cycles also "
        "end when its power repeats to 1e-3 three times running, or else as the mean of "
        "its last 8 cycles once that mean is good to 0.5 %, and whose power moves by "
        "2-4 % with each refinement of step and grid together down to 0.5 deg and 24 x 80 "
        "nodes, 1.6-1.8 % beyond: at the defaults it is about 5 % low at full load and 7 % "
        "high at part load, against limits that a second-order content flux of the solver "
        "library (0.7.8) reaches to 0.2 % (docs/validation.md, The skirt's oil supply: the "
        "mass-conserving film; The mass-conserving film on finer grids)",
    ),
    Default(
        "skirt.lower_liner_film",
        "5 um",
        "mass-conserving film: oil the crank throws onto the exposed lower liner; no "
        "measured value found. Ultrasonic skirt films of 2-21 um (SAE 2006-01-0648) "
        "bound what the skirt carries; 5 um is inside and is an input to sweep",
    ),
    Default(
        "skirt.ring_film",
        "0.5 um",
        "mass-conserving film, without the rings in the case: half a flooded oil "
        "ring's least film of about 1 um, the lower bound of what a full film leaves "
        "(with the rings: the film the oil ring leaves at each step, its exit flux over "
        "the liner's speed, docs/model.md §Ring friction)",
    ),
    Default(
        "skirt.ring_distance",
        "3 mm",
        "oil-ring lower edge to the skirt top: a 2.5 mm oil-ring groove above a 2-3 mm "
        "land of a 75 mm gasoline piston",
    ),
    Default(
        "skirt.rings_read_liner",
        "on",
        "mass-conserving film with the rings: the skirt and the rings share the liner's oil "
        "(issue 15); at 2000 rpm full load the ring pack loses 0.8/0.3/0.15 % more at "
        "2/1/0.5 deg, all in the 30 deg after each TDC, where the oil ring meets the film "
        "it left on its up-stroke; two or three rounds of the rings and the skirt, each "
        "skirt going on from where the last ended, so a case takes 1.6-2.4 times as long "
        "as the skirt alone (28 s against 66 s at 1 deg) (docs/validation.md, The rings "
        "on the skirt's liner oil)",
    ),
)


# --- the rings ---

RINGS_DEFAULTS: tuple[Default, ...] = (
    Default(
        "rings.*.width",
        "1.2 + 1.5 + 2.5 = 5.2 mm",
        "paper Table 1 total ring width 5.2 mm; split as the common metric pack of a "
        "75 mm gasoline bore (1.2 mm top, 1.5 mm second, 2.5 mm two-piece oil ring)",
    ),
    Default(
        "rings.*.tension",
        "0.90 + 0.85 + 3.34 = 5.09 kgf",
        "paper Table 1 total ring tension 5.09 kgf (tangential); the oil ring takes about "
        "two thirds, as in low-tension packs of the 1990s; elastic pressures "
        "1.9, 1.4 and 3.5 bar",
    ),
    Default(
        "rings.top.lands",
        "one 1.2 mm barrel face, crown 8 um at the edges, centred",
        "symmetric barrel of a run-in top ring (crown heights of 5-15 um over the face "
        "are usual); the paper gives no profile",
    ),
    Default(
        "rings.second.lands",
        "one 1.5 mm face, crown 10 um, offset 0.5 mm towards the crank",
        "a taper (Napier) scraper face as a parabola whose lowest point is 0.25 mm from "
        "the lower edge: 28 um drop at the upper edge, 1 um at the lower",
    ),
    Default(
        "rings.oil.lands",
        "two 0.25 mm lands, crown 1.5 um at their edges",
        "two-piece oil ring rails of 0.15-0.3 mm, rounded by running in",
    ),
    Default(
        "rings.*.gap_area",
        "0.10, 0.15, 0.50 mm^2",
        "hot end gaps of 0.2-0.4 mm times the land clearance they open into; with the "
        "volumes below they give 2.5 l/min blow-by per cylinder at 2000 rpm full load, "
        "under 1 % of the air flow, usual for a new gasoline engine",
    ),
    Default(
        "rings.back_pressure",
        "higher side (compression rings), crankcase side (oil ring)",
        "gas seats a compression ring on the flank away from the higher pressure and "
        "fills the groove behind it; the oil-ring groove drains to the crankcase",
    ),
    Default(
        "rings.land_volumes",
        "0.50, 0.60 cm^3",
        "second and third land annuli (about 3.5 mm x 0.4 mm round a 75.5 mm bore) with "
        "the groove volume behind the ring below",
    ),
    Default(
        "rings.viscosity",
        "6.0 mPa s",
        "SAE 10W-30 near 120 °C, the liner temperature of the ring travel at full load",
    ),
    Default(
        "rings.roughness",
        "liner 0.40 um, ring 0.20 um RMS (sigma 0.45 um), gamma 1",
        "plateau-honed cast-iron liner and a lapped ring face; gamma 1: isotropic (docs/model.md "
        "§Average Reynolds equation)",
    ),
    Default(
        "rings.asperity",
        "n beta sigma 0.04, sigma/beta 1e-3, E' 156 GPa",
        "Greenwood-Tripp groups as in solver.lubrication.roughness.AsperityParams; "
        "cast-iron liner (110 GPa, 0.26) on a steel ring (210 GPa, 0.30), paper's "
        "2/E' convention",
    ),
    Default(
        "rings.boundary_friction",
        "0.10",
        "boundary friction of ring on liner in engine oil, 0.08-0.13 in the literature",
    ),
    Default("rings.oil_film", "flooded", "issue 5: flooded by default, starved as an option"),
    Default(
        "rings.oil_transport",
        "off",
        "every ring meets rings.oil_film (flooded); on, the rings feed each other through "
        "the liner and the pack loses 66 % more at 2000 rpm full load (docs/validation.md, "
        "Oil carried from ring to ring)",
    ),
    Default(
        "rings.land_heights",
        "3.5, 3.5 mm",
        "second and third lands of a 75 mm gasoline piston, as behind rings.land_volumes; "
        "only oil_transport reads them",
    ),
    Default(
        "rings.gas",
        "400 K, R 287 J/(kg K), kappa 1.35, Cd 0.65",
        "isothermal crevice gas at the piston wall temperature (Namazian & Heywood "
        "1982); burned gas near air; sharp-edged gap",
    ),
)
"""Every default of :data:`PAPER_L4_RINGS` with its source or its reason."""


# --- the bearings ---

BEARINGS_DEFAULTS: tuple[Default, ...] = (
    Default("bearings.conrod", "45 x 16 mm", "paper Table 1"),
    Default("bearings.mains", "5 x (50 x 18 mm)", "paper Table 1; one main more than cylinders"),
    Default(
        "bearings.*.clearance",
        "20 um radial",
        "diametral 40 um: the middle of the 0.02-0.06 mm oil clearances of passenger-car "
        "big ends and mains of 45-55 mm (about 0.8-1 per mille of the diameter)",
    ),
    Default(
        "bearings.*.viscosity",
        "8.0 mPa s",
        "SAE 10W-30 at a film temperature of about 105 C (9.5 mm2/s at 0.84 g/cm3); "
        "one value per bearing, no pressure-viscosity (Barus comes with an engine oil: "
        "docs/model.md §Pressure-viscosity)",
    ),
    Default(
        "bearings.*.feed_pressure",
        "3.0 bar",
        "main-gallery pressure at 2000 rpm; the film is taken as flooded and the feed "
        "hole is not resolved (under 1 % of the load-carrying film pressure)",
    ),
    Default(
        "bearings.conrod.journal_mass",
        "0.30 kg",
        "the rod's rotating share, 2/3 of 0.450 kg (paper Table 1): the big end is the "
        "body that moves on the pin; the term is 1e-4 of the load",
    ),
    Default(
        "bearings.mains.journal_mass",
        "2.68 kg",
        "crankshaft 13.4 kg (paper Table 1) shared by five mains",
    ),
    Default(
        "bearings.numerics.eccentricity_max",
        "0.985",
        "film collapse: 0.3 um of film at 20 um clearance, about the composite roughness "
        "of a ground pin on a bearing shell, where a full film (docs/model.md §Journal "
        "bearings) ends",
    ),
    Default(
        "bearings.cavitation",
        "Reynolds (Swift-Stieber) at ambient",
        "the paper's full-film hydrodynamic bearings (its Section 2.2); ambient pressure "
        "at both edges",
    ),
)


# --- the oil ---


def _defaults() -> tuple[Default, ...]:
    c = CELSIUS
    return (
        Default(
            "oil.grade",
            ", ".join(GRADES),
            "SAE J300 grades, each one typical product's datasheet (ExxonMobil Asia-Pacific "
            "pages, about 2012): KV by ASTM D445, HTHS by ASTM D4683, density by ASTM D4052",
        ),
        Default(
            "oil.points",
            "2: Walther (ASTM D341); 3: Vogel",
            "log10 log10 Z(nu) = A - B log10 T, Z = nu + 0.7 + exp(-1.47 - 1.84 nu - 0.51 "
            "nu^2) (ASTM D341-09); nu = a exp(b/(T - c)) (Vogel 1921) in closed form",
        ),
        Default(
            "oil.density",
            f"-{EXPANSION * 100:g} %/K from the datasheet's",
            "the order of ASTM D1250's tables for oils of 840-880 kg/m^3; an assumption",
        ),
        Default(
            "oil.shear_thinning",
            f"Cross, m = {CROSS_EXPONENT:.3g}, rate_c = {CROSS_RATE:g} 1/s at 150 C",
            "Cross (1965)'s law through the HTHS figure at 150 C and 10^6 1/s; rate_c scales "
            "with eta_0(150 C)/eta_0(T) (time-temperature superposition) and is a "
            "calibration input: no published critical rate was found for these oils",
        ),
        Default(
            "oil.pressure_viscosity",
            f"{PRESSURE_VISCOSITY * 1e9:g} GPa^-1, held beyond alpha p = {BARUS_HOLD:g}",
            "mineral oils at 100 C: 13-25 GPa^-1 (Stachowiak & Batchelor, Engineering "
            "Tribology, Table 2.3); the bearings' pressure flow only (their shear is near "
            "the limiting shear stress already)",
        ),
        Default(
            "oil.specific_heat",
            f"{SPECIFIC_HEAT:g} J/(kg K)",
            "ROSS's ISO VG 32-68 lubricants carry 1949-2000 J/(kg K)",
        ),
        Default(
            "operating_point.oil_temperature_C",
            f"{OIL_TEMPERATURE - c:g} C",
            "a warm engine's gallery; the bearings' feed",
        ),
        Default(
            "operating_point.liner_temperature_top_C / _bottom_C",
            f"the oil's + {LINER_TOP_RISE:g} K / + {LINER_BOTTOM_RISE:g} K, linear between",
            "130 / 100 C at a 90 C oil: the liner temperatures the fixed skirt (110 C at "
            "mid-stroke) and ring (near 120 C) viscosities were worked out for; a choice, "
            "not a measured profile",
        ),
        Default(
            "skirt (with an oil)",
            "at each crank step the oil at the liner under the skirt's middle, Cross at "
            "|dY/dt|/h per face",
            "one temperature a step for the skirt's film; the pin 25 mm below the top ring "
            "(a 30 mm compression height less a 5 mm top land)",
        ),
        Default(
            "rings (with an oil)",
            "the liner under the top ring at each step, Cross at |U|/h per face",
            "the pack taken at the top ring's position (it spans about 10 mm, a few kelvin "
            "of the default gradient)",
        ),
        Default(
            "bearings (with an oil)",
            "T_eff = T_feed + 1/2 dT, dT = P / (rho c_p (Q_side + Q_feed)); Cross at "
            "|w| R/h; Barus; the cavitated arc by its film fraction",
            "the mean of inlet and outlet, Raimondi & Boyd's effective temperature as "
            "Shigley's design procedure takes it; adiabatic (all friction heat into the "
            "oil); Q_feed a half circumferential groove at mid-width (Shigley's "
            "pressure-fed bearing, halved); the rupture's Couette flow carried on, theta = "
            "h_r/h",
        ),
    )


OIL_DEFAULTS = _defaults()
"""Every default of the oil model with its source or its reason (README, CLI)."""


def grades_markdown() -> str:
    """The grades' table as Markdown (README)."""
    rows = [
        "| grade | KV 40 C [mm^2/s] | KV 100 C [mm^2/s] | HTHS [mPa s] | density [kg/m^3] "
        "| eta_0 at 100 C [mPa s] | eta_inf/eta_0 | product |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for g in GRADES.values():
        (_, n40), (_, n100) = g.points
        e0, einf, _ = cross_parameters(g, 100.0 + CELSIUS)
        product = g.source.split(":")[0]
        rows.append(
            f"| {g.name} | {n40 * 1e6:g} | {n100 * 1e6:g} | {(g.hths or 0.0) * 1e3:g} "
            f"| {g.density:g} at {g.density_temperature - CELSIUS:g} C | {float(e0) * 1e3:.2f} "
            f"| {float(einf / e0):.3f} | {product} |"
        )
    return "\n".join(rows)


# --- the tables as the README prints them ---


def defaults_markdown(table: tuple[Default, ...] = DEFAULTS) -> str:
    """A defaults table as Markdown (README, ``desaxe presets --table``)."""
    rows = ["| input | default | source or reason |", "| --- | --- | --- |"]
    rows += [f"| `{d.path}` | {d.value} | {d.source} |" for d in table]
    return "\n".join(rows)


def load_presets_markdown(engine: Engine = PAPER_L4) -> str:
    """The load presets with the peak, its angle and the IMEP they give at zero offset."""
    geom = crank_geometry(engine.crank_train, 0.0)
    theta = np.radians(np.arange(0.0, 720.0, 0.5))
    rows = [
        "| load | speed [rpm] | intake [bar] | start [deg ATDC] | burn [deg] | target "
        "| peak [bar] | peak at [deg ATDC] | IMEP [bar] |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for load, table in LOAD_PRESETS.items():
        for speed, lp in table.items():
            info = cylinder_pressure(load_preset(load, speed), geom, theta).info
            target = (
                f"peak {lp.target.peak_pressure * 1e-5:.2f} bar"
                if isinstance(lp.target, PeakTarget)
                else f"IMEP {lp.target.imep * 1e-5:.2f} bar"
            )
            rows.append(
                f"| {load} | {speed:.0f} | {lp.intake_pressure * 1e-5:.2f} | {lp.start_deg:.2f} "
                f"| {lp.duration_deg:.0f} | {target} | {info['peak_pressure'] * 1e-5:.1f} "
                f"| {info['peak_deg_atdc']:.1f} | {info['imep'] * 1e-5:.1f} |"
            )
    return "\n".join(rows)
