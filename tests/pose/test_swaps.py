"""Whole-body left/right swaps: undone within a chain of one orientation, real turns kept."""

from __future__ import annotations

import json

import numpy as np
import pytest

from clinic_app.domain.skeleton import PersonFrame
from clinic_app.pose.swaps import SwapRepair, orientation
from clinic_app.pose.tracking import left_right_pairs, mirror_permutation

J = 33
PERM = mirror_permutation("blazepose33", J)


def _person(facing: float, track_id: int = 0, swapped: bool = False) -> PersonFrame:
    """A person whose shoulders and hips are `facing` box sizes apart in x (+: left on the right)."""
    rng = np.random.default_rng(int(abs(facing) * 1000) + 7)
    kp = rng.uniform(100, 300, (J, 2))
    for a, b in left_right_pairs("blazepose33", J):
        mid = kp[a, 0]
        kp[a, 0], kp[b, 0] = mid + facing * 100, mid - facing * 100
    joints = rng.normal(0, 0.3, (J, 3))
    p = PersonFrame(
        box_xyxy=np.array([100, 0, 300, 200], np.float32), keypoints_2d=kp.astype(np.float32),
        confidences=np.linspace(0.5, 1.0, J).astype(np.float32),
        joints_3d=joints.astype(np.float32), cam=np.array([1.0, 0, 0], np.float32),
        track_id=track_id,
    )
    if swapped:
        p.keypoints_2d, p.confidences, p.joints_3d = (
            p.keypoints_2d[PERM], p.confidences[PERM], p.joints_3d[PERM])
    return p


def _facing_sequence() -> tuple[list[PersonFrame], list[PersonFrame]]:
    """40 frames facing the camera with swapped runs; (estimates, truth)."""
    swapped = set(range(12, 17)) | {25} | set(range(30, 33))
    est = [_person(0.15, swapped=f in swapped) for f in range(40)]
    truth = [_person(0.15) for _ in range(40)]
    return est, truth


def test_orientation_sign_follows_facing() -> None:
    pairs = [(11, 12), (23, 24)]
    assert orientation(_person(0.2), pairs) > 0.15
    assert orientation(_person(0.2, swapped=True), pairs) < -0.15


def test_swapped_runs_are_undone_with_their_3d_labels() -> None:
    est, truth = _facing_sequence()
    repair = SwapRepair()
    assert repair.repair([(f, [p]) for f, p in enumerate(est)]) == 9
    for p, t in zip(est, truth, strict=True):
        np.testing.assert_array_equal(p.keypoints_2d, t.keypoints_2d)
        np.testing.assert_array_equal(p.confidences, t.confidences)
        np.testing.assert_array_equal(p.joints_3d, t.joints_3d)


def test_a_real_turn_through_a_side_view_is_kept() -> None:
    # Facing the camera, turning through a side view, then with the back to the camera.
    facing = np.r_[np.full(15, 0.15), np.linspace(0.12, -0.12, 7), np.full(15, -0.15)]
    est = [_person(float(m)) for m in facing]
    before = [p.keypoints_2d.copy() for p in est]
    assert SwapRepair().repair([(f, [p]) for f, p in enumerate(est)]) == 0
    for p, b in zip(est, before, strict=True):
        np.testing.assert_array_equal(p.keypoints_2d, b)


def test_each_track_is_judged_on_its_own() -> None:
    a = [_person(0.15, track_id=0, swapped=f in (5, 6)) for f in range(20)]
    b = [_person(-0.15, track_id=1) for _ in range(20)]  # back to the camera all along
    repair = SwapRepair()
    assert repair.repair([(f, [a[f], b[f]]) for f in range(20)]) == 2
    assert all(orientation(p, [(11, 12), (23, 24)]) < 0 for p in b)


def test_chain_votes_carry_across_batches_through_json() -> None:
    est, truth = _facing_sequence()
    repair = SwapRepair()
    for lo in range(0, 40, 10):
        repair.repair([(f, [est[f]]) for f in range(lo, lo + 10)])
        state = json.loads(json.dumps(repair.get_state()))
        repair = SwapRepair()
        repair.set_state(state)
    assert repair.repaired == 9
    for p, t in zip(est, truth, strict=True):
        np.testing.assert_array_equal(p.keypoints_2d, t.keypoints_2d)



