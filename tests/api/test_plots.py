"""Plots: every case and sweep figure renders, is labelled, draws the data it is given,
and is served over HTTP from a pool worker (issue 7)."""

from __future__ import annotations

import io
import random
import xml.etree.ElementTree as ET
from typing import Any

import httpx
import numpy as np
import pytest
from matplotlib.collections import LineCollection
from matplotlib.image import imread

from api import export
from api.plots import (
    CASE_PLOTS,
    PNG_DPI,
    SWEEP_PLOTS,
    PlotUnavailable,
    UnknownPlot,
    case_figure,
    orbit_xy,
    render_case_plot,
    render_case_plot_json,
    render_sweep_plot,
    sweep_figure,
)
from api.routes.plots import PlotCache, caption
from api.schemas import CaseCreate
from solver import run_case
from tests.api.conftest import poll
from tests.conftest import case_body

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
SVG_NS = "{http://www.w3.org/2000/svg}"

FULL_OPTIONS = {"crank_step_deg": 5, "bearing_method": "mobility"}
"""Every component at a coarse step: the cheapest full case (about 10 s)."""

SOLVE_DEADLINE_S = 600.0
"""Generous: on a loaded 2-core machine a 10 s solve has been seen to take minutes."""

CASE_LABELS: dict[str, list[str]] = {
    "side-force": ["Side force [N]", "thrust side"],
    "sliding-speed": ["Piston sliding speed [m/s]"],
    "skirt": [
        "Skirt eccentricity [\u00b5m]",
        "Skirt friction force [N]",
        "Skirt friction power [W]",
    ],
    "rings": ["Ring minimum film [\u00b5m]", "Ring friction force [N]", "ring 3"],
    "bearing-loads": ["Con-rod bearing load [kN]", "Main bearing load [kN]", "main 5"],
    "bearing-polar": ["Load across the rod [kN]", "Main bearings (block frame)", "main 5"],
    "orbit": ["\u03b5 cos \u03c8", "\u03b5 sin \u03c8", "clearance circle"],
    "losses": ["Cycle-mean friction power [W]", "skirt", "rings", "bearings", "total"],
}
CRANK_TEXT = "Crank angle [deg] (one cycle 0-720, firing TDC near 360)"


def _solve(body: dict[str, Any]) -> tuple[dict[str, list[float]], dict[str, Any]]:
    result = run_case(CaseCreate.model_validate(body).to_case())
    return export.series(result), export.summary(result)


@pytest.fixture(scope="module")
def full_case() -> tuple[dict[str, list[float]], dict[str, Any]]:
    """One case with every component, exported as the API stores it."""
    return _solve(case_body(options=FULL_OPTIONS))


@pytest.fixture(scope="module")
def crank_train_case() -> tuple[dict[str, list[float]], dict[str, Any]]:
    return _solve(case_body(options={"crank_step_deg": 5, "components": []}))


def svg_texts(body: bytes) -> list[str]:
    """Every text of a well-formed SVG document (ParseError if it is not one)."""
    root = ET.fromstring(body)
    assert root.tag == f"{SVG_NS}svg"
    return ["".join(el.itertext()) for el in root.iter(f"{SVG_NS}text")]


def assert_png(body: bytes, width_in: float | None = None) -> None:
    assert body[:8] == PNG_SIGNATURE
    image = imread(io.BytesIO(body), format="png")
    assert image.ndim == 3
    assert image.shape[0] > 0
    assert image.shape[1] > 0
    if width_in is not None:
        assert image.shape[1] == round(width_in * PNG_DPI)
    assert float(np.std(image[..., :3])) > 0.05  # drawn on, not a blank canvas


# --------------------------------------------------------------------------- case plots


@pytest.mark.parametrize("name", list(CASE_PLOTS))
def test_case_plot_svg_is_labelled_and_deterministic(
    name: str, full_case: tuple[dict[str, list[float]], dict[str, Any]]
) -> None:
    series, summary = full_case
    body = render_case_plot(name, series, summary, "svg", caption="a caption")
    texts = svg_texts(body)
    joined = "\n".join(texts)
    for label in CASE_LABELS[name]:
        assert label in joined, (name, label)
    assert CASE_PLOTS[name].title in joined
    assert "a caption" in joined
    if name != "losses":  # every crank-angle plot states the convention
        assert CRANK_TEXT in texts
    assert render_case_plot(name, series, summary, "svg", caption="a caption") == body


