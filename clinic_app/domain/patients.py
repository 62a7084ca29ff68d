"""Patients (children and therapists, by pseudonymous code) and their heights over time."""

from __future__ import annotations

import datetime as dt
import enum
import math
from dataclasses import dataclass

from clinic_app.domain.errors import InvalidInput

#: Heights a person in the clinic can have, in metres: a two-year-old (the youngest children in
#: therapy are about 0.8 m) with margin, to a very tall adult. The one range: records refuse a
#: height outside it where it is entered, and placement refuses the same range, so nothing
#: accepted at entry can fail mid-processing.
MIN_HEIGHT_M = 0.50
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


def check_height_m(value: object, *, advice: str = "give the standing height in metres, e.g. 1.12") -> float:
    """`value` as a height in metres, or InvalidInput whose sentence names the accepted range.

    A number that reads as centimetres (50-230) gets a hint to divide by 100.
    """
    try:
        h = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InvalidInput("The height {value!r} is not a number; {advice}.",
                           value=value, advice=advice) from None
    if not math.isfinite(h) or not MIN_HEIGHT_M <= h <= MAX_HEIGHT_M:
        hint = (" (it looks like centimetres: divide by 100)"
                if 100 * MIN_HEIGHT_M <= h <= 100 * MAX_HEIGHT_M else "")
        raise InvalidInput(
            "A height of {h:g} m is outside the accepted {min_height_m:.2f}-{max_height_m:.2f} "
            "m{hint}; {advice}.",
            h=h, min_height_m=MIN_HEIGHT_M, max_height_m=MAX_HEIGHT_M, hint=hint, advice=advice
        )
    return h


def height_on(records: list[HeightRecord], day: dt.date) -> HeightRecord | None:
    """The height valid on `day`: the latest record on or before it, else the earliest after.

    A session before the first measurement uses the first one (the closest we have).
    """
    if not records:
        return None
    ordered = sorted(records, key=lambda r: (r.measured_on, r.id or 0))
    before = [r for r in ordered if r.measured_on <= day]
    return before[-1] if before else ordered[0]
