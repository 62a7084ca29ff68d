"""The GUI reads while a worker writes: readers never wait, a second writer queues (SQLite WAL)."""

from __future__ import annotations

import threading
import time

import pytest
from sqlalchemy import func, select

from clinic_app.persistence import models as m
from clinic_app.services import records as svc


@pytest.fixture
def sqlite_db(tmp_path):
    from clinic_app.persistence.database import open_database

    db = open_database(tmp_path / "c.sqlite3")
    yield db
    db.dispose()


def test_reader_runs_beside_an_open_write_and_second_writer_waits(sqlite_db):
    db = sqlite_db
    svc.register_patient(db, "C1", "child")
    holding, release = threading.Event(), threading.Event()
    events: list[str] = []

    def long_writer() -> None:
        with db.session() as s:
            s.add(m.PatientRow(code="C2", role="child", notes=""))
            s.flush()
            holding.set()
            release.wait(10)
            events.append("first writer commits")

    def second_writer() -> None:
        svc.register_patient(db, "C3", "child")  # blocks on the busy timeout, then succeeds
        events.append("second writer done")

    t1 = threading.Thread(target=long_writer)
    t1.start()
    assert holding.wait(10)
    # a reader does not wait for the writer and sees only committed rows
    t0 = time.perf_counter()
    assert [p.code for p in svc.list_patients(db)] == ["C1"]
    assert time.perf_counter() - t0 < 1.0
    t2 = threading.Thread(target=second_writer)
    t2.start()
    time.sleep(0.3)
    assert events == []  # still queued behind the first writer
    release.set()
    t1.join(10)
    t2.join(30)
    assert events == ["first writer commits", "second writer done"]
    with db.session(write=False) as s:
        assert s.scalar(select(func.count()).select_from(m.PatientRow)) == 3
