"""Use case: the motor-skill measures of a session or of all of a child's sessions.

Measures are computed from the stored skeleton series of each recording's latest finished
processing run (raw series; the measures filter for themselves), with the child's height on the
session date for the bone-length check. The series are the record; the measures are a view of
them, computed once and then kept, by a key of everything they depend on (measures_key): in
memory for this process, and in the database (persistence.measures_store) for every later one,
so a report over twenty one-hour sessions reads them instead of computing them again. A role
correction, a new run, a changed height or a new MEASURES_VERSION changes the key, and the
measures are computed afresh.
"""

from __future__ import annotations

import csv
import datetime as dt
import hashlib
import json
import logging
import math
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from clinic_app.domain.errors import DatabaseError, InvalidInput, NotFound
from clinic_app.domain.patients import Patient
from clinic_app.domain.processing import ProcessingRun
from clinic_app.domain.sessions import SessionRecording, TherapySession
from clinic_app.domain.skeleton import TrackInfo
from clinic_app.domain.task import TaskContext
from clinic_app.io.atomic import atomic_write
from clinic_app.metrics.catalogue import PERSON_MEASURES, SESSION_MEASURES, measure_def
from clinic_app.metrics.session_measures import (
    MEASURES_VERSION,
    ROLES,
    SessionMeasures,
    compute_session_measures,
    measures_from_json,
    measures_to_json,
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
    #: cautions about who is who (metrics.quality.role_flags), beside measures.quality's
    role_flags: tuple[str, ...] = ()

    @property
    def flags(self) -> tuple[str, ...]:
        """Every quality flag of the recording: the reconstruction's, then the roles'."""
        return tuple(self.measures.quality.flags) + self.role_flags

    @property
    def day(self) -> dt.date:
        return self.session.session_date


def _therapist_codes(db: Database) -> dict[int, str]:
    from clinic_app.services import records

    return {p.id: p.code for p in records.list_patients(db, role="therapist",
                                                        include_archived=True) if p.id}


log = logging.getLogger(__name__)

#: Measures already computed or read in this process, by (database URL, measures_key); a report
#: made again from the GUI, or after changing only its notes, reuses them.
_CACHE: dict[tuple[str, str], SessionMeasures] = {}
CACHE_SIZE = 256


def measures_key(run: ProcessingRun, tracks: Sequence[TrackInfo], total_frames: int,
                 child_height_m: float | None, person_roles: Sequence[str]) -> str:
    """SHA-256 (hex) of what a run's measures depend on: the measure code's version, the stored
    run (its id, and when and how far it finished, in case an id is reused after a deletion),
    each track's role, manual role, valid frames and skeleton (a correction in review changes
    the measures), the recording's length in frames, the child's height in metres (exactly, as
    its float's hex) and whose measures were asked for."""
    facts = {
        "version": MEASURES_VERSION,
        "run": run.id,
        "finished_at": run.finished_at.isoformat() if run.finished_at else None,
        "frames_done": int(run.frames_done),
        "tracks": [[int(t.track_id), str(t.role), None if t.manual_role is None
                    else str(t.manual_role), int(t.frames_valid), str(t.convention)]
                   for t in sorted(tracks, key=lambda t: t.track_id)],
        "total_frames": int(total_frames),
        "child_height_m": None if child_height_m is None else float(child_height_m).hex(),
        "person_roles": [str(r) for r in person_roles],
    }
    text = json.dumps(facts, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _remember(key: tuple[str, str], measures: SessionMeasures) -> None:
    if len(_CACHE) >= CACHE_SIZE:
        _CACHE.pop(next(iter(_CACHE)))  # the oldest entry
    _CACHE[key] = measures


def clear_cache() -> None:
    """Forget measures kept in this process (as a new process would start); the stored ones
    stay (benchmarks time reading them)."""
    _CACHE.clear()


def _stored(db: Database, run_id: int, key: str) -> SessionMeasures | None:
    from clinic_app.persistence.measures_store import MeasuresRepository

    payload = MeasuresRepository(db).get(run_id, key)
    if payload is None:
        return None
    try:
        return measures_from_json(payload)
    except ValueError as exc:  # a payload of a form this version cannot read: compute again
        log.warning("Stored measures of run %s are unreadable (%s); computing them again.",
                    run_id, exc)
        return None


def _store(db: Database, run_id: int, key: str, measures: SessionMeasures) -> None:
    """Keep complete measures for later processes; a failure to store costs only speed."""
    from clinic_app.persistence.measures_store import MeasuresRepository

    try:
        MeasuresRepository(db).put(run_id, key, measures_to_json(measures))
    except (TypeError, InvalidInput, NotFound, DatabaseError) as exc:
        log.warning("The measures of run %s were not stored (%s); they will be computed "
                    "again next time.", run_id, exc)


def run_measures(db: Database, run: ProcessingRun, total_frames: int,
                 child_height_m: float | None, person_roles: Sequence[str] = ROLES
                 ) -> SessionMeasures:
    """The measures of one finished run: from memory, else from the database, else computed
    from its skeleton series and stored (only once complete: an error or a cancel while
    computing stores nothing)."""
    from clinic_app.persistence.repositories import SkeletonRepository

    if run.id is None:
        raise InvalidInput("Measures need a saved processing run.")
    skeletons = SkeletonRepository(db)
    key = measures_key(run, skeletons.tracks(run.id), total_frames, child_height_m,
                       person_roles)
    measures = _CACHE.get((db.url, key))
    if measures is None:
        measures = _stored(db, run.id, key)
        if measures is None:
            measures = compute_session_measures(
                skeletons.load_run_series(run.id), total_frames=total_frames,
                child_height_m=child_height_m, person_roles=person_roles,
                analysis_step=int((run.parameters or {}).get("analysis_step", 1) or 1))
            _store(db, run.id, key, measures)
        _remember((db.url, key), measures)
    return measures


def _measure_recordings(db: Database, child: Patient, sessions: Iterable[TherapySession],
                        therapists: dict[int, str], task: TaskContext | None = None,
                        person_roles: Sequence[str] = ROLES) -> list[RecordingMeasures]:
    from clinic_app.metrics.quality import role_flags
    from clinic_app.persistence.repositories import RunRepository, SkeletonRepository
    from clinic_app.services import records

    runs = RunRepository(db)
    out: list[RecordingMeasures] = []
    sessions = list(sessions)
    for k, session in enumerate(sessions):
        if task is not None:
            task.check_cancelled()
            task.progress(0.9 * k / max(1, len(sessions)),
                          "Measures of the session of {date}",
                          date=session.session_date.isoformat())
        height = records.height_on_date(db, child.id, session.session_date) if child.id else None
        for recording in records.list_recordings(db, session.id, include_archived=True):
            if recording.id is None:
                continue
            run = runs.latest_done_run(recording.id)
            if run is None or run.id is None:
                continue
            measures = run_measures(db, run, recording.frame_count,
                                    height.height_m if height else None, person_roles)
            tracks = SkeletonRepository(db).tracks(run.id)
            out.append(RecordingMeasures(
                session=session, child_code=child.code,
                therapist_code=therapists.get(session.therapist_id or -1),
                recording=recording, run=run,
                child_height_m=height.height_m if height else None, measures=measures,
                role_flags=role_flags(tracks)))
    return out


def session_measures(db: Database, session_id: int, *,
                     include_archived: bool = False) -> list[RecordingMeasures]:
    """The measures of each processed recording of one session (empty if none is processed);
    an archived child's session is refused with a sentence unless `include_archived`."""
    from clinic_app.services import records
    from clinic_app.services.archived import refuse_archived

    session = records.get_session(db, session_id)
    child = next(p for p in records.list_patients(db, include_archived=True)
                 if p.id == session.child_id)
    refuse_archived(child, include_archived, "measures")
    return _measure_recordings(db, child, [session], _therapist_codes(db))


def child_measures(db: Database, child_code: str, date_from: dt.date | None = None,
                   date_to: dt.date | None = None, task: TaskContext | None = None,
                   person_roles: Sequence[str] = ROLES, *,
                   include_archived: bool = False) -> list[RecordingMeasures]:
    """The measures of every processed recording of a child's sessions in [from, to], by date.

    person_roles: whose own measures (ranges, smoothness, activity) to compute; the pair's and
    the recording's are always computed. An archived child is refused with a sentence unless
    `include_archived` (services.archived).
    """
    from clinic_app.services import records
    from clinic_app.services.archived import refuse_archived

    if date_from and date_to and date_from > date_to:
        raise InvalidInput(
            "The start date {date_from} is after the end date {date_to}; swap them.",
            date_from=date_from.isoformat(), date_to=date_to.isoformat()
        )
    child = records.get_patient(db, child_code)
    if child.role.value != "child":
        raise InvalidInput("{child_code} is a {role_value}: measures and reports follow a "
                           "child; give the code of a child of the sessions.",
                           child_code=child.code, role_value=child.role.value)
    refuse_archived(child, include_archived, "measures and reports")
    sessions = [s for s in records.list_sessions(db, child.code, include_archived=True)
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
            "quality_flags": " ".join(r.flags),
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


def write_csv(results: Sequence[RecordingMeasures], path: str | os.PathLike[str], *,
              db: Database, overwrite: bool = False) -> Path:
    """The flat rows as CSV (UTF-8, header with units), written whole or not at all.

    `db` is the database the results came from: the CSV never goes over it or a recording.
    """
    from clinic_app.services.outputs import checked_output

    target = checked_output(db, path, overwrite=overwrite, what="the CSV of measures",
                            example="measures.csv")
    rows = flat_rows(results)
    columns = [*ID_COLUMNS, *measure_columns()]
    header = [f"{c} [{column_unit(c)}]" if column_unit(c) else c for c in columns]
    with atomic_write(target, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(header)
        for row in rows:
            writer.writerow(["" if row[c] is None else row[c] for c in columns])
    return target
