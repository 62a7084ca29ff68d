"""Checking where a file is about to be written, before anything is written there.

Every writer (an export, a report, a CSV of measures, a backup, the TRC/C3D/BVH exporters)
calls `check_output_path` first. It refuses, with a sentence the user can act on:

- a folder, a device, a pipe or a socket (only a regular file, or a new name, is an output);
- any of the `protected` files: the clinic database with its -wal, -shm and -journal companions
  and every imported recording (the caller collects them, see services.outputs), compared after
  resolving symbolic links and, for files that exist, by device and inode (a hard link too);
- an existing file unless `overwrite` is set (the command line's `--overwrite`);
- a folder that does not exist or that this user may not write into, and a name longer than the
  file system allows.

The check is advisory against races (another program may create the file a moment later); the
write itself goes through clinic_app.io.atomic, so even then nothing is ever half-written.
"""

from __future__ import annotations

import errno
import os
import stat
from collections.abc import Iterable
from pathlib import Path

from clinic_app.domain.errors import ClinicError, InvalidInput, StorageFull

#: Companions SQLite keeps beside a database file; writing over any of them corrupts the data.
SQLITE_COMPANIONS = ("-wal", "-shm", "-journal")


def database_files(db_file: str | os.PathLike[str]) -> tuple[Path, ...]:
    """The SQLite database file and its companion files (which may not exist yet)."""
    base = Path(db_file).expanduser().resolve()
    return (base, *(base.with_name(base.name + suffix) for suffix in SQLITE_COMPANIONS))


def _identity(path: Path) -> tuple[int, int] | None:
    try:
        st = path.stat()
    except OSError:
        return None
    return st.st_dev, st.st_ino


def _name_max(folder: Path) -> int:
    try:
        return int(os.pathconf(folder, "PC_NAME_MAX"))
    except (OSError, ValueError, AttributeError):
        return 255


def check_output_path(
    path: str | os.PathLike[str],
    *,
    overwrite: bool = False,
    protected: Iterable[tuple[str | os.PathLike[str], str]] = (),
    what: str = "the output",
    example: str = "output.csv",
) -> Path:
    """`path` made absolute, once it is safe to write there; InvalidInput (exit 2) otherwise.

    `protected` pairs each file that must never be written with the words that name it in the
    refusal ("the clinic database", "the recording of session 4"). `what` names the output in
    sentences ("the report"); `example` is a file name to suggest when a folder was given.
    """
    raw = os.fspath(path)
    if not raw.strip():
        raise InvalidInput("No file name was given for {what}; give one such as {example}.",
                           what=what, example=example)
    if "\x00" in raw:
        raise InvalidInput("The file name for {what} contains a NUL character; type it again.",
                           what=what)
    target = Path(raw).expanduser()
    try:
        resolved = target.resolve()
    except (OSError, RuntimeError) as exc:  # a symbolic-link loop
        raise InvalidInput("{target} cannot be used for {what}: {exc}.",
                           target=target, what=what, exc=exc) from None
    try:
        st: os.stat_result | None = resolved.stat()
    except FileNotFoundError:
        st = None
    except OSError as exc:
        if exc.errno == errno.ENAMETOOLONG:
            raise InvalidInput("The file name {target_name}... for {what} is too long for this "
                               "disk; choose a shorter one.",
                               target_name=target.name[:40], what=what) from None
        if exc.errno == errno.ENOTDIR:
            raise InvalidInput("{parent} is not a folder; choose a file in a folder for {what}.",
                               parent=target.parent, what=what) from None
        raise InvalidInput("{target} cannot be used for {what}: {strerror}.",
                           target=target, what=what, strerror=exc.strerror) from None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise InvalidInput("{target} is a folder; give a file name for {what}, such as "
                           "{target2}.",
                           target=target, what=what, target2=target / example)
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise InvalidInput("{target} is a device, a pipe or a socket, not a file; give a file "
                           "name for {what}, such as {example}.",
                           target=target, what=what, example=example)
    identity = (st.st_dev, st.st_ino) if st is not None else None
    for guarded, words in protected:
        other = Path(guarded).expanduser()
        try:
            other = other.resolve()
        except (OSError, RuntimeError):
            pass
        if other == resolved or (identity is not None and _identity(other) == identity):
            raise InvalidInput("{target} is {words}; writing {what} there would destroy it. "
                               "Choose another file name.",
                               target=target, words=words, what=what)
    if st is not None and not overwrite:
        raise InvalidInput("{target} already exists; choose a new file name, or add "
                           "--overwrite to replace it.", target=target)
    folder = resolved.parent
    if not folder.is_dir():
        raise InvalidInput("The folder {parent} does not exist; create it first or choose "
                           "another place for {what}.",
                           parent=target.parent, what=what)
    if len(resolved.name.encode("utf-8", "surrogateescape")) > _name_max(folder) - 16:
        # atomic.py writes `.NAME.<8 hex>.part` beside the target first, hence the margin
        raise InvalidInput("The file name {target_name}... for {what} is too long for this "
                           "disk; choose a shorter one.",
                           target_name=target.name[:40], what=what)
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InvalidInput("You may not write in the folder {folder}; choose another place for "
                           "{what}.", folder=folder, what=what)
    return resolved


def write_failure(exc: OSError, target: str | os.PathLike[str] | None) -> ClinicError:
    """The sentence for an operating-system error while writing `target` (None: unknown file)."""
    where = f" {target}" if target is not None else " the file"
    code = exc.errno
    if code in (errno.ENOSPC, getattr(errno, "EDQUOT", -1), errno.EFBIG):
        return StorageFull("The disk is full: writing{where} stopped and nothing half-written "
                           "was kept. Free some space and run the same command again.",
                           where=where,
                           details=type(exc).__name__)
    if code in (errno.EACCES, errno.EPERM):
        return InvalidInput("You may not write{where}; choose another place or ask for write "
                            "permission.", where=where, details=type(exc).__name__)
    if code == errno.EROFS:
        return InvalidInput("The disk of{where} is read-only; choose another place.", where=where,
                            details=type(exc).__name__)
    if code == errno.ENAMETOOLONG:
        return InvalidInput("The file name of{where} is too long for this disk; choose a "
                            "shorter one.", where=where, details=type(exc).__name__)
    if code in (errno.EISDIR, errno.ENOTDIR, errno.ENOENT):
        return InvalidInput("{where} is not a place a file can be written (a folder, or a "
                            "folder that does not exist); choose a file name in an existing "
                            "folder.", where=where.strip(), details=type(exc).__name__)
    return ClinicError("Writing{where} failed ({value}); nothing half-written was kept.",
                       where=where, value=exc.strerror or type(exc).__name__, details=type(exc).__name__)
