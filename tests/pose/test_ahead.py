"""Estimating ahead in a thread gives what estimating in the loop gives, in order, with the
estimator's state after each frame; errors come out where they happened; close() stops it."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.domain.errors import RecordingError
from clinic_app.pose.ahead import EstimatesAhead, estimated_here
from clinic_app.pose.factory import create_estimator
from clinic_app.pose.video import FrameSource
from tests.conftest import shared_file

FRAMES = 24


@pytest.fixture(scope="module")
def frames() -> list[tuple[int, float | None, np.ndarray | None]]:
    with FrameSource(shared_file("pose2sim/multi_cam01.mp4"), max_long_side=640,
                     step=2) as source:
        out = []
        for item in source.timed(skipped=True):
            out.append(item)
            if len(out) == FRAMES:
                break
    return out


def _people(people) -> list[tuple]:
    return [(p.region_id, p.keypoints_2d.tobytes(), p.joints_3d.tobytes(), p.cam.tobytes())
            for p in people]


def test_ahead_gives_the_loops_people_and_states_in_order(frames) -> None:
    here, ahead_est = create_estimator("blazepose"), create_estimator("blazepose")
    expected = []
    for item in estimated_here(frames, here, stop_at=10_000):
        state = here.get_state() if item.people is not None else None
        expected.append((item.frame_index, item.people is None, state,
                         _people(item.people or [])))
    with EstimatesAhead(frames, ahead_est, stop_at=10_000, depth=3) as ahead:
        got = [(i.frame_index, i.people is None, i.state, _people(i.people or []))
               for i in ahead]
    assert [g[0] for g in got] == [f[0] for f in frames]  # every frame, in the file's order
    assert sum(g[1] for g in got) == FRAMES // 2  # the step's frames pass unestimated
    assert got == expected
    assert any(g[3] for g in got)  # people were found: the comparison compared something


def test_frames_from_stop_at_are_not_estimated(frames) -> None:
    estimator = create_estimator("blazepose")
    with EstimatesAhead(frames, estimator, stop_at=6) as ahead:
        got = list(ahead)
    assert [i.frame_index for i in got] == [0, 1, 2, 3, 4, 5, 6]
    assert got[-1].people is None and estimator.counts["frames"] == 3  # 0, 2, 4


def test_an_error_comes_out_after_the_frames_before_it(frames) -> None:
    def damaged():
        yield from frames[:5]
        raise RecordingError("damaged after frame 4")

    seen = []
    with pytest.raises(RecordingError, match="damaged after frame 4"):
        with EstimatesAhead(damaged(), create_estimator("blazepose"), stop_at=10_000) as ahead:
            for item in ahead:
                seen.append(item.frame_index)
    assert seen == [0, 1, 2, 3, 4]


def test_close_part_way_stops_the_thread(frames) -> None:
    ahead = EstimatesAhead(frames, create_estimator("blazepose"), stop_at=10_000, depth=2)
    first = next(iter(ahead))
    ahead.close()
    assert first.frame_index == 0
    assert ahead.started and not ahead.running
