"""Runs and skeleton chunks on a real migrated database (SQLite, or PostgreSQL when set)."""

from __future__ import annotations

import datetime as dt

import numpy as np
import pytest
from sqlalchemy import func, select

from clinic_app.domain.errors import DatabaseError, InvalidInput, NotFound
from clinic_app.domain.processing import PlacementMethod, RunStatus
from clinic_app.domain.skeleton import TrackChunk
from clinic_app.persistence import models as m
from clinic_app.persistence.repositories import RunRepository, SkeletonRepository

J = 33


def make_recording(db, frame_count: int = 100, fps: float = 30.0) -> int:
    """A patient, a session and a recording row, written directly (the records service is
    tested on its own; here only the foreign keys matter)."""
    with db.session() as s:
        child = m.PatientRow(code="C001", role="child", notes="")
        s.add(child)
        s.flush()
        sess = m.SessionRow(child_id=child.id, session_date=dt.date(2026, 1, 5))
        s.add(sess)
        s.flush()
        rec = m.RecordingRow(
            session_id=sess.id, file_path="/x.mp4", sha256="a" * 64, fps=fps,
            frame_count=frame_count, width=640, height=480, duration_s=frame_count / fps,
        )
        s.add(rec)
        s.flush()
        return rec.id


def make_chunk(track_id: int, start: int, stop: int, *, role="child", seed=0, filtered=False):
    rng = np.random.default_rng(seed + track_id * 1000 + start)
    n = stop - start
    valid = rng.random(n) > 0.2
    joints = rng.normal(size=(n, J, 3)).astype(np.float32)
    joints[~valid] = np.nan
    return TrackChunk(
        track_id=track_id, role=role, role_cue="suit", convention="blazepose33",
        frames=np.arange(start, stop, dtype=np.int32), joints_3d=joints,
        keypoints_2d=rng.normal(size=(n, J, 2)).astype(np.float32) * 100,
        confidences=rng.random((n, J)).astype(np.float32),
        boxes=rng.random((n, 4)).astype(np.float32) * 500, valid=valid, filtered=filtered,
    )


def table_counts(db) -> dict[str, int]:
    with db.session(write=False) as s:
        return {
            t.__tablename__: s.scalar(select(func.count()).select_from(t))
            for t in (m.RunRow, m.TrackRow, m.SkeletonChunkRow, m.AuditRow)
        } | {"frames_done": s.scalar(select(func.sum(m.RunRow.frames_done)))}


def test_chunks_round_trip_in_frame_order(database):
    rec = make_recording(database)
    runs, skel = RunRepository(database), SkeletonRepository(database)
    run = runs.create_run(rec, "blazepose", "0.10.14", PlacementMethod.CRMH_P, {"tiles": 2})
    chunks = {0: [], 1: []}
    for start in range(0, 100, 40):
        stop = min(start + 40, 100)
        pair = [make_chunk(0, start, stop), make_chunk(1, start, stop, role="therapist")]
        skel.commit_chunk(run.id, start, stop, pair, {"next": stop})
        for c in pair:
            chunks[c.track_id].append(c)
    assert runs.get_run(run.id).frames_done == 100
    assert runs.get_resume_state(run.id) == {"next": 100}
    series = skel.load_series(run.id, 0)
    expect = chunks[0]
    np.testing.assert_array_equal(series.frames, np.arange(100))
    np.testing.assert_array_equal(series.joints_3d, np.concatenate([c.joints_3d for c in expect]))
    np.testing.assert_array_equal(series.valid, np.concatenate([c.valid for c in expect]))
    np.testing.assert_array_equal(series.boxes, np.concatenate([c.boxes for c in expect]))
    assert series.fps == 30.0 and series.role == "child"
    infos = skel.tracks(run.id)
    assert [(t.track_id, t.role) for t in infos] == [(0, "child"), (1, "therapist")]
    assert infos[0].frames_valid == int(np.concatenate([c.valid for c in expect]).sum())
    assert len(skel.load_run_series(run.id)) == 2


