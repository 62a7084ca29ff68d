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


def add_json(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
