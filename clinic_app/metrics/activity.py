"""Quantity of motion and time active, from the speed of the body's main joints.

- Quantity of motion (m/s): the mean, over frames in runs of consecutive valid frames, of the
  mean speed of the limb and head joints (shoulders, elbows, wrists, hips, knees, ankles, nose)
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
from clinic_app.metrics.signals import contiguous_runs, lowpass, velocity

ACTIVE_SPEED_M_S = 0.10


@dataclass(frozen=True)
class Activity:
    quantity_of_motion_m_s: float
    time_active_s: float
    active_share: float  # of the frames in which the person was reconstructed, 0..1
    observed_s: float


def body_speed(joints: np.ndarray, frames: np.ndarray, valid: np.ndarray, fs: float,
               idx: JointIndex) -> np.ndarray:
    """(N,) mean joint speed in m/s per frame; NaN outside runs of >= 5 valid frames."""
    sel = [idx[name] for name in JOINT_NAMES]
    pts = np.asarray(joints, dtype=np.float64)[:, sel]
    ok = np.asarray(valid, dtype=bool) & np.all(np.isfinite(pts), axis=(1, 2))
    out = np.full(pts.shape[0], np.nan)
    for run in contiguous_runs(frames, ok, min_length=5):
        vel = velocity(lowpass(pts[run], fs), fs)
        out[run] = np.linalg.norm(vel, axis=2).mean(axis=1)
    return out


def activity(joints: np.ndarray, frames: np.ndarray, valid: np.ndarray, fs: float,
             idx: JointIndex, active_speed_m_s: float = ACTIVE_SPEED_M_S) -> Activity:
    """Quantity of motion and time active of one person over a session."""
    speed = body_speed(joints, frames, valid, fs, idx)
    seen = np.isfinite(speed)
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
