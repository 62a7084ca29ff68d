"""The weak-perspective camera (s, x, y) of a person relative to their box, fitted from joints.

CRMH's body regressor predicts this camera directly; BlazePose gives 2D keypoints and 3D
joints instead, so we fit it: find s, x, y such that

    (s * X[:2] + (x, y)) * alpha / 2 + c  ~  keypoints_2d        (alpha = max box side, c = centre)

in the confidence-weighted least-squares sense. Then the paper's eq. 2, d = mu f / (s alpha)
with mu = 2, places the person at depth d for any focal length f, which is what lets every
placement method apply to every backend. Writing u' = 2 (u - c) / alpha, the problem is linear:
u' = s X + x, v' = s Y + y, solved in closed form from weighted means (vectorised over any
leading batch axes).
"""

from __future__ import annotations

import numpy as np


def _box_centre_size(box_xyxy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    box = np.asarray(box_xyxy, dtype=np.float64)
    centre = 0.5 * (box[..., :2] + box[..., 2:4])
    alpha = np.maximum(box[..., 2] - box[..., 0], box[..., 3] - box[..., 1])
    return centre, alpha


def fit_weak_perspective(
    joints_3d: np.ndarray,
    keypoints_2d: np.ndarray,
    confidences: np.ndarray | None,
    box_xyxy: np.ndarray,
) -> np.ndarray:
    """(..., 3) cameras (s, x, y) from (..., J, 3) metres, (..., J, 2) px, (..., J) weights, (..., 4) px.

    Joints with zero (or NaN) weight are ignored; with fewer than two usable joints, or all of
    them at one point, s is NaN (no scale can be read).
    """
    X = np.asarray(joints_3d, dtype=np.float64)[..., :2]
    uv = np.asarray(keypoints_2d, dtype=np.float64)
    w = (
        np.ones(uv.shape[:-1], dtype=np.float64)
        if confidences is None
        else np.asarray(confidences, dtype=np.float64).copy()
    )
    bad = ~np.isfinite(w) | ~np.isfinite(X).all(-1) | ~np.isfinite(uv).all(-1)
    w[bad] = 0.0
    X = np.where(bad[..., None], 0.0, X)
    uv = np.where(bad[..., None], 0.0, uv)
    centre, alpha = _box_centre_size(box_xyxy)
    uvn = 2.0 * (uv - centre[..., None, :]) / alpha[..., None, None]
    wsum = w.sum(-1)
    safe = np.where(wsum > 0, wsum, 1.0)
    Xm = (w[..., None] * X).sum(-2) / safe[..., None]
    Um = (w[..., None] * uvn).sum(-2) / safe[..., None]
    dX = X - Xm[..., None, :]
    dU = uvn - Um[..., None, :]
    num = (w[..., None] * dX * dU).sum((-1, -2))
    den = (w[..., None] * dX * dX).sum((-1, -2))
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where((den > 1e-12) & ((w > 0).sum(-1) >= 2), num / den, np.nan)
    xy = Um - s[..., None] * Xm
    return np.concatenate([s[..., None], xy], axis=-1)


def project_weak_perspective(
    joints_3d: np.ndarray, cam: np.ndarray, box_xyxy: np.ndarray
) -> np.ndarray:
    """(..., J, 2) px: the forward model that fit_weak_perspective inverts."""
    centre, alpha = _box_centre_size(box_xyxy)
    cam = np.asarray(cam, dtype=np.float64)
    X = np.asarray(joints_3d, dtype=np.float64)[..., :2]
    norm = cam[..., None, :1] * X + cam[..., None, 1:3]
    return norm * alpha[..., None, None] / 2.0 + centre[..., None, :]
