"""CRMH-p focal models: derived from intrinsics, fitted from samples, stored, activated, used.

The derivation (geometry.focal_fit.focal_model_from_intrinsics) is checked through a pinhole
camera: a body of one stature scaled to several true heights, projected, a weak-perspective
camera fitted to the adult-sized body as the BlazePose backend does, and placed by CRMH-p.
BlazePose's own body size and stature ratio are measured again on real video (slow).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from clinic_app.domain.errors import FittingError, InvalidInput, NotFound
from clinic_app.domain.focal import PAPER_FOCAL_MODEL
from clinic_app.domain.processing import PlacementMethod
from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.domain.skeleton import PersonFrame
from clinic_app.geometry.focal_fit import focal_model_from_intrinsics
from clinic_app.geometry.placement import make_placer
from clinic_app.geometry.weak_perspective import fit_weak_perspective
from clinic_app.services import focal, records
from tests.conftest import shared_file

#: A standing stick body (x right, y down, z forward; metres, root at the hips), 1.66 m from
#: crown to sole, a little depth so that perspective is not exactly weak.
BODY = np.array([
    [0.0, -1.06, 0.00],  # crown
    [0.0, -0.95, -0.05],  # nose
    [-0.20, -0.55, 0.02], [0.20, -0.55, 0.02],  # shoulders
    [-0.25, -0.25, 0.05], [0.25, -0.25, -0.05],  # elbows
    [-0.28, 0.00, 0.08], [0.28, 0.00, -0.06],  # wrists
    [-0.10, 0.0, 0.0], [0.10, 0.0, 0.0],  # hips
    [-0.11, 0.30, 0.06], [0.11, 0.30, -0.04],  # knees
    [-0.12, 0.55, 0.02], [0.12, 0.55, 0.00],  # ankles
    [-0.12, 0.60, -0.05], [0.12, 0.60, -0.05],  # soles
])
BODY_STATURE = 1.66
F_CAM, WIDTH, HEIGHT = 1400.0, 1080, 1920


def _pinhole_person(height_m: float, root: np.ndarray) -> PersonFrame:
    """The person of `height_m` (BODY scaled) at `root` seen by the camera, with the
    weak-perspective camera fitted to the adult-sized BODY (the backend's body)."""
    pts = BODY * (height_m / BODY_STATURE) + root
    uv = F_CAM * pts[:, :2] / pts[:, 2:3] + np.array([WIDTH / 2, HEIGHT / 2])
    lo, hi = uv.min(0), uv.max(0)
    pad = 0.1 * (hi - lo)
    box = np.concatenate([lo - pad, hi + pad])
    cam = fit_weak_perspective(BODY, uv, None, box)
    return PersonFrame(box_xyxy=box, keypoints_2d=uv, confidences=np.ones(len(BODY)),
                       joints_3d=BODY, cam=cam)


@pytest.mark.parametrize("height_m", [0.85, 1.05, 1.41, 1.75])
@pytest.mark.parametrize("depth_m", [1.9, 2.5, 3.5])
def test_derived_model_recovers_the_true_depth_and_the_papers_does_not(height_m, depth_m):
    person = _pinhole_person(height_m, np.array([0.3, 0.1, depth_m]))
    derived = focal_model_from_intrinsics(F_CAM, BODY_STATURE, name="pinhole")
    assert derived.intercept == 0 and derived.slope == pytest.approx(F_CAM / BODY_STATURE)
    assert derived.fit_method == "intrinsics"
    t = make_placer(PlacementMethod.CRMH_P, focal_model=derived).place([person], [height_m],
                                                                        (WIDTH, HEIGHT))[0]
    assert t[2] == pytest.approx(depth_m, rel=0.02)
    paper = make_placer(PlacementMethod.CRMH_P, focal_model=PAPER_FOCAL_MODEL).place(
        [person], [height_m], (WIDTH, HEIGHT))[0]
    assert abs(paper[2] - depth_m) > 0.5 * depth_m  # the paper's Kinect model: far too close


def test_derived_model_refuses_impossible_inputs():
    with pytest.raises(FittingError, match="positive number of pixels"):
        focal_model_from_intrinsics(0.0, 1.66, name="x")
    with pytest.raises(FittingError, match="plausible height"):
        focal_model_from_intrinsics(1000.0, 17.0, name="x")


# -- the service on a real database ------------------------------------------------------------

CAM01 = CameraIntrinsics(1681.245, 1681.075, 532.974, 948.137, 1088, 1920)


def _models(db) -> list:
    return records.list_focal_models(db)


def test_derive_stores_an_active_model_for_the_camera(database):
    from clinic_app.pose.blazepose import BODY_STATURE_M

    cam = records.add_camera(database, "cam01", width=1088, height=1920, intrinsics=CAM01)
    model = focal.derive_focal_model(database, "cam01")
    assert model.id is not None and model.active and model.camera_id == cam.id
    assert model.slope == pytest.approx(0.5 * (CAM01.fx + CAM01.fy) / BODY_STATURE_M)
    assert model.intercept == 0 and model.fit_method == "intrinsics"
    assert records.active_focal_model(database, cam.id).id == model.id
    general = records.active_focal_model(database, None)
    assert general.slope == PAPER_FOCAL_MODEL.slope  # other cameras keep the general model
    # by id, and a camera delivering smaller frames gets the focal length of those frames
    small = records.add_camera(database, "half", width=544, height=960, intrinsics=CAM01)
    assert focal.derive_focal_model(database, small.id).slope == pytest.approx(model.slope / 2)


def test_derive_refuses_cameras_without_intrinsics_and_stores_nothing(database):
    records.add_camera(database, "webcam", width=640, height=480)
    before = _models(database)
    with pytest.raises(InvalidInput, match="'webcam' has no intrinsics"):
        focal.derive_focal_model(database, "webcam")
    with pytest.raises(NotFound, match="no camera 'nope'"):
        focal.derive_focal_model(database, "nope")
    records.add_camera(database, "cal", intrinsics=CAM01)
    with pytest.raises(InvalidInput, match="Unknown pose backend 'openpose'; choose one of: blazepose"):
        focal.derive_focal_model(database, "cal", backend="openpose")
    assert _models(database) == before


#: The paper's model evaluated at its Table 2 heights, at therapy depths, plus a wild sample.
PAPER_SAMPLES = [
    {"height_m": 1.41, "depth_m": 2.2, "focal_px": 367.13},
    {"height_m": 1.62, "depth_m": 1.9, "focal_px": 401.67},
    {"height_m": 1.75, "depth_m": 2.5, "focal_px": 423.05},
    {"height_m": 1.10, "depth_m": 2.0, "focal_px": 164.47 * 1.10 + 135.23},
    {"height_m": 1.30, "depth_m": 3.0, "focal_px": 520.0},  # a mistyped depth
]


def test_fit_from_samples_recovers_the_papers_line_and_marks_the_outlier(database):
    cam = records.add_camera(database, "kinect")
    model, fit = focal.fit_focal_model_from_samples(database, PAPER_SAMPLES, name="paper again",
                                                    camera="kinect")
    assert model.slope == pytest.approx(164.47, abs=0.05)
    assert model.intercept == pytest.approx(135.23, abs=0.1)
    assert model.camera_id == cam.id and model.active and model.sample_count == 5
    assert fit.inliers.tolist() == [True, True, True, True, False]
    assert records.active_focal_model(database, cam.id).id == model.id


def test_samples_from_scale_and_box_use_eq_2(database):
    # f = Z s alpha / mu: s alpha = 2 f / Z for the paper's line
    rows = [{"height_m": h, "depth_m": z, "s": 1.0, "box_size_px": 2 * (164.47 * h + 135.23) / z}
            for h, z in ((1.1, 2.0), (1.4, 2.2), (1.75, 2.5))]
    model, _fit = focal.fit_focal_model_from_samples(database, rows, name="from s", activate=False)
    assert model.slope == pytest.approx(164.47, rel=1e-6) and not model.active


@pytest.mark.parametrize("rows, message", [
    ([{"height_m": 1.2, "depth_m": 2.0, "focal_px": 330}] * 3, "two people of different heights"),
    ([{"height_m": 12, "depth_m": 2.0, "focal_px": 330}], "12 m is outside"),
    ([{"height_m": 1.2, "depth_m": 0.0, "focal_px": 330}], "depth of 0 m is outside"),
    ([{"height_m": 1.2, "depth_m": 2.0, "focal_px": "wide"}], "'wide' is not a number"),
    ([{"height_m": 1.2, "depth_m": 2.0}], "needs a focal_px, or both s and box_size_px"),
    ([{"height_m": 1.2, "depth_m": 2.0, "focal_px": -3}], "positive number of pixels"),
])
def test_bad_samples_get_a_sentence_and_store_nothing(database, rows, message):
    before = _models(database)
    with pytest.raises(InvalidInput, match=message):
        focal.fit_focal_model_from_samples(database, rows, name="bad")
    assert _models(database) == before


def test_fit_refuses_a_missing_name_or_unknown_camera(database):
    with pytest.raises(InvalidInput, match="name"):
        focal.fit_focal_model_from_samples(database, PAPER_SAMPLES, name="  ")
    with pytest.raises(NotFound, match="no camera 'nope'"):
        focal.fit_focal_model_from_samples(database, PAPER_SAMPLES, name="x", camera="nope")
    assert len(_models(database)) == 1  # the paper's, installed by the migration


def test_activate_switches_the_active_model_of_its_scope(database):
    paper = _models(database)[0]
    mine, _ = focal.fit_focal_model_from_samples(database, PAPER_SAMPLES[:4], name="mine")
    assert records.active_focal_model(database, None).id == mine.id
    again = focal.activate_focal_model(database, str(paper.id))
    assert again.active and records.active_focal_model(database, None).id == paper.id
    assert not focal.get_focal_model(database, mine.id).active
    with pytest.raises(NotFound, match="no focal model 99"):
        focal.activate_focal_model(database, 99)
    with pytest.raises(InvalidInput, match="is a number"):
        focal.get_focal_model(database, "first")


def test_sample_csv_reader(tmp_path):
    good = tmp_path / "s.csv"
    good.write_text("height_m,depth_m,focal_px\n1.1,2.0,316\n\n1.75,2.5,423.05\n")
    assert [s.focal_px for s in focal.read_samples_csv(good)] == [316.0, 423.05]
    bad = tmp_path / "b.csv"
    bad.write_text("height,depth\n1.1,2.0\n")
    with pytest.raises(InvalidInput, match="needs a header row with the columns height_m"):
        focal.read_samples_csv(bad)
    bad.write_text("height_m,depth_m,focal_px\n1.1,2.0,abc\n")
    with pytest.raises(InvalidInput, match="b.csv line 2: the focal length 'abc' is not a number"):
        focal.read_samples_csv(bad)
    with pytest.raises(InvalidInput, match="does not exist"):
        focal.read_samples_csv(tmp_path / "absent.csv")


# -- processing's choice of model --------------------------------------------------------------


@pytest.fixture
def recording(database):
    """single_cam01.mp4 (1080 x 1920) imported for a session, filmed by camera 'cam01'."""
    records.register_patient(database, "C1", "child")
    records.add_height(database, "C1", "2024-01-10", 1.10)
    session = records.create_session(database, "C1", None, "2024-06-01")
    return lambda camera: records.import_recording(
        database, session.id, shared_file("pose2sim/single_cam01.mp4"), camera_name=camera)


def _placement_info(database, rec):
    from clinic_app.services.processing import ProcessingOptions, _placer

    placer, info = _placer(database, rec, ProcessingOptions(placement=PlacementMethod.CRMH_P))
    return placer, info["focal_model"]


def test_processing_uses_a_model_derived_from_the_cameras_intrinsics(database, recording):
    from clinic_app.pose.blazepose import BODY_STATURE_M

    records.add_camera(database, "cam01", width=1088, height=1920, intrinsics=CAM01)
    rec = recording("cam01")
    placer, used = _placement_info(database, rec)
    # intrinsics calibrated at 1088 x 1920, the video is 1080 x 1920: 8 px of encoder padding,
    # the same picture cropped: the focal length is kept (not stretched unevenly), and said so
    f_video = 0.5 * (CAM01.fx + CAM01.fy)
    assert used["source"] == "intrinsics" and used["fit_method"] == "intrinsics"
    camera = info_of(database, rec)["camera"]
    assert "1088x1920" in camera["note"] and "1080x1920" in camera["note"]
    assert used["id"] is None and used["slope"] == pytest.approx(f_video / BODY_STATURE_M)
    assert placer.focal_model.slope == used["slope"]
    assert len(_models(database)) == 1  # derived for the run, not stored


def test_processing_prefers_the_cameras_own_model(database, recording):
    cam = records.add_camera(database, "cam01", intrinsics=CAM01)
    own, _ = focal.fit_focal_model_from_samples(database, PAPER_SAMPLES, name="own", camera=cam.id)
    _placer, used = _placement_info(database, recording("cam01"))
    assert used["source"] == "camera" and used["id"] == own.id


def info_of(database, rec, **options):
    from clinic_app.services.processing import ProcessingOptions, _placer

    return _placer(database, rec, ProcessingOptions(placement=PlacementMethod.CRMH_P,
                                                     **options))[1]


def test_uncalibrated_camera_gets_a_default_camera_and_says_so(database, recording):
    from clinic_app.domain.camera_kinds import camera_kind
    from clinic_app.pose.blazepose import BODY_STATURE_M

    rec = recording("phone")  # created without intrinsics
    _placer, used = _placement_info(database, rec)
    assert used["source"] == "default" and used["camera_calibrated"] is False
    # a phone's field of view across the 1920 px side, principal point at the centre
    f_default = camera_kind("phone").focal_px(1080, 1920)
    assert 1100 < f_default < 1600
    assert used["slope"] == pytest.approx(f_default / BODY_STATURE_M)
    camera = info_of(database, rec)["camera"]
    assert camera["calibrated"] is False and camera["sentence"].startswith("Camera not calibrated")
    assert "±" in camera["sentence"] and 0.05 < camera["depth_uncertainty"] < 0.3


def test_the_papers_model_stays_available_by_name(database, recording):
    rec = recording("phone")
    _placer, used = _placement_info(database, rec)
    info = info_of(database, rec, focal_model="paper")
    assert used["source"] == "default"
    assert info["focal_model"]["source"] == "paper"
    assert info["focal_model"]["slope"] == PAPER_FOCAL_MODEL.slope
    assert info["focal_model"]["intercept"] == PAPER_FOCAL_MODEL.intercept


# -- BlazePose's body, measured on real video --------------------------------------------------


@pytest.fixture(scope="module")
def blazepose_cam01():
    """BlazePose over single_cam01.mp4 at 640 px: (the man, everyone else) per frame, in
    full-frame px, and the reference: his stature, hip depth (cam_01 frame) and cam_01."""
    from clinic_app.domain.errors import ModelFilesMissing
    from clinic_app.geometry.stature import estimate_stature_m
    from clinic_app.io.pose2sim_calibration import read_pose2sim_calibration
    from clinic_app.io.trc import read_trc
    from clinic_app.pose.factory import create_estimator
    from clinic_app.pose.video import FrameSource

    trc = read_trc(shared_file("pose2sim/single_triangulated.trc"))
    camera = read_pose2sim_calibration(shared_file("pose2sim/calibration.toml"))["cam_01"]
    world = trc.points[..., [2, 0, 1]]  # MANIFEST: X_world = Z_trc, Y_world = X_trc, Z_world = Y_trc
    markers = list(trc.markers)
    ref_px = camera.project(world)
    hips = [markers.index("LHip"), markers.index("RHip")]
    near = {"LHip": 23, "RHip": 24, "LShoulder": 11, "RShoulder": 12, "LKnee": 25, "RKnee": 26}
    cols, idx = [markers.index(n) for n in near], list(near.values())
    try:
        estimator = create_estimator("blazepose")
    except ModelFilesMissing as exc:
        pytest.skip(f"BlazePose model files not installed: {exc.user_message}")
    man, others = [], []
    try:
        with FrameSource(shared_file("pose2sim/single_cam01.mp4"), max_long_side=640) as source:
            for i, frame in source:
                people = [dataclasses.replace(p, box_xyxy=np.asarray(p.box_xyxy) / source.scale,
                                              keypoints_2d=p.keypoints_2d / source.scale)
                          for p in estimator.estimate(frame, i)]
                err = [np.median(np.linalg.norm(p.keypoints_2d[idx] - ref_px[i, cols], axis=1))
                       for p in people]
                best = int(np.argmin(err)) if people else -1
                man.append(people[best] if people and err[best] < 60 else None)
                others += [p for k, p in enumerate(people) if k != best]
    finally:
        estimator.close()
    return {
        "man": man,
        "others": others,
        "stature_m": float(np.median(estimate_stature_m(trc.points, "body25b"))),
        "hip_depth_m": camera.world_to_camera(world)[:, hips, 2].mean(1),
        "intrinsics": camera.intrinsics,
    }


@pytest.mark.slow
def test_blazepose_stature_ratio_and_body_size_match_real_video(blazepose_cam01):
    from clinic_app.geometry.conventions import get_convention
    from clinic_app.geometry.stature import estimate_stature_m, fit_stature_ratio
    from clinic_app.pose.blazepose import BODY_STATURE_M

    man = [p for p in blazepose_cam01["man"] if p is not None]
    assert len(man) >= 95
    joints = np.stack([p.joints_3d for p in man])
    ratio = fit_stature_ratio(joints, blazepose_cam01["stature_m"], "blazepose33")
    assert get_convention("blazepose33").stature_ratio == pytest.approx(ratio, rel=0.01)
    assert np.median(estimate_stature_m(joints, "blazepose33")) == pytest.approx(
        blazepose_cam01["stature_m"], abs=0.02)
    # the model's own body is the same size for everyone: the bystander woman in the background
    # reads the man's stature too
    bodies = np.stack([p.joints_3d for p in blazepose_cam01["others"]])
    assert len(bodies) >= 50
    assert np.median(estimate_stature_m(bodies, "blazepose33")) == pytest.approx(
        BODY_STATURE_M, abs=0.03)
    assert np.median(estimate_stature_m(joints, "blazepose33")) == pytest.approx(
        BODY_STATURE_M, abs=0.03)


@pytest.mark.slow
def test_derived_model_places_the_real_man_at_his_reference_depth(blazepose_cam01):
    """CRMH-p with cam_01's derived model puts his hips at the triangulated depth (median 3.19 m
    in cam_01's frame); the paper's Kinect model puts him about 4x too close."""
    from clinic_app.pose.blazepose import BODY_STATURE_M

    k = blazepose_cam01["intrinsics"].scaled_to(1080, 1920)  # the video's frame size
    derived = focal_model_from_intrinsics(0.5 * (k.fx + k.fy), BODY_STATURE_M, name="cam_01")
    h = blazepose_cam01["stature_m"]
    errors, paper_ratio = [], []
    for person, ref_z in zip(blazepose_cam01["man"], blazepose_cam01["hip_depth_m"], strict=True):
        if person is None:
            continue
        z = make_placer(PlacementMethod.CRMH_P, focal_model=derived).place(
            [person], [h], (1080, 1920))[0, 2]
        zp = make_placer(PlacementMethod.CRMH_P, focal_model=PAPER_FOCAL_MODEL).place(
            [person], [h], (1080, 1920))[0, 2]
        errors.append(z - ref_z)
        paper_ratio.append(ref_z / zp)
    # measured: median error -0.08 m, 90th percentile |error| 0.19 m; paper's model 4.2x too close
    assert abs(np.median(errors)) < 0.2
    assert np.percentile(np.abs(errors), 90) < 0.4
    assert 3.0 < np.median(paper_ratio) < 5.0
