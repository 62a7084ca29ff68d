"""One person found twice, on real frames: the two cases `clinic-app bench children` counted.

The landmark model runs on real MMASD frames (read in place from ../shared/data) in regions
whose numbers (frame px) were taken from a run of the whole backend on that clip; no pixels are
kept here. Each case is one the earlier rules let through, so each test can fail.
"""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.domain.errors import ModelFilesMissing
from clinic_app.pose.blazepose.duplicates import (
    SETTLED_SCORE,
    is_duplicate,
    on_joints_of,
    unsure_on,
)
from clinic_app.pose.blazepose.roi import Region
from clinic_app.pose.factory import create_estimator
from clinic_app.pose.video import FrameSource
from tests.conftest import shared_file

RULES = {"same_person_distance": 0.1, "duplicate_fraction": 0.5}


def _frame(name: str, index: int) -> np.ndarray:
    from clinic_app.benchmarks.labels import clip_by_name

    path = shared_file(clip_by_name(name).file)
    with FrameSource(path) as source:
        for i, frame in source:
            if i == index:
                return frame
    raise AssertionError(f"{name} has no frame {index}")


def _estimator():  # type: ignore[no-untyped-def]
    try:
        return create_estimator("blazepose")
    except ModelFilesMissing as exc:
        pytest.skip(f"BlazePose model files not installed: {exc.user_message}")


def test_a_region_unsure_of_its_person_on_anothers_joints_reports_nobody() -> None:
    """MMASD ce, frame 51: the child slipped out of his region behind the kneeling adult; the
    region tried once more 1.4 x larger took in the standing adult beside him, and gave a
    skeleton (pose flag 0.60) with 0.64 of its joints on the adult's. No earlier rule calls it
    a duplicate (its same joints, box and shared joints do not agree with the adult's); it is
    unsure of its person and lies on someone else: not reported. The adult, clearly seen, is
    not judged so against it."""
    est = _estimator()
    frame = _frame("ce", 51)
    slid = est.landmarks.run(frame, Region(93.95611153795777, 65.4582775473584,
                                           1.4 * 114.383933550369, 0.23872011405489957))
    adult = est.landmarks.run(frame, Region(61.26886635842025, 41.70558939116138,
                                            102.2426968861137, 0.06163798976789603))
    est.close()
    assert 0.5 <= slid.pose_score < SETTLED_SCORE <= adult.pose_score
    assert not is_duplicate(slid, adult, is_new=False, **RULES)
    assert on_joints_of(slid, adult, RULES["same_person_distance"]) >= 0.6
    assert unsure_on(slid, adult, **RULES)
    assert not unsure_on(adult, slid, **RULES)


def test_a_squeezed_skeleton_on_a_new_region_is_not_followed() -> None:
    """MMASD sac, frame 0: two detections on the seated child; one region's skeleton reached
    from her head to her chest (pose flag 0.93), beside her own (0.999). Run again in the
    region its own landmarks predict, the model finds nobody there (0.004) and the child again
    in hers (0.999); the first frame reports her once."""
    from clinic_app.benchmarks.labels import clip_by_name
    from clinic_app.benchmarks.people_score import match_strength, track_boxes

    est = _estimator()
    frame = _frame("sac", 0)
    squeezed = est.landmarks.run(frame, Region(106.8792013467322, 42.617881642694556,
                                               84.19665605648163, -0.04119618022342131))
    own = est.landmarks.run(frame, Region(107.98862093816035, 71.55660690480997,
                                          125.48378404049029, -0.026848439379550282))
    assert squeezed.pose_score < est.min_pose_score <= own.pose_score

    people = est.estimate(frame, 0)
    est.close()
    clip = clip_by_name("sac")
    on = {}
    for q in clip.people:
        if q.visible_at(0):
            boxes = [track_boxes(p.keypoints_2d[None], p.confidences[None],
                                 p.box_xyxy[None])[0] for p in people]
            on[q.id] = sum(match_strength(b, np.asarray(q.box_at(0))) > 0.0 for b in boxes)
    assert on["child"] == 1, on
    assert all(n <= 1 for n in on.values()), on
