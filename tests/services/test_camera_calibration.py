"""A camera attached after import, and a camera calibrated from the people of known height.

Stored runs are built from the CMU motion seen through a known camera (keypoints, boxes and the
root-relative body, as processing stores them), so the truth is known; the recording is the
real single_cam01.mp4 (1080 x 1920), whose frame size the camera must match.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from clinic_app.domain.errors import InvalidInput, NotFound
from clinic_app.domain.processing import PlacementMethod, RunStatus
from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.domain.skeleton import TrackChunk
from clinic_app.persistence.repositories import RunRepository, SkeletonRepository
from clinic_app.services import records
from clinic_app.services.camera_calibration import (
    calibrate_camera_from_people,
    set_recording_camera,
)
from tests.conftest import shared_file

W, H = 1080, 1920
F_TRUE, CAMERA_H, PITCH = 1300.0, 1.70, 20.0
CHILD_H, THERAPIST_H = 1.12, 1.74


def _rotation(pitch: float) -> np.ndarray:
    c, s = math.cos(pitch), math.sin(pitch)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


CHILD_WALK = (CHILD_H, "child", -0.8, 3.0, 1.0, 2.5)  # height, role, x0, z0, dx, dz (m)
THERAPIST_WALK = (THERAPIST_H, "therapist", 0.8, 6.0, -1.2, -2.5)


def _store_run(db, day: str, video, people, seed: int = 3, pitch_deg: float = PITCH):
    """A session on `day` with a recording of `video` (no camera) and a finished crmh-p run of
    `people` walking the CMU clip's motion across the room, seen by a camera of F_TRUE px,
    CAMERA_H m above the floor, pitched PITCH degrees down: (recording, run)."""
    from clinic_app.benchmarks.placement import _body
    from clinic_app.io.bvh import read_bvh
    from clinic_app.services.processing import ProcessingOptions, _placer

    motion = read_bvh(shared_file("cmu_bvh/131_01.bvh"))
    session = records.create_session(db, "C1", "T1", day)
    recording = records.import_recording(db, session.id, video)
    _placer_, info = _placer(db, recording, ProcessingOptions(placement=PlacementMethod.CRMH_P))
    frames = np.arange(0, motion.frame_count, 2)
    r = _rotation(math.radians(pitch_deg))
    rng = np.random.default_rng(seed)
    chunks = []
    for track, (h, role, x0, z0, dx, dz) in enumerate(people, start=1):
        rel = _body(motion, frames, h, proportions=True)
        s = np.linspace(0.0, 1.0, len(rel))
        t = np.stack([x0 + dx * s, CAMERA_H - rel[:, :, 1].max(1), z0 + dz * s], -1)
        cam = (rel + t[:, None]) @ r.T
        kp = cam[..., :2] / cam[..., 2:] * F_TRUE + np.array([W / 2, H / 2])
        kp += rng.normal(scale=2.0, size=kp.shape)
        boxes = np.concatenate([kp.min(1) - 10, kp.max(1) + 10], -1)
        chunks.append(TrackChunk(
            track_id=track, role=role, role_cue="geometry", convention="cmu31",
            frames=frames.astype(np.int32), joints_3d=cam.astype(np.float32),
            keypoints_2d=kp.astype(np.float32),
            confidences=np.ones(kp.shape[:2], np.float32), boxes=boxes.astype(np.float32),
            valid=np.ones(len(frames), bool)))
    params = {"placement": info, "heights_m": {"child": CHILD_H, "therapist": THERAPIST_H},
              "filter": None}
    runs, skeletons = RunRepository(db), SkeletonRepository(db)
    run = runs.create_run(recording.id, "blazepose", "1", PlacementMethod.CRMH_P, params)
    skeletons.commit_chunk(run.id, 0, int(frames[-1]) + 1, chunks, None)
    runs.set_status(run.id, RunStatus.DONE)
    return recording, runs.get_run(run.id)


def _people(db) -> None:
    records.register_patient(db, "C1", "child")
    records.register_patient(db, "T1", "therapist")
    records.add_height(db, "C1", "2026-01-05", CHILD_H)
    records.add_height(db, "T1", "2026-01-05", THERAPIST_H)


@pytest.fixture
def stored_run(database):
    """A finished crmh-p run of a recording without camera: the child and the therapist walk
    across the room (_store_run)."""
    _people(database)
    recording, run = _store_run(database, "2026-02-01", shared_file("pose2sim/single_cam01.mp4"),
                                [CHILD_WALK, THERAPIST_WALK])
    return database, recording, run


def _pelvis_z(db, run_id: int) -> dict[int, np.ndarray]:
    from clinic_app.geometry.conventions import to_common

    return {s.track_id: to_common(s.joints_3d.astype(np.float64), s.convention)[:, 0, 2]
            for s in SkeletonRepository(db).load_run_series(run_id)}


def test_a_recording_without_camera_gets_the_default_camera_and_a_warning(stored_run) -> None:
    _db, _rec, run = stored_run
    camera = run.parameters["placement"]["camera"]
    assert camera["source"] == "default" and camera["calibrated"] is False
    assert camera["sentence"].startswith("Camera not calibrated")
    from clinic_app.cli.process import camera_notes

    assert camera_notes([run]) == [f"recording {run.recording_id}: Warning: {camera['sentence']}"]


def test_set_camera_places_again_and_depths_follow_the_focal_length(stored_run) -> None:
    db, recording, run = stored_run
    f = run.parameters["placement"]["camera"]["focal_px"]  # the default camera's
    records.add_camera(db, "phone", intrinsics=CameraIntrinsics(f, f, W / 2, H / 2, W, H))
    records.add_camera(db, "zoomed", intrinsics=CameraIntrinsics(2 * f, 2 * f, W / 2, H / 2, W, H))
    default = _pelvis_z(db, set_recording_camera(db, recording.id, "phone")[2][0].id)

    rec, note, new_runs = set_recording_camera(db, recording.id, "zoomed")

    assert rec.camera_id == records.get_camera(db, "zoomed").id and note is None
    (new,) = new_runs
    assert new.parameters["placement"]["camera"]["source"] == "intrinsics"
    assert new.parameters["replaced_from"] != run.id  # placed from the newest finished run
    after = _pelvis_z(db, new.id)
    for track in default:  # CRMH-p with the camera's model: each depth is proportional to f
        np.testing.assert_allclose(after[track], 2 * default[track], rtol=0.01)
    assert RunRepository(db).get_run(run.id).status is RunStatus.DONE  # the old run stays
    # no camera named by the user is changed by attaching it
    assert records.get_camera(db, "zoomed").intrinsics.fx == 2 * f


def test_an_unknown_camera_stores_nothing_and_lists_the_known_ones(stored_run) -> None:
    db, recording, run = stored_run
    records.add_camera(db, "room 2 webcam")
    records.add_camera(db, "tripod phone")
    with pytest.raises(NotFound) as err:
        set_recording_camera(db, recording.id, "tripd phone")
    assert "'tripd phone'" in err.value.user_message
    assert "room 2 webcam, tripod phone" in err.value.user_message
    assert records.get_recording(db, recording.id).camera_id is None
    assert [r.id for r in RunRepository(db).runs_for_recording(recording.id)] == [run.id]
    assert [c.name for c in records.list_cameras(db)] == ["room 2 webcam", "tripod phone"]


def test_a_calibration_of_another_shape_is_refused(stored_run) -> None:
    db, recording, _run = stored_run
    records.add_camera(db, "landscape", intrinsics=CameraIntrinsics(1400, 1400, 960, 540, 1920, 1080))
    with pytest.raises(InvalidInput, match="another shape"):
        set_recording_camera(db, recording.id, "landscape")
    assert records.get_recording(db, recording.id).camera_id is None


def test_self_calibration_recovers_the_camera_and_places_the_runs_again(stored_run) -> None:
    db, recording, run = stored_run
    records.add_camera(db, "room 3", kind="phone")
    set_recording_camera(db, recording.id, "room 3", replace=False)

    result = calibrate_camera_from_people(db, "room 3", bootstrap=20)

    pose, camera = result.pose, result.camera
    assert not pose.focal_from_prior  # the people, not the phone prior, set f
    assert pose.focal_px == pytest.approx(F_TRUE, rel=0.10)
    assert pose.height_m == pytest.approx(CAMERA_H, abs=0.15)
    assert pose.pitch_deg == pytest.approx(PITCH, abs=3.0)
    assert camera.calibration_source == "people" and not camera.calibrated
    assert camera.intrinsics.fx == pytest.approx(pose.focal_px)
    assert camera.calibration["runs"] == [run.id]
    assert camera.calibration["sessions"] == [recording.session_id]
    assert camera.calibration["frames"] == pose.n_observations > 40
    (new,) = result.replaced
    cam = new.parameters["placement"]["camera"]
    assert cam["source"] == "people" and "people's recorded heights" in cam["sentence"]
    # a checkerboard or typed-in calibration wins: it is never replaced by the people's
    records.add_camera(db, "calibrated", intrinsics=CameraIntrinsics(900, 900, 540, 960, W, H))
    set_recording_camera(db, recording.id, "calibrated", replace=False)
    with pytest.raises(InvalidInput, match="is calibrated"):
        calibrate_camera_from_people(db, "calibrated")
    assert records.get_camera(db, "calibrated").intrinsics.fx == 900


def test_set_camera_and_self_calibrate_from_the_command_line(stored_run, capsys) -> None:
    from clinic_app.cli import main

    db, recording, _run = stored_run
    records.add_camera(db, "room 3")
    url = db.url
    assert main(["--db", url, "recordings", "set-camera", str(recording.id), "room 4"]) != 0
    err = capsys.readouterr().err
    assert "There is no camera 'room 4'. Known cameras: room 3." in err
    assert main(["--db", url, "recordings", "set-camera", str(recording.id), "room 3"]) == 0
    out = capsys.readouterr().out
    assert "now filmed by camera 'room 3'" in out and "Placed again as run 2." in out
    assert "Warning: Camera not calibrated" in out  # room 3 has no intrinsics: the default
    assert main(["--db", url, "cameras", "self-calibrate", "room 3", "--bootstrap", "5"]) == 0
    out = capsys.readouterr().out
    assert "calibrated from the people's heights" in out and "above the floor" in out
    assert "recording 1: placed again as run 3" in out


@pytest.mark.slow
def test_process_warns_when_the_camera_is_not_calibrated(database, capsys) -> None:
    from clinic_app.cli import main
    from tests.processing.helpers import add_recording, add_session

    rec = add_recording(database, add_session(database), shared_file("pose2sim/multi_cam01.mp4"))
    assert main(["--db", database.url, "process", str(rec.id), "--max-frames", "3",
                 "--max-long-side", "320"]) == 0
    out = capsys.readouterr().out
    assert f"recording {rec.id}: Warning: Camera not calibrated" in out and "±" in out
    run = RunRepository(database).runs_for_recording(rec.id)[-1]
    camera = run.parameters["placement"]["camera"]
    assert camera["source"] == "default" and camera["calibrated"] is False
    assert camera["sentence"] in out


@pytest.mark.slow
def test_self_calibration_on_the_real_pose2sim_clip() -> None:
    """multi_cam01 (the man, a second person, a bystander), BlazePose at 960 px, against
    calibration.toml. The clip barely constrains f (the man balances on a beam, leaning, at one
    depth), so f is the phone prior's: this states the tolerance reached, not the one hoped for."""
    from clinic_app.benchmarks.calibration import measure_clip

    shared_file("pose2sim/multi_cam01.mp4")
    r = measure_clip(shared_file("pose2sim/calibration.toml").parents[1], "multi_cam01",
                     "cam_01", max_long_side=960, second_height=1.60)
    truth_h, truth_pitch, _roll = r["truth_pose"]
    pose = r["pose"]
    f_true, rmse_true, bias_true, _ = r["results"]["truth"]
    assert pose.n_observations >= 40
    assert pose.focal_px == pytest.approx(f_true, rel=0.12)
    assert pose.height_m == pytest.approx(truth_h, abs=0.45)
    assert pose.pitch_deg == pytest.approx(truth_pitch, abs=8.0)
    assert rmse_true < 0.25 and abs(bias_true) < 0.15  # the true camera places him well
    _f, rmse_people, bias_people, _ = r["results"]["people"]
    assert abs(bias_people - bias_true) < 0.45 and rmse_people < rmse_true + 0.35
    _f, _rmse, bias_paper, _ = r["results"]["paper"]
    assert bias_paper < -2.0  # the paper's model puts him metres too near


