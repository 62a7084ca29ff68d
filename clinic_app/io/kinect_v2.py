"""Kinect v2 body-tracking CSV (Microsoft LabanotationSuite's KinectReader format).

Each row: the sensor timestamp in 100 ns ticks, then 25 joints x (x, y, z metres in Kinect camera
space, tracking state 0 not tracked / 1 inferred / 2 tracked), joints in the order of
geometry.conventions 'kinect_v2'. Kinect camera space has X to the sensor's left, Y up, Z away
from the sensor; `to_opencv` turns it into clinic_app's camera frame (x right, y down, z
forward), which is a rotation by 180 degrees about z.
"""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from clinic_app.domain.errors import RecordingError

N_JOINTS = 25
TICKS_PER_SECOND = 10_000_000
NOT_TRACKED, INFERRED, TRACKED = 0, 1, 2


@dataclass(frozen=True)
class KinectV2Recording:
    timestamps_s: np.ndarray  # (F,) seconds since the first frame
    joints_m: np.ndarray  # (F, 25, 3) Kinect camera space, metres
    tracking_state: np.ndarray  # (F, 25) int8
    convention: str = "kinect_v2"

    @property
    def frame_count(self) -> int:
        return int(self.timestamps_s.shape[0])

    @property
    def fps(self) -> float:
        """Median frame rate (the sensor drops frames now and then)."""
        if self.frame_count < 2:
            return 0.0
        return float(1.0 / np.median(np.diff(self.timestamps_s)))

    def to_opencv(self, *, tracked_only: bool = False) -> np.ndarray:
        """(F, 25, 3) in the OpenCV camera frame; with tracked_only, non-tracked joints are NaN."""
        out = self.joints_m * np.array([-1.0, -1.0, 1.0])
        if tracked_only:
            out = np.where((self.tracking_state == TRACKED)[..., None], out, np.nan)
        return out


def read_kinect_v2_csv(path: str | os.PathLike[str]) -> KinectV2Recording:
    """Read a KinectReader joints CSV; RecordingError naming the first bad line."""
    p = Path(path)
    try:
        fh = p.open(newline="", encoding="utf-8", errors="replace")
    except OSError as exc:
        raise RecordingError("The Kinect file {p} cannot be read: {strerror}.",
                             p=p, strerror=exc.strerror) from exc
    stamps: list[int] = []
    rows: list[list[float]] = []
    width = 1 + 4 * N_JOINTS
    with fh:
        for line_no, row in enumerate(csv.reader(fh), start=1):
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) == width + 1 and not row[-1].strip():
                row = row[:-1]  # KinectReader ends each line with a comma
            if len(row) != width:
                raise RecordingError(
                    "{p_name} line {line_no} has {row} fields, but a Kinect v2 body frame has "
                    "{width} (a timestamp and 25 joints of x, y, z, state).",
                    p_name=p.name, line_no=line_no, row=len(row), width=width
                )
            try:
                stamps.append(int(row[0]))
                rows.append([float(c) for c in row[1:]])
            except ValueError as exc:
                raise RecordingError(
                    "{p_name} line {line_no} holds text where a number belongs.",
                    p_name=p.name, line_no=line_no, details=str(exc)
                ) from exc
    if not rows:
        raise RecordingError("{p_name} holds no Kinect body frames.", p_name=p.name)
    data = np.array(rows).reshape(-1, N_JOINTS, 4)
    t = np.array(stamps, dtype=np.int64)
    if (np.diff(t) < 0).any():
        raise RecordingError("{p_name} has timestamps that go backwards; it is not one "
                             "recording.", p_name=p.name)
    state = data[..., 3].astype(np.int8)
    if not np.isin(state, (NOT_TRACKED, INFERRED, TRACKED)).all():
        raise RecordingError("{p_name} has tracking states other than 0, 1 and 2.", p_name=p.name)
    return KinectV2Recording(
        timestamps_s=(t - t[0]) / TICKS_PER_SECOND,
        joints_m=data[..., :3].copy(),
        tracking_state=state,
    )
