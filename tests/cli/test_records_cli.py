"""The record commands end to end, in-process, on a real SQLite file."""

from __future__ import annotations

import datetime as dt
import json
import sqlite3

import pytest

from clinic_app.cli import main
from tests.conftest import shared_file


def run_json(cli, *argv: str):
    code, out, err = cli(*argv, "--json")
    assert code == 0, err
    return json.loads(out)


def test_register_measure_session_import(cli):
    assert cli("patients", "add", "C017", "--role", "child", "--born", "2019-04")[0] == 0
    assert cli("patients", "add", "T01", "--role", "therapist")[0] == 0
    code, out, _ = cli("heights", "add", "C017", "1.12", "--date", "2025-03-01")
    assert code == 0 and "1.12 m for C017" in out
    assert run_json(cli, "heights", "add", "T01", "1.75", "--reported")[0]["source"] == "reported"
    session = run_json(cli, "sessions", "add", "C017", "--therapist", "T01",
                       "--date", "2025-03-02", "--activity", "imitation")[0]
    assert session["child"] == "C017" and session["therapist"] == "T01"
    video = shared_file("pose2sim/single_cam01.mp4")
    rec = run_json(cli, "recordings", "import", str(session["id"]), str(video), "--camera", "k1")[0]
    assert rec["frame_count"] == 100 and rec["width"] == 1080

    patients = run_json(cli, "patients", "list")
    assert [p["code"] for p in patients] == ["C017", "T01"]
    shown = run_json(cli, "patients", "show", "C017")
    assert shown["heights"][0]["height_m"] == 1.12 and len(shown["sessions"]) == 1
    assert run_json(cli, "heights", "list", "C017")[0]["measured_on"] == "2025-03-01"
    assert [s["id"] for s in run_json(cli, "sessions", "list", "--child", "C017")] == [session["id"]]
    assert run_json(cli, "recordings", "list", "--session", str(session["id"]))[0]["id"] == rec["id"]
    assert run_json(cli, "sessions", "show", str(session["id"]))["recordings"][0]["id"] == rec["id"]
    history = run_json(cli, "patients", "history", "C017")
    assert [(e["entity"], e["action"]) for e in history] == [
        ("patient", "create"), ("height", "create"), ("session", "create"), ("recording", "create")]

    code, out, _ = cli("patients", "list")
    assert code == 0 and out.splitlines()[0].split()[:2] == ["code", "role"] and "C017" in out
    code, out, _ = cli("recordings", "list")
    assert code == 0 and "single_cam01.mp4" in out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["heights", "add", "C017", "112"], "centimetres"),
        (["heights", "add", "C017", "0.2"], "outside the accepted 0.50-2.30 m"),
        # a height that placement would refuse is refused here, at entry, never mid-processing
        (["heights", "add", "C017", "0.47"], "A height of 0.47 m is outside the accepted 0.50-2.30 m"),
        (["heights", "add", "C017", "1.1", "--date", (dt.date.today() + dt.timedelta(days=2)).isoformat()],
         "in the future"),
        (["patients", "add", "C017", "--role", "child"], "already exists"),
        (["patients", "show", "C404"], "no patient with code 'C404'"),
        (["sessions", "add", "T01"], "not a child"),
        (["recordings", "import", "1", "/nonexistent/video.mp4"], "does not exist"),
        (["recordings", "import", "99", "/nonexistent/video.mp4"], "no therapy session 99"),
        (["db", "restore", "x.sqlite3"], "does not exist"),  # the backup is checked first
    ],
)
def test_bad_input_exits_2_with_one_sentence(cli, argv, message):
    cli("patients", "add", "C017", "--role", "child")
    cli("patients", "add", "T01", "--role", "therapist")
    cli("sessions", "add", "C017", "--date", "2025-01-01")
    before = run_json(cli, "patients", "history")
    code, out, err = cli(*argv)
    assert code == 2
    assert message in err and err.startswith("Error: ") and len(err.strip().splitlines()) == 1
    assert run_json(cli, "patients", "history") == before  # nothing changed


def test_duplicate_recording_exits_2(cli, tmp_path):
    cli("patients", "add", "C1", "--role", "child")
    cli("sessions", "add", "C1", "--date", "2025-01-01")
    video = shared_file("pose2sim/single_cam02.mp4")
    assert cli("recordings", "import", "1", str(video))[0] == 0
    code, _, err = cli("recordings", "import", "1", str(video))
    assert code == 2 and "already imported" in err
    assert len(run_json(cli, "recordings", "list")) == 1


