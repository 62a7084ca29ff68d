"""Ids of stored records: the dataclasses carry `id: int | None`, None until saved."""

from __future__ import annotations

from clinic_app.domain.errors import InvalidInput


def stored_id(value: int | None, what: str = "record") -> int:
    """The id of a record read from the database (never None there); refuses an unsaved one."""
    if value is None:
        raise InvalidInput(f"This {what} has not been saved yet.")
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
        raise InvalidInput(f"The {what} {text[:40]!r} is not a number; give the number shown "
                           "in the list (e.g. 12).") from None
    if not 1 <= value <= MAX_ID:
        raise InvalidInput(f"The {what} {cleaned[:40]} is out of range: ids are whole numbers "
                           f"from 1 to {MAX_ID}. No record has it.")
    return value
