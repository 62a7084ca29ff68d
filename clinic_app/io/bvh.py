"""BVH motion capture files: the joint hierarchy, the motion channels, forward kinematics.

Used as real human motion for the placement benchmark (the CMU clip in ../shared/data) and to
import mocap references. Positions come out in file units times `metres_per_unit` (CMU's BVH
export uses 0.056444 m per unit), in the file's own axes (BVH is Y up).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from clinic_app.domain.errors import RecordingError

#: Metres per BVH unit in the CMU mocap database's BVH conversion.
CMU_METRES_PER_UNIT = 0.056444

_AXES = {"Xrotation": "X", "Yrotation": "Y", "Zrotation": "Z"}
_POS = {"Xposition": 0, "Yposition": 1, "Zposition": 2}


@dataclass(frozen=True)
class BvhMotion:
    """A parsed BVH file. Joints in file order; end sites are kept apart (no channels)."""

    joint_names: tuple[str, ...]
    parents: tuple[int, ...]  # -1 for the root
    offsets: np.ndarray  # (J, 3) file units
    channels: tuple[tuple[str, ...], ...]  # per joint, in file order
    end_site_parents: tuple[int, ...]
    end_site_offsets: np.ndarray  # (E, 3) file units
    frame_time_s: float
    motion: np.ndarray  # (F, C) degrees / file units, C = total channels

    @property
    def frame_count(self) -> int:
        return int(self.motion.shape[0])

    @property
    def fps(self) -> float:
        return 1.0 / self.frame_time_s if self.frame_time_s > 0 else 0.0

    def end_site_name(self, k: int) -> str:
        return f"{self.joint_names[self.end_site_parents[k]]}_end"

    def forward_kinematics(
        self,
        metres_per_unit: float = 1.0,
        *,
        frames: slice | np.ndarray | None = None,
        include_end_sites: bool = False,
        rest_pose: bool = False,
    ) -> np.ndarray:
        """World positions (F, J[+E], 3) in metres (file units * metres_per_unit).

        Each joint: p = p_parent + R_parent @ offset; R = R_parent @ R_local, with R_local the
        product of the joint's rotation channels in file order (intrinsic rotations, degrees).
        `rest_pose` ignores the motion (all channels zero): one frame.
        """
        from scipy.spatial.transform import Rotation

        motion = self.motion if frames is None else self.motion[frames]
        if rest_pose:
            motion = np.zeros((1, self.motion.shape[1]))
        n_frames, n_joints = motion.shape[0], len(self.joint_names)
        pos = np.zeros((n_frames, n_joints, 3))
        rot = np.zeros((n_frames, n_joints, 3, 3))
        col = 0
        for j, chans in enumerate(self.channels):
            values = motion[:, col : col + len(chans)]
            col += len(chans)
            local_t = self.offsets[j][None].repeat(n_frames, 0).astype(np.float64)
            seq, angles = "", []
            for k, c in enumerate(chans):
                if c in _POS:
                    local_t[:, _POS[c]] += values[:, k] if self.parents[j] < 0 else 0.0
                elif c in _AXES:
                    seq += _AXES[c]
                    angles.append(values[:, k])
            local_r = (
                Rotation.from_euler(seq, np.stack(angles, -1), degrees=True).as_matrix()
                if seq
                else np.broadcast_to(np.eye(3), (n_frames, 3, 3))
            )
            p = self.parents[j]
            if p < 0:
                pos[:, j], rot[:, j] = local_t, local_r
            else:
                pos[:, j] = pos[:, p] + np.einsum("fij,fj->fi", rot[:, p], local_t)
                rot[:, j] = rot[:, p] @ local_r
        if include_end_sites and self.end_site_parents:
            ends = [
                pos[:, p] + rot[:, p] @ off
                for p, off in zip(self.end_site_parents, self.end_site_offsets, strict=True)
            ]
            pos = np.concatenate([pos, np.stack(ends, 1)], 1)
        return pos * metres_per_unit


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def read_bvh(path: str | os.PathLike[str]) -> BvhMotion:
    """Parse a BVH file; RecordingError with one sentence when it is not a readable BVH."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise RecordingError("The motion file {p} cannot be read: {strerror}.",
                             p=p, strerror=exc.strerror) from exc
    tokens_by_line = [line.split() for line in text.splitlines()]
    if not tokens_by_line or not tokens_by_line[0] or tokens_by_line[0][0] != "HIERARCHY":
        raise RecordingError("{p_name} is not a BVH file (it does not start with HIERARCHY).",
                             p_name=p.name)
    names: list[str] = []
    parents: list[int] = []
    offsets: list[list[float]] = []
    channels: list[tuple[str, ...]] = []
    end_parents: list[int] = []
    end_offsets: list[list[float]] = []
    stack: list[int] = []
    in_end = False
    line_no = 1
    try:
        while line_no < len(tokens_by_line):
            tok = tokens_by_line[line_no]
            line_no += 1
            if not tok:
                continue
            head = tok[0]
            if head in ("ROOT", "JOINT"):
                names.append(" ".join(tok[1:]))
                parents.append(stack[-1] if stack else -1)
                offsets.append([0.0, 0.0, 0.0])
                channels.append(())
            elif head == "End":
                in_end = True
                end_parents.append(stack[-1])
                end_offsets.append([0.0, 0.0, 0.0])
            elif head == "{":
                stack.append(-2 if in_end else len(names) - 1)
            elif head == "}":
                if stack.pop() == -2:
                    in_end = False
            elif head == "OFFSET":
                values = [float(v) for v in tok[1:4]]
                (end_offsets if in_end else offsets)[-1] = values
            elif head == "CHANNELS":
                count = int(tok[1])
                channels[-1] = tuple(tok[2 : 2 + count])
            elif head == "MOTION":
                break
        n_frames = int(tokens_by_line[line_no][1])
        frame_time = float(tokens_by_line[line_no + 1][2])
        numbered = [(k + 1, r) for k, r in enumerate(tokens_by_line[line_no + 2 :],
                                                     start=line_no + 2) if r]
    except (IndexError, ValueError) as exc:
        raise RecordingError(
            "{p_name} is not a valid BVH file: line {line_no} cannot be read.",
            p_name=p.name, line_no=line_no, details=str(exc)
        ) from exc
    n_channels = sum(len(c) for c in channels)
    if not names or n_channels == 0:
        raise RecordingError("{p_name} has no joints with motion channels.", p_name=p.name)
    for frame, (number, row) in enumerate(numbered[:n_frames]):
        if len(row) != n_channels:
            raise RecordingError(
                "{p_name}, line {number} (frame {frame}): {row} values where the hierarchy "
                "declares {n_channels} channels; the file is damaged or cut short.",
                p_name=p.name, number=number, frame=frame, row=len(row), n_channels=n_channels
            )
    try:
        motion = np.array([r for _, r in numbered], dtype=np.float64).reshape(-1, n_channels)
    except ValueError as exc:
        bad = next((n for n, r in numbered if not all(_is_number(v) for v in r)), None)
        if bad is not None:
            raise RecordingError("{p_name}, line {bad}: a motion value is not a number.",
                                 p_name=p.name, bad=bad, details=str(exc)) from exc
        raise RecordingError("{p_name} has motion rows of unequal length.", p_name=p.name,
                             details=str(exc)
        ) from exc
    if motion.shape[0] < n_frames:
        raise RecordingError(
            "{p_name} is truncated: it declares {n_frames} frames but holds {shape} (last line "
            "{value}); export it again.",
            p_name=p.name, n_frames=n_frames, shape=motion.shape[0], value=numbered[-1][0] if numbered else line_no + 2
        )
    return BvhMotion(
        joint_names=tuple(names),
        parents=tuple(parents),
        offsets=np.array(offsets),
        channels=tuple(channels),
        end_site_parents=tuple(end_parents),
        end_site_offsets=np.array(end_offsets).reshape(-1, 3),
        frame_time_s=frame_time,
        motion=motion[:n_frames],
    )
