"""Placement on real 3D motion seen by a real calibrated camera (Pose2Sim reference, cam_01)."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.domain.skeleton import PersonFrame
from clinic_app.geometry.conventions import COMMON_JOINTS, to_common
from clinic_app.geometry.placement import make_placer, place_joints, project_points
from clinic_app.geometry.stature import estimate_stature_m
from clinic_app.geometry.weak_perspective import fit_weak_perspective
from clinic_app.metrics.validation import compare_skeletons
from tests.conftest import shared_file


def _reference_in_cam01() -> tuple[np.ndarray, CameraIntrinsics]:
    lines = shared_file("pose2sim/single_triangulated.trc").read_text().splitlines()[5:]
    trc = np.array([ln.split("\t")[2:65] for ln in lines if ln.strip()], dtype=float).reshape(
        -1, 21, 3
    )
    world = trc[..., [2, 0, 1]]  # X_world = Z_trc, Y_world = X_trc, Z_world = Y_trc (MANIFEST)
    cal = tomllib.loads(shared_file("pose2sim/calibration.toml").read_text())["cam_01"]
    r = Rotation.from_rotvec(cal["rotation"]).as_matrix()
    cam = world @ r.T + np.asarray(cal["translation"])
    m = cal["matrix"]
    w, h = (int(v) for v in cal["size"])
    return cam, CameraIntrinsics(m[0][0], m[1][1], m[0][2], m[1][2], w, h)


def test_reference_lands_where_the_manifest_says() -> None:
    cam, k = _reference_in_cam01()
    pelvis = to_common(cam, "body25b")[:, COMMON_JOINTS.index("pelvis")]
    # the man walks along the beam: his hips start about 3.5-3.7 m from cam_01
    assert np.linalg.norm(pelvis[0]) == pytest.approx(3.6, abs=0.2)
    assert (pelvis[:, 2] > 2.5).all()
    kp = project_points(cam, k)
    assert (kp[..., 0] > 0).all() and (kp[..., 0] < k.width).all()
    assert (kp[..., 1] > 0).all() and (kp[..., 1] < k.height).all()


def test_metric_height_and_crmh_place_the_real_man() -> None:
    cam, k = _reference_in_cam01()
    rng = np.random.default_rng(0)
    kp = project_points(cam, k) + rng.normal(scale=2.0, size=cam.shape[:-1] + (2,))
    stature = float(np.median(estimate_stature_m(cam, "body25b")))  # stands in for the record
    root = to_common(cam, "body25b")[:, :1]
    model = (cam - root) * (1.70 / stature)  # an adult-sized regressor body
    boxes = np.concatenate([kp.min(1) - 20, kp.max(1) + 20], -1)
    conf = np.ones(kp.shape[:-1])
    cams = fit_weak_perspective(model, kp, conf, boxes)
    people = [
        PersonFrame(boxes[i], kp[i], conf[i], model[i], cams[i], convention="body25b")
        for i in range(len(cam))
    ]
    size = (k.width, k.height)
    metric = make_placer("metric-height", intrinsics=k)
    placed = np.stack([place_joints(metric, [p], [stature], size)[0] for p in people])
    good = compare_skeletons(placed, "body25b", cam, "body25b")
    # the triangulated bones vary by a few per cent from frame to frame, so does the scale
    assert good.rmse_m < 0.06 and abs(good.depth_bias_m) < 0.04
    assert good.rmse_root_aligned_m < 0.015
    crmh = make_placer("crmh", focal_px=k.fx)
    placed = np.stack([place_joints(crmh, [p], [stature], size)[0] for p in people])
    one_f = compare_skeletons(placed, "body25b", cam, "body25b")
    # the adult-sized body reads (1.70 / stature) too far under one f
    assert one_f.depth_bias_m == pytest.approx(3.5 * (1.70 / stature - 1), abs=0.1)
    assert one_f.rmse_m > good.rmse_m
