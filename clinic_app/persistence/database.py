"""Opening the clinic database: where it lives, engine settings, and upgrading it at start-up.

SQLite (the default, one file in the user's data folder) gets WAL journaling so the GUI can read
while a recording is processed, foreign keys ON (SQLite's default is OFF) and a busy timeout, so
a second writer waits instead of failing. Any other SQLAlchemy URL (PostgreSQL for a clinic with
several workstations) is used as given.
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from sqlalchemy import Engine, create_engine, event, make_url
from sqlalchemy.exc import ArgumentError, DataError, OperationalError, SQLAlchemyError
from sqlalchemy.orm import Session, sessionmaker

from clinic_app.domain.errors import DatabaseError, InvalidInput, NotADatabase
from clinic_app.persistence import migrate

log = logging.getLogger(__name__)

#: How long (seconds) a writer waits for another writer's transaction before giving up.
BUSY_TIMEOUT_S = 30.0
DB_FILE_NAME = "clinic.sqlite3"


def default_db_url() -> str:
    """CLINIC_DB_URL if set; else clinic.sqlite3 in $CLINIC_APP_HOME; else in the user data dir."""
    url = os.environ.get("CLINIC_DB_URL")
    if url:
        return url
    home = os.environ.get("CLINIC_APP_HOME")
    if home:
        folder = Path(home)
    else:
        import platformdirs

        folder = Path(platformdirs.user_data_dir("clinic_app", appauthor=False))
    return f"sqlite:///{(folder / DB_FILE_NAME).resolve().as_posix()}"


def normalise_url(url: str | os.PathLike[str]) -> str:
    """A URL as given, or a plain file path turned into an absolute sqlite:/// URL."""
    url = os.fspath(url)
    if "://" in url:
        return url
    return f"sqlite:///{Path(url).expanduser().resolve().as_posix()}"


def _install_sqlite_pragmas(engine: Engine) -> None:
    """Foreign keys, WAL, busy timeout; and transactions that SQLite honours.

    pysqlite opens transactions lazily (only before DML) and never around DDL, which breaks
    "all or nothing" for migrations and for read-then-write units. We switch its own handling
    off and emit BEGIN ourselves (SQLAlchemy's documented recipe). A unit that writes begins
    IMMEDIATE so two writers queue on the busy timeout instead of failing on a stale snapshot.
    """

    @event.listens_for(engine, "connect")
    def _on_connect(dbapi_conn: Any, _record: Any) -> None:
        dbapi_conn.isolation_level = None
        cur = dbapi_conn.cursor()
        try:
            cur.execute("PRAGMA foreign_keys=ON")
            cur.execute(f"PRAGMA busy_timeout={int(BUSY_TIMEOUT_S * 1000)}")
            if engine.url.database not in (None, "", ":memory:"):
                cur.execute("PRAGMA journal_mode=WAL")
                cur.execute("PRAGMA synchronous=NORMAL")
        finally:
            cur.close()

    @event.listens_for(engine, "begin")
    def _on_begin(conn: Any) -> None:
        mode = conn.get_execution_options().get("sqlite_begin", "IMMEDIATE")
        conn.exec_driver_sql(f"BEGIN {mode}")


