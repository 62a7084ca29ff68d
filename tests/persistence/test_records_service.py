"""The record-keeping use cases on a real migrated database: good input and each bad input."""

from __future__ import annotations

import datetime as dt
import os
import shutil

import pytest
from sqlalchemy import func, select

from clinic_app.domain.errors import DuplicateError, InvalidInput, NotFound, RecordingError
from clinic_app.domain.focal import PAPER_FOCAL_MODEL, FocalModel
from clinic_app.domain.patients import HeightSource, Role
from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.persistence import models as m
from clinic_app.services import records as svc
from tests.conftest import shared_file

TODAY = dt.date.today()


def counts(db) -> dict[str, int]:
    tables = (m.PatientRow, m.HeightRow, m.SessionRow, m.RecordingRow, m.CameraRow, m.AuditRow)
    with db.session(write=False) as s:
        return {t.__tablename__: s.scalar(select(func.count()).select_from(t)) for t in tables}


@pytest.fixture
def people(database):
    child = svc.register_patient(database, "C017", "child", birth_year_month="2019-04", sex="female")
    therapist = svc.register_patient(database, "T01", Role.THERAPIST)
    return child, therapist


def test_register_and_find_patients(database, people):
    child, therapist = people
    assert child.id is not None and child.role is Role.CHILD and child.birth_year_month == "2019-04"
    assert svc.get_patient(database, "C017") == child
    assert [p.code for p in svc.list_patients(database)] == ["C017", "T01"]
    assert [p.code for p in svc.list_patients(database, role="therapist")] == ["T01"]
    svc.update_patient(database, "T01", notes="blue suit, left-handed")
    assert [p.code for p in svc.list_patients(database, search="SUIT")] == ["T01"]
    archived = svc.archive_patient(database, "C017")
    assert archived.archived
    assert [p.code for p in svc.list_patients(database)] == ["T01"]
    assert len(svc.list_patients(database, include_archived=True)) == 2
    assert not svc.archive_patient(database, "C017", archived=False).archived


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"code": "", "role": "child"}, "patient code"),
        ({"code": "Anna Smith", "role": "child"}, "never a name"),
        ({"code": "C1", "role": "robot"}, "role 'robot'"),
        ({"code": "C1", "role": "child", "birth_year_month": "2019-13"}, "YYYY-MM"),
        ({"code": "C1", "role": "child", "birth_year_month": f"{TODAY.year + 1}-01"}, "future"),
        ({"code": "C1", "role": "child", "sex": "x"}, "sex 'x'"),
    ],
)
def test_bad_patient_input_stores_nothing(database, kwargs, message):
    before = counts(database)
    with pytest.raises(InvalidInput, match=message):
        svc.register_patient(database, **kwargs)
    assert counts(database) == before


def test_duplicate_patient_code(database, people):
    before = counts(database)
    with pytest.raises(DuplicateError, match="C017.*already exists"):
        svc.register_patient(database, "C017", "child")
    assert counts(database) == before


def test_update_refuses_unknown_fields_and_missing_patients(database, people):
    with pytest.raises(InvalidInput, match="code"):
        svc.update_patient(database, "C017", code="C018")
    with pytest.raises(NotFound, match="C999"):
        svc.get_patient(database, "C999")
    with pytest.raises(NotFound):
        svc.add_height(database, "C999", TODAY, 1.1)


def test_heights_over_time(database, people):
    child, _ = people
    h1 = svc.add_height(database, "C017", dt.date(2025, 1, 10), 1.05)
    h2 = svc.add_height(database, "C017", "2025-09-01", 1.10, source="reported")
    assert h2.source is HeightSource.REPORTED
    assert [h.height_m for h in svc.list_heights(database, "C017")] == [1.05, 1.10]
    assert svc.height_on_date(database, child.id, dt.date(2025, 5, 1)).id == h1.id
    assert svc.height_on_date(database, child.id, dt.date(2026, 1, 1)).id == h2.id
    assert svc.height_on_date(database, child.id, dt.date(2024, 1, 1)).id == h1.id  # earliest
    fixed = svc.correct_height(database, h1.id, height_m=1.06)
    assert fixed.height_m == 1.06 and fixed.measured_on == h1.measured_on
    svc.delete_height(database, h2.id)
    assert [h.id for h in svc.list_heights(database, "C017")] == [h1.id]


