"""Ids of stored records: the dataclasses carry `id: int | None`, None until saved."""

from __future__ import annotations

from clinic_app.domain.errors import InvalidInput


def stored_id(value: int | None, what: str = "record") -> int:
    """The id of a record read from the database (never None there); refuses an unsaved one."""
    if value is None:
        raise InvalidInput("This {what} has not been saved yet.", what=what)
    return int(value)


#: The largest id every supported database stores (PostgreSQL INTEGER is 32-bit signed).
MAX_ID = 2**31 - 1


def parse_record_id(text: str, what: str = "id") -> int:
    """An id typed by the user: a whole number from 1 to MAX_ID, else InvalidInput.

    Checked here, not left to the database: SQLite raises OverflowError beyond 64 bits and
    PostgreSQL a NumericValueOutOfRange beyond 2**31, both unreadable to a therapist.
    """
    cleaned = text.strip()
    try:
        value = int(cleaned, 10)
    except ValueError:
        raise InvalidInput("The {what} {text!r} is not a number; give the number shown in the "
                           "list (e.g. 12).", what=what, text=text[:40]) from None
    if not 1 <= value <= MAX_ID:
        raise InvalidInput("The {what} {cleaned} is out of range: ids are whole numbers from 1 "
                           "to {max_id}. No record has it.",
                           what=what, cleaned=cleaned[:40], max_id=MAX_ID)
    return value
