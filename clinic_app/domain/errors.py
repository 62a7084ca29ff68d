"""One hierarchy of errors, each carrying a sentence a therapist can act on.

`ClinicError.user_message` is what the GUI shows and the CLI prints; `details` holds the
technical part (folded away in the GUI, printed with --verbose on the command line).
`exit_code` is the command line's: 2 for bad input the user can fix, 1 otherwise.

The sentence is raised as an English template and its fields,
`NotFound("There is no patient {code}.", code=code)`: `user_message` is the template filled in
(a domain.sentence.Sentence: what the command line prints, in English), while `template` and
`fields` let a window in another language translate the sentence where it shows it
(gui.i18n.sentence_text, through the one catalogue keyed by the English template). The core
itself stays language-free; tests/test_core_sentences.py collects every template raised in
clinic_app and checks that the catalogue holds each with the same fields.
"""

from __future__ import annotations

from clinic_app.domain.sentence import Sentence


class ClinicError(Exception):
    """Base of every error the application expects and can explain."""

    exit_code = 1

    def __init__(self, template: str, *, details: str | None = None, **fields: object) -> None:
        message = Sentence(template, **fields)
        super().__init__(message)
        self.user_message: str = message
        self.template = template
        self.fields: dict[str, object] = message.fields
        self.details = details


class InvalidInput(ClinicError):
    """Something the user typed or chose is not acceptable (out of range, wrong format)."""

    exit_code = 2


class NotFound(InvalidInput):
    """A patient, session, recording or run named by the user does not exist."""


class DuplicateError(InvalidInput):
    """The thing already exists (same patient code, same recording file by sha256)."""


class RecordingError(InvalidInput):
    """A recording file is missing, unreadable, truncated, corrupt or not a video."""


class FittingError(InvalidInput):
    """A model fit (focal model, tilt correction) was refused on its samples."""


class DatabaseError(ClinicError):
    """The database cannot be opened, upgraded or written."""


class NotADatabase(DatabaseError):
    """The file chosen as the clinic database is something else (a document, a video...)."""

    exit_code = 2


class DatabaseTooNew(DatabaseError):
    """The database was written by a newer clinic_app than this one."""

    exit_code = 2


class StorageFull(ClinicError):
    """The disk (or the user's quota) is full: nothing half-written was kept, free space."""


class ModelFilesMissing(ClinicError):
    """A pose model file is missing or altered; the message names the command that fixes it."""

    exit_code = 2


class ReportError(ClinicError):
    """A report cannot be built (e.g. nothing processed yet for that child)."""

    exit_code = 2


class Cancelled(Exception):
    """Raised inside long work when the user asked to stop. Not an error: shown silently."""
