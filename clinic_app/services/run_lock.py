"""One processing of a recording at a time: a second is refused with a sentence naming the first.

Two processes resuming the same run would both commit its next chunk (the second then fails on
the gap check with an internal message, and the finished run keeps that error). A run killed
outright (SIGKILL, a power cut) must still resume, so the database's "running" status cannot be
the lock. An operating-system lock on a small file is: the kernel releases it when the holder
dies. The file lives beside a SQLite database (its folder is private) or in the settings folder
for a server database, named by the database and the recording, and holds who took it.
On PostgreSQL shared by several workstations this guards one workstation only.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import hashlib
import os
from collections.abc import Iterator
from pathlib import Path

from clinic_app.domain.errors import InvalidInput
from clinic_app.persistence.database import Database


def _lock_path(db: Database, recording_id: int) -> Path:
    from clinic_app.io.private import private_folder
    from clinic_app.services.settings import settings_dir

    database = db.engine.url.database
    if db.is_sqlite and database and database != ":memory:":
        folder = Path(database).resolve().parent
    else:
        folder = settings_dir() / "locks"
    private_folder(folder)
    key = hashlib.sha256(db.display_url.encode()).hexdigest()[:12]
    return folder / f".clinic-processing-{key}-recording-{recording_id}.lock"


@contextlib.contextmanager
def processing_lock(db: Database, recording_id: int) -> Iterator[None]:
    """Held while recording `recording_id` is processed; InvalidInput if another holds it."""
    try:
        import fcntl
    except ImportError:  # not POSIX: no lock (the gap check still keeps the data whole)
        yield
        return
    path = _lock_path(db, recording_id)
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o600)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 200, 0).decode("utf-8", "replace").strip() or "another process"
            raise InvalidInput(
                f"Recording {recording_id} is already being processed ({holder}); wait for it "
                "to finish or stop it, then run again (it resumes where it stopped).") from None
        os.ftruncate(fd, 0)
        started = dt.datetime.now().strftime("%H:%M:%S")
        os.pwrite(fd, f"process {os.getpid()}, started at {started}".encode(), 0)
        try:
            yield
        finally:
            with contextlib.suppress(OSError):
                os.ftruncate(fd, 0)
            fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        os.close(fd)
