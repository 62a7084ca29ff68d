"""Attach a camera to a recording, and calibrate a camera from the people it filmed.

Both re-place the recordings' finished runs from what they stored (2D keypoints, boxes and the
root-relative body: services.replacement), without running the pose model again: a new run
each, derived from the old one, which stays.

Self-calibration (geometry.self_calibration) takes every recording of the camera, the newest
finished run of each, every track whose role has a recorded height on the session's date, and
the frames where that person stands upright; the fit is stored as the camera's intrinsics with
calibration_source "people" and its evidence (sessions, runs, frames, the camera's height and
tilt, standard deviations). A camera filmed in several sessions gathers evidence from all of
them. A checkerboard, a calibration file or typed-in intrinsics win: they are never replaced by
the people's estimate.
"""

from __future__ import annotations

import datetime as dt
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from clinic_app.domain.errors import FittingError, InvalidInput, NotFound
from clinic_app.domain.processing import PlacementMethod, ProcessingRun
from clinic_app.domain.sessions import Camera, CameraIntrinsics, SessionRecording

if TYPE_CHECKING:
    from clinic_app.geometry.self_calibration import CameraPose
    from clinic_app.persistence.database import Database


def camera_by_name(db: Database, name: str) -> Camera:
    """The camera called `name`; NotFound listing the known cameras otherwise."""
    from clinic_app.services import records

    try:
        return records.get_camera(db, name)
    except NotFound:
        known = [c.name for c in records.list_cameras(db)]
        listed = ", ".join(known) if known else "none yet (add one with `clinic-app cameras add`)"
        raise NotFound("There is no camera {name!r}. Known cameras: {listed}.",
                       name=name, listed=listed) from None


def _placement_for(db: Database, recording: SessionRecording, run: ProcessingRun
                   ) -> tuple[Any, dict[str, Any]]:
    from clinic_app.services.processing import ProcessingOptions, _placer

    old = run.parameters.get("placement") or {}
    cam = old.get("camera") or {}
    opts = ProcessingOptions(placement=PlacementMethod(run.placement), backend=run.backend,
                             mu=float(old.get("mu", 2.0)),
                             focal_model="paper" if cam.get("source") == "paper" else None)
    return _placer(db, recording, opts)


def replace_recording_runs(db: Database, recording_id: int) -> list[ProcessingRun]:
    """Place the newest finished run of the recording again with its current camera model."""
    from clinic_app.persistence.repositories import RunRepository
    from clinic_app.services import records
    from clinic_app.services.replacement import replace_with_roles

    recording = records.get_recording(db, recording_id)
    run = RunRepository(db).latest_done_run(int(recording_id))
    if run is None:
        return []
    placement = _placement_for(db, recording, run)
    return [replace_with_roles(db, int(run.id or 0), placement=placement)]


def set_recording_camera(db: Database, recording_id: int, camera_name: str, *,
                         replace: bool = True) -> tuple[SessionRecording, str | None,
                                                        list[ProcessingRun]]:
    """Attach (or replace) the camera that filmed a recording and re-place its finished run.

    Refused, with nothing stored: an unknown camera name (NotFound listing the known ones) and
    a calibration of another frame shape (InvalidInput). Returns the recording, the sentence
    saying how a calibration of another size was adapted (or None), and the new runs.
    """
    from clinic_app.persistence import audit
    from clinic_app.persistence import records as rec
    from clinic_app.services import records
    from clinic_app.services.camera_model import intrinsics_for_frames

    recording = records.get_recording(db, recording_id)
    camera = camera_by_name(db, camera_name)
    note = None
    if camera.intrinsics is not None:
        _, note = intrinsics_for_frames(camera.intrinsics, recording.width, recording.height,
                                        f"camera {camera.name!r}")
    with db.session() as s:
        rec.set_recording_camera(s, int(recording_id), camera.id)
        after = rec.recording(s, int(recording_id))
        child = rec.patient_by_id(s, rec.get_session(s, recording.session_id).child_id)
        audit.record(s, entity="recording", entity_id=int(recording_id), action="update",
                     patient_code=child.code if child else None, before=recording, after=after)
    runs = replace_recording_runs(db, int(recording_id)) if replace else []
    return after, note, runs


@dataclass(frozen=True)
class PeopleCalibration:
    camera: Camera
    pose: CameraPose
    runs_used: list[int]
    replaced: list[ProcessingRun]


