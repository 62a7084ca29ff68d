"""Opening the clinic for a command: --db, else the settings' database, else CLINIC_DB_URL,
else the default file (services.clinic says the order, the same for the GUI)."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from clinic_app.services.clinic import Clinic, Database


def open_clinic(args: argparse.Namespace, *, upgrade: bool = True) -> Clinic:
    """The clinic of this command: the saved settings, the database the global --db names (or
    the settings'), the bundled pose backends. Upgraded to head unless told not to."""
    from clinic_app.services.clinic import Clinic

    return Clinic.open(getattr(args, "db", None), upgrade=upgrade)


def open_db(args: argparse.Namespace, *, upgrade: bool = True) -> Database:
    """The clinic's database, for commands that need nothing else of it."""
    return open_clinic(args, upgrade=upgrade).db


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
