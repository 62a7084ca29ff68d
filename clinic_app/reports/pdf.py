"""The progress report as a PDF (reportlab platypus), from a ReportData.

Fonts: DejaVu Sans from matplotlib's own mpl-data (it ships with a dependency), embedded in the
PDF, so accents of Portuguese and the degree sign print everywhere. Page numbers "Page x of y"
are drawn after layout by a two-pass canvas. The file is written to a temporary name beside
the target and renamed into place, so a failure never leaves a half-written report.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from clinic_app.domain.errors import ReportError
from clinic_app.io.atomic import atomic_path
from clinic_app.metrics.catalogue import REPORT_KEYS, measure_def
from clinic_app.reports import i18n
from clinic_app.reports.model import PAPER_SIZES, ReportData

FONT, FONT_BOLD = "DejaVuSans", "DejaVuSans-Bold"
_DECIMALS = {"deg": 1, "%": 1, "m": 2, "m/s": 2, "s": 1, "": 2}


def register_fonts() -> None:
    """Register DejaVu Sans (regular, bold) from matplotlib's bundled fonts, once."""
    from matplotlib import get_data_path
    from reportlab.pdfbase import pdfmetrics
    from reportlab.pdfbase.ttfonts import TTFont

    if FONT in pdfmetrics.getRegisteredFontNames():
        return
    ttf = Path(get_data_path()) / "fonts" / "ttf"
    try:
        pdfmetrics.registerFont(TTFont(FONT, str(ttf / "DejaVuSans.ttf")))
        pdfmetrics.registerFont(TTFont(FONT_BOLD, str(ttf / "DejaVuSans-Bold.ttf")))
    except Exception as exc:  # noqa: BLE001 - a broken installation, named for support
        raise ReportError("The report fonts (DejaVu Sans, shipped with matplotlib) cannot be "
                          "read; reinstall the application.", details=str(exc)) from exc
    from reportlab.lib.fonts import addMapping

    addMapping(FONT, 0, 0, FONT)
    addMapping(FONT, 1, 0, FONT_BOLD)


def fmt(lang: str, value: float | None, unit: str = "") -> str:
    """A measure's value as the report prints it (decimal comma in Portuguese; "–" if none)."""
    if value is None or not math.isfinite(value):
        return "–"
    s = f"{value:.{_DECIMALS.get(unit, 2)}f}"
    if s.startswith("-") and float(s) == 0.0:
        s = s[1:]  # no "-0.0"
    return s.replace(".", ",") if lang == "pt" else s


def fmt_date(day) -> str:
    return day.isoformat()


def _styles():
    from reportlab.lib.styles import ParagraphStyle, getSampleStyleSheet

    base = getSampleStyleSheet()
    body = ParagraphStyle("body", parent=base["BodyText"], fontName=FONT, fontSize=9, leading=12)
    return {
        "title": ParagraphStyle("title", parent=base["Title"], fontName=FONT_BOLD, fontSize=20,
                                leading=26, spaceAfter=18),
        "h1": ParagraphStyle("h1", parent=base["Heading1"], fontName=FONT_BOLD, fontSize=14,
                             leading=18, spaceAfter=8),
        "h2": ParagraphStyle("h2", parent=base["Heading2"], fontName=FONT_BOLD, fontSize=10.5,
                             leading=14, spaceBefore=8, spaceAfter=4),
        "body": body,
        "small": ParagraphStyle("small", parent=body, fontSize=7.5, leading=9.5),
        "cell": ParagraphStyle("cell", parent=body, fontSize=7.2, leading=8.8),
        "cover": ParagraphStyle("cover", parent=body, fontSize=11, leading=16),
    }


def _esc(s: str) -> str:
    return s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def _table(rows, widths, header: bool = True, font_size: float = 7.2):
    from reportlab.lib import colors
    from reportlab.platypus import Table, TableStyle

    t = Table(rows, colWidths=widths, repeatRows=1 if header else 0)
    style = [
        ("FONTNAME", (0, 0), (-1, -1), FONT),
        ("FONTSIZE", (0, 0), (-1, -1), font_size),
        ("LEADING", (0, 0), (-1, -1), font_size + 1.6),
        ("VALIGN", (0, 0), (-1, -1), "MIDDLE"),
        ("LINEBELOW", (0, 0), (-1, 0), 0.6, colors.black),
        ("ROWBACKGROUNDS", (0, 1), (-1, -1), [colors.white, colors.HexColor("#f2f4f7")]),
        ("TOPPADDING", (0, 0), (-1, -1), 1.5),
        ("BOTTOMPADDING", (0, 0), (-1, -1), 1.5),
    ]
    if header:
        style.append(("FONTNAME", (0, 0), (-1, 0), FONT_BOLD))
    t.setStyle(TableStyle(style))
    return t