class Database:
    """An open clinic database: its URL, its engine, and short units of work.

    `session()` yields a Session inside one transaction: committed when the block ends, rolled
    back (nothing kept) if anything inside raises.
    """

    def __init__(self, url: str, engine: Engine) -> None:
        self.url = url
        self.engine = engine
        self._sessions = sessionmaker(bind=engine, expire_on_commit=False)
        self._read_engine = (
            engine.execution_options(sqlite_begin="DEFERRED") if self.is_sqlite else engine
        )
        self._read_sessions = sessionmaker(bind=self._read_engine, expire_on_commit=False)

    @property
    def is_sqlite(self) -> bool:
        return self.engine.dialect.name == "sqlite"

    @contextlib.contextmanager
    def session(self, *, write: bool = True) -> Iterator[Session]:
        """One transaction. `write=False` (reads only) lets SQLite readers run beside a writer.

        A write the file refuses (an immutable or read-only database file, a full disk) becomes
        DatabaseError or StorageFull with a sentence. A value the database cannot hold (PostgreSQL's DataError: text longer than its column,
        an integer beyond 32 bits, a NUL character; SQLite stores them) rolls the transaction
        back and becomes a sentence (InvalidInput), where the services' own checks missed it.
        """
        factory = self._sessions if write else self._read_sessions
        try:
            with factory() as session:
                with session.begin():
                    yield session
        except OperationalError as exc:
            refused = _write_refused(self, exc)
            if refused is None:
                raise
            raise refused from exc
        except DataError as exc:
            raise InvalidInput(
                "A value is too long or too large for the clinic database (for example text "
                "longer than its field, a number beyond 2,147,483,647, or a NUL character); "
                "nothing was stored. Check what you typed.", details=type(exc.orig).__name__
            ) from exc

    @property
    def display_url(self) -> str:
        """The URL with any password hidden, for messages and `clinic-app db info`."""
        return make_url(self.url).render_as_string(hide_password=True)

    def dispose(self) -> None:
        """Close every pooled connection (before copying or deleting the file)."""
        self.engine.dispose()

    def __repr__(self) -> str:
        return f"Database({self.display_url!r})"


#: SQLite's result code for a database that may not be written (read-only, immutable file).
_SQLITE_READONLY = 8


def _write_refused(db: Database, exc: OperationalError) -> Exception | None:
    """The sentence for a write the database file refused; None for other failures."""
    from clinic_app.domain.errors import StorageFull

    code = getattr(exc.orig, "sqlite_errorcode", None)
    if code is not None and code & 0xFF == _SQLITE_READONLY:
        return DatabaseError(
            "The clinic database {display_url} may be read but not written (the file or its "
            "folder is read-only, or marked immutable); nothing was changed. Make it writable "
            "again (its permissions, or `chattr -i` on Linux), or open a copy.",
            display_url=db.display_url,
            details="SQLITE_READONLY")
    if is_storage_full(exc):
        return StorageFull("The disk holding the clinic database is full: nothing of this "
                          "change was kept. Free some space and run the same command again.",
                          details=type(exc.orig).__name__)
    return None


def _prepare_sqlite_file(file: Path) -> None:
    """The database's folder (0700 when we create it) and file (0600 when new); or a sentence.

    SQLite creates the -wal and -shm files with the database file's permission bits, so they
    are private too (io.private).
    """
    from clinic_app.io.private import private_file, private_folder

    if file.is_dir():
        raise NotADatabase("{file} is a folder; the clinic database is a file. Give a file "
                           "name such as clinic.sqlite3.", file=file)
    try:
        private_folder(file.parent)
        if not file.exists():
            private_file(file)
    except OSError as exc:
        raise DatabaseError(
            "The database {file} cannot be created there: {strerror}. Choose a folder you may "
            "write to.", file=file, strerror=exc.strerror
        ) from exc


def create_db_engine(url: str, **kwargs: Any) -> Engine:
    """An engine for `url` with the clinic's settings (SQLite pragmas; pre-ping elsewhere)."""
    try:
        parsed = make_url(url)
    except ArgumentError as exc:
        raise NotADatabase(
            "The database address {url!r} is not a valid SQLAlchemy URL or file path.", url=url,
            details=str(exc),
        ) from exc
    # SQL parameters (notes, codes) never appear in an error message, a traceback or a log
    kwargs.setdefault("hide_parameters", True)
    if parsed.get_backend_name() == "sqlite":
        if parsed.database and parsed.database != ":memory:":
            _prepare_sqlite_file(Path(parsed.database))
        kwargs.setdefault("connect_args", {})
        kwargs["connect_args"].setdefault("timeout", BUSY_TIMEOUT_S)
        engine = create_engine(parsed, **kwargs)
        _install_sqlite_pragmas(engine)
        return engine
    try:
        return create_engine(parsed, pool_pre_ping=True, **kwargs)
    except (ImportError, SQLAlchemyError) as exc:
        raise NotADatabase(
            "The database driver for {parsed} is not installed or the URL is wrong; for "
            "PostgreSQL use postgresql+psycopg://user:password@host/dbname.",
            parsed=parsed.get_backend_name(),
            details=str(exc),
        ) from exc


