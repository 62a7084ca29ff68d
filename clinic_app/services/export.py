"""A run's skeletons as a CSV file: one row per frame, person and joint.

Columns: frame, time_s, track, role, joint, x, y, z (metres, camera frame: x right, y down,
z forward), u_px, v_px (the joint's position in the image, in pixels of the recording as it was
imported, whatever size it was processed at: labels made by eye on the video can be checked
against any run), confidence (0..1). Frames where a person was not reconstructed are left out. The
file is written beside its destination and renamed into place, so an interrupted export never
leaves a half-written file under the requested name.
"""

from __future__ import annotations

import csv
import os
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from clinic_app.domain.errors import InvalidInput, NotFound
from clinic_app.io.atomic import atomic_write

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database

HEADER = ("frame", "time_s", "track", "role", "joint", "x", "y", "z", "u_px", "v_px",
          "confidence")


def export_run_csv(db: Database, run_id: int, path: str | os.PathLike[str], *,
                   filtered: bool = False, overwrite: bool = False) -> int:
    """Write run `run_id`'s skeletons to `path` (CSV); returns the number of data rows.

    The path is checked first (services.outputs): never the database or a recording, an
    existing file only with `overwrite`.
    """
    from clinic_app.geometry.conventions import get_convention
    from clinic_app.persistence.repositories import SkeletonRepository
    from clinic_app.services.outputs import checked_output

    target = checked_output(db, path, overwrite=overwrite, what="the export",
                            example="skeletons.csv")
    series = SkeletonRepository(db).load_run_series(run_id, filtered=filtered)
    if not series:
        what = "filtered skeletons" if filtered else "skeletons"
        raise NotFound("Run {run_id} has no {what} stored yet; process the recording first.",
                       run_id=run_id, what=what)
    rows = 0
    with atomic_write(target, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(HEADER)
        for s in sorted(series, key=lambda s: s.track_id):
            names = get_convention(s.convention).joints
            times = s.times_s
            for k in np.flatnonzero(s.valid):
                frame, t = int(s.frames[k]), f"{times[k]:.4f}"
                for j, name in enumerate(names):
                    x, y, z = (float(v) for v in s.joints_3d[k, j])
                    u, v = (float(c) for c in s.keypoints_2d[k, j])
                    writer.writerow((frame, t, s.track_id, s.role, name, f"{x:.5f}",
                                     f"{y:.5f}", f"{z:.5f}", f"{u:.2f}", f"{v:.2f}",
                                     f"{float(s.confidences[k, j]):.4f}"))
                    rows += 1
    return rows


#: Formats a person's skeleton can be written in, by file suffix.
PERSON_FORMATS = (".trc", ".c3d", ".bvh")


class PersonExport(NamedTuple):
    """What export_person wrote: frames, and (BVH only) frames filled by interpolation."""

    frames: int
    interpolated: int = 0


def export_person(db: Database, run_id: int, track_id: int, path: str | os.PathLike[str], *,
                  filtered: bool = False, y_up: bool = False,
                  overwrite: bool = False) -> PersonExport:
    """Write one person (track) of a run as TRC (OpenSim, Pose2Sim), C3D or BVH.

    One row per frame from the person's first to last frame, NaN (empty) where they were not
    reconstructed; markers are the joint names of the run's convention. Metres, camera frame
    (x right, y down, z forward), or with y_up the same points turned half round the x axis
    (x right, y up, z towards the camera), as OpenSim expects. BVH (io.bvh_write) is always
    Y up in centimetres, on the common joint set, with missing frames interpolated. The path
    is checked first (services.outputs), as for the CSV.
    """
    from clinic_app.geometry.conventions import get_convention, to_common
    from clinic_app.io.bvh_write import write_bvh
    from clinic_app.io.c3d import write_c3d
    from clinic_app.io.trc import write_trc
    from clinic_app.persistence.repositories import SkeletonRepository
    from clinic_app.services.outputs import checked_output

    suffix = Path(path).suffix.lower()
    if suffix not in PERSON_FORMATS:
        raise InvalidInput("A person is exported as {person_formats}; {path_name} is none of "
                           "these.",
                           person_formats=', '.join(PERSON_FORMATS), path_name=Path(path).name)
    target = checked_output(db, path, overwrite=overwrite, what="the export",
                            example=f"person{suffix}")
    repo = SkeletonRepository(db)
    if track_id not in {t.track_id for t in repo.tracks(run_id)}:
        raise NotFound("Run {run_id} has no person (track) {track_id}.",
                       run_id=run_id, track_id=track_id)
    s = repo.load_series(run_id, track_id, filtered=filtered)
    if not s.valid.any():
        raise NotFound("Person {track_id} of run {run_id} was never reconstructed.",
                       track_id=track_id, run_id=run_id)
    first, last = int(s.frames[s.valid][0]), int(s.frames[s.valid][-1])
    points = np.full((last - first + 1, s.joints_3d.shape[1], 3), np.nan)
    keep = s.valid & (s.frames >= first) & (s.frames <= last)
    points[s.frames[keep] - first] = s.joints_3d[keep]
    flip = np.array([1.0, -1.0, -1.0])  # half a turn round x: y up, z towards the camera
    if suffix == ".bvh":
        _, filled = write_bvh(target, to_common(points, s.convention) * flip, s.fps)
        return PersonExport(int(points.shape[0]), filled)
    if y_up:
        points = points * flip
    markers = get_convention(s.convention).joints
    if suffix == ".trc":
        write_trc(target, markers, points, s.fps, frame_numbers=np.arange(first, last + 1))
    else:
        write_c3d(target, markers, points, s.fps)
    return PersonExport(int(points.shape[0]))
