"""Labelled plots of a case and of a sweep, as SVG or PNG bytes. Pure: no web, no DB.

Case plots take the exported series (``solver.result.SERIES`` names, unit in the
name) and the summary, exactly as ``GET /v1/cases/{id}/series`` and the case body
give them. Sweep plots take the sweep's rows and redraw the paper's figures
(Cho et al. 2003): mean side force (Fig. 4), bearing friction (Fig. 5), ring-pack
(Fig. 7) and skirt (Fig. 8) losses against the crank offset.

The crank angle axis follows docs/model.md §Frame and signs: 0 up to 720 deg over one
cycle, firing TDC near 360 deg; every crank-angle axis says so in its label.

matplotlib's object API only (``Figure``, never ``pyplot``: no global figure
registry to leak in a long-lived worker), imported on first use so that the API
process, which only routes, never loads it. SVG output is deterministic (no date,
a fixed id salt), so equal inputs give equal bytes.
"""

from __future__ import annotations

import io
import json
import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
import numpy.typing as npt

# matplotlib is imported where a figure is drawn (start-up speed): it adds about a second
# to every process that imports this module, and only the workers draw
if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

PlotFormat = Literal["svg", "png", "pdf"]
FORMATS: tuple[str, ...] = ("svg", "png", "pdf")
MEDIA_TYPES: dict[str, str] = {"svg": "image/svg+xml", "png": "image/png", "pdf": "application/pdf"}

CRANK_LABEL = "Crank angle [deg] (one cycle 0-720, firing TDC near 360)"
OFFSET_LABEL = "Crank offset [mm] (+ towards the thrust side)"
PNG_DPI = 110
UM, EPS, PSI = "\u00b5m", "\u03b5", "\u03c8"  # escaped: ruff flags the look-alike glyphs

_RC: Any = {  # Any: the stubs type the keys as a Literal of every rcParam
    "svg.fonttype": "none",  # text stays text: searchable, smaller, testable
    "svg.hashsalt": "desaxe",  # element ids from a fixed salt, not a random uuid
    "font.size": 9.0,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "legend.fontsize": 8.0,
    "legend.framealpha": 0.8,
}


class UnknownPlot(ValueError):
    """A plot name that does not exist; the message lists the names that do."""


class PlotUnavailable(Exception):
    """The plot exists but this case (or sweep) lacks what it draws; says why."""


Series = Mapping[str, Sequence[float]]
Summary = Mapping[str, Any]


# --------------------------------------------------------------------------- figures


_mpl_ready = False


def _matplotlib() -> None:
    global _mpl_ready
    if not _mpl_ready:
        import matplotlib

        matplotlib.use("Agg")  # headless; the object API needs no more than this
        _mpl_ready = True


@contextmanager
def _style() -> Iterator[None]:
    _matplotlib()
    import matplotlib

    with matplotlib.rc_context(_RC):
        yield


def _new_figure(rows: int = 1, height_in: float = 4.2) -> tuple[Figure, list[Axes]]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, height_in), layout="constrained")
    axes = fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]
    return fig, list(axes)


@dataclass(frozen=True)
class Size:
    """A figure's size [in] and raster resolution [dots per inch]; None: the figure's own."""

    width: float | None = None
    height: float | None = None
    dpi: float | None = None


def save(fig: Figure, fmt: str, size: Size | None = None) -> bytes:
    """``fig`` as SVG or PDF (no date, so deterministic) or PNG bytes, at ``size``;
    the figure is freed."""
    if fmt not in FORMATS:
        raise UnknownPlot(f"no plot format {fmt!r}; formats: {', '.join(FORMATS)}")
    size = size or Size()
    if size.width or size.height:
        w, h = fig.get_size_inches()
        fig.set_size_inches(size.width or w, size.height or h)
    buf = io.BytesIO()
    with _style():
        if fmt == "svg":
            fig.savefig(buf, format="svg", metadata={"Date": None})
        elif fmt == "pdf":
            fig.savefig(buf, format="pdf", metadata={"CreationDate": None})
        else:
            fig.savefig(buf, format="png", dpi=size.dpi or PNG_DPI)
    fig.clear()
    return buf.getvalue()


