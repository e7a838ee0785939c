"""Outputs (issue 18): gzip for large answers, the sweep table as CSV and Parquet, plots
at a chosen size and resolution and as PDF, the bearing-loads legend off the data, the
sweep plots one panel per operating point with the refined optimum marked, and the
polar bearing-load diagram."""

from __future__ import annotations

import csv
import io
import struct
from typing import Any

import httpx
import pytest

from api import export
from api.plots import Size, case_figure, render_case_plot, render_sweep_plot, sweep_figure
from api.schemas import CaseCreate
from solver import run_case
from tests.api.conftest import solved
from tests.api.test_plots import svg_texts, synthetic_rows
from tests.api.test_sweeps import finished
from tests.conftest import case_body

pytestmark = pytest.mark.anyio

MOBILITY = {"components": ["bearings"], "bearing_method": "mobility"}


@pytest.fixture(scope="module")
def bearing_case() -> tuple[dict[str, Any], dict[str, Any]]:
    """The series and summary of a case with its bearings (mobility: fast)."""
    result = run_case(CaseCreate.model_validate(case_body(options=MOBILITY)).to_case())
    return export.series(result), export.summary(result)


def _png_size(body: bytes) -> tuple[int, int]:
    assert body[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", body[16:24])
    return width, height


def test_bearing_polar_is_the_load_vector_in_each_bearing_frame(
    bearing_case: tuple[dict[str, Any], dict[str, Any]],
) -> None:
    series, summary = bearing_case
    fig = case_figure("bearing-polar", series, summary)
    conrod, mains = fig.axes[:2]
    assert conrod.get_xlabel() == "Load across the rod [kN]"
    assert conrod.get_ylabel() == "Load along the rod [kN]"
    assert "block frame" in mains.get_title()
    traced = [ln for ln in mains.get_lines() if str(ln.get_label()).startswith("main ")]
    assert len(traced) == 5  # this engine's five mains, no more
    x, y = traced[3].get_xdata(), traced[3].get_ydata()
    assert list(x[:-1]) == pytest.approx([v * 1e-3 for v in series["main4_load_x_N"]])
    assert list(y[:-1]) == pytest.approx([v * 1e-3 for v in series["main4_load_y_N"]])
    assert x[-1] == x[0]  # closed over the cycle
    body = render_case_plot("bearing-polar", series, summary, "svg")
    text = "\n".join(svg_texts(body))
    assert "Con-rod big-end bearing" in text
    assert "peak" in text


def test_plot_size_dpi_and_pdf(bearing_case: tuple[dict[str, Any], dict[str, Any]]) -> None:
    series, summary = bearing_case
    png = render_case_plot("side-force", series, summary, "png", size=Size(4.0, 3.0, 100.0))
    assert _png_size(png) == (400, 300)
    big = render_case_plot("side-force", series, summary, "png", size=Size(dpi=200.0))
    assert _png_size(big) == (1600, 840)  # the figure's own 8 x 4.2 in
    pdf = render_case_plot("bearing-loads", series, summary, "pdf", size=Size(6.0, 5.0))
    assert pdf.startswith(b"%PDF")
    assert b"/MediaBox [ 0 0 432 360 ]" in pdf  # 6 x 5 in at 72 pt/in
    assert render_case_plot("bearing-loads", series, summary, "pdf", size=Size(6.0, 5.0)) == pdf


def test_bearing_loads_legend_is_off_the_data(
    bearing_case: tuple[dict[str, Any], dict[str, Any]],
) -> None:
    series, summary = bearing_case
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = case_figure("bearing-loads", series, summary)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    for ax in fig.axes:
        legend = ax.get_legend()
        assert legend is not None
        assert legend.get_window_extent(renderer).x0 >= ax.get_window_extent(renderer).x1


OPTIMUM = [
    {"speed_rpm": 1500.0, "load_label": "full", "objective": "skirt", "crank_offset_mm": 14.2,
     "loss_W": 15.0},
    {"speed_rpm": 3000.0, "load_label": "part", "objective": "skirt", "crank_offset_mm": 15.1,
     "loss_W": 40.0},
]  # fmt: skip


def test_sweep_panels_one_per_operating_point_with_the_optimum() -> None:
    fig = sweep_figure("skirt", synthetic_rows(), layout="panels", optimum=OPTIMUM)
    shown = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in shown] == [
        "1500 rpm, full load",
        "1500 rpm, part load",
        "3000 rpm, full load",
        "3000 rpm, part load",
    ]
    stars = {
        ax.get_title(): (ln.get_xdata()[0], ln.get_ydata()[0])
        for ax in shown
        for ln in ax.get_lines()
        if ln.get_marker() == "*"
    }
    assert stars == {"1500 rpm, full load": (14.2, 15.0), "3000 rpm, part load": (15.1, 40.0)}
    # each panel on its own scale: the 1500 rpm curve is not flattened by the 3000 rpm one
    assert shown[0].get_ylim()[1] < shown[3].get_ylim()[0]


