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
from typing import TYPE_CHECKING

import numpy as np

from clinic_app.domain.errors import NotFound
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
        raise NotFound(f"Run {run_id} has no {what} stored yet; process the recording first.")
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
