"""The one catalogue of the application's words, keyed by the English text (as gettext is).

Qt-free and below every layer that shows words: the window (gui.i18n.tr) reads it for its
own texts and for the core's sentences (errors, progress; domain.sentence.Sentence), and the
video export reads it for the words it draws into the video. The core itself stays
language-free: it writes English templates with fields, and the place that shows a sentence
translates it here. `catalogue_pt` holds the window's texts, `core_pt` the core's sentences and
the video's words; clinic_app.language.sentences finds every core sentence in the source.
"""

from __future__ import annotations

import string
from typing import Any

from clinic_app.language.catalogue_pt import PT as _WINDOW_PT
from clinic_app.language.core_pt import PT as _CORE_PT

#: the languages there are words for (English is the source)
LANGUAGES = ("en", "pt")

_CATALOGUES: dict[str, dict[str, str]] = {"pt": {**_CORE_PT, **_WINDOW_PT}}


def catalogue(lang: str) -> dict[str, str]:
    """The translations of one language, keyed by the English ({} for English)."""
    return _CATALOGUES.get(lang, {})


class _Filler(string.Formatter):
    """Fills a translated template: a field that is itself an English sentence or a word the
    catalogue holds is translated too; numbers get a decimal comma in Portuguese."""

    def __init__(self, lang: str) -> None:
        super().__init__()
        self.lang = lang

    def format_field(self, value: Any, format_spec: str) -> str:
        if isinstance(value, str):
            value = translate(self.lang, value)
        text = super().format_field(value, format_spec)
        if self.lang == "pt" and isinstance(value, float | int) and not isinstance(value, bool):
            text = text.replace(".", ",")
        return text

    def convert_field(self, value: Any, conversion: str | None) -> Any:
        if conversion == "r" and isinstance(value, str):
            # a quoted name ('Room 2') reads «Room 2» in Portuguese, as its texts quote
            return f"\u00ab{value}\u00bb" if self.lang == "pt" else repr(value)
        return super().convert_field(value, conversion)


def translate(lang: str, text: str, /, **fields: object) -> str:
    """`text` (English; a Sentence brings its own template and fields) in `lang`, its fields
    filled in. A text the catalogue does not hold is filled in English."""
    from clinic_app.domain.sentence import template_of

    template, own = template_of(text)
    fields = {**own, **fields}
    words = catalogue(lang).get(template)
    if words is None:
        return template.format(**fields) if fields else template
    return _Filler(lang).format(words, **fields) if fields else words


def has(lang: str, text: str) -> bool:
    """Whether the catalogue of `lang` translates `text` (a Sentence by its template)."""
    from clinic_app.domain.sentence import template_of

    return lang == "en" or template_of(text)[0] in catalogue(lang)
