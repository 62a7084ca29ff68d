"""Rotated square regions of interest: from a detection or from last frame's landmarks.

A region is (cx, cy, size, rotation) in pixels of the full frame and radians. BlazePose aligns
each person upright in the crop: the vector from the hip centre (keypoint 0) to the point on
the circle around the whole body (keypoint 1) is turned to point straight up (target angle 90
degrees), the square side is twice that radius, enlarged by 1.25 (mediapipe 0.10.14's
pose_detection_to_roi and pose_landmarks_to_roi graphs: AlignmentPointsRectsCalculator with
start 0, end 1, target 90 degrees; RectTransformationCalculator scale 1.25, square_long).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

ROI_SCALE = 1.25
TARGET_ANGLE = math.pi / 2


@dataclass(frozen=True)
class Region:
    """A rotated square in frame pixels; rotation in radians, counter-clockwise as drawn."""

    cx: float
    cy: float
    size: float
    rotation: float

    def to_dict(self) -> dict[str, float]:
        return {k: float(v) for k, v in asdict(self).items()}

    @classmethod
    def from_dict(cls, data: dict[str, float]) -> Region:
        return cls(float(data["cx"]), float(data["cy"]), float(data["size"]), float(data["rotation"]))

    def aabb(self) -> np.ndarray:
        """(4,) xyxy of the square's axis-aligned bounding box (rotation included)."""
        half = 0.5 * self.size * (abs(math.cos(self.rotation)) + abs(math.sin(self.rotation)))
        return np.array([self.cx - half, self.cy - half, self.cx + half, self.cy + half])


def normalize_radians(angle: float) -> float:
    return angle - 2 * math.pi * math.floor((angle + math.pi) / (2 * math.pi))


def region_from_keypoints(
    centre_xy: np.ndarray, scale_xy: np.ndarray, scale: float = ROI_SCALE
) -> Region:
    """The upright-aligned square around a body from its centre and circle point (px)."""
    x0, y0 = float(centre_xy[0]), float(centre_xy[1])
    x1, y1 = float(scale_xy[0]), float(scale_xy[1])
    rotation = normalize_radians(TARGET_ANGLE - math.atan2(-(y1 - y0), x1 - x0))
    size = 2.0 * math.hypot(x1 - x0, y1 - y0) * scale
    return Region(x0, y0, size, rotation)


def crop_to_frame_matrix(region: Region, out_size: int) -> np.ndarray:
    """2x3 affine map from crop pixel indices (u, v) of an out_size square to frame pixels.

    Crop pixel u covers [u, u + 1) of the crop, so its centre is at (u + 0.5) / out_size of the
    square: frame point = centre + size * R(rotation) @ ((u, v) + 0.5) / out_size - 0.5).
    mediapipe's landmark projection uses the same rotation, so crop and back-projection
    (crop_points_to_frame) agree. Frame points use OpenCV's convention (pixel centres at
    integers), like the regions themselves.
    """
    c, s = math.cos(region.rotation), math.sin(region.rotation)
    k = region.size / out_size
    shift = 0.5 * k - 0.5 * region.size  # (u + 0.5) * k - size / 2 at u = 0
    return np.array(
        [
            [k * c, -k * s, region.cx + shift * (c - s)],
            [k * s, k * c, region.cy + shift * (s + c)],
        ],
        dtype=np.float64,
    )


def crop(frame: np.ndarray, region: Region, out_size: int, *, replicate: bool) -> np.ndarray:
    """The region resampled to out_size x out_size (uint8 BGR), borders replicated or black."""
    import cv2

    matrix = crop_to_frame_matrix(region, out_size)
    return cv2.warpAffine(
        frame,
        matrix,
        (out_size, out_size),
        flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
        borderMode=cv2.BORDER_REPLICATE if replicate else cv2.BORDER_CONSTANT,
        borderValue=(0, 0, 0),
    )


def crop_points_to_frame(points_norm: np.ndarray, region: Region) -> np.ndarray:
    """(..., 2) points normalised to the crop (0..1) -> frame pixels."""
    c, s = math.cos(region.rotation), math.sin(region.rotation)
    x = points_norm[..., 0] - 0.5
    y = points_norm[..., 1] - 0.5
    return np.stack(
        [region.cx + region.size * (c * x - s * y), region.cy + region.size * (s * x + c * y)],
        axis=-1,
    )


def rotate_xy(points: np.ndarray, angle: float) -> np.ndarray:
    """(..., 3) world landmarks of the upright crop turned back to the frame's orientation."""
    c, s = math.cos(angle), math.sin(angle)
    out = np.array(points, dtype=np.float64, copy=True)
    out[..., 0] = c * points[..., 0] - s * points[..., 1]
    out[..., 1] = s * points[..., 0] + c * points[..., 1]
    return out


def box_iou(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """IoU of xyxy boxes a (N, 4) against b (M, 4) -> (N, M)."""
    a = np.asarray(a, dtype=np.float64).reshape(-1, 4)
    b = np.asarray(b, dtype=np.float64).reshape(-1, 4)
    ix0 = np.maximum(a[:, None, 0], b[None, :, 0])
    iy0 = np.maximum(a[:, None, 1], b[None, :, 1])
    ix1 = np.minimum(a[:, None, 2], b[None, :, 2])
    iy1 = np.minimum(a[:, None, 3], b[None, :, 3])
    inter = np.clip(ix1 - ix0, 0, None) * np.clip(iy1 - iy0, 0, None)
    area_a = (a[:, 2] - a[:, 0]) * (a[:, 3] - a[:, 1])
    area_b = (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
    union = area_a[:, None] + area_b[None, :] - inter
    return np.where(union > 0, inter / np.maximum(union, 1e-12), 0.0)


def enlarged_clear_of(region: Region, factor: float, others: list[Region]) -> Region | None:
    """The region enlarged by up to `factor`, no more than keeps every other person's centre
    (the hips their own regions are centred on) outside it; None where it cannot grow.

    A person who slipped out of their region is looked for in a larger one; grown over a
    neighbour's hips it finds the neighbour instead (MMASD as: the adult's larger region slid
    onto the child beside him and the adult was never followed again).
    """
    half = 0.5 * region.size * factor
    c, s = math.cos(region.rotation), math.sin(region.rotation)
    for other in others:
        dx, dy = other.cx - region.cx, other.cy - region.cy
        # the other's centre in the square's own axes (Chebyshev distance from its centre)
        u, v = c * dx + s * dy, -s * dx + c * dy
        half = min(half, max(abs(u), abs(v)))
    if half <= 0.5 * region.size * 1.05:
        return None
    return Region(region.cx, region.cy, 2.0 * half, region.rotation)
