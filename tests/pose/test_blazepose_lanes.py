"""The landmark runs of a frame spread over lanes (pose.blazepose.lanes) change nothing.

Real video, the real models: the Pose2Sim clip with two participants and a bystander, and a
real therapy clip (small children, body search, lost people looked for again), each estimated
with one lane (every run in turn on one interpreter of all the threads, the way before lanes)
and with a lane per core; every output and every resume state must be the same bit for bit.
"""

from __future__ import annotations

import threading

import numpy as np
import pytest

from clinic_app.domain.errors import ModelFilesMissing
from clinic_app.pose.blazepose.roi import Region
from clinic_app.pose.factory import create_estimator
from clinic_app.pose.video import FrameSource
from tests.conftest import shared_file

pytestmark = pytest.mark.slow

FIELDS = ("box_xyxy", "keypoints_2d", "confidences", "joints_3d", "cam")


def _estimator(**options):
    try:
        return create_estimator("blazepose", **options)
    except ModelFilesMissing as exc:
        pytest.skip(f"BlazePose model files not installed: {exc.user_message}")


def _frames(relative: str, long_side: int | None, count: int) -> list[np.ndarray]:
    out = []
    with FrameSource(shared_file(relative), max_long_side=long_side) as source:
        for _, frame in source:
            out.append(frame.copy())
            if len(out) >= count:
                break
    return out


def _lane_threads() -> list[threading.Thread]:
    return [t for t in threading.enumerate() if t.name.startswith("blazepose-lane")]


def _same(a, b) -> None:
    assert len(a) == len(b)
    for p, q in zip(a, b, strict=True):
        assert p.region_id == q.region_id
        assert p.score == q.score
        for name in FIELDS:
            assert np.array_equal(getattr(p, name), getattr(q, name)), name


def _compare(frames: list[np.ndarray], **options) -> dict[str, int]:
    """Estimate `frames` with one lane and with lanes; assert everything equal; the runs made."""
    one = _estimator(lanes=False, num_threads=2, **options)
    lanes = _estimator(lanes=True, num_threads=2, **options)
    assert one._lanes is None and lanes._lanes is not None
    try:
        for index, frame in enumerate(frames):
            _same(one.estimate(frame, index), lanes.estimate(frame, index))
            assert one.get_state() == lanes.get_state(), index
        assert one.counts == lanes.counts
        return dict(lanes.counts)
    finally:
        one.close()
        lanes.close()


def test_lanes_give_the_sequential_results_on_three_people():
    counts = _compare(_frames("pose2sim/multi_cam01.mp4", 640, 60))
    # two participants and the bystander followed: several runs per frame to share out
    assert counts["landmark_runs"] > 2 * counts["frames"]
    assert not _lane_threads()


def test_lanes_give_the_sequential_results_on_small_children():
    # MMASD as: an adult lost behind a table and looked for again, small people swept for
    counts = _compare(_frames("mmasd/as_40533_D8_001_i.gif", None, 80))
    assert counts["landmark_runs"] > counts["frames"]


def test_lanes_resume_exactly_from_a_sequential_state():
    frames = _frames("pose2sim/multi_cam01.mp4", 640, 30)
    one = _estimator(lanes=False)
    for index, frame in enumerate(frames[:15]):
        one.estimate(frame, index)
    resumed = _estimator(lanes=True)
    resumed.set_state(one.get_state())
    try:
        for index, frame in enumerate(frames[15:], start=15):
            _same(one.estimate(frame, index), resumed.estimate(frame, index))
            assert one.get_state() == resumed.get_state()
    finally:
        one.close()
        resumed.close()


def test_one_thread_has_one_lane_and_threads_are_not_oversubscribed():
    # `process --workers N` gives each worker its share of the cores: with one thread there
    # is no helper; with two, one helper and every interpreter on one thread
    single = _estimator(lanes=True, num_threads=1)
    pair = _estimator(lanes=True, num_threads=2)
    try:
        assert single._lanes is None
        assert single.landmarks._num_threads == 1
        assert pair._lanes is not None and len(pair._lanes.lanes) == 1
        assert pair.landmarks._num_threads == 1
        assert pair._lanes.lanes[0].landmarks._num_threads == 1
    finally:
        single.close()
        pair.close()


def test_an_error_in_a_lane_comes_out_and_the_threads_end_on_close():
    estimator = _estimator(lanes=True, num_threads=2)
    lanes = estimator._lanes
    assert lanes is not None
    region = Region(50.0, 50.0, 80.0, 0.0)
    # OpenCV refuses to convert a float64 image: raised in whichever lane made the run
    runs = lanes.frame(np.zeros((100, 100, 3), np.float64))
    indices = runs.add([region, region, region])
    for index in indices:
        with pytest.raises(Exception, match="depth"):
            runs.result(index, estimator._lane)
    runs.close()
    # the lanes still work after it
    frame = _frames("pose2sim/multi_cam01.mp4", 640, 1)[0]
    runs = lanes.frame(frame)
    got = [runs.landmarks(i, estimator._lane) for i in runs.add([region] * 3)]
    runs.close()
    # a run asked for after its frame was closed is refused, not waited for
    (late,) = runs.add([region])
    with pytest.raises(RuntimeError):
        runs.result(late, estimator._lane)
    direct = estimator.landmarks.run(frame, region)
    for result in got:
        assert np.array_equal(result.keypoints_2d, direct.keypoints_2d)
    assert _lane_threads()
    estimator.close()
    assert not _lane_threads()
