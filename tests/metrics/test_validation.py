"""The paper's validation metrics on skeletons with known errors."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.domain.errors import InvalidInput
from clinic_app.geometry.conventions import get_convention, map_joints
from clinic_app.metrics.validation import (
    THERAPY_ZONE_M,
    both_people_share,
    compare_skeletons,
    dice,
    dice_centroid_corrected,
    joint_depth_series,
    neck_radius_px,
    per_frame_rmse,
    skeleton_silhouette,
)
from tests.geometry._synth import COCO_STANDING_1_70


def _walk(frames: int = 50) -> np.ndarray:
    """A COCO body walking away from 1.3 m to 3.0 m."""
    z = np.linspace(1.3, 3.0, frames)
    return COCO_STANDING_1_70[None] + np.stack([np.zeros(frames), np.zeros(frames), z], -1)[:, None]


def test_eq5_rmse_per_frame() -> None:
    ref = _walk(4)
    est = ref.copy()
    est[0] += [0.3, 0.0, 0.4]  # every joint 0.5 m off
    est[1, :5] += [0.0, 1.0, 0.0]  # 5 of 17 joints 1 m off
    est[2, 3] = np.nan  # missing joint ignored
    got = per_frame_rmse(est, ref)
    np.testing.assert_allclose(got, [0.5, np.sqrt(5 / 17), 0.0, 0.0], atol=1e-12)
    with pytest.raises(InvalidInput, match="same frames and joints"):
        per_frame_rmse(est[:3], ref)


def test_compare_across_conventions_with_depth_range_and_bias() -> None:
    ref_coco = _walk()
    ref_body25 = map_joints(ref_coco, "coco17", "body25")  # the same body in another convention
    est = ref_coco.copy()
    est[..., 2] += 0.2  # placed 20 cm too far
    result = compare_skeletons(est, "coco17", ref_body25, "body25")
    assert result.rmse_m == pytest.approx(0.2)
    assert result.depth_bias_m == pytest.approx(0.2)
    assert result.rmse_root_aligned_m == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(result.per_axis_rmse_m, [0, 0, 0.2], atol=1e-12)
    zone = compare_skeletons(est, "coco17", ref_body25, "body25", depth_range_m=THERAPY_ZONE_M)
    pelvis_z = ref_coco[:, 11:13, 2].mean(1)
    assert zone.n_frames == int(((pelvis_z > 1.9) & (pelvis_z < 2.5)).sum()) > 0
    upper = compare_skeletons(est, "coco17", ref_body25, "body25", joints=("neck", "left_wrist"))
    assert upper.rmse_m == pytest.approx(0.2)
    # a frame where the estimate is missing is not counted
    est[3] = np.nan
    assert compare_skeletons(est, "coco17", ref_body25, "body25").n_frames == len(est) - 1


def test_both_people_share() -> None:
    ref = np.array([1, 1, 1, 1, 0, 0], bool)
    a = np.array([1, 1, 0, 1, 1, 1], bool)
    b = np.array([1, 0, 1, 1, 1, 1], bool)
    assert both_people_share(ref, a, b) == pytest.approx(0.5)
    with pytest.raises(InvalidInput):
        both_people_share(np.zeros(6, bool), a, b)


def test_joint_depth_series() -> None:
    walk = _walk(10)
    np.testing.assert_allclose(joint_depth_series(walk, "coco17"), np.linspace(1.3, 3.0, 10))


def _stick(offset=(0.0, 0.0)) -> np.ndarray:
    """2D COCO keypoints of a standing person in a 200 x 300 image."""
    kp = COCO_STANDING_1_70[:, :2] * 150 + np.array([100.0, 150.0]) + np.asarray(offset)
    return kp


def test_silhouette_is_dilated_bones() -> None:
    kp = _stick()
    sil = skeleton_silhouette(kp, "coco17", (200, 300), radius_px=5)
    assert sil.shape == (300, 200)
    conv = get_convention("coco17")
    ls, le = kp[conv.index("left_shoulder")], kp[conv.index("left_elbow")]
    mid = ((ls + le) / 2).round().astype(int)
    assert sil[mid[1], mid[0]]
    assert sil[mid[1], mid[0] + 4] or sil[mid[1], mid[0] - 4]  # within the disc
    assert not sil[5, 5]  # far from every bone
    thin = skeleton_silhouette(kp, "coco17", (200, 300), radius_px=1)
    assert thin.sum() < sil.sum()
    assert neck_radius_px(sil, tuple(kp[conv.index("left_shoulder")])) >= 5


def test_dice_with_and_without_centroid_correction() -> None:
    a = skeleton_silhouette(_stick(), "coco17", (200, 300), radius_px=6)
    assert dice(a, a) == 1.0
    shifted = skeleton_silhouette(_stick((25, 10)), "coco17", (200, 300), radius_px=6)
    raw = dice(shifted, a)
    corrected = dice_centroid_corrected(shifted, a)
    assert raw < 0.6
    assert corrected == pytest.approx(1.0, abs=0.02)
    assert dice(np.zeros((3, 3)), np.zeros((3, 3))) == 1.0
    with pytest.raises(InvalidInput, match="same size"):
        dice(np.zeros((3, 3)), np.zeros((4, 3)))
