"""Processing in a child process, reported through the worker thread's TaskContext (Qt-free).

Why: in one process the model's native calls that keep Python's interpreter lock (TFLite's
allocate_tensors, anchor set-up, JSON encoding of resume state) froze the window for 40-60 ms
at a time while a recording was processed (clinic-app bench gui). A child process shares no
interpreter lock with the window, and a crash in native model code ends the child, not the
application: the run stays resumable and the window says what happened.

The worker thread calls `process_in_child(spec, recording_id, options, task)`, which starts the
child (spawn: a fresh interpreter, no Qt), forwards the child's progress to the parent's
TaskContext, passes a cancel on, and returns the child's ProcessingRun or raises what the child
raised (ClinicError with its sentence, Cancelled). The child builds its own Clinic from the
parent's `ClinicSpec` (same database, settings and backends) and is handed the same
ProcessingOptions, whole. This module imports no Qt, so the child never loads it.
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import threading
import traceback
from typing import TYPE_CHECKING, Any

from clinic_app.domain.errors import Cancelled, ClinicError
from clinic_app.domain.task import TaskContext

if TYPE_CHECKING:
    from clinic_app.services.clinic import ClinicSpec
    from clinic_app.services.processing import ProcessingOptions

log = logging.getLogger(__name__)

POLL_S = 0.05

CRASHED = ("Processing stopped unexpectedly (the model process ended with exit code {code}). "
           "What was saved is kept; use Resume interrupted to continue.")


#: the child's CPU priority below the window's (Linux/macOS nice), so the window wins a busy core
CHILD_NICE = 10


def _lower_priority(nice: int) -> None:
    try:
        import os

        current = os.getpriority(os.PRIO_PROCESS, 0)
        if current < nice:
            os.setpriority(os.PRIO_PROCESS, 0, nice)
    except (AttributeError, OSError):  # Windows: no nice; the child runs at normal priority
        pass


ErrorPayload = tuple[str, str, str, dict[str, object], str]


def _error_payload(exc: BaseException) -> ErrorPayload:
    """(module, class, template, fields, details): the sentence travels as its template and
    fields, so that the window can still translate it."""
    details = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    if isinstance(exc, ClinicError):
        return (type(exc).__module__, type(exc).__name__, exc.template, _picklable(exc.fields),
                exc.details or details)
    return ("", type(exc).__name__,
            "Processing stopped on an unexpected error; what was saved is kept.", {}, details)


def _picklable(fields: dict[str, object]) -> dict[str, object]:
    """`fields` as they are where they cross the pipe, else as text (the sentence reads the
    same; a format like {x:.2f} needs the number, which numbers keep)."""
    import pickle

    try:
        pickle.dumps(fields)
        return dict(fields)
    except Exception:  # noqa: BLE001 - any value that cannot cross the pipe is sent as text
        return {k: v if isinstance(v, (int, float)) else str(v) for k, v in fields.items()}


def _rebuild(payload: ErrorPayload) -> ClinicError:
    """The child's error as the same ClinicError class where it can be found, else ClinicError."""
    module, name, template, fields, details = payload
    cls: type[ClinicError] = ClinicError
    if module:
        try:
            import importlib

            found = getattr(importlib.import_module(module), name, None)
            if isinstance(found, type) and issubclass(found, ClinicError):
                cls = found
        except ImportError:
            pass
    try:
        return cls(template, details=details, **fields)
    except TypeError:  # a subclass with another constructor
        return ClinicError(template, details=details, **fields)


def _child_main(spec: ClinicSpec, recording_id: int, options: ProcessingOptions, conn: Any,
                cancel: Any) -> None:
    """Runs in the child: the processing service with a TaskContext that talks to the pipe."""
    _lower_priority(CHILD_NICE)
    finished = threading.Event()
    task = TaskContext(on_progress=lambda f, m: conn.send(("progress", (f, m))))

    def watch_cancel() -> None:
        while not finished.is_set():
            if cancel.wait(POLL_S):
                task.cancel()
                return

    threading.Thread(target=watch_cancel, name="cancel-watch", daemon=True).start()
    try:
        with spec.open(upgrade=False) as clinic:
            run = clinic.process(recording_id, options, task=task)
        conn.send(("done", run))
    except Cancelled:
        conn.send(("cancelled", None))
    except BaseException as exc:  # noqa: BLE001 - everything goes back to the window
        conn.send(("error", _error_payload(exc)))
    finally:
        finished.set()
        conn.close()


def process_in_child(spec: ClinicSpec, recording_id: int, options: ProcessingOptions,
                     task: TaskContext) -> Any:
    """Process one recording in a child process; blocks the calling (worker) thread only."""
    ctx = mp.get_context("spawn")
    receive, send = ctx.Pipe(duplex=False)
    cancel = ctx.Event()
    child = ctx.Process(target=_child_main, args=(spec, recording_id, options, send, cancel),
                        name=f"clinic-process-{recording_id}", daemon=True)
    child.start()
    send.close()
    try:
        while True:
            if task.cancelled:
                cancel.set()
            if receive.poll(POLL_S):
                try:
                    kind, payload = receive.recv()
                except EOFError:
                    child.join(5)
                    raise ClinicError(CRASHED, code=child.exitcode) from None
                if kind == "progress":
                    task.progress(*payload)
                elif kind == "done":
                    return payload
                elif kind == "cancelled":
                    raise Cancelled()
                elif kind == "error":
                    raise _rebuild(payload)
            elif not child.is_alive() and not receive.poll(0):
                raise ClinicError(CRASHED, code=child.exitcode)
    finally:
        child.join(10)
        if child.is_alive():
            log.warning("processing child %s did not end; killing it", child.pid)
            child.kill()
            child.join(5)
        receive.close()