def _title(fig: Figure, text: str, caption: str | None) -> None:
    fig.suptitle(text if not caption else f"{text}\n{caption}", fontsize=10)


# --------------------------------------------------------------------------- case plots


@dataclass(frozen=True)
class CasePlot:
    title: str
    needs: tuple[str, ...]
    """Series it cannot do without."""
    component: str | None
    """The solver component that produces them, named in the error when absent."""
    draw: Callable[[Series, Summary], Figure]


def _x(series: Series) -> np.ndarray:
    return np.asarray(series["crank_deg"], dtype=float)


def _y(series: Series, name: str, scale: float = 1.0) -> np.ndarray:
    values: np.ndarray = np.asarray(series[name], dtype=float) * scale
    return values


def _crank_axis(ax: Axes, summary: Summary) -> None:
    """0..720 deg ticks every 90, and the true dead centres (docs/model.md §Frame and
    signs) as faint lines."""
    ax.set_xlim(0.0, 720.0)
    ax.set_xticks(np.arange(0.0, 721.0, 90.0))
    geometry = summary.get("geometry") or {}
    tdc = float(geometry.get("tdc_deg", 0.0))
    bdc = float(geometry.get("bdc_deg", 180.0))
    for angle, style in (
        (tdc, ":"),
        (bdc, "--"),
        (tdc + 360.0, ":"),
        (bdc + 360.0, "--"),
    ):
        ax.axvline(angle % 720.0, color="0.5", lw=0.7, ls=style, zorder=0)


def _label_dead_centres(ax: Axes, summary: Summary) -> None:
    geometry = summary.get("geometry") or {}
    tdc = float(geometry.get("tdc_deg", 0.0))
    bdc = float(geometry.get("bdc_deg", 180.0))
    trans = ax.get_xaxis_transform()
    for angle, text in (
        (tdc, "TDC"),
        (bdc, "BDC"),
        (tdc + 360.0, "firing TDC"),
        (bdc + 360.0, "BDC"),
    ):
        ax.text(angle % 720.0, 1.01, text, transform=trans, ha="center", va="bottom", fontsize=7)


def _mean_line(ax: Axes, value: float | None, label: str, color: str = "k") -> None:
    if value is not None and math.isfinite(value):
        ax.axhline(value, color=color, lw=0.9, ls="--", label=label)


def _draw_side_force(series: Series, summary: Summary) -> Figure:
    fig, (ax,) = _new_figure()
    x, f = _x(series), _y(series, "side_force_N")
    ax.plot(x, f, color="C0", lw=1.3, label="side force on the piston")
    ax.fill_between(x, f, 0.0, where=f >= 0, color="C3", alpha=0.15, label="thrust side (+)")
    ax.fill_between(x, f, 0.0, where=f < 0, color="C2", alpha=0.15, label="anti-thrust side (-)")
    ax.axhline(0.0, color="k", lw=0.6)
    mean_abs = (summary.get("side_force") or {}).get("mean_abs_N")
    if mean_abs is not None:
        _mean_line(ax, float(mean_abs), f"mean |side force| = {float(mean_abs):.0f} N")
    ax.set_ylabel("Side force [N] (+ thrust side)")
    ax.set_xlabel(CRANK_LABEL)
    _crank_axis(ax, summary)
    _label_dead_centres(ax, summary)
    ax.legend(loc="best")
    return fig


def _draw_sliding_speed(series: Series, summary: Summary) -> Figure:
    fig, (ax,) = _new_figure()
    x, v = _x(series), _y(series, "piston_velocity_m_s")
    ax.plot(x, v, color="C0", lw=1.3, label="piston sliding speed")
    ax.axhline(0.0, color="k", lw=0.6)
    _mean_line(ax, float(np.mean(np.abs(v))), f"mean |speed| = {np.mean(np.abs(v)):.2f} m/s")
    ax.set_ylabel("Piston sliding speed [m/s] (+ away from the head)")
    ax.set_xlabel(CRANK_LABEL)
    _crank_axis(ax, summary)
    _label_dead_centres(ax, summary)
    ax.legend(loc="best")
    return fig


def _loss(summary: Summary, component: str) -> float | None:
    value = (summary.get("power_loss_W") or {}).get(component)
    return None if value is None else float(value)


