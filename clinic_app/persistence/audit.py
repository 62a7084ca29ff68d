"""The audit log of changes to patient data, written in the same transaction as the change."""

from __future__ import annotations

import datetime as dt
from dataclasses import dataclass
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from clinic_app.persistence import models as m
from clinic_app.persistence.convert import jsonable


@dataclass(frozen=True)
class AuditEntry:
    """One change: when (naive UTC), to what (entity, id, patient), and before/after as JSON."""

    id: int
    at: dt.datetime
    patient_code: str | None
    entity: str
    entity_id: int | None
    action: str  # "create" | "update" | "delete" | "archive" | "restore"
    before: dict[str, Any] | None
    after: dict[str, Any] | None


def record(
    session: Session,
    *,
    entity: str,
    entity_id: int | None,
    action: str,
    patient_code: str | None,
    before: Any = None,
    after: Any = None,
) -> None:
    """Add an audit row to `session` (committed or rolled back with the change itself)."""
    session.add(
        m.AuditRow(
            at=m.utcnow(),
            patient_code=patient_code,
            entity=entity,
            entity_id=entity_id,
            action=action,
            before=jsonable(before) if before is not None else None,
            after=jsonable(after) if after is not None else None,
        )
    )


def entries(session: Session, patient_code: str | None = None) -> list[AuditEntry]:
    """Audit entries, oldest first; only one patient's where `patient_code` is given."""
    stmt = select(m.AuditRow).order_by(m.AuditRow.id)
    if patient_code is not None:
        stmt = stmt.where(m.AuditRow.patient_code == patient_code)
    return [
        AuditEntry(
            id=r.id,
            at=r.at,
            patient_code=r.patient_code,
            entity=r.entity,
            entity_id=r.entity_id,
            action=r.action,
            before=r.before,
            after=r.after,
        )
        for r in session.scalars(stmt)
    ]
