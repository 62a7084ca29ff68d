"""The clinic database itself: its schema revision, upgrades, backups and restores.

The command line's `db` commands and the GUI's settings reach persistence through here only.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database
    from clinic_app.services.clinic import Clinic


def upgrade(db: Database) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Bring the database to this version's schema; (revisions before, revisions after)."""
    from clinic_app.persistence import migrate

    before = migrate.current_revisions(db)
    migrate.upgrade(db)
    return before, migrate.current_revisions(db)


def info(clinic: Clinic) -> dict[str, Any]:
    """Where the clinic's database and model folder are, and whether the schema is current."""
    from clinic_app.persistence import migrate

    db = clinic.db
    current = migrate.current_revisions(db)
    head = migrate.head_revision()
    return {"url": db.display_url, "dialect": db.engine.dialect.name, "revision": list(current),
            "head": head, "up_to_date": list(current) == [head],
            "model_dir": str(clinic.model_dir)}


def backup(db: Database, destination: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
    """Copy the open SQLite database to `destination`, safely while it is in use."""
    from clinic_app.persistence.backup import backup_database

    return backup_database(db, destination, overwrite=overwrite)


def check_backup(backup_file: str | os.PathLike[str]) -> None:
    """Refuse a file that is not a whole clinic database backup, before anything is asked."""
    from clinic_app.persistence.backup import check_backup as check

    check(backup_file)


def restore(backup_file: str | os.PathLike[str], db_url: str) -> tuple[Path, Path | None]:
    """Replace the SQLite database at `db_url` with `backup_file`, then open it once (a backup
    from an older clinic_app is upgraded). Returns (the database, the copy of its previous
    contents kept beside it, or None)."""
    from clinic_app.persistence.backup import restore_database
    from clinic_app.persistence.database import open_database

    target, safety = restore_database(backup_file, db_url)
    open_database(target).dispose()
    return target, safety