def _camera_observations(db: Database, camera: Camera, size: tuple[int, int]
                         ) -> tuple[Any, list[int], list[int]]:
    from clinic_app.geometry.self_calibration import (
        StandingObservations,
        observations,
        standing_frames,
    )
    from clinic_app.persistence.repositories import RunRepository, SkeletonRepository
    from clinic_app.services import records

    runs, skeletons = RunRepository(db), SkeletonRepository(db)
    parts, used_runs, sessions = [], [], []
    recordings = [r for r in records.list_recordings(db, include_archived=True)
                  if r.camera_id == camera.id]
    if not recordings:
        raise InvalidInput("No recording is filmed by camera {camera_name!r}; attach it to "
                           "recordings with `clinic-app recordings set-camera` first.",
                           camera_name=camera.name)
    for recording in recordings:
        run = runs.latest_done_run(int(recording.id or 0))
        if run is None:
            continue
        heights = run.parameters.get("heights_m") or {}
        sx, sy = size[0] / recording.width, size[1] / recording.height
        if abs(sx / sy - 1) > 0.005:
            raise InvalidInput("Recording {recording_id} is {width}x{height} px, another shape "
                               "than camera {camera_name!r}'s {size}x{size2}: one camera "
                               "records one frame shape.",
                               recording_id=recording.id, width=recording.width, height=recording.height, camera_name=camera.name, size=size[0], size2=size[1])
        for info in skeletons.tracks(int(run.id or 0)):
            height = heights.get(info.manual_role or info.role)
            if height is None:
                continue
            series = skeletons.load_series(int(run.id or 0), info.track_id)
            kp = series.keypoints_2d.astype(np.float64) * np.array([sx, sy])
            ok = series.valid & standing_frames(series.joints_3d, kp, series.confidences,
                                                series.convention, size)
            if ok.any():
                group = int(run.id or 0) * 100 + int(info.track_id)
                parts.append(observations(kp[ok], series.convention, float(height),
                                          series.frames[ok], group=group))
        used_runs.append(int(run.id or 0))
        sessions.append(int(recording.session_id))
    if not used_runs:
        raise InvalidInput("No recording of camera {camera_name!r} has been processed yet; "
                           "process one (`clinic-app process`) and calibrate again.",
                           camera_name=camera.name)
    return StandingObservations.concatenate(parts), used_runs, sorted(set(sessions))


def calibrate_camera_from_people(db: Database, camera_name: str, *, replace: bool = True,
                                 bootstrap: int = 40) -> PeopleCalibration:
    """Estimate the camera's focal length, height and tilt from its recordings' standing people
    of known height, store it as the camera's calibration (source "people") and, with
    `replace`, re-place each recording's newest finished run with it.

    Refused (InvalidInput, nothing stored) for a camera calibrated otherwise, one without
    processed recordings, and too few standing frames.
    """
    from clinic_app.domain.camera_kinds import camera_kind
    from clinic_app.geometry.self_calibration import fit_camera_from_people
    from clinic_app.persistence import records as rec
    from clinic_app.services import records

    camera = camera_by_name(db, camera_name)
    if camera.calibrated:
        raise InvalidInput("Camera {camera_name!r} is calibrated ({value}); that calibration "
                           "is better than an estimate from the people and is kept.",
                           camera_name=camera.name, value=camera.calibration_source or 'manual')
    recordings = [r for r in records.list_recordings(db, include_archived=True)
                  if r.camera_id == camera.id]
    if camera.width and camera.height:
        size = (int(camera.width), int(camera.height))
    elif recordings:
        size = (int(recordings[0].width), int(recordings[0].height))
    else:
        raise InvalidInput("No recording is filmed by camera {camera_name!r}; attach it to "
                           "recordings with `clinic-app recordings set-camera` first.",
                           camera_name=camera.name)
    obs, used, sessions = _camera_observations(db, camera, size)
    kind = camera_kind(camera.kind)
    try:
        pose = fit_camera_from_people(obs, size, prior_focal_px=kind.focal_px(*size),
                                      prior_sd_log=kind.focal_sd_log, bootstrap=bootstrap)
    except FittingError as exc:
        raise InvalidInput(exc.template, details=exc.details, **exc.fields) from exc
    k = CameraIntrinsics(pose.focal_px, pose.focal_px, size[0] / 2, size[1] / 2, *size)
    evidence = {
        "method": "people of known height (single-view metrology)",
        "focal_px": round(pose.focal_px, 2), "focal_sd_px": round(pose.focal_sd_px, 2),
        "camera_height_m": round(pose.height_m, 3), "camera_height_sd_m": round(pose.height_sd_m, 3),
        "pitch_deg": round(pose.pitch_deg, 2), "pitch_sd_deg": round(pose.pitch_sd_deg, 2),
        "roll_deg": round(pose.roll_deg, 2), "roll_sd_deg": round(pose.roll_sd_deg, 2),
        "frames": pose.n_observations, "residual": round(pose.residual_rms, 4),
        "prior": {"kind": kind.name, "focal_px": round(pose.prior_focal_px, 2),
                  "sd_log": round(pose.prior_sd_log, 3)},
        "prior_decided": pose.prior_decided,
        "sessions": sessions, "runs": used,
        "calibrated_at": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
    }
    with db.session() as s:
        stored = rec.update_camera_calibration(s, int(camera.id or 0), k, "people", evidence)
    replaced: list[ProcessingRun] = []
    if replace:
        for recording in recordings:
            replaced += replace_recording_runs(db, int(recording.id or 0))
    return PeopleCalibration(stored, pose, used, replaced)
