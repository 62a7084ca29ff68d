"""Stature from bone lengths: independent of posture, fitted ratio per convention."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.domain.errors import FittingError
from clinic_app.geometry.conventions import get_convention
from clinic_app.geometry.stature import bone_chain_length_m, estimate_stature_m, fit_stature_ratio
from clinic_app.io.bvh import CMU_METRES_PER_UNIT, read_bvh
from tests.conftest import shared_file
from tests.geometry._synth import COCO_STANDING_1_70


def test_stature_holds_through_a_crouch_on_real_mocap() -> None:
    motion = read_bvh(shared_file("cmu_bvh/131_01.bvh"))
    rest = motion.forward_kinematics(CMU_METRES_PER_UNIT, include_end_sites=True, rest_pose=True)[0]
    true_height = rest[:, 1].max() - rest[:, 1].min()
    pos = motion.forward_kinematics(CMU_METRES_PER_UNIT)
    conv = get_convention("cmu31")
    stature = estimate_stature_m(pos, conv)
    head_to_foot = pos[:, conv.index("Head"), 1] - np.minimum(
        pos[:, conv.index("LeftAnkle"), 1], pos[:, conv.index("RightAnkle"), 1]
    )
    assert np.ptp(head_to_foot) / true_height > 0.3  # the subject crouches: the naive one fails
    assert np.ptp(stature) / true_height < 0.05  # the bone chain does not
    assert np.median(stature) == pytest.approx(true_height, rel=0.02)
    ratio = fit_stature_ratio(rest[None, :31], true_height, "cmu31")
    assert ratio == pytest.approx(conv.stature_ratio, abs=1e-3)


def test_a_seated_body_keeps_its_stature() -> None:
    standing = COCO_STANDING_1_70.copy()
    seated = standing.copy()
    # thighs forward (horizontal), shins down: knees and ankles move, bone lengths do not
    for hip, knee, ankle in ((11, 13, 15), (12, 14, 16)):
        thigh = np.linalg.norm(standing[knee] - standing[hip])
        shin = np.linalg.norm(standing[ankle] - standing[knee])
        seated[knee] = standing[hip] + [0.0, 0.0, -thigh]
        seated[ankle] = seated[knee] + [0.0, shin, 0.0]
    a = estimate_stature_m(standing, "coco17")
    b = estimate_stature_m(seated, "coco17")
    assert b == pytest.approx(a, rel=1e-9)
    assert np.ptp(seated[:, 1]) < 0.8 * np.ptp(standing[:, 1])


def test_missing_joints() -> None:
    body = COCO_STANDING_1_70.copy()
    body[13] = np.nan  # one knee lost: the other leg is used
    assert np.isfinite(bone_chain_length_m(body, "coco17"))
    assert bone_chain_length_m(body, "coco17") == pytest.approx(
        bone_chain_length_m(COCO_STANDING_1_70, "coco17"), rel=0.02
    )
    body[5] = np.nan  # a shoulder lost: no neck, no stature
    assert np.isnan(estimate_stature_m(body, "coco17"))
    with pytest.raises(FittingError, match="cannot be fitted"):
        fit_stature_ratio(body[None], 1.7, "coco17")


def _trc_joints() -> np.ndarray:
    lines = shared_file("pose2sim/single_triangulated.trc").read_text().splitlines()[5:]
    rows = [line.split("\t")[2:65] for line in lines if line.strip()]
    return np.array(rows, dtype=float).reshape(-1, 21, 3)  # TRC: Y up


def test_body25b_stature_agrees_with_the_reference_mans_head_top() -> None:
    joints = _trc_joints()
    conv = get_convention("body25b")
    head_top = joints[:, conv.index("Head"), 1] - joints[
        :, [conv.index("LHeel"), conv.index("RHeel")], 1
    ].mean(1)
    stature = np.median(estimate_stature_m(joints, conv))
    assert head_top.max() < stature < head_top.max() + 0.12


def test_kinect_v2_stature_is_stable_on_a_real_recording() -> None:
    from clinic_app.io.kinect_v2 import read_kinect_v2_csv

    rec = read_kinect_v2_csv(shared_file("kinect_v2/wavehand.csv"))
    stature = estimate_stature_m(rec.to_opencv(tracked_only=True), "kinect_v2")
    ok = np.isfinite(stature)
    assert ok.mean() > 0.9
    assert 1.4 < np.median(stature[ok]) < 2.0  # an adult
    assert np.percentile(stature[ok], 95) - np.percentile(stature[ok], 5) < 0.1
