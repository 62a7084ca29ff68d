"""Private by default: the clinic's own files readable by this user only.

The database (SQLite gives its -wal and -shm the database file's permission bits), backups,
reports, exports and the log hold children's data, so they are created 0600 in folders the
application creates 0700, whatever the umask. On Windows the user's profile folders (where
platformdirs puts the data) are already private to the user; the mode bits there are ignored.
A folder the user chose (where a report goes) is used as it is: only new files are private.
"""

from __future__ import annotations

import contextlib
import logging
import os
from pathlib import Path

#: Permission bits of every file the application creates, and of the folders it creates.
FILE_MODE = 0o600
FOLDER_MODE = 0o700


def private_folder(folder: str | os.PathLike[str]) -> Path:
    """`folder` (and missing parents) created 0700; an existing folder is left as it is."""
    path = Path(folder)
    missing = []
    probe = path
    while not probe.exists() and probe != probe.parent:
        missing.append(probe)
        probe = probe.parent
    for created in reversed(missing):
        with contextlib.suppress(FileExistsError):
            created.mkdir(mode=FOLDER_MODE)
        with contextlib.suppress(OSError):  # mkdir's mode is filtered by the umask
            os.chmod(created, FOLDER_MODE)
    return path


def private_file(path: str | os.PathLike[str]) -> Path:
    """Create `path` empty and 0600 if it does not exist yet (before SQLite or a logger opens it)."""
    target = Path(path)
    with contextlib.suppress(FileExistsError):
        os.close(os.open(target, os.O_WRONLY | os.O_CREAT | os.O_EXCL, FILE_MODE))
    return target


def private_log_handler(log_file: str | os.PathLike[str]) -> logging.Handler:
    """A logging handler appending to `log_file`, created 0600 in a 0700 folder."""
    path = Path(log_file)
    private_folder(path.parent)
    private_file(path)
    handler = logging.FileHandler(path, encoding="utf-8")
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s"))
    return handler
