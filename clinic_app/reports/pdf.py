"""The progress report as a PDF (reportlab platypus), from a ReportData.

Pages: cover (with the record's notes), summary (its layout by how much history there is,
reports.sections), reading guide, trend charts (only where a measure has a trend), sessions,
skeleton snapshots, methods and data quality. Typography in reports.layout. Page numbers "Page x of y"
are drawn after layout by a two-pass canvas. The file is written to a temporary name beside
the target and renamed into place, so a failure never leaves a half-written report.
"""

from __future__ import annotations

import os
from pathlib import Path

from clinic_app.domain.errors import ReportError
from clinic_app.io.atomic import atomic_path
from clinic_app.metrics.catalogue import REPORT_KEYS, measure_def
from clinic_app.reports import i18n, sections
from clinic_app.reports.layout import (  # noqa: F401 - fmt, fmt_date: the report's number format
    FONT,
    esc,
    fmt,
    fmt_date,
    register_fonts,
    styles,
)
from clinic_app.reports.model import PAPER_SIZES, ReportData

#: The footer starts where the text frame does (the 1.8 cm margin of write_report_pdf).
FOOTER_X = 1.8 * 72 / 2.54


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
                self.drawString(FOOTER_X, 24, footer)  # aligned with the text frame
                self.drawRightString(width - FOOTER_X, 24, i18n.text(lang, "page",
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
        lo, hi = (fmt(lang, a, "s") for a in data.age_range_years)
        age = t("age_one", age=lo) if lo == hi else t("age_range", low=lo, high=hi)
    if len(data.sessions) == 1:
        period = t("period_one", first=fmt_date(data.first_day))
    else:
        period = t("period_value", n=len(data.sessions), first=fmt_date(data.first_day),
                   last=fmt_date(data.last_day))
    rows = [
        (t("child"), data.child_code),
        (t("age"), age),
        (t("therapists"), ", ".join(data.therapist_codes) or t("not_recorded")),
        (t("period"), period),
        (t("generated"), fmt_date(data.generated_on)),
    ]
    out = [Spacer(1, 60), Paragraph(esc(t("title")), st["title"])]
    for label, value in rows:
        out.append(Paragraph(f"<b>{esc(label)}:</b> {esc(value)}", st["cover"]))
    out += [Spacer(1, 18), Paragraph(f"<b>{esc(t('notes'))}</b>", st["h2"])]
    notes = data.notes.strip() or t("no_notes")
    for para in notes.split("\n"):
        out.append(Paragraph(esc(para) or "&nbsp;", st["body"]))
    out += [Spacer(1, 24), Paragraph(esc(t("confidential")), st["small"])]
    return out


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
    if sections.layout_kind(data) != "many":
        return []  # one or two sessions: the summary's table, no one-dot charts
    cells = []
    col_w = width / 2
    for group in chart_groups():
        series = [(k, i18n.series_label(lang, k) if len(group) > 1 else "", data.progress[k])
                  for k in group if k in data.progress]
        if not any(p.reportable_trend is not None for _k, _l, p in series):
            continue  # no trend to show: the summary says why
        d = measure_def(group[0])
        png = progress_chart(series, i18n.group_label(lang, group), d.unit, lang,
                             bounds=d.bounds)
        cells.append(Image(io.BytesIO(png), width=col_w - 6, height=(col_w - 6) * 2.5 / 3.4))
    rows = [cells[i: i + 2] + [""] * (2 - len(cells[i: i + 2])) for i in range(0, len(cells), 2)]
    out = [Paragraph(esc(i18n.text(lang, "charts")), st["h1"]),
           Paragraph(esc(i18n.text(lang, "charts_intro")), st["small"])]
    out.append(Table(rows, colWidths=[col_w, col_w]) if rows else
               Paragraph(esc(i18n.text(lang, "charts_none")), st["small"]))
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
    names = {role: i18n.text(lang, f"whom_{role}") for role in ("child", "therapist")}
    png = snapshot_figure(data.snapshots, captions, role_names=names, lang=lang)
    angle: list = []
    if data.angle_traces:
        from clinic_app.reports.charts import angle_chart

        intro = "angle_intro_two" if data.first_angle_traces else "angle_intro"
        angle = [Paragraph(esc(i18n.text(lang, "angle_heading")), st["h2"]),
                 Paragraph(esc(i18n.text(lang, intro)), st["small"])]
        if data.first_angle_traces:  # two sessions: the first and the latest side by side
            from reportlab.platypus import Table

            cells = []
            for traces, day in ((data.first_angle_traces, data.first_day),
                                (data.angle_traces, data.last_day)):
                title = f"{i18n.text(lang, 'angle_title')}, {fmt_date(day)}"
                chart = angle_chart(traces, title, lang, names, width_in=3.4, height_in=2.2)
                cells.append(Image(io.BytesIO(chart), width=width / 2 - 4,
                                   height=(width / 2 - 4) * 2.2 / 3.4))
            angle.append(Table([cells], colWidths=[width / 2, width / 2]))
        else:
            chart = angle_chart(data.angle_traces, i18n.text(lang, "angle_title"), lang, names)
            angle.append(Image(io.BytesIO(chart), width=width, height=width * 2.2 / 7.0))
    return [Paragraph(esc(i18n.text(lang, "snapshots")), st["h1"]),
            Paragraph(esc(i18n.text(lang, "snapshots_intro") + f" ({fmt_date(data.snapshots[0].day)})"),
                      st["small"]),
            Image(io.BytesIO(png), width=width, height=width * 3.6 / 7.0), *_meshes(data, st, width),
            *angle]


def _meshes(data: ReportData, st, width: float) -> list:
    """The snapshots' frames as body meshes, where they were rendered (crmh runs)."""
    import io

    from reportlab.lib.utils import ImageReader
    from reportlab.platypus import Image, Paragraph

    if not data.mesh_snapshots_png:
        return []
    w, h = ImageReader(io.BytesIO(data.mesh_snapshots_png)).getSize()
    return [Paragraph(esc(i18n.text(data.lang, "mesh_snapshots_intro")), st["small"]),
            Image(io.BytesIO(data.mesh_snapshots_png), width=width, height=width * h / w)]


def write_report_pdf(data: ReportData, path: str | os.PathLike[str]) -> Path:
    """Draw the report into `path` (whole, or nothing: temp file + rename). Returns the path."""
    from reportlab.lib.pagesizes import A4, LETTER
    from reportlab.lib.units import cm
    from reportlab.platypus import PageBreak, SimpleDocTemplate

    if not data.sessions:
        raise ReportError("There is nothing to report for {child_code}: no processed session "
                          "in the chosen period.",
                          child_code=data.child_code)
    if data.paper not in PAPER_SIZES:
        raise ReportError("The paper size must be a4 or letter, not {paper!r}.", paper=data.paper)
    i18n.check_lang(data.lang)
    target = Path(path).expanduser()
    if not target.parent.is_dir():
        raise ReportError("The folder {parent} does not exist; choose where to save the report.",
                          parent=target.parent)
    register_fonts()
    st = styles()
    pagesize = A4 if data.paper == "a4" else LETTER
    margin = 1.8 * cm
    width = pagesize[0] - 2 * margin
    story = [*_cover(data, st), PageBreak(), *sections.summary(data, st, width), PageBreak(),
             *sections.reading_guide(data, st)]
    charts = _charts(data, st, width)
    if charts:
        story += [PageBreak(), *charts]
    story += [PageBreak(), *sections.sessions(data, st, width)]
    snaps = _snapshots(data, st, width)
    if snaps:
        story += [PageBreak(), *snaps]
    story += [PageBreak(), *sections.methods(data, st, width)]
    with atomic_path(target) as tmp:
        doc = SimpleDocTemplate(
            str(tmp), pagesize=pagesize, leftMargin=margin, rightMargin=margin, topMargin=margin,
            bottomMargin=margin, title=f"{i18n.text(data.lang, 'title')} - {data.child_code}",
            author="clinic_app", subject=data.child_code)
        footer = f"{data.child_code} - {i18n.text(data.lang, 'title')}"
        doc.build(story, canvasmaker=_numbered_canvas(data.lang, footer))
    return target
