"""A sentence for the user that remembers how it was made: its English template and fields.

The core is language-free: it writes its sentences in English, as `Sentence(template,
**fields)`, which *is* the filled English text (a `str`, so the command line prints it as it
always did) and keeps `template` and `fields` beside it, so that a window in another language
can look the template up in its catalogue and fill in the same fields (gui.i18n.sentence_text).
Errors (domain.errors.ClinicError) and progress messages (domain.task.TaskContext) carry
their sentences this way.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from typing import Any

#: a field followed by the template's full stop: "{reason}." (not "{name!r}.", which is quoted)
_FIELD_THEN_STOP = re.compile(r"\{(\w+)(![sa])?(:[^{}]*)?\}\.")


def single_stop(template: str, fields: Mapping[str, object]) -> str:
    """`template` without the full stop that follows a field whose text already ends its
    sentence ("{location} cannot be used as {name}: {reason}." with a reason that is a
    sentence of its own), so the filled text does not read "..". Every language's template
    goes through it before it is filled."""
    def cut(match: re.Match[str]) -> str:
        value = fields.get(match.group(1))
        ends = isinstance(value, str) and value.rstrip().endswith((".", "!", "?"))
        return match.group(0)[:-1] if ends else match.group(0)

    return _FIELD_THEN_STOP.sub(cut, template) if fields else template


class Sentence(str):
    """The English text of `template` filled with `fields`, which it keeps."""

    template: str
    fields: dict[str, object]

    def __new__(cls, template: str, /, **fields: object) -> Sentence:
        made = super().__new__(cls, single_stop(template, fields).format(**fields)
                               if fields else template)
        made.template = template
        made.fields = dict(fields)
        return made

    def __reduce__(self) -> tuple[Any, ...]:
        # across a process pipe (the processing child) as its template and fields
        return (_sentence, (self.template, self.fields))


def _sentence(template: str, fields: dict[str, object]) -> Sentence:
    return Sentence(template, **fields)


def template_of(text: str) -> tuple[str, dict[str, object]]:
    """(template, fields) of a text: its own where it is a Sentence, else the text itself."""
    if isinstance(text, Sentence):
        return text.template, text.fields
    return str(text), {}


def joined(parts: Iterable[str]) -> str:
    """`parts` joined by "; " as one sentence whose fields are the parts (each translated on
    its own where it is shown): a list such as one sentence per model file that is wrong."""
    items = list(parts)
    if not items:
        return ""
    out = items[-1]
    for part in reversed(items[:-1]):
        out = Sentence("{first}; {rest}", first=part, rest=out)
    return out
