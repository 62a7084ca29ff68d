"""A video of a processed session to show in a meeting: the recording (or a stretch of it) with
each person's skeleton, role and the time drawn over it, faces pixelated unless asked otherwise.

The file is an H.264 mp4 (yuv420p, "faststart": plays in a browser, in PowerPoint and on a
phone). opencv-python-headless ships no H.264 encoder, so the frames are encoded with PyAV,
whose wheels bundle FFmpeg with libx264. Frames are read with OpenCV (as processing does), drawn
on with OpenCV, and written to a temporary file renamed over the target at the end, so a
cancelled or failed export leaves no half-written video.

The words drawn (roles, time, the child's code and the session's date) are in the export's
language (`lang`, "en" or "pt"), from the one catalogue (clinic_app.language); they are drawn
with Pillow in DejaVu Sans (the font matplotlib ships), since OpenCV's own fonts have no
accented letters ("Criança").
"""

from __future__ import annotations

import functools
import logging
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from clinic_app.domain.errors import InvalidInput, RecordingError
from clinic_app.domain.palette import ROLE_HEX, hex_rgb
from clinic_app.domain.skeleton import SkeletonSeries
from clinic_app.domain.task import TaskContext
from clinic_app.domain.timecode import clock
from clinic_app.language import translate

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database

log = logging.getLogger(__name__)

#: The role palette (domain.palette, as on screen and in the report), in OpenCV's BGR order.
ROLE_BGR: dict[str, tuple[int, int, int]] = {
    role: hex_rgb(colour)[::-1] for role, colour in ROLE_HEX.items()
}
#: the roles' words (English; drawn through the catalogue in the export's language)
ROLE_WORDS = {"child": "Child", "therapist": "Therapist", "other": "Someone else",
              "not-a-person": "Not a person", "unknown": "Not decided"}
#: a person's label over their box
PERSON_LABEL = "{role} (person {track})"


def person_label(role: str, track: int, lang: str = "en") -> str:
    """'Child (person 3)', 'Criança (pessoa 3)'."""
    return translate(lang, PERSON_LABEL, role=ROLE_WORDS.get(role, role), track=track)


def time_text(seconds: float, lang: str = "en") -> str:
    """mm:ss.s, with a decimal comma in Portuguese ('01:05,3')."""
    text = clock(seconds)
    return text.replace(".", ",") if lang == "pt" else text


def caption_text(child_code: str, day: Any, lang: str = "en") -> str:
    """The child's code and the session's date (ISO in English, dd/mm/aaaa in Portuguese)."""
    return f"{child_code}  {day.strftime('%d/%m/%Y') if lang == 'pt' else day.isoformat()}"

#: H.264 quality (x264's constant rate factor: 18 looks like the source, 23 is x264's default)
CRF = 20


@dataclass(frozen=True)
class VideoExport:
    """What was written: the file, its frames, the stretch (s) and whether faces were hidden."""

    path: Path
    frames: int
    start_s: float
    end_s: float
    width: int
    height: int
    faces_hidden: bool


def _encoder() -> Any:
    try:
        import av
    except ImportError as exc:  # pragma: no cover - a dependency of the package
        raise RecordingError("Video export needs the PyAV package; reinstall clinic_app "
                             "(bash installer/setup.sh).", details=str(exc)) from exc
    if "libx264" not in av.codecs_available:  # pragma: no cover - the wheels ship it
        raise RecordingError("This installation's PyAV has no H.264 encoder (libx264); "
                             "reinstall PyAV from its wheel.")
    return av


def _stretch(fps: float, frame_count: int, start_s: float | None,
             end_s: float | None) -> tuple[int, int]:
    """[first, last) frames of the asked stretch; InvalidInput for a stretch outside the video."""
    length_s = frame_count / fps
    a = 0.0 if start_s is None else float(start_s)
    b = length_s if end_s is None else min(float(end_s), length_s)
    if not (0.0 <= a < length_s) or b <= a:
        raise InvalidInput(
            "The stretch {a}-{b} is not within the recording (00:00.0-{length_s}); give a "
            "start before the end, inside the recording.",
            a=clock(a), b=clock(b), length_s=clock(length_s))
    first, last = int(round(a * fps)), int(round(b * fps))
    return first, max(first + 1, min(frame_count, last))


