"""Items made in a thread of their own and handed, in order, to the thread that consumes them.

The frame reader (pose.video.FrameSource: decoding) and the estimator run ahead of the loop
(pose.ahead.EstimatesAhead: the pose models) both work this way: a producer thread puts items
into a bounded queue, so it runs at most `depth` items ahead; an exception it raises comes out
of the consumer's iteration after every item made before it; close() stops the producer and
waits for it. `Produced` is the base of both: the producer thread's CPU time, whether it
started and still runs, close() and the `with` block.
"""

from __future__ import annotations

import queue
import threading
import time
from collections.abc import Callable, Iterator
from typing import Self

_END = object()


class Handover:
    """A bounded queue between one producer thread and the consuming thread.

    The producer (the `produce` callable given to items()) puts each item with put(), which
    returns False once close() was called (stop producing then), and calls finish() after its
    last item; an exception it raises is handed over in place of the next item.
    """

    def __init__(self, depth: int, name: str) -> None:
        self._queue: queue.Queue[object] = queue.Queue(maxsize=max(1, int(depth)))
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._name = name
        #: CPU seconds the producer thread has spent (set when it ends)
        self.cpu_s = 0.0

    @property
    def stopping(self) -> bool:
        """Whether close() was called: the producer should stop."""
        return self._stop.is_set()

    @property
    def started(self) -> bool:
        return self._thread is not None

    @property
    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def put(self, item: object) -> bool:
        """Hand `item` over, waiting while the queue is full; False once stopping."""
        while not self._stop.is_set():
            try:
                self._queue.put(item, timeout=0.1)
                return True
            except queue.Full:
                continue
        return False

    def finish(self) -> None:
        """Say that the producer made its last item."""
        self.put(_END)

    def items(self, produce: Callable[[], None]) -> Iterator[object]:
        """Start `produce` in its own thread and yield what it hands over, in order, until it
        finishes, fails (the exception is raised here) or is closed."""
        if self._thread is not None:
            raise RuntimeError(f"the {self._name} thread's items can be taken only once")
        self._thread = threading.Thread(target=self._run, args=(produce,), name=self._name,
                                        daemon=True)
        self._thread.start()
        while True:
            try:
                item = self._queue.get(timeout=0.5)
            except queue.Empty:
                if self._thread.is_alive():
                    continue
                return  # closed while iterating
            if item is _END:
                return
            if isinstance(item, BaseException):
                raise item
            yield item

    def _run(self, produce: Callable[[], None]) -> None:
        cpu0 = time.thread_time()
        try:
            produce()
        except BaseException as exc:  # noqa: BLE001 - handed to the consuming thread
            self.put(exc)
        finally:
            self.cpu_s = time.thread_time() - cpu0

    def stop(self) -> None:
        """Ask the producer to stop, without waiting for it."""
        self._stop.set()

    def close(self, timeout_s: float) -> None:
        """Stop the producer and wait up to `timeout_s` for its thread to end."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=timeout_s)


class Produced:
    """Base of an iterable whose items a thread of its own makes through `self._handover`."""

    _handover: Handover
    #: how long close() waits for the producer thread
    close_timeout_s = 5.0

    @property
    def cpu_s(self) -> float:
        """CPU seconds the producer thread has spent (its libraries' own worker threads not
        included)."""
        return self._handover.cpu_s

    @property
    def started(self) -> bool:
        return self._handover.started

    @property
    def running(self) -> bool:
        return self._handover.running

    def close(self) -> None:
        """Stop the producer and wait for its thread."""
        self._handover.close(timeout_s=self.close_timeout_s)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
