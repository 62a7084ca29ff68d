"""Bad recordings end their run as failed with one sentence; other runs are left as they were.
Also: a whole session processed in turn, and the CSV export of a run."""

from __future__ import annotations

import csv
import shutil

import cv2
import numpy as np
import pytest

from clinic_app.domain.errors import NotFound, RecordingError
from clinic_app.domain.processing import RunStatus
from clinic_app.persistence.repositories import RunRepository
from clinic_app.services.export import HEADER, export_run_csv
from clinic_app.services.processing import process_recording, process_session
from tests.conftest import shared_file
from tests.processing.helpers import add_recording, add_session, options, stored_arrays

pytestmark = pytest.mark.slow
VIDEO = "pose2sim/multi_cam01.mp4"


def _truncated_avi(tmp_path, frames: int = 60):
    """The clip's first frames as a 10 fps MJPG .avi (its header states the count), cut to 60 %.

    10 fps keeps the swap repair's look-ahead (1.5 s) short, so chunks get committed before
    the damage.
    """
    cap = cv2.VideoCapture(str(shared_file(VIDEO)))
    full = tmp_path / "whole.avi"
    writer = cv2.VideoWriter(str(full), cv2.VideoWriter_fourcc(*"MJPG"), 10.0, (204, 360))
    for _ in range(frames):
        ok, frame = cap.read()
        assert ok
        writer.write(cv2.resize(frame, (204, 360)))
    writer.release()
    cap.release()
    data = full.read_bytes()
    cut = tmp_path / "truncated.avi"
    cut.write_bytes(data[: int(len(data) * 0.6)])
    return cut


@pytest.fixture
def done_run(database):
    """A finished short run of another session, to check that failures leave it alone."""
    rec = add_recording(database, add_session(database, child="C900", therapist="T900"),
                        shared_file(VIDEO))
    run = process_recording(database, rec.id, options=options(max_frames=6), chunk_frames=3)
    return run, stored_arrays(database, run.id)


def _assert_untouched(database, done) -> None:
    run, arrays = done
    again = RunRepository(database).get_run(run.id)
    assert again.status is RunStatus.DONE and again.frames_done == run.frames_done
    after = stored_arrays(database, run.id)
    assert after.keys() == arrays.keys()
    for key in arrays:
        for name in arrays[key]:
            np.testing.assert_array_equal(after[key][name], arrays[key][name])


def _too_long_to_count_at_import(monkeypatch) -> None:
    """Import counts a file's frames for COUNT_BUDGET_S seconds and refuses one under 90 %
    readable (tests/io/test_damaged_recording.py); a longer recording is left to processing.
    With no time to count, these short damaged files stand for such long ones."""
    from clinic_app.io import video as io_video

    monkeypatch.setattr(io_video, "COUNT_BUDGET_S", 0.0)


def test_truncated_video_fails_the_run_with_one_sentence(database, done_run, tmp_path,
                                                          monkeypatch) -> None:
    _too_long_to_count_at_import(monkeypatch)
    rec = add_recording(database, add_session(database), _truncated_avi(tmp_path))
    with pytest.raises(RecordingError) as info:
        process_recording(database, rec.id, options=options(swap_window_s=1.0), chunk_frames=30)
    message = info.value.user_message
    assert "truncated" in message and message.endswith(".") and "\n" not in message
    run = RunRepository(database).runs_for_recording(rec.id)[-1]
    assert run.status is RunStatus.FAILED and run.error == message
    # What was read before the damage is kept in whole chunks, even the chunk still waiting
    # for its 1 s (10 frames) of look-ahead when the damage came.
    readable = int(message.split("only ")[1].split(" of")[0])
    assert 30 <= run.frames_done <= readable
    _assert_untouched(database, done_run)


def test_text_file_renamed_mp4_fails_the_run_cleanly(database, done_run, tmp_path) -> None:
    copy = tmp_path / "session.mp4"
    shutil.copyfile(shared_file("pose2sim/single_cam01.mp4"), copy)
    rec = add_recording(database, add_session(database), copy)
    copy.write_text("These are the therapist's notes, saved under the video's name.\n")
    with pytest.raises(RecordingError) as info:
        process_recording(database, rec.id, options=options())
    assert "not a video" in info.value.user_message
    run = RunRepository(database).runs_for_recording(rec.id)[-1]
    assert run.status is RunStatus.FAILED and run.error == info.value.user_message
    assert run.frames_done == 0
    _assert_untouched(database, done_run)


