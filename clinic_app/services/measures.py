"""Use case: the motor-skill measures of a session or of all of a child's sessions.

Measures are computed from the stored skeleton series of each recording's latest finished
processing run (raw series; the measures filter for themselves), with the child's height on the
session date for the bone-length check. Nothing is stored: the series are the record, and the
measures are a view of them that follows any later role correction. Within one process they are
kept in memory by everything they depend on, so a report made again costs only its drawing.
"""

from __future__ import annotations

import csv
import datetime as dt
import math
import os
import tempfile
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.patients import Patient
from clinic_app.domain.processing import ProcessingRun
from clinic_app.domain.sessions import SessionRecording, TherapySession
from clinic_app.domain.skeleton import TrackInfo
from clinic_app.domain.task import TaskContext
from clinic_app.metrics.catalogue import PERSON_MEASURES, SESSION_MEASURES, measure_def
from clinic_app.metrics.session_measures import (
    ROLES,
    SessionMeasures,
    compute_session_measures,
)
from clinic_app.persistence.database import Database


@dataclass(frozen=True)
class RecordingMeasures:
    """The measures of one processed recording, with what they were computed from."""

    session: TherapySession
    child_code: str
    therapist_code: str | None
    recording: SessionRecording
    run: ProcessingRun
    child_height_m: float | None
    measures: SessionMeasures

    @property
    def day(self) -> dt.date:
        return self.session.session_date


def _therapist_codes(db: Database) -> dict[int, str]:
    from clinic_app.services import records

    return {p.id: p.code for p in records.list_patients(db, role="therapist",
                                                        include_archived=True) if p.id}


#: Measures already computed in this process, by everything they depend on (see _cache_key);
#: a report made again from the GUI, or after changing only its notes, reuses them.
_CACHE: dict[tuple, SessionMeasures] = {}
CACHE_SIZE = 256


def _cache_key(db: Database, run: ProcessingRun, tracks: Sequence[TrackInfo], total_frames: int,
               child_height_m: float | None, person_roles: Sequence[str]) -> tuple:
    """What a run's measures depend on: the stored run (its id, and when and how far it
    finished, in case an id is reused after a deletion), each track's role (a correction in
    review changes the measures), the recording's length, the child's height and whose
    measures were asked for."""
    track_key = tuple((t.track_id, t.role, t.manual_role, t.frames_valid, t.convention)
                      for t in tracks)
    return (db.url, run.id, run.finished_at, run.frames_done, track_key, int(total_frames),
            child_height_m, tuple(person_roles))


def _remember(key: tuple, measures: SessionMeasures) -> None:
    if len(_CACHE) >= CACHE_SIZE:
        _CACHE.pop(next(iter(_CACHE)))  # the oldest entry
    _CACHE[key] = measures


def clear_cache() -> None:
    """Forget measures computed so far (benchmarks time the cold computation)."""
    _CACHE.clear()


def _measure_recordings(db: Database, child: Patient, sessions: Iterable[TherapySession],
                        therapists: dict[int, str], task: TaskContext | None = None,
                        person_roles: Sequence[str] = ROLES) -> list[RecordingMeasures]:
    from clinic_app.persistence.repositories import RunRepository, SkeletonRepository
    from clinic_app.services import records

    runs, skeletons = RunRepository(db), SkeletonRepository(db)
    out: list[RecordingMeasures] = []
    sessions = list(sessions)
    for k, session in enumerate(sessions):
        if task is not None:
            task.check_cancelled()
            task.progress(0.9 * k / max(1, len(sessions)),
                          f"Measures of the session of {session.session_date.isoformat()}")
        height = records.height_on_date(db, child.id, session.session_date) if child.id else None
        for recording in records.list_recordings(db, session.id):
            if recording.id is None:
                continue
            run = runs.latest_done_run(recording.id)
            if run is None or run.id is None:
                continue
            child_height = height.height_m if height else None
            key = _cache_key(db, run, skeletons.tracks(run.id), recording.frame_count,
                             child_height, person_roles)
            measures = _CACHE.get(key)
            if measures is None:
                measures = compute_session_measures(
                    skeletons.load_run_series(run.id), total_frames=recording.frame_count,
                    child_height_m=child_height, person_roles=person_roles)
                _remember(key, measures)
            out.append(RecordingMeasures(
                session=session, child_code=child.code,
                therapist_code=therapists.get(session.therapist_id or -1),
                recording=recording, run=run,
                child_height_m=height.height_m if height else None, measures=measures))
    return out


