"""The paper's evaluation metrics (sec. II-C/D, III): 3D RMSE, depth bias, detection share, Dice.

3D: skeletons in the camera frame (metres), compared on the common joint set of
geometry.conventions (means of two joints where the skeletons differ, the paper's rule).
2D: a skeleton's silhouette is its bones drawn in the image and dilated with a disc of the
neck's radius; it is compared with a person mask by Dice, with and without moving the
centroids together (the latter judges the pose's orientation only).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.geometry.conventions import (
    COMMON_JOINTS,
    JointConvention,
    get_convention,
    to_common,
)

#: The therapy zone of the paper's Table 3 (metres from the camera).
THERAPY_ZONE_M = (1.9, 2.5)


def per_frame_rmse(estimate_m: np.ndarray, reference_m: np.ndarray) -> np.ndarray:
    """Eq. 5 for each frame: sqrt(mean over joints of |x_i - x^_i|^2), (F, J, 3) -> (F,) metres.

    Joints missing (NaN) in either skeleton are left out; a frame with none left is NaN.
    """
    est, ref = _pair(estimate_m, reference_m)
    sq = np.sum((est - ref) ** 2, axis=-1)
    valid = np.isfinite(sq)
    n = valid.sum(-1)
    total = np.where(valid, sq, 0.0).sum(-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, np.sqrt(total / np.maximum(n, 1)), np.nan)


def _pair(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if a.ndim == 2:
        a = a[None]
    if b.ndim == 2:
        b = b[None]
    if a.shape != b.shape or a.shape[-1] != 3:
        raise InvalidInput(
            "Skeletons to compare must have the same frames and joints; got {shape} and "
            "{shape2}.", shape=a.shape, shape2=b.shape
        )
    return a, b


def root_align(joints_m: np.ndarray, root_index: int = 0) -> np.ndarray:
    """Subtract each frame's root joint (common set: pelvis = mean of the hips)."""
    j = np.asarray(joints_m, dtype=np.float64)
    return j - j[..., root_index : root_index + 1, :]


@dataclass(frozen=True)
class ValidationResult:
    """One estimate against one reference, over the frames kept (metres)."""

    rmse_m: float  # mean over frames of eq. 5, absolute positions
    rmse_root_aligned_m: float  # the same after subtracting each skeleton's pelvis
    per_axis_rmse_m: tuple[float, float, float]  # x, y, z
    depth_bias_m: float  # mean z_est - z_ref over joints and frames (positive: too far)
    n_frames: int
    per_frame_rmse_m: np.ndarray  # (F_kept,)
    frames_kept: np.ndarray  # (F,) bool


def compare_skeletons(
    estimate_m: np.ndarray,
    estimate_convention: str | JointConvention,
    reference_m: np.ndarray,
    reference_convention: str | JointConvention,
    *,
    joints: Sequence[str] = COMMON_JOINTS,
    depth_range_m: tuple[float, float] | None = None,
) -> ValidationResult:
    """Eq. 5 averaged over frames, on the named common joints, within a depth range if given.

    estimate_m (F, Je, 3), reference_m (F, Jr, 3), frame for frame; NaN marks missing joints or
    frames. depth_range_m keeps frames whose REFERENCE pelvis depth z lies strictly inside it
    (the paper's 1.9 < z < 2.5 m).
    """
    est = to_common(np.asarray(estimate_m, dtype=np.float64), estimate_convention)
    ref = to_common(np.asarray(reference_m, dtype=np.float64), reference_convention)
    est, ref = _pair(est, ref)
    idx = [COMMON_JOINTS.index(j) for j in joints]
    keep = np.ones(est.shape[0], dtype=bool)
    if depth_range_m is not None:
        z = ref[:, 0, 2]
        with np.errstate(invalid="ignore"):
            keep = (z > depth_range_m[0]) & (z < depth_range_m[1])
    e, r = est[keep][:, idx], ref[keep][:, idx]
    frames = per_frame_rmse(e, r)
    ok = np.isfinite(frames)
    aligned = per_frame_rmse(root_align(est[keep])[:, idx], root_align(ref[keep])[:, idx])
    diff = (e - r).reshape(-1, 3)
    diff = diff[np.isfinite(diff).all(1)]
    nan = float("nan")
    per_axis = tuple(float(v) for v in np.sqrt(np.mean(diff**2, 0))) if len(diff) else (nan,) * 3
    keep_idx = np.flatnonzero(keep)
    kept = np.zeros_like(keep)
    kept[keep_idx[ok]] = True
    return ValidationResult(
        rmse_m=float(np.mean(frames[ok])) if ok.any() else nan,
        rmse_root_aligned_m=float(np.nanmean(aligned)) if np.isfinite(aligned).any() else nan,
        per_axis_rmse_m=per_axis,  # type: ignore[arg-type]
        depth_bias_m=float(np.mean(diff[:, 2])) if len(diff) else nan,
        n_frames=int(ok.sum()),
        per_frame_rmse_m=frames[ok],
        frames_kept=kept,
    )


