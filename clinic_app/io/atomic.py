"""Writing a file whole or not at all: every file clinic_app writes goes through here.

A report, a CSV export, the settings, a model file or a backup is first written to a temporary
file in the target's own folder (same file system, so the final `os.replace` is atomic), flushed
to disk, then renamed over the target. A crash, a full disk or a killed process at any point
leaves the old file whole (or no file) and at most a hidden `.NAME.*.part` beside it, never half
a file under the real name.

The temporary file is created 0600 (clinic_app.io.private): what the application writes holds
children's data and is private to the user by default, whatever the umask (no `os.umask()`
call, which would set the mask for the whole process and race other threads). A file that
already exists keeps its permission bits, so a report folder the clinic shared on purpose
stays shared.

An operating-system error while writing (a full disk, a read-only disk, no permission) leaves
the target as it was and is raised as a ClinicError with a sentence (io.outputs.write_failure).
"""

from __future__ import annotations

import contextlib
import errno
import os
import secrets
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any, Literal, overload

from clinic_app.io.private import FILE_MODE

#: Suffix of the temporary files (`.NAME.<random>.part`), for clean-up tools and tests.
PART_SUFFIX = ".part"


def _temporary_path(target: Path) -> Path:
    return target.with_name(f".{target.name}.{secrets.token_hex(4)}{PART_SUFFIX}")


def _create(target: Path) -> tuple[int, Path]:
    """An exclusive new temporary file beside `target`: (fd, path), mode 0600."""
    for _ in range(100):
        tmp = _temporary_path(target)
        try:
            return os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, FILE_MODE), tmp
        except FileExistsError:
            continue
    raise FileExistsError(f"no free temporary name beside {target}")


def _finish(tmp: Path, target: Path) -> None:
    """Keep an existing target's permission bits, then rename the whole file into place."""
    with contextlib.suppress(FileNotFoundError):
        os.chmod(tmp, target.stat().st_mode & 0o7777)
    os.replace(tmp, target)
    if os.name == "posix":  # the rename itself is durable once the folder is synced
        with contextlib.suppress(OSError):
            fd = os.open(target.parent, os.O_RDONLY)
            try:
                os.fsync(fd)
            finally:
                os.close(fd)


@overload
def atomic_write(path: str | os.PathLike[str], mode: Literal["w"] = "w", *,
                 encoding: str = "utf-8", newline: str | None = None) -> contextlib.AbstractContextManager[IO[str]]: ...
@overload
def atomic_write(path: str | os.PathLike[str], mode: Literal["wb"], *,
                 encoding: None = None, newline: None = None) -> contextlib.AbstractContextManager[IO[bytes]]: ...
def atomic_write(path: str | os.PathLike[str], mode: str = "w", *, encoding: str | None = "utf-8",
                 newline: str | None = None) -> contextlib.AbstractContextManager[IO[Any]]:
    """Open a file object to write `path` atomically; it replaces `path` when the block ends.

    An exception inside the block (or a crash) leaves `path` as it was. `mode` is "w" (text,
    UTF-8 by default; `newline=""` for the csv module) or "wb".
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"atomic_write writes whole files: mode 'w' or 'wb', not {mode!r}")
    return _atomic_write(Path(path), mode, None if mode == "wb" else encoding, newline)


@contextlib.contextmanager
def _atomic_write(target: Path, mode: str, encoding: str | None, newline: str | None) -> Iterator[IO[Any]]:
    fd, tmp = _create_or_explain(target)
    with _replacing(tmp, target):
        with os.fdopen(fd, mode, encoding=encoding, newline=newline) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())


@contextlib.contextmanager
def _replacing(tmp: Path, target: Path) -> Iterator[None]:
    """Rename the filled `tmp` over `target` when the block ends well; remove it otherwise."""
    try:
        yield
        _finish(tmp, target)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise _explained(exc, target) from exc
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _create_or_explain(target: Path) -> tuple[int, Path]:
    try:
        return _create(target)
    except OSError as exc:
        raise _explained(exc, target) from exc


#: Errors that mean "this file cannot be written here"; others pass through unchanged.
_WRITE_ERRNOS = frozenset(
    {errno.ENOSPC, errno.EFBIG, errno.EACCES, errno.EPERM, errno.EROFS, errno.ENAMETOOLONG,
     getattr(errno, "EDQUOT", errno.ENOSPC)})


def _explained(exc: OSError, target: Path) -> BaseException:
    """A sentence for a write failure; an OSError that is not about writing stays as it is."""
    from clinic_app.io.outputs import write_failure

    if exc.errno not in _WRITE_ERRNOS:
        return exc
    return write_failure(exc, target)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """A temporary path for a writer that wants a file name (reportlab, SQLite's backup, a zip).

    The writer fills the yielded path (already created, empty); when the block ends without an
    exception the file is synced and renamed over `path`; otherwise it is removed.
    """
    target = Path(path)
    fd, tmp = _create_or_explain(target)
    os.close(fd)
    with _replacing(tmp, target):
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())


def write_text(path: str | os.PathLike[str], text: str, *, encoding: str = "utf-8") -> Path:
    """`text` into `path`, whole or not at all."""
    with atomic_write(path, "w", encoding=encoding) as fh:
        fh.write(text)
    return Path(path)


def write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """`data` into `path`, whole or not at all."""
    with atomic_write(path, "wb") as fh:
        fh.write(data)
    return Path(path)
