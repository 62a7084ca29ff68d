"""The window's words in English or European Portuguese: one catalogue, keyed by the English.

Every text the GUI shows goes through `tr("English text", **fields)`; in Portuguese the
catalogue (clinic_app.language, shared with the core's sentences and the video export) gives
the translation, whose `{fields}` are filled the same way. Keying by the English text (as
gettext does) keeps the source readable and lets a test check that every `tr` in the GUI has a
translation. Sentences that come from the Qt-free core (an error's `user_message`, a progress
message: domain.sentence.Sentence, which keeps its English template and fields) are
translated by `sentence_text`; single words the core stores (a state, a sex) by `known`.

The language is a setting (services.settings.AppSettings.language), applied at start by
`apply_language`, which also sets Qt's locale (decimal commas in spin boxes, Portuguese month
names in the calendar) and the translation of Qt's own buttons (OK, Cancel, Yes, ...).
Numbers and dates shown as text use `number` and `date_text` (decimal comma, dd/mm/aaaa).
"""

from __future__ import annotations

import datetime as dt
import logging
from typing import Any, TypeVar

from clinic_app import language as catalogues

log = logging.getLogger(__name__)

#: (code, the language's name in itself), as Settings offers them
LANGUAGES: tuple[tuple[str, str], ...] = (("en", "English"), ("pt", "Português (Portugal)"))

_current = ["en"]


def set_language(lang: str) -> None:
    """Choose the catalogue `tr` reads from ("en" or "pt"); an unknown code is English."""
    if lang not in dict(LANGUAGES):
        log.warning("unknown GUI language %r; using English", lang)
        lang = "en"
    _current[0] = lang


def language() -> str:
    return _current[0]


def tr(source: str, /, **fields: object) -> str:
    """`source` (English) in the current language, with `fields` filled in."""
    text = catalogues.catalogue(_current[0]).get(source, source) if _current[0] != "en" \
        else source
    return text.format(**fields) if fields else text


def N_(source: str) -> str:  # noqa: N802 - gettext's name for it
    """Marks a text kept in a constant and translated where it is shown (`tr(CONSTANT)`); the
    catalogue test collects these as it collects `tr("...")`."""
    return source


def known(text: str) -> str:
    """A word or text from the core (a state, a sex) in the current language where the
    catalogue holds it; otherwise as it is."""
    return sentence_text(text)


def sentence_text(text: str) -> str:
    """A sentence from the core in the current language: a domain.sentence.Sentence (an
    error's `user_message`, a progress message) through its English template, its fields
    filled the same way (numbers with a decimal comma, a field that is itself a known word
    translated too); a text the catalogue does not hold stays as it is."""
    return catalogues.translate(_current[0], text)


def error_text(exc: BaseException) -> str:
    """A ClinicError's sentence in the current language."""
    from clinic_app.domain.errors import ClinicError

    if isinstance(exc, ClinicError):
        return catalogues.translate(_current[0], exc.user_message)  # a Sentence
    return str(exc)


def core_message(text: str) -> str:
    """A progress message or a reason from the core: translated where the catalogue holds it;
    in another language than English an unknown one is left out ("") rather than shown in
    English among translated words (tests/test_core_sentences.py keeps there being none)."""
    if catalogues.has(_current[0], text):
        return sentence_text(text)
    if catalogues.parse(str(text)) is not None:  # a core sentence stored as text (a reason)
        return catalogues.translate(_current[0], str(text), stored=True)
    return ""


def number(value: float, decimals: int = 1) -> str:
    """`value` with `decimals` decimals, a decimal comma in Portuguese ("1,25")."""
    s = f"{value:.{decimals}f}"
    if s.startswith("-") and float(s) == 0.0:
        s = s[1:]
    return s.replace(".", ",") if _current[0] == "pt" else s


def percent(fraction: float) -> str:
    """"42 %" (the space both languages' style guides ask for)."""
    return f"{fraction * 100:.0f} %"


def date_text(day: dt.date) -> str:
    """2026-03-02 in English (ISO 8601), 02/03/2026 in Portuguese (pt-PT)."""
    return day.strftime("%d/%m/%Y") if _current[0] == "pt" else day.isoformat()


def date_format() -> str:
    """The Qt display format of a date field, as `date_text` writes dates."""
    return "dd/MM/yyyy" if _current[0] == "pt" else "yyyy-MM-dd"


_qt_translators: list[object] = []


def apply_language(lang: str) -> None:
    """Set the language for the texts, Qt's locale and Qt's own dialogs (needs a QApplication
    for the last: its translator is installed where one exists)."""
    from PySide6.QtCore import QCoreApplication, QLibraryInfo, QLocale, QTranslator

    set_language(lang)
    locale = (QLocale(QLocale.Language.Portuguese, QLocale.Country.Portugal) if _current[0] == "pt"
              else QLocale(QLocale.Language.English, QLocale.Country.UnitedKingdom))
    QLocale.setDefault(locale)
    app = QCoreApplication.instance()
    if app is None:
        return
    for old in _qt_translators:
        app.removeTranslator(old)  # type: ignore[arg-type]
    _qt_translators.clear()
    if _current[0] == "en":
        return
    folder = QLibraryInfo.path(QLibraryInfo.LibraryPath.TranslationsPath)
    for name in ("qtbase", "qt"):
        translator = QTranslator(app)
        if translator.load(locale, name, "_", folder):
            app.installTranslator(translator)
            _qt_translators.append(translator)
            return
    log.info("no Qt translation for %s in %s", lang, folder)


#: Qt's standard buttons, named here so that they read the same with or without Qt's own
#: translation files (a frozen build may leave those out)
_BUTTONS = {"Ok": N_("OK"), "Cancel": N_("Cancel"), "Save": N_("Save"), "Close": N_("Close"),
            "Yes": N_("Yes"), "No": N_("No")}


Box = TypeVar("Box")


def name_buttons(box: Box) -> Box:
    """Give a QDialogButtonBox's or QMessageBox's standard buttons their words in the current
    language; returns the box."""
    from PySide6.QtWidgets import QDialogButtonBox, QMessageBox

    kinds = QMessageBox.StandardButton if isinstance(box, QMessageBox) else \
        QDialogButtonBox.StandardButton
    for name, text in _BUTTONS.items():
        holder: Any = box
        button = holder.button(getattr(kinds, name))
        if button is not None:
            button.setText(tr(text))
    return box
