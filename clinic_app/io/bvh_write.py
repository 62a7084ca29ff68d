"""A person's 3D joints as a BVH file (Blender, MotionBuilder, animation and mocap tools).

BVH stores a skeleton (a joint tree with constant bone offsets) and per frame the root's
position and every joint's rotation, so positions have to become rotations. The skeleton is the
common joint set (geometry.conventions.COMMON_JOINTS: pelvis, neck, head, shoulders, elbows,
wrists, hips, knees, ankles), whatever convention the run used, so every backend exports the
same tree. Bone lengths are each bone's median length over the frames; the rest pose is a
T-pose, Y up, facing +Z (towards the camera), the person's left on +X, as BVH tools expect.

Each frame: a joint with one child is turned by the smallest rotation that brings its bone from
the parent's orientation to the measured direction (so the bone's direction is exact and the
twist follows the parent); a joint with several children (pelvis: neck and hips; neck: head and
shoulders) takes the rotation that best fits all its bones (Kabsch). End joints carry zero
rotations. Units are centimetres, the usual BVH unit; frames where the person was not
reconstructed are filled by linear interpolation between the nearest reconstructed frames (BVH
has no missing values), and the caller is told how many.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.geometry.conventions import COMMON_JOINTS
from clinic_app.geometry.rotations import kabsch_rotations, min_rotations

#: Parent of each common joint (-1: the root, the pelvis).
COMMON_PARENTS: tuple[int, ...] = (-1, 0, 1, 1, 1, 3, 4, 5, 6, 0, 0, 9, 10, 11, 12)
#: Rest-pose direction of each joint's bone (from its parent): T-pose, Y up, left = +X.
_REST_DIRECTIONS: dict[str, tuple[float, float, float]] = {
    "pelvis": (0, 0, 0), "neck": (0, 1, 0), "head": (0, 1, 0),
    "left_shoulder": (1, 0, 0), "right_shoulder": (-1, 0, 0),
    "left_elbow": (1, 0, 0), "right_elbow": (-1, 0, 0),
    "left_wrist": (1, 0, 0), "right_wrist": (-1, 0, 0),
    "left_hip": (1, 0, 0), "right_hip": (-1, 0, 0),
    "left_knee": (0, -1, 0), "right_knee": (0, -1, 0),
    "left_ankle": (0, -1, 0), "right_ankle": (0, -1, 0),
}  # fmt: skip
#: Centimetres per metre: BVH files are written in centimetres.
CM_PER_M = 100.0
_ORDER = "ZXY"  # rotation channels, as the CMU and most BVH files write them


def _children(parents: tuple[int, ...]) -> list[list[int]]:
    kids: list[list[int]] = [[] for _ in parents]
    for j, p in enumerate(parents):
        if p >= 0:
            kids[p].append(j)
    return kids


def _fill_gaps(points: np.ndarray) -> tuple[np.ndarray, int]:
    """Linear interpolation over frames where a joint is NaN; (filled, frames touched)."""
    out = points.copy()
    touched = ~np.isfinite(points).all(axis=(1, 2))
    frames = np.arange(points.shape[0])
    for j in range(points.shape[1]):
        ok = np.isfinite(points[:, j]).all(axis=1)
        if not ok.any():
            raise InvalidInput("The person's {common_joints} was never reconstructed, so no "
                               "BVH skeleton can be built.",
                               common_joints=COMMON_JOINTS[j].replace('_', ' '))
        for k in range(3):
            out[:, j, k] = np.interp(frames, frames[ok], points[ok, j, k])
    return out, int(touched.sum())


def bvh_rotations(points_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(offsets (J, 3) m, global rotations (F, J, 3, 3), local rotations (F, J, 3, 3)) of the
    common skeleton for (F, 15, 3) gap-free points, Y up."""
    parents = COMMON_PARENTS
    kids = _children(parents)
    n = points_m.shape[0]
    rest_dir = np.array([_REST_DIRECTIONS[name] for name in COMMON_JOINTS], dtype=np.float64)
    bones = points_m - points_m[:, [max(p, 0) for p in parents]]
    lengths = np.nanmedian(np.linalg.norm(bones, axis=2), axis=0)
    offsets = rest_dir * lengths[:, None]
    glob = np.tile(np.eye(3), (n, len(parents), 1, 1))
    for j in range(len(parents)):
        c = kids[j]
        if len(c) > 1:
            glob[:, j] = kabsch_rotations(offsets[c], bones[:, c])
        elif len(c) == 1:
            base = glob[:, parents[j]] if parents[j] >= 0 else np.tile(np.eye(3), (n, 1, 1))
            want = bones[:, c[0]] / np.maximum(np.linalg.norm(bones[:, c[0]], axis=1,
                                                              keepdims=True), 1e-12)
            have = np.einsum("fij,j->fi", base, rest_dir[c[0]])
            glob[:, j] = min_rotations(have, want) @ base
        else:  # an end joint: no bone of its own to turn
            glob[:, j] = glob[:, parents[j]]
    local = glob.copy()
    for j, p in enumerate(parents):
        if p >= 0:
            local[:, j] = np.swapaxes(glob[:, p], 1, 2) @ glob[:, j]
    return offsets, glob, local


