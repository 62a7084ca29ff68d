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
from clinic_app.domain.sentence import Sentence
from clinic_app.io.atomic import atomic_path
from clinic_app.io.outputs import check_output_path, database_files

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
                    "The backup of {source} failed its integrity check; nothing was written.",
                    source=source,
                    details=str(verdict),
                )
            dst.execute("PRAGMA journal_mode=DELETE")  # one self-contained file, no -wal beside it
        finally:
            dst.close()
    finally:
        src.close()


def clinic_files(db: Database) -> list[tuple[str, str]]:
    """(path, words) of the files no output may replace: the SQLite database with its journal
    files (when the database is a file) and every recording the database has imported."""
    from sqlalchemy import select

    from clinic_app.persistence import models as m

    out: list[tuple[str, str]] = []
    url = make_url(db.url)
    if url.get_backend_name() == "sqlite" and url.database and url.database != ":memory:":
        out += [(str(p), "the clinic database (or one of its journal files)")
                for p in database_files(url.database)]
    with db.session(write=False) as s:
        for rid, sid, path in s.execute(select(m.RecordingRow.id, m.RecordingRow.session_id,
                                               m.RecordingRow.file_path)):
            out.append((path, f"recording {rid} of session {sid}"))
    return out


def _copy_whole(source: Path, dest: Path) -> None:
    """SQLite's online backup of `source` into `dest`, whole or not at all (no journal left)."""
    with atomic_path(dest) as partial:
        try:
            _copy(source, partial)
        finally:
            partial.with_name(partial.name + "-journal").unlink(missing_ok=True)


def backup_database(db: Database, destination: str | os.PathLike[str], *,
                    overwrite: bool = False) -> Path:
    """Copy the open database to `destination` (a new file unless `overwrite`); returns it."""
    source = sqlite_path(db)
    dest = check_output_path(destination, overwrite=overwrite, what="the backup",
                             example="clinic-backup.sqlite3", protected=clinic_files(db))
    try:
        _copy_whole(source, dest)
    except sqlite3.Error as exc:
        raise DatabaseError("The backup to {dest} failed: {exc}.", dest=dest, exc=exc, details=repr(exc)) from exc
    return dest


#: Tables every clinic database has had since the first schema; a backup without them is not one.
CLINIC_TABLES = frozenset({"patients", "height_records", "therapy_sessions", "recordings",
                           "processing_runs", "skeleton_tracks", "skeleton_chunks"})


def check_backup(backup: str | os.PathLike[str]) -> str:
    """The schema revision of a valid clinic backup; InvalidInput (nothing changed) otherwise.

    Valid means: a SQLite file that passes `PRAGMA integrity_check`, at one schema revision
    this clinic_app knows (not a newer one), holding the clinic's tables.
    """
    from clinic_app.domain.errors import DatabaseTooNew
    from clinic_app.persistence import migrate

    source = Path(backup).expanduser()
    if not source.is_file():
        raise InvalidInput("The backup {source} does not exist (or is not a file). Nothing was "
                           "changed.", source=source)
    name = source.name
    try:
        probe = sqlite3.connect(f"file:{source.resolve().as_posix()}?mode=ro", uri=True)
        try:
            verdict = probe.execute("PRAGMA integrity_check").fetchone()[0]
            tables = {r[0] for r in probe.execute(
                "SELECT name FROM sqlite_master WHERE type = 'table'")}
            revisions = ([r[0] for r in probe.execute("SELECT version_num FROM alembic_version")]
                         if "alembic_version" in tables else [])
        finally:
            probe.close()
    except sqlite3.Error as exc:
        raise InvalidInput("{name} is not a clinic database backup (not a readable SQLite "
                           "file). Nothing was changed.", name=name, details=str(exc)) from exc
    if verdict != "ok":
        raise InvalidInput("{name} is damaged (it fails SQLite's integrity check); it cannot "
                           "be restored. Nothing was changed.",
                           name=name, details=str(verdict))
    missing = sorted(CLINIC_TABLES - tables)
    if len(revisions) != 1 or missing:
        raise InvalidInput("{name} is not a clinic database backup (missing: {value}). Nothing "
                           "was changed.",
                           name=name, value=', '.join(missing) or 'its schema revision')
    known = migrate.script_directory()
    try:
        found = known.get_revision(revisions[0])
    except Exception:  # noqa: BLE001 - alembic raises several kinds for an unknown id
        found = None
    if found is None:
        raise DatabaseTooNew(
            "{name} was written by a newer version of clinic_app (schema {revisions}); install "
            "that version or newer to restore it. Nothing was changed.",
            name=name, revisions=revisions[0])
    return revisions[0]


def safety_copy_path(target: Path, why: str) -> Path:
    """A new file name beside the database for the copy kept before it is replaced."""
    import datetime as dt

    stamp = dt.datetime.now().strftime("%Y%m%dT%H%M%S")
    candidate = target.with_name(f"{target.stem}.before-{why}-{stamp}.sqlite3")
    n = 1
    while candidate.exists():
        n += 1
        candidate = target.with_name(f"{target.stem}.before-{why}-{stamp}-{n}.sqlite3")
    return candidate


def keep_safety_copy(target: Path, why: str) -> Path | None:
    """Back up the database at `target` beside it before it is replaced; None if it is empty."""
    if not target.is_file() or target.stat().st_size == 0:
        return None
    dest = safety_copy_path(target, why)
    try:
        _copy_whole(target, dest)
    except sqlite3.Error as exc:
        raise DatabaseError("The database could not be copied to {dest} before it is replaced; "
                            "nothing was changed: {exc}.",
                            dest=dest, exc=exc, details=repr(exc)) from exc
    return dest


def restore_database(backup: str | os.PathLike[str], target_url: str) -> tuple[Path, Path | None]:
    """Replace the SQLite database at `target_url` with `backup`: (target, safety copy).

    The backup is checked whole first (check_backup); then the current database is copied
    beside itself (`NAME.before-restore-<time>.sqlite3`, itself a valid backup: restoring it
    undoes the restore); only then is the target overwritten, with the online backup API, so
    connections elsewhere see either the old or the new contents.
    """
    from clinic_app.persistence.database import Database, create_db_engine, normalise_url

    check_backup(backup)
    source = Path(backup).expanduser().resolve()
    url = normalise_url(target_url)
    engine = create_db_engine(url)
    try:
        target = sqlite_path(Database(url, engine))
    finally:
        engine.dispose()
    if target.exists() and source.samefile(target):
        raise InvalidInput("That backup is the clinic database itself; nothing was changed.")
    safety = keep_safety_copy(target, "restore")
    try:
        src = sqlite3.connect(f"file:{source.as_posix()}?mode=ro", uri=True)
        try:
            dst = sqlite3.connect(target, timeout=30)
            try:
                src.backup(dst, pages=PAGES_PER_STEP)
            finally:
                dst.close()
        finally:
            src.close()
    except sqlite3.Error as exc:
        where = Sentence(" The previous contents are in {safety}.", safety=safety) if safety else ""
        raise DatabaseError("The restore failed: {exc}.{where}", exc=exc, where=where,
                            details=repr(exc)) from exc
    return target, safety