def both_people_share(
    reference_frames: np.ndarray, found_a: np.ndarray, found_b: np.ndarray
) -> float:
    """Share (0..1) of the reference frames in which both people were reconstructed.

    All three are (F,) bool over the same frames: reference_frames marks the frames that have a
    ground truth with both people (the paper's Segment-Anything frames).
    """
    ref = np.asarray(reference_frames, dtype=bool)
    if not ref.any():
        raise InvalidInput("No reference frame shows both people; the share cannot be computed.")
    both = np.asarray(found_a, dtype=bool) & np.asarray(found_b, dtype=bool)
    return float(both[ref].mean())


def joint_depth_series(
    joints_m: np.ndarray, convention: str | JointConvention, joint: str = "pelvis"
) -> np.ndarray:
    """(F, J, 3) -> (F,) depth z (m) of one common joint over time (the paper's hip-depth figure)."""
    common = to_common(np.asarray(joints_m, dtype=np.float64), convention)
    return common[..., COMMON_JOINTS.index(joint), 2]


# ---------------------------------------------------------------- 2D silhouettes and Dice


def skeleton_silhouette(
    keypoints_px: np.ndarray,
    convention: str | JointConvention,
    image_size: tuple[int, int],
    radius_px: float,
    *,
    confidences: np.ndarray | None = None,
    min_confidence: float = 0.0,
) -> np.ndarray:
    """(h, w) bool mask: the skeleton's 2D bones dilated with a disc of radius_px.

    Drawing each bone as a line of thickness 2r+1 with round caps equals dilating the
    one-pixel bones with a disc of radius r. Joints with NaN or low confidence are left out.
    """
    import cv2

    conv = get_convention(convention)
    kp = np.asarray(keypoints_px, dtype=np.float64)
    w, h = int(image_size[0]), int(image_size[1])
    ok: np.ndarray = np.asarray(np.isfinite(kp).all(-1))
    if confidences is not None:
        ok &= np.asarray(confidences) > min_confidence
    mask = np.zeros((h, w), dtype=np.uint8)
    r = max(int(round(radius_px)), 0)
    for a, b in conv.bones:
        if ok[a] and ok[b]:
            pa = tuple(int(round(v)) for v in kp[a])
            pb = tuple(int(round(v)) for v in kp[b])
            cv2.line(mask, pa, pb, 1, thickness=1, lineType=cv2.LINE_8)
    if r > 0:
        kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1))
        return np.asarray(cv2.dilate(mask, kernel), dtype=bool)
    return mask.astype(bool)


def neck_radius_px(mask: np.ndarray, neck_xy: tuple[float, float]) -> float:
    """Half the width (px) of a person mask along the image row through the neck point."""
    m = np.asarray(mask, dtype=bool)
    x, y = int(round(neck_xy[0])), int(round(neck_xy[1]))
    if not (0 <= y < m.shape[0] and 0 <= x < m.shape[1]) or not m[y, x]:
        raise InvalidInput("The neck point is not inside the person mask.")
    row = m[y]
    left = x
    while left > 0 and row[left - 1]:
        left -= 1
    right = x
    while right < len(row) - 1 and row[right + 1]:
        right += 1
    return (right - left + 1) / 2.0


def dice(a: np.ndarray, b: np.ndarray) -> float:
    """2 |A and B| / (|A| + |B|); 1.0 when both are empty."""
    a, b = np.asarray(a, dtype=bool), np.asarray(b, dtype=bool)
    if a.shape != b.shape:
        raise InvalidInput("Masks to compare must be the same size; got {shape} and {shape2}.",
                           shape=a.shape, shape2=b.shape)
    total = a.sum() + b.sum()
    return 1.0 if total == 0 else float(2.0 * np.logical_and(a, b).sum() / total)


def _shift(mask: np.ndarray, dy: int, dx: int) -> np.ndarray:
    out = np.zeros_like(mask)
    h, w = mask.shape
    ys, yd = (slice(0, h - dy), slice(dy, h)) if dy >= 0 else (slice(-dy, h), slice(0, h + dy))
    xs, xd = (slice(0, w - dx), slice(dx, w)) if dx >= 0 else (slice(-dx, w), slice(0, w + dx))
    out[yd, xd] = mask[ys, xs]
    return out


def dice_centroid_corrected(estimate: np.ndarray, reference: np.ndarray) -> float:
    """Dice after moving the estimate's centroid onto the reference's (whole pixels).

    Judges the skeleton's orientation and shape only, as the paper's Table 4 does.
    """
    est, ref = np.asarray(estimate, dtype=bool), np.asarray(reference, dtype=bool)
    if not est.any() or not ref.any():
        return dice(est, ref)
    ce = np.argwhere(est).mean(0)
    cr = np.argwhere(ref).mean(0)
    dy, dx = (int(round(v)) for v in cr - ce)
    return dice(_shift(est, dy, dx), ref)
