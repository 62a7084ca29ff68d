"""Therapy sessions, the cameras that film them and the recordings imported for them."""

from __future__ import annotations

import datetime as dt
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels for an image of `width` x `height`."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    def scaled_to(self, width: int, height: int) -> CameraIntrinsics:
        """The same camera for a resized image (e.g. a video scaled for speed)."""
        sx, sy = width / self.width, height / self.height
        return CameraIntrinsics(self.fx * sx, self.fy * sy, self.cx * sx, self.cy * sy, width, height)


@dataclass(frozen=True)
class Camera:
    id: int | None
    name: str
    width: int | None = None
    height: int | None = None
    intrinsics: CameraIntrinsics | None = None
    distortion: tuple[float, ...] | None = None
    #: What kind of camera it is (domain.camera_kinds), for its field-of-view prior.
    kind: str | None = None
    #: Where the intrinsics came from: "manual", "checkerboard", "pose2sim", "people"
    #: (self-calibrated from the people's recorded heights); None without intrinsics.
    calibration_source: str | None = None
    #: The calibration's evidence and uncertainty as plain JSON (for "people": focal and
    #: camera height/tilt with their standard deviations, the sessions and frames used).
    calibration: dict[str, Any] | None = None

    @property
    def calibrated(self) -> bool:
        """True for intrinsics measured with a target or typed in (better than the people)."""
        return self.intrinsics is not None and self.calibration_source != "people"


@dataclass(frozen=True)
class TherapySession:
    id: int | None
    child_id: int
    therapist_id: int | None
    session_date: dt.date
    activity: str = ""
    notes: str = ""


@dataclass(frozen=True)
class VideoInfo:
    """What a recording file holds, read from the file itself."""

    fps: float
    frame_count: int
    width: int
    height: int

    @property
    def duration_s(self) -> float:
        return self.frame_count / self.fps if self.fps > 0 else 0.0


@dataclass(frozen=True)
class SessionRecording:
    id: int | None
    session_id: int
    file_path: str
    sha256: str
    fps: float
    frame_count: int
    width: int
    height: int
    duration_s: float
    camera_id: int | None = None
    imported_at: dt.datetime | None = None