def session_measures(db: Database, session_id: int) -> list[RecordingMeasures]:
    """The measures of each processed recording of one session (empty if none is processed)."""
    from clinic_app.services import records

    session = records.get_session(db, session_id)
    child = next(p for p in records.list_patients(db, include_archived=True)
                 if p.id == session.child_id)
    return _measure_recordings(db, child, [session], _therapist_codes(db))


def child_measures(db: Database, child_code: str, date_from: dt.date | None = None,
                   date_to: dt.date | None = None, task: TaskContext | None = None,
                   person_roles: Sequence[str] = ROLES) -> list[RecordingMeasures]:
    """The measures of every processed recording of a child's sessions in [from, to], by date.

    person_roles: whose own measures (ranges, smoothness, activity) to compute; the pair's and
    the recording's are always computed.
    """
    from clinic_app.services import records

    if date_from and date_to and date_from > date_to:
        raise InvalidInput(
            f"The start date {date_from.isoformat()} is after the end date "
            f"{date_to.isoformat()}; swap them."
        )
    child = records.get_patient(db, child_code)
    sessions = [s for s in records.list_sessions(db, child.code)
                if (date_from is None or s.session_date >= date_from)
                and (date_to is None or s.session_date <= date_to)]
    sessions.sort(key=lambda s: (s.session_date, s.id or 0))
    return _measure_recordings(db, child, sessions, _therapist_codes(db), task, person_roles)


#: Columns of a flat measures row before the measure values.
ID_COLUMNS = ("session_id", "date", "child", "therapist", "recording_id", "run_id", "backend",
              "placement", "quality_flags")


def measure_columns() -> list[str]:
    """Measure keys in table order: the child's, the therapist's, then the pair's."""
    return ([f"child.{m.key}" for m in PERSON_MEASURES]
            + [f"therapist.{m.key}" for m in PERSON_MEASURES]
            + [m.key for m in SESSION_MEASURES])


def flat_rows(results: Sequence[RecordingMeasures]) -> list[dict[str, object]]:
    """One dict per recording: ID_COLUMNS then every measure (None where undefined)."""
    rows = []
    for r in results:
        row: dict[str, object] = {
            "session_id": r.session.id, "date": r.day.isoformat(), "child": r.child_code,
            "therapist": r.therapist_code, "recording_id": r.recording.id, "run_id": r.run.id,
            "backend": f"{r.run.backend} {r.run.backend_version}".strip(),
            "placement": str(r.run.placement),
            "quality_flags": " ".join(r.measures.quality.flags),
        }
        for key in measure_columns():
            value = r.measures.values.get(key, float("nan"))
            row[key] = None if value is None or not math.isfinite(value) else float(value)
        rows.append(row)
    return rows


def column_unit(column: str) -> str:
    try:
        return measure_def(column).unit
    except KeyError:
        return ""


def write_csv(results: Sequence[RecordingMeasures], path: str | os.PathLike[str]) -> Path:
    """The flat rows as CSV (UTF-8, header with units), written whole or not at all."""
    target = Path(path).expanduser()
    if not target.parent.is_dir():
        raise InvalidInput(f"The folder {target.parent} does not exist; choose another CSV path.")
    rows = flat_rows(results)
    columns = [*ID_COLUMNS, *measure_columns()]
    header = [f"{c} [{column_unit(c)}]" if column_unit(c) else c for c in columns]
    fd, tmp = tempfile.mkstemp(prefix=".measures-", suffix=".csv", dir=target.parent)
    try:
        with os.fdopen(fd, "w", newline="", encoding="utf-8") as fh:
            writer = csv.writer(fh)
            writer.writerow(header)
            for row in rows:
                writer.writerow(["" if row[c] is None else row[c] for c in columns])
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)  # an ordinary file, not mkstemp's private 0600
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return target