def draw_frame(image_bgr: np.ndarray, people: list[tuple[SkeletonSeries, int]], time: str,
               caption: str, *, hide_faces: bool = True, lang: str = "en") -> np.ndarray:
    """`image_bgr` with each (series, row)'s pixelated face, bones, box and role (in `lang`),
    and the time and caption in the top-left corner. Pure: returns a new image."""
    import cv2

    from clinic_app.geometry.conventions import get_convention
    from clinic_app.services.who_is_who import face_region, pixelate_region

    out = image_bgr.copy()
    h, w = out.shape[:2]
    scale = max(h, w) / 1000.0  # lines and letters keep their look at any video size
    if hide_faces:
        for s, r in people:
            box = face_region(s.keypoints_2d[r], s.confidences[r], s.convention)
            out = pixelate_region(out, box, block_px=max(4, int(round(12 * scale))))
    thick = max(2, int(round(3 * scale)))
    for s, r in people:
        colour = ROLE_BGR.get(str(s.role), ROLE_BGR["unknown"])
        pts = s.keypoints_2d[r].astype(np.float64)
        ok = np.isfinite(pts).all(axis=1)
        for a, b in get_convention(s.convention).bones:
            if a < len(pts) and b < len(pts) and ok[a] and ok[b]:
                cv2.line(out, (int(pts[a][0]), int(pts[a][1])), (int(pts[b][0]), int(pts[b][1])),
                         colour, thick, cv2.LINE_AA)
        x0, y0, x1, y1 = (int(v) for v in s.boxes[r])
        cv2.rectangle(out, (x0, y0), (x1, y1), colour, max(1, thick // 2))
        _tag(out, person_label(str(s.role), s.track_id, lang), (x0, max(0, y0)), colour, scale)
    _tag(out, time, (int(12 * scale), int(12 * scale)), (255, 255, 255), 1.3 * scale)
    if caption:
        _tag(out, caption, (int(12 * scale), int(12 * scale + 50 * scale)), (255, 255, 255), scale)
    return out


def _tag(out: np.ndarray, text: str, top_left: tuple[int, int], colour: tuple[int, int, int],
         scale: float) -> None:
    """Text on a dark box, readable over any picture (in place; the box is cut at the edges)."""
    from PIL import Image, ImageDraw

    font = _font(max(8, int(round(24 * scale))))
    left, top, right, bottom = font.getbbox(text)
    pad = int(6 * scale) + 2
    h, w = out.shape[:2]
    x, y = min(max(0, top_left[0]), w - 1), min(max(0, top_left[1]), h - 1)
    x1, y1 = min(w, x + right - left + 2 * pad), min(h, y + bottom - top + 2 * pad)
    box = Image.new("RGB", (x1 - x, y1 - y), (20, 20, 20))
    ImageDraw.Draw(box).text((pad - left, pad - top), text, font=font, fill=colour[::-1])
    out[y:y1, x:x1] = np.asarray(box)[..., ::-1]


@functools.lru_cache(maxsize=8)
def _font(size_px: int) -> Any:
    """DejaVu Sans at `size_px` (matplotlib's copy; Pillow's own font where it is absent)."""
    from PIL import ImageFont

    try:
        import matplotlib

        return ImageFont.truetype(str(Path(matplotlib.get_data_path()) / "fonts" / "ttf"
                                      / "DejaVuSans.ttf"), size_px)
    except (ImportError, OSError):  # pragma: no cover - matplotlib is a dependency
        return ImageFont.load_default(size_px)


def export_video(db: Database, run_id: int, path: str | os.PathLike[str], *,
                 start_s: float | None = None, end_s: float | None = None,
                 hide_faces: bool = True, filtered: bool = False, overwrite: bool = False,
                 task: TaskContext | None = None, lang: str = "en") -> VideoExport:
    """Write the run's recording from `start_s` to `end_s` (seconds; None: its start, the end
    of what the run processed)
    with the skeletons of the run (smoothed where `filtered`) as an H.264 mp4 at `path`, its
    words in `lang` ("en" or "pt").

    Raises InvalidInput for a stretch outside the recording, the output rules' errors
    (services.outputs) before any work, RecordingError where the video cannot be read, and
    Cancelled when `task` is cancelled (nothing is left at `path` then).
    """
    import cv2

    from clinic_app.io.atomic import atomic_path
    from clinic_app.services import overview, records, runs
    from clinic_app.services.outputs import checked_output

    target = checked_output(db, path, overwrite=overwrite, what="the video",
                            example="session.mp4")
    av = _encoder()
    run = runs.get_run(db, int(run_id))
    recording = records.get_recording(db, run.recording_id)
    name = overview.recording_name(db, run.recording_id)
    caption = "" if name is None else caption_text(name.child_code, name.session_date, lang)
    fps = float(recording.fps) or 30.0
    # a run processed only part of the recording (a first look, a cut-short run): its end
    covered = min(recording.frame_count, int(run.frames_done or 0)) or recording.frame_count
    first, last = _stretch(fps, covered, start_s, end_s)
    series = [s for s in runs.load_run_series(db, int(run_id), filtered=filtered)
              if str(s.role) != "not-a-person"]
    rows = []
    for s in series:
        lookup = np.full(max(last, int(s.frames.max()) + 1 if len(s) else 0), -1, np.int64)
        lookup[s.frames.astype(np.int64)] = np.arange(len(s))
        rows.append(lookup)
    task = task or TaskContext()
    cap = cv2.VideoCapture(recording.file_path)
    if not cap.isOpened():
        raise RecordingError("The recording {file_path} cannot be read; is the file still "
                             "where it was imported from?",
                             file_path=recording.file_path)
    written = 0
    try:
        if first and not cap.set(cv2.CAP_PROP_POS_FRAMES, float(first)):
            for _ in range(first):
                cap.grab()
        with atomic_path(target) as tmp:
            container = av.open(str(tmp), "w", format="mp4", options={"movflags": "+faststart"})
            try:
                stream = None
                for index in range(first, last):
                    task.check_cancelled()
                    ok, image = cap.read()
                    if not ok:
                        break
                    h, w = image.shape[:2]
                    if stream is None:
                        stream = container.add_stream("libx264", rate=_rate(fps))
                        stream.width, stream.height = w - w % 2, h - h % 2  # yuv420p: even
                        stream.pix_fmt = "yuv420p"
                        stream.options = {"crf": str(CRF), "preset": "veryfast",
                                          "profile": "high"}
                    people = [(s, int(lk[index])) for s, lk in zip(series, rows, strict=True)
                              if index < len(lk) and lk[index] >= 0 and s.valid[lk[index]]]
                    drawn = draw_frame(image, people, time_text(index / fps, lang), caption,
                                       hide_faces=hide_faces, lang=lang)
                    frame = av.VideoFrame.from_ndarray(
                        np.ascontiguousarray(drawn[: stream.height, : stream.width]), format="bgr24")
                    for packet in stream.encode(frame):
                        container.mux(packet)
                    written += 1
                    task.progress((index + 1 - first) / (last - first), "{done} of {total}",
                                  done=clock((index - first) / fps),
                                  total=clock((last - first) / fps))
                if stream is None:
                    raise RecordingError("No frame of {file_path} could be read from {first} "
                                         "on.",
                                         file_path=recording.file_path, first=clock(first / fps))
                for packet in stream.encode():
                    container.mux(packet)
            finally:
                container.close()
            width, height = stream.width, stream.height
    finally:
        cap.release()
    log.info("exported %d frames of run %s to %s", written, run_id, target)
    return VideoExport(path=target, frames=written, start_s=first / fps,
                       end_s=(first + written) / fps, width=width, height=height,
                       faces_hidden=hide_faces)


def _rate(fps: float) -> Any:
    """The frame rate as a fraction (29.97 -> 30000/1001), as containers store it."""
    from fractions import Fraction

    return Fraction(fps).limit_denominator(1001)
