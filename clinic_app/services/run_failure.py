"""How a processing run ends when something stops it: failed, with a sentence, and resumable.

The run's status is the user's view of it ("done", "failed: ..."). A failure must land there
even when the failure is the disk: a full disk refuses the chunk being committed and would
refuse the status update too, leaving the run "running" for ever. The processing lock's disk
reserve (services.run_lock) is given back first, which is what lets that last write through.
If even that fails, the run stays "running" with its committed chunks, which resume treats
exactly like a failed run (persistence.runs.RESUMABLE): nothing is lost either way.
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING, Any

from clinic_app.domain.errors import ClinicError, StorageFull
from clinic_app.domain.processing import RunStatus
from clinic_app.domain.sentence import Sentence

if TYPE_CHECKING:
    from clinic_app.services.run_lock import RunLock

log = logging.getLogger(__name__)


def _storage_full_error(frames_done: int | None, details: str) -> StorageFull:
    if frames_done is None:
        return StorageFull("The disk holding the clinic database is full: processing stopped "
                           "and the frames before it are saved. Free some space and run the "
                           "same command again to resume.", details=details)
    if frames_done == 0:
        return StorageFull("The disk holding the clinic database is full: processing stopped "
                           "and no frame had been saved yet. Free some space and run the same "
                           "command again to resume.", details=details)
    return StorageFull("The disk holding the clinic database is full: processing stopped and "
                       "the {frames} frames before it are saved. Free some space and run the "
                       "same command again to resume.", frames=frames_done, details=details)


def is_storage_full(exc: BaseException) -> bool:
    """Whether `exc` says the disk is full (persistence.database.is_storage_full), for the
    command line's boundary, which reaches the database only through the services."""
    from clinic_app.persistence.database import is_storage_full as full

    return full(exc)


def end_failed(runs: Any, run_id: int, exc: Exception, lock: RunLock | None) -> ClinicError:
    """Mark run `run_id` failed with a sentence for `exc`; the error to raise (`exc` itself
    when it is already a ClinicError with its own sentence)."""
    from clinic_app.persistence.database import is_storage_full

    if is_storage_full(exc):
        if lock is not None:
            lock.release_reserve()
        frames: int | None = None
        try:
            frames = runs.get_run(run_id).frames_done
        except Exception:  # noqa: BLE001 - the count only makes the sentence more precise
            frames = None
        error: ClinicError = _storage_full_error(frames, type(exc).__name__)
    elif isinstance(exc, ClinicError):
        error = exc
    else:
        log.error("processing run %s failed", run_id, exc_info=exc)
        error = ClinicError("Processing stopped on an unexpected error; what was saved is "
                            "kept. Run again with --verbose for details.", details=repr(exc))
        stored: str = Sentence("Processing stopped on an unexpected error; see the log.")
    if error is exc or isinstance(error, StorageFull):
        stored = error.user_message
    try:
        runs.set_status(run_id, RunStatus.FAILED, error=stored)
    except Exception as again:  # noqa: BLE001 - the first failure is the one to report
        log.error("run %s could not be marked failed (%s); it resumes as it is", run_id,
                  type(again).__name__)
    return error