def _draw_skirt(series: Series, summary: Summary) -> Figure:
    fig, (ax_e, ax_f, ax_p) = _new_figure(3, 8.0)
    x = _x(series)
    ax_e.plot(x, _y(series, "skirt_e_top_um"), color="C0", lw=1.2, label="skirt top")
    ax_e.plot(x, _y(series, "skirt_e_bottom_um"), color="C1", lw=1.2, label="skirt bottom")
    ax_e.axhline(0.0, color="k", lw=0.6)
    ax_e.set_ylabel(f"Skirt eccentricity [{UM}] (+ thrust)")
    ax_e.legend(loc="best")
    ax_f.plot(x, _y(series, "skirt_friction_N"), color="C0", lw=1.2, label="skirt friction")
    ax_f.axhline(0.0, color="k", lw=0.6)
    ax_f.set_ylabel("Skirt friction force [N]")
    ax_f.legend(loc="best")
    _power_panel(ax_p, series, summary, "skirt", "skirt friction power", "Skirt friction")
    _crank_panels((ax_e, ax_f, ax_p), summary)
    return fig


def _power_panel(ax: Axes, series: Series, summary: Summary, component: str, label: str,
                 what: str) -> None:  # fmt: skip
    """The bottom panel of a component's figure: its friction power and cycle mean."""
    ax.plot(_x(series), _y(series, f"{component}_power_W"), color="C3", lw=1.2, label=label)
    loss = _loss(summary, component)
    if loss is not None:
        _mean_line(ax, loss, f"cycle mean = {loss:.1f} W")
    ax.set_ylabel(f"{what} power [W]")
    ax.legend(loc="best")


def _crank_panels(axes: tuple[Axes, ...], summary: Summary) -> None:
    """Panels over the crank angle: the dead centres on each, named on the top one."""
    for ax in axes:
        _crank_axis(ax, summary)
    _label_dead_centres(axes[0], summary)
    axes[-1].set_xlabel(CRANK_LABEL)


def _rings(series: Series) -> list[int]:
    return [i for i in range(1, 10) if f"ring{i}_friction_N" in series]


def _draw_rings(series: Series, summary: Summary) -> Figure:
    fig, (ax_h, ax_f, ax_p) = _new_figure(3, 8.0)
    x = _x(series)
    for i in _rings(series):
        if f"ring{i}_min_film_um" in series:
            ax_h.plot(
                x, _y(series, f"ring{i}_min_film_um"), color=f"C{i - 1}", lw=1.1, label=f"ring {i}"
            )
        ax_f.plot(
            x, _y(series, f"ring{i}_friction_N"), color=f"C{i - 1}", lw=1.1, label=f"ring {i}"
        )
    ax_h.set_ylabel(f"Ring minimum film [{UM}]")
    ax_h.set_ylim(bottom=0.0)
    ax_h.legend(loc="best")
    ax_f.axhline(0.0, color="k", lw=0.6)
    ax_f.set_ylabel("Ring friction force [N]")
    ax_f.legend(loc="best")
    _power_panel(ax_p, series, summary, "rings", "ring-pack power", "Ring-pack friction")
    _crank_panels((ax_h, ax_f, ax_p), summary)
    return fig


def _mains(series: Series) -> list[int]:
    return [j for j in range(1, 14) if f"main{j}_load_N" in series]


LEGEND_OUTSIDE: dict[str, Any] = {
    "loc": "upper left",
    "bbox_to_anchor": (1.01, 1.0),
    "borderaxespad": 0.0,
}
"""A legend to the right of its panel, off the data (constrained layout makes room)."""


