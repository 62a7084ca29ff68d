"""Stored motor-skill measures of processing runs (table run_measures).

The measures of a run are a function of its stored skeleton series and a few facts about it
(services.measures builds the key from them). Computing them for an hour of two people takes
seconds; reading them back takes a millisecond, so a report over many long sessions reads
what an earlier report stored. The payload is plain JSON data (metrics.session_measures
.measures_to_json); this module neither builds nor interprets it.

Each call is one short unit of work. `put` is an upsert in one transaction: a concurrent
writer of the same (run, key) leaves one complete row, never two or half of one.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from sqlalchemy import delete, func, select
from sqlalchemy.dialects.postgresql import insert as pg_insert
from sqlalchemy.dialects.sqlite import insert as sqlite_insert
from sqlalchemy.exc import SQLAlchemyError

from clinic_app.domain.errors import DatabaseError, InvalidInput, NotFound
from clinic_app.persistence import models as m

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database

#: Keys kept per run: a report asks for the child's measures and `clinic-app metrics` for both
#: people's, so a few live keys are normal; older ones (before a role correction, a changed
#: height or a new MEASURES_VERSION) are deleted as newer ones are stored.
KEEP_PER_RUN = 4
KEY_LENGTH = 64  # a SHA-256 in hex


class MeasuresRepository:
    """get/put of a run's measures by key; plain JSON data in and out."""

    def __init__(self, db: Database) -> None:
        self.db = db

    def get(self, run_id: int, key: str) -> dict[str, Any] | None:
        """The payload stored for (run, key), or None if none is."""
        with self.db.session(write=False) as s:
            payload = s.scalars(select(m.RunMeasuresRow.payload).where(
                m.RunMeasuresRow.run_id == run_id, m.RunMeasuresRow.key == key)).one_or_none()
        return dict(payload) if payload is not None else None

    def keys(self, run_id: int) -> list[str]:
        """The keys stored for a run, oldest first (for tests and housekeeping)."""
        with self.db.session(write=False) as s:
            return list(s.scalars(select(m.RunMeasuresRow.key)
                                  .where(m.RunMeasuresRow.run_id == run_id)
                                  .order_by(m.RunMeasuresRow.computed_at, m.RunMeasuresRow.id)))

    def count(self) -> int:
        with self.db.session(write=False) as s:
            return int(s.scalar(select(func.count()).select_from(m.RunMeasuresRow)) or 0)

    def put(self, run_id: int, key: str, payload: Mapping[str, Any]) -> None:
        """Store (or replace) the payload of (run, key) and drop the run's oldest keys beyond
        KEEP_PER_RUN, in one transaction. NotFound if the run does not exist (any more);
        InvalidInput if the payload is not strict JSON (NaN must be encoded by the caller);
        DatabaseError if the database refuses the write (read-only file, lost server)."""
        if len(key) != KEY_LENGTH:
            raise InvalidInput("A stored-measures key is {key_length} characters, not {key}.",
                               key_length=KEY_LENGTH, key=len(key))
        try:
            data = json.loads(json.dumps(dict(payload), allow_nan=False))
        except (TypeError, ValueError) as exc:
            raise InvalidInput("Measures can be stored only as plain JSON data; nothing was "
                               "stored.", details=str(exc)) from exc
        now = m.utcnow()
        try:
            with self.db.session() as s:
                if s.scalar(select(m.RunRow.id).where(m.RunRow.id == run_id)) is None:
                    raise NotFound("There is no processing run {run_id}; its measures were not "
                                   "stored.", run_id=run_id)
                values = {"run_id": run_id, "key": key, "payload": data, "computed_at": now}
                if s.get_bind().dialect.name == "postgresql":
                    pg = pg_insert(m.RunMeasuresRow).values(**values)
                    s.execute(pg.on_conflict_do_update(
                        constraint="uq_run_measures_run_key",
                        set_={"payload": pg.excluded.payload, "computed_at": pg.excluded.computed_at}))
                else:  # SQLite (the only other backend the app opens)
                    lite = sqlite_insert(m.RunMeasuresRow).values(**values)
                    s.execute(lite.on_conflict_do_update(
                        index_elements=["run_id", "key"],
                        set_={"payload": lite.excluded.payload,
                              "computed_at": lite.excluded.computed_at}))
                stale = list(s.scalars(
                    select(m.RunMeasuresRow.id).where(m.RunMeasuresRow.run_id == run_id)
                    .order_by(m.RunMeasuresRow.computed_at.desc(), m.RunMeasuresRow.id.desc())
                    .offset(KEEP_PER_RUN)))
                if stale:
                    s.execute(delete(m.RunMeasuresRow).where(m.RunMeasuresRow.id.in_(stale)))
        except SQLAlchemyError as exc:
            raise DatabaseError("The measures of run {run_id} could not be stored; nothing was "
                                "changed.", run_id=run_id, details=str(exc)) from exc
