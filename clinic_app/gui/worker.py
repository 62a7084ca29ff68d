"""Long work off the GUI thread: a QObject worker on a QThread wrapping the Qt-free TaskContext.

The pipeline only knows `TaskContext` (progress fraction + message, a cancel flag, `Cancelled`);
this module turns its callbacks into queued signals, so widgets are touched only by slots that
run on the main thread (Orange3's TaskState, Anki's background ops). Progress is throttled to
at most one signal per `PROGRESS_INTERVAL_S`: a model calling back every frame must not flood
the event loop.
"""

from __future__ import annotations

import logging
import os
import threading
import time
from collections.abc import Callable
from typing import Any

from PySide6.QtCore import QObject, Qt, QThread, Signal, Slot

from clinic_app.domain.errors import Cancelled
from clinic_app.domain.task import TaskContext

log = logging.getLogger(__name__)

PROGRESS_INTERVAL_S = 0.05


class TaskWorker(QObject):
    """Runs `fn(task)` once on its thread; reports through signals only.

    Signals: progress(fraction, message), succeeded(result), failed(exception),
    cancelled(), done() - `done` always comes last, whatever the outcome.
    """

    progress = Signal(float, object)  # fraction, message (a domain.sentence.Sentence or str)
    succeeded = Signal(object)
    failed = Signal(object)
    cancelled = Signal()
    done = Signal()

    def __init__(self, fn: Callable[[TaskContext], Any], nice: int = 0) -> None:
        super().__init__()
        self._fn = fn
        self._nice = nice
        self._last_emit = 0.0
        self.task = TaskContext(on_progress=self._forward_progress)

    def _forward_progress(self, fraction: float, message: str) -> None:
        now = time.monotonic()
        if fraction >= 1.0 or now - self._last_emit >= PROGRESS_INTERVAL_S:
            self._last_emit = now
            self.progress.emit(fraction, message)

    @Slot()
    def run(self) -> None:
        if self._nice:
            _lower_this_thread(self._nice)
        try:
            result = self._fn(self.task)
        except Cancelled:
            self.cancelled.emit()
        except Exception as exc:  # noqa: BLE001 - handed to the main thread to be shown
            log.debug("task failed", exc_info=True)
            self.failed.emit(exc)
        else:
            self.succeeded.emit(result)
        finally:
            self.done.emit()

    def cancel(self) -> None:
        """Ask the task to stop at its next check; thread-safe (a threading.Event)."""
        self.task.cancel()


def _lower_this_thread(nice: int) -> None:
    """Give the calling thread (and the threads it starts: decoder, model thread pool) a
    lower CPU priority, so the GUI thread wins when the cores are busy. Linux sets nice per
    thread; elsewhere this quietly does nothing (QThread priorities are ignored there too)."""
    try:
        tid = threading.get_native_id()
        os.setpriority(os.PRIO_PROCESS, tid, min(19, os.getpriority(os.PRIO_PROCESS, tid) + nice))
    except (AttributeError, OSError):
        log.debug("could not lower the worker thread's priority", exc_info=True)


class TaskHandle(QObject):
    """A started worker and its thread, living on the main thread.

    The worker's signals are relayed through this object's slots, so whatever is connected to
    the handle's signals runs on the main thread even when it is a plain Python callable.
    """

    progress = Signal(float, object)  # fraction, message (a domain.sentence.Sentence or str)
    succeeded = Signal(object)
    failed = Signal(object)
    cancelled = Signal()
    done = Signal()

    _alive: set[TaskHandle] = set()

    def __init__(self, fn: Callable[[TaskContext], Any], name: str = "task", nice: int = 0) -> None:
        super().__init__()
        self.qthread = QThread()
        self.qthread.setObjectName(name)
        self.worker = TaskWorker(fn, nice=nice)
        self.worker.moveToThread(self.qthread)
        self.qthread.started.connect(self.worker.run)
        # quit from the worker's own thread: a main thread blocked in wait() (closing the
        # application) could not run a queued quit, and would wait for ever
        self.worker.done.connect(self.qthread.quit, Qt.ConnectionType.DirectConnection)
        self.worker.progress.connect(self._on_progress)
        self.worker.succeeded.connect(self._on_succeeded)
        self.worker.failed.connect(self._on_failed)
        self.worker.cancelled.connect(self._on_cancelled)
        self.worker.done.connect(self._on_done)
        self._finished = False

    def start(self) -> TaskHandle:
        TaskHandle._alive.add(self)
        self.qthread.start()
        return self

    def cancel(self) -> None:
        self.worker.cancel()

    @property
    def task(self) -> TaskContext:
        return self.worker.task

    def wait(self, timeout_ms: int = 30_000) -> bool:
        return self.qthread.wait(timeout_ms)

    def is_running(self) -> bool:
        return not self._finished

    @Slot(float, str)
    def _on_progress(self, fraction: float, message: str) -> None:
        self.progress.emit(fraction, message)

    @Slot(object)
    def _on_succeeded(self, result: object) -> None:
        self.succeeded.emit(result)

    @Slot(object)
    def _on_failed(self, exc: object) -> None:
        self.failed.emit(exc)

    @Slot()
    def _on_cancelled(self) -> None:
        self.cancelled.emit()

    @Slot()
    def _on_done(self) -> None:
        self._finished = True
        self.qthread.quit()
        self.qthread.wait(5_000)
        TaskHandle._alive.discard(self)
        self.done.emit()


def stop_all_tasks(timeout_ms: int = 60_000) -> bool:
    """Cancel every running task and wait for its thread (the application is closing):
    a QThread destroyed while running would abort the process."""
    handles = list(TaskHandle._alive)
    for h in handles:
        h.cancel()
    return all(h.wait(timeout_ms) for h in handles)


def run_task(
    fn: Callable[[TaskContext], Any],
    *,
    on_success: Callable[[Any], None] | None = None,
    on_failure: Callable[[BaseException], None] | None = None,
    on_progress: Callable[[float, str], None] | None = None,
    on_cancelled: Callable[[], None] | None = None,
    name: str = "task",
) -> TaskHandle:
    """Anki-style `op(fn).success(...).failure(...)`: callbacks run on the main thread."""
    handle = TaskHandle(fn, name)
    if on_success is not None:
        handle.succeeded.connect(on_success)
    if on_failure is not None:
        handle.failed.connect(on_failure)
    if on_progress is not None:
        handle.progress.connect(on_progress)
    if on_cancelled is not None:
        handle.cancelled.connect(on_cancelled)
    return handle.start()
