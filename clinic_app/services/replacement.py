"""Re-placing a finished run's people after their roles were corrected.

CRMH-p's depth of a person follows from the height of the role they have (eq. 2 with
f = focal_model(height)), and metric-height scales the body to that height. A track whose role
the therapist corrects in review (or that the run learnt late) was placed with the wrong
height; this service places every track again with the height of its final role (the user's
manual role first) from what the run stored: the 2D keypoints, boxes and confidences, and the
root-relative body (the stored joints less their pelvis). The weak-perspective camera is fitted
again from those (geometry.weak_perspective), so no frame has to be decoded or estimated
again: seconds for an hour, where processing again would take an hour.

The result is a new run, derived from the old one (its parameters say so and which role each
track had); the old run stays as it was. Reports and review use the newest finished run of a
recording, so they show the corrected placement at once.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.ids import stored_id
from clinic_app.domain.placement import PlacementSpec
from clinic_app.domain.processing import ProcessingRun, RunStatus
from clinic_app.domain.skeleton import PersonFrame, SkeletonSeries, TrackChunk, TrackRole
from clinic_app.domain.task import TaskContext

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database

#: Frames per committed chunk of the derived run.
CHUNK_FRAMES = 3000


def placer_from_parameters(info: dict[str, Any]) -> Any:
    """The placer a run used, rebuilt from the placement it recorded (a PlacementSpec's JSON)."""
    from clinic_app.geometry.placement import placer_from_spec

    return placer_from_spec(PlacementSpec.from_json(info))


def root_relative(joints: np.ndarray, convention: str) -> np.ndarray:
    """(N, J, 3) joints less their pelvis (the mean of the hips): the body before placement."""
    from clinic_app.geometry.conventions import get_convention

    conv = get_convention(convention)
    hips = [conv.index("left_hip"), conv.index("right_hip")]
    pelvis = np.asarray(joints, np.float64)[:, hips].mean(axis=1, keepdims=True)
    return np.asarray(joints, np.float64) - pelvis


def raw_body(series: SkeletonSeries, rows: np.ndarray | None = None) -> np.ndarray:
    """(n, J, 3) the backend's root-relative body of `series` (at `rows`, default all): the
    stored joints less their pelvis, divided by the factor they were scaled by to the
    person's height (SkeletonSeries.body_scale; geometry.placement.height_scale)."""
    idx = np.arange(len(series)) if rows is None else np.asarray(rows)
    rel = root_relative(series.joints_3d[idx], series.convention)
    if series.body_scale is None:
        return rel
    scale = np.asarray(series.body_scale, np.float64)[idx]
    scale = np.where(np.isfinite(scale) & (scale > 0), scale, 1.0)
    return rel / scale[:, None, None]


def body_stature_frames(fps: float, swap_window_s: float | None) -> int:
    """How many of a track's first frames processing took the body's own stature from (the
    swap repair's look-ahead, services.pipeline), so re-placement takes the same."""
    window = 1.5 if swap_window_s is None else float(swap_window_s)
    return max(1, int(round(window * float(fps))))


def replace_series(series: SkeletonSeries, placer: Any, height_m: float | None,
                   image_size: tuple[int, int], *, stature_frames: int | None = None
                   ) -> SkeletonSeries:
    """The same person placed again with `height_m` (None: the body's own stature), with a
    body of that height (geometry.placement.height_scale_for_stature; the body's own stature
    is the median over the track's first `stature_frames` frames, all of them if None)."""
    from clinic_app.geometry.placement import (
        body_statures_m,
        height_scale_for_stature,
        place_joints,
    )
    from clinic_app.geometry.weak_perspective import fit_weak_perspective

    out = series.joints_3d.astype(np.float64).copy()
    ok = np.flatnonzero(series.valid)
    scale = 1.0
    if ok.size:
        rel = raw_body(series, ok)
        kp = series.keypoints_2d[ok].astype(np.float64)
        conf = series.confidences[ok].astype(np.float64)
        boxes = series.boxes[ok].astype(np.float64)
        cams = fit_weak_perspective(rel, kp, conf, boxes)
        people = [PersonFrame(box_xyxy=boxes[i], keypoints_2d=kp[i], confidences=conf[i],
                              joints_3d=rel[i], cam=cams[i], convention=series.convention)
                  for i in range(ok.size)]
        first = series.frames[ok] < (int(series.frames[0]) + stature_frames
                                     if stature_frames is not None else np.inf)
        st = body_statures_m(rel[first], series.convention)
        st = st[np.isfinite(st)]
        scale = height_scale_for_stature(height_m, float(np.median(st)) if st.size else None,
                                         placer=placer)
        out[ok] = place_joints(placer, people, [height_m] * ok.size, image_size,
                               body_scale=np.full(ok.size, scale))
    joints = out.astype(np.float32)
    valid = series.valid & np.isfinite(joints).all(axis=(1, 2))
    placed = dataclasses.replace(series, joints_3d=joints, valid=valid,
                                 body_scale=np.full(len(series), scale, np.float32))
    if getattr(placer, "name", None) == "fitted":
        from clinic_app.services.fitting import fit_series

        placed = fit_series(placed, placer.intrinsics, height_m, image_size)
    return placed


def _chunk(series: SkeletonSeries, lo: int, hi: int, role: TrackRole, cue: str) -> TrackChunk | None:
    sel = (series.frames >= lo) & (series.frames < hi)
    if not sel.any():
        return None
    scale = 1.0 if series.body_scale is None else float(np.median(series.body_scale[sel]))
    return TrackChunk(
        track_id=series.track_id, role=role, role_cue=cue, convention=series.convention,
        frames=series.frames[sel].astype(np.int32), joints_3d=series.joints_3d[sel],
        keypoints_2d=series.keypoints_2d[sel], confidences=series.confidences[sel],
        boxes=series.boxes[sel], valid=series.valid[sel], filtered=series.filtered,
        body_scale=scale,
    )


def _finished(db: Database, run_id: int) -> ProcessingRun:
    from clinic_app.persistence.repositories import RunRepository

    run = RunRepository(db).get_run(run_id)
    if run.status is not RunStatus.DONE:
        raise InvalidInput("Run {run_id} is {status_value}; finish it (process the recording "
                           "again to resume) before correcting its roles.",
                           run_id=run_id, status_value=run.status.value)
    return run


def replace_with_roles(db: Database, run_id: int, *,
                       task: TaskContext | None = None,
                       placement: tuple[Any, dict[str, Any]] | None = None) -> ProcessingRun:
    """A new finished run: `run_id`'s people placed with the heights of their final roles.

    placement: (placer, its record) to place with instead of the run's own (a camera attached
    or calibrated since: services.camera_calibration); the new run records it.
    Raises InvalidInput for a run that is not finished (resume it first) or holds no person.
    """
    from clinic_app.geometry.placement import placer_from_spec
    from clinic_app.persistence.repositories import SkeletonRepository
    from clinic_app.pose.filtering import FilterParams, filter_series
    from clinic_app.services import records

    skeletons = SkeletonRepository(db)
    run = _finished(db, run_id)
    tracks = skeletons.tracks(run_id)
    if not tracks:
        raise InvalidInput("Run {run_id} holds no person to place again.", run_id=run_id)
    recording = records.get_recording(db, run.recording_id)
    params = dict(run.parameters)
    if placement is not None:
        placer, params["placement"] = placement
    else:
        placer = placer_from_spec(PlacementSpec.from_json(params.get("placement"),
                                                          default_method=run.placement))
    heights: dict[str, float | None] = params.get("heights_m") or {}
    filter_params = params.get("filter")
    image_size = (int(recording.width), int(recording.height))

    roles = {t.track_id: (t.manual_role or t.role, t.role_cue) for t in tracks}
    placed: list[SkeletonSeries] = []
    for k, info in enumerate(tracks):
        if task is not None:
            task.check_cancelled()
            task.progress(k / len(tracks), "Placing person {track} again", track=info.track_id)
        role = roles[info.track_id][0]
        raw = skeletons.load_series(run_id, info.track_id)
        raw = replace_series(raw, placer, heights.get(role), image_size,
                             stature_frames=body_stature_frames(recording.fps,
                                                                params.get("swap_window_s")))
        placed.append(raw)
        if filter_params is not None:
            placed.append(filter_series(raw, FilterParams(**filter_params)))

    derived = params | {
        "replaced_from": int(run_id),
        "roles": {str(t): r for t, (r, _) in sorted(roles.items())},
    }
    done = store_derived_run(db, run, tracks, placed, roles, derived, run.placement)
    if task is not None:
        task.progress(1.0, "Run {run} holds the corrected placement", run=done.id)
    return done


def store_derived_run(db: Database, run: ProcessingRun, tracks: Sequence[Any],
                      placed: Sequence[SkeletonSeries], roles: dict[int, tuple[Any, str]],
                      parameters: dict[str, Any], placement: Any) -> ProcessingRun:
    """A new finished run of `run`'s recording holding `placed`, chunk by chunk.

    The user's manual roles of `tracks` are carried over; the old run stays as it was.
    """
    from clinic_app.persistence.repositories import RunRepository, SkeletonRepository

    runs, skeletons = RunRepository(db), SkeletonRepository(db)
    evidence = {t.track_id: (t.suggested_role, t.suggested_cue, t.role_confidence, t.role_reason)
                for t in tracks}
    new = runs.create_run(stored_id(run.recording_id, "recording"), run.backend,
                          run.backend_version, placement, parameters)
    new_id = stored_id(new.id, "run")
    runs.set_status(new_id, RunStatus.RUNNING)
    last = max((int(s.frames[-1]) + 1 for s in placed if len(s)), default=0)
    total = max(int(run.frames_done), last)
    times = skeletons.frame_times(stored_id(run.id, "run"))  # the same frames, the same times
    for lo in range(0, max(total, 1), CHUNK_FRAMES):
        hi = min(lo + CHUNK_FRAMES, total)
        chunks = [c for s in placed
                  if (c := _chunk(s, lo, hi, *roles[s.track_id])) is not None]
        chunk_times = None
        if times is not None:
            chunk_times = np.full(max(hi - lo, 0), np.nan)
            known = times[lo:hi]
            chunk_times[:known.size] = known
        skeletons.commit_chunk(new_id, lo, hi, chunks, None, chunk_times)
    # The automatic suggestion stays the cues' (with their confidence); the user's word is
    # stored as the manual role beside it, as on the old run.
    skeletons.update_track_roles(new_id, evidence)
    for t in tracks:
        if t.manual_role is not None:
            skeletons.set_manual_role(new_id, t.track_id, t.manual_role)
    return runs.set_status(new_id, RunStatus.DONE, fps_measured=run.fps_measured)


def set_roles_and_replace(db: Database, run_id: int, roles: dict[int, str | None], *,
                          task: TaskContext | None = None) -> ProcessingRun:
    """Store the user's roles for tracks of `run_id` (None: back to automatic) and re-place.

    The roles are stored on the old run too, so its review shows what the user said.
    """
    from clinic_app.persistence.repositories import SkeletonRepository

    roles = {k: None if r is None else TrackRole.parse(r) for k, r in roles.items()}
    _finished(db, run_id)
    skeletons = SkeletonRepository(db)
    known = {t.track_id for t in skeletons.tracks(run_id)}
    missing = sorted(set(map(int, roles)) - known)
    if missing:
        raise InvalidInput("Run {run_id} has no person (track) {missing}.",
                           run_id=run_id, missing=missing[0])
    for track_id, role in roles.items():
        skeletons.set_manual_role(run_id, int(track_id), role)
    return replace_with_roles(db, run_id, task=task)
