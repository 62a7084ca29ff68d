"""Recording claims on a shared database: one worker of a cluster per recording, with a lease.

A claim is one conditional UPDATE of the recording's row (free, released, or its lease over):
PostgreSQL re-checks the condition on the row a concurrent claimer has just changed, and SQLite
runs one writer at a time, so of two workers racing for a recording exactly one sees a row
changed. The holder renews its lease while it works; a worker that dies stops renewing, and
once the lease is over another worker takes the recording over (its run resumes where the dead
one's last commit left it). Times are the workers' own clocks in UTC: the machines of a
cluster must agree within a few seconds (NTP), far less than a lease.
"""

from __future__ import annotations

import datetime as dt
from typing import TYPE_CHECKING

from sqlalchemy import and_, or_, select, update
from sqlalchemy.exc import IntegrityError

from clinic_app.domain.claims import RecordingClaim
from clinic_app.domain.errors import NotFound
from clinic_app.persistence import models as m

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database


def _claim(row: m.RecordingClaimRow) -> RecordingClaim:
    return RecordingClaim(
        recording_id=row.recording_id, worker=row.worker, claimed_at=row.claimed_at,
        lease_until=row.lease_until, claims=int(row.claims or 0), taken_from=row.taken_from,
        released_by=row.released_by, released_at=row.released_at, outcome=row.outcome,
        run_id=row.run_id)


class ClaimRepository:
    """Claims of recordings by the workers of a cluster (table recording_claims)."""

    def __init__(self, db: Database) -> None:
        self.db = db

    def _ensure_row(self, recording_id: int) -> None:
        """The recording's claim row, made unclaimed if it is not there yet."""
        with self.db.session(write=False) as s:
            if s.get(m.RecordingClaimRow, recording_id) is not None:
                return
            if s.get(m.RecordingRow, recording_id) is None:
                raise NotFound("There is no recording {recording_id}; import it first.",
                               recording_id=recording_id)
        try:
            with self.db.session() as s:
                s.add(m.RecordingClaimRow(recording_id=recording_id, claims=0))
        except IntegrityError:
            pass  # another worker made it first: the same unclaimed row

    def claim(self, recording_id: int, worker: str, lease_s: float) -> RecordingClaim | None:
        """Take the recording for `worker` for `lease_s` seconds; None if another holds it."""
        self._ensure_row(recording_id)
        now = m.utcnow()
        row = m.RecordingClaimRow
        with self.db.session() as s:
            previous = s.execute(select(row.worker, row.lease_until)
                                 .where(row.recording_id == recording_id)).one()
            taken = s.execute(
                update(row)
                .where(row.recording_id == recording_id,
                       or_(row.worker.is_(None), row.lease_until.is_(None),
                           row.lease_until < now),
                       # the holder read above, so that taken_from names the one replaced
                       row.worker.is_(None) if previous.worker is None
                       else and_(row.worker == previous.worker,
                                 row.lease_until == previous.lease_until))
                .values(worker=worker, claimed_at=now,
                        lease_until=now + dt.timedelta(seconds=float(lease_s)),
                        claims=row.claims + 1, taken_from=previous.worker)
            )
            if int(getattr(taken, "rowcount", 0) or 0) != 1:
                return None
        return self.get(recording_id)

    def renew(self, recording_id: int, worker: str, lease_s: float) -> bool:
        """Extend `worker`'s lease; False if it no longer holds the recording."""
        row = m.RecordingClaimRow
        with self.db.session() as s:
            done = s.execute(
                update(row).where(row.recording_id == recording_id, row.worker == worker)
                .values(lease_until=m.utcnow() + dt.timedelta(seconds=float(lease_s))))
            return int(getattr(done, "rowcount", 0) or 0) == 1

    def release(self, recording_id: int, worker: str, outcome: str,
                run_id: int | None = None) -> bool:
        """Give the recording back with how its work ended; False if `worker` did not hold it."""
        row = m.RecordingClaimRow
        values: dict[str, object] = {
            "worker": None, "lease_until": None, "released_by": worker,
            "released_at": m.utcnow(), "outcome": outcome}
        if run_id is not None:
            values["run_id"] = run_id
        with self.db.session() as s:
            done = s.execute(update(row).where(row.recording_id == recording_id,
                                               row.worker == worker).values(**values))
            return int(getattr(done, "rowcount", 0) or 0) == 1

    def get(self, recording_id: int) -> RecordingClaim | None:
        with self.db.session(write=False) as s:
            got = s.get(m.RecordingClaimRow, recording_id)
            return None if got is None else _claim(got)

    def all(self) -> list[RecordingClaim]:
        with self.db.session(write=False) as s:
            rows = s.scalars(select(m.RecordingClaimRow)
                             .order_by(m.RecordingClaimRow.recording_id))
            return [_claim(r) for r in rows]
