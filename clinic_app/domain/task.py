"""The Qt-free task context that long work (processing, reports) reports through.

The pipeline calls `progress()` and `check_cancelled()`; the CLI prints, the GUI wraps it in a
QObject worker whose signals carry the same values to the main thread (Orange3's TaskState).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, field

from clinic_app.domain.errors import Cancelled
from clinic_app.domain.sentence import Sentence


@dataclass
class TaskContext:
    """Progress and cancellation for one piece of long work.

    on_progress(fraction 0..1, message) is called from the worker thread; it must not touch
    widgets (the GUI forwards it through a signal).
    """

    on_progress: Callable[[float, str], None] | None = None
    _cancel: threading.Event = field(default_factory=threading.Event, repr=False)
    fraction: float = 0.0
    message: str = ""

    def progress(self, fraction: float, message: str = "", /, **fields: object) -> None:
        """`message` is an English template filled with `fields` (a domain.sentence.Sentence,
        so that a window can translate it; the command line prints the English)."""
        self.fraction = min(1.0, max(0.0, float(fraction)))
        if fields or (message and not isinstance(message, Sentence)):
            message = Sentence(message, **fields)
        self.message = message
        if self.on_progress is not None:
            self.on_progress(self.fraction, message)

    def cancel(self) -> None:
        self._cancel.set()

    @property
    def cancelled(self) -> bool:
        return self._cancel.is_set()

    def check_cancelled(self) -> None:
        """Raise `Cancelled` if the user asked to stop; call it between units of work."""
        if self._cancel.is_set():
            raise Cancelled()
