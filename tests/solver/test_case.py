"""run_case: the shape of a result and its export."""

import math
from dataclasses import replace

import numpy as np
import pytest

from api import export
from api.export import EXPORT_NAMES
from solver.case import COMPONENT_SOLVERS, run_case
from solver.params import Case, OperatingPoint, Options
from solver.presets import PAPER_L4, load_preset
from tests.solver.conftest import full_load_case

API_SERIES = [
    "crank_deg",
    "piston_position_mm",
    "piston_velocity_m_s",
    "piston_acceleration_m_s2",
    "rod_angle_deg",
    "cylinder_pressure_bar",
    "gas_force_N",
    "side_force_N",
    "rod_force_N",
    "conrod_load_x_N",
    "conrod_load_y_N",
    *[f"main{j}_load_N" for j in range(1, 6)],
]


def test_a_result_exports_the_api_series_over_one_cycle():
    r = run_case(full_load_case(12.0))
    out = export.series(r)
    for name in API_SERIES:
        assert name in out
        assert len(out[name]) == 720
    assert out["crank_deg"][0] == 0.0
    assert out["crank_deg"][-1] == 719.0
    assert set(out) - {"crank_deg"} <= set(EXPORT_NAMES)
    # units: mm and bar at the boundary
    assert max(out["piston_position_mm"]) == pytest.approx(83.5, rel=1e-3)
    assert max(out["cylinder_pressure_bar"]) == pytest.approx(43.92, rel=0.01)


def test_the_summary_reports_the_geometry_used():
    s = export.summary(run_case(full_load_case(25.0)))
    g = s["geometry"]
    assert g["stroke_mm"] == pytest.approx(83.5, rel=1e-9)
    assert g["displacement_cc"] == pytest.approx(math.pi / 4 * 7.55**2 * 8.35, rel=1e-9)
    assert g["rod_length_mm"] > 131.0
    assert g["crank_radius_mm"] < 41.75
    assert 0.0 < g["tdc_deg"] < 10.0
    assert g["bdc_deg"] > 180.0
    assert s["side_force"]["mean_abs_N"] > 0.0
    # the summary's convergence carries cycles, residual and wall time
    assert s["convergence"]["cycles"] == 1
    assert s["convergence"]["residual"] == 0.0
    assert s["convergence"]["wall_s"] > 0.0


def test_unbuilt_components_are_absent_not_zero():
    case = full_load_case(0.0)
    from dataclasses import replace

    r = run_case(replace(case, options=Options(components=("valvetrain",))))  # type: ignore[arg-type]
    s = export.summary(r)
    assert s["components_unavailable"] == ["valvetrain"]
    assert "skirt" not in s.get("power_loss_W", {})
    assert not any(k.startswith("skirt") for k in export.series(r))


def test_a_finer_step_converges_on_the_same_peaks():
    coarse = export.summary(run_case(full_load_case(12.0, step_deg=1.0)))["bearings"]["conrod"]
    fine = export.summary(run_case(full_load_case(12.0, step_deg=0.25)))["bearings"]["conrod"]
    assert fine["max_load_kN"] == pytest.approx(coarse["max_load_kN"], rel=2e-3)
    assert fine["mean_load_kN"] == pytest.approx(coarse["mean_load_kN"], rel=2e-3)


def test_progress_is_reported_up_to_one():
    seen = []
    run_case(full_load_case(0.0), progress=seen.append)
    assert seen[-1] == 1.0
    assert np.all(np.diff(seen) >= 0)


def test_every_known_component_is_a_registered_solver():
    from solver.case import COMPONENT_SOLVERS
    from solver.params import KNOWN_COMPONENTS

    assert sorted(COMPONENT_SOLVERS) == sorted(KNOWN_COMPONENTS)
    # solved rings first: their friction is in the skirt's axial balance
    assert tuple(COMPONENT_SOLVERS) == ("rings", "skirt", "bearings")


def test_each_component_takes_its_numerics_from_the_options(monkeypatch):
    """``Options.skirt_numerics``, ``ring_numerics`` and ``bearing_numerics`` reach the
    components' solves (the bearings' method from ``bearing_method`` over theirs);
    ``None`` leaves each at its defaults."""
    import solver.bearings.model as bearings_model
    import solver.rings.model as rings_model
    import solver.skirt.model as skirt_model
    from solver.bearings import BearingNumerics
    from solver.case import crank_train_state
    from solver.rings import RingNumerics
    from solver.skirt import SkirtNumerics

    seen = {}

    class Captured(Exception):
        pass

    def capture(name):
        def solve(state, params, numerics=None, *args, **kwargs):
            seen[name] = numerics
            raise Captured  # what the solve was given is all this test asks

        return solve

    monkeypatch.setattr(skirt_model, "solve_skirt", capture("skirt"))
    monkeypatch.setattr(rings_model, "solve_rings", capture("rings"))
    monkeypatch.setattr(bearings_model, "solve_bearings", capture("bearings"))
    op = OperatingPoint(2000 * math.pi / 30, load_preset("full", 2000.0))
    own = Options(
        crank_step_deg=5.0,
        bearing_method="mobility",
        skirt_numerics=SkirtNumerics(12, 10),
        ring_numerics=RingNumerics(nodes_per_land=15),
        bearing_numerics=BearingNumerics(method="fd", orbit_tol=1e-5),
    )
    for options in (own, Options(crank_step_deg=5.0)):
        case = Case(PAPER_L4, op, 0.0, options)
        state = crank_train_state(case)[0]
        for name in ("skirt", "rings", "bearings"):
            with pytest.raises(Captured):
                COMPONENT_SOLVERS[name](state, case)
        if options is own:
            assert seen["skirt"] is own.skirt_numerics
            assert seen["rings"] is own.ring_numerics
            assert seen["bearings"] == BearingNumerics(method="mobility", orbit_tol=1e-5)
        else:
            assert seen["skirt"] is None  # solve_skirt's defaults
            assert seen["rings"] == RingNumerics()
            assert seen["bearings"] == BearingNumerics(method="fd")


