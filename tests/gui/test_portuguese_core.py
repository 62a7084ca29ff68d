"""In a Portuguese window, the sentences that come from the core are Portuguese too: real errors
provoked through the window (a missing file, a file that is no video, a duplicate patient code,
a height out of range, a report of a child with nothing processed) and the progress of a real
processing run (the real model in its child process, on a real clip).

The core raises English templates with fields (domain.sentence.Sentence); the window shows them
through the one catalogue (clinic_app.language). Each test reads the text the user sees (the
error box, the dialog's error line, the processing page's detail line) and compares it with
the Portuguese sentence written out in full here.
"""

from __future__ import annotations

import datetime as dt

import pytest

from clinic_app.gui import errors, i18n
from clinic_app.services import records
from tests.conftest import shared_file
from tests.gui.conftest import screenshot
from tests.gui.test_portuguese import ENGLISH_WORDS, _words


@pytest.fixture
def portuguese():
    i18n.apply_language("pt")
    yield
    i18n.apply_language("en")


def _no_english(text: str) -> None:
    english = [w for w in _words(text) if w in ENGLISH_WORDS]
    assert not english, f"English words {english} in {text!r}"


def _people(window) -> None:
    p = window.patients
    p.create_patient("C017", "child", "2019-04")
    p.add_height(dt.date(2026, 1, 5), 1.14)
    p.create_patient("T02", "therapist")


def _session(window) -> None:
    window.sessions.select_child("C017")
    window.sessions.create_session("T02", dt.date(2026, 3, 2))


def _shown_after(before: int) -> str:
    assert len(errors.last_shown) == before + 1
    return errors.last_shown[-1][0]


def test_a_missing_recording_file_is_said_in_portuguese(portuguese, window, tmp_path, database):
    _people(window)
    _session(window)
    gone = tmp_path / "sessao.mp4"
    before = len(errors.last_shown)
    assert window.sessions.open_import_preview(str(gone)) is None
    text = _shown_after(before)
    assert text == f"A gravação {gone} não existe; verifique o nome do ficheiro e a pasta."
    _no_english(text)
    assert errors.open_boxes()[-1].text() == text  # the box on screen
    screenshot(errors.open_boxes()[-1], "pt/error_missing_recording")
    assert records.list_recordings(database) == []


def test_a_file_that_is_no_video_is_said_in_portuguese(portuguese, window, tmp_path, database):
    _people(window)
    _session(window)
    fake = tmp_path / "notas.mp4"
    fake.write_text("isto não é um vídeo\n" * 200, encoding="utf-8")
    before = len(errors.last_shown)
    assert window.sessions.open_import_preview(str(fake)) is None
    text = _shown_after(before)
    assert text == ("notas.mp4 não é um vídeo que esta aplicação consiga ler (esperava-se, por "
                    "exemplo, .mp4 ou .avi).")
    _no_english(text)
    assert records.list_recordings(database) == []


def test_the_error_box_of_a_core_error_is_portuguese(portuguese, qtbot):
    from clinic_app.domain.errors import RecordingError

    exc = RecordingError("The recording {p} is empty (0 bytes).", p="/videos/vazio.mp4",
                         details="st_size == 0")
    box = errors.error_box(None, exc)
    qtbot.addWidget(box)
    assert box.text() == "A gravação /videos/vazio.mp4 está vazia (0 bytes)."
    assert box.windowTitle() == "Aplicação clínica" and box.detailedText() == "st_size == 0"
    assert exc.user_message == "The recording /videos/vazio.mp4 is empty (0 bytes)."  # the CLI's


def test_a_duplicate_patient_code_is_refused_in_portuguese(portuguese, window, database):
    _people(window)
    d = window.patients.open_new_patient_dialog()
    d.code.setText("C017")
    d.buttons.accepted.emit()
    assert d.isVisible()
    assert d.error.text() == ("Já existe um paciente com o código «C017»; escolha outro código "
                              "ou use o registo existente.")
    _no_english(d.error.text())
    assert len(records.list_patients(database)) == 2


def test_a_height_out_of_range_is_refused_in_portuguese(portuguese, window, database):
    _people(window)
    window.patients.select("C017")
    d = window.patients.open_add_height_dialog()
    d.height_m.setValue(2.45)
    d.buttons.accepted.emit()
    assert d.isVisible()
    text = d.error.text()
    assert text.startswith("Uma altura de 2,45 m está fora do intervalo aceite de 0,50 a 2,30 m")
    _no_english(text)
    assert len(records.list_heights(database, "C017")) == 1