def _numbered_canvas(lang: str, footer: str):
    from reportlab.pdfgen import canvas

    class NumberedCanvas(canvas.Canvas):
        """Keeps every page until save, then stamps "Page x of y" on each."""

        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self._pages: list[dict] = []

        def showPage(self):  # noqa: N802 - reportlab's name
            self._pages.append(dict(self.__dict__))
            self._startPage()

        def save(self):
            total = len(self._pages)
            for state in self._pages:
                self.__dict__.update(state)
                width, _ = self._pagesize
                self.setFont(FONT, 7)
                self.drawString(40, 24, footer)
                self.drawRightString(width - 40, 24, i18n.text(lang, "page",
                                                               page=self._pageNumber, total=total))
                super().showPage()
            super().save()

    return NumberedCanvas


def _cover(data: ReportData, st) -> list:
    from reportlab.platypus import Paragraph, Spacer

    lang = data.lang
    t = lambda key, **kw: i18n.text(lang, key, **kw)  # noqa: E731
    if data.age_range_years is None:
        age = t("age_unknown")
    else:
        lo, hi = data.age_range_years
        age = t("age_range", low=fmt(lang, lo, "s"), high=fmt(lang, hi, "s"))
    rows = [
        (t("child"), data.child_code),
        (t("age"), age),
        (t("therapists"), ", ".join(data.therapist_codes) or t("not_recorded")),
        (t("period"), t("period_value", n=len(data.sessions), first=fmt_date(data.first_day),
                        last=fmt_date(data.last_day))),
        (t("generated"), fmt_date(data.generated_on)),
    ]
    out = [Spacer(1, 60), Paragraph(_esc(t("title")), st["title"])]
    for label, value in rows:
        out.append(Paragraph(f"<b>{_esc(label)}:</b> {_esc(value)}", st["cover"]))
    out += [Spacer(1, 18), Paragraph(f"<b>{_esc(t('notes'))}</b>", st["h2"])]
    notes = data.notes.strip() or t("no_notes")
    for para in notes.split("\n"):
        out.append(Paragraph(_esc(para) or "&nbsp;", st["body"]))
    out += [Spacer(1, 24), Paragraph(_esc(t("confidential")), st["small"])]
    return out


def _summary(data: ReportData, st, width: float) -> list:
    from reportlab.platypus import Paragraph

    lang = data.lang
    t = lambda key, **kw: i18n.text(lang, key, **kw)  # noqa: E731
    rows = [[t("measure"), t("unit"), t("first"), t("last"), t("trend"), t("n_sessions")]]
    for key in REPORT_KEYS:
        unit = measure_def(key).unit
        prog = data.progress.get(key)
        first = prog.first.value if prog and prog.first else None
        last = prog.last.value if prog and prog.last else None
        trend = prog.trend if prog else None
        if trend is None:
            trend_s, n = t("no_trend"), 0
        else:
            trend_s = fmt(lang, trend.slope_per_month, unit)
            if math.isfinite(trend.ci_low):
                trend_s += f" ({fmt(lang, trend.ci_low, unit)}; {fmt(lang, trend.ci_high, unit)})"
                trend_s += " *" if trend.significant else ""
            n = trend.n
        rows.append([Paragraph(_esc(i18n.measure_label(lang, key)), st["cell"]),
                     i18n.unit_symbol(unit), fmt(lang, first, unit), fmt(lang, last, unit),
                     trend_s, str(n)])
    w = width
    return [Paragraph(_esc(t("summary")), st["h1"]), Paragraph(_esc(t("summary_intro")),
                                                               st["small"]),
            _table(rows, [0.34 * w, 0.09 * w, 0.1 * w, 0.1 * w, 0.3 * w, 0.07 * w])]


