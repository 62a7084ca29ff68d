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