@pytest.mark.parametrize("name", list(CASE_PLOTS))
def test_case_plot_png_decodes(
    name: str, full_case: tuple[dict[str, list[float]], dict[str, Any]]
) -> None:
    series, summary = full_case
    width_in = {"orbit": 6.4, "bearing-polar": 11.0}.get(name, 8.0)
    assert_png(render_case_plot(name, series, summary, "png"), width_in)


def test_side_force_draws_the_series(
    full_case: tuple[dict[str, list[float]], dict[str, Any]],
) -> None:
    series, summary = full_case
    fig = case_figure("side-force", series, summary)
    ax = fig.axes[0]
    line = ax.get_lines()[0]
    np.testing.assert_array_equal(line.get_xdata(), series["crank_deg"])
    np.testing.assert_array_equal(line.get_ydata(), series["side_force_N"])
    assert ax.get_xlim() == (0.0, 720.0)
    assert ax.get_ylabel() == "Side force [N] (+ thrust side)"
    mean = [ln for ln in ax.get_lines() if str(ln.get_label()).startswith("mean |side")]
    assert mean
    assert mean[0].get_ydata()[0] == pytest.approx(summary["side_force"]["mean_abs_N"])


def test_bearing_loads_draw_every_main(
    full_case: tuple[dict[str, list[float]], dict[str, Any]],
) -> None:
    series, summary = full_case
    fig = case_figure("bearing-loads", series, summary)
    mains = [ln for ln in fig.axes[1].get_lines() if str(ln.get_label()).startswith("main ")]
    assert len(mains) == 5
    np.testing.assert_allclose(mains[2].get_ydata(), np.asarray(series["main3_load_N"]) * 1e-3)


def test_orbit_in_the_clearance_circle(
    full_case: tuple[dict[str, list[float]], dict[str, Any]],
) -> None:
    series, summary = full_case
    eps = np.asarray(series["conrod_eccentricity"])
    xy = orbit_xy(eps, series["conrod_attitude_deg"])
    np.testing.assert_allclose(np.hypot(xy[:, 0], xy[:, 1]), eps, rtol=1e-12)
    # attitude from +x towards +y: psi = 90 deg puts the journal on +y
    np.testing.assert_allclose(orbit_xy([0.5], [90.0]), [[0.0, 0.5]], atol=1e-15)
    fig = case_figure("orbit", series, summary)
    ax = fig.axes[0]
    assert ax.get_aspect() == 1.0  # equal: a circle looks like one
    circle = next(ln for ln in ax.get_lines() if "clearance circle" in str(ln.get_label()))
    radius = np.hypot(np.asarray(circle.get_xdata()), np.asarray(circle.get_ydata()))
    np.testing.assert_allclose(radius, 1.0, rtol=1e-12)
    (orbit,) = [c for c in ax.collections if isinstance(c, LineCollection)]
    starts = np.array([seg[0] for seg in orbit.get_segments()])
    np.testing.assert_allclose(starts, xy, rtol=1e-12)
    assert float(eps.max()) < 1.0  # inside the clearance, as the film demands


def test_losses_bars_are_the_summary(
    full_case: tuple[dict[str, list[float]], dict[str, Any]],
) -> None:
    series, summary = full_case
    ax = case_figure("losses", series, summary).axes[0]
    labels = [t.get_text() for t in ax.get_xticklabels()]
    assert labels == ["skirt", "rings", "bearings", "total"]
    heights = [bar.get_height() for bar in ax.patches]
    assert heights == pytest.approx([summary["power_loss_W"][k] for k in labels], rel=1e-12)
    assert heights[-1] == pytest.approx(sum(heights[:-1]), rel=1e-9)


