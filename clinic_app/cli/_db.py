"""Opening the clinic database for a command: --db, else CLINIC_DB_URL, else the default file."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database


def open_db(args: argparse.Namespace, *, upgrade: bool = True) -> Database:
    """The database named by the global --db option (upgraded to head unless told not to)."""
    from clinic_app.persistence.database import open_database

    return open_database(getattr(args, "db", None), upgrade=upgrade)


def record_id(text: str) -> int:
    """argparse type for a record id: refused with a sentence (exit 2) beyond the stored range."""
    from clinic_app.domain.errors import InvalidInput
    from clinic_app.domain.ids import parse_record_id

    try:
        return parse_record_id(text)
    except InvalidInput as exc:
        raise argparse.ArgumentTypeError(exc.user_message) from None


def add_json(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
