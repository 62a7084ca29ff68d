"""Stored measures of runs on a real migrated database (SQLite, or PostgreSQL when set)."""

from __future__ import annotations

import math

import pytest
from sqlalchemy import delete

from clinic_app.domain.errors import InvalidInput, NotFound
from clinic_app.persistence import models as m
from clinic_app.persistence.measures_store import KEEP_PER_RUN
from clinic_app.persistence.repositories import MeasuresRepository, RunRepository
from tests.persistence.test_repositories import make_recording


def _key(n: int) -> str:
    return f"{n:064x}"


@pytest.fixture
def run_id(database) -> int:
    rec = make_recording(database)
    run = RunRepository(database).create_run(rec, "blazepose", "0.10", "crmh-p", {"mu": 2.0})
    assert run.id is not None
    return run.id


def test_put_then_get_returns_the_same_json_data(database, run_id) -> None:
    store = MeasuresRepository(database)
    payload = {"values": {"a": 1.5, "b": "NaN", "c": -0.0}, "flags": ["low-coverage"],
               "nested": {"n": 3, "none": None, "ok": True}}
    assert store.get(run_id, _key(1)) is None
    store.put(run_id, _key(1), payload)
    got = store.get(run_id, _key(1))
    assert got == payload
    assert math.copysign(1.0, got["values"]["c"]) == -1.0  # -0.0 kept
    assert store.get(run_id, _key(2)) is None  # another key is another entry


def test_put_again_replaces_the_entry_in_place(database, run_id) -> None:
    store = MeasuresRepository(database)
    store.put(run_id, _key(1), {"v": 1})
    store.put(run_id, _key(1), {"v": 2})
    assert store.get(run_id, _key(1)) == {"v": 2}
    assert store.keys(run_id) == [_key(1)] and store.count() == 1


def test_only_the_newest_keys_of_a_run_are_kept(database, run_id) -> None:
    store = MeasuresRepository(database)
    for n in range(KEEP_PER_RUN + 2):
        store.put(run_id, _key(n), {"v": n})
    assert store.keys(run_id) == [_key(n) for n in range(2, KEEP_PER_RUN + 2)]
    store.put(run_id, _key(2), {"v": "again"})  # the oldest, stored again, becomes the newest
    assert store.keys(run_id)[-1] == _key(2)


def test_deleting_the_run_deletes_its_measures(database, run_id) -> None:
    store = MeasuresRepository(database)
    store.put(run_id, _key(1), {"v": 1})
    with database.session() as s:
        s.execute(delete(m.RunRow).where(m.RunRow.id == run_id))
    assert store.count() == 0


def test_refusals_store_nothing(database, run_id) -> None:
    store = MeasuresRepository(database)
    with pytest.raises(NotFound, match="There is no processing run 999"):
        store.put(999, _key(1), {"v": 1})
    with pytest.raises(InvalidInput, match="plain JSON"):
        store.put(run_id, _key(1), {"v": float("nan")})  # NaN has no strict JSON form
    with pytest.raises(InvalidInput, match="plain JSON"):
        store.put(run_id, _key(1), {"v": object()})
    with pytest.raises(InvalidInput, match="64 characters"):
        store.put(run_id, "short", {"v": 1})
    assert store.count() == 0
