"""The window in European Portuguese: every text through one catalogue (gui.i18n), the language
a setting, numbers with decimal commas and dates as dd/mm/aaaa.

The walk opens every page and dialog of the real window, on a real migrated database with a
child whose session (a Pose2Sim clip) the real model processed through the window's own
queue, and collects every text a user can read: labels, buttons, menus and their actions,
tab texts and tooltips, table headers and cells, group titles, window titles, placeholders,
tooltips, combo items, list items, spin-box suffixes, message boxes, the guide. In Portuguese
none may be an English source text whose translation differs, nor hold a word of an English
word list; in English the same walk finds the English. Screenshots of every page in both
languages go to $CLINIC_SCREENSHOTS/<lang>/ where it is set (Pose2Sim pictures only).
"""

from __future__ import annotations

import ast
import re
import string
from pathlib import Path

import pytest
import shiboken6
from PySide6.QtCore import QPointF
from PySide6.QtWidgets import (
    QAbstractButton,
    QAbstractSpinBox,
    QApplication,
    QComboBox,
    QDateEdit,
    QDoubleSpinBox,
    QGroupBox,
    QLabel,
    QLineEdit,
    QListWidget,
    QMenu,
    QMessageBox,
    QPlainTextEdit,
    QProgressBar,
    QSpinBox,
    QTableWidget,
    QTabWidget,
    QTextBrowser,
    QWidget,
)

from clinic_app.gui import i18n
from clinic_app.language.catalogue_pt import PT
from clinic_app.services import records
from tests.conftest import shared_file
from tests.gui.conftest import screenshot

GUI = Path(__file__).resolve().parents[2] / "clinic_app" / "gui"

#: words of English that are not also Portuguese (nor names of products, formats or keys)
ENGLISH_WORDS = frozenset("""
the and of with for from this that these is are was were be been not yet to at in on or by
an it its their there here what which who whose when where how all any every each some none
patient patients child children therapist therapists session sessions recording recordings
processing processed process height heights camera cameras frame frames people person picture
report notes note date source delete add new open close help quit guide done waiting play
pause speed faces face hide show browse default folder database sample samples distance found
unknown left right choose select save export import review settings cancel file files video
videos first steps step next previous undo store stored keep kept one two both only also more
most than then after before while until again placed place places drag wheel zoom reset
click press pressed drop tip got smoothed floor grid zone therapy seen above below bottom
upwards grows confirm confirmed role roles suggested cue confidence everyone someone else
chair robot poster parent adult nothing being resume interrupted queue finished stopped
starting model loading writing written cannot could should would please error went wrong
""".split())

#: tokens that are the same in both languages (units, formats, names, keys)
NEUTRAL = frozenset("""
ok pdf png mp4 jpg jpeg bmp tif sqlite db fps px mm m s crmh crmh-p opencv kinect powerpoint
ctrl esc f1 x a4 blazepose litert cpu smpl torch jiang et al r² fx fy cx cy hsv
""".split())


def _plain(text: str) -> str:
    """The words of `text` without what is data: paths and file names, `commands`."""
    text = re.sub(r"`[^`]*`|\{[^}]*\}", " ", text)  # commands; a template's fields
    text = re.sub(r"\S*[/\\]\S*", " ", text)  # paths, URLs
    text = re.sub(r"\S+\.(mp4|sqlite3?|pdf|png|db|ini|log)\b", " ", text)
    return text.replace("&", "")


def _words(text: str) -> list[str]:
    return re.findall(r"[^\W\d_]+", _plain(text).lower())