def _draw_bearing_loads(series: Series, summary: Summary) -> Figure:
    fig, (ax_r, ax_m) = _new_figure(2, 6.5)
    x = _x(series)
    kn = 1e-3
    ax_r.plot(x, _y(series, "conrod_load_x_N", kn), color="C0", lw=1.1, label="x, across the rod")
    ax_r.plot(x, _y(series, "conrod_load_y_N", kn), color="C1", lw=1.1, label="y, along the rod")
    if "conrod_load_N" in series:
        ax_r.plot(x, _y(series, "conrod_load_N", kn), color="k", lw=1.3, label="magnitude")
    ax_r.axhline(0.0, color="k", lw=0.6)
    ax_r.set_ylabel("Con-rod bearing load [kN]")
    ax_r.legend(**LEGEND_OUTSIDE)
    for j in _mains(series):
        ax_m.plot(
            x,
            _y(series, f"main{j}_load_N", kn),
            color=f"C{(j - 1) % 10}",
            lw=1.0,
            label=f"main {j}",
        )
    ax_m.set_ylabel("Main bearing load [kN] (magnitude)")
    ax_m.set_ylim(bottom=0.0)
    ax_m.legend(**LEGEND_OUTSIDE)  # beside the panel: every main's peak stays visible
    for ax in (ax_r, ax_m):
        _crank_axis(ax, summary)
    _label_dead_centres(ax_r, summary)
    ax_m.set_xlabel(CRANK_LABEL)
    return fig


def orbit_xy(eccentricity: npt.ArrayLike, attitude_deg: npt.ArrayLike) -> np.ndarray:
    """Journal-centre position over the clearance, ``(eps cos psi, eps sin psi)``, shape (n, 2).

    ``psi`` is measured from the shell frame's +x towards +y (solver.bearings); for the
    big end that frame turns with the rod: x across it, y along it.
    """
    eps = np.asarray(eccentricity, dtype=float)
    psi = np.radians(np.asarray(attitude_deg, dtype=float))
    return np.column_stack([eps * np.cos(psi), eps * np.sin(psi)])


def _draw_orbit(series: Series, summary: Summary) -> Figure:
    from matplotlib.collections import LineCollection
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 6.0), layout="constrained")
    ax = fig.subplots()
    deg = _x(series)
    xy = orbit_xy(series["conrod_eccentricity"], series["conrod_attitude_deg"])
    closed = np.vstack([xy, xy[:1]])  # the orbit is periodic: close it
    segments = np.stack([closed[:-1], closed[1:]], axis=1)
    lines = LineCollection(
        list(segments), cmap="viridis", norm=Normalize(0.0, 720.0), linewidths=1.6
    )
    lines.set_array(deg)
    ax.add_collection(lines)
    circle = np.linspace(0.0, 2.0 * math.pi, 361)
    ax.plot(
        np.cos(circle), np.sin(circle), color="k", lw=1.0, label=f"clearance circle ({EPS} = 1)"
    )
    ax.plot([0.0], [0.0], marker="+", color="k", ms=8, lw=0)
    tdc = float((summary.get("geometry") or {}).get("tdc_deg", 0.0)) + 360.0
    k = int(np.argmin(np.abs(((deg - tdc + 360.0) % 720.0) - 360.0)))
    ax.plot(*xy[k], marker="o", color="C3", lw=0, label=f"firing TDC ({deg[k]:.0f} deg)")
    eps = np.asarray(series["conrod_eccentricity"], dtype=float)
    m = int(np.argmax(eps))
    ax.plot(
        *xy[m],
        marker="s",
        mfc="none",
        color="C1",
        lw=0,
        label=f"max eccentricity {eps[m]:.3f} at {deg[m]:.0f} deg",
    )
    ax.set_aspect("equal")
    ax.set_xlim(-1.1, 1.1)
    ax.set_ylim(-1.1, 1.1)
    ax.set_xlabel(f"{EPS} cos {PSI} [-] (rod frame: x across the rod)")
    ax.set_ylabel(f"{EPS} sin {PSI} [-] (rod frame: y along the rod)")
    ax.legend(loc="lower left")
    bar = fig.colorbar(lines, ax=ax, shrink=0.8)
    bar.set_label(CRANK_LABEL)
    bar.set_ticks(list(np.arange(0.0, 721.0, 90.0)))
    return fig


def _polar_panel(ax: Axes, x: np.ndarray, y: np.ndarray, deg: np.ndarray, label: str) -> Any:
    """The load vector's tip over the cycle in a bearing's frame, coloured by crank angle;
    the origin, the peak and the firing TDC marked."""
    from matplotlib.collections import LineCollection
    from matplotlib.colors import Normalize

    closed = np.column_stack([np.append(x, x[0]), np.append(y, y[0])])
    segments = np.stack([closed[:-1], closed[1:]], axis=1)
    lines = LineCollection(list(segments), cmap="viridis", norm=Normalize(0.0, 720.0), lw=1.4)
    lines.set_array(deg)
    ax.add_collection(lines)
    ax.plot([0.0], [0.0], marker="+", color="k", ms=9, lw=0)
    peak = int(np.argmax(np.hypot(x, y)))
    text = f"{label} peak {np.hypot(x[peak], y[peak]):.1f} kN at {deg[peak]:.0f} deg"
    ax.plot(x[peak], y[peak], marker="o", color="C3", lw=0, label=text)
    reach = float(np.max(np.hypot(x, y))) * 1.1 or 1.0
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.axvline(0.0, color="0.6", lw=0.6)
    return lines