@pytest.mark.parametrize(
    ("day", "height", "message"),
    [
        (TODAY, 0.30, "outside the accepted 0.50-2.30 m"),
        (TODAY, 0.47, "A height of 0.47 m is outside the accepted 0.50-2.30 m"),
        (TODAY, 2.5, "outside the accepted 0.50-2.30 m"),
        (TODAY, 112, "centimetres"),
        (TODAY, float("nan"), "outside"),
        (TODAY, "tall", "not a number"),
        (TODAY + dt.timedelta(days=2), 1.1, "in the future"),
        ("14/03/2025", 1.1, "YYYY-MM-DD"),
        (dt.date(2018, 1, 1), 1.1, "before C017 was born"),
    ],
)
def test_bad_height_stores_nothing(database, people, day, height, message):
    before = counts(database)
    with pytest.raises(InvalidInput, match=message):
        svc.add_height(database, "C017", day, height)
    assert counts(database) == before


def test_bad_height_correction_keeps_the_old_value(database, people):
    h = svc.add_height(database, "C017", dt.date(2025, 1, 10), 1.05)
    with pytest.raises(InvalidInput):
        svc.correct_height(database, h.id, height_m=3.0)
    with pytest.raises(NotFound):
        svc.correct_height(database, 999, height_m=1.0)
    assert svc.list_heights(database, "C017")[0].height_m == 1.05


def test_sessions(database, people):
    s1 = svc.create_session(database, "C017", "T01", dt.date(2025, 3, 1), activity="imitation")
    s2 = svc.create_session(database, "C017", None, "2025-04-01")
    assert s1.therapist_id == people[1].id and s2.therapist_id is None
    assert [s.id for s in svc.list_sessions(database, "C017")] == [s1.id, s2.id]
    assert svc.get_session(database, s1.id).activity == "imitation"
    with pytest.raises(NotFound):
        svc.get_session(database, 999)


@pytest.mark.parametrize(
    ("child", "therapist", "day", "error", "message"),
    [
        ("T01", None, dt.date(2025, 3, 1), InvalidInput, "not a child"),
        ("C017", "C017", dt.date(2025, 3, 1), InvalidInput, "not a therapist"),
        ("C017", "T01", TODAY + dt.timedelta(days=3), InvalidInput, "future"),
        ("C404", "T01", dt.date(2025, 3, 1), NotFound, "C404"),
    ],
)
def test_bad_session_stores_nothing(database, people, child, therapist, day, error, message):
    before = counts(database)
    with pytest.raises(error, match=message):
        svc.create_session(database, child, therapist, day)
    assert counts(database) == before


def test_every_patient_change_is_audited(database, people):
    h = svc.add_height(database, "C017", dt.date(2025, 1, 10), 1.05)
    svc.correct_height(database, h.id, height_m=1.07)
    svc.update_patient(database, "C017", notes="likes the robot")
    svc.create_session(database, "C017", "T01", dt.date(2025, 3, 1))
    log = svc.audit_log(database, "C017")
    assert [(e.entity, e.action) for e in log] == [
        ("patient", "create"), ("height", "create"), ("height", "update"),
        ("patient", "update"), ("session", "create"),
    ]
    assert log[2].before["height_m"] == 1.05 and log[2].after["height_m"] == 1.07
    assert log[3].before["notes"] == "" and log[3].after["notes"] == "likes the robot"
    assert all(isinstance(e.at, dt.datetime) for e in log)
    assert len(svc.audit_log(database)) == len(log) + 1  # T01's registration


def test_failure_inside_a_unit_of_work_keeps_nothing(database, people):
    """An exception raised after rows were written (flushed) in db.session() undoes them all."""
    before = counts(database)
    with pytest.raises(RuntimeError), database.session() as s:
        s.add(m.PatientRow(code="C900", role="child", notes=""))
        s.flush()
        s.add(m.HeightRow(patient_id=people[0].id, measured_on=TODAY, height_m=1.2))
        s.flush()
        raise RuntimeError("power cut")
    assert counts(database) == before


# -- recordings -----------------------------------------------------------------------------


@pytest.fixture
def session_id(database, people):
    return svc.create_session(database, "C017", "T01", dt.date(2025, 3, 1)).id


