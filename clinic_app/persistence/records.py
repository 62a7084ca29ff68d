"""Row-level work on the clinic records, inside a unit of work the caller opens.

clinic_app.services.records validates input and decides; these functions read and write the rows
in the session they are handed (so a service's change and its audit row commit together) and
return domain objects. They assume validated values; constraint violations still surface as
DuplicateError for the unique keys.
"""

from __future__ import annotations

import datetime as dt
from collections.abc import Mapping
from typing import Any

from sqlalchemy import func, or_, select, update
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from clinic_app.domain.errors import DuplicateError, InvalidInput, NotFound
from clinic_app.domain.focal import FocalModel
from clinic_app.domain.patients import HeightRecord, Patient
from clinic_app.domain.sessions import Camera, CameraIntrinsics, SessionRecording, TherapySession
from clinic_app.persistence import convert
from clinic_app.persistence import models as m


def _flush_unique(s: Session, template: str, **fields: object) -> None:
    """Flush, turning a unique-key violation (e.g. a concurrent insert) into DuplicateError
    (`template` and `fields` as every ClinicError takes them)."""
    try:
        s.flush()
    except IntegrityError as exc:
        raise DuplicateError(template, details=str(exc.orig), **fields) from exc


# -- patients -------------------------------------------------------------------------------


def patient_row(s: Session, code: str) -> m.PatientRow:
    row = s.scalars(select(m.PatientRow).where(m.PatientRow.code == code)).one_or_none()
    if row is None:
        raise NotFound("There is no patient with code {code!r}; see `clinic-app patients list`.",
                       code=code)
    return row


def get_patient(s: Session, code: str) -> Patient:
    return convert.patient(patient_row(s, code))


def patient_by_id(s: Session, patient_id: int) -> Patient | None:
    row = s.get(m.PatientRow, patient_id)
    return convert.patient(row) if row is not None else None


def patient_code_exists(s: Session, code: str) -> bool:
    return s.scalar(select(m.PatientRow.id).where(m.PatientRow.code == code)) is not None


def code_twin(s: Session, code: str) -> str | None:
    """The stored code equal to `code` ignoring letter case, if any."""
    return s.scalar(select(m.PatientRow.code)
                    .where(func.upper(m.PatientRow.code) == code.upper()).limit(1))


def insert_patient(s: Session, **values: Any) -> Patient:
    now = m.utcnow()
    row = m.PatientRow(created_at=now, updated_at=now, **values)
    s.add(row)
    _flush_unique(s, "A patient with code {code!r} already exists.", code=values.get("code"))
    return convert.patient(row)


def update_patient(s: Session, code: str, changes: Mapping[str, Any]) -> tuple[Patient, Patient]:
    """(before, after) of a patient changed in place.

    A role change is refused while the person takes part in sessions in the other role (a
    child of sessions cannot become a therapist, nor the reverse): those sessions would then
    name a therapist as the child, and every measure and report of them would be wrong.
    """
    row = patient_row(s, code)
    before = convert.patient(row)
    new_role = changes.get("role")
    if new_role is not None and new_role != row.role:
        column = m.SessionRow.child_id if row.role == "child" else m.SessionRow.therapist_id
        count = s.scalar(select(func.count()).select_from(m.SessionRow).where(column == row.id))
        if count:
            raise InvalidInput(
                "{row_code} takes part in {count} session(s) as the {role}; their role cannot "
                "become {new_role} while those sessions exist. If the role was entered "
                "wrongly, register the person again under a new code with the right role.",
                row_code=row.code, count=count, role=row.role, new_role=new_role)
    for key, value in changes.items():
        setattr(row, key, value)
    row.updated_at = m.utcnow()
    s.flush()
    return before, convert.patient(row)


def list_patients(
    s: Session, *, role: str | None, search: str | None, include_archived: bool
) -> list[Patient]:
    stmt = select(m.PatientRow).order_by(m.PatientRow.code)
    if role is not None:
        stmt = stmt.where(m.PatientRow.role == role)
    if not include_archived:
        stmt = stmt.where(m.PatientRow.archived.is_(False))
    if search:
        pattern = f"%{search.lower()}%"
        stmt = stmt.where(
            or_(m.PatientRow.code.ilike(pattern), m.PatientRow.notes.ilike(pattern))
        )
    return [convert.patient(r) for r in s.scalars(stmt)]


# -- heights --------------------------------------------------------------------------------