def _draw_bearing_polar(series: Series, summary: Summary) -> Figure:
    """Polar load diagrams as ENGDYN shows them: the load vector in the bearing's frame."""
    from matplotlib.figure import Figure

    mains = [j for j in _mains(series) if f"main{j}_load_x_N" in series]
    fig = Figure(figsize=(11.0, 5.6), layout="constrained")
    ax_r, ax_m = fig.subplots(1, 2)
    deg, kn = _x(series), 1e-3
    lines = _polar_panel(ax_r, _y(series, "conrod_load_x_N", kn),
                         _y(series, "conrod_load_y_N", kn), deg, "con-rod")  # fmt: skip
    ax_r.set_title("Con-rod big-end bearing (frame turns with the rod)", fontsize=9)
    ax_r.set_xlabel("Load across the rod [kN]")
    ax_r.set_ylabel("Load along the rod [kN]")
    ax_r.legend(loc="lower left", fontsize=7)
    reach = 0.0
    for j in mains:
        x, y = _y(series, f"main{j}_load_x_N", kn), _y(series, f"main{j}_load_y_N", kn)
        ax_m.plot(np.append(x, x[0]), np.append(y, y[0]), lw=1.0, color=f"C{(j - 1) % 10}",
                  label=f"main {j} (peak {np.max(np.hypot(x, y)):.1f} kN)")  # fmt: skip
        reach = max(reach, float(np.max(np.hypot(x, y))))
    reach = reach * 1.1 or 1.0
    ax_m.plot([0.0], [0.0], marker="+", color="k", ms=9, lw=0)
    ax_m.set_xlim(-reach, reach)
    ax_m.set_ylim(-reach, reach)
    ax_m.set_aspect("equal")
    ax_m.set_title("Main bearings (block frame)", fontsize=9)
    ax_m.set_xlabel("Load towards the thrust side, x [kN]")
    ax_m.set_ylabel("Load up the cylinder axis, y [kN]")
    ax_m.legend(**LEGEND_OUTSIDE)
    bar = fig.colorbar(lines, ax=ax_r, shrink=0.7, location="bottom")
    bar.set_label(CRANK_LABEL)
    bar.set_ticks(list(np.arange(0.0, 721.0, 90.0)))
    return fig


def _draw_losses(series: Series, summary: Summary) -> Figure:
    power = {k: float(v) for k, v in (summary.get("power_loss_W") or {}).items()}
    fmep = {k: float(v) for k, v in (summary.get("fmep_kPa") or {}).items()}
    names = [k for k in power if k != "total"]
    fig, (ax,) = _new_figure(1, 4.5)
    labels = [*names, "total"] if "total" in power else names
    values = [power[k] for k in labels]
    colors = [f"C{i}" for i in range(len(names))] + (["0.4"] if "total" in power else [])
    bars = ax.bar(labels, values, color=colors)
    for bar, key in zip(bars, labels, strict=True):
        text = f"{power[key]:.1f} W"
        if key in fmep:
            text += f"\n{fmep[key]:.2f} kPa FMEP"
        ax.annotate(
            text,
            (bar.get_x() + bar.get_width() / 2, bar.get_height()),
            ha="center",
            va="bottom",
            fontsize=8,
            xytext=(0, 2),
            textcoords="offset points",
        )
    ax.set_ylim(0.0, max(values) * 1.2 if values and max(values) > 0 else 1.0)
    ax.set_ylabel("Cycle-mean friction power [W] (per cylinder)")
    ax.set_xlabel("Component")
    ax.grid(axis="x", visible=False)
    return fig


