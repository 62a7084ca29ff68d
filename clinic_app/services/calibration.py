"""The calibration wizard's use cases (Qt-free): focal samples, the CRMH-p fit, intrinsics.

A sample is one person of known height standing at a known depth Z in one frame. The estimator
gives that person's weak-perspective scale s and box; eq. 2 solved for f gives
f = Z s alpha / mu (geometry.placement.focal_from_known_depth). Samples across people of
different heights are fitted by the paper's weighted RANSAC (geometry.focal_fit.fit_focal_line)
and the line is saved through the records service as a focal model, active for new runs.

Camera intrinsics for the metric-height placement come from OpenCV's calibrateCamera on a few
photos of a printed checkerboard, or are typed in by hand.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from clinic_app.domain.errors import FittingError, InvalidInput, RecordingError
from clinic_app.domain.focal import FocalModel
from clinic_app.domain.patients import check_height_m
from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.domain.skeleton import PersonFrame

#: Depths a person can stand at in a therapy room and still be calibrated from (metres).
MIN_DEPTH_M, MAX_DEPTH_M = 0.5, 12.0


@dataclass(frozen=True)
class FocalSample:
    """One (height, f) pair with the depth it was measured at (m, px, m)."""

    label: str
    height_m: float
    depth_m: float
    focal_px: float
    s: float
    box_size_px: float
    frame_index: int = 0
    recording_id: int | None = None


def check_height(height_m: float) -> float:
    """A calibration person's standing height, in the one range the records accept."""
    return check_height_m(height_m, advice="enter the standing height in metres (e.g. 1.12)")


def check_depth(depth_m: float) -> float:
    z = float(depth_m)
    if not MIN_DEPTH_M <= z <= MAX_DEPTH_M:
        raise InvalidInput(
            "A depth of {z:g} m is outside {min_depth_m:g}-{max_depth_m:g} m; enter the "
            "distance from the camera to the person in metres.",
            z=z, min_depth_m=MIN_DEPTH_M, max_depth_m=MAX_DEPTH_M
        )
    return z


def sample_from_person(person: PersonFrame, height_m: float, depth_m: float, *, label: str = "",
                       frame_index: int = 0, recording_id: int | None = None) -> FocalSample:
    """Eq. 2 solved for f for one detected person at a known depth."""
    from clinic_app.geometry.placement import box_size_px, focal_from_known_depth

    h, z = check_height(height_m), check_depth(depth_m)
    s = float(np.asarray(person.cam, dtype=np.float64)[0])
    alpha = float(box_size_px(np.asarray(person.box_xyxy)))
    if not (s > 0 and alpha > 0):
        raise FittingError("This person's detection has no usable scale; choose another frame.")
    f = float(focal_from_known_depth(z, s, alpha))
    return FocalSample(label, h, z, f, s, alpha, frame_index, recording_id)


def detect_people(video_path: str | os.PathLike[str], frame_index: int,
                  estimator: Any | None = None) -> tuple[np.ndarray, list[PersonFrame]]:
    """The frame (BGR) and the people the estimator finds in it, biggest box first."""
    import cv2

    cap = cv2.VideoCapture(str(video_path))
    try:
        if not cap.isOpened():
            raise RecordingError("{video_path_name} cannot be opened as a video.",
                                 video_path_name=Path(video_path).name)
        cap.set(cv2.CAP_PROP_POS_FRAMES, int(frame_index))
        ok, frame = cap.read()
    finally:
        cap.release()
    if not ok or frame is None:
        raise RecordingError("Frame {frame_index} of {video_path_name} cannot be read.",
                             frame_index=frame_index, video_path_name=Path(video_path).name)
    own = estimator is None
    if estimator is None:
        from clinic_app.pose.factory import create_estimator

        estimator = create_estimator()
    try:
        people = list(estimator.estimate(frame, int(frame_index)))
    finally:
        if own:
            estimator.close()
    from clinic_app.geometry.placement import box_size_px

    people.sort(key=lambda p: -float(box_size_px(np.asarray(p.box_xyxy))))
    return frame, people