class Walk:
    """Every readable text of the widgets visited, with where it was seen."""

    def __init__(self) -> None:
        self.texts: list[tuple[str, str]] = []

    def add(self, where: str, text: str | None) -> None:
        if text and text.strip():
            self.texts.append((where, text))

    def widget(self, root: QWidget, where: str) -> None:
        for w in [root, *root.findChildren(QWidget)]:
            name = f"{where}/{type(w).__name__}"
            if w.isWindow():
                self.add(name + ".windowTitle", w.windowTitle())
            self.add(name + ".toolTip", w.toolTip())
            if isinstance(w, QLabel):
                self.add(name, w.text())
            elif isinstance(w, QAbstractButton):
                self.add(name, w.text())
            elif isinstance(w, QGroupBox):
                self.add(name + ".title", w.title())
            elif isinstance(w, QLineEdit):
                self.add(name + ".placeholder", w.placeholderText())
            elif isinstance(w, QPlainTextEdit):
                self.add(name + ".placeholder", w.placeholderText())
            elif isinstance(w, QComboBox):
                for i in range(w.count()):
                    self.add(f"{name}[{i}]", w.itemText(i))
            elif isinstance(w, QTabWidget):
                for i in range(w.count()):
                    self.add(f"{name}.tab[{i}]", w.tabText(i))
                    self.add(f"{name}.tabToolTip[{i}]", w.tabToolTip(i))
            elif isinstance(w, QTableWidget):
                for c in range(w.columnCount()):
                    head = w.horizontalHeaderItem(c)
                    if head is not None:
                        self.add(f"{name}.header[{c}]", head.text())
                        self.add(f"{name}.header[{c}].toolTip", head.toolTip())
                    for r in range(w.rowCount()):
                        item = w.item(r, c)
                        if item is not None:
                            self.add(f"{name}[{r},{c}]", item.text())
                            self.add(f"{name}[{r},{c}].toolTip", item.toolTip())
            elif isinstance(w, QListWidget):
                for i in range(w.count()):
                    self.add(f"{name}[{i}]", w.item(i).text())
                    self.add(f"{name}[{i}].toolTip", w.item(i).toolTip())
            elif isinstance(w, QProgressBar):
                self.add(name + ".format", w.format())
            elif isinstance(w, QTextBrowser):
                self.add(name, w.toPlainText())
            if isinstance(w, QMessageBox):
                self.add(name + ".text", w.text())
            if isinstance(w, (QSpinBox, QDoubleSpinBox)):
                self.add(name + ".suffix", w.suffix())
                self.add(name + ".special", w.specialValueText())
            if isinstance(w, QMenu):
                self.menu(w, name)
            for action in w.actions():
                self.add(f"{name}.action", action.text())

    def menu(self, menu: QMenu, where: str) -> None:
        for action in menu.actions():
            self.add(f"{where}.action", action.text())
            if action.menu() is not None:
                self.menu(action.menu(), where + "/" + action.text())


def untranslated(texts: list[tuple[str, str]]) -> list[str]:
    """The texts a Portuguese window must not show: an English source whose translation
    differs, or a text with an English word."""
    changed = {en.strip() for en, pt in PT.items() if en.strip() != pt.strip()}
    out = []
    for where, text in texts:
        for line in text.splitlines():
            line = line.strip()
            english = sorted(set(_words(line)) & ENGLISH_WORDS)
            if line in changed or english:
                out.append(f"{where}: {line!r} (English: {english or 'the source text'})")
    return out


@pytest.fixture
def language(request):
    """The GUI language of the test (built before the window); English again afterwards."""
    i18n.apply_language(request.param)
    yield request.param
    i18n.apply_language("en")


def _clinic_data(database):
    records.register_patient(database, "C017", "child", birth_year_month="2019-05", sex="female",
                             notes="prefere o robô")
    records.register_patient(database, "T04", "therapist")
    records.add_height(database, "C017", "2026-01-10", 1.125)
    session = records.create_session(database, "C017", "T04", "2026-02-02",
                                     activity="jogo de imitação")
    rec = records.import_recording(database, session.id, shared_file("pose2sim/multi_cam01.mp4"))
    records.add_camera(database, "sala1", width=rec.width, height=rec.height)
    return rec


