"""What one frame says about who a tracked person is: suit colour, size at the floor, posture.

Three kinds of evidence, gathered per frame and judged over the whole track (pose.roles):

- **suit**: the share of the torso's pixels inside the clinic's suit colour (OpenCV HSV). One
  blue pixel in ten is a shadow or a logo; a suit fills most of the torso, frame after frame.
- **size at a common floor**: the person's upright size in the image (the trunk, hip centre to
  shoulder centre, px: it stays upright whether a person stands, sits or kneels, where the box
  of a seated adult is as short as a standing child's; the head is often cut by the frame's
  top or turned away) divided by how far down the image their
  floor contact is (the lowest confident foot, knee or hip, px from the top). On a floor seen
  from above, a nearer person is both larger and lower in the image by the same 1/Z, so the
  ratio compares people at different distances, as if they stood side by side. A person cut
  by the frame's bottom edge gets the edge as their floor, and pose.roles uses only the frames
  whose feet are seen.
- **posture** from the 3D skeleton, not the box: the thigh's angle to the vertical (about 0
  standing, about 90 degrees sitting or squatting) and the shank's (near horizontal when
  kneeling).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from clinic_app.domain.skeleton import PersonFrame
from clinic_app.geometry.conventions import get_convention

#: Posture codes stored in the evidence (small ints keep the resume state compact).
STANDING, SITTING, KNEELING, UNKNOWN_POSTURE = 0, 1, 2, 3
POSTURE_NAMES = {STANDING: "standing", SITTING: "sitting", KNEELING: "kneeling",
                 UNKNOWN_POSTURE: "unknown"}
_CONF_MIN = 0.5  # a 2D joint this confident is taken as seen
_SIT_THIGH_DEG = 55.0  # thigh further from vertical than this: sitting (or squatting)
_KNEEL_SHANK_DEG = 55.0  # upright thigh, shank further from vertical than this: kneeling


def _index(convention: str, name: str) -> int | None:
    conv = get_convention(convention)
    return conv.index(name) if conv.has(name) else None


@dataclass(frozen=True)
class _Joints:
    nose: int | None
    shoulders: tuple[int | None, int | None]
    hips: tuple[int | None, int | None]
    knees: tuple[int | None, int | None]
    ankles: tuple[int | None, int | None]
    heels: tuple[int | None, int | None]


_CACHE: dict[str, _Joints] = {}


def _joints(convention: str) -> _Joints:
    if convention not in _CACHE:
        def pair(part: str) -> tuple[int | None, int | None]:
            return _index(convention, f"left_{part}"), _index(convention, f"right_{part}")

        _CACHE[convention] = _Joints(_index(convention, "nose"), pair("shoulder"), pair("hip"),
                                     pair("knee"), pair("ankle"), pair("heel"))
    return _CACHE[convention]


def _angle_to_vertical_deg(v: np.ndarray) -> float:
    n = float(np.linalg.norm(v))
    if not n > 0:
        return float("nan")
    return math.degrees(math.acos(min(1.0, abs(float(v[1])) / n)))  # y is the vertical


def posture(person: PersonFrame) -> int:
    """STANDING, SITTING, KNEELING or UNKNOWN_POSTURE from the root-relative 3D joints."""
    j = _joints(person.convention)
    body = np.asarray(person.joints_3d, dtype=np.float64)
    thighs, shanks = [], []
    for hip, knee, ankle in zip(j.hips, j.knees, j.ankles, strict=True):
        if hip is None or knee is None or ankle is None:
            continue
        thighs.append(_angle_to_vertical_deg(body[knee] - body[hip]))
        shanks.append(_angle_to_vertical_deg(body[ankle] - body[knee]))
    thigh, shank = np.array(thighs), np.array(shanks)
    if not thigh.size or not np.isfinite(thigh).all() or not np.isfinite(shank).all():
        return UNKNOWN_POSTURE
    if float(thigh.mean()) > _SIT_THIGH_DEG:
        return SITTING
    if float(shank.mean()) > _KNEEL_SHANK_DEG:
        return KNEELING
    return STANDING


def size_at_floor(person: PersonFrame, frame_height_px: int) -> tuple[float, float, bool] | None:
    """(upright size px, floor contact row px, feet seen) of one person, None if unreadable.

    Upright size: hip centre to shoulder centre in the image (px); floor: the lowest confident heel,
    ankle, knee or hip (px from the top), the frame's bottom edge where none is seen below
    the hips.
    """
    j = _joints(person.convention)
    kp = np.asarray(person.keypoints_2d, dtype=np.float64)
    conf = np.asarray(person.confidences, dtype=np.float64)

    def seen(i: int | None) -> bool:
        return i is not None and i < len(conf) and conf[i] >= _CONF_MIN and bool(
            np.isfinite(kp[i]).all())

    hips = [int(i) for i in j.hips if i is not None and seen(i)]
    shoulders = [int(i) for i in j.shoulders if i is not None and seen(i)]
    if not hips or not shoulders:
        return None
    hip = kp[hips].mean(axis=0)
    upright = float(np.linalg.norm(kp[shoulders].mean(axis=0) - hip))
    feet = [int(i) for i in (*j.heels, *j.ankles) if i is not None and seen(i)]
    lower = [int(i) for i in (*feet, *j.knees) if i is not None and seen(i)]
    floor = max(float(kp[i][1]) for i in lower) if lower else float(frame_height_px)
    floor = min(max(floor, float(hip[1])), float(frame_height_px))
    if not upright > 0 or not floor > 0:
        return None
    return upright, floor, bool(feet)


def skeleton_quality(person: PersonFrame) -> tuple[float, float]:
    """(pose flag 0..1, mean joint confidence 0..1): how sure the landmark model is that this
    skeleton is a person and where its joints are."""
    conf = np.asarray(person.confidences, dtype=np.float64)
    mean = float(np.mean(conf)) if conf.size and np.isfinite(conf).all() else 0.0
    flag = float(person.score)
    return (flag if math.isfinite(flag) else 0.0), mean


def suit_share(hsv_pixels: np.ndarray, low: tuple[int, int, int],
               high: tuple[int, int, int]) -> float:
    """Share of HSV pixels (n, 3) inside [low, high], bounds included (as cv2.inRange)."""
    if hsv_pixels.size == 0:
        return 0.0
    lo = np.asarray(low, np.int32)
    hi = np.asarray(high, np.int32)
    px = hsv_pixels.astype(np.int32)
    return float(np.all((px >= lo) & (px <= hi), axis=1).mean())
