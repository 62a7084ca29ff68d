"""The bundled BlazePose backend on real Pose2Sim video, against the triangulated reference.

Frames are read at 640 px long side (the speed the pipeline is designed for); pixel figures
are mapped back to the original 1080 x 1920 frame before they are compared. Each clip is run
once per module (about 3-10 s each on two cores).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from clinic_app.domain.errors import InvalidInput, ModelFilesMissing
from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.pose.factory import available_backends, create_estimator
from clinic_app.pose.video import FrameSource
from tests.conftest import shared_file

pytestmark = pytest.mark.slow

LONG_SIDE = 640
#: BODY_25B name in the reference -> BlazePose 33 index
BODY25B_TO_BLAZEPOSE = {
    "RHip": 24, "RKnee": 26, "RAnkle": 28, "RHeel": 30, "RBigToe": 32,
    "LHip": 23, "LKnee": 25, "LAnkle": 27, "LHeel": 29, "LBigToe": 31,
    "Nose": 0, "RShoulder": 12, "RElbow": 14, "RWrist": 16,
    "LShoulder": 11, "LElbow": 13, "LWrist": 15,
}
#: The bystander woman in single_cam01 stands still: hip centre near here (full-frame px),
#: read off the first frame; her projected height is about 415 px.
WOMAN_HIPS_PX = np.array([60.0, 525.0])
#: The man's 2D joints: per-frame mean distance to the projected reference (full-frame px).
#: He is about 800 px tall in the frame; measured: median 17 px, 95th percentile 26 px.
MAN_MEAN_ERROR_PX = 40.0
MAN_MEDIAN_ERROR_PX = 25.0


def _estimator(**options):
    try:
        return create_estimator("blazepose", **options)
    except ModelFilesMissing as exc:
        pytest.skip(f"BlazePose model files not installed: {exc.user_message}")


def _run(path, **options):
    """[(scale, size, people per frame)] for every frame of the clip."""
    estimator = _estimator(**options)
    frames = []
    with FrameSource(path, max_long_side=LONG_SIDE) as source:
        for index, frame in source:
            frames.append(estimator.estimate(frame, index))
        scale, size = source.scale, source.size
    estimator.close()
    return scale, size, frames


@pytest.fixture(scope="module")
def reference():
    from clinic_app.io.pose2sim_calibration import read_pose2sim_calibration
    from clinic_app.io.trc import read_trc

    trc = read_trc(shared_file("pose2sim/single_triangulated.trc"))
    camera = read_pose2sim_calibration(shared_file("pose2sim/calibration.toml"))["cam_01"]
    world = trc.points[..., [2, 0, 1]]  # MANIFEST: X_world = Z_trc, Y_world = X_trc, Z_world = Y_trc
    names = list(BODY25B_TO_BLAZEPOSE)
    columns = [trc.markers.index(n) for n in names]
    return {
        "px": camera.project(world)[:, columns],
        "camera_xyz": camera.world_to_camera(world),
        "markers": trc.markers,
        "camera": camera,
        "world": world,
    }


@pytest.fixture(scope="module")
def single_run():
    return _run(shared_file("pose2sim/single_cam01.mp4"))


def _hips(person, scale):
    return person.keypoints_2d[[23, 24]].mean(axis=0) / scale


def _man(people, ref_px, scale):
    """The person whose joints lie closest to the reference, with their per-joint errors."""
    index = list(BODY25B_TO_BLAZEPOSE.values())
    best = None
    for person in people:
        err = np.linalg.norm(person.keypoints_2d[index] / scale - ref_px, axis=1)
        if best is None or np.median(err) < np.median(best[0]):
            best = (err, person)
    return best


def test_factory_knows_blazepose_and_refuses_unknown_names():
    assert "blazepose" in available_backends()
    with pytest.raises(InvalidInput, match="Unknown pose backend 'openpose'"):
        create_estimator("openpose")


def test_backend_offers_the_estimator_interface():
    from clinic_app.pose.base import PoseEstimator

    estimator = _estimator()
    assert isinstance(estimator, PoseEstimator)
    assert estimator.name == "blazepose" and estimator.convention == "blazepose33"
    json.dumps(estimator.get_state())
    json.dumps(estimator.parameters)
    with pytest.raises(InvalidInput, match="8-bit colour image"):
        estimator.estimate(np.zeros((64, 64), np.uint8), 0)
    assert estimator.estimate(np.zeros((480, 640, 3), np.uint8), 0) == []
    assert set(estimator.timings) >= {"detect", "landmarks"}
    estimator.close()


def test_missing_model_files_stop_the_backend_with_the_fix(tmp_path):
    with pytest.raises(ModelFilesMissing, match="clinic-app models install"):
        create_estimator("blazepose", models_dir=tmp_path)


def test_man_found_and_his_joints_match_the_reference(single_run, reference):
    scale, _, frames = single_run
    assert len(frames) == 100
    errors = []
    for i, people in enumerate(frames):
        best = _man(people, reference["px"][i], scale)
        if best is not None and np.median(best[0]) < 2 * MAN_MEAN_ERROR_PX:
            errors.append(best[0].mean())
    assert len(errors) >= 95, f"the man was found in {len(errors)} of 100 frames"
    errors = np.array(errors)
    assert (errors < MAN_MEAN_ERROR_PX).mean() >= 0.95, np.sort(errors)[-10:]
    assert np.median(errors) < MAN_MEDIAN_ERROR_PX, np.median(errors)


def test_people_carry_a_consistent_weak_perspective_camera(single_run):
    from clinic_app.geometry.weak_perspective import project_weak_perspective

    scale, _, frames = single_run
    person = frames[50][0]
    assert person.keypoints_2d.shape == (33, 2) and person.joints_3d.shape == (33, 3)
    assert person.confidences.shape == (33,)
    assert ((person.confidences >= 0) & (person.confidences <= 1)).all()
    assert person.convention == "blazepose33" and person.region_id is not None
    # Root-relative metres: hips centred at the origin, an adult-sized body.
    assert np.linalg.norm(person.joints_3d[[23, 24]].mean(axis=0)) < 0.05
    assert 1.2 < np.ptp(person.joints_3d[:, 1]) < 2.0
    reproj = project_weak_perspective(person.joints_3d, person.cam, person.box_xyxy)
    err = np.linalg.norm(reproj - person.keypoints_2d, axis=1)
    box_side = float(np.ptp(person.keypoints_2d, axis=0).max())
    assert np.median(err) < 0.05 * box_side  # weak perspective fits a body at 3.5 m well


def test_bystander_found_in_half_the_frames_with_tiles(single_run):
    scale, _, frames = single_run
    found = sum(
        any(np.linalg.norm(_hips(p, scale) - WOMAN_HIPS_PX) < 80 for p in people)
        for people in frames
    )
    assert found >= 50, f"the bystander was found in {found} of 100 frames"


def test_full_frame_detector_alone_never_finds_the_bystander():
    scale, _, frames = _run(shared_file("pose2sim/single_cam01.mp4"), tiles=False)
    man = sum(1 for people in frames if people)
    woman = sum(
        any(np.linalg.norm(_hips(p, scale) - WOMAN_HIPS_PX) < 80 for p in people)
        for people in frames
    )
    assert man >= 95
    assert woman == 0


def test_multi_person_clip_finds_both_people_throughout():
    """multi_cam01: the man, a woman composited in front, and the bystander at the back."""
    scale, _, frames = _run(shared_file("pose2sim/multi_cam01.mp4"))
    both = 0
    regions = []
    for people in frames:
        # the two people in front of the bystander are over 600 px tall in the frame
        big = [p for p in people if float(np.ptp(p.keypoints_2d[:, 1])) / scale > 600]
        both += len(big) >= 2
        regions.append(tuple(sorted(p.region_id for p in big)))
    assert both >= 95, f"both people found in {both} of 100 frames"
    # each is followed by one region the whole clip, the man passing behind the woman included
    assert max(set(regions), key=regions.count) == regions[0]
    assert regions.count(regions[0]) >= 95, regions


def test_metric_height_placement_puts_his_hips_at_the_reference_depth(single_run, reference):
    """Intrinsics from cam_01, his height from the reference: hips within 0.25 m of depth."""
    from clinic_app.geometry.placement import make_placer

    scale, size, frames = single_run
    k = reference["camera"].intrinsics
    # The calibration states 1088 px wide; this clip is 1080 wide on the same pixel grid.
    intrinsics = CameraIntrinsics(k.fx, k.fy, k.cx, k.cy, 1080, 1920).scaled_to(*size)
    markers = reference["markers"]
    world = reference["world"]
    heels = world[:, [markers.index("RHeel"), markers.index("LHeel")]].mean(axis=1)
    head_m = float(np.median(np.linalg.norm(world[:, markers.index("Head")] - heels, axis=1)))
    assert head_m == pytest.approx(1.54, abs=0.03)
    stature_m = head_m + 0.08  # the Head keypoint sits a little below the top of the head
    placer = make_placer("metric-height", intrinsics=intrinsics)
    cam_xyz = reference["camera_xyz"]
    ref_hips = cam_xyz[:, [markers.index("RHip"), markers.index("LHip")]].mean(axis=1)
    gaps = []
    for i, people in enumerate(frames):
        best = _man(people, reference["px"][i], scale)
        if best is None:
            continue
        person = best[1]
        t = placer.place([person], [stature_m], size)[0]
        hips = t + person.joints_3d[[23, 24]].mean(axis=0)
        gaps.append(hips[2] - ref_hips[i, 2])
    gaps = np.abs(np.array(gaps))
    assert len(gaps) >= 95
    assert float(np.median(gaps)) < 0.15, np.median(gaps)
    assert float(np.percentile(gaps, 95)) < 0.30, np.percentile(gaps, 95)


def test_resumed_state_continues_bit_for_bit(tmp_path):
    """Stop after frame 19, save the state as JSON, resume in a fresh estimator: same output."""
    path = shared_file("pose2sim/multi_cam01.mp4")
    full = _estimator(detect_interval=7)
    first = _estimator(detect_interval=7)
    out_full, out_resumed = [], []
    with FrameSource(path, max_long_side=LONG_SIDE) as source:
        for index, frame in source:
            if index >= 45:
                break
            out_full.append(full.estimate(frame, index))
            if index < 20:
                first.estimate(frame, index)
                if index == 19:
                    state_file = tmp_path / "state.json"
                    state_file.write_text(json.dumps(first.get_state()))
                    first.close()
                    resumed = _estimator(detect_interval=7)
                    resumed.set_state(json.loads(state_file.read_text()))
            else:
                out_resumed.append(resumed.estimate(frame, index))
    for a, b in zip(out_full[20:], out_resumed, strict=True):
        assert [p.region_id for p in a] == [p.region_id for p in b]
        for pa, pb in zip(a, b, strict=True):
            assert np.array_equal(pa.keypoints_2d, pb.keypoints_2d)
            assert np.array_equal(pa.joints_3d, pb.joints_3d)
            assert np.array_equal(pa.cam, pb.cam)
    assert sum(len(a) for a in out_resumed) >= 50  # people were there to compare
    with pytest.raises(InvalidInput, match="another version"):
        resumed.set_state({"version": 0})


def test_segmentation_covers_the_person_and_not_the_background():
    """Opt-in silhouettes: the man's mask holds his hips and not the empty floor far from him."""
    estimator = _estimator(with_segmentation=True)
    with FrameSource(shared_file("pose2sim/single_cam01.mp4"), max_long_side=LONG_SIDE) as source:
        index, frame = next(iter(source))
    people = estimator.estimate(frame, index)
    estimator.close()
    man = max(people, key=lambda p: np.ptp(p.keypoints_2d[:, 1]))
    mask = man.segmentation
    assert mask is not None and mask.shape == frame.shape[:2] and mask.dtype == np.float32
    hx, hy = man.keypoints_2d[[23, 24]].mean(axis=0).round().astype(int)
    assert mask[hy, hx] > 0.9
    sx, sy = man.keypoints_2d[[11, 12]].mean(axis=0).round().astype(int)
    assert mask[sy, sx] > 0.9
    assert mask[-5:, :].max() < 0.1  # the bottom rows: the beam platform, far from him
    area = (mask > 0.5).sum()
    box = man.box_xyxy
    assert 0.15 < area / ((box[2] - box[0]) * (box[3] - box[1])) < 1.0
    assert _estimator().estimate(frame, 0)[0].segmentation is None  # off by default