def write_bvh(path: str | os.PathLike[str], points_m: np.ndarray, fps: float) -> tuple[Path, int]:
    """Write (F, 15, 3) common-set points (metres, Y up; NaN where missing) as BVH in cm.

    Returns (path, frames filled by interpolation). Written whole or not at all (io.atomic).
    """
    from scipy.spatial.transform import Rotation

    from clinic_app.io.atomic import atomic_write

    pts = np.asarray(points_m, dtype=np.float64)
    if pts.ndim != 3 or pts.shape[1:] != (len(COMMON_JOINTS), 3) or pts.shape[0] == 0:
        raise InvalidInput("A BVH needs (frames, {common_joints} joints, 3) points; got "
                           "{shape}.",
                           common_joints=len(COMMON_JOINTS), shape=pts.shape)
    if not fps > 0:
        raise InvalidInput("A BVH needs a positive frame rate.")
    pts, filled = _fill_gaps(pts)
    offsets, _, local = bvh_rotations(pts)
    n, nj = pts.shape[:2]
    euler = Rotation.from_matrix(local.reshape(-1, 3, 3)).as_euler(_ORDER, degrees=True)
    euler = euler.reshape(n, nj, 3)
    kids = _children(COMMON_PARENTS)
    lines = ["HIERARCHY"]

    def emit(j: int, depth: int) -> None:
        pad = "  " * depth
        head = "ROOT" if COMMON_PARENTS[j] < 0 else "JOINT"
        off = offsets[j] * CM_PER_M
        lines.append(f"{pad}{head} {COMMON_JOINTS[j]}")
        lines.append(f"{pad}{{")
        lines.append(f"{pad}  OFFSET {off[0]:.4f} {off[1]:.4f} {off[2]:.4f}")
        rot = " ".join(f"{axis}rotation" for axis in _ORDER)
        lines.append(f"{pad}  CHANNELS 6 Xposition Yposition Zposition {rot}" if head == "ROOT"
                     else f"{pad}  CHANNELS 3 {rot}")
        for c in kids[j]:
            emit(c, depth + 1)
        if not kids[j]:
            lines.extend([f"{pad}  End Site", f"{pad}  {{",
                          f"{pad}    OFFSET 0.0000 0.0000 0.0000", f"{pad}  }}"])
        lines.append(f"{pad}}}")

    emit(0, 0)
    order: list[int] = []

    def walk(j: int) -> None:  # the channels' order is the hierarchy's depth-first order
        order.append(j)
        for c in kids[j]:
            walk(c)

    walk(0)
    lines += ["MOTION", f"Frames: {n}", f"Frame Time: {1.0 / fps:.7f}"]
    root = pts[:, 0] * CM_PER_M
    target = Path(path)
    with atomic_write(target, "w", newline="\n") as fh:
        fh.write("\n".join(lines) + "\n")
        for f in range(n):
            values = [*root[f], *(v for j in order for v in euler[f, j])]
            fh.write(" ".join(f"{v:.5f}" for v in values) + "\n")
    return target, filled
