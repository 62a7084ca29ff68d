"""Batched reads for the screens: every recording's name and latest run in one query, instead
of one query per row (the sessions and processing pages list many)."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import PurePath

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from clinic_app.domain.overview import RecordingName
from clinic_app.domain.sessions import SessionRecording
from clinic_app.persistence import convert
from clinic_app.persistence import models as m


def recording_names(s: Session, recording_ids: Iterable[int] | None = None, *,
                    session_ids: Iterable[int] | None = None) -> dict[int, RecordingName]:
    """Recording id -> its name and latest run's status (and error), for the given recordings or the
    recordings of the given sessions (both None: every recording)."""
    latest = (select(m.RunRow.recording_id, func.max(m.RunRow.id).label("run_id"))
              .group_by(m.RunRow.recording_id).subquery())
    q = (select(m.RecordingRow.id, m.RecordingRow.session_id, m.RecordingRow.file_path,
                m.PatientRow.code, m.SessionRow.session_date, m.SessionRow.activity,
                m.RunRow.id, m.RunRow.status, m.RunRow.error)
         .join(m.SessionRow, m.SessionRow.id == m.RecordingRow.session_id)
         .join(m.PatientRow, m.PatientRow.id == m.SessionRow.child_id)
         .outerjoin(latest, latest.c.recording_id == m.RecordingRow.id)
         .outerjoin(m.RunRow, m.RunRow.id == latest.c.run_id)
         .order_by(m.SessionRow.session_date, m.RecordingRow.id))
    if recording_ids is not None:
        q = q.where(m.RecordingRow.id.in_([int(i) for i in recording_ids]))
    if session_ids is not None:
        q = q.where(m.RecordingRow.session_id.in_([int(i) for i in session_ids]))
    out: dict[int, RecordingName] = {}
    for rid, sid, path, code, day, activity, run_id, status, error in s.execute(q):
        out[int(rid)] = RecordingName(
            recording_id=int(rid), session_id=int(sid), child_code=str(code), session_date=day,
            activity=str(activity or ""), file_name=PurePath(str(path)).name,
            latest_status=None if status is None else str(status),
            latest_run_id=None if run_id is None else int(run_id),
            latest_error=None if error is None else str(error))
    return out


def recordings_of_sessions(s: Session, session_ids: Iterable[int]) -> list[SessionRecording]:
    """Every recording of the given sessions, in one query (by id)."""
    ids = [int(i) for i in session_ids]
    if not ids:
        return []
    stmt = (select(m.RecordingRow).where(m.RecordingRow.session_id.in_(ids))
            .order_by(m.RecordingRow.id))
    return [convert.recording(r) for r in s.scalars(stmt)]