def test_partly_hidden_man_is_still_followed():
    """A grey board hides the man from just above his hips down for 80 frames."""
    estimator = _estimator()
    found = 0
    board_top = 230  # rows of the 640 px frame; his hip centre is at about row 245-290
    with FrameSource(shared_file("pose2sim/single_cam01.mp4"), max_long_side=LONG_SIDE) as source:
        for index, frame in source:
            if 10 <= index < 90:
                frame = frame.copy()
                frame[board_top:, :300] = 128
            people = estimator.estimate(frame, index)
            if 10 <= index < 90:
                found += any(
                    p.keypoints_2d[:, 0].mean() > 100 and p.keypoints_2d[:11, 1].mean() < board_top
                    for p in people
                )
    estimator.close()
    # measured 67 of 80 (56 without the every-frame search after a loss); 52-53 since a new
    # person needs three torso joints and a mean joint confidence of 0.7 (search.plausible),
    # which a man hidden from the hips down does not have once lost: the price of no
    # phantom people on the therapy clips (tests/pose/test_children_footage.py)
    assert found >= 50, f"the man was found in {found} of 80 frames behind the board"


def test_second_view_man_found_and_placed_up_to_left_right_labels():
    """single_cam02 (4.1 m away): found in every frame; joints right up to whole-body swaps.

    The model labels the man left-for-right in about a third of this view's frames (he is
    seen from the side and behind); undoing such swaps over time is the tracker's job
    (clinic_app.pose.swaps), so here each frame is scored with the better of both labellings.
    """
    from clinic_app.io.pose2sim_calibration import read_pose2sim_calibration
    from clinic_app.io.trc import read_trc
    from clinic_app.pose.blazepose.backend import FLIP_INDEX

    trc = read_trc(shared_file("pose2sim/single_triangulated.trc"))
    camera = read_pose2sim_calibration(shared_file("pose2sim/calibration.toml"))["cam_02"]
    columns = [trc.markers.index(n) for n in BODY25B_TO_BLAZEPOSE]
    ref_px = camera.project(trc.points[..., [2, 0, 1]])[:, columns]
    index = np.array(list(BODY25B_TO_BLAZEPOSE.values()))
    scale, _, frames = _run(shared_file("pose2sim/single_cam02.mp4"))
    errors, swapped = [], 0
    for i, people in enumerate(frames):
        best = None
        for person in people:
            plain = np.linalg.norm(person.keypoints_2d[index] / scale - ref_px[i], axis=1).mean()
            flipped = np.linalg.norm(
                person.keypoints_2d[FLIP_INDEX][index] / scale - ref_px[i], axis=1
            ).mean()
            if best is None or min(plain, flipped) < best[0]:
                best = (min(plain, flipped), flipped < plain)
        if best is not None and best[0] < 2 * MAN_MEAN_ERROR_PX:
            errors.append(best[0])
            swapped += best[1]
    assert len(errors) >= 95, f"the man was found in {len(errors)} of 100 frames"
    assert np.median(errors) < MAN_MEDIAN_ERROR_PX, np.median(errors)
    assert (np.array(errors) < MAN_MEAN_ERROR_PX).mean() >= 0.95
    assert swapped < 50  # measured 33: mostly right, as the swap repair assumes