def test_commit_refuses_gap_or_overlap(database):
    rec = make_recording(database)
    runs, skel = RunRepository(database), SkeletonRepository(database)
    run = runs.create_run(rec, "b", "1", "crmh-p", {})
    skel.commit_chunk(run.id, 0, 10, [make_chunk(0, 0, 10)], None)
    before = table_counts(database)
    with pytest.raises(DatabaseError, match="next chunk must start there"):
        skel.commit_chunk(run.id, 20, 30, [make_chunk(0, 20, 30)], None)
    with pytest.raises(DatabaseError):
        skel.commit_chunk(run.id, 5, 15, [make_chunk(0, 5, 15)], None)
    assert table_counts(database) == before


def test_malformed_second_track_stores_nothing(database):
    rec = make_recording(database)
    runs, skel = RunRepository(database), SkeletonRepository(database)
    run = runs.create_run(rec, "b", "1", "crmh-p", {})
    skel.commit_chunk(run.id, 0, 10, [make_chunk(0, 0, 10)], {"a": 1})
    before = table_counts(database)
    bad = make_chunk(1, 10, 20)
    bad.confidences = bad.confidences[:, :5]
    with pytest.raises(InvalidInput, match="confidences"):
        skel.commit_chunk(run.id, 10, 20, [make_chunk(0, 10, 20), bad], {"a": 2})
    assert table_counts(database) == before
    assert runs.get_resume_state(run.id) == {"a": 1}


def test_convention_change_inside_transaction_rolls_back(database):
    """The second track conflicts with what is stored: found only inside the transaction,
    after the first track's chunk was added; the whole chunk must vanish."""
    rec = make_recording(database)
    runs, skel = RunRepository(database), SkeletonRepository(database)
    run = runs.create_run(rec, "b", "1", "crmh-p", {})
    skel.commit_chunk(run.id, 0, 10, [make_chunk(0, 0, 10), make_chunk(1, 0, 10)], None)
    before = table_counts(database)
    other = make_chunk(1, 10, 20)
    other.convention = "coco17"
    with pytest.raises(InvalidInput, match="blazepose33"):
        skel.commit_chunk(run.id, 10, 20, [make_chunk(0, 10, 20), other], None)
    assert table_counts(database) == before
    assert len(skel.load_series(run.id, 0)) == 10


def test_filtered_series_beside_raw(database):
    rec = make_recording(database, frame_count=20)
    runs, skel = RunRepository(database), SkeletonRepository(database)
    run = runs.create_run(rec, "b", "1", "crmh-p", {})
    raw, filt = make_chunk(0, 0, 20), make_chunk(0, 0, 20, seed=7, filtered=True)
    skel.commit_chunk(run.id, 0, 20, [raw, filt], None)
    np.testing.assert_array_equal(skel.load_series(run.id, 0).joints_3d, raw.joints_3d)
    got = skel.load_series(run.id, 0, filtered=True)
    assert got.filtered
    np.testing.assert_array_equal(got.joints_3d, filt.joints_3d)
    assert skel.tracks(run.id)[0].filtered


