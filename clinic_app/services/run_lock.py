"""One processing of a recording at a time: a second is refused with a sentence naming the first.

Two processes resuming the same run would both commit its next chunk (the second then fails on
the gap check with an internal message, and the finished run keeps that error). A run killed
outright (SIGKILL, a power cut) must still resume, so the database's "running" status cannot be
the lock. An operating-system lock on a small file is: the kernel releases it when the holder
dies. The file lives beside a SQLite database (its folder is private) or in the settings folder
for a server database, named by the database and the recording, and holds who took it.
On PostgreSQL shared by several workstations this guards one workstation only.

The lock file also keeps a small reserve of disk space (RESERVE_BYTES) while it is held: when
the disk fills up during processing, the chunk being committed is refused by the database, and
marking the run failed needs a few pages more. Giving the reserve back first lets that last
write through, so a run never stays "running" because the disk was full (it stays resumable).
"""

from __future__ import annotations

import contextlib
import datetime as dt
import errno
import hashlib
import os
from collections.abc import Iterator
from pathlib import Path

from clinic_app.domain.errors import InvalidInput, StorageFull
from clinic_app.persistence.database import Database

#: Disk space (bytes) held in the lock file while processing, given back to mark a run failed
#: on a full disk: a status update in SQLite's WAL takes a few 4 KiB pages.
RESERVE_BYTES = 512 * 1024
#: Where the reserve starts in the lock file (the holder's text is before it).
_RESERVE_AT = 4096


class RunLock:
    """The held lock of one recording; `release_reserve()` frees its disk reserve."""

    def __init__(self, fd: int | None) -> None:
        self._fd = fd

    def release_reserve(self) -> bool:
        """Give the reserved space back (idempotent); True if there was a reserve to free."""
        if self._fd is None:
            return False
        try:
            had = os.fstat(self._fd).st_size > _RESERVE_AT
            os.ftruncate(self._fd, _RESERVE_AT)
        except OSError:
            return False
        return had


def _reserve(fd: int) -> None:
    """RESERVE_BYTES of real blocks after the holder's text; StorageFull if there is no room."""
    try:
        try:
            os.posix_fallocate(fd, _RESERVE_AT, RESERVE_BYTES)
        except OSError as exc:
            if exc.errno not in (errno.EOPNOTSUPP, errno.EINVAL, errno.ENOSYS):
                raise
            os.pwrite(fd, b"\0" * RESERVE_BYTES, _RESERVE_AT)  # a file system without fallocate
    except OSError as exc:
        if exc.errno in (errno.ENOSPC, getattr(errno, "EDQUOT", -1)):
            os.ftruncate(fd, 0)
            raise StorageFull(
                "The disk holding the clinic database is full (less than {reserve_bytes} KiB "
                "free), so processing would stop at once; nothing was started. Free some space "
                "and run the same command again.",
                reserve_bytes=RESERVE_BYTES // 1024) from exc
        raise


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
def processing_lock(db: Database, recording_id: int) -> Iterator[RunLock]:
    """Held while recording `recording_id` is processed; InvalidInput if another holds it,
    StorageFull if the disk has no room for the reserve (nothing started)."""
    try:
        import fcntl
    except ImportError:  # not POSIX: no lock (the gap check still keeps the data whole)
        yield RunLock(None)
        return
    path = _lock_path(db, recording_id)
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o600)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = (os.pread(fd, 200, 0).decode("utf-8", "replace").replace("\0", "").strip()
                      or "another process")
            raise InvalidInput(
                "Recording {recording_id} is already being processed ({holder}); wait for it "
                "to finish or stop it, then run again (it resumes where it stopped).",
                recording_id=recording_id, holder=holder) from None
        os.ftruncate(fd, 0)
        started = dt.datetime.now().strftime("%H:%M:%S")
        os.pwrite(fd, f"process {os.getpid()}, started at {started}".encode(), 0)
        try:
            _reserve(fd)
            yield RunLock(fd)
        finally:
            with contextlib.suppress(OSError):
                os.ftruncate(fd, 0)
            fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        os.close(fd)
