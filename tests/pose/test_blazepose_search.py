"""Finding small people: when the body search runs, its grid, what counts as a person, resume."""

from __future__ import annotations

import json

import numpy as np
import pytest

from clinic_app.domain.errors import ModelFilesMissing
from clinic_app.pose.blazepose.duplicates import made_of_others
from clinic_app.pose.blazepose.landmarks import LandmarkResult
from clinic_app.pose.blazepose.roi import Region
from clinic_app.pose.blazepose.search import (
    body_search_regions,
    needs_body_search,
    plausible,
    upside_down,
)
from clinic_app.pose.factory import create_estimator
from clinic_app.pose.video import FrameSource
from tests.conftest import shared_file


def _stick_figure(cx: float, top: float, height: float) -> np.ndarray:
    """33 BlazePose joints of an upright person `height` px tall (arms down), frame px."""
    kp = np.zeros((33, 2))
    h = height
    kp[0:11] = [cx, top + 0.06 * h]  # the face
    kp[11], kp[12] = [cx + 0.12 * h, top + 0.18 * h], [cx - 0.12 * h, top + 0.18 * h]
    kp[13], kp[14] = [cx + 0.15 * h, top + 0.35 * h], [cx - 0.15 * h, top + 0.35 * h]
    kp[15:23:2] = [cx + 0.16 * h, top + 0.5 * h]
    kp[16:23:2] = [cx - 0.16 * h, top + 0.5 * h]
    kp[23], kp[24] = [cx + 0.08 * h, top + 0.52 * h], [cx - 0.08 * h, top + 0.52 * h]
    kp[25], kp[26] = [cx + 0.08 * h, top + 0.75 * h], [cx - 0.08 * h, top + 0.75 * h]
    kp[27:33:2] = [cx + 0.08 * h, top + h]
    kp[28:33:2] = [cx - 0.08 * h, top + h]
    return kp


def test_the_body_search_runs_only_where_people_are_too_small_for_the_detector() -> None:
    assert needs_body_search(200, 115)  # MMASD
    assert not needs_body_search(360, 640)  # bench pose's 640 px clip
    assert not needs_body_search(1920, 1080) and not needs_body_search(640, 480)
    grid = body_search_regions(200, 115)
    sizes = sorted({round(r.size) for r in grid})
    assert sizes[0] <= 0.5 * 115 * 1.25 + 1 and sizes[-1] >= 115
    assert 30 <= len(grid) <= 80  # a sweep of a few seconds' frames at most
    centres = np.array([[r.cx, r.cy] for r in grid])
    assert centres[:, 0].min() < 40 and centres[:, 0].max() > 160  # both sides covered


def test_what_counts_as_a_person() -> None:
    conf = np.full(33, 0.9)
    person = _stick_figure(100, 20, 80)
    assert plausible(person, conf, 200, 115)
    assert not plausible(_stick_figure(100, 20, 8), conf, 200, 115)  # a head-sized skeleton
    assert not plausible(_stick_figure(100, -100, 120), conf, 200, 115)  # above the frame
    assert not plausible(person, np.full(33, 0.6), 200, 115)  # the model unsure of it
    assert plausible(person, np.full(33, 0.6), 200, 115, followed=True)  # followed: kept
    wide = _stick_figure(200, 20, 80)
    wide[:, 0] = 200 + (wide[:, 0] - 200) * 9  # stretched over people seated side by side
    assert not plausible(wide, conf, 400, 115)
    hips_hidden = conf.copy()
    hips_hidden[[23, 24, 25, 26, 27, 28, 29, 30, 31, 32]] = 0.0
    assert not plausible(person, hips_hidden, 200, 115)  # someone new needs three torso joints
    hips_hidden[:23] = 1.0
    assert plausible(person, hips_hidden, 200, 115, followed=True)  # behind a table: kept


def test_a_run_on_a_small_clip_resumes_bit_for_bit_with_its_search_state(tmp_path) -> None:
    """MMASD as: the sweep's position and the lost people are part of the saved state."""
    path = shared_file("mmasd/as_40533_D8_001_i.gif")
    try:
        full, first = create_estimator("blazepose"), create_estimator("blazepose")
    except ModelFilesMissing as exc:
        pytest.skip(f"BlazePose model files not installed: {exc.user_message}")
    out_full, out_resumed = [], []
    with FrameSource(path) as source:
        for index, frame in source:
            if index >= 60:
                break
            out_full.append(full.estimate(frame, index))
            if index < 30:
                first.estimate(frame, index)
                if index == 29:
                    state = json.loads(json.dumps(first.get_state()))
                    assert state["finder"]["cursor"] > 0
                    resumed = create_estimator("blazepose")
                    resumed.set_state(state)
            else:
                out_resumed.append(resumed.estimate(frame, index))
    for a, b in zip(out_full[30:], out_resumed, strict=True):
        assert [p.region_id for p in a] == [p.region_id for p in b]
        for pa, pb in zip(a, b, strict=True):
            assert np.array_equal(pa.keypoints_2d, pb.keypoints_2d)
    assert sum(len(a) for a in out_resumed) >= 40