CASE_PLOTS: dict[str, CasePlot] = {
    "side-force": CasePlot("Piston side force", ("side_force_N",), None, _draw_side_force),
    "sliding-speed": CasePlot(
        "Piston sliding speed", ("piston_velocity_m_s",), None, _draw_sliding_speed
    ),
    "skirt": CasePlot(
        "Piston skirt: secondary motion and friction",
        ("skirt_e_top_um", "skirt_e_bottom_um", "skirt_friction_N", "skirt_power_W"),
        "skirt",
        _draw_skirt,
    ),
    "rings": CasePlot(
        "Ring pack: films and friction", ("ring1_friction_N", "rings_power_W"), "rings", _draw_rings
    ),
    "bearing-loads": CasePlot(
        "Bearing loads",
        ("conrod_load_x_N", "conrod_load_y_N", "main1_load_N"),
        None,
        _draw_bearing_loads,
    ),
    "bearing-polar": CasePlot(
        "Polar bearing-load diagrams",
        ("conrod_load_x_N", "conrod_load_y_N", "main1_load_x_N", "main1_load_y_N"),
        None,
        _draw_bearing_polar,
    ),
    "orbit": CasePlot(
        "Con-rod bearing: journal-centre orbit",
        ("conrod_eccentricity", "conrod_attitude_deg"),
        "bearings",
        _draw_orbit,
    ),
    "losses": CasePlot("Friction losses", (), None, _draw_losses),
}
"""Every case plot by its URL name."""


def case_plot_spec(name: str) -> CasePlot:
    try:
        return CASE_PLOTS[name]
    except KeyError:
        raise UnknownPlot(f"no case plot named {name!r}; plots: {', '.join(CASE_PLOTS)}") from None


def check_case_plot(name: str, series_names: Sequence[str] | None, summary: Summary) -> None:
    """Raise :class:`PlotUnavailable` (saying why) if the case cannot give plot ``name``.

    ``series_names`` None checks against the summary alone (its ``components``), cheap
    enough for the API process before the series are sent to a worker.
    """
    spec = case_plot_spec(name)
    solved = list(summary.get("components") or [])
    if spec.component is not None and spec.component not in solved:
        raise PlotUnavailable(
            f"the {name!r} plot needs the {spec.component} component and this case was "
            f"solved with components {solved}; submit it with options.components "
            f"including {spec.component!r}"
        )
    if name == "losses" and not summary.get("power_loss_W"):
        raise PlotUnavailable(
            f"the 'losses' plot needs at least one friction component and this case was "
            f"solved with components {solved}; submit it with options.components "
            "including 'skirt', 'rings' or 'bearings'"
        )
    if series_names is not None:
        missing = [n for n in ("crank_deg", *spec.needs) if n not in series_names]
        if missing:
            raise PlotUnavailable(
                f"the {name!r} plot needs the series {', '.join(missing)}, which this case "
                "does not have"
            )


def case_figure(
    name: str, series: Series, summary: Summary, *, caption: str | None = None
) -> Figure:
    """The matplotlib figure of case plot ``name`` (for tests and further styling)."""
    check_case_plot(name, list(series), summary)
    spec = CASE_PLOTS[name]
    with _style():
        fig = spec.draw(series, summary)
        _title(fig, spec.title, caption)
    return fig


def render_case_plot(
    name: str,
    series: Series,
    summary: Summary,
    fmt: str,
    *,
    caption: str | None = None,
    size: Size | None = None,
) -> bytes:
    """Case plot ``name`` as ``fmt`` ("svg" or "png") bytes.

    Raises :class:`UnknownPlot` for a name or format that does not exist and
    :class:`PlotUnavailable` when the case lacks the component the plot draws.
    """
    if fmt not in FORMATS:
        raise UnknownPlot(f"no plot format {fmt!r}; formats: {', '.join(FORMATS)}")
    return save(case_figure(name, series, summary, caption=caption), fmt, size)


def render_case_plot_json(
    name: str,
    series_json: bytes | str,
    summary: Summary,
    fmt: str,
    caption: str | None = None,
    size: Size | None = None,
) -> bytes:
    """:func:`render_case_plot` from the stored series JSON: the worker task, so that
    parsing a megabyte of JSON happens in the worker too, not in the event loop."""
    series = json.loads(series_json)
    return render_case_plot(name, series, summary, fmt, caption=caption, size=size)