def test_import_recording_reads_the_file(database, session_id):
    video = shared_file("pose2sim/single_cam01.mp4")
    rec = svc.import_recording(database, session_id, video, camera_name="kinect-room-1")
    assert rec.fps == pytest.approx(60.0, rel=0.01) and rec.frame_count == 100
    assert (rec.width, rec.height) == (1080, 1920)
    assert rec.duration_s == pytest.approx(100 / rec.fps)
    assert len(rec.sha256) == 64 and rec.file_path == str(video.resolve())
    assert svc.get_camera(database, "kinect-room-1").width == 1080
    assert svc.list_recordings(database, session_id) == [rec]
    assert svc.get_recording(database, rec.id) == rec


def test_same_file_twice_is_refused(database, session_id, tmp_path):
    video = shared_file("pose2sim/single_cam01.mp4")
    svc.import_recording(database, session_id, video)
    copy = tmp_path / "renamed.mp4"
    shutil.copyfile(video, copy)
    before = counts(database)
    with pytest.raises(DuplicateError, match="already imported"):
        svc.import_recording(database, session_id, copy, camera_name="new-cam")
    assert counts(database) == before


def test_bad_recording_files_store_nothing(database, session_id, tmp_path):
    not_video = tmp_path / "notes.mp4"
    not_video.write_text("this is a text file, not a video\n" * 50)
    empty = tmp_path / "empty.mp4"
    empty.write_bytes(b"")
    truncated = tmp_path / "truncated.mp4"
    truncated.write_bytes(shared_file("pose2sim/single_cam01.mp4").read_bytes()[:2000])
    unreadable = tmp_path / "locked.mp4"
    shutil.copyfile(shared_file("pose2sim/single_cam02.mp4"), unreadable)
    unreadable.chmod(0)
    cases = [(tmp_path / "missing.mp4", "does not exist"), (not_video, "not a video"),
             (empty, "empty"), (truncated, "not a video|no readable|frame")]
    if os.geteuid() != 0:  # root reads anything
        cases.append((unreadable, "permission denied"))
    before = counts(database)
    for path, message in cases:
        with pytest.raises(RecordingError, match=message):
            svc.import_recording(database, session_id, path, camera_name="cam")
    with pytest.raises(NotFound):
        svc.import_recording(database, 999, shared_file("pose2sim/single_cam01.mp4"))
    assert counts(database) == before


# -- cameras and focal models ---------------------------------------------------------------


def test_paper_focal_model_is_active_after_migration(database):
    model = svc.active_focal_model(database)
    assert (model.slope, model.intercept) == (PAPER_FOCAL_MODEL.slope, PAPER_FOCAL_MODEL.intercept)
    assert model.focal_px(1.62) == pytest.approx(401.67, abs=0.01)  # the paper's check
    assert model.active and len(svc.list_focal_models(database)) == 1


def test_camera_focal_model_replaces_the_general_one_for_that_camera(database):
    intr = CameraIntrinsics(fx=1050.0, fy=1050.0, cx=540.0, cy=960.0, width=1080, height=1920)
    cam = svc.add_camera(database, "room-2", width=1080, height=1920, intrinsics=intr,
                         distortion=[0.1, -0.05, 0.0, 0.0, 0.01])
    assert svc.get_camera(database, str(cam.id)) == cam and cam.intrinsics == intr
    assert svc.get_camera(database, cam.id) == svc.get_camera(database, "room-2") == cam
    fitted = svc.save_focal_model(database, FocalModel(
        id=None, name="room-2 fit", slope=170.0, intercept=120.0, r2=0.99, sample_count=8,
        camera_id=cam.id))
    assert svc.active_focal_model(database, cam.id).id == fitted.id
    assert svc.active_focal_model(database).name == PAPER_FOCAL_MODEL.name
    general = svc.save_focal_model(database, FocalModel(None, "clinic fit", 160.0, 140.0))
    assert svc.active_focal_model(database).id == general.id
    assert [m.active for m in svc.list_focal_models(database)] == [False, True, True]
    with pytest.raises(DuplicateError):
        svc.add_camera(database, "room-2")
    with pytest.raises(InvalidInput):
        svc.add_camera(database, "room-3", distortion=[0.1, 0.2])
    with pytest.raises(InvalidInput, match="slope"):
        svc.save_focal_model(database, FocalModel(None, "bad", -1.0, 100.0))