def height_row(s: Session, height_id: int) -> m.HeightRow:
    row = s.get(m.HeightRow, height_id)
    if row is None:
        raise NotFound("There is no height record {height_id}.", height_id=height_id)
    return row


def insert_height(
    s: Session, patient_id: int, measured_on: dt.date, height_m: float, source: str
) -> HeightRecord:
    row = m.HeightRow(
        patient_id=patient_id, measured_on=measured_on, height_m=height_m, source=source
    )
    s.add(row)
    s.flush()
    return convert.height(row)


def height(s: Session, height_id: int) -> HeightRecord:
    return convert.height(height_row(s, height_id))


def update_height(
    s: Session, height_id: int, changes: Mapping[str, Any]
) -> tuple[HeightRecord, HeightRecord]:
    """(before, after) of a height record corrected in place."""
    row = height_row(s, height_id)
    before = convert.height(row)
    for key, value in changes.items():
        setattr(row, key, value)
    s.flush()
    return before, convert.height(row)


def delete_height(s: Session, height_id: int) -> HeightRecord:
    row = height_row(s, height_id)
    gone = convert.height(row)
    s.delete(row)
    s.flush()
    return gone


def heights_of(s: Session, patient_id: int) -> list[HeightRecord]:
    stmt = (
        select(m.HeightRow)
        .where(m.HeightRow.patient_id == patient_id)
        .order_by(m.HeightRow.measured_on, m.HeightRow.id)
    )
    return [convert.height(r) for r in s.scalars(stmt)]


# -- sessions and recordings ----------------------------------------------------------------


def session_row(s: Session, session_id: int) -> m.SessionRow:
    row = s.get(m.SessionRow, session_id)
    if row is None:
        raise NotFound("There is no therapy session {session_id}; see `clinic-app sessions "
                       "list`.", session_id=session_id)
    return row


def get_session(s: Session, session_id: int) -> TherapySession:
    return convert.session(session_row(s, session_id))


def insert_session(s: Session, **values: Any) -> TherapySession:
    row = m.SessionRow(**values)
    s.add(row)
    s.flush()
    return convert.session(row)


def list_sessions(s: Session, child_id: int | None, *,
                  include_archived: bool = True) -> list[TherapySession]:
    stmt = select(m.SessionRow).order_by(m.SessionRow.session_date, m.SessionRow.id)
    if child_id is not None:
        stmt = stmt.where(m.SessionRow.child_id == child_id)
    if not include_archived:
        stmt = stmt.join(m.PatientRow, m.PatientRow.id == m.SessionRow.child_id).where(
            m.PatientRow.archived.is_(False))
    return [convert.session(r) for r in s.scalars(stmt)]


def recording_by_sha256(s: Session, sha256: str) -> SessionRecording | None:
    row = s.scalars(select(m.RecordingRow).where(m.RecordingRow.sha256 == sha256)).one_or_none()
    return convert.recording(row) if row is not None else None


def insert_recording(s: Session, **values: Any) -> SessionRecording:
    row = m.RecordingRow(**values)
    s.add(row)
    _flush_unique(s, "This recording file (same content, sha256) was already imported.")
    return convert.recording(row)


def recording(s: Session, recording_id: int) -> SessionRecording:
    row = s.get(m.RecordingRow, recording_id)
    if row is None:
        raise NotFound("There is no recording {recording_id}; see `clinic-app recordings list`.",
                       recording_id=recording_id)
    return convert.recording(row)


def list_recordings(s: Session, session_id: int | None, *,
                    include_archived: bool = True) -> list[SessionRecording]:
    stmt = select(m.RecordingRow).order_by(m.RecordingRow.id)
    if session_id is not None:
        stmt = stmt.where(m.RecordingRow.session_id == session_id)
    if not include_archived:
        stmt = (stmt.join(m.SessionRow, m.SessionRow.id == m.RecordingRow.session_id)
                .join(m.PatientRow, m.PatientRow.id == m.SessionRow.child_id)
                .where(m.PatientRow.archived.is_(False)))
    return [convert.recording(r) for r in s.scalars(stmt)]


# -- cameras and focal models ---------------------------------------------------------------


def camera_by_name(s: Session, name: str) -> Camera | None:
    row = s.scalars(select(m.CameraRow).where(m.CameraRow.name == name)).one_or_none()
    return convert.camera(row) if row is not None else None


def camera_by_id(s: Session, camera_id: int) -> Camera | None:
    row = s.get(m.CameraRow, camera_id)
    return convert.camera(row) if row is not None else None