def chart_groups() -> list[list[str]]:
    """REPORT_KEYS grouped for charts: a measure's left and right sides share one chart, and
    so do the three coverages."""
    groups: list[list[str]] = []
    seen: set[str] = set()
    for key in REPORT_KEYS:
        if key in seen:
            continue
        if ".left_" in key and key.replace(".left_", ".right_") in REPORT_KEYS:
            group = [key, key.replace(".left_", ".right_")]
        elif key.startswith("coverage_"):
            group = [k for k in REPORT_KEYS if k.startswith("coverage_")]
        else:
            group = [key]
        seen.update(group)
        groups.append(group)
    return groups


def _charts(data: ReportData, st, width: float) -> list:
    import io

    from reportlab.platypus import Image, Paragraph, Table

    from clinic_app.reports.charts import progress_chart

    lang = data.lang
    cells = []
    col_w = width / 2
    for group in chart_groups():
        series = [(i18n.series_label(lang, k) if len(group) > 1 else "", data.progress[k])
                  for k in group if k in data.progress]
        if not series:
            continue
        png = progress_chart(series, i18n.group_label(lang, group), measure_def(group[0]).unit,
                             lang)
        cells.append(Image(io.BytesIO(png), width=col_w - 6, height=(col_w - 6) * 2.2 / 3.4))
    rows = [cells[i: i + 2] + [""] * (2 - len(cells[i: i + 2])) for i in range(0, len(cells), 2)]
    out = [Paragraph(_esc(i18n.text(lang, "charts")), st["h1"]),
           Paragraph(_esc(i18n.text(lang, "charts_intro")), st["small"])]
    if rows:
        out.append(Table(rows, colWidths=[col_w, col_w]))
    return out


def _sessions(data: ReportData, st, width: float) -> list:
    from reportlab.platypus import CondPageBreak, Paragraph

    lang = data.lang
    t = lambda key, **kw: i18n.text(lang, key, **kw)  # noqa: E731
    out = [Paragraph(_esc(t("sessions")), st["h1"])]
    for s in data.sessions:
        minutes, secs = divmod(int(round(s.duration_s)), 60)
        height = f"{fmt(lang, s.child_height_m, 'm')} m" if s.child_height_m else t("not_recorded")
        flags = ", ".join(i18n.flag_label(lang, f) for f in s.flags) or t("none")
        out.append(CondPageBreak(140))
        out.append(Paragraph(_esc(t("session_heading", day=fmt_date(s.day),
                                    recording=s.recording_id)), st["h2"]))
        out.append(Paragraph(_esc(t("session_meta", therapist=s.therapist_code or
                                    t("not_recorded"), activity=s.activity or "–",
                                    duration=f"{minutes}:{secs:02d}", height=height,
                                    segments=s.imitation_segments)
                                  + f" {t('flags')}: {flags}."), st["small"]))
        pairs = [(i18n.measure_label(lang, k), s.values.get(k), measure_def(k).unit)
                 for k in REPORT_KEYS]
        half = (len(pairs) + 1) // 2
        rows = [[t("measure"), t("value"), t("measure"), t("value")]]
        for i in range(half):
            row = []
            for label, value, unit in (pairs[i], pairs[i + half] if i + half < len(pairs)
                                       else ("", None, "")):
                row += [Paragraph(_esc(label), st["cell"]),
                        (fmt(lang, value, unit) + f" {i18n.unit_symbol(unit)}") if label else ""]
            rows.append(row)
        out.append(_table(rows, [0.34 * width, 0.16 * width, 0.34 * width, 0.16 * width]))
    return out


def _snapshots(data: ReportData, st, width: float) -> list:
    import io

    from reportlab.platypus import Image, Paragraph

    from clinic_app.reports.snapshots import caption_time, snapshot_figure

    if not data.snapshots:
        return []
    lang = data.lang
    captions = [i18n.text(lang, "snapshot_caption", frame=s.frame, time=caption_time(s.time_s))
                for s in data.snapshots]
    png = snapshot_figure(data.snapshots, captions)
    return [Paragraph(_esc(i18n.text(lang, "snapshots")), st["h1"]),
            Paragraph(_esc(i18n.text(lang, "snapshots_intro") + f" ({fmt_date(data.snapshots[0].day)})"),
                      st["small"]),
            Image(io.BytesIO(png), width=width, height=width * 2.6 / 7.0)]