# --------------------------------------------------------------------------- sweep plots


def _get(row: Mapping[str, Any], path: tuple[str, ...]) -> float | None:
    value: Any = row
    for key in path:
        if not isinstance(value, Mapping) or key not in value:
            return None
        value = value[key]
    if value is None:
        return None
    number = float(value)
    return number if math.isfinite(number) else None


@dataclass(frozen=True)
class Panel:
    path: tuple[str, ...]
    """Where the value sits in a row."""
    ylabel: str


@dataclass(frozen=True)
class SweepPlot:
    title: str
    panels: tuple[Panel, ...]
    """Drawn when any row has the value; at least one must be."""


SWEEP_PLOTS: dict[str, SweepPlot] = {
    "side-force": SweepPlot(
        "Mean side force against crank offset (paper Fig. 4)",
        (Panel(("side_force_mean_abs_N",), "Mean |side force| [N]"),),
    ),
    "skirt": SweepPlot(
        "Piston skirt friction loss against crank offset (paper Fig. 8)",
        (Panel(("power_loss_W", "skirt"), "Mean skirt friction power [W]"),),
    ),
    "rings": SweepPlot(
        "Ring-pack friction loss against crank offset (paper Fig. 7)",
        (Panel(("power_loss_W", "rings"), "Mean ring-pack friction power [W]"),),
    ),
    "bearings": SweepPlot(
        "Engine bearing friction against crank offset (paper Fig. 5)",
        (
            Panel(
                ("bearings_mean_friction_torque_Nm",),
                "Mean bearing friction torque [N m] (con-rod + mains)",
            ),
            Panel(("power_loss_W", "bearings"), "Mean bearing friction power [W] (per cylinder)"),
        ),
    ),
}
"""Every sweep plot by its name."""

_LINESTYLES = ("-", "--", "-.", ":")


def sweep_lines(
    rows: Sequence[Mapping[str, Any]], path: tuple[str, ...]
) -> dict[tuple[float, str], tuple[list[float], list[float]]]:
    """(speed, load) -> (offsets, values) sorted by offset; rows without the value skipped."""
    groups: dict[tuple[float, str], list[tuple[float, float]]] = {}
    for row in rows:
        value = _get(row, path)
        offset = _get(row, ("crank_offset_mm",))
        if value is None or offset is None:
            continue
        key = (float(row["speed_rpm"]), str(row.get("load_label", "")))
        groups.setdefault(key, []).append((offset, value))
    out = {}
    for key in sorted(groups):
        points = sorted(groups[key])
        out[key] = ([p[0] for p in points], [p[1] for p in points])
    return out


SweepLayout = Literal["panels", "overlay"]
SWEEP_LAYOUTS: tuple[str, ...] = ("panels", "overlay")


def sweep_figure(
    name: str,
    rows: Sequence[Mapping[str, Any]],
    *,
    caption: str | None = None,
    layout: str = "overlay",
    optimum: Sequence[Mapping[str, Any]] | None = None,
) -> Figure:
    """The matplotlib figure of sweep plot ``name``: ``overlay``, the paper's figure, one
    line per speed and load on one axis; ``panels``, one panel per operating point on
    its own scale, with the refined optimum (``optimum``, the sweep's) marked."""
    try:
        spec = SWEEP_PLOTS[name]
    except KeyError:
        raise UnknownPlot(
            f"no sweep plot named {name!r}; plots: {', '.join(SWEEP_PLOTS)}"
        ) from None
    if layout not in SWEEP_LAYOUTS:
        raise UnknownPlot(f"no sweep plot layout {layout!r}; layouts: {', '.join(SWEEP_LAYOUTS)}")
    drawn = [(p, sweep_lines(rows, p.path)) for p in spec.panels]
    drawn = [(p, lines) for p, lines in drawn if lines]
    if not drawn:
        wanted = " or ".join(".".join(p.path) for p in spec.panels)
        raise PlotUnavailable(
            f"the {name!r} sweep plot needs {wanted} in the rows and no row has it "
            "(was the component solved?)"
        )
    if layout == "panels":
        return _panels_figure(spec, *drawn[0], optimum or [], caption)
    keys = sorted({k for _, lines in drawn for k in lines})
    speeds = sorted({k[0] for k in keys})
    loads = sorted({k[1] for k in keys})
    with _style():
        fig, axes = _new_figure(len(drawn), 4.2 if len(drawn) == 1 else 7.0)
        for ax, (panel, lines) in zip(axes, drawn, strict=True):
            for (speed, load), (offsets, values) in lines.items():
                label = f"{speed:g} rpm" + (f", {load} load" if len(loads) > 1 else "")
                ax.plot(
                    offsets,
                    values,
                    marker="o",
                    ms=4,
                    lw=1.3,
                    color=f"C{speeds.index(speed) % 10}",
                    ls=_LINESTYLES[loads.index(load) % len(_LINESTYLES)],
                    label=label,
                )
            ax.set_ylabel(panel.ylabel)
            ax.legend(loc="best", ncols=2 if len(lines) > 4 else 1)
        axes[-1].set_xlabel(OFFSET_LABEL)
        load_note = f"{loads[0]} load" if len(loads) == 1 and loads[0] else None
        parts = [p for p in (load_note, caption) if p]
        _title(fig, spec.title, ", ".join(parts) if parts else None)
    return fig