def _backup_before_upgrade(db: Database) -> None:
    """A copy of a SQLite database beside it before its schema is upgraded (none if current).

    The upgrade runs in one transaction and is undone on failure, but a copy taken first is
    what lets a clinic go back to the previous clinic_app with its data as it was.
    """
    from clinic_app.persistence import migrate

    if not db.is_sqlite or db.engine.url.database in (None, "", ":memory:"):
        return
    current = migrate.current_revisions(db)
    if not current or list(current) == [migrate.head_revision()]:
        return
    migrate.check_not_newer(db)
    from clinic_app.persistence.backup import keep_safety_copy

    copy = keep_safety_copy(Path(str(db.engine.url.database)).resolve(), f"upgrade-{current[0]}")
    if copy is not None:
        log.warning("The clinic database is being upgraded to this version of clinic_app "
                    "(from schema %s); the previous file is kept in %s, which the previous "
                    "version opens.", current[0], copy)


def open_database(
    url: str | os.PathLike[str] | None = None, *, upgrade: bool = True, **engine_kwargs: Any
) -> Database:
    """Open (creating if needed) and, unless `upgrade=False`, upgrade the database to head.

    `url` may be a SQLAlchemy URL or a plain file path (taken as SQLite). Raises DatabaseTooNew
    for a database written by a newer clinic_app, DatabaseError when it cannot be reached.
    """
    resolved = normalise_url(url or default_db_url())
    engine = create_db_engine(resolved, **engine_kwargs)
    db = Database(resolved, engine)
    try:
        if upgrade:
            _backup_before_upgrade(db)
            migrate.upgrade(db)
        else:
            migrate.check_not_newer(db)
    except OperationalError as exc:
        engine.dispose()
        raise DatabaseError(
            "The database {display_url} cannot be opened; check that the file or server is "
            "reachable and that you may write to it.", display_url=db.display_url,
            details=str(exc),
        ) from exc
    except SQLAlchemyError as exc:  # e.g. "file is not a database"
        engine.dispose()
        raise NotADatabase(
            "{display_url} is not a clinic database this application can read; choose the "
            "clinic database file, or a new file name to start an empty one.",
            display_url=db.display_url,
            details=str(exc),
        ) from exc
    except BaseException:
        engine.dispose()
        raise
    return db


#: SQLite's result code for "database or disk is full", and PostgreSQL's SQLSTATE disk_full.
_SQLITE_FULL = 13
_PG_DISK_FULL = "53100"


def is_storage_full(exc: BaseException) -> bool:
    """Whether `exc` (or what caused it) says the disk or the quota is full.

    Covers an OSError (ENOSPC, EDQUOT, EFBIG), SQLite's SQLITE_FULL as the sqlite3 driver
    raises it inside SQLAlchemy's OperationalError, and PostgreSQL's disk_full (53100).
    """
    import errno

    seen: set[int] = set()
    current: BaseException | None = exc
    while current is not None and id(current) not in seen:
        seen.add(id(current))
        if isinstance(current, OSError) and current.errno in (
                errno.ENOSPC, getattr(errno, "EDQUOT", -1), errno.EFBIG):
            return True
        orig = getattr(current, "orig", None)
        if orig is not None and orig is not current:
            code = getattr(orig, "sqlite_errorcode", None)
            if code is not None and code & 0xFF == _SQLITE_FULL:
                return True
            if getattr(orig, "sqlstate", None) == _PG_DISK_FULL or \
                    getattr(orig, "pgcode", None) == _PG_DISK_FULL:
                return True
            if "database or disk is full" in str(orig):
                return True
        current = current.__cause__ or current.__context__
    return False
