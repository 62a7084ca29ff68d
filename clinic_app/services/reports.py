"""Use case: a child's progress report as a PDF, from the stored sessions and skeletons.

Gathers the child's processed recordings in a period, computes every measure
(services.measures), fits each measure's trend across sessions (metrics.progress), picks
skeleton snapshots of the latest session, and hands the lot to reports.pdf. With no processed
session in the period it raises ReportError and writes nothing.
"""

from __future__ import annotations

import datetime as dt
import logging
import math
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from clinic_app.domain.errors import ClinicError, InvalidInput, ReportError
from clinic_app.domain.placement import PlacementSpec
from clinic_app.domain.sentence import Sentence
from clinic_app.domain.skeleton import TrackRole
from clinic_app.domain.task import TaskContext
from clinic_app.metrics.catalogue import REPORT_KEYS
from clinic_app.metrics.progress import ProgressPoint, measure_progress
from clinic_app.persistence.database import Database
from clinic_app.reports.model import (
    PAPER_SIZES,
    AngleTrace,
    ReportData,
    ReportSession,
    Snapshot,
    SnapshotPerson,
)
from clinic_app.services.measures import RecordingMeasures, child_measures

SNAPSHOT_COUNT = 3
log = logging.getLogger(__name__)


def focal_description(parameters: dict[str, Any], placement: str) -> str:
    """How the run's people were placed in depth, from the run's stored PlacementSpec."""
    info = parameters.get("placement") if isinstance(parameters, dict) else None
    try:
        spec = PlacementSpec.from_json(info if isinstance(info, dict) else None,
                                       default_method=placement)
    except (InvalidInput, KeyError, TypeError, ValueError):
        return "not recorded"
    return spec.focal_text()


def _age_years(birth_year_month: str | None, day: dt.date) -> float | None:
    if not birth_year_month:
        return None
    year, month = (int(x) for x in birth_year_month.split("-"))
    return (day - dt.date(year, month, 1)).days / 365.25


#: At most this many points per person in the angle-over-time chart (a 10-minute session at
#: 30 fps is 18,000 frames; a printed chart resolves a few hundred).
MAX_TRACE_POINTS = 1200


def _angle_trace(role: str, track, fps: float) -> AngleTrace | None:
    """The person's higher upper-arm elevation (imitation.arm_features: 0 hanging, 90
    sideways or forwards, 180 overhead) over time, thinned to MAX_TRACE_POINTS."""
    from clinic_app.metrics.imitation import arm_features
    from clinic_app.metrics.joints import joint_index

    if track is None or track.frames.size == 0:
        return None
    feats = arm_features(track.joints, joint_index(track.convention))
    with np.errstate(invalid="ignore"):
        elevation = np.fmax(feats[:, 0], feats[:, 2])
    step = max(1, int(np.ceil(track.frames.size / MAX_TRACE_POINTS)))
    return AngleTrace(role, track.frames[::step] / fps, elevation[::step])


def _pick_snapshots(db: Database, result: RecordingMeasures, count: int = SNAPSHOT_COUNT
                    ) -> tuple[tuple[Snapshot, ...], tuple[AngleTrace, ...]]:
    """Skeletons of representative frames of one recording (metrics.representative), and the
    arm elevation of both people over it."""
    from clinic_app.geometry.conventions import get_convention
    from clinic_app.metrics.representative import representative_frames
    from clinic_app.metrics.session_measures import merge_role
    from clinic_app.persistence.repositories import SkeletonRepository

    if result.run.id is None:
        return (), ()
    series = SkeletonRepository(db).load_run_series(result.run.id)
    child = merge_role(series, TrackRole.CHILD)
    if child is None or child.frames.size == 0:
        return (), ()
    therapist = merge_role(series, TrackRole.THERAPIST)
    traces = tuple(t for t in (_angle_trace("child", child, child.fps),
                               _angle_trace("therapist", therapist, child.fps)) if t)
    picks = representative_frames(child.frames, child.joints, child.convention, count)
    bones = tuple(get_convention(child.convention).bones)
    out = []
    for k in picks:
        frame = int(child.frames[k])
        people = [SnapshotPerson("child", child.joints[k].astype(np.float64))]
        if therapist is not None:
            hit = np.searchsorted(therapist.frames, frame)
            if hit < therapist.frames.size and therapist.frames[hit] == frame:
                people.append(SnapshotPerson("therapist",
                                             therapist.joints[hit].astype(np.float64)))
        out.append(Snapshot(result.day, frame, frame / child.fps, bones, tuple(people)))
    return tuple(out), traces


