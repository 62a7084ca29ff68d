"""Checks of what a user typed, each failing with one sentence that says how to fix it."""

from __future__ import annotations

import datetime as dt
import re
from typing import Any

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.patients import HeightSource, Role, Sex, check_height_m

_CODE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,31}$")
#: A new code: capital letters and digits in groups joined by dashes, 1 to 16 characters.
_NEW_CODE = re.compile(r"^[A-Z0-9]+(-[A-Z0-9]+)*$")
#: Six or more letters in a row read as a word (a name, a surname), not as a pseudonym.
_WORDLIKE = re.compile(r"[A-Z]{6,}")
_YEAR_MONTH = re.compile(r"^(\d{4})-(\d{2})$")


def code(value: Any) -> str:
    """A pseudonymous patient code such as C017: 1-32 letters, digits, '-', '_' or '.'."""
    text = str(value or "").strip()
    if not _CODE.match(text):
        raise InvalidInput(
            "The patient code {text!r} is not valid: use 1 to 32 letters, digits, '-', '_' or "
            "'.', starting with a letter or digit (a pseudonym such as C017, never a name).",
            text=text
        )
    return text


def new_code(value: Any) -> str:
    """A code for a new patient: the documented pseudonym pattern, so no name gets in.

    Capital letters A-Z and digits, in groups joined by single dashes, 1 to 16 characters
    (C017, T-PJ, DEMO-C01), and no run of six or more letters (MARIASILVA is a name). Names
    are typed in mixed case with dots or spaces (Maria.Silva, JoaoPereira2019): refused.
    Codes stored before this rule still open with `code` (lookups stay as lenient as before).
    """
    text = str(value or "").strip()
    if len(text) > 16 or not _NEW_CODE.match(text) or _WORDLIKE.search(text):
        raise InvalidInput(
            "The patient code {text!r} is not a pseudonym this clinic accepts: use 1 to 16 "
            "capital letters and digits, in groups joined by dashes (for example C017 or "
            "T-PJ): a pseudonym, never a name.", text=text[:40]
        )
    return text


def role(value: Any) -> Role:
    try:
        return Role(str(value).strip().lower())
    except ValueError:
        raise InvalidInput(
            "The role {value!r} is not known: use {role}.",
            value=value, role=' or '.join(r.value for r in Role)
        ) from None


def sex(value: Any) -> Sex | None:
    if value is None or str(value).strip() == "":
        return None
    try:
        return Sex(str(value).strip().lower())
    except ValueError:
        raise InvalidInput(
            "The sex {value!r} is not known: use {sex} or leave it out.",
            value=value, sex=', '.join(s.value for s in Sex)
        ) from None


def height_source(value: Any) -> HeightSource:
    try:
        return HeightSource(str(value).strip().lower())
    except ValueError:
        raise InvalidInput(
            "The height source {value!r} is not known: use {heightsource}.",
            value=value, heightsource=' or '.join(s.value for s in HeightSource)
        ) from None


def today() -> dt.date:
    return dt.date.today()


def past_date(value: Any, what: str) -> dt.date:
    """A date (or ISO text YYYY-MM-DD) that is not in the future."""
    if isinstance(value, dt.datetime):
        value = value.date()
    if isinstance(value, str):
        try:
            value = dt.date.fromisoformat(value.strip())
        except ValueError:
            raise InvalidInput(
                "The {what} {value!r} is not a date; write it as YYYY-MM-DD, e.g. 2026-03-14.",
                what=what, value=value
            ) from None
    if not isinstance(value, dt.date):
        raise InvalidInput("The {what} must be a date (YYYY-MM-DD).", what=what)
    if value > today():
        raise InvalidInput("The {what} {value} is in the future; check the date.",
                           what=what, value=value.isoformat())
    return value


def birth_year_month(value: Any) -> str | None:
    """'YYYY-MM', not in the future, after 1900; None when not given."""
    if value is None or str(value).strip() == "":
        return None
    text = str(value).strip()
    match = _YEAR_MONTH.match(text)
    if not match or not 1 <= int(match.group(2)) <= 12 or int(match.group(1)) < 1900:
        raise InvalidInput(
            "The birth month {text!r} is not valid; write year and month as YYYY-MM, e.g. "
            "2019-04.", text=text
        )
    now = today()
    if (int(match.group(1)), int(match.group(2))) > (now.year, now.month):
        raise InvalidInput("The birth month {text} is in the future; check the date.", text=text)
    return text


def first_day(year_month: str | None) -> dt.date | None:
    if not year_month:
        return None
    year, month = year_month.split("-")
    return dt.date(int(year), int(month), 1)


def height_m(value: Any) -> float:
    """A height in metres within the one range a person in the clinic can have (the domain's)."""
    return check_height_m(value)


def text(value: Any, what: str, max_len: int) -> str:
    """Free text of at most `max_len` characters; a NUL character is refused (PostgreSQL
    cannot store one, and no keyboard types one: it comes from a pasted binary)."""
    result = "" if value is None else str(value)
    if len(result) > max_len:
        raise InvalidInput("The {what} is too long ({result} characters; at most {max_len}).",
                           what=what, result=len(result), max_len=max_len)
    if "\x00" in result:
        raise InvalidInput("The {what} holds a NUL character (from pasted binary data); type "
                           "or paste it again as plain text.",
                           what=what)
    return result