@pytest.mark.slow
def test_the_skirt_friction_joins_the_axial_balance_of_the_side_force():
    """docs/model.md §Side force: F_side = (F_gas - m_rec Ydd + F_f) tan(beta) once the
    skirt is solved."""
    from dataclasses import replace

    from solver.crank_train.kinematics import crank_geometry, kinematics

    case = full_load_case(12.0, step_deg=5.0)
    with_skirt = run_case(replace(case, options=Options(crank_step_deg=5.0, components=("skirt",))))
    alone = run_case(case)
    s = with_skirt.series
    geom = crank_geometry(case.engine.crank_train, case.crank_offset)
    kin = kinematics(geom, np.radians(with_skirt.crank_deg), case.operating_point.speed)
    axial = s["gas_force"] - case.engine.masses.reciprocating * kin.Ydd + s["skirt_friction"]
    np.testing.assert_allclose(s["side_force"], axial * np.tan(kin.beta), rtol=1e-12, atol=1e-9)
    # the friction is real and it moves the side force and the bearing loads
    assert np.max(np.abs(s["skirt_friction"])) > 1.0
    assert not np.allclose(s["side_force"], alone.series["side_force"])
    assert not np.allclose(s["main1_load"], alone.series["main1_load"])


def test_the_convergence_summary_takes_the_worst_component():
    from dataclasses import replace

    case = full_load_case(0.0, step_deg=2.0)
    s = run_case(replace(case, options=Options(crank_step_deg=2.0, components=("rings",))))
    conv = export.summary(s)["convergence"]
    assert conv["cycles"] == int(conv["rings"]["cycles"]) >= 1
    assert conv["residual"] == conv["rings"]["residual"]


def test_the_piston_friction_of_rings_and_skirt_is_in_the_side_force():
    """Paper Eq. 4's F_f is the piston's whole friction: the ring pack's and the
    skirt's friction join the gas and inertia forces along the bore, so the side force
    is (F_gas - m_rec Y'' + F_rings + F_skirt) tan(beta)."""
    base = full_load_case(step_deg=5.0)
    bare = run_case(base)
    for components in (("rings",), ("rings", "skirt")):
        result = run_case(replace(base, options=Options(crank_step_deg=5.0, components=components)))
        friction = sum(
            result.series[k] for k in result.series if k.endswith("_friction") and "ring" in k
        )
        if "skirt" in components:
            friction = friction + result.series["skirt_friction"]
        tan_beta = np.tan(result.series["rod_angle"])
        expected = bare.series["side_force"] + friction * tan_beta
        np.testing.assert_allclose(result.series["side_force"], expected, rtol=1e-12, atol=1e-9)
        assert np.max(np.abs(friction)) > 1.0  # the rings' friction is newtons, not zero


@pytest.mark.slow
def test_the_rings_and_the_mass_conserving_skirt_share_the_liners_oil(monkeypatch):
    """With the mass-conserving skirt the rings are solved again on the film its liner
    map holds below the oil-control ring, and the skirt again on their friction, until
    the ring pack's power repeats: the rounds and the last change are in the rings'
    convergence, the state the skirt saw is the rings' last, and starving the ring's
    down-stroke costs friction. Without the coupling the rings are as solved alone.
    On these coarse numerics one round meets the default 0.5 % (0.42 %), so the
    tolerance is tightened to 0.2 % to see a second round go on from the first."""
    from solver.case import LINER_ROUNDS
    from solver.skirt import PAPER_L4_SKIRT, SkirtNumerics, with_changes

    LINER_TOL = 2e-3
    monkeypatch.setattr("solver.case.LINER_TOL", LINER_TOL)

    skirt = with_changes(PAPER_L4_SKIRT, film="mass_conserving")
    numerics = SkirtNumerics(8, 12, max_cycles=5, average_cycles=3, mean_tol=0.9,
                             warmup_step_deg=0.0)  # fmt: skip
    # 3 deg: at 4 deg on this grid the coupled skirt's Newton fails near a TDC
    options = Options(crank_step_deg=3.0, components=("rings", "skirt"), skirt_numerics=numerics)
    op = OperatingPoint(speed=2000 * math.pi / 30.0, pressure=load_preset("full", 2000))
    case = Case(replace(PAPER_L4, skirt=skirt), op, 0.0, options)
    coupled = run_case(case)
    rings = coupled.component_results["rings"]
    assert 2 <= rings.convergence["liner_rounds"] <= LINER_ROUNDS
    assert rings.convergence["liner_residual"] <= LINER_TOL
    # the last round's skirt went on from where the round before it ended
    skirt_conv = coupled.component_results["skirt"].convergence
    assert skirt_conv["resumed"] == 1
    assert skirt_conv["oil_balance_gap"] <= 1e-6
    alone = run_case(replace(case, options=replace(options, components=("rings",))))
    assert rings.power_loss > alone.component_results["rings"].power_loss
    down = coupled.series["piston_velocity"] > 0.0
    assert coupled.series["oil_ring_supply"][down].min() < 0.5e-6  # it meets its own film
    off = replace(case, engine=replace(PAPER_L4, skirt=with_changes(skirt, rings_read_liner=False)))
    apart = run_case(off).component_results["rings"]
    assert "liner_rounds" not in apart.convergence
    assert apart.power_loss == pytest.approx(alone.component_results["rings"].power_loss, rel=1e-12)
