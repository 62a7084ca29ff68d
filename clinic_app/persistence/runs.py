"""Processing runs: status, progress and resume state (re-exported by repositories)."""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from clinic_app.domain.errors import InvalidInput, NotFound
from clinic_app.domain.processing import PlacementMethod, ProcessingRun, RunStatus
from clinic_app.domain.run_identity import identity_key
from clinic_app.persistence import convert
from clinic_app.persistence import models as m

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database

RESUMABLE = (RunStatus.RUNNING.value, RunStatus.CANCELLED.value, RunStatus.FAILED.value)


def parameters_key(parameters: Mapping[str, Any]) -> str:
    """Canonical JSON of the parameters that change a run's result (domain.run_identity):
    runs with equal keys give the same result, however they were executed."""
    try:
        return identity_key(parameters)
    except TypeError as exc:
        raise InvalidInput(
            "Processing parameters must be plain numbers, text, lists or mappings.",
            details=str(exc),
        ) from exc


def _plain_json(value: Any) -> Any:
    """numpy scalars and arrays inside a resume state, as the JSON numbers and lists they hold."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON")


def resume_state_json(state: Mapping[str, Any] | None) -> dict[str, Any] | None:
    """A resume state as plain JSON (numpy values converted), or InvalidInput if it is not."""
    if state is None:
        return None
    try:
        return json.loads(json.dumps(dict(state), default=_plain_json))
    except (TypeError, ValueError) as exc:
        raise InvalidInput(
            "The processing resume state must be plain JSON data; nothing was stored.",
            details=str(exc),
        ) from exc


def run_row(session: Session, run_id: int, *, lock: bool = False) -> m.RunRow:
    stmt = select(m.RunRow).where(m.RunRow.id == run_id)
    if lock:
        stmt = stmt.with_for_update()
    row = session.scalars(stmt).one_or_none()
    if row is None:
        raise NotFound("There is no processing run {run_id}.", run_id=run_id)
    return row


class RunRepository:
    """Processing runs: one backend + placement method + parameters over one recording."""

    def __init__(self, db: Database) -> None:
        self.db = db

    def create_run(
        self,
        recording_id: int,
        backend: str,
        backend_version: str,
        placement: PlacementMethod | str,
        parameters: Mapping[str, Any],
    ) -> ProcessingRun:
        key = parameters_key(parameters)  # refuses what is not plain JSON
        stored = json.loads(json.dumps(dict(parameters), sort_keys=True))
        placement = PlacementMethod(placement)
        with self.db.session() as s:
            if s.get(m.RecordingRow, recording_id) is None:
                raise NotFound("There is no recording {recording_id}; import it first.",
                               recording_id=recording_id)
            row = m.RunRow(
                recording_id=recording_id,
                backend=backend,
                backend_version=backend_version,
                placement=placement.value,
                parameters=stored,
                parameters_key=key,
                status=RunStatus.PENDING.value,
                frames_done=0,
            )
            s.add(row)
            s.flush()
            return convert.run(row)

    def get_run(self, run_id: int) -> ProcessingRun:
        with self.db.session(write=False) as s:
            return convert.run(run_row(s, run_id))

    def runs_for_recording(self, recording_id: int) -> list[ProcessingRun]:
        with self.db.session(write=False) as s:
            rows = s.scalars(
                select(m.RunRow).where(m.RunRow.recording_id == recording_id).order_by(m.RunRow.id)
            )
            return [convert.run(r) for r in rows]

    def find_resumable_run(
        self,
        recording_id: int,
        backend: str,
        placement: PlacementMethod | str,
        parameters: Mapping[str, Any],
    ) -> ProcessingRun | None:
        """The newest unfinished run with the same backend, placement and result-changing
        parameters (parameters_key; compared on the stored parameters, since the key column of a
        run stored by an older version covered every parameter)."""
        key = parameters_key(parameters)
        stmt = (
            select(m.RunRow)
            .join(m.RecordingRow, m.RecordingRow.id == m.RunRow.recording_id)
            .where(
                m.RunRow.recording_id == recording_id,
                m.RunRow.backend == backend,
                m.RunRow.placement == PlacementMethod(placement).value,
                m.RunRow.status.in_(RESUMABLE),
                m.RunRow.frames_done < m.RecordingRow.frame_count,
            )
            .order_by(m.RunRow.id.desc())
        )
        with self.db.session(write=False) as s:
            for row in s.scalars(stmt):
                if parameters_key(row.parameters) == key:
                    return convert.run(row)
            return None

    def set_status(
        self,
        run_id: int,
        status: RunStatus | str,
        *,
        error: str | None = None,
        fps_measured: float | None = None,
    ) -> ProcessingRun:
        """Move a run to `status`: RUNNING stamps started_at (first start), others finished_at."""
        status = RunStatus(status)
        with self.db.session() as s:
            row = run_row(s, run_id, lock=True)
            now = m.utcnow()
            row.status = status.value
            if status is RunStatus.RUNNING:
                row.started_at = row.started_at or now
                row.finished_at = None
                row.error = None
            elif status in (RunStatus.DONE, RunStatus.FAILED, RunStatus.CANCELLED):
                row.finished_at = now
            if error is not None:
                row.error = error
            if fps_measured is not None:
                row.fps_measured = float(fps_measured)
            s.flush()
            return convert.run(row)

    def get_resume_state(self, run_id: int) -> dict[str, Any] | None:
        with self.db.session(write=False) as s:
            state = run_row(s, run_id).resume_state
            return dict(state) if state is not None else None

    def latest_done_run(self, recording_id: int) -> ProcessingRun | None:
        stmt = (
            select(m.RunRow)
            .where(m.RunRow.recording_id == recording_id, m.RunRow.status == RunStatus.DONE.value)
            .order_by(m.RunRow.finished_at.desc(), m.RunRow.id.desc())
            .limit(1)
        )
        with self.db.session(write=False) as s:
            row = s.scalars(stmt).first()
            return convert.run(row) if row is not None else None
