"""The command line and the desktop application open the same clinic (database, model folder)
for the same settings: a record made in one is seen by the other."""

from __future__ import annotations

import json
from pathlib import Path

from clinic_app.services.clinic import Clinic
from tests.services.test_clinic import _cli


def test_a_record_made_on_the_command_line_is_seen_by_the_gui(saved_settings, capsys, qtbot,
                                                              monkeypatch):
    """CLI writes, then the GUI is started the way `clinic-app gui` starts it, and reads."""
    import logging
    import sys
    import threading

    from clinic_app.gui import app as gui_app

    assert _cli(capsys, "patients", "add", "C-CLI", "--role", "child")[0] == 0
    windows = []
    real_create = gui_app.create_window
    monkeypatch.setattr(gui_app, "create_window",
                        lambda clinic, **kw: windows.append(real_create(clinic, **kw)) or windows[-1])
    monkeypatch.setattr(sys, "excepthook", sys.excepthook)
    monkeypatch.setattr(threading, "excepthook", threading.excepthook)
    handlers = list(logging.getLogger().handlers)
    try:
        assert gui_app.run_app(None, quit_after_s=0.2) == 0
    finally:
        for h in set(logging.getLogger().handlers) - set(handlers):
            logging.getLogger().removeHandler(h)
            h.close()
    (window,) = windows
    assert Path(window.db.url.removeprefix("sqlite:///")) == Path(saved_settings.database_url).resolve()
    assert window.clinic.model_dir == Path(saved_settings.model_dir).resolve()
    window.patients.refresh()
    assert "C-CLI" in window.patients.codes()


def test_a_record_made_in_the_gui_is_seen_by_the_command_line(saved_settings, capsys, qtbot):
    """The GUI's clinic (opened as `clinic-app gui` opens it) writes; the CLI lists it."""
    from clinic_app.gui.main_window import MainWindow

    clinic = Clinic.open()  # what gui.app.run_app(None) opens
    try:
        window = MainWindow(clinic)
        qtbot.addWidget(window)
        window.patients.create_patient("C-GUI", "child", "2020-02")
    finally:
        clinic.close()
    code, out, err = _cli(capsys, "patients", "list", "--json")
    assert code == 0, err
    assert [p["code"] for p in json.loads(out)] == ["C-GUI"]


def test_the_settings_dialog_offers_the_clinics_backends_and_processing_follows(
        nobody_backend, window):
    ctl = window.open_settings()
    v = ctl.view
    names = [v.backend.itemData(i) for i in range(v.backend.count())]
    assert names[0] == "blazepose" and nobody_backend in names
    assert window.processing_options().backend == "blazepose"
    v.backend.setCurrentIndex(v.backend.findData(nobody_backend))
    saved = ctl.save()
    assert saved is not None and saved.backend == nobody_backend
    assert window.processing_options().backend == nobody_backend  # the next job runs it
