"""The model runs of one frame shared out over the cores: one-thread interpreters, one per core.

XNNPACK spreads one invoke of the landmark model over its threads, but the Python around
each invoke (the crop, the colour conversion, the heatmap refinement: holding the interpreter
lock) leaves the other core idle, and the threads that wait for each other's share burn CPU
the rest of the process needs. The regions of a frame are independent of each other, so
instead each lane (the calling thread, and one helper thread per further core) runs whole
landmark runs on its own one-thread interpreter: while one lane is in Python, the other is
in the model. The detector's windows are shared out the same way.

Which lane makes a run changes nothing in its result: the interpreters are the same model,
and XNNPACK computes each output the same way whatever the number of threads
(tests/pose/test_blazepose_lanes.py compares them bit for bit on real video). The caller
still takes the results one by one, in its own order, so every decision made on them is
the sequential one.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from clinic_app.pose.blazepose.detector import PoseDetector, Window
from clinic_app.pose.blazepose.landmarks import LandmarkModel, LandmarkResult
from clinic_app.pose.blazepose.roi import Region

_PENDING, _RUNNING, _DONE = 0, 1, 2

#: the detector's raw output on one window: scores (K,) and boxes+keypoints (K, 12), frame px
Raw = tuple[np.ndarray, np.ndarray]


@dataclass
class Lane:
    """One lane's models (each used by one thread at a time). `solo`: a landmark model of all
    the threads, for a run that has the cores to itself (the calling lane only)."""

    landmarks: LandmarkModel
    detector: PoseDetector
    solo: LandmarkModel | None = None

    def close(self) -> None:
        for model in (self.landmarks, self.detector, self.solo):
            if model is not None:
                model.close()


@dataclass
class _Job:
    target: Region | Window
    state: int = _PENDING
    result: Any = field(default=None, repr=False)


class FrameRuns:
    """The model runs asked for on one frame: queued with add(), taken with result().

    Helper lanes take the queued runs in order; result(i) in the calling thread makes run i
    itself, on its own lane's models, when no helper has started it, else waits for it.
    close() drops the runs not started and waits for those running, so nothing reads the
    frame after it.
    """

    def __init__(self, frame_bgr: np.ndarray, with_segmentation: bool,
                 wake: Callable[[FrameRuns], None]) -> None:
        self.frame = frame_bgr
        self.with_segmentation = with_segmentation
        self._wake = wake
        self._jobs: list[_Job] = []
        self._next = 0  # the first job perhaps still pending
        self._cond = threading.Condition()
        self._closed = False

    def add(self, targets: list[Region] | list[Window]) -> list[int]:
        """Queue a landmark run on each region, or a detector run on each window; their
        indices for result()."""
        with self._cond:
            first = len(self._jobs)
            self._jobs.extend(_Job(target) for target in targets)
            indices = list(range(first, len(self._jobs)))
        if indices:
            self._wake(self)
        return indices

    def _claim(self, index: int | None = None, last: bool = False) -> _Job | None:
        """Mark a pending job running and return it: job `index`, else the last pending one
        (`last`), else the first."""
        with self._cond:
            if self._closed:
                return None
            if index is not None:
                candidates = [self._jobs[index]]
            elif last:
                candidates = self._jobs[self._next:][::-1]
            else:
                while self._next < len(self._jobs) and self._jobs[self._next].state != _PENDING:
                    self._next += 1
                candidates = self._jobs[self._next:self._next + 1]
            for job in candidates:
                if job.state == _PENDING:
                    job.state = _RUNNING
                    return job
            return None

    def _run(self, job: _Job, lane: Lane, alone: bool = False) -> None:
        result: LandmarkResult | Raw | BaseException
        try:
            if isinstance(job.target, Window):
                result = lane.detector.raw_detections(self.frame, job.target)
            else:
                model = lane.solo if alone and lane.solo is not None else lane.landmarks
                result = model.run(self.frame, job.target,
                                   with_segmentation=self.with_segmentation)
        except BaseException as exc:  # handed to the caller by result()
            result = exc
        with self._cond:
            job.result = result
            job.state = _DONE
            self._cond.notify_all()

    def drain(self, lane: Lane) -> None:
        """In a helper lane: make queued runs until none is left."""
        while (job := self._claim()) is not None:
            self._run(job, lane)

    def result(self, index: int, lane: Lane) -> Any:
        """Run `index`'s result (a LandmarkResult, or a window's Raw). The calling `lane`
        makes it where nobody started it (on its `solo` model where it is the last run left);
        where a helper has, the caller makes the last run still pending meanwhile (the
        helpers take them from the front) rather than wait idle."""
        job = self._claim(index)
        if job is not None:
            alone = all(other is job or other.state == _DONE for other in self._jobs)
            self._run(job, lane, alone)
        job = self._jobs[index]
        while job.state != _DONE:
            other = self._claim(last=True)
            if other is None:
                break
            self._run(other, lane)
        with self._cond:
            while job.state != _DONE:
                if job.state == _PENDING:  # closed before anyone made it
                    raise RuntimeError("a landmark run asked for after its frame was closed")
                self._cond.wait()
        if isinstance(job.result, BaseException):
            raise job.result
        return job.result

    def landmarks(self, index: int, lane: Lane) -> LandmarkResult:
        result = self.result(index, lane)
        assert isinstance(result, LandmarkResult)
        return result

    def close(self) -> None:
        with self._cond:
            self._closed = True
            while any(job.state == _RUNNING for job in self._jobs):
                self._cond.wait()


class Lanes:
    """The helper lanes of one estimator: a thread for each of `lanes`.

    The calling thread is a lane too (its models are the estimator's own), so there is one
    helper lane for each core to use but one. close() ends the threads.
    """

    def __init__(self, lanes: list[Lane]) -> None:
        self.lanes = lanes
        self._executors = [ThreadPoolExecutor(max_workers=1,
                                              thread_name_prefix=f"blazepose-lane-{n + 1}")
                           for n in range(len(lanes))]

    def frame(self, frame_bgr: np.ndarray, with_segmentation: bool = False) -> FrameRuns:
        return FrameRuns(frame_bgr, with_segmentation, self._wake)

    def _wake(self, runs: FrameRuns) -> None:
        # one drain per helper and add(): a helper still draining takes the new runs too, and
        # the drains that find nothing left return at once
        for lane, executor in zip(self.lanes, self._executors, strict=True):
            executor.submit(runs.drain, lane)

    def close(self) -> None:
        for executor in self._executors:
            executor.shutdown(wait=True, cancel_futures=True)
        for lane in self.lanes:
            lane.close()
        self._executors, self.lanes = [], []
