"""GUI test helpers: the main window on a real migrated database, and screenshots."""

from __future__ import annotations

import os
from pathlib import Path

import pytest


@pytest.fixture
def window(qtbot, database):
    """The main window on a fresh SQLite database migrated to head."""
    from clinic_app.gui.main_window import MainWindow

    w = MainWindow(database)
    if not database.is_sqlite:
        # the PostgreSQL test database lives in a per-test schema set by connect arguments,
        # which a child process opening the URL would not see: process on a thread there
        w.settings = w.settings.replace(processing_runner="thread")
    qtbot.addWidget(w)
    w.resize(1280, 820)
    w.show()
    yield w
    w.processing.queue.cancel_all()
    w.processing.queue.wait(60_000)


def screenshot(widget, name: str) -> Path | None:
    """Write `widget` as <name>.png into $CLINIC_SCREENSHOTS when it is set (for reviewers)."""
    folder = os.environ.get("CLINIC_SCREENSHOTS")
    if not folder:
        return None
    path = Path(folder) / f"{name}.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    assert widget.grab().save(str(path)), f"could not write {path}"
    return path
