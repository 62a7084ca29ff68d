"""Consistency rules on a real SQLite file: a role change refused while the person has sessions
in the other role, one processing of a recording at a time, refused options store nothing, and
a video where nobody is found ends with a warning in words."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from clinic_app.cli import main
from clinic_app.domain.errors import InvalidInput
from clinic_app.persistence.database import open_database
from clinic_app.persistence.repositories import RunRepository
from clinic_app.services import records
from clinic_app.services.processing import process_recording
from clinic_app.services.run_lock import processing_lock


@pytest.fixture
def clinic(tmp_path, capsys):
    db_file = tmp_path / "clinic.sqlite3"
    db = open_database(db_file)
    records.register_patient(db, "C017", "child")
    records.register_patient(db, "T01", "therapist")
    session = records.create_session(db, "C017", "T01", "2026-03-02")
    video = tmp_path / "black.avi"
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter.fourcc(*"MJPG"), 10.0, (64, 48))
    for _ in range(6):
        writer.write(np.zeros((48, 64, 3), np.uint8))
    writer.release()
    rec = records.import_recording(db, session.id, video)

    def cli(*argv: str) -> tuple[int, str, str]:
        code = main(["--db", str(db_file), *argv])
        out, err = capsys.readouterr()
        return code, out, err

    cli.db = db  # type: ignore[attr-defined]
    cli.recording_id = rec.id  # type: ignore[attr-defined]
    yield cli
    db.dispose()


def test_a_role_change_is_refused_while_sessions_need_the_role(clinic):
    for code, role in (("C017", "therapist"), ("T01", "child")):
        status, _, err = clinic("patients", "update", code, "--role", role)
        assert status == 2 and "takes part in 1 session" in err, err
    assert records.get_patient(clinic.db, "C017").role.value == "child"
    assert records.get_patient(clinic.db, "T01").role.value == "therapist"
    records.register_patient(clinic.db, "X1", "child")  # no session yet: a typo may be fixed
    assert clinic("patients", "update", "X1", "--role", "therapist")[0] == 0


def test_a_second_processing_of_a_recording_is_refused_naming_the_first(clinic):
    with processing_lock(clinic.db, clinic.recording_id), \
            pytest.raises(InvalidInput, match="already being processed \\(process \\d+"):
        process_recording(clinic.db, clinic.recording_id)
    assert RunRepository(clinic.db).runs_for_recording(clinic.recording_id) == []


@pytest.mark.parametrize("option", [["--max-long-side", "-5"], ["--max-long-side", "50"],
                                    ["--max-frames", "0"], ["--max-frames", str(2**40)]])
def test_refused_options_store_no_run(clinic, option):
    code, _, err = clinic("process", str(clinic.recording_id), *option)
    assert code == 2 and err.startswith("Error: "), err
    assert RunRepository(clinic.db).runs_for_recording(clinic.recording_id) == []


def test_a_video_where_nobody_is_found_ends_with_a_warning(clinic):
    code, out, err = clinic("process", str(clinic.recording_id), "--json", "--quiet")
    assert code == 0, err
    assert json.loads(out)[0]["status"] == "done"
    assert "Warning: nobody was found in recording" in err


def test_control_characters_in_notes_are_shown_as_escapes(clinic):
    assert clinic("patients", "add", "C020", "--role", "child",
                  "--notes", "line one\nline two \x1b[2J\x9b")[0] == 0
    for argv in (("patients", "show", "C020"), ("patients", "list")):
        code, out, err = clinic(*argv)
        assert code == 0, err
        assert "\x1b" not in out and "\x9b" not in out
    _, out, _ = clinic("patients", "list")
    if "notes" in out.splitlines()[0]:
        assert "line one\\nline two \\x1b[2J" in out
    shown = json.loads(clinic("patients", "show", "C020", "--json")[1])
    assert shown["patient"]["notes"] == "line one\nline two \x1b[2J\x9b"  # stored as typed


def test_measures_and_reports_of_a_therapist_say_who_they_follow(clinic, tmp_path):
    for argv in (("metrics", "--child", "T01"), ("report", "T01", "-o", str(tmp_path / "r.pdf"))):
        code, _, err = clinic(*argv)
        assert code == 2 and "T01 is a therapist" in err, err
    assert not (tmp_path / "r.pdf").exists()