def fit_samples(samples: Sequence[FocalSample], *, loss: str = "weighted"):
    """The paper's RANSAC fit over the samples (geometry.focal_fit.FocalFit)."""
    from clinic_app.geometry.focal_fit import fit_focal_line

    if len(samples) < 2 or len({round(s.height_m, 3) for s in samples}) < 2:
        raise FittingError(
            "The focal model needs samples of at least two people of different heights "
            "(e.g. a child and a therapist)."
        )
    return fit_focal_line(
        np.array([s.height_m for s in samples]),
        np.array([s.focal_px for s in samples]),
        np.array([s.depth_m for s in samples]),
        loss=loss,  # type: ignore[arg-type]
    )


def save_fit(db: Any, fit: Any, name: str, *, camera_id: int | None = None,
             activate: bool = True) -> FocalModel:
    """Store the fitted line as a focal model (active for new runs when `activate`)."""
    from clinic_app.services import records

    name = name.strip()
    if not name:
        raise InvalidInput("Give the focal model a name, e.g. the camera and the date.")
    return records.save_focal_model(db, fit.to_focal_model(name, camera_id=camera_id), activate=activate)


# --- intrinsics -------------------------------------------------------------------------------


@dataclass(frozen=True)
class IntrinsicsResult:
    intrinsics: CameraIntrinsics
    distortion: tuple[float, ...]
    rms_px: float
    images_used: int


def intrinsics_by_hand(fx: float, fy: float, cx: float, cy: float, width: int, height: int) -> CameraIntrinsics:
    """Typed-in intrinsics (px), checked to be a plausible pinhole camera."""
    if width <= 0 or height <= 0:
        raise InvalidInput("Enter the image width and height in pixels.")
    if not (fx > 0 and fy > 0):
        raise InvalidInput("The focal lengths fx and fy must be positive numbers of pixels.")
    if not (0 <= cx <= width and 0 <= cy <= height):
        raise InvalidInput("The principal point (cx, cy) must lie inside the image.")
    return CameraIntrinsics(float(fx), float(fy), float(cx), float(cy), int(width), int(height))


def checkerboard_intrinsics(images: Sequence[str | os.PathLike[str] | np.ndarray],
                            inner_corners: tuple[int, int] = (9, 6),
                            square_m: float = 0.025) -> IntrinsicsResult:
    """OpenCV calibrateCamera on photos of a checkerboard with `inner_corners` (cols, rows)."""
    import cv2

    cols, rows = inner_corners
    if cols < 2 or rows < 2 or square_m <= 0:
        raise InvalidInput("Enter the checkerboard's inner corners (at least 2 x 2) and square size.")
    board = np.zeros((rows * cols, 3), np.float32)
    board[:, :2] = np.mgrid[0:cols, 0:rows].T.reshape(-1, 2) * square_m
    obj_pts, img_pts = [], []
    size: tuple[int, int] | None = None
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3)
    for item in images:
        img = item if isinstance(item, np.ndarray) else cv2.imread(str(item))
        if img is None:
            raise RecordingError("The image {item} cannot be read.", item=item)
        gray = img if img.ndim == 2 else cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)
        if size is not None and gray.shape[::-1] != size:
            raise InvalidInput("All checkerboard photos must have the same size (same camera, same setting).")
        size = (int(gray.shape[1]), int(gray.shape[0]))
        found, corners = cv2.findChessboardCorners(gray, (cols, rows))
        if not found:
            continue
        corners = cv2.cornerSubPix(gray, corners, (5, 5), (-1, -1), criteria)
        obj_pts.append(board)
        img_pts.append(corners)
    if len(obj_pts) < 3 or size is None:
        raise FittingError(
            "The checkerboard was found in {obj_pts} of {images} photos; at least 3 are "
            "needed. Check the inner corner count ({cols} x {rows}) and that the whole board "
            "is in view.",
            obj_pts=len(obj_pts), images=len(images), cols=cols, rows=rows
        )
    rms, k, dist, _r, _t = cv2.calibrateCamera(obj_pts, img_pts, size, None, None)
    w, h = size
    intr = CameraIntrinsics(float(k[0, 0]), float(k[1, 1]), float(k[0, 2]), float(k[1, 2]), int(w), int(h))
    return IntrinsicsResult(intr, tuple(float(x) for x in np.ravel(dist)), float(rms), len(obj_pts))