def test_a_report_with_nothing_processed_says_why_in_portuguese(portuguese, window, qtbot,
                                                                 tmp_path):
    _people(window)
    window.patients.select("C017")
    before = len(errors.last_shown)
    handle = window.patients.export_report(str(tmp_path / "relatorio.pdf"))
    with qtbot.waitSignal(handle.failed, timeout=60_000):
        pass
    qtbot.waitUntil(lambda: len(errors.last_shown) > before)
    text = errors.last_shown[-1][0]
    assert text == ("Ainda não há nada a relatar para C017: nenhuma sessão tem uma gravação "
                    "processada. Importe uma gravação e processe-a primeiro (clinic-app "
                    "recordings import e depois clinic-app process).")
    assert not (tmp_path / "relatorio.pdf").exists()


@pytest.mark.slow
def test_the_progress_of_a_real_run_is_shown_in_portuguese(portuguese, window, qtbot, database):
    """The real model in the processing child process: its progress sentences cross the pipe
    with their templates and the processing page shows them in Portuguese."""
    _people(window)
    _session(window)
    window.sessions.import_recording(str(shared_file("pose2sim/multi_cam01.mp4")))
    window.extra_processing_options = {"max_long_side": 640, "max_frames": 30,
                                       "chunk_frames": 10}
    q = window.processing.queue
    details: list[str] = []

    def seen(_progress) -> None:
        details.append(window.processing_view.detail.text())
        if len(details) == 3:
            screenshot(window.processing_view, "pt/processing_progress")

    q.job_progress.connect(seen)
    with qtbot.waitSignal(q.job_succeeded, timeout=180_000):
        window.sessions_view.process_button.click()
    said = [d.split("  \u00b7  ")[-1] for d in details if "  \u00b7  " in d]
    frames = [s for s in said if s.startswith("Imagem ") and " de 30" in s]
    assert frames, details  # "Imagem 5 de 30", ... from the pipeline's "Frame {frame} of {total}"
    assert any(s.startswith("Imagens guardadas até à ") for s in said) or \
        any(s.startswith("Concluído: 30 imagens") for s in said), said
    for text in said:
        _no_english(text)
        assert "Frame" not in text and "Saved" not in text and "Done" not in text


# --- the CRMH model files on the Settings page, and a failed run's reason ----------------------

CRMH_REPO_PT = ("o repositório dos autores do CRMH (https://github.com/JiangWenPL/multiperson, "
                "README: a pasta data e o modelo pré-treinado)")


def _settings_walk(view) -> list[tuple[str, str]]:
    from tests.gui.test_portuguese import Walk

    walk = Walk()
    walk.widget(view, "settings")
    return walk.texts


def test_the_crmh_model_files_are_said_in_portuguese_on_the_settings_page(portuguese, qtbot,
                                                                          tmp_path):
    """Every CRMH file missing, then the converted body chosen (found; the .pkl and its
    companions then not needed), a file of the wrong arrays refused, and a chosen file damaged
    afterwards: each row's state and where to obtain the file in Portuguese, none hidden."""
    import numpy as np

    from clinic_app.gui.settings_controller import SettingsController
    from clinic_app.gui.settings_view import SettingsView
    from clinic_app.services import settings as st
    from tests.gui.test_portuguese import untranslated
    from tests.pose.crmh.smpl_maker import make_smpl_arrays, write_crmh_models, write_smpl_pkl

    empty = tmp_path / "models"
    empty.mkdir()
    view = SettingsView()
    qtbot.addWidget(view)
    ctl = SettingsController(view, st.AppSettings(model_dir=str(empty)))
    rows = view.file_rows
    assert rows["crmh_checkpoint.pt"].state.text() == (
        f"em falta: {empty / 'crmh_checkpoint.pt'} (onde o obter: o modelo CRMH pré-treinado, "
        f"com o nome crmh_checkpoint.pt (fonte: {CRMH_REPO_PT}))")
    assert rows["SMPL_NEUTRAL.pkl"].state.text() == (
        f"em falta: {empty / 'SMPL_NEUTRAL.pkl'} (onde o obter: o modelo SMPL neutro de "
        "https://smpl.is.tue.mpg.de (ou o SMPL_NEUTRAL.pkl do SMPLify), com o nome "
        "SMPL_NEUTRAL.pkl)")
    assert rows["J_regressor_h36m.npy"].state.text().endswith(f"(onde o obter: {CRMH_REPO_PT})")
    missing = _settings_walk(view)
    assert untranslated(missing) == []

    bad = tmp_path / "bad.npy"
    np.save(bad, np.zeros(3))
    assert not ctl.choose_file("J_regressor_h36m.npy", str(bad))
    refused = rows["J_regressor_h36m.npy"].state.text()
    assert refused.startswith(f"Não é possível usar {bad} como J_regressor_h36m.npy: "
                              "J_regressor_h36m.npy não pode ser usado (forma errada): bad.npy "
                              "devia ser um regressor de articulações (17, 6890), mas a sua "
                              "forma é (3,)"), refused

    (tmp_path / "source").mkdir()
    source = write_crmh_models(tmp_path / "source", write_smpl_pkl(
        tmp_path / "SMPL_NEUTRAL.pkl", make_smpl_arrays()))
    chosen = tmp_path / "corpo.npz"
    chosen.write_bytes((source / "crmh_smpl.npz").read_bytes())
    assert ctl.choose_file("crmh_smpl.npz", str(chosen))
    assert rows["crmh_smpl.npz"].state.text() == f"encontrado: {chosen}"
    assert rows["SMPL_NEUTRAL.pkl"].state.text() == (
        "não é preciso: os ficheiros encontrados ao lado fazem as suas vezes")
    present = _settings_walk(view)
    assert untranslated(present + [("refused", refused)]) == []

    chosen.write_bytes(chosen.read_bytes()[:-10])  # damaged after it was chosen
    ctl.refresh_files()
    damaged = rows["crmh_smpl.npz"].state.text()
    assert damaged.startswith(f"soma de verificação errada: {chosen} (o seu sha256 ")
    assert damaged.endswith("que tinha quando foi escolhido (substituído ou danificado desde "
                            "então); escolha-o novamente se o novo ficheiro estiver correto)")
    assert untranslated(_settings_walk(view)) == []
    screenshot(view, "pt/settings_model_files")


