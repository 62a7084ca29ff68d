"""Frames of a recording, decoded ahead of the model in their own thread.

Decoding a 1080p H.264 frame costs several milliseconds; a reader thread overlaps it with the
model (FFmpeg releases the GIL while decoding; see clinic_app.io.decoding for how and why).
Frames are optionally resized so that their long side is at most `max_long_side` px (speed),
and `scale` says by how much, so callers can map pixels back to the original frame. Each frame
comes with its container time (`timed()`), for recordings whose frame rate varies. A file that stops yielding before its stated frame count is a
truncated or corrupt recording: the iterator raises RecordingError saying how many frames were
readable, rather than ending quietly.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from clinic_app.domain.errors import InvalidInput, RecordingError
from clinic_app.domain.sessions import VideoInfo
from clinic_app.io.decoding import DecodeOptions
from clinic_app.io.video import FRAME_COUNT_SLACK, probe_video
from clinic_app.pose.handover import Handover, Produced


class FrameSource(Produced):
    """Iterable of (frame_index, frame_bgr) from start_frame to the end of the recording.

    frame_bgr is uint8 H x W x 3 (resized by `scale`); frame_index counts from 0 in the file.
    Use as a context manager or call close(); iterate once.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        start_frame: int = 0,
        max_long_side: int | None = None,
        prefetch: int = 8,
        decode: DecodeOptions | None = None,
        step: int = 1,
    ) -> None:
        self.path = Path(path)
        self.info: VideoInfo = probe_video(self.path)
        if start_frame < 0:
            raise InvalidInput("The start frame must be 0 or more, not {start_frame}.",
                               start_frame=start_frame)
        if max_long_side is not None and max_long_side < 16:
            raise InvalidInput("The long side limit must be at least 16 px, not "
                               "{max_long_side}.",
                               max_long_side=max_long_side)
        if step < 1:
            raise InvalidInput("The analysis step must be 1 frame or more, not {step}.", step=step)
        self.start_frame = int(start_frame)
        #: only frames whose index is a multiple of `step` are yielded (an analysis rate of
        #: fps / step); the others are decoded (later frames need them) but not converted
        self.step = int(step)
        long_side = max(self.info.width, self.info.height)
        self.scale = 1.0
        if max_long_side is not None and long_side > max_long_side:
            self.scale = max_long_side / long_side
        self.size = (
            max(1, round(self.info.width * self.scale)),
            max(1, round(self.info.height * self.scale)),
        )  # (width, height) of the frames yielded
        self.decode_options = decode or DecodeOptions()
        #: frames yielded so far whose container stated no time
        self.times_missing = 0
        # the reader thread's CPU time (cpu_s) is its decoding, converting and scaling
        self._handover = Handover(prefetch, "frame-reader")

    # -- reader thread -------------------------------------------------------------------
    def _read(self) -> None:
        from clinic_app.io.decoding import decoder_for

        index = self.start_frame
        if self.start_frame >= self.info.frame_count:
            self._handover.finish()  # a finished run resumed: nothing left to read
            return
        decode = decoder_for(self.path, self.decode_options)
        for index, time_s, frame in decode(self.path, self.size, self.scale,
                                           self.start_frame, self.decode_options,
                                           lambda: self._handover.stopping, self.step):
            if not self._handover.put((index, time_s, frame)):
                return
            index += 1
        if self._handover.stopping:
            return
        if index < self.info.frame_count - FRAME_COUNT_SLACK:
            raise RecordingError(
                "{path_name} is truncated or damaged: only {index} of its "
                "{frame_count} frames could be read.",
                path_name=self.path.name, index=index, frame_count=self.info.frame_count
            )
        self._handover.finish()

    # -- public --------------------------------------------------------------------------
    def __iter__(self) -> Iterator[tuple[int, np.ndarray]]:
        for index, _time_s, frame in self.timed():
            yield index, frame

    def timed(self, skipped: bool = False) -> Iterator[tuple[int, float | None, np.ndarray]]:
        """(frame_index, time_s, frame_bgr): time_s is the frame's presentation time in
        seconds from the file's first frame, as the container states it (None where it states
        none; see `times_missing`). With `skipped`, the frames the analysis step leaves out
        come too, with frame_bgr None (their times are stored all the same)."""
        for item in self._handover.items(self._read):
            index: int
            time_s: float | None
            frame: np.ndarray
            index, time_s, frame = item  # type: ignore[misc]
            if time_s is None:
                self.times_missing += 1
            if frame is not None or skipped:
                yield index, time_s, frame

    def __del__(self) -> None:  # a forgotten source must not keep its thread decoding
        handover = getattr(self, "_handover", None)
        if handover is not None:
            handover.stop()


def analysis_step(fps: float, analysis_fps: float | None) -> int:
    """Every how many frames of a `fps` recording one is analysed for `analysis_fps`
    (None or at least the recording's rate: every frame). 60 fps analysed at 30 gives 2;
    the analysed rate is fps / step, the nearest such rate not above the one asked for."""
    if analysis_fps is None or analysis_fps >= fps:
        return 1
    if not analysis_fps > 0:
        raise InvalidInput("The analysis rate must be more than 0 frames per second, not "
                           "{analysis_fps:g}.",
                           analysis_fps=analysis_fps)
    import math

    return max(1, math.ceil(fps / analysis_fps - 1e-9))
