"""Video export on a short stretch of a real clip processed by the real model: the mp4 is
decoded back (PyAV) and its pixels checked where the overlay was drawn."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.domain.errors import Cancelled, ClinicError, InvalidInput
from clinic_app.domain.task import TaskContext
from clinic_app.services import records, runs
from clinic_app.services.processing import ProcessingOptions, process_recording
from clinic_app.services.video_export import ROLE_BGR, export_video
from tests.conftest import shared_file

pytestmark = pytest.mark.slow

FRAMES = 20


@pytest.fixture
def run(database):
    video = shared_file("pose2sim/multi_cam01.mp4")
    records.register_patient(database, "C041", "child")
    records.register_patient(database, "T05", "therapist")
    session = records.create_session(database, "C041", "T05", "2026-02-02")
    rec = records.import_recording(database, session.id, video)
    done = process_recording(database, rec.id, options=ProcessingOptions(
        max_long_side=640, max_frames=FRAMES, filter=None, swap_window_s=0.2))
    return done, rec


def _decode(path):
    import av

    with av.open(str(path)) as c:
        stream = c.streams.video[0]
        name, fmt = stream.codec_context.name, stream.codec_context.pix_fmt
        frames = [f.to_ndarray(format="bgr24") for f in c.decode(video=0)]
    return name, fmt, frames


def _original(path, index):
    import cv2

    cap = cv2.VideoCapture(str(path))
    cap.set(cv2.CAP_PROP_POS_FRAMES, index)
    ok, image = cap.read()
    cap.release()
    assert ok
    return image


def test_mp4_is_h264_with_skeletons_roles_time_and_pixelated_faces(run, database, tmp_path):


    done, rec = run
    track = runs.load_run_series(database, done.id)[0].track_id
    runs.set_manual_role(database, done.id, track, "child")
    seen = []
    out = export_video(database, done.id, tmp_path / "session.mp4",
                       task=TaskContext(on_progress=lambda f, _m: seen.append(f)))
    assert out.frames == FRAMES and out.faces_hidden and seen[-1] == 1.0
    name, fmt, frames = _decode(out.path)
    assert name == "h264" and fmt == "yuv420p" and len(frames) == FRAMES
    assert frames[0].shape[:2] == (out.height, out.width)
    data = out.path.read_bytes()
    assert 0 < data.find(b"moov") < data.find(b"mdat")  # faststart: plays while it downloads
    k = 10
    picture, original = frames[k].astype(int), _original(rec.file_path, k).astype(int)
    series = {s.track_id: s for s in runs.load_run_series(database, done.id)}
    child = series[track]
    row = int(np.flatnonzero(child.frames == k)[0])
    pts = child.keypoints_2d[row]
    # the middle of the longest bone drawn is the child's orange
    from clinic_app.geometry.conventions import get_convention

    bones = [(a, b) for a, b in get_convention(child.convention).bones
             if np.isfinite(pts[[a, b]]).all()]
    a, b = max(bones, key=lambda ab: np.linalg.norm(pts[ab[0]] - pts[ab[1]]))
    x, y = ((pts[a] + pts[b]) / 2).astype(int)
    assert np.abs(picture[y, x] - np.array(ROLE_BGR["child"])).max() < 60, picture[y, x]
    assert np.abs(original[y, x] - np.array(ROLE_BGR["child"])).max() > 60
    # the time box in the top-left corner: its dark margin, left of the text, unlike the frame
    corner, before = picture[28:60, 26:34], original[28:60, 26:34]
    assert corner.mean() < 45 and before.mean() > 45 + corner.mean()


def test_a_stretch_faces_shown_cancel_and_refusals(run, database, tmp_path):
    from clinic_app.services.who_is_who import face_region

    done, rec = run
    fps = rec.fps
    out = export_video(database, done.id, tmp_path / "stretch.mp4", start_s=5 / fps,
                       end_s=12 / fps, hide_faces=False)
    _name, _fmt, shown = _decode(out.path)
    assert len(shown) == out.frames == 7 and not out.faces_hidden
    assert out.start_s == pytest.approx(5 / fps)
    hidden = export_video(database, done.id, tmp_path / "hidden.mp4", start_s=5 / fps,
                          end_s=12 / fps)
    _name, _fmt, pixelated = _decode(hidden.path)
    # frame 10 is the sixth of the stretch: the two differ at the faces and (nearly) only there
    a, b = shown[5].astype(int), pixelated[5].astype(int)
    inside = np.zeros(a.shape[:2], bool)
    for s in runs.load_run_series(database, done.id):
        rows = np.flatnonzero(s.frames == 10)
        if rows.size and s.valid[rows[0]]:
            box = face_region(s.keypoints_2d[rows[0]], s.confidences[rows[0]], s.convention)
            if box is not None:
                x0, y0, x1, y1 = (int(v) for v in box)
                inside[max(0, y0):y1, max(0, x0):x1] = True
    assert inside.any()
    diff = np.abs(a - b).max(axis=2)
    assert diff[inside].mean() > 8 and diff[~inside].mean() < 1.5

    task = TaskContext()
    task.on_progress = lambda f, _m: task.cancel() if f > 0.2 else None
    with pytest.raises(Cancelled):
        export_video(database, done.id, tmp_path / "cancelled.mp4", task=task)
    assert list(tmp_path.glob("*cancelled*")) == []  # nothing half-written is left

    with pytest.raises(InvalidInput, match="not within the recording"):
        export_video(database, done.id, tmp_path / "late.mp4", start_s=10_000)
    assert not (tmp_path / "late.mp4").exists()
    with pytest.raises(ClinicError):  # never over the recording it came from
        export_video(database, done.id, rec.file_path, overwrite=True)
    assert (tmp_path / "stretch.mp4").exists()
    with pytest.raises(ClinicError, match="exists"):  # nor over a file without --overwrite
        export_video(database, done.id, tmp_path / "stretch.mp4")


def test_the_words_drawn_follow_the_language_of_the_export(run, database, tmp_path):
    """The same stretch exported in English and in Portuguese, decoded back: the two videos
    differ where words are drawn (the person's label, the time, the date) and nowhere else."""
    from clinic_app.services.video_export import caption_text, person_label, time_text

    done, rec = run
    track = runs.load_run_series(database, done.id)[0].track_id
    runs.set_manual_role(database, done.id, track, "child")
    assert person_label("child", track, "pt") == f"Criança (pessoa {track})"
    assert person_label("child", track, "en") == f"Child (person {track})"
    assert time_text(65.3, "pt") == "01:05,3" and time_text(65.3, "en") == "01:05.3"
    import datetime as dt

    assert caption_text("C041", dt.date(2026, 2, 2), "pt") == "C041  02/02/2026"
    videos = {lang: export_video(database, done.id, tmp_path / f"{lang}.mp4", start_s=0,
                                 end_s=12 / rec.fps, lang=lang) for lang in ("en", "pt")}
    en, pt = (_decode(videos[lang].path)[2] for lang in ("en", "pt"))
    assert len(en) == len(pt) == 12
    k = 10
    h, w = en[k].shape[:2]
    scale = max(h, w) / 1000.0
    words = np.zeros((h, w), bool)
    words[: int(170 * scale), : int(700 * scale)] = True  # the time and the caption
    for s in runs.load_run_series(database, done.id):
        rows = np.flatnonzero(s.frames == k)
        if rows.size and s.valid[rows[0]] and str(s.role) != "not-a-person":
            x0, y0 = (max(0, int(v)) for v in s.boxes[rows[0]][:2])
            words[y0: y0 + int(90 * scale), x0: x0 + int(600 * scale)] = True
    differs = np.abs(en[k].astype(int) - pt[k].astype(int)).max(axis=2) > 40
    assert differs[words].sum() > 200  # "Criança (pessoa N)" drawn where "Child (person N)" was
    assert differs[~words].mean() < 0.001  # the skeletons, boxes and picture are the same