def mesh_snapshot_png(db: Database, run_id: int, snaps: tuple[Snapshot, ...], *,
                      model_dir: Any = None, model_files: Mapping[str, Any] | None = None,
                      size: tuple[int, int] = (480, 400)) -> bytes:
    """The child's and the therapist's SMPL meshes at each snapshot's frame, rendered offscreen
    (reports.mesh_views) and set side by side in one PNG; ClinicError saying why not."""
    import cv2

    from clinic_app.reports.mesh_views import render_pngs
    from clinic_app.services.meshes import RunBodies

    bodies = RunBodies(db, run_id, model_dir=model_dir, model_files=model_files)
    wanted = {"child", "therapist"}
    scenes = []
    for snap in snaps:
        found = [b for b in bodies.bodies([snap.frame]) if b.role in wanted]
        if found:
            scenes.append(([b.vertices for b in found], [b.role for b in found]))
    tiles = []
    if scenes:
        with tempfile.TemporaryDirectory(prefix="clinic_report_meshes_") as tmp:
            for png in render_pngs(scenes, bodies.faces, tmp, size=size):
                tile = cv2.imread(str(png))
                if tile is not None:
                    tiles.append(tile)
    if not tiles:
        raise ReportError("The snapshots' frames have no body meshes of the child or the "
                          "therapist.")
    ok, buf = cv2.imencode(".png", cv2.hconcat(tiles))
    if not ok:
        raise ReportError("The mesh pictures could not be put together.")
    return buf.tobytes()


def report_session(r: RecordingMeasures) -> ReportSession:
    m = r.measures
    return ReportSession(
        session_id=int(r.session.id or 0), day=r.day, recording_id=int(r.recording.id or 0),
        therapist_code=r.therapist_code, activity=r.session.activity,
        duration_s=float(r.recording.duration_s), child_height_m=r.child_height_m,
        backend=r.run.backend, backend_version=r.run.backend_version,
        placement=str(r.run.placement),
        focal_model=focal_description(dict(r.run.parameters or {}), str(r.run.placement)),
        values=dict(m.values), flags=r.flags, poor_quality=m.quality.poor,
        coverage_child=m.values.get("coverage_child", math.nan),
        coverage_therapist=m.values.get("coverage_therapist", math.nan),
        coverage_both=m.values.get("coverage_both", math.nan),
        median_confidence=m.quality.median_confidence,
        imitation_segments=len(m.imitation.segments) if m.imitation else 0,
        imitation_seconds=float(sum(s.stop_s - s.start_s for s in m.imitation.segments))
        if m.imitation else 0.0,
        **_camera(dict(r.run.parameters or {})),
    )


def _camera(parameters: dict[str, Any]) -> dict[str, Any]:
    """The run's camera provenance (services.camera_model) for the methods section."""
    info = parameters.get("placement") if isinstance(parameters, dict) else None
    cam = info.get("camera") if isinstance(info, dict) else None
    if not isinstance(cam, dict):
        return {}
    unc = cam.get("depth_uncertainty")
    return {"camera_source": str(cam.get("source", "")),
            "camera_uncertainty": float(unc) if unc is not None else math.nan}


