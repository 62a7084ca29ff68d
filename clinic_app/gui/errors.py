"""Errors the user sees: one plain sentence, the technical details folded away.

`show_error` is DeepLabCut's `show_task_error`: a ClinicError shows its `user_message` with
`details` behind "Show Details..."; anything else is logged with its traceback and shown as a
sentence saying it was logged. `Cancelled` is never shown. `install_excepthooks` replaces
`sys.excepthook` and `threading.excepthook` so an uncaught exception is logged and then shown,
never a silent exit (napari).
"""

from __future__ import annotations

import logging
import sys
import threading
import traceback
from collections.abc import Callable
from pathlib import Path

from PySide6.QtCore import QObject, Qt, Signal
from PySide6.QtWidgets import QApplication, QDialog, QMessageBox, QWidget

from clinic_app.domain.errors import Cancelled, ClinicError
from clinic_app.gui.i18n import N_, error_text, name_buttons, tr

log = logging.getLogger(__name__)

UNEXPECTED = N_(
    "Something unexpected went wrong. Nothing half-written was kept. The details were written "
    "to the log file {log}; please send it to your support contact."
)
#: the title of the application's message boxes
APP_TITLE = N_("Clinic app")


def describe(exc: BaseException, log_file: Path | str | None = None) -> tuple[str, str]:
    """(sentence for the user in the window's language, technical details) for any exception."""
    if isinstance(exc, ClinicError):
        return error_text(exc), exc.details or ""
    details = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    return tr(UNEXPECTED, log=log_file or tr("(no log file)")), details


def error_box(parent: QWidget | None, exc: BaseException, title: str | None = None) -> QMessageBox:
    """The message box for `exc`, not yet shown (tests read it; `show_error` runs it)."""
    text, details = describe(exc, _log_file())
    box = QMessageBox(parent)
    box.setIcon(QMessageBox.Icon.Warning if isinstance(exc, ClinicError) else QMessageBox.Icon.Critical)
    box.setWindowTitle(title or tr(APP_TITLE))
    box.setText(text)
    box.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
    if details:
        box.setDetailedText(details)
    box.setStandardButtons(QMessageBox.StandardButton.Ok)
    return name_buttons(box)


#: The last error shown, for tests and the status bar (text, details).
last_shown: list[tuple[str, str]] = []


def show_error(parent: QWidget | None, exc: BaseException, title: str | None = None) -> None:
    """Show `exc` to the user (modal); silent on Cancelled; logs what is not a ClinicError."""
    if isinstance(exc, Cancelled):
        return
    if not isinstance(exc, ClinicError):
        log.error("unexpected error", exc_info=(type(exc), exc, exc.__traceback__))
    box = error_box(parent, exc, title)
    last_shown.append((box.text(), box.detailedText()))
    del last_shown[:-20]
    # open(), not exec(): modal for the user, but the event loop (and processing) keeps running
    open_boxes()
    _open_boxes.append(box)
    box.finished.connect(lambda _r, b=box: _open_boxes.remove(b) if b in _open_boxes else None)
    box.open()


_open_boxes: list[QMessageBox] = []


def accept_when_done(dialog: QDialog, action: Callable[[], object]) -> None:
    """Run a dialog's action; close the dialog when it worked.

    A ClinicError's sentence is shown in the dialog's own `error` label, so the user can
    correct the field and press OK again; anything else is shown as an error box.
    """
    try:
        action()
    except ClinicError as exc:
        dialog.error.setText(error_text(exc))  # type: ignore[attr-defined]
        return
    except Exception as exc:  # noqa: BLE001 - shown to the user, never a silent failure
        show_error(dialog, exc)
        return
    dialog.accept()


def open_boxes() -> list[QMessageBox]:
    """The error boxes still on screen (those deleted with their window are dropped)."""
    import shiboken6

    _open_boxes[:] = [b for b in _open_boxes if shiboken6.isValid(b)]
    return list(_open_boxes)
_LOG_FILE: list[Path] = []


def _log_file() -> Path | None:
    return _LOG_FILE[0] if _LOG_FILE else None


class _Notifier(QObject):
    """Hands an exception from any thread to the main thread to be shown."""

    raised = Signal(object)


_notifier: _Notifier | None = None


def install_excepthooks(log_file: Path | None = None) -> None:
    """Log every uncaught exception (main thread or worker) and show it on the main thread."""
    global _notifier
    if log_file is not None:
        from clinic_app.io.private import private_log_handler

        # 0600 in a 0700 folder: a traceback may name a file of a child's session
        logging.getLogger().addHandler(private_log_handler(log_file))
        _LOG_FILE[:] = [log_file]
    _notifier = _Notifier()
    _notifier.raised.connect(lambda exc: show_error(QApplication.activeWindow(), exc))

    def hook(exc_type, exc, tb) -> None:
        if issubclass(exc_type, KeyboardInterrupt):
            sys.__excepthook__(exc_type, exc, tb)
            return
        log.critical("uncaught exception", exc_info=(exc_type, exc, tb))
        if _notifier is not None:
            _notifier.raised.emit(exc)

    def thread_hook(args: threading.ExceptHookArgs) -> None:
        if args.exc_value is not None:
            hook(args.exc_type, args.exc_value, args.exc_traceback)

    sys.excepthook = hook
    threading.excepthook = thread_hook
