"""Estimating frames ahead of the loop that tracks, places and stores them.

A processing run has three kinds of work per frame: decoding (FFmpeg, in the frame reader's
thread, clinic_app.pose.video), the pose models (LiteRT), and the Python that follows them
(tracking, roles, placement, database commits). FFmpeg and LiteRT release the interpreter
lock while they work, so a thread that runs the estimator on frame n + 1 while the loop
handles frame n lets the three overlap on the machine's cores, instead of the models waiting
for the loop and the loop for the models.

The estimator is still called on one frame at a time, in the file's order, by one thread, so
what it returns is exactly what calling it in the loop returns. Its state is taken after each
frame (`Estimated.state`), because the loop's resume state must be the estimator's state after
the frame the loop has reached, not after the frames estimated beyond it.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Iterator
from typing import Any, NamedTuple

import numpy as np

from clinic_app.domain.skeleton import PersonFrame
from clinic_app.pose.handover import Handover, Produced

#: Frames estimated beyond the one the loop handles (each holds its frame's pixels).
DEFAULT_DEPTH = 4


class Estimated(NamedTuple):
    """One frame of the file as it leaves estimation."""

    frame_index: int  # in the file, from 0
    time_s: float | None  # container time (s), None where the file states none
    frame: np.ndarray | None  # BGR pixels; None for a frame the analysis step leaves out
    people: list[PersonFrame] | None  # None where the frame was not estimated
    state: dict[str, Any] | None  # the estimator's state after this frame (ahead only)
    seconds: float  # wall time the estimator took on this frame


Frames = Iterable[tuple[int, float | None, np.ndarray | None]]


def estimated_here(frames: Frames, estimator: Any, stop_at: int) -> Iterator[Estimated]:
    """The frames estimated in the calling thread, one by one (no state: the caller's
    estimator is where the loop is)."""
    for index, time_s, frame in frames:
        if frame is None or index >= stop_at:
            yield Estimated(index, time_s, frame, None, None, 0.0)
            if index >= stop_at:
                return
            continue
        t0 = time.perf_counter()
        people = estimator.estimate(frame, index)
        yield Estimated(index, time_s, frame, people, None, time.perf_counter() - t0)


class EstimatesAhead(Produced):
    """The frames estimated in a thread of their own, up to `depth` frames ahead.

    Iterate once, in the thread that consumes the results; an exception raised by the frames
    (a damaged file) or by the estimator comes out of the iteration at the frame where it
    happened, after every frame before it. Frames from `stop_at` on are not estimated. close()
    (or leaving the `with` block) stops the thread; the estimator may be used again after it.
    """

    #: close() waits this long for the estimator to finish its frame, so it is free again
    close_timeout_s = 10.0

    def __init__(self, frames: Frames, estimator: Any, *, stop_at: int,
                 depth: int = DEFAULT_DEPTH) -> None:
        self._frames = frames
        self._estimator = estimator
        self._stop_at = int(stop_at)
        self._handover = Handover(depth, "pose-ahead")

    def _work(self) -> None:
        for item in estimated_here(self._frames, self._estimator, self._stop_at):
            if self._handover.stopping:
                return
            if item.people is not None:
                item = item._replace(state=self._estimator.get_state())
            if not self._handover.put(item):
                return
        self._handover.finish()

    def __iter__(self) -> Iterator[Estimated]:
        for item in self._handover.items(self._work):
            assert isinstance(item, Estimated)
            yield item