def _result(keypoints: np.ndarray) -> LandmarkResult:
    n = keypoints.shape[0]
    return LandmarkResult(keypoints_2d=keypoints, visibility=np.ones(n), presence=np.ones(n),
                          world=np.zeros((n, 3)), pose_score=1.0,
                          next_region=Region(0.0, 0.0, 1.0, 0.0))


def test_a_new_skeleton_made_of_two_followed_people_is_no_third_person() -> None:
    """MMASD bs: a skeleton with its head on the child's chest and its limbs on the adult beside
    him; two real people side by side, or a third person beside them, are kept."""
    child, adult = _stick_figure(100, 30, 60), _stick_figure(150, 10, 80)
    mixed = np.vstack([child[:13] + (0.0, 12.0), adult[13:]])
    kw = {"same_person_distance": 0.1, "duplicate_fraction": 0.5}
    assert made_of_others(_result(mixed), [_result(child), _result(adult)], **kw)
    third = _stick_figure(40, 20, 70)
    assert not made_of_others(_result(third), [_result(child), _result(adult)], **kw)
    assert not made_of_others(_result(mixed), [_result(adult)], **kw)  # one other: is_duplicate


def test_the_first_frame_is_swept_whole_and_everyone_in_view_is_found_at_once() -> None:
    """MMASD ms and mfs: on the first frame the whole grid is tried, so the child and the adult
    are both followed from frame 0 (a few regions per frame took up to 11 frames to reach the
    man of ms); on the next frames the sweep goes on a few regions at a time."""
    from clinic_app.benchmarks.labels import clip_by_name
    from clinic_app.benchmarks.people_score import match_strength, track_boxes

    for name, adult in (("ms", "man"), ("mfs", "therapist")):
        clip = clip_by_name(name)
        try:
            est = create_estimator("blazepose")
        except ModelFilesMissing as exc:
            pytest.skip(f"BlazePose model files not installed: {exc.user_message}")
        with FrameSource(clip.path()) as source:
            frames = [frame for index, frame in source if index < 2]
        people = est.estimate(frames[0], 0)
        grid = len(body_search_regions(frames[0].shape[1], frames[0].shape[0]))
        swept = est.finder.sweep_runs  # the whole grid, unless the people limit came first
        assert 0.75 * grid < swept <= grid
        est.estimate(frames[1], 1)
        assert est.finder.sweep_runs == swept + est.search_per_frame
        found = set()
        for p in people:
            box = track_boxes(p.keypoints_2d[None], p.confidences[None], p.box_xyxy[None])[0]
            found |= {q.id for q in clip.people if match_strength(box, q.box_at(0)) > 0.0}
        assert {"child", adult} <= found, (name, found)
        est.close()


def test_two_skeletons_agreeing_on_the_joints_both_see_are_one_person() -> None:
    """MMASD sac: two regions on one seated woman read her hidden legs differently, so their
    boxes overlap under DUPLICATE_BOX_IOU and most of the 33 joints disagree, but the joints
    both see agree; a child in front of an adult overlaps as much and agrees on few joints."""
    from clinic_app.pose.blazepose.duplicates import (
        DUPLICATE_BOX_IOU,
        SHARED_BOX_IOU,
        box_iou,
        confident_box,
        is_duplicate,
        joint_agreement,
    )

    kw = {"is_new": False, "same_person_distance": 0.1, "duplicate_fraction": 0.5}
    woman = _result(_stick_figure(100, 30, 80))
    woman.visibility[25:33] = 0.2  # the lower legs, hidden, are not seen
    other_read = _stick_figure(100, 30, 80)
    other_read[25:33] += (16.0, 0.0)  # the other region puts them out to one side, seen
    other_read[13:23] += (4.0, 2.0)  # and the arms a little off
    second = _result(other_read)
    overlap = box_iou(confident_box(woman), confident_box(second))
    assert SHARED_BOX_IOU <= overlap < DUPLICATE_BOX_IOU
    assert joint_agreement(woman, second) >= 0.5
    assert is_duplicate(second, woman, **kw)

    adult, child = _result(_stick_figure(100, 10, 90)), _result(_stick_figure(108, 38, 62))
    assert box_iou(confident_box(adult), confident_box(child)) >= SHARED_BOX_IOU
    assert joint_agreement(adult, child) < 0.5
    assert not is_duplicate(child, adult, **kw)