def walk_every_page(window, database, qtbot, lang: str) -> list[tuple[str, str]]:
    """Visit every page and dialog of `window` (built in `lang`), screenshots on the way."""
    walk = Walk()
    rec = _clinic_data(database)
    w = window
    w.refresh_all()

    def shot(widget, name):
        screenshot(widget, f"{lang}/{name}")

    # processing, through the window's own queue (the real model, on a thread, 20 frames)
    w.settings = w.settings.replace(processing_runner="thread", language=lang)
    w.extra_processing_options = {"max_frames": 20, "max_long_side": 640}
    with qtbot.waitSignal(w.processing.run_finished, timeout=300_000):
        assert w.processing.enqueue(rec.id)
    qtbot.waitUntil(lambda: not w.processing.queue.is_busy(), timeout=60_000)

    w.patients.select("C017")
    w.patients_view.heights.selectRow(0)
    w.show_page("patients")
    walk.widget(w, "main window")
    walk.menu(w.menuBar().actions()[0].menu(), "menu")
    walk.menu(w.menuBar().actions()[1].menu(), "menu")
    walk.add("status bar", w.statusBar().currentMessage().split(":")[0])
    shot(w, "1-patients")
    w.show_page("sessions")
    w.sessions.select_child("C017")
    shot(w, "2-sessions")
    w.show_page("processing")
    shot(w, "3-processing")
    walk.widget(w.processing_view, "processing")
    w.sessions.review_requested.emit(records.get_recording(database, rec.id))
    qtbot.waitUntil(lambda: w.review_view.video.image_index == 0, timeout=20_000)
    w.review.show_frame(10)
    qtbot.waitUntil(lambda: w.review_view.video.image_index == 10, timeout=20_000)
    walk.widget(w.review_view, "review")
    walk.add("review/3d legend", "\n".join(w.review_view.view3d.legend()))
    walk.add("review/top legend", "\n".join(w.review_view.top_view.legend()))
    shot(w, "4-review")
    menu = w.review.roles.ask(w.review.series[0].track_id, QPointF(10, 10))
    walk.widget(menu, "click menu")
    menu.close()
    w.show_page("calibration")
    w.calibration.refresh()
    for i in range(w.calibration_view.tabs.count()):
        w.calibration_view.tabs.setCurrentIndex(i)
        shot(w, f"5-calibration-{i + 1}")
    walk.widget(w.calibration_view, "calibration")

    def dialog(d, name):
        qtbot.waitExposed(d)
        walk.widget(d, name)
        shot(d, f"dialog-{name}")
        d.close()

    dialog(w.patients.open_new_patient_dialog(), "new-patient")
    dialog(w.patients.open_add_height_dialog(), "add-height")
    dialog(w.patients.open_correct_height_dialog(), "correct-height")
    dialog(w.patients.report_dialog(), "report")
    w.show_page("sessions")
    dialog(w.sessions.open_new_session_dialog(), "new-session")
    dialog(w.sessions.open_import_preview(str(shared_file("pose2sim/multi_cam01.mp4"))),
           "import")
    dialog(w.sessions.open_set_camera_dialog(), "set-camera")
    settings = w.open_settings()
    dialog(settings.view, "settings")
    dialog(settings.open_suit_picker(str(shared_file("pose2sim/multi_cam01.mp4"))), "suit")
    dialog(w.show_guide(), "guide")
    w.show_shortcuts()
    dialog(w.shortcuts_box, "shortcuts")
    who = w.review.confirm_roles()
    dialog(who.view, "who-is-who")
    from clinic_app.gui.errors import open_boxes

    w.sessions_view.recordings.clearSelection()
    w.sessions_view.recordings.setCurrentCell(-1, -1)
    w.sessions_view.review_button.click()  # no recording selected: an error box
    boxes = open_boxes()
    assert boxes, "no error box was shown"
    dialog(boxes[-1], "error")
    return walk.texts


@pytest.mark.slow
@pytest.mark.parametrize("language", ["pt", "en"], indirect=True)
def test_every_page_and_dialog_speaks_the_language(language, window, database, qtbot):
    texts = walk_every_page(window, database, qtbot, language)
    assert len(texts) > 300, "the walk saw too little to judge"
    joined = "\n".join(t for _w, t in texts)
    if language == "pt":
        assert untranslated(texts) == []
        for word in ("Pacientes", "Sessões", "Processamento", "Revisão", "Calibração",
                     "Guardar", "Cancelar", "Criança", "Terapeuta", "Quem é quem"):
            assert word in joined
        assert "02/02/2026" in joined and "2026-02-02" not in joined  # pt-PT dates
        assert "1,125" in joined  # the height, with a decimal comma
    else:
        assert "Patients" in joined and "Who is who" in joined and "2026-02-02" in joined
        # the English window has the English of every text the catalogue translates
        shown = {line.strip() for _w, t in texts for line in t.splitlines()}
        assert {"Save notes", "Resume interrupted", "Hide faces", "Fit focal model",
                "Add checkerboard photos\u2026", "Confirm roles"} <= shown
        assert untranslated(texts) != []  # the check does see English


# --- the catalogue ----------------------------------------------------------------------------


def _gui_texts() -> dict[str, str]:
    """Every literal the GUI passes to tr() or marks with N_(), with the module it is in."""
    out: dict[str, str] = {}
    for path in sorted(GUI.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                    and node.func.id in ("tr", "N_") and node.args):
                arg = node.args[0]
                if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                    out.setdefault(arg.value, path.name)
                else:
                    assert node.func.id == "tr" and not isinstance(arg, ast.JoinedStr), (
                        f"{path.name}:{node.lineno}: translate a literal, not an f-string")
    return out


def _fields(text: str) -> set[str]:
    return {f for _lit, f, _spec, _conv in string.Formatter().parse(text) if f}


def test_every_gui_text_has_its_portuguese_with_the_same_fields():
    texts = _gui_texts()
    missing = [f"{where}: {t!r}" for t, where in texts.items() if t not in PT]
    assert missing == []
    unused = [t for t in PT if t not in texts]
    assert unused == [], "catalogue entries no GUI text uses"
    wrong = [t for t in texts if _fields(t) != _fields(PT[t])]
    assert wrong == []
    english = [t for t, pt in PT.items() if set(_words(pt)) & ENGLISH_WORDS]
    assert english == []


