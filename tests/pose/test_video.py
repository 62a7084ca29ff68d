"""FrameSource on real recordings: order, resizing, and truncated or fake files."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from clinic_app.domain.errors import RecordingError
from clinic_app.pose.video import FrameSource
from tests.conftest import shared_file


def test_frames_in_order_and_resized():
    path = shared_file("pose2sim/single_cam01.mp4")
    with FrameSource(path, max_long_side=640, prefetch=4) as source:
        assert source.info.frame_count == 100
        assert source.scale == pytest.approx(640 / 1920)
        indices = []
        for index, frame in source:
            assert frame.dtype == np.uint8 and frame.shape == (640, 360, 3)
            indices.append(index)
    assert indices == list(range(100))


def test_start_frame_gives_the_same_pixels():
    path = shared_file("pose2sim/single_cam01.mp4")
    with FrameSource(path, max_long_side=320) as full:
        frames = {i: f for i, f in full if i in (40, 41)}
    with FrameSource(path, start_frame=40, max_long_side=320) as part:
        it = iter(part)
        first = next(it)
        second = next(it)
    assert first[0] == 40 and second[0] == 41
    assert np.array_equal(first[1], frames[40]) and np.array_equal(second[1], frames[41])


def _mjpg_copy(src, dst, frames: int = 30) -> None:
    """A real recording's first frames re-encoded as MJPG/.avi (its header states the count)."""
    import cv2

    cap = cv2.VideoCapture(str(src))
    writer = cv2.VideoWriter(str(dst), cv2.VideoWriter_fourcc(*"MJPG"), 30, (270, 480))
    for _ in range(frames):
        ok, frame = cap.read()
        assert ok
        writer.write(cv2.resize(frame, (270, 480)))
    writer.release()
    cap.release()


def test_truncated_recording_says_how_many_frames_were_readable(tmp_path):
    whole = tmp_path / "whole.avi"
    _mjpg_copy(shared_file("pose2sim/single_cam01.mp4"), whole)
    data = whole.read_bytes()
    cut = tmp_path / "cut.avi"
    cut.write_bytes(data[: len(data) // 2])
    with FrameSource(whole) as source:
        assert len(list(source)) == 30
    with pytest.raises(RecordingError) as err:
        with FrameSource(cut) as source:
            for _ in source:
                pass
    message = err.value.user_message
    assert "cut.avi is truncated or damaged" in message
    assert "of its 30 frames could be read" in message


def test_truncated_mp4_is_refused(tmp_path):
    data = shared_file("pose2sim/single_cam01.mp4").read_bytes()
    cut = tmp_path / "cut.mp4"
    cut.write_bytes(data[: len(data) // 2])  # this file keeps its index (moov) at the end
    with pytest.raises(RecordingError, match="cut.mp4"):
        FrameSource(cut)


def test_text_file_named_mp4_is_refused(tmp_path):
    fake = tmp_path / "notes.mp4"
    fake.write_text("this is not a video\n" * 50)
    with pytest.raises(RecordingError):
        FrameSource(fake)


def test_close_while_iterating_stops_the_reader(tmp_path):
    path = shared_file("pose2sim/single_cam01.mp4")
    copy = tmp_path / "copy.mp4"
    shutil.copyfile(path, copy)
    source = FrameSource(copy, max_long_side=200, prefetch=2)
    it = iter(source)
    next(it)
    source.close()
    assert source.started and not source.running


def test_start_at_or_past_the_end_yields_nothing():
    path = shared_file("pose2sim/single_cam01.mp4")
    with FrameSource(path, start_frame=100, max_long_side=200) as source:
        assert list(source) == []


def test_resuming_a_truncated_file_past_its_readable_part_says_so(tmp_path):
    whole = tmp_path / "whole.avi"
    _mjpg_copy(shared_file("pose2sim/single_cam01.mp4"), whole)
    data = whole.read_bytes()
    cut = tmp_path / "cut.avi"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(RecordingError, match=r"only \d+ of its 30 frames could be read"):
        with FrameSource(cut, start_frame=25) as source:
            list(source)
