"""The one catalogue of the application's words, keyed by the English text (as gettext is).

Qt-free and below every layer that shows words: the window (gui.i18n.tr) reads it for its
own texts and for the core's sentences (errors, progress; domain.sentence.Sentence), and the
video export reads it for the words it draws into the video. The core itself stays
language-free: it writes English templates with fields, and the place that shows a sentence
translates it here. `catalogue_pt` holds the window's texts, `core_pt` the core's sentences and
the video's words; clinic_app.language.sentences finds every core sentence in the source.
"""

from __future__ import annotations

import functools
import re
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

    def __init__(self, lang: str, stored: bool = False) -> None:
        super().__init__()
        self.lang = lang
        self.stored = stored

    def format_field(self, value: Any, format_spec: str) -> str:
        if isinstance(value, str):
            value = translate(self.lang, value, stored=self.stored)
            if self.stored and self.lang == "pt" and _DECIMAL.fullmatch(value):
                value = value.replace(".", ",")  # a number read back from stored text
            try:
                return super().format_field(value, format_spec)
            except (TypeError, ValueError):  # a number read back as text keeps its own format
                return value
        text = super().format_field(value, format_spec)
        if self.lang == "pt" and isinstance(value, float | int) and not isinstance(value, bool):
            text = text.replace(".", ",")
        return text

    def convert_field(self, value: Any, conversion: str | None) -> Any:
        if conversion == "r" and isinstance(value, str):
            # a quoted name ('Room 2') reads «Room 2» in Portuguese, as its texts quote
            return f"\u00ab{value}\u00bb" if self.lang == "pt" else repr(value)
        return super().convert_field(value, conversion)


def translate(lang: str, text: str, /, *, stored: bool = False, **fields: object) -> str:
    """`text` (English; a Sentence brings its own template and fields) in `lang`, its fields
    filled in. A text the catalogue does not hold is filled in English; where `stored`, a plain
    text is first read back into its template and fields (`parse`: a sentence kept in the
    database as text, such as a person's role reason)."""
    from clinic_app.domain.sentence import single_stop, template_of

    template, own = template_of(text)
    fields = {**own, **fields}
    words = catalogue(lang).get(template)
    if words is None and stored and not fields and lang != "en":
        found = parse(template)
        if found is not None:
            template, fields = found
            words = catalogue(lang)[template]
    if words is None:
        return single_stop(template, fields).format(**fields) if fields else template
    return _Filler(lang, stored).format(single_stop(words, fields), **fields) if fields \
        else words


_DECIMAL = re.compile(r"-?\d+\.\d+")


#: domain.sentence.joined's template: a list of sentences, read back part by part
_JOINED, _SEPARATOR = "{first}; {rest}", "; "


def parse(text: str) -> tuple[str, dict[str, object]] | None:
    """The English template and fields of `text`, a core sentence kept as plain text: a list
    of known sentences joined by "; " (domain.sentence.joined: the first split whose parts
    are each a known sentence), else the most specific of the catalogue's core templates that
    the whole text matches (fields as text); None where none does.

    The list comes first because a template that ends in a field (a file "is missing from
    {folder} (obtain it from {where})") would otherwise swallow the sentences after it."""
    start = text.find(_SEPARATOR)
    while start > 0:
        first, rest = text[:start], text[start + len(_SEPARATOR):]
        if _known(first) and _known(rest):
            return _JOINED, {"first": first, "rest": rest}
        start = text.find(_SEPARATOR, start + 1)
    return _whole(text)


def _known(text: str) -> bool:
    """Whether `text` is a core sentence: a template without fields, or one read back."""
    return text in _CORE_PT or parse(text) is not None


def _whole(text: str) -> tuple[str, dict[str, object]] | None:
    for template, pattern in _patterns():
        found = pattern.fullmatch(text)
        if found is not None:
            return template, dict(found.groupdict())
    return None


@functools.lru_cache(maxsize=1)
def _patterns() -> list[tuple[str, re.Pattern[str]]]:
    """A regular expression per core template with fields, the longest literal text first
    (a template of fields and a word or two would match almost anything: left out)."""
    out = []
    for template in _CORE_PT:
        parts = list(string.Formatter().parse(template))
        literal = "".join(p[0] for p in parts)
        names = [p[1] for p in parts if p[1]]
        if not names or len(literal.strip()) < 10 or any(not n.isidentifier() for n in names):
            continue
        regex, seen = "", set()
        for text, name, _spec, conversion in parts:
            regex += re.escape(text)
            if not name:
                continue
            if name in seen:
                regex += f"(?P={name})"
            else:
                group = f"(?P<{name}>.+?)"
                regex += f"['\"]{group}['\"]" if conversion == "r" else group
                seen.add(name)
        out.append((len(literal), template, re.compile(regex, re.DOTALL)))
    return [(t, p) for _n, t, p in sorted(out, key=lambda item: -item[0])]


def has(lang: str, text: str) -> bool:
    """Whether the catalogue of `lang` translates `text` (a Sentence by its template)."""
    from clinic_app.domain.sentence import template_of

    return lang == "en" or template_of(text)[0] in catalogue(lang)
