"""Quantity of motion and time active, from the speed of the body's main joints.

- Quantity of motion (m/s): the mean, over frames in runs of consecutive valid frames, of the
  mean speed of the limb and head joints (shoulders, elbows, wrists, hips, knees, ankles, nose;
  those present in at least half the frames)
  after an 8 Hz zero-phase low-pass. A body-level version of the "quantity of motion" of
  Camurri et al. (2004, Cogn Tech Work 6:7) taken on 3D joints instead of silhouettes.
- Time active (s, and share of the reconstructed time 0..1): frames whose mean joint speed
  exceeds ACTIVE_SPEED_M_S (about a slow arm gesture; standing still with pose jitter stays
  below it after filtering).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clinic_app.metrics.joints import JOINT_NAMES, JointIndex
from clinic_app.metrics.signals import contiguous_runs, densify, lowpass, velocity

ACTIVE_SPEED_M_S = 0.10
#: A joint counts towards the body's speed if present in at least this share of valid frames.
MIN_JOINT_PRESENCE = 0.5


@dataclass(frozen=True)
class Activity:
    quantity_of_motion_m_s: float
    time_active_s: float
    active_share: float  # of the frames in which the person was reconstructed, 0..1
    observed_s: float


def body_speed(joints: np.ndarray, frames: np.ndarray, valid: np.ndarray, fs: float,
               idx: JointIndex) -> tuple[np.ndarray, np.ndarray]:
    """Mean joint speed (m/s) per frame of the session's span, and where it was observed.

    Returns (speed (M,), observed (M,)) over every frame from the first to the last valid one;
    speed is NaN in long gaps and in runs shorter than 5 frames.
    """
    pts = np.asarray(joints, dtype=np.float64)[:, [idx[name] for name in JOINT_NAMES]]
    # Joints a source hardly ever has (a Kinect's untracked legs in a seated or upper-body
    # recording) are left out rather than making every frame incomplete.
    seen = np.mean(np.all(np.isfinite(pts), axis=2)[np.asarray(valid, dtype=bool)], axis=0) \
        if np.any(valid) else np.zeros(pts.shape[1])
    keep = seen >= MIN_JOINT_PRESENCE
    pts = pts[:, keep] if keep.any() else pts
    dense_frames, dense, observed = densify(frames, valid, pts, fs)
    out = np.full(dense_frames.size, np.nan)
    finite = np.all(np.isfinite(dense), axis=(1, 2))
    for run in contiguous_runs(dense_frames, finite, min_length=5):
        vel = velocity(lowpass(dense[run], fs), fs)
        out[run] = np.linalg.norm(vel, axis=2).mean(axis=1)
    return out, observed


def activity(joints: np.ndarray, frames: np.ndarray, valid: np.ndarray, fs: float,
             idx: JointIndex, active_speed_m_s: float = ACTIVE_SPEED_M_S) -> Activity:
    """Quantity of motion and time active of one person over a session."""
    speed, observed = body_speed(joints, frames, valid, fs, idx)
    seen = np.isfinite(speed) & observed
    n = int(seen.sum())
    if n == 0:
        return Activity(float("nan"), 0.0, float("nan"), 0.0)
    active = int(np.sum(speed[seen] > active_speed_m_s))
    return Activity(
        quantity_of_motion_m_s=float(speed[seen].mean()),
        time_active_s=active / fs,
        active_share=active / n,
        observed_s=n / fs,
    )