def test_json_task_draws_the_same(
    full_case: tuple[dict[str, list[float]], dict[str, Any]],
) -> None:
    """The worker task parses the stored JSON; the figure is the one from the dicts."""
    import json

    series, summary = full_case
    text = json.dumps(series).encode()
    assert render_case_plot_json("rings", text, summary, "svg") == render_case_plot(
        "rings", series, summary, "svg"
    )


@pytest.mark.parametrize(("name", "component"), [
    ("skirt", "skirt"), ("rings", "rings"), ("orbit", "bearings"), ("losses", "friction"),
])  # fmt: skip
def test_component_plot_of_a_crank_train_case_is_unavailable(
    name: str, component: str, crank_train_case: tuple[dict[str, list[float]], dict[str, Any]]
) -> None:
    series, summary = crank_train_case
    with pytest.raises(PlotUnavailable, match=rf"needs .*{component}.*components \[\]"):
        render_case_plot(name, series, summary, "svg")


@pytest.mark.parametrize("name", ["side-force", "sliding-speed", "bearing-loads"])
def test_crank_train_plots_need_no_component(
    name: str, crank_train_case: tuple[dict[str, list[float]], dict[str, Any]]
) -> None:
    series, summary = crank_train_case
    assert CASE_LABELS[name][0] in "\n".join(
        svg_texts(render_case_plot(name, series, summary, "svg"))
    )


def test_missing_series_is_named(
    full_case: tuple[dict[str, list[float]], dict[str, Any]],
) -> None:
    series, summary = full_case
    partial = {k: v for k, v in series.items() if k != "skirt_e_top_um"}
    with pytest.raises(PlotUnavailable, match="skirt_e_top_um"):
        render_case_plot("skirt", partial, summary, "svg")


def test_unknown_name_and_format(
    full_case: tuple[dict[str, list[float]], dict[str, Any]],
) -> None:
    series, summary = full_case
    with pytest.raises(UnknownPlot, match="side-force, sliding-speed, skirt, rings"):
        render_case_plot("pressure", series, summary, "svg")
    with pytest.raises(UnknownPlot, match="svg, png"):
        render_case_plot("side-force", series, summary, "jpg")
    with pytest.raises(UnknownPlot, match="bearings"):
        render_sweep_plot("orbit", [], "svg")


# --------------------------------------------------------------------------- sweep plots

SPEEDS = (1500.0, 3000.0)
LOADS = ("full", "part")
OFFSETS = (0.0, 5.0, 9.0, 12.0, 15.0, 20.0, 25.0)


def synthetic_rows(
    loads: tuple[str, ...] = LOADS, torque: bool = True, skirt: bool = True
) -> list[dict[str, Any]]:
    """Sweep rows with distinct, made-up values, in shuffled order."""
    rows = []
    for speed in SPEEDS:
        for k, load in enumerate(loads):
            for offset in OFFSETS:
                base = speed / 100.0 + 10.0 * k
                power = {
                    "rings": 100.0 + base + 0.01 * offset,
                    "bearings": 90.0 + base - 0.02 * offset,
                }
                if skirt:
                    power["skirt"] = base + 0.05 * (offset - 15.0) ** 2
                power["total"] = sum(power.values())
                row: dict[str, Any] = {
                    "case_id": f"{speed:g}-{load}-{offset:g}",
                    "speed_rpm": speed,
                    "load_label": load,
                    "crank_offset_mm": offset,
                    "power_loss_W": power,
                    "fmep_kPa": {key: v / 6.2 for key, v in power.items()},
                    "side_force_mean_abs_N": 300.0 + base - 2.0 * offset,
                    "slap_energy_J": 1e-4,
                }
                if torque:
                    row["bearings_mean_friction_torque_Nm"] = 1.2 + 0.001 * offset
                rows.append(row)
    random.Random(7).shuffle(rows)
    return rows


SWEEP_LABELS = {
    "side-force": ["Mean |side force| [N]", "paper Fig. 4"],
    "skirt": ["Mean skirt friction power [W]", "paper Fig. 8"],
    "rings": ["Mean ring-pack friction power [W]", "paper Fig. 7"],
    "bearings": ["Mean bearing friction torque [N m]", "paper Fig. 5"],
}