def test_batches_with_a_look_ahead_equal_one_batch() -> None:
    # A chain that starts just before a batch boundary and runs into a swap-heavy stretch:
    # only frames beyond the boundary show which orientation is right.
    rng = np.random.default_rng(4)
    swapped = {f for f in range(20, 40) if rng.random() < 0.6} | set(range(8, 11))
    facing = [0.15 if f != 5 else 0.01 for f in range(80)]  # a side view at frame 5
    def make() -> list[PersonFrame]:
        return [_person(facing[f], swapped=f in swapped) for f in range(80)]

    whole = make()
    SwapRepair(window_s=1.0).repair([(f, [p]) for f, p in enumerate(whole)])
    chunked = make()
    repair = SwapRepair(window_s=1.0)
    ahead = repair.window_frames
    for lo in range(0, 80, 7):
        hi = min(80, lo + 7)
        repair.repair([(f, [chunked[f]]) for f in range(lo, min(80, hi + ahead))], until=hi)
        state = json.loads(json.dumps(repair.get_state()))
        repair = SwapRepair(window_s=1.0)
        repair.set_state(state)
    for a, b in zip(whole, chunked, strict=True):
        np.testing.assert_array_equal(a.keypoints_2d, b.keypoints_2d)
    truth = [_person(facing[f]) for f in range(80)]
    assert all((a.keypoints_2d == t.keypoints_2d).all() for a, t in zip(whole, truth, strict=True))

# -- real video: single_cam02.mp4, whose man comes out swapped in about a quarter of frames --

def _reference_2d(cam: str, scale: float) -> tuple[np.ndarray, dict[str, int]]:
    """The man's reference keypoints (100, 21, 2) projected through `cam` (pixels x scale)."""
    import tomllib

    import cv2

    from tests.conftest import shared_file

    cal = tomllib.loads(shared_file("pose2sim/calibration.toml").read_text())[cam]
    lines = shared_file("pose2sim/single_triangulated.trc").read_text().splitlines()
    names = [n for n in lines[3].split("\t")[2:] if n]
    rows = [[float(x) for x in line.split("\t")[2:2 + 3 * len(names)]]
            for line in lines[5:] if line.strip()]
    trc = np.asarray(rows).reshape(len(rows), len(names), 3)
    world = np.stack([trc[..., 2], trc[..., 0], trc[..., 1]], -1)  # MANIFEST.md's axes
    pts, _ = cv2.projectPoints(world.reshape(-1, 3), np.array(cal["rotation"]),
                               np.array(cal["translation"]), np.array(cal["matrix"]),
                               np.array(cal["distortions"]))
    return pts.reshape(len(rows), len(names), 2) * scale, {n: i for i, n in enumerate(names)}


def _left_right_wrong(person: PersonFrame, ref: np.ndarray, idx: dict[str, int]) -> bool:
    """Whether most of shoulders, hips, knees, ankles sit nearer their partner's reference."""
    pairs = [("Shoulder", 11, 12), ("Hip", 23, 24), ("Knee", 25, 26), ("Ankle", 27, 28)]
    kp = person.keypoints_2d
    wrong = 0
    for name, jl, jr in pairs:
        rl, rr = ref[idx["L" + name]], ref[idx["R" + name]]
        same = np.linalg.norm(kp[jl] - rl) + np.linalg.norm(kp[jr] - rr)
        crossed = np.linalg.norm(kp[jl] - rr) + np.linalg.norm(kp[jr] - rl)
        wrong += crossed < same
    return wrong > len(pairs) / 2


@pytest.mark.slow
def test_swaps_in_a_real_clip_are_undone_against_the_reference() -> None:
    from clinic_app.pose.factory import create_estimator
    from clinic_app.pose.tracking import Tracker
    from clinic_app.pose.video import FrameSource
    from tests.conftest import shared_file

    video = shared_file("pose2sim/single_cam02.mp4")
    estimator = create_estimator("blazepose")
    frames, men = [], []
    try:
        with FrameSource(video, max_long_side=640) as source:
            ref, idx = _reference_2d("cam_02", source.scale)
            tracker = Tracker(fps=source.info.fps)
            for index, frame in source:
                people = tracker.update(index, estimator.estimate(frame, index), frame)
                hips = (ref[index, idx["LHip"]] + ref[index, idx["RHip"]]) / 2
                man = min(people, key=lambda p: np.linalg.norm(p.keypoints_2d[23:25].mean(0) - hips))
                men.append(man)
                frames.append((index, people))
    finally:
        estimator.close()
    raw_wrong = sum(_left_right_wrong(m, ref[k], idx) for k, m in enumerate(men))
    SwapRepair(fps=60.0).repair(frames)  # the clip's rate: a 1.5 s window
    fixed_wrong = sum(_left_right_wrong(m, ref[k], idx) for k, m in enumerate(men))
    assert raw_wrong >= 15, f"the clip no longer shows the swaps this test is about ({raw_wrong})"
    assert fixed_wrong <= 3, f"{fixed_wrong} of 100 frames still swapped (raw: {raw_wrong})"