def test_the_processing_states_of_the_core_are_all_translated():
    from clinic_app.domain.overview import STATE_WORDS
    from clinic_app.gui.words import STATES, state_text

    assert set(STATES) == set(STATE_WORDS.values())
    i18n.set_language("pt")
    try:
        assert state_text(None) == "ainda não processada" and state_text("done") == "processada"
    finally:
        i18n.set_language("en")


def test_numbers_and_dates_in_portuguese():
    import datetime as dt

    i18n.set_language("pt")
    try:
        assert i18n.number(1.125, 3) == "1,125" and i18n.number(-0.001, 1) == "0,0"
        assert i18n.date_text(dt.date(2026, 3, 2)) == "02/03/2026"
        assert i18n.tr("{done} of {total} processed", done=2, total=3) == "2 de 3 processadas"
    finally:
        i18n.set_language("en")
    assert i18n.number(1.125, 3) == "1.125" and i18n.date_text(dt.date(2026, 3, 2)) == "2026-03-02"


# --- the setting --------------------------------------------------------------------------------


def test_language_is_a_setting_stored_and_checked(saved_settings):
    from clinic_app.domain.errors import InvalidInput
    from clinic_app.services import settings as st

    assert st.load_settings().language == "en"
    st.save_settings(st.AppSettings(language="pt"))
    assert st.load_settings().language == "pt"
    st.settings_path().write_text('{"schema_version": 3, "language": "fr"}', encoding="utf-8")
    with pytest.raises(InvalidInput, match="language"):
        st.load_settings()


def test_choosing_portuguese_in_settings_rebuilds_the_window_in_portuguese(database, qtbot):
    from clinic_app.gui import app
    from clinic_app.gui.main_window import MainWindow
    from clinic_app.services import settings as st

    window = MainWindow(database)  # not the fixture's: the rebuild deletes the old window
    window.show()
    app.follow_language(window)
    window.show_page("sessions")
    ctl = window.open_settings()
    assert ctl.view.language.itemText(ctl.view.language.currentIndex()) == "English"
    ctl.view.language.setCurrentIndex(ctl.view.language.findData("pt"))
    try:
        ctl.save()
        qtbot.waitUntil(lambda: app.shown[0] is not window, timeout=5000)
        new = app.shown[0]
        assert st.load_settings().language == "pt" and i18n.language() == "pt"
        assert new.tabs.tabText(0) == "Pacientes" and new.tabs.currentIndex() == 1
        assert new.windowTitle().startswith("Aplicação clínica")
        qtbot.waitUntil(lambda: not shiboken6.isValid(window), timeout=5000)  # old one gone
        # a spin box shows a decimal comma once Qt's locale is Portuguese
        new.show_page("calibration")
        assert "1,700" in new.calibration_view.height_m.text()
        # and back to English
        ctl = new.open_settings()
        ctl.view.language.setCurrentIndex(ctl.view.language.findData("en"))
        ctl.save()
        qtbot.waitUntil(lambda: app.shown[0] is not new, timeout=5000)
        assert app.shown[0].tabs.tabText(0) == "Patients"
    finally:
        i18n.apply_language("en")
        last = app.shown.pop()
        if shiboken6.isValid(last):
            last.close()
            last.deleteLater()
        QApplication.processEvents()


def test_a_language_change_waits_for_the_next_start_while_processing(window, qtbot, monkeypatch):
    from clinic_app.gui import app

    app.follow_language(window)
    monkeypatch.setattr(window.processing.queue, "is_busy", lambda: True)
    ctl = window.open_settings()
    ctl.view.language.setCurrentIndex(ctl.view.language.findData("pt"))
    ctl.save()
    QApplication.processEvents()
    assert app.shown[0] is window and i18n.language() == "en"
    assert "next start" in window.statusBar().currentMessage()
    app.shown.clear()


def test_the_date_fields_follow_the_language(qtbot):
    from clinic_app.gui.patients_view import HeightDialog

    i18n.apply_language("pt")
    try:
        d = HeightDialog()
        qtbot.addWidget(d)
        assert d.date.displayFormat() == "dd/MM/yyyy" and isinstance(d.date, QDateEdit)
        assert d.height_m.text() == "1,200 m" and isinstance(d.height_m, QAbstractSpinBox)
        assert d.windowTitle() == "Acrescentar altura"
    finally:
        i18n.apply_language("en")
