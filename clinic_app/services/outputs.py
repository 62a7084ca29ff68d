"""Where an output may go, given the clinic database: never over the data it came from.

`checked_output(db, path, overwrite=...)` is what every writer of the application calls before
it computes anything (so a refusal costs no work and stores nothing): it protects the SQLite
database with its companion files and every imported recording the database knows, and applies
the general rules of clinic_app.io.outputs (no folder, device, existing file without
--overwrite, unwritable folder).
"""

from __future__ import annotations

import os
from pathlib import Path

from clinic_app.io.outputs import check_output_path
from clinic_app.persistence.backup import clinic_files
from clinic_app.persistence.database import Database


def protected_files(db: Database | None) -> list[tuple[str, str]]:
    """(path, words) of every file an output must never replace: the database, recordings."""
    return [] if db is None else clinic_files(db)


def checked_output(db: Database | None, path: str | os.PathLike[str], *, overwrite: bool = False,
                   what: str = "the output", example: str = "output.csv") -> Path:
    """`path` made absolute once it is safe to write there (see the module docstring)."""
    return check_output_path(path, overwrite=overwrite, protected=protected_files(db), what=what,
                             example=example)
