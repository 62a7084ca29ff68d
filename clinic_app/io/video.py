"""Reading what a recording file is, before anything about it is stored.

OpenCV is imported inside the functions (it is heavy, and `clinic-app --help` must not load it).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from clinic_app.domain.errors import RecordingError
from clinic_app.domain.sentence import Sentence
from clinic_app.domain.sessions import VideoInfo


def sha256_of(path: str | os.PathLike[str], chunk_bytes: int = 1 << 20) -> str:
    """The file's sha256 hex digest (recognises the same recording imported twice)."""
    digest = hashlib.sha256()
    try:
        with open(path, "rb") as fh:
            while block := fh.read(chunk_bytes):
                digest.update(block)
    except OSError as exc:
        raise RecordingError("The recording {path} cannot be read: {strerror}.",
                             path=path, strerror=exc.strerror) from exc
    return digest.hexdigest()


def probe_video(path: str | os.PathLike[str]) -> VideoInfo:
    """Frame rate, frame count and size of a video file, or RecordingError with one sentence.

    The first frame is decoded too: a file that opens but yields no picture is not a video.
    """
    p = Path(path)
    if not p.exists():
        raise RecordingError("The recording {p} does not exist; check the file name and folder.",
                             p=p)
    if not p.is_file():
        raise RecordingError("{p} is a folder, not a recording file.", p=p)
    if not os.access(p, os.R_OK):
        raise RecordingError("The recording {p} cannot be read: permission denied.", p=p)
    if p.stat().st_size == 0:
        raise RecordingError("The recording {p} is empty (0 bytes).", p=p)
    import cv2

    cap = cv2.VideoCapture(str(p))
    try:
        if not cap.isOpened():
            raise RecordingError(
                "{p_name} is not a video this application can read (expected e.g. .mp4 or "
                ".avi).", p_name=p.name
            )
        ok, frame = cap.read()
        if not ok or frame is None:
            raise RecordingError("{p_name} opens but holds no readable video frame.",
                                 p_name=p.name)
        fps = float(cap.get(cv2.CAP_PROP_FPS) or 0.0)
        count = int(cap.get(cv2.CAP_PROP_FRAME_COUNT) or 0)
        height, width = frame.shape[:2]
    finally:
        cap.release()
    if fps <= 0 or fps > 1000:
        raise RecordingError("{p_name} does not state a usable frame rate ({fps:g} fps).",
                             p_name=p.name, fps=fps)
    if count <= 0:
        raise RecordingError("{p_name} does not state how many frames it holds.", p_name=p.name)
    return VideoInfo(fps=fps, frame_count=count, width=int(width), height=int(height))


#: A recording with fewer readable frames than this share of its stated count is refused.
MIN_READABLE_SHARE = 0.9
#: Containers often state a frame count one or two off the stream; tolerate that much.
FRAME_COUNT_SLACK = 2
#: Seconds import spends counting a recording's frames (GIFs and short clips are counted
#: whole; a longer file is left to processing).
COUNT_BUDGET_S = 2.0


def readable_frames(path: str | os.PathLike[str], budget_s: float | None = None) -> int | None:
    """How many frames decode from the start, counted within `budget_s` seconds of grabbing;
    None when the budget ran out first (a long recording: processing counts them instead).

    A GIF whose frames lie outside its screen (bad offsets) states 121 frames and decodes 4;
    its first frame and even a seek to the last one look fine, so only counting tells.
    """
    import time

    import cv2

    cap = cv2.VideoCapture(str(path))
    deadline = time.perf_counter() + (COUNT_BUDGET_S if budget_s is None else budget_s)
    count = 0
    try:
        while cap.grab():
            count += 1
            if time.perf_counter() > deadline:
                return None
    finally:
        cap.release()
    return count


def check_readable(path: str | os.PathLike[str], info: VideoInfo,
                   budget_s: float | None = None) -> tuple[VideoInfo, str | None]:
    """The rule for a damaged file, applied at import: (info to store, warning or None).

    Every stated frame readable (within FRAME_COUNT_SLACK): stored as is. At least
    MIN_READABLE_SHARE of them: stored with the readable count and a warning sentence.
    Fewer: RecordingError saying how many of how many, and nothing is stored. Where counting
    takes longer than budget_s (COUNT_BUDGET_S) the file is stored as stated and processing applies the same
    count (pose.video.FrameSource stops with the readable count at the first bad frame).
    """
    import dataclasses

    count = readable_frames(path, budget_s)
    if count is None or count >= info.frame_count - FRAME_COUNT_SLACK:
        return info, None
    name = Path(path).name
    if count < MIN_READABLE_SHARE * info.frame_count:
        raise RecordingError(
            "{name} is damaged: only {count} of its {frame_count} frames can be read (at least "
            "{min_readable_share:.0%} are needed). Export or copy the recording again from the "
            "camera; nothing was imported.",
            name=name, count=count, frame_count=info.frame_count, min_readable_share=MIN_READABLE_SHARE
        )
    warning = Sentence("{name} is damaged: {count} of its {frame_count} frames can be read; "
                       "only those {count} frames are imported.",
                       name=name, count=count, frame_count=info.frame_count)
    return dataclasses.replace(info, frame_count=count), warning
