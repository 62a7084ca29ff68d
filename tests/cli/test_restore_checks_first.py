"""`db restore` checks the backup whole before touching the data, keeps a copy to undo it, and
the automatic upgrade at start keeps a copy first; on real SQLite files."""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import pytest

from clinic_app.persistence import migrate
from clinic_app.persistence.database import open_database
from clinic_app.services import records


def _codes(cli) -> list[str]:
    code, out, err = cli("patients", "list", "--json")
    assert code == 0, err
    return [p["code"] for p in json.loads(out)]


def _backup_with(cli, tmp_path: Path, name: str, *codes: str) -> Path:
    for c in codes:
        assert cli("patients", "add", c, "--role", "child")[0] == 0
    path = tmp_path / name
    assert cli("db", "backup", str(path))[0] == 0
    return path


def test_bad_backups_are_refused_and_the_data_is_untouched(cli, tmp_path):
    good = _backup_with(cli, tmp_path, "good.sqlite3", "C001")
    newer = tmp_path / "newer.sqlite3"
    newer.write_bytes(good.read_bytes())
    with sqlite3.connect(newer) as conn:
        conn.execute("UPDATE alembic_version SET version_num = 'ffffffffffff'")
    foreign = tmp_path / "foreign.sqlite3"
    with sqlite3.connect(foreign) as conn:  # any SQLite file with an alembic_version table
        conn.execute("CREATE TABLE alembic_version (version_num VARCHAR(32) NOT NULL)")
        conn.execute("INSERT INTO alembic_version VALUES (?)", (migrate.head_revision(),))
    damaged = tmp_path / "damaged.sqlite3"
    data = bytearray(good.read_bytes())
    page = 4096
    data[page * 2: page * 2 + 512] = b"\xff" * 512  # a page of the data overwritten
    damaged.write_bytes(bytes(data))
    text = tmp_path / "notes.txt"
    text.write_text("not a database at all")
    assert cli("patients", "add", "C002", "--role", "child")[0] == 0
    before = _codes(cli)
    cases = {newer: "newer version", foreign: "not a clinic database backup",
             damaged: "", text: "not a clinic database backup",
             tmp_path / "missing.sqlite3": "does not exist", tmp_path: "does not exist"}
    for backup, words in cases.items():
        code, _, err = cli("db", "restore", str(backup), "--yes")
        assert code == 2, (backup, err)
        assert words in err and "Nothing was changed" in err and "Traceback" not in err, err
        assert _codes(cli) == before
    assert not list(tmp_path.glob("clinic.before-restore-*"))  # nothing replaced, nothing kept


def test_a_restore_keeps_the_previous_data_and_can_be_undone(cli, tmp_path):
    backup = _backup_with(cli, tmp_path, "monday.sqlite3", "C001")
    assert cli("patients", "add", "C002", "--role", "child")[0] == 0
    code, out, err = cli("db", "restore", str(backup), "--yes", "--json")
    assert code == 0, err
    report = json.loads(out)
    assert _codes(cli) == ["C001"]
    safety = Path(report["previous"])
    assert safety.is_file() and safety.parent == tmp_path
    code, out, err = cli("db", "restore", str(safety), "--yes")
    assert code == 0 and "to undo, run" in out, err
    assert _codes(cli) == ["C001", "C002"]


def test_restore_without_yes_changes_nothing(cli, tmp_path):
    backup = _backup_with(cli, tmp_path, "b.sqlite3", "C001")
    assert cli("patients", "add", "C002", "--role", "child")[0] == 0
    code, _, err = cli("db", "restore", str(backup))
    assert code == 2 and "--yes" in err
    assert _codes(cli) == ["C001", "C002"]


def test_the_automatic_upgrade_keeps_a_copy_first(tmp_path):
    path = tmp_path / "clinic.sqlite3"
    db = open_database(path)
    records.register_patient(db, "C001", "child")
    revisions = [r.revision for r in migrate.script_directory().walk_revisions()]
    if len(revisions) < 2:
        pytest.skip("one schema revision only: nothing to upgrade from")
    migrate.downgrade(db, revisions[1])
    db.dispose()
    db = open_database(path)  # upgrades to head, after keeping a copy
    db.dispose()
    copies = list(tmp_path.glob(f"clinic.before-upgrade-{revisions[1]}-*.sqlite3"))
    assert len(copies) == 1
    with sqlite3.connect(copies[0]) as conn:
        assert conn.execute("SELECT version_num FROM alembic_version").fetchall() == [
            (revisions[1],)]
        assert conn.execute("SELECT code FROM patients").fetchall() == [("C001",)]
    db = open_database(path)  # already at head: no second copy
    db.dispose()
    assert len(list(tmp_path.glob("clinic.before-upgrade-*"))) == 1
