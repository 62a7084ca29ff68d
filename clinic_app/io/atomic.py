"""Writing a file whole or not at all: every file clinic_app writes goes through here.

A report, a CSV export, the settings, a model file or a backup is first written to a temporary
file in the target's own folder (same file system, so the final `os.replace` is atomic), flushed
to disk, then renamed over the target. A crash, a full disk or a killed process at any point
leaves the old file whole (or no file) and at most a hidden `.NAME.*.part` beside it, never half
a file under the real name.

The temporary file is created with `os.open(..., 0o666)`, so the kernel applies the process's
umask as it does for any ordinary new file: no `os.umask()` call (which sets the mask for the
whole process and races other threads), and not `mkstemp`'s private 0600 that would hide a
report from the clinic's other users. A file that already exists keeps its permission bits.
"""

from __future__ import annotations

import contextlib
import os
import secrets
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any, Literal, overload

#: Suffix of the temporary files (`.NAME.<random>.part`), for clean-up tools and tests.
PART_SUFFIX = ".part"


def _temporary_path(target: Path) -> Path:
    return target.with_name(f".{target.name}.{secrets.token_hex(4)}{PART_SUFFIX}")


def _create(target: Path) -> tuple[int, Path]:
    """An exclusive new temporary file beside `target`: (fd, path), mode 0666 less the umask."""
    for _ in range(100):
        tmp = _temporary_path(target)
        try:
            return os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666), tmp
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
    fd, tmp = _create(target)
    try:
        with os.fdopen(fd, mode, encoding=encoding, newline=newline) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        _finish(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """A temporary path for a writer that wants a file name (reportlab, SQLite's backup, a zip).

    The writer fills the yielded path (already created, empty); when the block ends without an
    exception the file is synced and renamed over `path`; otherwise it is removed.
    """
    target = Path(path)
    fd, tmp = _create(target)
    os.close(fd)
    try:
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        _finish(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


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
