"""Schema migrations from code: upgrade at start-up, refuse a database newer than this app.

The Alembic scripts live in migrations/ at the repository root; a wheel carries them as data
files under <prefix>/share/clinic_app/migrations (pyproject's data-files), and a frozen build
next to the executable. alembic.ini at the root serves developers who run
`alembic revision --autogenerate`.

This module knows engines, not the Database class: persistence.database imports it to upgrade
at start-up, and nothing here imports database (no import circle). Every function takes
anything with an `engine` (a Database).
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Protocol

from alembic import command
from alembic.config import Config
from alembic.runtime.migration import MigrationContext
from alembic.script import ScriptDirectory
from alembic.util.exc import CommandError
from sqlalchemy import Connection, Engine

from clinic_app.domain.errors import DatabaseError, DatabaseTooNew


class Database(Protocol):
    """What migrations need of an open database: its engine."""

    @property
    def engine(self) -> Engine: ...

def _find_migrations_dir() -> Path:
    """The Alembic script folder: the checkout's, else the installed or frozen copy."""
    candidates = [
        Path(__file__).resolve().parents[2] / "migrations",  # a checkout / editable install
        Path(sys.prefix) / "share" / "clinic_app" / "migrations",  # a wheel's data files
        Path(getattr(sys, "_MEIPASS", sys.prefix)) / "migrations",  # a PyInstaller build
    ]
    for candidate in candidates:
        if (candidate / "env.py").is_file():
            return candidate
    return candidates[0]


MIGRATIONS_DIR = _find_migrations_dir()


def alembic_config(connection: Connection | None = None) -> Config:
    """An Alembic Config for our scripts; `connection` is the one the migration runs on."""
    cfg = Config()
    cfg.set_main_option("script_location", str(MIGRATIONS_DIR))
    cfg.set_main_option("path_separator", "os")
    if connection is not None:
        cfg.attributes["connection"] = connection
    return cfg


def script_directory() -> ScriptDirectory:
    return ScriptDirectory.from_config(alembic_config())


def head_revision() -> str:
    """The newest revision this version of the app knows."""
    head = script_directory().get_current_head()
    assert head is not None, "the migrations folder holds no revision"
    return head


def current_revisions(db: Database) -> tuple[str, ...]:
    """The revision(s) the database is at; () for an empty database."""
    with db.engine.connect() as conn:
        return tuple(MigrationContext.configure(conn).get_current_heads())


@contextlib.contextmanager
def migration_connection(engine: Engine) -> Iterator[Connection]:
    """A connection for migrating: on SQLite, foreign keys OFF while tables are rebuilt.

    Batch mode rebuilds a table by copy-and-drop; with foreign keys ON, SQLite's DROP TABLE
    would cascade-delete the rows that point at it. The pragma only works outside a
    transaction, so it is set on the raw connection before SQLAlchemy begins, checked with
    foreign_key_check after, and restored before the connection returns to the pool.
    """
    sqlite = engine.dialect.name == "sqlite"
    with engine.connect() as conn:
        raw = conn.connection.dbapi_connection
        if sqlite:
            raw.execute("PRAGMA foreign_keys=OFF")  # type: ignore[union-attr]
        try:
            with conn.begin():
                yield conn
                if sqlite:
                    broken = conn.exec_driver_sql("PRAGMA foreign_key_check").fetchall()
                    if broken:
                        raise DatabaseError(
                            "The database upgrade would leave records pointing at nothing; "
                            "it was undone and the database is as it was.",
                            details=repr(broken[:10]),
                        )
        finally:
            if sqlite:
                raw.execute("PRAGMA foreign_keys=ON")  # type: ignore[union-attr]


def check_not_newer(db: Database) -> None:
    """DatabaseTooNew if the database is at a revision this app does not know."""
    known = script_directory()
    for rev in current_revisions(db):
        try:
            found = known.get_revision(rev)
        except CommandError:
            found = None
        if found is None:
            raise DatabaseTooNew(
                "This clinic database was written by a newer version of clinic_app (schema "
                "{rev}); install that version or newer to open it. Nothing was changed.",
                rev=rev,
                details=f"known head: {known.get_current_head()}",
            )


def upgrade(db: Database, target: str = "head") -> None:
    """Upgrade the database to `target` (default head) in one transaction."""
    check_not_newer(db)
    with migration_connection(db.engine) as conn:
        command.upgrade(alembic_config(conn), target)


def downgrade(db: Database, target: str = "base") -> None:
    """Downgrade (for tests and for undoing a failed deployment); one transaction."""
    with migration_connection(db.engine) as conn:
        command.downgrade(alembic_config(conn), target)
