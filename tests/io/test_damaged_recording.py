"""A damaged recording: import and processing say how many frames can be read of how many.

The file is real: MMASD's malformed GIF states 121 frames, and OpenCV decodes 4 of them (the
rest lie outside the GIF's screen). Its first frame, and even a seek to its last frame, read
fine, so only counting the frames tells.
"""

from __future__ import annotations

import logging

import pytest

from clinic_app.domain.errors import RecordingError
from clinic_app.io import video as io_video
from clinic_app.pose.video import FrameSource
from clinic_app.services import records
from tests.conftest import shared_file

MALFORMED = "mmasd/malformed_as_40533_D8_001_i.gif"


def _session(database) -> int:
    records.register_patient(database, "C1", "child")
    session = records.create_session(database, "C1", None, "2024-06-01")
    assert session.id is not None
    return session.id


def test_import_refuses_the_malformed_gif_saying_4_of_121(database) -> None:
    path = shared_file(MALFORMED)
    session_id = _session(database)
    with pytest.raises(RecordingError, match=r"only 4 of its 121 frames can be read") as err:
        records.import_recording(database, session_id, path)
    assert "nothing was imported" in str(err.value)
    assert records.list_recordings(database, session_id) == []


def test_its_repaired_copy_imports_with_every_frame(database) -> None:
    path = shared_file("mmasd/as_40533_D8_001_i.gif")
    rec = records.import_recording(database, _session(database), path)
    assert rec.frame_count == 121


def test_processing_stops_at_the_damage_saying_how_many_were_read() -> None:
    """A file stored before it was damaged (or too long to count at import) is caught by
    the frame reader with the same count."""
    with FrameSource(shared_file(MALFORMED)) as source:
        seen = []
        with pytest.raises(RecordingError, match=r"only 4 of its 121 frames could be read"):
            for index, _frame in source:
                seen.append(index)
    assert seen == [0, 1, 2, 3]


def test_a_file_mostly_readable_is_imported_with_its_readable_frames_and_a_warning(
    database, monkeypatch, caplog
) -> None:
    """The rule's other side: 115 of 121 readable (95 %) imports 115 frames and warns. The
    count is the one thing replaced here; the file, the probe and the database are real."""
    path = shared_file("mmasd/as_40533_D8_001_i.gif")
    monkeypatch.setattr(io_video, "readable_frames", lambda _path, budget_s=None: 115)
    with caplog.at_level(logging.WARNING):
        rec = records.import_recording(database, _session(database), path)
    assert rec.frame_count == 115
    assert any("115 of its 121 frames can be read" in r.getMessage() for r in caplog.records)


def test_counting_gives_up_on_a_long_recording_and_leaves_it_to_processing() -> None:
    info = io_video.probe_video(shared_file(MALFORMED))
    assert io_video.readable_frames(shared_file(MALFORMED), budget_s=0.0) is None
    assert io_video.check_readable(shared_file(MALFORMED), info, budget_s=0.0) == (info, None)
