"""Patients (children and therapists, by pseudonymous code) and their heights over time."""

from __future__ import annotations

import datetime as dt
import enum
from dataclasses import dataclass

#: Heights a person in the clinic can have, in metres (a toddler to a very tall adult).
MIN_HEIGHT_M = 0.45
MAX_HEIGHT_M = 2.30


class Role(enum.StrEnum):
    CHILD = "child"
    THERAPIST = "therapist"


class Sex(enum.StrEnum):
    FEMALE = "female"
    MALE = "male"
    OTHER = "other"


class HeightSource(enum.StrEnum):
    MEASURED = "measured"
    REPORTED = "reported"


@dataclass(frozen=True)
class Patient:
    """A person in the therapy sessions, known only by a pseudonymous code (e.g. "C017")."""

    id: int | None
    code: str
    role: Role
    birth_year_month: str | None = None  # "YYYY-MM"
    sex: Sex | None = None
    notes: str = ""
    archived: bool = False
    created_at: dt.datetime | None = None
    updated_at: dt.datetime | None = None


@dataclass(frozen=True)
class HeightRecord:
    """A height measured (or reported by a parent) on a date; children grow, so there are many."""

    id: int | None
    patient_id: int
    measured_on: dt.date
    height_m: float
    source: HeightSource = HeightSource.MEASURED


def height_on(records: list[HeightRecord], day: dt.date) -> HeightRecord | None:
    """The height valid on `day`: the latest record on or before it, else the earliest after.

    A session before the first measurement uses the first one (the closest we have).
    """
    if not records:
        return None
    ordered = sorted(records, key=lambda r: (r.measured_on, r.id or 0))
    before = [r for r in ordered if r.measured_on <= day]
    return before[-1] if before else ordered[0]
