"""Distance between child and therapist over time: how close they played.

Distance (m) between the two pelvis centres (mid-hip; mid-shoulder where the hips are missing),
measured on the floor plane approximation of the camera frame (x, z: the camera's y is roughly
vertical, so a child and an adult side by side are not "apart" by their height difference),
in every frame where both are reconstructed. Summaries: median, P10 (the closest they usually
came), and the share of the time within CLOSE_M (Hall's personal distance, 1.2 m; Hall 1966).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clinic_app.metrics.joints import JointIndex

CLOSE_M = 1.2


@dataclass(frozen=True)
class Proximity:
    median_m: float
    p10_m: float
    close_share: float  # 0..1 of the frames with both people
    frames: int


def body_centre(joints: np.ndarray, idx: JointIndex) -> np.ndarray:
    """(N, 3) mid-hip, falling back to mid-shoulder frame by frame."""
    j = np.asarray(joints, dtype=np.float64)
    hips = (j[:, idx["left_hip"]] + j[:, idx["right_hip"]]) / 2
    shoulders = (j[:, idx["left_shoulder"]] + j[:, idx["right_shoulder"]]) / 2
    return np.where(np.isfinite(hips).all(axis=1, keepdims=True), hips, shoulders)


def distance_series(child_centre: np.ndarray, child_frames: np.ndarray,
                    therapist_centre: np.ndarray, therapist_frames: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
    """(frames, distance_m) over the frames both arrays hold (centres already valid-only)."""
    common, ci, ti = np.intersect1d(child_frames, therapist_frames, return_indices=True)
    d = child_centre[ci] - therapist_centre[ti]
    dist = np.hypot(d[:, 0], d[:, 2])
    ok = np.isfinite(dist)
    return common[ok], dist[ok]


def proximity(distances_m: np.ndarray, close_m: float = CLOSE_M) -> Proximity:
    d = np.asarray(distances_m, dtype=np.float64)
    d = d[np.isfinite(d)]
    if d.size == 0:
        return Proximity(float("nan"), float("nan"), float("nan"), 0)
    return Proximity(float(np.median(d)), float(np.percentile(d, 10)),
                     float(np.mean(d <= close_m)), int(d.size))