def test_a_skeleton_from_one_persons_head_to_anothers_legs_gives_the_legs_back() -> None:
    """MMASD as: a region reaching from the therapist's head down to the child's legs beside
    him. Its legs are the child's, its upper body is not: the legs are taken from it; two
    people standing side by side, or one person found twice, are not judged so."""
    from clinic_app.pose.blazepose.duplicates import LOWER_JOINTS, legs_on, without_legs

    adult, child = _stick_figure(70, 5, 90), _stick_figure(110, 30, 70)
    span = np.vstack([adult[:23], child[23:]])
    assert legs_on(_result(span), _result(child), duplicate_fraction=0.5)
    assert not legs_on(_result(adult), _result(child), duplicate_fraction=0.5)  # side by side
    assert not legs_on(_result(child + 1.0), _result(child), duplicate_fraction=0.5)  # one, twice
    legs_hidden = _result(span)
    legs_hidden.visibility[25:33] = 0.2  # the legs unseen: nothing to judge by
    assert not legs_on(legs_hidden, _result(child), duplicate_fraction=0.5)
    split = without_legs(_result(span))
    conf = split.visibility * split.presence
    assert (conf[LOWER_JOINTS] == 0).all() and (conf[:23] == 1).all()
    assert (split.keypoints_2d == span).all()


def test_a_new_person_standing_on_their_head_is_not_plausible() -> None:
    """MMASD as: a skeleton with its hips above its shoulders between the child and the
    therapist; someone already followed may bend down, and a person lying down is a person."""
    conf = np.ones(33)
    upright = _stick_figure(100, 20, 80)
    flipped = upright.copy()
    flipped[:, 1] = 120.0 - flipped[:, 1]  # head down, feet up, in the same place
    assert plausible(upright, conf, 200, 115)
    assert not plausible(flipped, conf, 200, 115)
    assert plausible(flipped, conf, 200, 115, followed=True)
    lying = np.stack([upright[:, 1] + 40.0, upright[:, 0] - 40.0], axis=1)  # on its side
    assert not upside_down(lying, conf >= 0.5)


def test_a_near_miss_of_the_first_sweep_is_tried_again_on_the_next_frames() -> None:
    """MMASD sac: the seated woman at the left, in dark clothes, is a near miss of frame 0's
    sweep and is followed from frame 1 (the sweep alone came back to her on frame 27); the near
    misses are part of the saved state. bs: the toy robot on the mat, a near miss as well, is
    not taken on the next frames, being shorter than the smallest person expected."""
    from clinic_app.benchmarks.labels import clip_by_name
    from clinic_app.benchmarks.people_score import match_strength, track_boxes

    def on(people, clip, frame_index):
        found = []
        for p in people:
            box = track_boxes(p.keypoints_2d[None], p.confidences[None], p.box_xyxy[None])[0]
            found.append({q.id for q in clip.people
                          if q.visible_at(frame_index)
                          and match_strength(box, q.box_at(frame_index)) > 0.0})
        return found

    try:
        est, resumed, without = (create_estimator("blazepose") for _ in range(3))
    except ModelFilesMissing as exc:
        pytest.skip(f"BlazePose model files not installed: {exc.user_message}")
    sac = clip_by_name("sac")
    with FrameSource(sac.path()) as source:
        frames = [frame for index, frame in source if index < 2]
    assert not any("left" in ids for ids in on(est.estimate(frames[0], 0), sac, 0))
    state = json.loads(json.dumps(est.get_state()))
    assert state["finder"]["near"], "frame 0 left no near miss"
    resumed.set_state(state)
    without.set_state({**state, "finder": {**state["finder"], "near": []}})
    people = est.estimate(frames[1], 1)
    assert any("left" in ids for ids in on(people, sac, 1)), on(people, sac, 1)
    again = resumed.estimate(frames[1], 1)
    assert [p.region_id for p in again] == [p.region_id for p in people]
    for a, b in zip(people, again, strict=True):
        assert np.array_equal(a.keypoints_2d, b.keypoints_2d)
    assert not any("left" in ids for ids in on(without.estimate(frames[1], 1), sac, 1))

    bs = clip_by_name("bs")
    est.reset()
    with FrameSource(bs.path()) as source:
        for index, frame in source:
            if index > est.finder.sweep_period(frame.shape[1], frame.shape[0]):
                break
            people = est.estimate(frame, index)
            if index == 0:
                assert est.finder.near, "the robot is no near miss on frame 0"
            assert all(on(people, bs, index)), (index, [p.box_xyxy for p in people])
    for e in (est, resumed, without):
        e.close()
