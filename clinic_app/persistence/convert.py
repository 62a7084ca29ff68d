"""ORM rows to domain dataclasses (what leaves the persistence layer) and to audit JSON."""

from __future__ import annotations

import dataclasses
import datetime as dt
import enum
from typing import Any

from clinic_app.domain.focal import FocalModel
from clinic_app.domain.patients import HeightRecord, HeightSource, Patient, Role, Sex
from clinic_app.domain.processing import PlacementMethod, ProcessingRun, RunStatus
from clinic_app.domain.sessions import Camera, CameraIntrinsics, SessionRecording, TherapySession
from clinic_app.domain.skeleton import RoleCue, TrackInfo, TrackRole
from clinic_app.persistence import models as m


def patient(row: m.PatientRow) -> Patient:
    return Patient(
        id=row.id,
        code=row.code,
        role=Role(row.role),
        birth_year_month=row.birth_year_month,
        sex=Sex(row.sex) if row.sex else None,
        notes=row.notes or "",
        archived=bool(row.archived),
        created_at=row.created_at,
        updated_at=row.updated_at,
    )


def height(row: m.HeightRow) -> HeightRecord:
    return HeightRecord(
        id=row.id,
        patient_id=row.patient_id,
        measured_on=row.measured_on,
        height_m=float(row.height_m),
        source=HeightSource(row.source),
    )


def session(row: m.SessionRow) -> TherapySession:
    return TherapySession(
        id=row.id,
        child_id=row.child_id,
        therapist_id=row.therapist_id,
        session_date=row.session_date,
        activity=row.activity or "",
        notes=row.notes or "",
    )


def camera(row: m.CameraRow) -> Camera:
    intrinsics = None
    if row.fx is not None and row.fy is not None and row.cx is not None and row.cy is not None:
        intrinsics = CameraIntrinsics(
            fx=row.fx,
            fy=row.fy,
            cx=row.cx,
            cy=row.cy,
            width=int(row.intrinsics_width or row.width or 0),
            height=int(row.intrinsics_height or row.height or 0),
        )
    return Camera(
        id=row.id,
        name=row.name,
        width=row.width,
        height=row.height,
        intrinsics=intrinsics,
        distortion=tuple(float(v) for v in row.distortion) if row.distortion else None,
        kind=row.kind,
        calibration_source=row.calibration_source,
        calibration=dict(row.calibration) if row.calibration else None,
    )


def recording(row: m.RecordingRow) -> SessionRecording:
    return SessionRecording(
        id=row.id,
        session_id=row.session_id,
        file_path=row.file_path,
        sha256=row.sha256,
        fps=float(row.fps),
        frame_count=int(row.frame_count),
        width=int(row.width),
        height=int(row.height),
        duration_s=float(row.duration_s),
        camera_id=row.camera_id,
        imported_at=row.imported_at,
    )


def focal_model(row: m.FocalModelRow) -> FocalModel:
    return FocalModel(
        id=row.id,
        name=row.name,
        slope=float(row.slope),
        intercept=float(row.intercept),
        r2=row.r2,
        sample_count=row.sample_count,
        fit_method=row.fit_method,
        camera_id=row.camera_id,
        fitted_at=row.fitted_at,
        active=bool(row.active),
    )


def run(row: m.RunRow) -> ProcessingRun:
    return ProcessingRun(
        id=row.id,
        recording_id=row.recording_id,
        backend=row.backend,
        backend_version=row.backend_version,
        placement=PlacementMethod(row.placement),
        parameters=dict(row.parameters or {}),
        status=RunStatus(row.status),
        started_at=row.started_at,
        finished_at=row.finished_at,
        frames_done=int(row.frames_done),
        fps_measured=row.fps_measured,
        error=row.error,
    )


def track(row: m.TrackRow) -> TrackInfo:
    manual = row.manual_role
    return TrackInfo(
        run_id=row.run_id,
        track_id=row.track_id,
        role=TrackRole(manual or row.role),
        role_cue=RoleCue.MANUAL.value if manual else row.role_cue,
        convention=row.convention,
        frames_valid=int(row.frames_valid),
        filtered=bool(row.has_filtered),
        manual_role=TrackRole(manual) if manual else None,
        suggested_role=TrackRole(row.role),
        suggested_cue=row.role_cue,
        role_confidence=None if row.role_confidence is None else float(row.role_confidence),
        role_reason=row.role_reason,
    )


def jsonable(value: Any) -> Any:
    """A dataclass (or value) as JSON for the audit log: enums by value, dates ISO."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, (dt.date, dt.datetime)):
        return value.isoformat()
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    return value