@pytest.mark.parametrize("name", list(SWEEP_PLOTS))
def test_sweep_plot_renders(name: str) -> None:
    rows = synthetic_rows()
    body = render_sweep_plot(name, rows, "svg")
    joined = "\n".join(svg_texts(body))
    for label in [*SWEEP_LABELS[name], "Crank offset [mm]", "1500 rpm, full load", "3000 rpm"]:
        assert label in joined, (name, label)
    assert render_sweep_plot(name, rows, "svg") == body
    assert_png(render_sweep_plot(name, rows, "png"), 8.0)


def test_sweep_lines_per_speed_and_load() -> None:
    rows = synthetic_rows()
    ax = sweep_figure("skirt", rows).axes[0]
    lines = ax.get_lines()
    assert len(lines) == len(SPEEDS) * len(LOADS)
    by_label = {str(ln.get_label()): ln for ln in lines}
    line = by_label["3000 rpm, part load"]
    assert list(line.get_xdata()) == list(OFFSETS)  # sorted by offset
    expected = [30.0 + 10.0 + 0.05 * (o - 15.0) ** 2 for o in OFFSETS]
    assert list(line.get_ydata()) == pytest.approx(expected, rel=1e-12)
    # colour by speed, line style by load
    colour = {label: ln.get_color() for label, ln in by_label.items()}
    style = {label: ln.get_linestyle() for label, ln in by_label.items()}
    assert colour["3000 rpm, part load"] == colour["3000 rpm, full load"]
    assert colour["1500 rpm, part load"] != colour["3000 rpm, part load"]
    assert style["1500 rpm, part load"] != style["1500 rpm, full load"]
    assert style["1500 rpm, part load"] == style["3000 rpm, part load"]


def test_sweep_one_load_goes_to_the_title() -> None:
    fig = sweep_figure("side-force", synthetic_rows(loads=("full",)))
    labels = [str(ln.get_label()) for ln in fig.axes[0].get_lines()]
    assert labels == ["1500 rpm", "3000 rpm"]
    title = fig.get_suptitle()
    assert "full load" in title
    assert "Fig. 4" in title


def test_bearings_sweep_panels() -> None:
    assert len(sweep_figure("bearings", synthetic_rows()).axes) == 2
    fig = sweep_figure("bearings", synthetic_rows(torque=False))
    assert [ax.get_ylabel() for ax in fig.axes] == [
        "Mean bearing friction power [W] (per cylinder)"
    ]


def test_sweep_without_the_component_is_unavailable() -> None:
    rows = synthetic_rows(skirt=False)
    with pytest.raises(PlotUnavailable, match=r"power_loss_W\.skirt"):
        render_sweep_plot("skirt", rows, "svg")
    rows[0]["power_loss_W"]["skirt"] = None  # one odd cell: skipped, not drawn as zero
    rows[1]["power_loss_W"]["skirt"] = 42.0
    ax = sweep_figure("skirt", rows).axes[0]
    assert sum(len(ln.get_xdata()) for ln in ax.get_lines()) == 1


def test_plot_cache_is_bounded_lru() -> None:
    cache = PlotCache(max_bytes=10)
    cache.put(("a", "x", "svg"), b"1234")
    cache.put(("b", "x", "svg"), b"1234")
    assert cache.get(("a", "x", "svg")) == b"1234"  # now the most recent
    cache.put(("c", "x", "svg"), b"1234")  # 12 bytes > 10: the least recent (b) goes
    assert cache.get(("b", "x", "svg")) is None
    assert cache.get(("a", "x", "svg")) is not None
    assert len(cache) == 2
    cache.put(("d", "x", "svg"), b"x" * 11)  # larger than the whole cache: not kept
    assert cache.get(("d", "x", "svg")) is None
    assert len(cache) == 2


