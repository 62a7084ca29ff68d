"""Many recordings on several machines: Dask distributed workers sharing one PostgreSQL database.

`clinic-app process --all-pending --cluster tcp://HOST:8786` sends one task per pending
recording to a Dask scheduler (`clinic-app cluster scheduler`); its workers (`clinic-app cluster
worker tcp://HOST:8786`, one per machine, or `dask worker`) each process one recording at a
time into the database the command names. Dask, not a scheduler of our own: it already sends
work to whichever worker is free, notices a worker whose connection drops, and gives its task
to another (distributed.scheduler.allowed-failures times). Dask distributed is pure Python
(the wheels of dask and distributed and their few dependencies, about 25 MB installed); Ray
would bring a 79 MB compiled wheel per platform and Python, and processes of its own (raylet,
object store, control server) for what is here one task per recording.

Dask alone could run a task twice (a worker cut off but still working, a task given again),
so the database decides who works on a recording: a worker claims it first (persistence.
claims: one conditional UPDATE, so exactly one of two claimers wins) and renews its lease
while it works. When a worker dies, Dask gives its task to another, which waits until the
dead worker's lease is over, takes the recording over, and resumes its run where the last
committed chunk left it (services.processing resumes an interrupted run).

A SQLite file is on one machine only: a cluster needs a server database (PostgreSQL); on one
machine `--workers N` (services.queue) does the same without a scheduler.
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import os
import socket
import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from clinic_app.domain.errors import Cancelled, ClinicError, InvalidInput
from clinic_app.services.queue import (
    _HELD_ELSEWHERE,
    Outcome,
    collect_outcomes,
    threads_per_worker,
)

if TYPE_CHECKING:
    from clinic_app.services.processing import ProcessingOptions

#: Seconds a claim lasts unless renewed: how long a dead worker's recording waits for another.
DEFAULT_LEASE_S = 60.0
#: The scheduler's port unless one is named (Dask's own default).
DEFAULT_PORT = 8786
#: The held claim is renewed this many times per lease (a late renewal or two is harmless).
RENEWALS_PER_LEASE = 4


def distributed_module() -> Any:
    """The `distributed` package, or a sentence saying how to install it."""
    try:
        import distributed
    except ImportError:
        raise InvalidInput(
            "Processing on a cluster needs Dask distributed, which is not installed here: "
            "install it with `pip install 'clinic_app[cluster]'` on this machine and on every "
            "worker machine.") from None
    return distributed


def worker_name() -> str:
    """This process as a claim names it: host and process id."""
    return f"{socket.gethostname()}:{os.getpid()}"


class _Lease(threading.Thread):
    """Renews the claim while the recording is processed; cancels the work if it is lost."""

    def __init__(self, claims: Any, recording_id: int, worker: str, lease_s: float,
                 on_lost: Callable[[], None]) -> None:
        super().__init__(name=f"clinic-lease-{recording_id}", daemon=True)
        self.claims, self.recording_id, self.worker = claims, recording_id, worker
        self.lease_s, self.on_lost = lease_s, on_lost
        self.stopped = threading.Event()
        self.lost = False

    def run(self) -> None:
        while not self.stopped.wait(self.lease_s / RENEWALS_PER_LEASE):
            try:
                held = self.claims.renew(self.recording_id, self.worker, self.lease_s)
            except ClinicError:
                continue  # the database is briefly unreachable: try again at the next beat
            if not held:
                self.lost = True
                self.on_lost()
                return

    def stop(self) -> None:
        self.stopped.set()
        self.join(timeout=self.lease_s)


def _claim(claims: Any, recording_id: int, worker: str, lease_s: float,
           wait_s: float) -> Any:
    """The claim, once free or once its holder's lease is over; None after `wait_s` seconds of
    a holder that keeps renewing (it is alive and working on it)."""
    deadline = time.monotonic() + wait_s
    while True:
        got = claims.claim(recording_id, worker, lease_s)
        if got is not None:
            return got
        held = claims.get(recording_id)
        left = deadline - time.monotonic()
        if left <= 0:
            return None
        if held is None or held.worker is None or held.lease_until is None:
            continue  # released between the two reads: claim again at once
        now = dt.datetime.now(dt.UTC).replace(tzinfo=None)  # naive UTC, as stored
        until_over = (held.lease_until - now).total_seconds()
        time.sleep(min(left, max(0.05, min(until_over + 0.05, lease_s / RENEWALS_PER_LEASE))))


def _model_threads(options: ProcessingOptions) -> ProcessingOptions:
    """The cores of this worker machine shared by the worker's task slots (as services.queue
    does on one machine), unless the options name a thread count."""
    estimator = dict(options.estimator)
    if "num_threads" not in estimator:
        slots = 1
        try:
            slots = int(distributed_module().get_worker().state.nthreads)
        except (ValueError, AttributeError, InvalidInput):
            pass  # not inside a Dask worker (called directly)
        estimator["num_threads"] = threads_per_worker(slots)
    return dataclasses.replace(options, estimator=estimator)


def claimed_work(db_url: str, recording_id: int, options: ProcessingOptions,
                 lease_s: float = DEFAULT_LEASE_S, wait_s: float | None = None) -> Outcome:
    """One recording on this worker: claimed in the database, processed (or resumed) while the
    claim is renewed, then released with how it ended. Runs in a Dask worker."""
    from clinic_app.persistence.claims import ClaimRepository
    from clinic_app.persistence.database import open_database
    from clinic_app.services.processing import process_recording

    if not lease_s > 0:
        raise InvalidInput("A claim's lease must be longer than 0 seconds, not {lease_s:g}.",
                           lease_s=lease_s)
    me, pid = worker_name(), os.getpid()
    db = open_database(db_url, upgrade=False)
    try:
        claims = ClaimRepository(db)
        wait = 2 * lease_s + 5 if wait_s is None else wait_s
        if _claim(claims, recording_id, me, lease_s, wait) is None:
            held = claims.get(recording_id)
            holder = held.worker if held is not None else "another worker"
            return Outcome(recording_id, "skipped", worker_pid=pid, message=(
                f"recording {recording_id} is being processed by {holder}, which is still "
                "working on it."))
        from clinic_app.domain.task import TaskContext

        task = TaskContext()
        lease = _Lease(claims, recording_id, me, lease_s, task.cancel)
        lease.start()
        outcome = Outcome(recording_id, "failed", worker_pid=pid, message=(
            f"The worker {me} stopped while processing recording {recording_id}."))
        try:
            run = process_recording(db, recording_id, options=_model_threads(options), task=task)
            outcome = Outcome(recording_id, "done", run.id, run.frames_done, worker_pid=pid)
        except Cancelled:
            outcome = Outcome(recording_id, "failed", worker_pid=pid, message=(
                f"The worker {me} lost its claim on recording {recording_id} (its lease ran "
                "out while it worked, so another worker took it over); nothing is lost."))
        except InvalidInput as exc:
            status = "skipped" if _HELD_ELSEWHERE in exc.user_message else "failed"
            outcome = Outcome(recording_id, status, message=exc.user_message, worker_pid=pid)
        except ClinicError as exc:
            outcome = Outcome(recording_id, "failed", message=exc.user_message, worker_pid=pid)
        finally:
            lease.stop()
            if not lease.lost:
                claims.release(recording_id, me, outcome.status, outcome.run_id)
        return outcome
    finally:
        db.dispose()


def check_shared_database(db_url: str) -> None:
    """InvalidInput unless `db_url` is a server database the workers can share."""
    if db_url.startswith("sqlite") or "://" not in db_url:
        raise InvalidInput(
            "A cluster's workers share one database, and a SQLite file is on this machine only: "
            "name a PostgreSQL database (--db postgresql+psycopg://user@host/clinic), or "
            "process on this machine with --workers N.")


def process_on_cluster(address: str, db_url: str, recording_ids: list[int],
                       options: ProcessingOptions, *, lease_s: float = DEFAULT_LEASE_S,
                       connect_timeout_s: float = 30.0,
                       on_outcome: Callable[[Outcome], None] | None = None) -> list[Outcome]:
    """Process `recording_ids` on the Dask cluster at `address`, the workers writing into the
    server database `db_url`; one outcome per recording, in the order they finished."""
    check_shared_database(db_url)
    if not lease_s > 0:
        raise InvalidInput("A claim's lease must be longer than 0 seconds, not {lease_s:g}.",
                           lease_s=lease_s)
    distributed = distributed_module()
    try:
        client = distributed.Client(address, timeout=f"{connect_timeout_s}s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise InvalidInput(
            "No Dask scheduler answered at {address}: start one with `clinic-app cluster "
            "scheduler` (and workers with `clinic-app cluster worker ADDRESS`) and check the "
            "address.", address=address, details=repr(exc)) from exc
    out: list[Outcome] = []
    with client:
        stamp = dt.datetime.now(dt.UTC).strftime("%Y%m%dT%H%M%S%f")
        futures = {client.submit(claimed_work, db_url, rid, options, lease_s, pure=False,
                                 key=f"clinic-recording-{rid}-{stamp}"): rid
                   for rid in recording_ids}
        out = collect_outcomes(
            futures, distributed.as_completed(futures), on_outcome, lambda rid, exc: (
                f"The cluster could not process recording {rid} ({exc!r}); run the same "
                "command again: the recording resumes where it stopped."))
    return out


def run_scheduler(host: str = "127.0.0.1", port: int = DEFAULT_PORT,
                  on_ready: Callable[[str], None] | None = None) -> None:
    """A Dask scheduler at host:port until interrupted (Ctrl+C)."""
    import asyncio

    distributed = distributed_module()

    async def serve() -> None:
        async with distributed.Scheduler(host=host, port=port, dashboard=False) as scheduler:
            if on_ready is not None:
                on_ready(scheduler.address)
            await scheduler.finished()

    try:
        asyncio.run(serve())
    except KeyboardInterrupt:
        pass


def run_worker(address: str, *, slots: int = 1, name: str | None = None,
               on_ready: Callable[[str], None] | None = None) -> None:
    """A Dask worker of the scheduler at `address`, processing `slots` recordings at once,
    until interrupted or the scheduler goes away."""
    import asyncio

    if not 1 <= slots <= 64:
        raise InvalidInput("A worker processes 1 to 64 recordings at once, not {slots}.",
                           slots=slots)
    distributed = distributed_module()

    async def serve() -> None:
        async with distributed.Worker(address, nthreads=slots, name=name or worker_name(),
                                      dashboard=False) as worker:
            if on_ready is not None:
                on_ready(worker.address)
            await worker.finished()

    try:
        asyncio.run(serve())
    except KeyboardInterrupt:
        pass
    except OSError as exc:
        raise InvalidInput("The Dask scheduler at {address} could not be reached; start it "
                           "with `clinic-app cluster scheduler` and check the address.",
                           address=address,
                           details=repr(exc)) from exc