def _panels_figure(
    spec: SweepPlot,
    panel: Panel,
    lines: dict[tuple[float, str], tuple[list[float], list[float]]],
    optimum: Sequence[Mapping[str, Any]],
    caption: str | None,
) -> Figure:
    """One panel per operating point, each on its own scale; the refined optimum of each
    as a star where it is the plotted loss, else as a dotted line at its offset."""
    from matplotlib.figure import Figure

    keys = list(lines)
    cols = 1 if len(keys) == 1 else 2
    nrows = math.ceil(len(keys) / cols)
    with _style():
        fig = Figure(figsize=(4.4 * cols + 0.6, 2.7 * nrows + 0.9), layout="constrained")
        grid = fig.subplots(nrows, cols, squeeze=False, sharex=True)
        for ax, key in zip(grid.flat, keys, strict=False):
            speed, load = key
            offsets, values = lines[key]
            ax.plot(offsets, values, marker="o", ms=4, lw=1.3, color="C0", label="grid cells")
            ax.set_title(f"{speed:g} rpm, {load} load" if load else f"{speed:g} rpm", fontsize=9)
            for opt in optimum:
                if float(opt.get("speed_rpm", -1)) != speed or opt.get("load_label") != load:
                    continue
                x = float(opt["crank_offset_mm"])
                if panel.path == ("power_loss_W", str(opt.get("objective"))):
                    ax.plot([x], [float(opt["loss_W"])], marker="*", ms=13, color="C3", lw=0,
                            label=f"refined optimum {x:.1f} mm")  # fmt: skip
                else:
                    what = f"refined {opt.get('objective')} optimum {x:.1f} mm"
                    ax.axvline(x, color="C3", ls=":", lw=1.2, label=what)
            ax.legend(loc="best", fontsize=7)
        for ax in list(grid.flat)[len(keys) :]:
            ax.set_visible(False)
        fig.supxlabel(OFFSET_LABEL, fontsize=9)
        fig.supylabel(panel.ylabel, fontsize=9)
        _title(fig, spec.title, caption)
    return fig


def render_sweep_plot(
    name: str,
    rows: Sequence[Mapping[str, Any]],
    fmt: str,
    *,
    caption: str | None = None,
    layout: str = "overlay",
    optimum: Sequence[Mapping[str, Any]] | None = None,
    size: Size | None = None,
) -> bytes:
    """Sweep plot ``name`` (``side-force``, ``skirt``, ``rings``, ``bearings``) as bytes.

    ``rows`` are the sweep's rows: ``speed_rpm``, ``load_label``, ``crank_offset_mm``,
    ``power_loss_W`` {skirt, rings, bearings, total}, ``side_force_mean_abs_N``,
    optionally ``bearings_mean_friction_torque_Nm``; one line per speed and load.
    """
    if fmt not in FORMATS:
        raise UnknownPlot(f"no plot format {fmt!r}; formats: {', '.join(FORMATS)}")
    fig = sweep_figure(name, rows, caption=caption, layout=layout, optimum=optimum)
    return save(fig, fmt, size)
