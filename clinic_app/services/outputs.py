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

from sqlalchemy import select
from sqlalchemy.engine import make_url

from clinic_app.io.outputs import check_output_path, database_files
from clinic_app.persistence.database import Database


def protected_files(db: Database | None) -> list[tuple[str, str]]:
    """(path, words) of every file an output must never replace: the database, recordings."""
    if db is None:
        return []
    out: list[tuple[str, str]] = []
    url = make_url(db.url)
    if url.get_backend_name() == "sqlite" and url.database and url.database != ":memory:":
        out += [(str(p), "the clinic database (or one of its journal files)")
                for p in database_files(url.database)]
    from clinic_app.persistence import models as m

    with db.session(write=False) as s:
        for rec_id, session_id, file_path in s.execute(
                select(m.RecordingRow.id, m.RecordingRow.session_id, m.RecordingRow.file_path)):
            out.append((file_path, f"recording {rec_id} of session {session_id}"))
    return out


def checked_output(db: Database | None, path: str | os.PathLike[str], *, overwrite: bool = False,
                   what: str = "the output", example: str = "output.csv") -> Path:
    """`path` made absolute once it is safe to write there (see the module docstring)."""
    return check_output_path(path, overwrite=overwrite, protected=protected_files(db), what=what,
                             example=example)
