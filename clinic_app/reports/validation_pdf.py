"""The validation PDF: the paper's accuracy table (per placement and depth range) and its depth
figure (the pelvis's depth over time against the reference), written whole or not at all."""

from __future__ import annotations

import io
import math
import os
from pathlib import Path
from typing import Any

from clinic_app.domain.errors import ReportError
from clinic_app.io.atomic import atomic_path


def _m(value: float | None) -> str:
    return "-" if value is None or not math.isfinite(value) else f"{value:.3f}"


def _depth_png(report: Any) -> bytes:
    from clinic_app.reports.charts import _figure

    fig = _figure(6.5, 2.6)
    ax = fig.add_subplot(1, 1, 1)
    t = report.times_s
    if math.isfinite(float(sum(report.reference_depth_m))):
        ax.plot(t, report.reference_depth_m, color="black", lw=2, label="reference")
    for p in report.placements:
        ax.plot(t, p.depth_estimate_m, lw=1.2, label=p.placement)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("pelvis depth (m)")
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=150)
    return buf.getvalue()


def write_validation_pdf(report: Any, path: str | os.PathLike[str]) -> Path:
    """Draw `report` (services.validation.ValidationReport) into `path`; ReportError if the
    folder does not exist."""
    from reportlab.lib import colors
    from reportlab.lib.pagesizes import A4
    from reportlab.lib.styles import getSampleStyleSheet
    from reportlab.lib.units import cm
    from reportlab.platypus import Image, Paragraph, SimpleDocTemplate, Spacer, Table, TableStyle

    target = Path(path).expanduser()
    if not target.parent.is_dir():
        raise ReportError("The folder {parent} does not exist; choose where to save the "
                          "validation report.", parent=target.parent)
    st = getSampleStyleSheet()
    story: list[Any] = [
        Paragraph("Validation against a reference", st["Title"]),
        Paragraph(f"Recording {report.recording_id} against {report.reference}; aligned by "
                  f"{report.aligned_by}. Metres, camera frame; RMSE per frame (eq. 5) averaged "
                  "over frames; depth bias positive where the estimate is too far. Dice: not "
                  "measured (the reference carries no person masks).", st["Normal"]),
        Spacer(1, 0.4 * cm),
    ]
    rows = [["placement", "range", "frames", "RMSE", "root-aligned", "depth bias", "found",
             "fps"]]  # fmt: skip
    for p in report.placements:
        a = p.accuracy
        rows.append([p.placement, "all", str(a.result.n_frames), _m(a.rmse_m),
                     _m(a.rmse_root_aligned_m), _m(a.depth_bias_m), f"{100 * p.found_share:.0f} %",
                     "-" if p.fps is None else f"{p.fps:.1f}"])  # fmt: skip
        for label, r in p.by_range.items():
            if r is not None:
                rows.append(["", label, str(r.n_frames), _m(r.rmse_m), _m(r.rmse_root_aligned_m),
                             _m(r.depth_bias_m), "", ""])  # fmt: skip
    table = Table(rows, repeatRows=1)
    table.setStyle(TableStyle([
        ("FONTSIZE", (0, 0), (-1, -1), 8), ("BACKGROUND", (0, 0), (-1, 0), colors.lightgrey),
        ("GRID", (0, 0), (-1, -1), 0.25, colors.grey), ("ALIGN", (2, 1), (-1, -1), "RIGHT"),
    ]))  # fmt: skip
    story += [table, Spacer(1, 0.5 * cm)]
    joints = list(report.placements[0].accuracy.per_joint_m) if report.placements else []
    jrows = [["joint", *[p.placement for p in report.placements]]]
    for j in joints:
        jrows.append([j, *[_m(p.accuracy.per_joint_m.get(j)) for p in report.placements]])
    jt = Table(jrows, repeatRows=1)
    jt.setStyle(TableStyle([
        ("FONTSIZE", (0, 0), (-1, -1), 7.5), ("BACKGROUND", (0, 0), (-1, 0), colors.lightgrey),
        ("GRID", (0, 0), (-1, -1), 0.25, colors.grey), ("ALIGN", (1, 1), (-1, -1), "RIGHT"),
    ]))  # fmt: skip
    story += [Paragraph("Per joint RMSE (m)", st["Heading3"]), jt, Spacer(1, 0.5 * cm),
              Paragraph("Pelvis depth over time", st["Heading3"]),
              Image(io.BytesIO(_depth_png(report)), width=17 * cm, height=6.8 * cm)]  # fmt: skip
    with atomic_path(target) as tmp:
        SimpleDocTemplate(str(tmp), pagesize=A4, leftMargin=1.8 * cm, rightMargin=1.8 * cm,
                          topMargin=1.8 * cm, bottomMargin=1.8 * cm).build(story)  # fmt: skip
    return target
