"""Correcting roles re-places people with their role's height, as a new run; the old one stays."""

from __future__ import annotations

import datetime as dt

import numpy as np
import pytest

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.patients import Role
from clinic_app.domain.processing import PlacementMethod, RunStatus
from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.domain.skeleton import TrackChunk
from clinic_app.geometry.placement import height_scale, place_joints
from clinic_app.geometry.stature import estimate_stature_m
from clinic_app.persistence.repositories import RunRepository, SkeletonRepository
from clinic_app.services import records
from clinic_app.services.replacement import placer_from_parameters, set_roles_and_replace
from tests.conftest import shared_file
from tests.geometry._synth import COCO_STANDING_1_70, weak_perspective_person

CHILD_H, THERAPIST_H = 1.10, 1.75
CHILD_Z, THERAPIST_Z = 2.2, 2.4
MODEL_STATURE = 1.70  # the synthetic regressor's body, whatever the person's size


@pytest.fixture
def wrongly_placed_run(database):
    """A finished crmh-p run whose two people were placed with each other's heights."""
    video = shared_file("pose2sim/multi_cam01.mp4")
    records.register_patient(database, "C01", Role.CHILD)
    records.register_patient(database, "T01", Role.THERAPIST)
    day = dt.date(2026, 11, 2)
    records.add_height(database, "C01", day, CHILD_H)
    records.add_height(database, "T01", day, THERAPIST_H)
    session = records.create_session(database, "C01", "T01", day)
    recording = records.import_recording(database, session.id, video)
    size = (recording.width, recording.height)
    k = CameraIntrinsics(1400.0, 1400.0, size[0] / 2, size[1] / 2, *size)
    # Eq. 2 with a body of stature H fitted to a person of height h: f(h) = f_cam h / H.
    placement = {"method": "crmh-p", "mu": 2.0,
                 "focal_model": {"id": None, "name": "derived", "slope": k.fx / MODEL_STATURE,
                                 "intercept": 0.0}}
    params = {"placement": placement, "heights_m": {"child": CHILD_H, "therapist": THERAPIST_H},
              "filter": None}
    runs, skeletons = RunRepository(database), SkeletonRepository(database)
    run = runs.create_run(recording.id, "synthetic", "1", PlacementMethod.CRMH_P, params)
    placer = placer_from_parameters(placement)
    n = 12
    chunks = []
    for track_id, (h, z, x, wrong_h, role) in enumerate(
        [(CHILD_H, CHILD_Z, -0.4, THERAPIST_H, "therapist"),
         (THERAPIST_H, THERAPIST_Z, 0.5, CHILD_H, "child")], start=1):
        people = [weak_perspective_person(COCO_STANDING_1_70 * (h / MODEL_STATURE),
                                          np.array([x + 0.01 * i, 0.2, z]), k,
                                          joints_model=COCO_STANDING_1_70)
                  for i in range(n)]
        # As processing stores it: the body at the (wrong) role's height, and by how much.
        scale = height_scale(np.stack([p.joints_3d for p in people]), "coco17", wrong_h)
        joints = place_joints(placer, people, [wrong_h] * n, size, body_scale=[scale] * n)
        chunks.append(TrackChunk(body_scale=scale,
            track_id=track_id, role=role, role_cue="geometry", convention="coco17",
            frames=np.arange(n, dtype=np.int32), joints_3d=joints.astype(np.float32),
            keypoints_2d=np.stack([p.keypoints_2d for p in people]).astype(np.float32),
            confidences=np.ones((n, 17), np.float32),
            boxes=np.stack([p.box_xyxy for p in people]).astype(np.float32),
            valid=np.ones(n, bool)))
    skeletons.commit_chunk(run.id, 0, n, chunks, None)
    runs.set_status(run.id, RunStatus.DONE)
    return database, run, recording


def _pelvis_z(series) -> float:
    return float(np.median(series.joints_3d[:, [11, 12], 2].mean(axis=1)))


def test_corrected_roles_place_each_person_at_the_true_depth(wrongly_placed_run):
    db, run, recording = wrongly_placed_run
    skeletons = SkeletonRepository(db)
    before = {s.track_id: s for s in skeletons.load_run_series(run.id)}
    # Placed as the therapist, the child is pushed back by the ratio of the heights.
    assert _pelvis_z(before[1]) == pytest.approx(CHILD_Z * THERAPIST_H / CHILD_H, rel=0.05)

    new = set_roles_and_replace(db, run.id, {1: "child", 2: "therapist"})

    assert new.id != run.id and new.status is RunStatus.DONE
    assert new.parameters["replaced_from"] == run.id
    after = {s.track_id: s for s in skeletons.load_run_series(new.id)}
    assert _pelvis_z(after[1]) == pytest.approx(CHILD_Z, abs=0.05)
    assert _pelvis_z(after[2]) == pytest.approx(THERAPIST_Z, abs=0.05)
    assert {t.track_id: (t.role, t.manual_role) for t in skeletons.tracks(new.id)} == {
        1: ("child", "child"), 2: ("therapist", "therapist")}
    # Each body has the height of its corrected role (it was the other's before), and the
    # backend's raw body is still what the new run's scale refers to.
    for tid, h, wrong in ((1, CHILD_H, THERAPIST_H), (2, THERAPIST_H, CHILD_H)):
        assert np.median(estimate_stature_m(before[tid].joints_3d, "coco17")) == pytest.approx(
            wrong, rel=0.01)
        assert np.median(estimate_stature_m(after[tid].joints_3d, "coco17")) == pytest.approx(
            h, rel=0.01)
        assert after[tid].body_scale is not None
        np.testing.assert_allclose(after[tid].body_scale / before[tid].body_scale, h / wrong,
                                   rtol=1e-5)
    # The old run keeps its arrays; the recording's newest finished run is the corrected one.
    again = {s.track_id: s for s in skeletons.load_run_series(run.id)}
    np.testing.assert_array_equal(again[1].joints_3d, before[1].joints_3d)
    assert RunRepository(db).latest_done_run(recording.id).id == new.id


def test_replacing_with_unchanged_roles_keeps_the_placement(wrongly_placed_run):
    db, run, _ = wrongly_placed_run
    skeletons = SkeletonRepository(db)
    before = {s.track_id: s for s in skeletons.load_run_series(run.id)}
    new = set_roles_and_replace(db, run.id, {})
    after = {s.track_id: s for s in skeletons.load_run_series(new.id)}
    for tid in before:
        np.testing.assert_allclose(after[tid].joints_3d, before[tid].joints_3d, atol=2e-3)


def test_bad_role_or_unfinished_run_is_refused_and_nothing_is_stored(wrongly_placed_run):
    db, run, recording = wrongly_placed_run
    runs = RunRepository(db)
    with pytest.raises(InvalidInput, match="role must be"):
        set_roles_and_replace(db, run.id, {1: "parent"})
    with pytest.raises(InvalidInput, match="no person"):
        set_roles_and_replace(db, run.id, {1: "child", 7: "therapist"})
    runs.set_status(run.id, RunStatus.CANCELLED)
    with pytest.raises(InvalidInput, match="finish it"):
        set_roles_and_replace(db, run.id, {1: "child"})
    assert [r.id for r in runs.runs_for_recording(recording.id)] == [run.id]
    assert all(t.manual_role is None for t in SkeletonRepository(db).tracks(run.id))