def test_a_folder_or_an_unknown_scheme_as_the_database_exits_2(tmp_path, capsys):
    folder = tmp_path / "a_folder.sqlite3"
    folder.mkdir()
    assert main(["--db", str(folder), "patients", "list"]) == 2
    assert "is a folder" in capsys.readouterr().err
    assert main(["--db", "nosuch://x", "patients", "list"]) == 2
    assert "URL is wrong" in capsys.readouterr().err


def test_upgrade_backup_and_restore(cli, tmp_path):
    code, out, _ = cli("db", "upgrade")
    assert code == 0 and "was empty" in out
    assert cli("db", "upgrade")[1].startswith("Database already at schema")
    cli("patients", "add", "C1", "--role", "child")
    cli("heights", "add", "C1", "1.01", "--date", "2025-01-01")
    backup = tmp_path / "backup.sqlite3"
    saved = run_json(cli, "db", "backup", str(backup))
    assert saved["bytes"] > 0
    assert cli("db", "backup", str(backup))[0] == 2  # no silent overwrite

    # the backup is a complete database on its own: same rows, readable with plain sqlite3
    with sqlite3.connect(backup) as conn:
        assert conn.execute("SELECT code FROM patients").fetchall() == [("C1",)]
        assert conn.execute("SELECT height_m FROM height_records").fetchall() == [(1.01,)]

    cli("patients", "add", "C2", "--role", "child")
    cli("heights", "add", "C1", "1.05")
    code, out, err = cli("db", "restore", str(backup), "--yes")
    assert code == 0, err
    assert [p["code"] for p in run_json(cli, "patients", "list")] == ["C1"]
    assert [h["height_m"] for h in run_json(cli, "heights", "list", "C1")] == [1.01]
    info = run_json(cli, "db", "info")
    assert info["up_to_date"] and info["dialect"] == "sqlite"


def test_restore_refuses_a_file_that_is_not_a_backup(cli, tmp_path):
    junk = tmp_path / "junk.sqlite3"
    junk.write_text("not a database")
    cli("patients", "add", "C1", "--role", "child")
    code, _, err = cli("db", "restore", str(junk), "--yes")
    assert code == 2 and "not a clinic database backup" in err
    assert [p["code"] for p in run_json(cli, "patients", "list")] == ["C1"]


def test_a_file_that_is_not_a_database_is_refused_with_a_sentence(cli, tmp_path):
    junk = tmp_path / "notes.txt"
    junk.write_text("these are notes of a meeting, not a database " * 5)
    code, _, err = cli("--db", str(junk), "patients", "list")
    assert code == 2 and "is not a clinic database" in err
    assert junk.read_text().startswith("these are notes")


def test_update_archive_correct_delete(cli):
    cli("patients", "add", "C1", "--role", "child")
    updated = run_json(cli, "patients", "update", "C1", "--sex", "male", "--notes", "shy")[0]
    assert updated["sex"] == "male" and updated["notes"] == "shy"
    assert run_json(cli, "patients", "archive", "C1")[0]["archived"] is True
    assert run_json(cli, "patients", "list") == []
    assert len(run_json(cli, "patients", "list", "--all")) == 1
    assert run_json(cli, "patients", "archive", "C1", "--restore")[0]["archived"] is False
    h = run_json(cli, "heights", "add", "C1", "1.10", "--date", "2025-01-01")[0]
    fixed = run_json(cli, "heights", "correct", str(h["id"]), "--height", "1.01")[0]
    assert fixed["height_m"] == 1.01 and fixed["measured_on"] == "2025-01-01"
    assert cli("heights", "correct", str(h["id"]), "--height", "9")[0] == 2
    assert run_json(cli, "heights", "delete", str(h["id"]))[0]["id"] == h["id"]
    assert run_json(cli, "heights", "list", "C1") == []
    actions = [e["action"] for e in run_json(cli, "patients", "history", "C1")]
    assert actions == ["create", "update", "archive", "restore", "create", "update", "delete"]


def test_import_with_a_new_camera_name_says_it_was_added(cli):
    assert cli("patients", "add", "C018", "--role", "child")[0] == 0
    session = run_json(cli, "sessions", "add", "C018", "--date", "2025-03-02")[0]
    assert cli("cameras", "add", "room 2 phone")[0] == 0
    video = shared_file("pose2sim/single_cam02.mp4")
    code, out, _ = cli("recordings", "import", str(session["id"]), str(video), "--camera",
                       "room 2 phnoe")
    assert code == 0
    assert "Note: camera 'room 2 phnoe' was new" in out and "known cameras were: room 2 phone" in out
