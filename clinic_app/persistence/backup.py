"""Backups of a SQLite clinic database with SQLite's online backup API.

The online backup copies a consistent snapshot page by page while the application may still be
reading and writing (a plain file copy of a WAL database can miss committed pages still in the
-wal file). The copy is written beside its destination and renamed into place only once it is
complete and passes `PRAGMA integrity_check`, so a failed backup never leaves a partial file.
"""

from __future__ import annotations

import os
import sqlite3
from pathlib import Path
from typing import TYPE_CHECKING

from sqlalchemy.engine import make_url

from clinic_app.domain.errors import DatabaseError, InvalidInput
from clinic_app.io.atomic import atomic_path

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database

#: Pages copied per step; between steps other connections may write.
PAGES_PER_STEP = 1024


def sqlite_path(db: Database) -> Path:
    """The file of a SQLite database, or InvalidInput for another backend."""
    url = make_url(db.url)
    if url.get_backend_name() != "sqlite" or not url.database or url.database == ":memory:":
        raise InvalidInput(
            "Backups from clinic-app work for the SQLite database file; for PostgreSQL use the "
            "server's own tools (pg_dump)."
        )
    return Path(url.database)


def _copy(source: Path, destination: Path) -> None:
    src = sqlite3.connect(f"file:{source.as_posix()}?mode=ro", uri=True)
    try:
        dst = sqlite3.connect(destination)
        try:
            src.backup(dst, pages=PAGES_PER_STEP)
            verdict = dst.execute("PRAGMA integrity_check").fetchone()[0]
            if verdict != "ok":
                raise DatabaseError(
                    f"The backup of {source} failed its integrity check; nothing was written.",
                    details=str(verdict),
                )
            dst.execute("PRAGMA journal_mode=DELETE")  # one self-contained file, no -wal beside it
        finally:
            dst.close()
    finally:
        src.close()


def backup_database(db: Database, destination: str | os.PathLike[str], *,
                    overwrite: bool = False) -> Path:
    """Copy the open database to `destination` (a new file unless `overwrite`); returns it."""
    source = sqlite_path(db)
    dest = Path(destination).expanduser().resolve()
    if dest == source.resolve():
        raise InvalidInput("The backup must go to another file than the database itself.")
    if dest.exists() and not overwrite:
        raise InvalidInput(f"{dest} already exists; choose a new file name or pass --overwrite.")
    if not dest.parent.is_dir():
        raise InvalidInput(f"The folder {dest.parent} does not exist.")
    try:
        with atomic_path(dest) as partial:
            try:
                _copy(source, partial)
            finally:
                partial.with_name(partial.name + "-journal").unlink(missing_ok=True)
    except sqlite3.Error as exc:
        raise DatabaseError(f"The backup to {dest} failed: {exc}.", details=repr(exc)) from exc
    return dest


def restore_database(backup: str | os.PathLike[str], target_url: str) -> Path:
    """Replace the SQLite database at `target_url` with the contents of `backup`.

    The backup is checked first (readable, a clinic database); the target is overwritten with
    the online backup API, so connections elsewhere see either the old or the new contents.
    """
    from clinic_app.persistence.database import Database, create_db_engine, normalise_url

    source = Path(backup).expanduser().resolve()
    if not source.is_file():
        raise InvalidInput(f"The backup {source} does not exist.")
    try:
        probe = sqlite3.connect(f"file:{source.as_posix()}?mode=ro", uri=True)
        try:
            probe.execute("SELECT version_num FROM alembic_version").fetchall()
        finally:
            probe.close()
    except sqlite3.Error as exc:
        raise InvalidInput(f"{source.name} is not a clinic database backup.") from exc
    url = normalise_url(target_url)
    target = sqlite_path(Database(url, create_db_engine(url)))
    src = sqlite3.connect(f"file:{source.as_posix()}?mode=ro", uri=True)
    try:
        dst = sqlite3.connect(target, timeout=30)
        try:
            src.backup(dst, pages=PAGES_PER_STEP)
        finally:
            dst.close()
    finally:
        src.close()
    return target