def test_a_session_goes_on_past_a_bad_recording(database, tmp_path, monkeypatch) -> None:
    _too_long_to_count_at_import(monkeypatch)
    sid = add_session(database)
    bad = add_recording(database, sid, _truncated_avi(tmp_path, frames=20))
    good = add_recording(database, sid, shared_file(VIDEO))
    failures = []
    runs = process_session(database, sid, options=options(max_frames=15), chunk_frames=5,
                           on_failure=lambda rid, exc: failures.append(rid))
    assert failures == [bad.id]
    by_rec = {r.recording_id: r for r in runs}
    assert by_rec[bad.id].status is RunStatus.FAILED
    assert by_rec[good.id].status is RunStatus.DONE and by_rec[good.id].frames_done == 15


def test_export_writes_every_valid_joint(database, done_run, tmp_path) -> None:
    run, arrays = done_run
    out = tmp_path / "skeletons.csv"
    rows = export_run_csv(database, run.id, out)
    with out.open(newline="") as fh:
        table = list(csv.reader(fh))
    assert tuple(table[0]) == HEADER and len(table) - 1 == rows
    raw = {k[0]: v for k, v in arrays.items() if not k[1]}
    assert rows == sum(int(a["valid"].sum()) for a in raw.values()) * 33
    first = table[1]
    track = int(first[2])
    assert int(first[0]) == int(raw[track]["frames"][0])
    assert float(first[5]) == pytest.approx(float(raw[track]["joints_3d"][0, 0, 0]), abs=1e-5)
    assert first[4] == "nose" and first[3] == str(raw[track]["role"])
    # The image position is in the recording's own pixels (processed at 640 px, stored and
    # exported at 1088 x 1920), where the nose of the stored 2D skeleton is.
    u, v = float(first[HEADER.index("u_px")]), float(first[HEADER.index("v_px")])
    assert (u, v) == pytest.approx(tuple(map(float, raw[track]["keypoints_2d"][0, 0])), abs=0.01)
    boxes = raw[track]["boxes"][0]
    assert boxes[0] - 1 <= u <= boxes[2] + 1 and boxes[1] - 1 <= v <= boxes[3] + 1
    us = [float(r[HEADER.index("u_px")]) for r in table[1:]]
    assert max(us) > 640  # not the processing size
    filtered_rows = export_run_csv(database, run.id, tmp_path / "f.csv", filtered=True)
    assert filtered_rows >= rows
    with pytest.raises(NotFound):
        export_run_csv(database, 9999, tmp_path / "none.csv")
    assert not (tmp_path / "none.csv").exists()


def test_a_finished_run_is_returned_unless_asked_again(database, done_run) -> None:
    run, arrays = done_run
    same = process_recording(database, run.recording_id, options=options(max_frames=6),
                             chunk_frames=3)
    assert same.id == run.id and same.finished_at == run.finished_at
    other_chunks = process_recording(database, run.recording_id, options=options(max_frames=6),
                                     chunk_frames=2)
    assert other_chunks.id != run.id  # the chunk size is part of how a result was made
    again = process_recording(database, run.recording_id, options=options(max_frames=6),
                              chunk_frames=3, again=True)
    assert again.id not in (run.id, other_chunks.id) and again.status is RunStatus.DONE
    np.testing.assert_array_equal(stored_arrays(database, again.id)[(0, False)]["joints_3d"],
                                  arrays[(0, False)]["joints_3d"])


def test_missing_model_files_stop_before_any_run_is_made(database, tmp_path, monkeypatch) -> None:
    from clinic_app.domain.errors import ModelFilesMissing

    rec = add_recording(database, add_session(database), shared_file(VIDEO))
    monkeypatch.setenv("CLINIC_MODELS_DIR", str(tmp_path / "no-models"))
    with pytest.raises(ModelFilesMissing) as info:
        process_recording(database, rec.id, options=options(max_frames=2))
    assert "clinic-app models install" in info.value.user_message
    assert RunRepository(database).runs_for_recording(rec.id) == []
