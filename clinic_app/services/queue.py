"""Many recordings on one machine: a queue of pending recordings and N worker processes.

A recording is pending when no run of it has finished (an unfinished run resumes where it
stopped). Each worker is a separate process (the models, the decoder and the Python parts of
the pipeline then run in parallel without sharing one interpreter lock) that opens the
database itself and processes one recording at a time, taken from the queue in id order; a
recording goes to one worker only, and the processing lock (services.run_lock) refuses a
recording that another command, on this machine, is processing already: that one is
reported as skipped, never processed twice.

The cores are shared out: with N workers on C cores each model runs on max(1, C // N)
threads, unless the options name a thread count.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from clinic_app.domain.errors import ClinicError, InvalidInput

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database
    from clinic_app.services.processing import ProcessingOptions

#: services.run_lock's refusal of a recording another process holds
_HELD_ELSEWHERE = "is already being processed"
#: At most this many worker processes (each holds both models and a decoder in memory).
MAX_WORKERS = 64


@dataclass(frozen=True)
class Outcome:
    """What became of one queued recording: "done", "skipped" (another process holds it) or
    "failed", with the run (if one was made) and the sentence for the user."""

    recording_id: int
    status: str
    run_id: int | None = None
    frames: int = 0
    message: str = ""
    worker_pid: int = 0


def pending_recordings(db: Database) -> list[int]:
    """Recordings (of children not archived) with no finished run, by id."""
    from clinic_app.domain.processing import RunStatus
    from clinic_app.persistence.repositories import RunRepository
    from clinic_app.services import equipment

    runs = RunRepository(db)
    out = []
    for rec in equipment.list_recordings(db):
        assert rec.id is not None
        if not any(r.status is RunStatus.DONE for r in runs.runs_for_recording(rec.id)):
            out.append(int(rec.id))
    return out


def threads_per_worker(workers: int, cores: int | None = None) -> int:
    """Model threads for each of `workers` processes on `cores` cores (default: this machine's)."""
    return max(1, int(cores or os.cpu_count() or 1) // max(1, workers))


def _work(db_url: str, recording_id: int, options: ProcessingOptions) -> Outcome:
    """One recording in a worker process (its own database connection)."""
    from clinic_app.persistence.database import open_database
    from clinic_app.services.processing import process_recording

    db = open_database(db_url, upgrade=False)
    try:
        run = process_recording(db, recording_id, options=options)
        return Outcome(recording_id, "done", run.id, run.frames_done, worker_pid=os.getpid())
    except InvalidInput as exc:
        status = "skipped" if _HELD_ELSEWHERE in exc.user_message else "failed"
        return Outcome(recording_id, status, message=exc.user_message, worker_pid=os.getpid())
    except ClinicError as exc:
        return Outcome(recording_id, "failed", message=exc.user_message, worker_pid=os.getpid())
    finally:
        db.dispose()


def process_all(db_url: str, recording_ids: list[int], options: ProcessingOptions, *,
                workers: int = 1,
                on_outcome: Callable[[Outcome], None] | None = None) -> list[Outcome]:
    """Process `recording_ids` with `workers` processes; one outcome per recording, in the
    order they finished. A failed recording does not stop the others."""
    if not 1 <= workers <= MAX_WORKERS:
        raise InvalidInput("The number of workers must be 1 to {max_workers}, not {workers}.",
                           max_workers=MAX_WORKERS, workers=workers)
    estimator: dict[str, Any] = dict(options.estimator)
    estimator.setdefault("num_threads", threads_per_worker(workers))
    opts = dataclasses.replace(options, estimator=estimator)
    out: list[Outcome] = []
    if not recording_ids:
        return out
    import multiprocessing

    # spawn: a fresh interpreter per worker (no copy of this process's threads or connections)
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(workers, len(recording_ids)),
                             mp_context=context) as pool:
        futures = {pool.submit(_work, db_url, rid, opts): rid for rid in recording_ids}
        out = collect_outcomes(futures, as_completed(futures), on_outcome, lambda rid, exc: (
            f"The worker processing recording {rid} stopped unexpectedly ({exc!r}); "
            "run the same command again: the recording resumes where it stopped."))
    return out


def collect_outcomes(futures: dict[Any, int], completed: Iterable[Any],
                     on_outcome: Callable[[Outcome], None] | None,
                     failure: Callable[[int, BaseException], str]) -> list[Outcome]:
    """The outcome of each future (mapped to its recording id) in the order `completed` yields
    them; a future that raised (a worker that died, a task its engine gave up on) becomes a
    "failed" outcome with the sentence `failure(recording_id, exception)`, never an error that
    stops the others."""
    out: list[Outcome] = []
    for future in completed:
        rid = futures[future]
        try:
            outcome = future.result()
        except Exception as exc:  # noqa: BLE001 - a worker that died: said, not raised
            outcome = Outcome(rid, "failed", message=failure(rid, exc))
        out.append(outcome)
        if on_outcome is not None:
            on_outcome(outcome)
    return out