def build_report_data(db: Database, child_code: str, *, date_from: dt.date | None = None,
                      date_to: dt.date | None = None, lang: str = "en", paper: str = "a4",
                      notes: str = "", today: dt.date | None = None,
                      snapshots: bool = True, task: TaskContext | None = None,
                      include_archived: bool = False,
                      meshes: Mapping[str, Any] | None = None) -> ReportData:
    """Everything the report shows; ReportError when the child has no processed session.

    An archived child is refused with a sentence unless `include_archived`. `meshes` (the
    model folder and chosen files: {"model_dir", "model_files"}) adds the snapshots' frames as
    SMPL meshes rendered offscreen where the latest run stored bodies (crmh) and open3d can
    render here; otherwise the report says why in `mesh_note` and keeps the skeletons alone."""
    from clinic_app.reports.i18n import check_lang
    from clinic_app.services import records

    check_lang(lang)
    if paper not in PAPER_SIZES:
        raise InvalidInput("The paper size must be one of {paper_sizes}, not {paper!r}.",
                           paper_sizes=', '.join(PAPER_SIZES), paper=paper)
    child = records.get_patient(db, child_code)
    # the report shows the child's own measures and the pair's: the therapist's are not needed
    results = child_measures(db, child.code, date_from, date_to, task=task,
                             person_roles=("child",), include_archived=include_archived)
    if not results:
        period = ""
        if date_from or date_to:
            period = Sentence(" between {start} and {end}",
                              start=date_from.isoformat() if date_from else "the start",
                              end=date_to.isoformat() if date_to else "today")
        raise ReportError(
            "There is nothing to report for {child_code} yet: no session{period} has a "
            "processed recording. Import a recording and process it first (clinic-app "
            "recordings import, then clinic-app process).",
            child_code=child.code, period=period
        )
    sessions = tuple(report_session(r) for r in results)
    measured = {r.session.id for r in results}
    unprocessed = tuple(sorted(
        s.session_date for s in records.list_sessions(db, child.code, include_archived=True)
        if s.id not in measured and (date_from is None or s.session_date >= date_from)
        and (date_to is None or s.session_date <= date_to)))
    progress = {}
    for key in REPORT_KEYS:
        points = [ProgressPoint(s.session_id, s.day, float(s.values.get(key, math.nan)),
                                poor_quality=s.poor_quality, flags=s.flags) for s in sessions]
        progress[key] = measure_progress(key, points)
    ages = [a for a in (_age_years(child.birth_year_month, s.day) for s in sessions)
            if a is not None]
    therapists = tuple(sorted({s.therapist_code for s in sessions if s.therapist_code}))
    snaps, traces = _pick_snapshots(db, results[-1]) if snapshots else ((), ())
    # two sessions: the report compares them side by side (the first one's arm elevation too)
    first_traces = (_pick_snapshots(db, results[0], count=0)[1]
                    if snapshots and len(results) == 2 else ())
    mesh_png, mesh_note = None, ""
    if meshes is not None and snaps and results[-1].run.id is not None:
        try:
            mesh_png = mesh_snapshot_png(db, int(results[-1].run.id), snaps, **meshes)
        except ClinicError as exc:
            mesh_note = exc.user_message
            log.warning("report without meshes: %s", exc.user_message)
    return ReportData(
        mesh_snapshots_png=mesh_png, mesh_note=mesh_note,
        child_code=child.code, therapist_codes=therapists,
        age_range_years=(min(ages), max(ages)) if ages else None, sessions=sessions,
        progress=progress, snapshots=snaps, angle_traces=traces,
        first_angle_traces=first_traces,
        notes=notes, generated_on=today or dt.date.today(), lang=lang, paper=paper,
        unprocessed_days=unprocessed,
        child_sex=str(child.sex.value) if child.sex is not None else None)


def export_report(db: Database, child_code: str, out_path: str | os.PathLike[str], *,
                  date_from: dt.date | None = None, date_to: dt.date | None = None,
                  lang: str = "en", paper: str = "a4", notes: str = "",
                  task: TaskContext | None = None, overwrite: bool = False,
                  include_archived: bool = False,
                  meshes: Mapping[str, Any] | None = None,
                  warnings: list[str] | None = None) -> Path:
    """Write the child's progress report to out_path (whole, or not at all).

    task: progress (measures per recording, then the PDF) and cancellation between recordings;
    a cancelled report writes nothing. The path is checked before the measures (say it at
    once, not after a minute's work): never the database or a recording, an existing file
    only with `overwrite`. An archived child only with `include_archived`. `meshes`: see
    build_report_data; why they were left out, if they were, is added to `warnings`.
    """
    from clinic_app.reports.pdf import write_report_pdf
    from clinic_app.services.outputs import checked_output

    if len(notes) > 10_000:
        raise InvalidInput("The notes are longer than 10,000 characters; shorten them.")
    out_path = checked_output(db, out_path, overwrite=overwrite, what="the report",
                              example="report.pdf")
    data = build_report_data(db, child_code, date_from=date_from, date_to=date_to, lang=lang,
                             paper=paper, notes=notes, task=task,
                             include_archived=include_archived, meshes=meshes)
    if data.mesh_note and warnings is not None:
        warnings.append(f"The report shows the skeletons without body meshes: {data.mesh_note}")
    if task is not None:
        task.check_cancelled()
        task.progress(0.9, "Drawing the PDF")
    path = write_report_pdf(data, out_path)
    if task is not None:
        task.progress(1.0, "Report written to {path}", path=path)
    return path


#: The name the demo command uses.
build_report = export_report
