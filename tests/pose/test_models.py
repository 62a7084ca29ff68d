"""Model file set-up and checks, with the real BlazePose files."""

from __future__ import annotations

import json
import shutil
import zipfile
from pathlib import Path

import pytest

from clinic_app.cli import main as cli_main
from clinic_app.domain.errors import InvalidInput, ModelFilesMissing
from clinic_app.pose.models import (
    MODEL_FILES,
    check_model_files,
    install_model_files,
    models_dir,
    verify_model_files,
)

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def real_models() -> dict[str, Path]:
    try:
        return verify_model_files(REPO / "resources" / "models")
    except ModelFilesMissing as exc:
        pytest.skip(f"BlazePose files not installed: {exc.user_message}")


def _wheel_with(tmp_path: Path, files: dict[str, bytes]) -> Path:
    """A zip laid out like the mediapipe wheel, holding the given members."""
    wheel = tmp_path / "mediapipe-0.10.14-cp311-cp311-linux_x86_64.whl"
    with zipfile.ZipFile(wheel, "w") as zf:
        for member, data in files.items():
            zf.writestr(member, data)
    return wheel


def test_committed_manifest_agrees_with_the_code():
    manifest = json.loads((REPO / "resources" / "models" / "MANIFEST.json").read_text())
    assert set(manifest["files"]) == set(MODEL_FILES)
    for name, entry in manifest["files"].items():
        assert entry["sha256"] == MODEL_FILES[name].sha256
        assert entry["wheel_path"] == MODEL_FILES[name].wheel_path
        assert entry["size"] == MODEL_FILES[name].size
    assert "Apache License" in (REPO / "resources" / "models" / "LICENSE-mediapipe.txt").read_text()


def test_models_dir_follows_the_environment(tmp_path, monkeypatch):
    monkeypatch.setenv("CLINIC_MODELS_DIR", str(tmp_path))
    assert models_dir() == tmp_path
    monkeypatch.delenv("CLINIC_MODELS_DIR")
    assert models_dir() == REPO / "resources" / "models"


def test_missing_file_names_it_and_the_command(tmp_path):
    with pytest.raises(ModelFilesMissing) as err:
        verify_model_files(tmp_path)
    message = err.value.user_message
    assert "pose_detection.tflite is missing" in message
    assert "clinic-app models install" in message


def test_altered_file_is_caught(tmp_path, real_models):
    for name, path in real_models.items():
        shutil.copyfile(path, tmp_path / name)
    data = bytearray((tmp_path / "pose_landmark_full.tflite").read_bytes())
    data[5000] ^= 0xFF
    (tmp_path / "pose_landmark_full.tflite").write_bytes(bytes(data))
    assert check_model_files(tmp_path) == {
        "pose_detection.tflite": "ok",
        "pose_landmark_full.tflite": "altered",
    }
    with pytest.raises(ModelFilesMissing) as err:
        verify_model_files(tmp_path)
    assert "pose_landmark_full.tflite" in err.value.user_message
    assert "damaged or not the expected version" in err.value.user_message
    assert "clinic-app models install" in err.value.user_message


def test_install_from_a_local_wheel(tmp_path, real_models):
    members = {MODEL_FILES[n].wheel_path: p.read_bytes() for n, p in real_models.items()}
    members["mediapipe-0.10.14.dist-info/LICENSE"] = b"Apache License\nVersion 2.0 (test copy)\n"
    wheel = _wheel_with(tmp_path, members)
    target = tmp_path / "models"
    installed = install_model_files(wheel=wheel, directory=target)
    assert "(test copy)" in (target / "LICENSE-mediapipe.txt").read_text()
    assert set(installed) == set(MODEL_FILES)
    assert verify_model_files(target) == installed
    assert "Apache" in (target / "NOTICE").read_text()
    assert (target / "MANIFEST.json").is_file()
    assert not [p for p in target.iterdir() if p.name.startswith(".")]  # no temporary left


def test_wheel_with_a_wrong_file_leaves_nothing_behind(tmp_path, real_models):
    members = {MODEL_FILES[n].wheel_path: p.read_bytes() for n, p in real_models.items()}
    members[MODEL_FILES["pose_detection.tflite"].wheel_path] = b"not a model"
    wheel = _wheel_with(tmp_path, members)
    target = tmp_path / "models"
    with pytest.raises(InvalidInput, match="sha256 differs"):
        install_model_files(wheel=wheel, directory=target)
    assert not (target / "pose_detection.tflite").exists()
    assert not [p for p in target.iterdir() if p.name.startswith(".")]


def test_cli_check_reports_and_exits_2_when_missing(tmp_path, capsys, real_models):
    assert cli_main(["models", "check", "--dir", str(tmp_path)]) == 2
    out = capsys.readouterr().out
    assert "missing" in out and "clinic-app models install" in out
    for name, path in real_models.items():
        shutil.copyfile(path, tmp_path / name)
    assert cli_main(["models", "check", "--dir", str(tmp_path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["files"] == {n: "ok" for n in MODEL_FILES}


def test_cli_install_with_a_missing_wheel_says_so(tmp_path, capsys):
    assert cli_main(["models", "install", "--wheel", str(tmp_path / "nope.whl")]) == 2
    assert "does not exist" in capsys.readouterr().err
