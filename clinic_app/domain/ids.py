"""Ids of stored records: the dataclasses carry `id: int | None`, None until saved."""

from __future__ import annotations

from clinic_app.domain.errors import InvalidInput


def stored_id(value: int | None, what: str = "record") -> int:
    """The id of a record read from the database (never None there); refuses an unsaved one."""
    if value is None:
        raise InvalidInput(f"This {what} has not been saved yet.")
    return int(value)
