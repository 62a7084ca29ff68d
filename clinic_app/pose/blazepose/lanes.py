"""The landmark runs of one frame shared out over the cores: one interpreter per core.

XNNPACK spreads one invoke of the landmark model over its threads, but the Python around
each invoke (the crop, the colour conversion, the heatmap refinement: holding the interpreter
lock) leaves the other core idle, and the threads that wait for each other's share burn CPU
the rest of the process needs. The regions of a frame are independent of each other, so
instead each lane (the calling thread, and one helper thread per further core) runs whole
landmark runs on its own one-thread interpreter: while one lane is in Python, the other is
in the model.

Which lane runs a region changes nothing in its result: the interpreters are the same model,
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

import numpy as np

from clinic_app.pose.blazepose.landmarks import LandmarkModel, LandmarkResult
from clinic_app.pose.blazepose.roi import Region

_PENDING, _RUNNING, _DONE = 0, 1, 2


@dataclass
class _Job:
    region: Region
    state: int = _PENDING
    result: LandmarkResult | BaseException | None = field(default=None, repr=False)


class FrameRuns:
    """The landmark runs asked for on one frame: queued with add(), taken with result().

    Helper lanes take the queued runs in order; result(i) in the calling thread makes run i
    itself on its own model when no helper has started it, else waits for it. close() drops the
    runs not started and waits for those running, so nothing reads the frame after it.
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

    def add(self, regions: list[Region]) -> list[int]:
        """Queue a run on each of `regions`; their indices for result()."""
        with self._cond:
            first = len(self._jobs)
            self._jobs.extend(_Job(region) for region in regions)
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
                job = self._jobs[index]
                if job.state != _PENDING:
                    return None
                job.state = _RUNNING
                return job
            if last:
                for job in reversed(self._jobs[self._next:]):
                    if job.state == _PENDING:
                        job.state = _RUNNING
                        return job
                return None
            while self._next < len(self._jobs):
                job = self._jobs[self._next]
                self._next += 1
                if job.state == _PENDING:
                    job.state = _RUNNING
                    return job
            return None

    def _run(self, job: _Job, model: LandmarkModel) -> None:
        try:
            result: LandmarkResult | BaseException = model.run(
                self.frame, job.region, with_segmentation=self.with_segmentation)
        except BaseException as exc:  # handed to the caller by result()
            result = exc
        with self._cond:
            job.result = result
            job.state = _DONE
            self._cond.notify_all()

    def drain(self, model: LandmarkModel) -> None:
        """In a helper lane: make queued runs until none is left."""
        while (job := self._claim()) is not None:
            self._run(job, model)

    def alone(self) -> bool:
        """Whether no run is pending or running: a run made now has the cores to itself."""
        with self._cond:
            return all(job.state == _DONE for job in self._jobs)

    def result(self, index: int, model: LandmarkModel,
               solo: LandmarkModel | None = None) -> LandmarkResult:
        """Run `index`'s landmarks. The caller's own `model` makes it where nobody started it
        (`solo`, a model of all the threads, where it is the last run left); where a helper
        has, the caller makes the last run still pending meanwhile (the helpers take them
        from the front) rather than wait idle."""
        job = self._claim(index)
        if job is not None:
            last = solo is not None and all(
                other is job or other.state == _DONE for other in self._jobs)
            self._run(job, solo if last and solo is not None else model)
        job = self._jobs[index]
        while job.state != _DONE:
            other = self._claim(last=True)
            if other is None:
                break
            self._run(other, model)
        with self._cond:
            while job.state != _DONE:
                self._cond.wait()
        if isinstance(job.result, BaseException):
            raise job.result
        assert job.result is not None
        return job.result

    def close(self) -> None:
        with self._cond:
            self._closed = True
            while any(job.state == _RUNNING for job in self._jobs):
                self._cond.wait()


class Lanes:
    """The helper lanes of one estimator: `helpers` threads, each with its own model.

    The calling thread is a lane too (its model is the estimator's own), so `helpers` is the
    number of cores to use less one. close() ends the threads.
    """

    def __init__(self, make_model: Callable[[], LandmarkModel], helpers: int) -> None:
        self._models = [make_model() for _ in range(helpers)]
        self._executors = [ThreadPoolExecutor(max_workers=1,
                                              thread_name_prefix=f"blazepose-lane-{n + 1}")
                           for n in range(helpers)]

    def frame(self, frame_bgr: np.ndarray, with_segmentation: bool = False) -> FrameRuns:
        return FrameRuns(frame_bgr, with_segmentation, self._wake)

    def _wake(self, runs: FrameRuns) -> None:
        # one drain per helper and add(): a helper still draining takes the new runs too, and
        # the drains that find nothing left return at once
        for model, executor in zip(self._models, self._executors, strict=True):
            executor.submit(runs.drain, model)

    def close(self) -> None:
        for executor in self._executors:
            executor.shutdown(wait=True, cancel_futures=True)
        for model in self._models:
            model.close()
        self._executors, self._models = [], []
