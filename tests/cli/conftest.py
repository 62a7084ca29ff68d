"""The command line run in-process against a SQLite file of the test's own."""

from __future__ import annotations

import pytest

from clinic_app.cli import main


@pytest.fixture
def cli(tmp_path, capsys):
    """run(*argv) -> (exit code, stdout, stderr); run.db is the database file."""
    db = tmp_path / "clinic.sqlite3"

    def run(*argv: str) -> tuple[int, str, str]:
        code = main(["--db", str(db), *argv])
        out, err = capsys.readouterr()
        return code, out, err

    run.db = db  # type: ignore[attr-defined]
    return run
