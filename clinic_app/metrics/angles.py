"""Joint angles (degrees) from placed 3D joints, relative to the person's own trunk.

The trunk frame is built per frame from the shoulders and hips, so angles do not depend on where
the person stands or which way the camera looks (the camera frame is x right, y down, z forward):

    up      = unit(mid_shoulder - mid_hip)
    right   = unit(right_shoulder - left_shoulder), made orthogonal to up
    forward = up x right                     (towards where the chest faces)

Definitions (ISB-like planes, Wu et al. 2005, simplified for skeleton joints without markers):

- shoulder flexion: the upper arm (shoulder -> elbow) projected onto the sagittal plane
  (up, forward), angle from hanging down (-up), positive forwards: 0 at rest, 90 arm pointing
  forward, 180 overhead; negative is extension (read in [-90, 270), so no jump overhead). NaN where the arm lies within 30 degrees of the
  frontal axis (the projection is too short to give a direction).
- shoulder abduction: the same in the frontal plane (up, outward), positive away from the body.
- hip flexion: the thigh (hip -> knee) in the sagittal plane, from -up, positive forwards.
- elbow and knee flexion: 180 minus the inner angle at the joint; 0 is straight.
"""

from __future__ import annotations

import numpy as np

from clinic_app.metrics.joints import JointIndex

#: Angle series computed per person, each per side.
ANGLE_NAMES = ("shoulder_flexion", "shoulder_abduction", "elbow_flexion", "hip_flexion",
               "knee_flexion")
SIDES = ("left", "right")

#: Projections shorter than sin(30 deg) of the segment give no planar angle.
_MIN_PROJECTED_FRACTION = 0.5
#: Planar angles read in [-90, 270): an arm past overhead (hyperabduction, 190 degrees) must
#: not jump to -170 and fake a 360 degree range; nobody reaches -90 of extension.
WRAP_BELOW_DEG = -90.0


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return v / np.where(n > 1e-9, n, np.nan)


def trunk_frame(joints: np.ndarray, idx: JointIndex) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-frame unit vectors (up, right, forward), each (N, 3), in camera coordinates."""
    ls, rs = joints[:, idx["left_shoulder"]], joints[:, idx["right_shoulder"]]
    lh, rh = joints[:, idx["left_hip"]], joints[:, idx["right_hip"]]
    up = _unit((ls + rs) / 2 - (lh + rh) / 2)
    across = rs - ls
    right = _unit(across - np.sum(across * up, axis=-1, keepdims=True) * up)
    forward = np.cross(up, right)
    return up, right, forward


def _planar_angle(seg: np.ndarray, down: np.ndarray, towards: np.ndarray) -> np.ndarray:
    """Angle (deg) of `seg` in the plane (down, towards), from `down`, positive to `towards`."""
    a = np.sum(seg * down, axis=-1)
    b = np.sum(seg * towards, axis=-1)
    length = np.linalg.norm(seg, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        ok = np.hypot(a, b) >= _MIN_PROJECTED_FRACTION * length
    out = np.degrees(np.arctan2(b, a))
    out = np.where(out < WRAP_BELOW_DEG, out + 360.0, out)
    return np.where(ok, out, np.nan)


def _inner_flexion(a: np.ndarray, joint: np.ndarray, c: np.ndarray) -> np.ndarray:
    u, w = _unit(a - joint), _unit(c - joint)
    cos = np.clip(np.sum(u * w, axis=-1), -1.0, 1.0)
    return 180.0 - np.degrees(np.arccos(cos))


def joint_angles(joints: np.ndarray, idx: JointIndex) -> dict[str, np.ndarray]:
    """All angles of ANGLE_NAMES x SIDES as "<side>_<angle>" -> (N,) degrees (NaN: undefined).

    joints: (N, J, 3) metres, camera frame; frames with NaN joints give NaN angles.
    """
    joints = np.asarray(joints, dtype=np.float64)
    up, right, forward = trunk_frame(joints, idx)
    down = -up
    out: dict[str, np.ndarray] = {}
    for side in SIDES:
        outward = right if side == "right" else -right
        sh, el, wr = (joints[:, idx[f"{side}_{j}"]] for j in ("shoulder", "elbow", "wrist"))
        hip, kn, an = (joints[:, idx[f"{side}_{j}"]] for j in ("hip", "knee", "ankle"))
        arm, thigh = el - sh, kn - hip
        out[f"{side}_shoulder_flexion"] = _planar_angle(arm, down, forward)
        out[f"{side}_shoulder_abduction"] = _planar_angle(arm, down, outward)
        out[f"{side}_elbow_flexion"] = _inner_flexion(sh, el, wr)
        out[f"{side}_hip_flexion"] = _planar_angle(thigh, down, forward)
        out[f"{side}_knee_flexion"] = _inner_flexion(hip, kn, an)
    return out
