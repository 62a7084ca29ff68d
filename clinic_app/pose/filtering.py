"""Temporal filtering of a tracked person's skeleton: short gaps filled, jitter smoothed.

The raw series stays stored as the estimator gave it; what this module returns is a second
series marked `filtered=True`. Two steps, in this order:

1. **Gap filling.** A run of at most `max_gap_frames` frames where the person was missed,
   with the person seen on both sides, is filled by linear interpolation of the placed joints
   (metres), the 2D keypoints (px) and the box (px). Longer gaps stay invalid: guessing a
   child's movement over seconds would put made-up data into a clinical report. Filled frames
   carry the lower of the two neighbouring confidences, per joint, so that downstream measures
   can weigh them down.
2. **One Euro smoothing** (Casiez, Roussel, Vogel, CHI 2012) of the joints and keypoints: a
   first-order low-pass whose cut-off rises with speed, so that a still child's jitter is
   removed while a fast arm movement is not lagged. It restarts after every remaining gap.

Everything is pure numpy and works on whole series (offline), so the filtered result does not
depend on how the run was split into chunks or interrupted and resumed.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.skeleton import SkeletonSeries


@dataclass(frozen=True)
class FilterParams:
    """How a series is filtered.

    min_cutoff_hz: cut-off of the low-pass at rest (Hz); lower removes more jitter of a still
    person. beta: how fast the cut-off rises with speed (1/unit of the signal: per metre for
    joints); higher lags less on fast moves. d_cutoff_hz: cut-off of the speed estimate.
    max_gap_s: longest gap (seconds) filled by interpolation.
    """

    min_cutoff_hz: float = 1.5
    beta: float = 0.5
    d_cutoff_hz: float = 1.0
    max_gap_s: float = 0.5
    beta_2d: float = 0.005  # per pixel: keypoints move hundreds of px where joints move 1 m

    def __post_init__(self) -> None:
        if not (self.min_cutoff_hz > 0 and self.d_cutoff_hz > 0):
            raise InvalidInput("The filter cut-off frequencies must be above 0 Hz.")
        if self.beta < 0 or self.beta_2d < 0:
            raise InvalidInput("The filter's speed coefficient (beta) cannot be negative.")
        if self.max_gap_s < 0:
            raise InvalidInput("The longest gap to fill cannot be negative.")

    def as_dict(self) -> dict[str, float]:
        return dataclasses.asdict(self)


def _alpha(cutoff_hz: np.ndarray | float, dt_s: float) -> np.ndarray | float:
    """Smoothing factor of a first-order low-pass with the given cut-off for a step dt_s."""
    tau = 1.0 / (2.0 * math.pi * cutoff_hz)
    return 1.0 / (1.0 + tau / dt_s)


def one_euro(
    signal: np.ndarray,
    times_s: np.ndarray,
    *,
    min_cutoff_hz: float,
    beta: float,
    d_cutoff_hz: float,
) -> np.ndarray:
    """One Euro filter along axis 0 of `signal` (T, ...), each element on its own.

    x^_k = a(fc_k) x_k + (1 - a(fc_k)) x^_{k-1},  fc_k = min_cutoff + beta |dx^_k|,
    dx^_k = low-pass (d_cutoff) of (x_k - x^_{k-1}) / dt_k, a(fc) = 1 / (1 + 1 / (2 pi fc dt)).
    NaN elements pass through unfiltered and do not disturb the state.
    """
    x = np.asarray(signal, dtype=np.float64)
    out = np.empty_like(x)
    if x.shape[0] == 0:
        return out
    out[0] = x[0]
    prev = x[0].copy()
    dprev = np.zeros_like(prev)
    for k in range(1, x.shape[0]):
        dt_s = float(times_s[k] - times_s[k - 1])
        if dt_s <= 0:
            raise InvalidInput("Frame times must increase to filter a series.")
        xk = x[k]
        fresh = np.isnan(prev) & ~np.isnan(xk)
        prev = np.where(fresh, xk, prev)
        dx = np.where(np.isnan(xk) | fresh, 0.0, (xk - prev) / dt_s)
        dx_hat = dprev + _alpha(d_cutoff_hz, dt_s) * (dx - dprev)
        cutoff = min_cutoff_hz + beta * np.abs(dx_hat)
        a = _alpha(cutoff, dt_s)
        xk_hat = np.where(np.isnan(xk), xk, prev + a * (xk - prev))
        out[k] = xk_hat
        prev = np.where(np.isnan(xk), prev, xk_hat)
        dprev = dx_hat
    return out


def _dense(series: SkeletonSeries) -> SkeletonSeries:
    """The series on every frame from its first to its last, missing frames invalid."""
    if len(series) == 0:
        return series
    first, last = int(series.frames.min()), int(series.frames.max())
    n = last - first + 1
    j = series.joints_3d.shape[1]
    frames = np.arange(first, last + 1, dtype=np.int32)
    joints = np.full((n, j, 3), np.nan, np.float32)
    kp = np.full((n, j, 2), np.nan, np.float32)
    conf = np.zeros((n, j), np.float32)
    boxes = np.full((n, 4), np.nan, np.float32)
    valid = np.zeros(n, bool)
    idx = series.frames.astype(np.int64) - first
    keep = series.valid.astype(bool)
    joints[idx[keep]] = series.joints_3d[keep]
    kp[idx[keep]] = series.keypoints_2d[keep]
    conf[idx[keep]] = series.confidences[keep]
    boxes[idx[keep]] = series.boxes[keep]
    valid[idx[keep]] = True
    return dataclasses.replace(
        series, frames=frames, joints_3d=joints, keypoints_2d=kp, confidences=conf,
        boxes=boxes, valid=valid,
    )


def fill_gaps(series: SkeletonSeries, max_gap_frames: int) -> SkeletonSeries:
    """The series made dense, with gaps of at most `max_gap_frames` interpolated linearly."""
    dense = _dense(series)
    valid = dense.valid.copy()
    arrays = [dense.joints_3d.copy(), dense.keypoints_2d.copy(), dense.boxes.copy()]
    conf = dense.confidences.copy()
    seen = np.flatnonzero(valid)
    for a, b in zip(seen[:-1], seen[1:], strict=True):
        gap = int(b - a - 1)
        if gap == 0 or gap > max_gap_frames:
            continue
        w = (np.arange(1, gap + 1, dtype=np.float32) / (gap + 1))
        for arr in arrays:
            shape = (gap,) + (1,) * (arr.ndim - 1)
            arr[a + 1 : b] = arr[a] + (arr[b] - arr[a]) * w.reshape(shape)
        conf[a + 1 : b] = np.minimum(conf[a], conf[b])
        valid[a + 1 : b] = True
    return dataclasses.replace(
        dense, joints_3d=arrays[0], keypoints_2d=arrays[1], boxes=arrays[2],
        confidences=conf, valid=valid,
    )


def filter_series(series: SkeletonSeries, params: FilterParams | None = None) -> SkeletonSeries:
    """Gap-filled and One-Euro-smoothed copy of `series`, marked filtered=True.

    The result is dense (every frame from the first to the last seen); frames still missing
    after gap filling are invalid with NaN joints. Smoothing restarts after each such gap.
    """
    params = params or FilterParams()
    if series.fps <= 0:
        raise InvalidInput("The series has no usable frame rate; it cannot be filtered.")
    max_gap = int(round(params.max_gap_s * series.fps))
    filled = fill_gaps(series, max_gap)
    joints = filled.joints_3d.astype(np.float64)
    kp = filled.keypoints_2d.astype(np.float64)
    times = filled.frames.astype(np.float64) / series.fps
    valid = filled.valid
    # Contiguous valid segments, each smoothed from a fresh start.
    edges = np.flatnonzero(np.diff(np.concatenate([[0], valid.astype(np.int8), [0]])))
    for start, stop in zip(edges[0::2], edges[1::2], strict=True):
        seg = slice(int(start), int(stop))
        joints[seg] = one_euro(
            joints[seg], times[seg], min_cutoff_hz=params.min_cutoff_hz, beta=params.beta,
            d_cutoff_hz=params.d_cutoff_hz,
        )
        kp[seg] = one_euro(
            kp[seg], times[seg], min_cutoff_hz=params.min_cutoff_hz, beta=params.beta_2d,
            d_cutoff_hz=params.d_cutoff_hz,
        )
    return dataclasses.replace(
        filled,
        joints_3d=joints.astype(np.float32),
        keypoints_2d=kp.astype(np.float32),
        filtered=True,
    )
