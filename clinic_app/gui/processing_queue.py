"""The processing queue: recordings processed one after another on a worker thread.

The queue holds recording ids; each job calls the injected `process(recording_id, task)`
(the processing service, which resumes a cancelled or interrupted run by itself). Progress
arrives as a fraction and is turned here into what the therapist reads: frames done, frames per
second over this job, time left.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from PySide6.QtCore import QObject, Signal

from clinic_app.domain.task import TaskContext
from clinic_app.gui.worker import TaskHandle


@dataclass(frozen=True)
class JobProgress:
    """One progress report of the running job (fraction 0..1; fps and seconds left may be None)."""

    recording_id: int
    fraction: float
    message: str
    frames_done: int
    frame_count: int
    fps: float | None
    seconds_left: float | None

    def describe(self) -> str:
        parts = [f"{self.frames_done} / {self.frame_count} frames"]
        if self.fps is not None:
            parts.append(f"{self.fps:.1f} frames/s")
        if self.seconds_left is not None:
            m, s = divmod(int(round(self.seconds_left)), 60)
            parts.append(f"{m}:{s:02d} left")
        return " \u00b7 ".join(parts)


class ProcessingQueue(QObject):
    """FIFO of recordings; one job at a time; signals are emitted on the main thread."""

    #: how much lower the processing threads' CPU priority is than the GUI's (Linux nice)
    worker_nice = 10

    job_started = Signal(int)
    job_progress = Signal(object)  # JobProgress
    job_succeeded = Signal(int, object)  # recording id, ProcessingRun
    job_failed = Signal(int, object)  # recording id, exception
    job_cancelled = Signal(int)
    queue_changed = Signal()
    idle = Signal()

    def __init__(
        self,
        process: Callable[[int, TaskContext], Any],
        frame_count: Callable[[int], int],
        parent: QObject | None = None,
    ) -> None:
        super().__init__(parent)
        self._process = process
        self._frame_count = frame_count
        self._pending: deque[int] = deque()
        self._current: TaskHandle | None = None
        self._current_id: int | None = None
        self._t0 = 0.0
        self._f0: float | None = None
        self._fmax = 0.0
        self._frames = 1

    # --- queries ----------------------------------------------------------------------------
    def pending(self) -> list[int]:
        return list(self._pending)

    def current(self) -> int | None:
        return self._current_id

    def is_busy(self) -> bool:
        return self._current is not None

    # --- commands ---------------------------------------------------------------------------
    def enqueue(self, recording_id: int) -> bool:
        """Add a recording unless it is already queued or running; start when idle."""
        if recording_id == self._current_id or recording_id in self._pending:
            return False
        self._pending.append(recording_id)
        self.queue_changed.emit()
        self._start_next()
        return True

    def remove(self, recording_id: int) -> None:
        if recording_id in self._pending:
            self._pending.remove(recording_id)
            self.queue_changed.emit()

    def cancel_current(self) -> None:
        """Stop the running job at its next check; what it finished stays saved (resumable)."""
        if self._current is not None:
            self._current.cancel()

    def cancel_all(self) -> None:
        self._pending.clear()
        self.queue_changed.emit()
        self.cancel_current()

    def wait(self, timeout_ms: int = 60_000) -> bool:
        """Block until the running job's thread ends (for closing the application)."""
        return self._current.wait(timeout_ms) if self._current is not None else True

    # --- internals --------------------------------------------------------------------------
    def _start_next(self) -> None:
        if self._current is not None or not self._pending:
            if self._current is None:
                self.idle.emit()
            return
        rid = self._pending.popleft()
        self._current_id = rid
        self._frames = max(1, int(self._frame_count(rid)))
        self._t0 = time.monotonic()
        self._f0 = None
        self._fmax = 0.0
        handle = TaskHandle(lambda task: self._process(rid, task), name=f"process-{rid}",
                            nice=self.worker_nice)
        handle.progress.connect(self._on_progress)
        # the outcome arrives before `done` (the thread still ending): the recording is no
        # longer the current one from here on, so a slot of job_succeeded/failed/cancelled may
        # queue it again (it starts once the thread has ended) instead of being refused
        handle.succeeded.connect(lambda run, rid=rid: self._succeeded(rid, run))
        handle.failed.connect(lambda exc, rid=rid: self._failed(rid, exc))
        handle.cancelled.connect(lambda rid=rid: self._cancelled(rid))
        handle.done.connect(self._on_done)
        self._current = handle
        self.queue_changed.emit()
        self.job_started.emit(rid)
        handle.start()

    def _on_progress(self, fraction: float, message: str) -> None:
        if self._current_id is None:
            return
        # The pipeline reports frames estimated and, later, frames saved (a smaller fraction):
        # the bar shows the furthest point reached, it never runs backwards.
        fraction = max(fraction, self._fmax)
        self._fmax = fraction
        now = time.monotonic()
        if self._f0 is None:  # a resumed run starts part-way: rates count from here
            self._f0, self._t0 = fraction, now
        elapsed = now - self._t0
        done_here = (fraction - self._f0) * self._frames
        fps = done_here / elapsed if elapsed > 0.2 and done_here > 0 else None
        left = (1.0 - fraction) * self._frames / fps if fps else None
        self.job_progress.emit(
            JobProgress(
                recording_id=self._current_id,
                fraction=fraction,
                message=message,
                frames_done=int(round(fraction * self._frames)),
                frame_count=self._frames,
                fps=fps,
                seconds_left=left,
            )
        )

    def _job_over(self, recording_id: int) -> None:
        if self._current_id == recording_id:
            self._current_id = None

    def _succeeded(self, recording_id: int, run: object) -> None:
        self._job_over(recording_id)
        self.job_succeeded.emit(recording_id, run)

    def _failed(self, recording_id: int, exc: object) -> None:
        self._job_over(recording_id)
        self.job_failed.emit(recording_id, exc)

    def _cancelled(self, recording_id: int) -> None:
        self._job_over(recording_id)
        self.job_cancelled.emit(recording_id)

    def _on_done(self) -> None:
        self._current = None
        self._current_id = None
        self.queue_changed.emit()
        self._start_next()