def test_resumable_run_lookup_and_status(database):
    rec = make_recording(database, frame_count=50)
    runs, skel = RunRepository(database), SkeletonRepository(database)
    params = {"tiles": 2, "conf": 0.5}
    run = runs.create_run(rec, "blazepose", "1", "crmh-p", params)
    assert runs.find_resumable_run(rec, "blazepose", "crmh-p", params) is None  # pending
    started = runs.set_status(run.id, RunStatus.RUNNING)
    assert started.started_at is not None and started.finished_at is None
    skel.commit_chunk(run.id, 0, 20, [make_chunk(0, 0, 20)], {"k": 1})
    runs.set_status(run.id, RunStatus.CANCELLED)
    # same parameters in another key order: found; other parameters or placement: not
    found = runs.find_resumable_run(rec, "blazepose", "crmh-p", {"conf": 0.5, "tiles": 2})
    assert found is not None and found.id == run.id and found.frames_done == 20
    assert runs.find_resumable_run(rec, "blazepose", "crmh-p", {"tiles": 3}) is None
    assert runs.find_resumable_run(rec, "blazepose", "crmh", params) is None
    skel.commit_chunk(run.id, 20, 50, [make_chunk(0, 20, 50)], None)
    assert runs.find_resumable_run(rec, "blazepose", "crmh-p", params) is None  # complete
    done = runs.set_status(run.id, "done", fps_measured=12.5)
    assert done.finished_at is not None and done.fps_measured == 12.5
    assert runs.latest_done_run(rec).id == run.id
    failed = runs.set_status(runs.create_run(rec, "b", "1", "crmh", {}).id, "failed", error="boom")
    assert failed.error == "boom"
    assert [r.id for r in runs.runs_for_recording(rec)] == [run.id, failed.id]


def test_manual_role_wins_and_is_audited(database):
    rec = make_recording(database, frame_count=10)
    runs, skel = RunRepository(database), SkeletonRepository(database)
    run = runs.create_run(rec, "b", "1", "crmh-p", {})
    skel.commit_chunk(run.id, 0, 10, [make_chunk(0, 0, 10), make_chunk(1, 0, 10)], None)
    skel.update_track_roles(run.id, {0: ("therapist", "geometry"), 1: ("child", "geometry")})
    info = skel.set_manual_role(run.id, 0, "child")
    assert info.role == "child" and info.role_cue == "manual"
    skel.update_track_roles(run.id, {0: ("therapist", "suit")})
    assert skel.load_series(run.id, 0).role == "child"
    with database.session(write=False) as s:
        row = s.scalars(select(m.AuditRow)).one()
    assert row.patient_code == "C001" and row.after["manual_role"] == "child"
    skel.set_manual_role(run.id, 0, None)
    assert skel.tracks(run.id)[0].role == "therapist"
    with pytest.raises(InvalidInput):
        skel.set_manual_role(run.id, 0, "robot")


def test_missing_things_are_not_found(database):
    runs, skel = RunRepository(database), SkeletonRepository(database)
    with pytest.raises(NotFound):
        runs.get_run(999)
    with pytest.raises(NotFound):
        runs.create_run(999, "b", "1", "crmh-p", {})
    rec = make_recording(database)
    run = runs.create_run(rec, "b", "1", "crmh-p", {})
    with pytest.raises(NotFound):
        skel.load_series(run.id, 5)


def test_delete_run_removes_its_chunks(database):
    rec = make_recording(database, frame_count=10)
    runs, skel = RunRepository(database), SkeletonRepository(database)
    run = runs.create_run(rec, "b", "1", "crmh-p", {})
    skel.commit_chunk(run.id, 0, 10, [make_chunk(0, 0, 10)], None)
    skel.delete_run(run.id)
    counts = table_counts(database)
    assert counts["processing_runs"] == counts["skeleton_tracks"] == counts["skeleton_chunks"] == 0


def test_resume_state_takes_numpy_values_and_refuses_objects(database):
    rec = make_recording(database, frame_count=20)
    runs, skel = RunRepository(database), SkeletonRepository(database)
    run = runs.create_run(rec, "b", "1", "crmh-p", {})
    state = {"next": np.int64(10), "tracks": np.array([1, 2]), "mean": np.float32(0.5)}
    skel.commit_chunk(run.id, 0, 10, [make_chunk(0, 0, 10)], state)
    assert runs.get_resume_state(run.id) == {"next": 10, "tracks": [1, 2], "mean": 0.5}
    before = table_counts(database)
    with pytest.raises(InvalidInput, match="plain JSON"):
        skel.commit_chunk(run.id, 10, 20, [make_chunk(0, 10, 20)], {"tracker": object()})
    assert table_counts(database) == before
