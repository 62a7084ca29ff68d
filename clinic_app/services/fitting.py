"""`fitted` placement of a finished run: each person's own skeleton fitted to their 2D joints.

A second pass from what a run stored (2D keypoints, confidences, the placed backend body), so
processing keeps its speed: the pose model never runs again. Each track is cut into stretches
of consecutive frames (a gap of more than `MAX_GAP_FRAMES` starts a new one, since smoothness
means nothing across it) and long stretches into windows of `WINDOW_FRAMES`, each fitted in one
batched optimisation (pose.skeleton_fit). The result is a new run (placement `fitted`,
parameters naming the run it came from); the old run stays as it was.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

from clinic_app.domain.errors import FittingError, InvalidInput
from clinic_app.domain.processing import PlacementMethod, ProcessingRun
from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.domain.skeleton import SkeletonSeries
from clinic_app.domain.task import TaskContext

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database
    from clinic_app.pose.skeleton_fit import FitWeights

#: Frames fitted together (bone lengths are refined over them; memory grows with it).
WINDOW_FRAMES = 600
#: A person missing for more frames than this starts a new stretch.
MAX_GAP_FRAMES = 5


def _stretches(frames: np.ndarray, ok: np.ndarray) -> list[np.ndarray]:
    """Indices (into frames) of runs of usable frames, split at gaps and every WINDOW_FRAMES."""
    idx = np.flatnonzero(ok)
    if idx.size == 0:
        return []
    cuts = np.flatnonzero(np.diff(frames[idx]) > MAX_GAP_FRAMES) + 1
    out: list[np.ndarray] = []
    for part in np.split(idx, cuts):
        out += [part[k : k + WINDOW_FRAMES] for k in range(0, part.size, WINDOW_FRAMES)]
    return out


def body_height_m(series: SkeletonSeries) -> float:
    """The stature the stored body reads (a person with no height on record)."""
    from clinic_app.geometry.stature import estimate_stature_m

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        st = float(np.nanmedian(estimate_stature_m(series.joints_3d[series.valid],
                                                   series.convention)))  # fmt: skip
    if not np.isfinite(st):
        raise FittingError(
            "Person {track_id} cannot be fitted: no height on record and no frame shows legs, "
            "hips, shoulders and head; enter the person's height.",
            track_id=series.track_id
        )
    return float(np.clip(st, 0.5, 2.5))


def fit_series(
    series: SkeletonSeries,
    intrinsics: CameraIntrinsics,
    height_m: float | None,
    image_size: tuple[int, int],
    *,
    weights: FitWeights | None = None,
    prior_fit_joints_m: np.ndarray | None = None,
    proportions_m: Mapping[str, float] | None = None,
) -> SkeletonSeries:
    """The same person with joints from their fitted skeleton (camera frame, metres).

    `series.joints_3d` are the per-frame placed joints (first guess and backend body);
    keypoints are in the pixels of `image_size`. height_m None: the body's own stature.
    prior_fit_joints_m (len(series), 20, 3): bone directions to prefer over the backend body's
    (pose.skeleton_fit.fit_skeleton); proportions_m: bone-group lengths giving the skeleton's
    proportions instead of the tables' (fit_skeleton).
    """
    from clinic_app.pose.skeleton_fit import fit_skeleton, to_convention, to_fit_joints
    from clinic_app.services.replacement import root_relative

    k = intrinsics
    if (k.width, k.height) != (int(image_size[0]), int(image_size[1])):
        k = k.scaled_to(int(image_size[0]), int(image_size[1]))
    height = float(height_m) if height_m is not None else body_height_m(series)
    placed = series.joints_3d.astype(np.float64)
    ok = series.valid & np.isfinite(placed).all(axis=(1, 2))
    out = placed.copy()
    for part in _stretches(series.frames, ok):
        body = root_relative(placed[part], series.convention)
        root0 = to_fit_joints(placed[part], series.convention)[:, 0]
        try:
            fit = fit_skeleton(
                series.keypoints_2d[part].astype(np.float64),
                series.confidences[part].astype(np.float64), body, series.convention, k,
                height, root0, fps=float(series.fps), weights=weights,
                prior_fit_joints_m=None if prior_fit_joints_m is None
                else prior_fit_joints_m[part], proportions_m=proportions_m,
            )  # fmt: skip
        except FittingError:
            continue  # no usable 2D joint in this stretch: it keeps its first placement
        out[part] = to_convention(fit.joints_m, body, series.convention)
    joints = out.astype(np.float32)
    valid = series.valid & np.isfinite(joints).all(axis=(1, 2))
    return dataclasses.replace(series, joints_3d=joints, valid=valid)


def _intrinsics(db: Database, run: ProcessingRun, recording: object) -> CameraIntrinsics:
    from clinic_app.services import records

    k = (run.parameters.get("placement") or {}).get("intrinsics")
    if k:
        return CameraIntrinsics(float(k["fx"]), float(k["fy"]), float(k["cx"]), float(k["cy"]),
                                int(k["width"]), int(k["height"]))  # fmt: skip
    camera_id = getattr(recording, "camera_id", None)
    camera = records.get_camera(db, camera_id) if camera_id else None
    if camera is None or camera.intrinsics is None:
        raise InvalidInput(
            "Fitted placement needs the camera's intrinsics; calibrate the recording's camera "
            "(checkerboard) or enter its factory values, then fit again."
        )
    return camera.intrinsics


def fit_run(db: Database, run_id: int, *, task: TaskContext | None = None) -> ProcessingRun:
    """A new finished run: `run_id`'s people with their own skeletons fitted (placement fitted).

    Raises InvalidInput for an unfinished run, a run with no person, or a camera without
    intrinsics.
    """
    from clinic_app.persistence.repositories import SkeletonRepository
    from clinic_app.pose.filtering import FilterParams, filter_series
    from clinic_app.services import records
    from clinic_app.services.replacement import _finished, store_derived_run

    skeletons = SkeletonRepository(db)
    run = _finished(db, run_id)
    tracks = skeletons.tracks(run_id)
    if not tracks:
        raise InvalidInput("Run {run_id} holds no person to fit.", run_id=run_id)
    recording = records.get_recording(db, run.recording_id)
    k = _intrinsics(db, run, recording)
    params = dict(run.parameters)
    heights: dict[str, float | None] = params.get("heights_m") or {}
    filter_params = params.get("filter")
    image_size = (int(recording.width), int(recording.height))
    roles = {t.track_id: (t.manual_role or t.role, t.role_cue) for t in tracks}
    placed: list[SkeletonSeries] = []
    for n, info in enumerate(tracks):
        if task is not None:
            task.check_cancelled()
            task.progress(n / len(tracks), "Fitting person {track}'s skeleton",
                          track=info.track_id)
        raw = skeletons.load_series(run_id, info.track_id)
        raw = fit_series(raw, k, heights.get(roles[info.track_id][0]), image_size)
        placed.append(raw)
        if filter_params is not None:
            placed.append(filter_series(raw, FilterParams(**filter_params)))
    placement = dict(params.get("placement") or {})
    placement.update(method=PlacementMethod.FITTED.value, intrinsics=dataclasses.asdict(k))
    derived = params | {"placement": placement, "fitted_from": int(run_id),
                        "roles": {str(t): r for t, (r, _) in sorted(roles.items())}}  # fmt: skip
    done = store_derived_run(db, run, tracks, placed, roles, derived, PlacementMethod.FITTED)
    if task is not None:
        task.progress(1.0, "Run {run} holds the fitted skeletons", run=done.id)
    return done