def test_the_crmh_files_error_kept_as_text_reads_back_in_portuguese(portuguese, tmp_path):
    """ModelFilesMissing lists every file (a sentence per file, joined): the same Portuguese
    from the live error and from its English text as a run would keep it."""
    from pathlib import Path

    from clinic_app import language
    from clinic_app.domain.errors import ModelFilesMissing
    from clinic_app.pose.crmh.files import require_crmh_files

    with pytest.raises(ModelFilesMissing) as caught:
        require_crmh_files(Path("/nenhures"))
    live = i18n.error_text(caught.value)
    assert live.startswith("O modelo CRMH não pode arrancar: crmh_checkpoint.pt não está em "
                           "/nenhures (onde o obter: o modelo CRMH pré-treinado, com o nome "
                           f"crmh_checkpoint.pt (fonte: {CRMH_REPO_PT})); SMPL_NEUTRAL.pkl não "
                           "está em /nenhures (onde o obter: o modelo SMPL neutro de ")
    assert live.count("não está em /nenhures") == 5
    assert i18n.core_message(str(caught.value.user_message)) == live
    assert language.parse(str(caught.value.user_message))[0].startswith("The CRMH backend")
    _no_english(live)


def test_a_failed_run_says_why_in_portuguese_on_the_sessions_page(portuguese, window, tmp_path,
                                                                  database):
    """A real failed run (a text file saved under the video's name, processed): the run keeps
    the English sentence; the Sessions page shows it in Portuguese under the recordings and
    in the row's tooltip, beside the state "processamento falhou"."""
    import shutil

    from clinic_app import language
    from clinic_app.domain.errors import RecordingError
    from clinic_app.services.processing import ProcessingOptions, process_recording
    from tests.gui.test_portuguese import Walk, untranslated

    _people(window)
    _session(window)
    copy = tmp_path / "sessao.mp4"
    shutil.copyfile(shared_file("pose2sim/single_cam01.mp4"), copy)
    window.sessions.import_recording(str(copy))
    rec = window.sessions.recordings()[0]
    copy.write_text("Notas da terapeuta, guardadas com o nome do vídeo.\n")
    with pytest.raises(RecordingError) as caught:
        process_recording(database, rec.id, options=ProcessingOptions())
    window.refresh_all()
    window.show_page("sessions")
    window.sessions.select_child("C017")
    view = window.sessions_view
    expected = language.translate("pt", caught.value.user_message)
    assert expected != caught.value.user_message
    assert view.failure.isVisibleTo(view)
    assert view.failure.text() == f"O processamento falhou: {expected}"
    assert view.recordings.item(0, 4).text() == "o processamento falhou"
    assert view.recordings.item(0, 0).toolTip().endswith(f"O processamento falhou: {expected}")
    walk = Walk()
    walk.widget(view, "sessions")
    assert untranslated(walk.texts) == []
    _no_english(view.failure.text())
    screenshot(view, "pt/sessions_failed_run")