def test_a_camera_gathers_evidence_across_its_sessions(database) -> None:
    """The child alone in one session, the therapist alone in another, both filmed by the
    same camera: each session is weaker evidence than both together."""
    _people(database)
    first, run1 = _store_run(database, "2026-02-01", shared_file("pose2sim/single_cam01.mp4"),
                             [CHILD_WALK], seed=4)
    second, run2 = _store_run(database, "2026-03-01", shared_file("pose2sim/single_cam02.mp4"),
                              [THERAPIST_WALK], seed=5)
    records.add_camera(database, "room 3")
    records.add_camera(database, "only first")
    set_recording_camera(database, first.id, "room 3", replace=False)
    set_recording_camera(database, second.id, "room 3", replace=False)

    both = calibrate_camera_from_people(database, "room 3", bootstrap=20)

    info = both.camera.calibration
    assert info["sessions"] == sorted([first.session_id, second.session_id])
    assert info["runs"] == [run1.id, run2.id] and len(both.replaced) == 2
    assert both.pose.focal_px == pytest.approx(F_TRUE, rel=0.10)
    set_recording_camera(database, first.id, "only first", replace=False)
    alone = calibrate_camera_from_people(database, "only first", bootstrap=20, replace=False)
    assert alone.camera.calibration["runs"] == [both.replaced[0].id]
    assert alone.pose.n_observations < both.pose.n_observations
    assert alone.pose.focal_sd_px > both.pose.focal_sd_px  # less evidence, a wider error bar


def test_a_level_camera_keeps_the_default_focal_length_and_says_so(database) -> None:
    from clinic_app.domain.camera_kinds import camera_kind

    _people(database)
    recording, _run = _store_run(database, "2026-02-01", shared_file("pose2sim/single_cam01.mp4"),
                                 [CHILD_WALK, THERAPIST_WALK], pitch_deg=0.0)
    records.add_camera(database, "level", kind="webcam")
    set_recording_camera(database, recording.id, "level", replace=False)
    result = calibrate_camera_from_people(database, "level", bootstrap=20)
    assert result.pose.focal_from_prior and result.camera.calibration["prior_decided"]
    assert result.pose.focal_px == pytest.approx(camera_kind("webcam").focal_px(W, H), rel=0.01)
    sentence = result.replaced[0].parameters["placement"]["camera"]["sentence"]
    assert "did not tell its focal length" in sentence and "typical webcam" in sentence
