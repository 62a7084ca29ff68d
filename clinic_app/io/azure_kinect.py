"""Azure Kinect Body Tracking JSON (the SDK's offline_processor output) as a reference.

Layout: {"k4abt_sdk_version", "joint_names": [32 names], "frames": [{"frame_id",
"timestamp_usec", "num_bodies", "bodies": [{"body_id", "joint_positions": [[x, y, z] x 32],
"joint_orientations": [[w, x, y, z] x 32]}]}]}. Positions are millimetres in the depth camera's
frame, which is OpenCV's (x right, y down, z forward); they are returned in metres.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.geometry.joint_sets import AZURE_KINECT32


@dataclass(frozen=True)
class AzureKinectRecording:
    """bodies: body id -> (F, 32, 3) metres (NaN where that body is absent), one row per frame."""

    frame_ids: np.ndarray  # (F,)
    times_s: np.ndarray  # (F,) from the first frame's time stamp
    bodies: dict[int, np.ndarray]

    @property
    def fps(self) -> float:
        dt = np.diff(self.times_s)
        return float(1.0 / np.median(dt)) if dt.size and np.median(dt) > 0 else 30.0

    def main_body(self) -> np.ndarray:
        """The body seen in the most frames (the tracked patient or therapist)."""
        if not self.bodies:
            raise InvalidInput("The Azure Kinect recording holds no body.")
        return max(self.bodies.values(), key=lambda b: int(np.isfinite(b[:, 0, 0]).sum()))


def read_azure_kinect_json(path: str | os.PathLike[str]) -> AzureKinectRecording:
    """Read the offline processor's JSON, or InvalidInput naming the line or frame at fault."""
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except OSError as exc:
        raise InvalidInput("The Azure Kinect file {p} cannot be read: {strerror}.",
                           p=p, strerror=exc.strerror) from exc
    except json.JSONDecodeError as exc:
        raise InvalidInput(
            "{p_name} is not complete JSON (line {lineno}, column {colno}: {msg}); it may be "
            "cut short: export it again.",
            p_name=p.name, lineno=exc.lineno, colno=exc.colno, msg=exc.msg
        ) from exc
    if not isinstance(data, dict) or not isinstance(data.get("frames"), list):
        raise InvalidInput("{p_name} is not Azure Kinect Body Tracking JSON (no 'frames' list).",
                           p_name=p.name)
    names = data.get("joint_names")
    if names is not None and [str(n).lower() for n in names] != list(AZURE_KINECT32):
        raise InvalidInput("{p_name}: its joint names are not the 32 of Azure Kinect Body "
                           "Tracking.", p_name=p.name)  # fmt: skip
    frames = data["frames"]
    if not frames:
        raise InvalidInput("{p_name} holds no frames.", p_name=p.name)
    ids, times = np.zeros(len(frames), np.int64), np.zeros(len(frames))
    per_body: dict[int, list[tuple[int, np.ndarray]]] = {}
    for k, frame in enumerate(frames):
        try:
            ids[k] = int(frame["frame_id"])
            times[k] = float(frame["timestamp_usec"]) * 1e-6
            for body in frame.get("bodies", []):
                pos = np.asarray(body["joint_positions"], dtype=np.float64)
                if pos.shape != (32, 3):
                    raise ValueError(f"{pos.shape[0] if pos.ndim else 0} joints")
                per_body.setdefault(int(body["body_id"]), []).append((k, pos / 1000.0))
        except (KeyError, TypeError, ValueError) as exc:
            raise InvalidInput(
                "{p_name}, frame {k}: a body lacks its id or 32 joint positions ({exc}).",
                p_name=p.name, k=k, exc=exc
            ) from exc
    bodies = {}
    for body_id, rows in per_body.items():
        arr = np.full((len(frames), 32, 3), np.nan)
        for k, pos in rows:
            arr[k] = pos
        bodies[body_id] = arr
    return AzureKinectRecording(ids, times - times[0], bodies)