def insert_camera(s: Session, camera: Camera) -> Camera:
    intr = camera.intrinsics
    row = m.CameraRow(
        name=camera.name,
        width=camera.width,
        height=camera.height,
        fx=intr.fx if intr else None,
        fy=intr.fy if intr else None,
        cx=intr.cx if intr else None,
        cy=intr.cy if intr else None,
        intrinsics_width=intr.width if intr else None,
        intrinsics_height=intr.height if intr else None,
        distortion=list(camera.distortion) if camera.distortion is not None else None,
        kind=camera.kind,
        calibration_source=camera.calibration_source,
        calibration=camera.calibration,
    )
    s.add(row)
    _flush_unique(s, "A camera named {camera_name!r} already exists.", camera_name=camera.name)
    return convert.camera(row)


def update_camera_calibration(s: Session, camera_id: int, intrinsics: CameraIntrinsics | None,
                              source: str | None, calibration: dict[str, Any] | None) -> Camera:
    """Replace a camera's intrinsics and their provenance (one transaction with the caller's)."""
    row = s.get(m.CameraRow, camera_id)
    if row is None:
        raise NotFound("There is no camera {camera_id}.", camera_id=camera_id)
    k = intrinsics
    row.fx, row.fy = (k.fx, k.fy) if k else (None, None)
    row.cx, row.cy = (k.cx, k.cy) if k else (None, None)
    row.intrinsics_width, row.intrinsics_height = (k.width, k.height) if k else (None, None)
    row.calibration_source, row.calibration = source, calibration
    s.flush()
    return convert.camera(row)


def set_recording_camera(s: Session, recording_id: int, camera_id: int | None) -> None:
    row = s.get(m.RecordingRow, recording_id)
    if row is None:
        raise NotFound("There is no recording {recording_id}.", recording_id=recording_id)
    row.camera_id = camera_id
    s.flush()


def list_cameras(s: Session) -> list[Camera]:
    return [convert.camera(r) for r in s.scalars(select(m.CameraRow).order_by(m.CameraRow.name))]


def active_focal_model(s: Session, camera_id: int | None) -> FocalModel | None:
    """The active model of `camera_id`, else the active model for any camera (camera_id NULL)."""
    for cam in ([camera_id] if camera_id is not None else []) + [None]:
        stmt = select(m.FocalModelRow).where(m.FocalModelRow.active.is_(True))
        stmt = stmt.where(
            m.FocalModelRow.camera_id.is_(None) if cam is None else m.FocalModelRow.camera_id == cam
        )
        row = s.scalars(stmt.order_by(m.FocalModelRow.id.desc())).first()
        if row is not None:
            return convert.focal_model(row)
    return None


def insert_focal_model(s: Session, model: FocalModel, *, activate: bool) -> FocalModel:
    """Store a model; with `activate`, it replaces the active one of the same camera scope."""
    if activate:
        scope = (
            m.FocalModelRow.camera_id.is_(None)
            if model.camera_id is None
            else m.FocalModelRow.camera_id == model.camera_id
        )
        s.execute(update(m.FocalModelRow).where(scope).values(active=False))
    row = m.FocalModelRow(
        name=model.name,
        camera_id=model.camera_id,
        slope=model.slope,
        intercept=model.intercept,
        r2=model.r2,
        sample_count=model.sample_count,
        fit_method=model.fit_method,
        fitted_at=model.fitted_at or m.utcnow(),
        active=activate,
    )
    s.add(row)
    s.flush()
    return convert.focal_model(row)


def list_focal_models(s: Session) -> list[FocalModel]:
    return [
        convert.focal_model(r) for r in s.scalars(select(m.FocalModelRow).order_by(m.FocalModelRow.id))
    ]


def focal_model_by_id(s: Session, model_id: int) -> FocalModel | None:
    row = s.get(m.FocalModelRow, model_id)
    return convert.focal_model(row) if row is not None else None


def activate_focal_model(s: Session, model_id: int) -> FocalModel | None:
    """Make a stored model the active one of its camera scope (None if there is no such model)."""
    row = s.get(m.FocalModelRow, model_id)
    if row is None:
        return None
    scope = (
        m.FocalModelRow.camera_id.is_(None)
        if row.camera_id is None
        else m.FocalModelRow.camera_id == row.camera_id
    )
    s.execute(update(m.FocalModelRow).where(scope).values(active=False))
    row.active = True
    s.flush()
    s.refresh(row)
    return convert.focal_model(row)
