"""The interface every pose backend offers, so that placement and tracking work with any of them.

A backend takes one BGR frame (uint8, H x W x 3, as OpenCV decodes it) and returns one
PersonFrame per person seen: box and 2D keypoints in pixels of that frame, per-joint
confidences 0..1, root-relative 3D joints in metres (camera axes: x right, y down, z forward)
and the weak-perspective camera (s, x, y) relative to the box (the CRMH convention that the
paper's eq. 1-2 place). Backends that follow people between frames keep that state inside;
get_state()/set_state() let a resumed run continue bit for bit as the uninterrupted run would.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np

from clinic_app.domain.skeleton import PersonFrame


@runtime_checkable
class PoseEstimator(Protocol):
    """A multi-person 3D pose backend (dlclive-style: init, estimate per frame, close)."""

    name: str
    version: str
    convention: str  # joint order of keypoints_2d/joints_3d, e.g. "blazepose33"
    #: cumulative wall-clock seconds per stage since reset(): at least "detect" and "landmarks"
    timings: dict[str, float]

    def estimate(self, frame_bgr: np.ndarray, frame_index: int) -> list[PersonFrame]:
        """Every person in the frame. frame_index orders the calls (re-detection schedule)."""
        ...

    def reset(self) -> None:
        """Forget everyone being followed (a new recording starts)."""
        ...

    def close(self) -> None:
        """Release the model runtime; the estimator is unusable afterwards."""
        ...

    def get_state(self) -> dict[str, Any]:
        """JSON-serialisable state (regions followed, counters) for resuming a run."""
        ...

    def set_state(self, state: dict[str, Any]) -> None:
        """Continue from a state that get_state() returned (possibly in another process)."""
        ...
