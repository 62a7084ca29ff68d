"""CRMH model files chosen one by one: stored in the settings with their sha256 by `models set`
and by the Settings page, listed by `models check` as found / missing / wrong shape / wrong
checksum with where to obtain each, and read by processing (which refuses to start with that
list)."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from clinic_app.cli import main
from clinic_app.domain.errors import InvalidInput, ModelFilesMissing
from clinic_app.persistence.repositories import RunRepository
from clinic_app.pose.factory import get_backend
from clinic_app.pose.tracking import TrackerParams
from clinic_app.services import settings as st
from clinic_app.services.model_files import choose_file
from clinic_app.services.processing import ProcessingOptions, process_recording
from tests.conftest import shared_file
from tests.pose.crmh.test_backend import CLIP, RANDOM
from tests.processing.helpers import add_recording, add_session


def _check_json(capsys, *args: str) -> tuple[int, dict[str, dict[str, str]]]:
    capsys.readouterr()
    code = main(["models", "check", "--backend", "crmh", "--json", *args])
    data = json.loads(capsys.readouterr().out)
    return code, {row["file"]: row for row in data["files"]}


def test_a_chosen_file_is_stored_checked_and_caught_when_replaced(crmh_models, tmp_path,
                                                                  capsys) -> None:
    elsewhere = tmp_path / "clinic share" / "body.npz"
    elsewhere.parent.mkdir()
    shutil.copy(crmh_models / "crmh_smpl.npz", elsewhere)
    empty = tmp_path / "models"
    empty.mkdir()
    st.save_settings(st.AppSettings(model_dir=str(empty)))

    assert main(["models", "set", "crmh_smpl.npz", str(elsewhere)]) == 0
    stored = st.load_settings().model_files["crmh_smpl.npz"]
    assert stored.path == str(elsewhere.resolve()) and len(stored.sha256) == 64
    code, rows = _check_json(capsys)
    assert code == 2  # the checkpoint is still missing
    assert rows["crmh_smpl.npz"]["state"] == "found"
    assert rows["crmh_smpl.npz"]["path"] == str(elsewhere.resolve())
    assert rows["crmh_checkpoint.pt"]["state"] == "missing"
    assert "JiangWenPL/multiperson" in rows["crmh_checkpoint.pt"]["where"]

    # another valid body file put in its place: readable, right shapes, not the chosen file
    with np.load(elsewhere) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["v_template"] = arrays["v_template"] + 0.01
    np.savez(elsewhere, **arrays)
    code, rows = _check_json(capsys)
    assert rows["crmh_smpl.npz"]["state"] == "wrong checksum"
    assert "choose it again" in rows["crmh_smpl.npz"]["where"]
    capsys.readouterr()
    main(["models", "check", "--backend", "crmh"])
    assert "crmh_smpl.npz cannot be used (wrong checksum)" in capsys.readouterr().out

    # choosing it again accepts the new file; unset goes back to the (empty) model folder
    assert main(["models", "set", "crmh_smpl.npz", str(elsewhere)]) == 0
    assert _check_json(capsys)[1]["crmh_smpl.npz"]["state"] == "found"
    assert main(["models", "unset", "crmh_smpl.npz"]) == 0
    assert "crmh_smpl.npz" not in st.load_settings().model_files


def test_a_file_of_the_wrong_shape_is_refused_and_nothing_stored(crmh_models, tmp_path) -> None:
    bad = tmp_path / "regressor.npy"
    np.save(bad, np.zeros((9, 100)))
    before = st.AppSettings(model_dir=str(tmp_path))
    with pytest.raises(InvalidInput, match="cannot be used as J_regressor_extra.npy") as refused:
        choose_file(before, get_backend("crmh"), "J_regressor_extra.npy", bad)
    # the file's reason is a sentence of its own: the refusal ends with one full stop
    assert str(refused.value).endswith("provides."), str(refused.value)
    st.save_settings(before)
    assert main(["models", "set", "J_regressor_extra.npy", str(bad)]) != 0
    assert main(["models", "set", "crmh_smpl.npz", str(tmp_path / "absent.npz")]) != 0
    assert main(["models", "set", "weights.bin", str(bad)]) != 0
    assert st.load_settings().model_files == {}


def test_settings_of_version_3_are_upgraded_with_no_chosen_files(tmp_path) -> None:
    path = tmp_path / "settings.json"
    path.write_text(json.dumps({"schema_version": 3, "backend": "crmh"}))
    loaded = st.load_settings(path)
    assert loaded.schema_version == st.SCHEMA_VERSION and loaded.model_files == {}
    path.write_text(json.dumps({"schema_version": st.SCHEMA_VERSION,
                                "model_files": {"crmh_smpl.npz": "not a dict"}}))
    with pytest.raises(InvalidInput, match="choose them again in Settings"):
        st.load_settings(path)


def test_processing_reads_the_chosen_files_and_refuses_a_changed_one(database, crmh_models,
                                                                     tmp_path) -> None:
    chosen = tmp_path / "smpl.npz"
    shutil.copy(crmh_models / "crmh_smpl.npz", chosen)
    empty = tmp_path / "models"
    empty.mkdir()
    settings = choose_file(st.AppSettings(model_dir=str(empty), backend="crmh"),
                           get_backend("crmh"), "crmh_smpl.npz", chosen)
    rec = add_recording(database, add_session(database), shared_file(CLIP))
    opts = ProcessingOptions.from_settings(settings, max_frames=2, estimator=dict(RANDOM),
                                           swap_window_s=0.1,
                                           tracker=TrackerParams(min_new_score=0.0))
    run = process_recording(database, rec.id, options=opts, chunk_frames=2)
    assert run.frames_done == 2 and run.backend == "crmh"

    chosen.write_bytes(chosen.read_bytes()[:-10])  # damaged after it was chosen
    with pytest.raises(ModelFilesMissing) as caught:
        process_recording(database, rec.id, options=opts, again=True)
    assert "crmh_smpl.npz cannot be used (wrong checksum)" in caught.value.user_message
    assert len(RunRepository(database).runs_for_recording(rec.id)) == 1  # no new run


def test_the_settings_page_shows_each_file_and_stores_the_chosen_ones(qtbot, crmh_models,
                                                                      tmp_path) -> None:
    from clinic_app.gui.settings_controller import SettingsController
    from clinic_app.gui.settings_view import SettingsView

    empty = tmp_path / "models"
    empty.mkdir()
    view = SettingsView()
    qtbot.addWidget(view)
    ctl = SettingsController(view, st.AppSettings(model_dir=str(empty)))
    assert set(view.file_rows) >= {"crmh_checkpoint.pt", "crmh_smpl.npz", "SMPL_NEUTRAL.pkl",
                                   "J_regressor_extra.npy", "J_regressor_h36m.npy",
                                   "neutral_smpl_mean_params.h5"}
    checkpoint = view.file_rows["crmh_checkpoint.pt"].state.text()
    assert checkpoint.startswith("missing") and "JiangWenPL/multiperson" in checkpoint
    assert view.file_rows["SMPL_NEUTRAL.pkl"].state.text().startswith("missing")

    bad = tmp_path / "bad.npy"
    np.save(bad, np.zeros(3))
    assert not ctl.choose_file("J_regressor_h36m.npy", str(bad))
    assert "cannot be used" in view.file_rows["J_regressor_h36m.npy"].state.text()
    assert view.file_rows["J_regressor_h36m.npy"].path.text() == ""

    assert ctl.choose_file("crmh_smpl.npz", str(crmh_models / "crmh_smpl.npz"))
    assert view.file_rows["crmh_smpl.npz"].state.text().startswith("found")
    assert view.file_rows["SMPL_NEUTRAL.pkl"].state.text().startswith("not needed")
    saved = ctl.save()
    assert saved is not None
    stored = st.load_settings().model_files
    assert set(stored) == {"crmh_smpl.npz"} and len(stored["crmh_smpl.npz"].sha256) == 64
