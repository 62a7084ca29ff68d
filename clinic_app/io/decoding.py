"""Decoding a recording's frames at the size the pipeline uses, with their container times.

PyAV (FFmpeg's libraries) decodes here rather than OpenCV's VideoCapture for three reasons:
- The colour conversion is done by swscale together with the scaling, at the reduced size:
  converting a 1088x1920 YUV frame to BGR at full size and then resizing it costs more than
  decoding it (`clinic-app bench pose --from-full-size` prints both).
- The decoder's options are ours to set: its thread count (the models need the other cores)
  and, on request, the skipping of H.264's deblocking (loop) filter. Skipping it saves about a
  fifth of the decoding but is off by default: the block edges it leaves, even averaged away
  by the downscaling, cost the landmark model a partly hidden person (tests/pose/
  test_blazepose_video.py's board test).
- Every frame comes with its presentation time from the container (pts x time base), so a
  variable-frame-rate recording (a phone switching rate in low light) is timed as it was
  filmed, not as frame index / nominal fps.

OpenCV stays as the fallback for a file FFmpeg's demuxers refuse but OpenCV reads, and as the
"before" of the benchmark. PyAV is imported inside the functions (`clinic-app --help` must stay
fast).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

#: swscale's filter for the reduced size. Its filters widen with the reduction, so bicubic
#: averages every source pixel as cv2.INTER_AREA does; of swscale's, it gave the pose model
#: the accuracy of OpenCV's convert + INTER_AREA (`clinic-app bench accuracy --decoder`).
INTERPOLATION = "BICUBIC"

#: One decoded frame: (index in the file from 0, time in s from the first frame or None where
#: the container states none, uint8 H x W x 3 BGR at the requested size, or None for a frame
#: the analysis step skips: decoded, since later frames refer to it, but not converted).
Decoded = tuple[int, float | None, np.ndarray | None]


@dataclass(frozen=True)
class DecodeOptions:
    """How frames are decoded; none of this changes which frames come out or their times.

    threads: FFmpeg decoding threads (1 leaves the other core to the models; 0: FFmpeg's
    choice, one per core). skip_loop_filter: decode H.264 without its deblocking filter
    (faster, changes the pixels; PyAV only). decoder: "pyav" or "opencv".
    """

    threads: int = 1
    skip_loop_filter: bool = False
    decoder: str = "pyav"


def pyav_can_open(path: str | os.PathLike[str]) -> bool:
    """True when FFmpeg's demuxers open the file and find a video stream in it."""
    import av

    try:
        with av.open(str(path)) as container:
            return bool(container.streams.video)
    except (av.FFmpegError, OSError, UnicodeDecodeError):
        return False


def decode_pyav(path: str | os.PathLike[str], size: tuple[int, int], scale: float,
                start_frame: int, options: DecodeOptions,
                stopped: Callable[[], bool], step: int = 1) -> Iterator[Decoded]:
    """Frames from `start_frame` on, at `size` (width, height), until the file ends, a frame
    cannot be decoded (the caller compares the count with the stated one), or `stopped()`;
    of those, only frames whose index is a multiple of `step` carry pixels.

    Frames before `start_frame` are decoded (H.264 needs them as references) but neither
    converted nor scaled.
    """
    import av

    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        stream.thread_type = "FRAME" if options.threads != 1 else "SLICE"
        stream.thread_count = max(0, int(options.threads))
        if options.skip_loop_filter:
            stream.codec_context.options = {"skip_loop_filter": "all"}
        first_pts = None
        index = 0
        try:
            for frame in container.decode(stream):
                if stopped():
                    return
                time_s = None
                if frame.pts is not None and frame.time_base is not None:
                    if first_pts is None:
                        first_pts = frame.pts
                    time_s = float((frame.pts - first_pts) * frame.time_base)
                if index >= start_frame and index % step:
                    yield index, time_s, None
                elif index >= start_frame:
                    width, height = size
                    if (width, height) == (frame.width, frame.height):
                        image = frame.to_ndarray(format="bgr24")
                    else:
                        image = frame.to_ndarray(width=width, height=height, format="bgr24",
                                                 interpolation=INTERPOLATION)
                    yield index, time_s, np.ascontiguousarray(image)
                index += 1
        except (av.InvalidDataError, av.error.EOFError):  # damaged: the caller counts frames
            return


def decode_opencv(path: str | os.PathLike[str], size: tuple[int, int], scale: float,
                  start_frame: int, options: DecodeOptions,
                  stopped: Callable[[], bool], step: int = 1) -> Iterator[Decoded]:
    """As decode_pyav, through OpenCV (times from CAP_PROP_POS_MSEC, which OpenCV derives
    from the container's timestamps where there are any)."""
    import cv2

    cap = cv2.VideoCapture(str(Path(path)))
    try:
        if not cap.isOpened():
            return
        # Seeking by frame number is exact only for some streams; grabbing always is.
        for _ in range(start_frame):
            if stopped() or not cap.grab():
                return
        index = start_frame
        first_ms: float | None = None
        while not stopped():
            if index % step:
                if not cap.grab():
                    return
                yield index, None, None
                index += 1
                continue
            ok, frame = cap.read()
            if not ok or frame is None:
                return
            ms = float(cap.get(cv2.CAP_PROP_POS_MSEC))
            if first_ms is None:
                first_ms = ms if start_frame == 0 else 0.0
            if scale != 1.0:
                frame = cv2.resize(frame, size, interpolation=cv2.INTER_AREA)
            yield index, (ms - first_ms) / 1000.0, np.ascontiguousarray(frame)
            index += 1
    finally:
        cap.release()


def decoder_for(path: str | os.PathLike[str], options: DecodeOptions
                ) -> Callable[..., Iterator[Decoded]]:
    """The decoding function for this file: PyAV unless asked otherwise or FFmpeg refuses it."""
    if options.decoder == "opencv" or not pyav_can_open(path):
        return decode_opencv
    if options.decoder != "pyav":
        from clinic_app.domain.errors import InvalidInput

        raise InvalidInput("Unknown video decoder {decoder!r}; use 'pyav' or 'opencv'.",
                           decoder=options.decoder)
    return decode_pyav
