"""`clinic-app process` and `clinic-app export` on a real clip; the clinic's settings apply."""

from __future__ import annotations

import csv

import pytest

from clinic_app.cli import main
from clinic_app.domain.processing import RunStatus
from clinic_app.persistence.repositories import RunRepository
from clinic_app.services.settings import AppSettings, SuitColour, save_settings
from tests.conftest import shared_file
from tests.processing.helpers import add_recording, add_session

pytestmark = pytest.mark.slow


def test_process_session_then_export_from_the_command_line(database, tmp_path, capsys) -> None:
    save_settings(AppSettings(suit=SuitColour((100, 120, 10), (130, 255, 200)),
                              max_long_side_px=320))
    sid = add_session(database)
    rec = add_recording(database, sid, shared_file("pose2sim/multi_cam01.mp4"))
    url = database.url
    assert main(["--db", url, "process", "--session", str(sid), "--max-frames", "4",
                 "--chunk-frames", "2"]) == 0
    out = capsys.readouterr()
    assert "100%" in out.err and "done" in out.out
    run = RunRepository(database).runs_for_recording(rec.id)[-1]
    assert run.status is RunStatus.DONE and run.frames_done == 4
    # The settings' suit colour and processing size were used and recorded.
    assert run.parameters["roles"]["suit_hsv_low"] == [100, 120, 10]
    assert run.parameters["max_long_side"] == 320
    target = tmp_path / "skeletons.csv"
    assert main(["--db", url, "export", str(run.id), "-o", str(target), "--filtered"]) == 0
    with target.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert rows and {r["frame"] for r in rows} <= {"0", "1", "2", "3"}
    assert set(rows[0]) == {"frame", "time_s", "track", "role", "joint", "x", "y", "z",
                            "u_px", "v_px", "confidence"}


def test_process_unknown_recording_says_so(database, capsys) -> None:
    assert main(["--db", database.url, "process", "999"]) == 2
    assert "recording 999" in capsys.readouterr().err.lower()