def _camera_lines(data: ReportData) -> list[str]:
    """Where each recording's camera model came from, in plain words (one line per kind)."""
    import math

    groups: dict[tuple[str, float], list[int]] = {}
    for s in data.sessions:
        if s.camera_source:
            unc = round(s.camera_uncertainty, 3) if math.isfinite(s.camera_uncertainty) else math.nan
            groups.setdefault((s.camera_source, unc), []).append(s.recording_id)
    lines = []
    for (source, unc), ids in groups.items():
        pct = f"{100 * unc:.0f}" if math.isfinite(unc) else "?"
        m = f"{3 * unc:.2f}" if math.isfinite(unc) else "?"
        try:
            what = i18n.text(data.lang, f"camera_{source}", pct=pct, m=m)
        except KeyError:  # a source this version does not describe
            continue
        lines.append(i18n.text(data.lang, "camera_line", ids=", ".join(map(str, ids)), what=what))
    return lines


def _methods(data: ReportData, st, width: float) -> list:
    from reportlab.platypus import Paragraph

    lang = data.lang
    t = lambda key, **kw: i18n.text(lang, key, **kw)  # noqa: E731
    rows = [[t("date"), "#", t("backend"), t("placement"), t("focal_model"),
             t("coverage_child"), t("coverage_therapist"), t("coverage_both"), t("confidence"),
             t("flags")]]
    for s in data.sessions:
        rows.append([
            fmt_date(s.day), str(s.recording_id),
            Paragraph(_esc(f"{s.backend} {s.backend_version}".strip()), st["cell"]),
            s.placement, Paragraph(_esc(s.focal_model), st["cell"]),
            fmt(lang, s.coverage_child, "%"), fmt(lang, s.coverage_therapist, "%"),
            fmt(lang, s.coverage_both, "%"), fmt(lang, s.median_confidence, ""),
            Paragraph(_esc(", ".join(i18n.flag_label(lang, f) for f in s.flags) or t("none")),
                      st["cell"]),
        ])
    w = width
    out = [Paragraph(_esc(t("methods")), st["h1"]), Paragraph(_esc(t("methods_text")), st["small"]),
           _table(rows, [0.11 * w, 0.04 * w, 0.12 * w, 0.1 * w, 0.19 * w, 0.08 * w, 0.1 * w,
                         0.07 * w, 0.06 * w, 0.13 * w], font_size=6.8)]
    out += [Paragraph(_esc(line), st["small"]) for line in _camera_lines(data)]
    if data.unprocessed_days:
        days = ", ".join(fmt_date(d) for d in data.unprocessed_days)
        out.append(Paragraph(_esc(t("unprocessed", days=days)), st["small"]))
    return out


def write_report_pdf(data: ReportData, path: str | os.PathLike[str]) -> Path:
    """Draw the report into `path` (whole, or nothing: temp file + rename). Returns the path."""
    from reportlab.lib.pagesizes import A4, LETTER
    from reportlab.lib.units import cm
    from reportlab.platypus import PageBreak, SimpleDocTemplate

    if not data.sessions:
        raise ReportError(f"There is nothing to report for {data.child_code}: no processed "
                          "session in the chosen period.")
    if data.paper not in PAPER_SIZES:
        raise ReportError(f"The paper size must be a4 or letter, not {data.paper!r}.")
    i18n.check_lang(data.lang)
    target = Path(path).expanduser()
    if not target.parent.is_dir():
        raise ReportError(f"The folder {target.parent} does not exist; choose where to save the "
                          "report.")
    register_fonts()
    st = _styles()
    pagesize = A4 if data.paper == "a4" else LETTER
    margin = 1.8 * cm
    width = pagesize[0] - 2 * margin
    story = [*_cover(data, st), PageBreak(), *_summary(data, st, width), PageBreak(),
             *_charts(data, st, width), PageBreak(), *_sessions(data, st, width)]
    snaps = _snapshots(data, st, width)
    if snaps:
        story += [PageBreak(), *snaps]
    story += [PageBreak(), *_methods(data, st, width)]
    with atomic_path(target) as tmp:
        doc = SimpleDocTemplate(
            str(tmp), pagesize=pagesize, leftMargin=margin, rightMargin=margin, topMargin=margin,
            bottomMargin=margin, title=f"{i18n.text(data.lang, 'title')} - {data.child_code}",
            author="clinic_app", subject=data.child_code)
        footer = f"{data.child_code} - {i18n.text(data.lang, 'title')}"
        doc.build(story, canvasmaker=_numbered_canvas(data.lang, footer))
    return target
