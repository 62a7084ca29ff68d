"""Ranges of motion: robust extremes of each joint angle over a session.

Range of motion (degrees) = P95 - P5 of the angle over the frames where it is defined; the
percentiles (not min/max) keep a few mis-reconstructed frames from setting the range, as in
markerless ROM studies (e.g. Hellsten et al. 2021, pose-estimation ROM validity). The P95 itself
is kept as the "peak" angle (an arm raised to 90 degrees has abduction peak 90).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LOW_PERCENTILE = 5.0
HIGH_PERCENTILE = 95.0
#: Fewer defined frames than this give no range (about a third of a second at 30 fps).
MIN_FRAMES = 10


@dataclass(frozen=True)
class RangeOfMotion:
    """Degrees; n_frames is how many frames defined the angle."""

    low_deg: float
    high_deg: float
    n_frames: int

    @property
    def range_deg(self) -> float:
        return self.high_deg - self.low_deg


def range_of_motion(angle_deg: np.ndarray, valid: np.ndarray | None = None) -> RangeOfMotion:
    """P5..P95 of one angle series over valid, defined frames (NaN range when too few)."""
    a = np.asarray(angle_deg, dtype=np.float64)
    mask = np.isfinite(a)
    if valid is not None:
        mask &= np.asarray(valid, dtype=bool)
    n = int(mask.sum())
    if n < MIN_FRAMES:
        return RangeOfMotion(float("nan"), float("nan"), n)
    lo, hi = np.percentile(a[mask], [LOW_PERCENTILE, HIGH_PERCENTILE])
    return RangeOfMotion(float(lo), float(hi), n)
