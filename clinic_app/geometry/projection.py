"""Pinhole projection and the least-squares root translation of metric-height placement.

Camera frame: metres, x right, y down, z forward; pixels of the image the intrinsics describe.
"""

from __future__ import annotations

import numpy as np

from clinic_app.domain.sessions import CameraIntrinsics


def project_points(points_m: np.ndarray, intrinsics: CameraIntrinsics) -> np.ndarray:
    """Pinhole projection (..., 3) metres, camera frame -> (..., 2) px."""
    p = np.asarray(points_m, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = intrinsics.fx * p[..., 0] / p[..., 2] + intrinsics.cx
        v = intrinsics.fy * p[..., 1] / p[..., 2] + intrinsics.cy
    return np.stack([u, v], axis=-1)


def solve_translation_lsq(
    joints_m: np.ndarray,
    keypoints_px: np.ndarray,
    weights: np.ndarray,
    intrinsics: CameraIntrinsics,
    *,
    iterations: int = 3,
) -> np.ndarray:
    """Translation t (N, 3) so that joints (N, J, 3) + t project onto keypoints (N, J, 2).

    Each joint gives two equations linear in t, from u = fx (X + tx) / (Z + tz) + cx:
        fx tx - (u - cx) tz = (u - cx) Z - fx X       (and the same in y)
    Their residual is the pixel error times (Z + tz), so after a first solve the rows are
    reweighted by 1 / (Z + tz)^2 (iteratively reweighted), making the fit a confidence-weighted
    reprojection fit. Joints with NaN or zero weight are ignored; a person with fewer than two
    usable joints gets NaN.
    """
    X = np.asarray(joints_m, dtype=np.float64)
    uv = np.asarray(keypoints_px, dtype=np.float64)
    w = np.asarray(weights, dtype=np.float64).copy()
    usable = np.isfinite(X).all(-1) & np.isfinite(uv).all(-1) & np.isfinite(w) & (w > 0)
    w = np.where(usable, w, 0.0)
    X = np.where(usable[..., None], X, 0.0)
    uv = np.where(usable[..., None], uv, 0.0)
    du, dv = uv[..., 0] - intrinsics.cx, uv[..., 1] - intrinsics.cy
    zeros = np.zeros_like(du)
    fx = np.full_like(du, intrinsics.fx)
    fy = np.full_like(du, intrinsics.fy)
    # A: (N, 2J, 3), b: (N, 2J)
    A = np.concatenate([np.stack([fx, zeros, -du], -1), np.stack([zeros, fy, -dv], -1)], axis=-2)
    b = np.concatenate(
        [du * X[..., 2] - intrinsics.fx * X[..., 0], dv * X[..., 2] - intrinsics.fy * X[..., 1]], -1
    )
    base_w = np.concatenate([w, w], -1)
    row_w = base_w
    t = np.full(X.shape[:-2] + (3,), np.nan)
    enough = usable.sum(-1) >= 2
    for _ in range(max(1, iterations)):
        AtW = np.swapaxes(A, -1, -2) * row_w[..., None, :]
        lhs = AtW @ A + 1e-12 * np.eye(3)
        rhs = (AtW @ b[..., None])[..., 0]
        with np.errstate(invalid="ignore"):
            t = np.linalg.solve(np.where(enough[..., None, None], lhs, np.eye(3)), rhs[..., None])[
                ..., 0
            ]
        z = np.concatenate([X[..., 2], X[..., 2]], -1) + t[..., 2:3]
        row_w = base_w / np.maximum(z, 1e-3) ** 2
    return np.where(enough[..., None], t, np.nan)
