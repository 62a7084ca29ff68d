"""Reading what a recording file is, before anything about it is stored.

OpenCV is imported inside the functions (it is heavy, and `clinic-app --help` must not load it).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from clinic_app.domain.errors import RecordingError
from clinic_app.domain.sessions import VideoInfo


def sha256_of(path: str | os.PathLike[str], chunk_bytes: int = 1 << 20) -> str:
    """The file's sha256 hex digest (recognises the same recording imported twice)."""
    digest = hashlib.sha256()
    try:
        with open(path, "rb") as fh:
            while block := fh.read(chunk_bytes):
                digest.update(block)
    except OSError as exc:
        raise RecordingError(f"The recording {path} cannot be read: {exc.strerror}.") from exc
    return digest.hexdigest()


def probe_video(path: str | os.PathLike[str]) -> VideoInfo:
    """Frame rate, frame count and size of a video file, or RecordingError with one sentence.

    The first frame is decoded too: a file that opens but yields no picture is not a video.
    """
    p = Path(path)
    if not p.exists():
        raise RecordingError(f"The recording {p} does not exist; check the file name and folder.")
    if not p.is_file():
        raise RecordingError(f"{p} is a folder, not a recording file.")
    if not os.access(p, os.R_OK):
        raise RecordingError(f"The recording {p} cannot be read: permission denied.")
    if p.stat().st_size == 0:
        raise RecordingError(f"The recording {p} is empty (0 bytes).")
    import cv2

    cap = cv2.VideoCapture(str(p))
    try:
        if not cap.isOpened():
            raise RecordingError(
                f"{p.name} is not a video this application can read (expected e.g. .mp4 or .avi)."
            )
        ok, frame = cap.read()
        if not ok or frame is None:
            raise RecordingError(f"{p.name} opens but holds no readable video frame.")
        fps = float(cap.get(cv2.CAP_PROP_FPS) or 0.0)
        count = int(cap.get(cv2.CAP_PROP_FRAME_COUNT) or 0)
        height, width = frame.shape[:2]
    finally:
        cap.release()
    if fps <= 0 or fps > 1000:
        raise RecordingError(f"{p.name} does not state a usable frame rate ({fps:g} fps).")
    if count <= 0:
        raise RecordingError(f"{p.name} does not state how many frames it holds.")
    return VideoInfo(fps=fps, frame_count=count, width=int(width), height=int(height))
