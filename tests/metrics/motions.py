"""Skeleton motions with known answers, in the bundled backend's blazepose33 order.

A person stands facing the camera (camera frame: x right, y down, z forward), so the person's
right is the camera's -x, up is -y and the chest faces -z.
"""

from __future__ import annotations

import numpy as np

from clinic_app.domain.skeleton import SkeletonSeries

J = 33
UP = np.array([0.0, -1.0, 0.0])
RIGHT = np.array([-1.0, 0.0, 0.0])
FORWARD = np.array([0.0, 0.0, -1.0])
UPPER_ARM, FOREARM, THIGH, SHANK = 0.30, 0.25, 0.42, 0.42


def standing(n: int, centre=(0.0, 0.0, 2.5), scale: float = 1.0) -> np.ndarray:
    """(n, 33, 3): arms hanging, legs straight; mid-hip at `centre` (metres).

    scale 1 is an adult of about 1.7 m (upper arm 0.30 m, thigh 0.42 m); a child of height h
    is scale h / 1.7.
    """
    c = np.asarray(centre, dtype=np.float64)
    j = np.full((n, J, 3), np.nan)
    hip_half, sh_half, trunk = 0.10 * scale, 0.18 * scale, 0.50 * scale
    pts = {
        23: c - RIGHT * hip_half, 24: c + RIGHT * hip_half,
        11: c + UP * trunk - RIGHT * sh_half, 12: c + UP * trunk + RIGHT * sh_half,
        0: c + UP * (trunk + 0.25 * scale),
    }
    for side, sh, hip in (("l", 11, 23), ("r", 12, 24)):
        el = pts[sh] - UP * UPPER_ARM * scale
        pts[13 if side == "l" else 14] = el
        pts[15 if side == "l" else 16] = el - UP * FOREARM * scale
        kn = pts[hip] - UP * THIGH * scale
        pts[25 if side == "l" else 26] = kn
        pts[27 if side == "l" else 28] = kn - UP * SHANK * scale
    for k, p in pts.items():
        j[:, k] = p
    # the remaining landmarks sit on the nose so that no joint is NaN
    missing = np.isnan(j[0, :, 0])
    j[:, missing] = pts[0]
    return j


def set_arm(j: np.ndarray, side: str, direction: np.ndarray, elbow_flex_deg: float = 0.0,
            scale: float = 1.0) -> None:
    """Point the upper arm of `side` along direction (n, 3) unit vectors; bend the elbow upwards."""
    sh, el, wr = (11, 13, 15) if side == "left" else (12, 14, 16)
    d = direction / np.linalg.norm(direction, axis=-1, keepdims=True)
    j[:, el] = j[:, sh] + UPPER_ARM * scale * d
    # forearm rotated from the upper arm's direction towards UP by the flexion angle
    perp = UP - np.sum(UP * d, axis=-1, keepdims=True) * d
    norm = np.linalg.norm(perp, axis=-1, keepdims=True)
    perp = np.where(norm > 1e-6, perp / np.where(norm > 1e-6, norm, 1), FORWARD)
    a = np.radians(elbow_flex_deg)
    j[:, wr] = j[:, el] + FOREARM * scale * (np.cos(a) * d + np.sin(a) * perp)


def abduction_direction(side: str, deg: np.ndarray) -> np.ndarray:
    """Unit arm directions in the frontal plane: 0 hanging, 90 horizontal sideways."""
    out = RIGHT if side == "right" else -RIGHT
    a = np.radians(np.asarray(deg, dtype=np.float64))[:, None]
    return np.cos(a) * -UP + np.sin(a) * out


def flexion_direction(deg: np.ndarray) -> np.ndarray:
    a = np.radians(np.asarray(deg, dtype=np.float64))[:, None]
    return np.cos(a) * -UP + np.sin(a) * FORWARD


def min_jerk(n: int, start: np.ndarray, stop: np.ndarray) -> np.ndarray:
    """(n, 3) minimum-jerk path (Flash & Hogan 1985) from start to stop."""
    tau = np.linspace(0.0, 1.0, n)[:, None]
    s = 10 * tau ** 3 - 15 * tau ** 4 + 6 * tau ** 5
    return start + (stop - start) * s


def series(joints: np.ndarray, role: str, fps: float = 30.0, track_id: int = 1,
           valid: np.ndarray | None = None, frames: np.ndarray | None = None,
           confidence: float = 0.9) -> SkeletonSeries:
    n = joints.shape[0]
    frames = np.arange(n, dtype=np.int32) if frames is None else frames.astype(np.int32)
    valid = np.ones(n, dtype=bool) if valid is None else valid
    j = joints.astype(np.float32).copy()
    j[~valid] = np.nan
    return SkeletonSeries(
        run_id=None, track_id=track_id, role=role, convention="blazepose33", frames=frames,
        joints_3d=j, keypoints_2d=np.zeros((n, J, 2), np.float32),
        confidences=np.where(valid[:, None], confidence, 0.0).astype(np.float32) * np.ones((1, J), np.float32),
        boxes=np.zeros((n, 4), np.float32), valid=valid, fps=fps)
