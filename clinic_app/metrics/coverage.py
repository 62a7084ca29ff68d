"""Coverage: the share of a recording's frames in which each person was reconstructed.

The paper's "percentage of frames where both people were reconstructed" (section III-D; CRMH-p
75-94 %, the Kinect's own tracker 10-83 %), counted exactly on frame indices.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Coverage:
    total_frames: int
    child_frames: int
    therapist_frames: int
    both_frames: int

    def _share(self, n: int) -> float:
        return n / self.total_frames if self.total_frames > 0 else float("nan")

    @property
    def child(self) -> float:
        return self._share(self.child_frames)

    @property
    def therapist(self) -> float:
        return self._share(self.therapist_frames)

    @property
    def both(self) -> float:
        return self._share(self.both_frames)


def valid_frame_set(frames: np.ndarray | None, valid: np.ndarray | None) -> np.ndarray:
    """Sorted unique frame indices marked valid (empty for a missing person)."""
    if frames is None or valid is None:
        return np.zeros(0, dtype=np.int64)
    return np.unique(np.asarray(frames, dtype=np.int64)[np.asarray(valid, dtype=bool)])


def coverage(total_frames: int, child_frames: np.ndarray, therapist_frames: np.ndarray
             ) -> Coverage:
    """Counts of frames with the child, the therapist and both (frame index arrays, valid only).

    Frames outside [0, total_frames) are not counted (a stale run of a re-imported file).
    """
    c = child_frames[(child_frames >= 0) & (child_frames < total_frames)]
    t = therapist_frames[(therapist_frames >= 0) & (therapist_frames < total_frames)]
    return Coverage(
        total_frames=int(total_frames),
        child_frames=int(np.unique(c).size),
        therapist_frames=int(np.unique(t).size),
        both_frames=int(np.intersect1d(c, t).size),
    )
