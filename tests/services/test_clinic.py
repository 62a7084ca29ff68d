"""The composition root: the command line and the desktop application open the same clinic for
the same settings, and the backend the settings name is the one that processes."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from clinic_app.cli import main
from clinic_app.domain.errors import InvalidInput
from clinic_app.services import settings as st
from clinic_app.services.clinic import Clinic
from clinic_app.services.processing import ProcessingOptions
from tests.services import fake_backend


def _cli(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_the_command_line_opens_the_database_and_model_folder_the_settings_name(saved_settings,
                                                                               capsys):
    """(tests/gui/test_same_clinic.py: the GUI opens the same ones.)"""
    code, out, err = _cli(capsys, "db", "info", "--json")
    assert code == 0, err
    info = json.loads(out)
    assert info["url"].endswith("/elsewhere/clinic.sqlite3")
    assert info["model_dir"] == str(Path(saved_settings.model_dir).resolve())
    assert Path(saved_settings.database_url).is_file()  # it really opened (created) that file


# --- the backend the settings name ---------------------------------------------------------
def _tiny_video(path: Path, frames: int = 8) -> Path:
    import cv2

    out = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"mp4v"), 10.0, (64, 48))
    for k in range(frames):
        out.write(np.full((48, 64, 3), 20 * k, np.uint8))
    out.release()
    return path


def _recording(tmp_path: Path, capsys) -> int:
    for argv in (("patients", "add", "C1", "--role", "child"), ("heights", "add", "C1", "1.10"),
                 ("sessions", "add", "C1", "--date", "2025-01-01")):
        assert _cli(capsys, *argv)[0] == 0
    video = _tiny_video(tmp_path / "clip.mp4")
    code, out, err = _cli(capsys, "recordings", "import", "1", str(video), "--json")
    assert code == 0, err
    (recording,) = json.loads(out)
    return int(recording["id"])


def test_process_runs_the_backend_the_settings_name(tmp_path, capsys, nobody_backend):
    st.save_settings(st.AppSettings(backend=nobody_backend))
    rid = _recording(tmp_path, capsys)
    code, out, err = _cli(capsys, "process", str(rid), "--json", "--quiet")
    assert code == 0, err
    (run,) = json.loads(out)
    assert run["backend"] == nobody_backend and run["backend_version"] == fake_backend.VERSION
    assert run["parameters"]["estimator"]["sees"] == "nobody"  # its own parameters
    assert fake_backend.FRAMES_SEEN == list(range(8))  # every frame went through it
    # --backend on the command line still wins over the settings, and says what it knows
    code, _out, err = _cli(capsys, "process", str(rid), "--backend", "openpose")
    assert code == 2 and "Unknown pose backend 'openpose'" in err and nobody_backend in err


def test_the_processing_child_runs_the_clinics_backend(tmp_path, capsys, nobody_backend):
    """The GUI's child process builds its clinic from the parent's: the same backend runs."""
    from clinic_app.domain.task import TaskContext
    from clinic_app.services.process_runner import process_in_child

    st.save_settings(st.AppSettings(backend=nobody_backend))
    rid = _recording(tmp_path, capsys)
    with Clinic.open() as clinic:
        run = process_in_child(clinic.spec(), rid, clinic.options(), TaskContext())
    assert run.backend == nobody_backend and run.backend_version == fake_backend.VERSION
    assert run.frames_done == 8
    assert fake_backend.FRAMES_SEEN == []  # it ran in the child, not here


def test_options_come_from_the_settings_and_changes_win(tmp_path):
    settings = st.AppSettings(backend="blazepose", max_long_side_px=640, model_dir=str(tmp_path),
                              processing_runner="thread",
                              suit=st.SuitColour((100, 120, 10), (130, 255, 200)))
    opts = ProcessingOptions.from_settings(settings, max_frames=5, max_long_side=None)
    assert (opts.backend, opts.max_long_side, opts.max_frames) == ("blazepose", None, 5)
    assert opts.model_dir == str(tmp_path) and opts.runner == "thread"
    assert opts.roles.suit_hsv_low == (100, 120, 10)
    with pytest.raises(InvalidInput, match="no option 'max_frame'"):
        ProcessingOptions.from_settings(settings, max_frame=5)
    with pytest.raises(InvalidInput, match="Unknown placement"):
        ProcessingOptions.from_settings(settings, placement="bev")


def test_a_backend_whose_body_has_no_fixed_stature_gets_no_intrinsics_focal_model(nobody_backend):
    from clinic_app.services.focal import backend_body_stature_m

    assert backend_body_stature_m("blazepose") == pytest.approx(1.66)
    with pytest.raises(InvalidInput, match="body size of the pose backend 'test-nobody'"):
        backend_body_stature_m(nobody_backend)
