"""Charts of a measure across sessions (matplotlib, Agg backend, PNG bytes for the PDF).

Figures are made with matplotlib.figure.Figure and an Agg canvas directly, never pyplot, so
nothing depends on a display or on global pyplot state (safe off the GUI thread).
"""

from __future__ import annotations

import datetime as dt
import io
import math

from clinic_app.metrics.progress import MeasureProgress
from clinic_app.reports import i18n

POOR_COLOUR = "#c0392b"
#: Enough for print at the size the PDF places the charts (about 8.5 cm wide).
DPI = 130


def _figure(width_in: float, height_in: float):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width_in, height_in), dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


def png_bytes(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=fig.dpi)
    return buf.getvalue()


SERIES_STYLES = (("#1f5fa8", "o"), ("#16a085", "s"), ("#8e44ad", "^"))


def progress_chart(series: list[tuple[str, MeasureProgress]], title: str, unit: str, lang: str,
                   width_in: float = 3.4, height_in: float = 2.2) -> bytes:
    """One measure (or its left and right sides) over the sessions.

    Good sessions are filled markers, flagged ones hollow red; each series has its trend line
    and the shaded 95 % band of the fitted mean.
    """
    import matplotlib.dates as mdates
    import numpy as np

    fig = _figure(width_in, height_in)
    ax = fig.add_axes((0.17, 0.2, 0.78, 0.66))
    values: list[float] = []
    poor_labelled = False
    for k, (label, progress) in enumerate(series):
        colour, marker = SERIES_STYLES[k % len(SERIES_STYLES)]
        good = [p for p in progress.points if not p.poor_quality and math.isfinite(p.value)]
        poor = [p for p in progress.points if p.poor_quality and math.isfinite(p.value)]
        values += [p.value for p in good + poor]
        if good:
            ax.plot([p.day for p in good], [p.value for p in good], marker, color=colour,
                    markersize=3.5, linestyle="none", label=label or i18n.text(lang, "chart_good"))
        if poor:
            ax.plot([p.day for p in poor], [p.value for p in poor], marker,
                    markerfacecolor="none", markeredgecolor=POOR_COLOUR, markersize=4.5,
                    linestyle="none",
                    label=None if poor_labelled else i18n.text(lang, "chart_poor"))
            poor_labelled = True
        trend = progress.trend
        if trend is not None and progress.points:
            first, last = progress.points[0].day, progress.points[-1].day
            grid = [first + dt.timedelta(days=float(d))
                    for d in np.linspace(0, max((last - first).days, 1), 12)]
            fit = np.array([trend.value_on(d) for d in grid])
            ax.plot(grid, fit, "-", color=colour, linewidth=0.9, alpha=0.8)
            half = np.array([trend.band_half_width(d) for d in grid])
            if np.all(np.isfinite(half)):
                ax.fill_between(grid, fit - half, fit + half, color=colour, alpha=0.12,
                                linewidth=0)
    if values:
        lo, hi = min(values), max(values)
        if hi - lo < 1e-3 * max(1.0, abs(hi)):  # a constant: centre it, no 1e-6 tick labels
            ax.set_ylim(lo - max(1.0, abs(lo) * 0.1), hi + max(1.0, abs(hi) * 0.1))
    ax.set_title(title, fontsize=7.5)
    if not values:
        # Nothing measured yet (e.g. the child was not reconstructed): say so rather than
        # draw empty axes dated 1970.
        ax.set_xticks([])
        ax.set_yticks([])
        ax.text(0.5, 0.5, i18n.text(lang, "chart_empty"), transform=ax.transAxes,
                ha="center", va="center", fontsize=7, color="#666666")
        return png_bytes(fig)
    ax.ticklabel_format(axis="y", style="plain", useOffset=False)
    ax.set_ylabel(i18n.unit_symbol(unit), fontsize=7)
    ax.tick_params(labelsize=6)
    locator = mdates.AutoDateLocator(minticks=3, maxticks=6)
    ax.xaxis.set_major_locator(locator)
    ax.xaxis.set_major_formatter(mdates.ConciseDateFormatter(locator))
    ax.grid(True, linewidth=0.3, alpha=0.5)
    if values:
        ax.legend(fontsize=5.5, loc="best", frameon=False)
    return png_bytes(fig)