def test_caption_names_the_operating_point() -> None:
    body = case_body(operating_point={"speed_rpm": 2500, "load": {"imep_bar": 9.5}})
    assert caption(body) == "2500 rpm, IMEP 9.5 bar, crank offset 12 mm"
    assert caption(case_body()) == "2000 rpm, full load, crank offset 12 mm"


# --------------------------------------------------------------------------- HTTP


@pytest.mark.anyio
async def test_plots_over_http(client: httpx.AsyncClient) -> None:
    body = case_body(crank_offset_mm=7.5, options=FULL_OPTIONS)
    r = await client.post("/v1/cases", json=body)
    assert r.status_code in (200, 202), r.text
    case_id = r.json()["id"]
    if r.status_code == 202:  # a full solve takes seconds: not done yet
        early = await client.get(f"/v1/cases/{case_id}/plots/skirt.svg")
        assert early.status_code == 409, early.text
        assert early.headers["content-type"] == "application/problem+json"
        assert "poll" in early.json()["detail"]
    case = await poll(client, case_id, timeout_s=SOLVE_DEADLINE_S)
    assert case["status"] == "done", case

    for name in CASE_PLOTS:
        r = await client.get(f"/v1/cases/{case_id}/plots/{name}.svg")
        assert r.status_code == 200, r.text
        assert r.headers["content-type"].startswith("image/svg+xml")
        assert r.headers["x-cache"] == "miss"
        joined = "\n".join(svg_texts(r.content))
        assert CASE_LABELS[name][0] in joined
        assert "2000 rpm, full load, crank offset 7.5 mm" in joined
        again = await client.get(f"/v1/cases/{case_id}/plots/{name}.svg")
        assert again.headers["x-cache"] == "hit"
        assert again.content == r.content
        png = await client.get(f"/v1/cases/{case_id}/plots/{name}.png")
        assert png.status_code == 200, png.text
        assert png.headers["content-type"] == "image/png"
        assert_png(png.content)

    # the worker drew exactly what the store holds
    series = (await client.get(f"/v1/cases/{case_id}/series")).json()
    r = await client.get(f"/v1/cases/{case_id}/plots/side-force.svg")
    local = render_case_plot(
        "side-force", series, case["summary"], "svg", caption=caption(case["request"])
    )
    assert r.content == local


@pytest.mark.anyio
async def test_plot_errors_over_http(client: httpx.AsyncClient) -> None:
    r = await client.post(
        "/v1/cases",
        json=case_body(crank_offset_mm=7.5, options={"crank_step_deg": 5, "components": []}),
    )
    case_id = r.json()["id"]
    assert (await poll(client, case_id, timeout_s=SOLVE_DEADLINE_S))["status"] == "done"
    base = f"/v1/cases/{case_id}/plots"

    assert (await client.get(f"{base}/side-force.svg")).status_code == 200
    for name, component in (("skirt", "skirt"), ("orbit", "bearings"), ("losses", "friction")):
        r = await client.get(f"{base}/{name}.png")
        assert r.status_code == 404, r.text
        assert r.headers["content-type"] == "application/problem+json"
        detail = r.json()["detail"]
        assert component in detail, detail
        assert "components []" in detail, detail

    r = await client.get(f"{base}/pressure.svg")
    assert r.status_code == 404
    assert all(name in r.json()["detail"] for name in CASE_PLOTS)
    r = await client.get(f"{base}/side-force.jpg")
    assert r.status_code == 404
    assert "svg, png" in r.json()["detail"]
    r = await client.get("/v1/cases/0123456789abcdef/plots/side-force.svg")
    assert r.status_code == 404


@pytest.mark.anyio
async def test_plot_route_in_openapi(client: httpx.AsyncClient) -> None:
    spec = (await client.get("/openapi.json")).json()
    get = spec["paths"]["/v1/cases/{case_id}/plots/{name}.{fmt}"]["get"]
    assert set(get["responses"]["200"]["content"]) == {
        "image/svg+xml",
        "image/png",
        "application/pdf",
    }
    assert {"404", "409"} <= get["responses"].keys()
    names = next(p for p in get["parameters"] if p["name"] == "name")["description"]
    assert all(f"`{name}`" in names for name in CASE_PLOTS)