def test_sweep_bearings_panels_hold_the_crankshaft_alone() -> None:
    fig = sweep_figure("bearings", synthetic_rows(), layout="panels", optimum=OPTIMUM)
    assert fig.get_supylabel() == "Mean bearing friction torque [N m] (con-rod + mains)"
    assert all(ax.get_ylabel() == "" for ax in fig.axes)  # one label for all: no overflow
    lines = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_linestyle() == ":"]
    assert len(lines) == 2  # the skirt optimum's offset, not a bearing loss
    svg = render_sweep_plot("bearings", synthetic_rows(), "svg", layout="panels")
    assert "per cylinder" not in "\n".join(svg_texts(svg))


async def test_large_answers_are_gzipped(client: httpx.AsyncClient) -> None:
    case = await solved(client, case_body(crank_offset_mm=8.8))
    r = await client.get(f"/v1/cases/{case['id']}/series", headers={"Accept-Encoding": "gzip"})
    assert r.status_code == 200
    assert r.headers["content-encoding"] == "gzip"
    assert int(r.headers["content-length"]) < len(r.content) / 2
    assert len(r.json()["crank_deg"]) == 720  # httpx undoes it
    small = await client.get("/health", headers={"Accept-Encoding": "gzip"})
    assert "content-encoding" not in small.headers


async def test_plot_route_takes_size_and_pdf(client: httpx.AsyncClient) -> None:
    case = await solved(client, case_body(crank_offset_mm=8.8))
    url = f"/v1/cases/{case['id']}/plots/side-force"
    png = await client.get(f"{url}.png", params={"width": 5, "height": 3, "dpi": 80})
    assert png.status_code == 200, png.text
    assert _png_size(png.content) == (400, 240)
    pdf = await client.get(f"{url}.pdf")
    assert pdf.headers["content-type"] == "application/pdf"
    assert pdf.content.startswith(b"%PDF")
    bad = await client.get(f"{url}.png", params={"dpi": 5000})
    assert bad.status_code == 422
    polar = await client.get(f"/v1/cases/{case['id']}/plots/bearing-polar.svg")
    assert polar.status_code == 200, polar.text


async def test_sweep_table_as_csv_and_parquet(client: httpx.AsyncClient) -> None:
    body = {
        "base": {"engine": "paper-l4-1.5", "options": MOBILITY},
        "crank_offsets_mm": [0, 8.8],
        "operating_points": [{"speed_rpm": 2000, "load": "full"}],
        "objective": "bearings",
    }
    r = await client.post("/v1/sweeps", json=body)
    assert r.status_code in (200, 202), r.text
    location = r.headers["location"]
    sweep = await finished(client, location)
    assert sweep["status"] == "done"
    text = await client.get(location, params={"format": "csv"})
    assert text.headers["content-type"].startswith("text/csv")
    rows = list(csv.DictReader(io.StringIO(text.text)))
    assert [float(row["crank_offset_mm"]) for row in rows] == [0.0, 8.8]
    assert float(rows[0]["reduction_bearings_pct"]) == 0.0
    assert float(rows[1]["power_loss_bearings_W"]) == pytest.approx(
        sweep["rows"][1]["power_loss_W"]["bearings"]
    )
    pq = pytest.importorskip("pyarrow.parquet")
    parquet = await client.get(location, params={"format": "parquet"})
    assert parquet.status_code == 200
    table = pq.read_table(io.BytesIO(parquet.content))
    assert table.column("crank_offset_mm").to_pylist() == [0.0, 8.8]
    panels = await client.get(f"{location}/plots/bearings.png", params={"width": 6, "height": 4})
    assert panels.status_code == 200, panels.text
    overlay = await client.get(f"{location}/plots/bearings.svg", params={"layout": "overlay"})
    assert overlay.status_code == 200
