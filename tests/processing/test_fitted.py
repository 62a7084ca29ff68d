"""Processing with placement `fitted`: metric-height frame by frame, then the fitted pass as a
new run derived from it (the metric-height run kept); refitting is not repeated."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.processing import PlacementMethod, RunStatus
from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.persistence.repositories import RunRepository, SkeletonRepository
from clinic_app.services import records
from clinic_app.services.processing import process_recording
from tests.conftest import shared_file
from tests.processing.helpers import CHUNK, add_session, options

pytestmark = pytest.mark.slow
CAM01 = CameraIntrinsics(1681.245, 1681.075, 532.974, 948.137, 1088, 1920)


def test_fitted_run_is_derived_from_a_kept_metric_height_run(database):
    session = add_session(database)
    records.add_camera(database, "cam01", width=1088, height=1920, intrinsics=CAM01)
    rec = records.import_recording(database, session, shared_file("pose2sim/single_cam01.mp4"),
                                   camera_name="cam01")  # fmt: skip
    opts = options(max_frames=30, placement=PlacementMethod.FITTED)
    fitted = process_recording(database, rec.id, options=opts,
                               chunk_frames=CHUNK)  # fmt: skip
    assert fitted.placement is PlacementMethod.FITTED and fitted.status is RunStatus.DONE
    source = RunRepository(database).get_run(fitted.parameters["fitted_from"])
    assert source.placement is PlacementMethod.METRIC_HEIGHT and source.status is RunStatus.DONE
    assert fitted.parameters["placement"]["method"] == "fitted"
    skeletons = SkeletonRepository(database)
    tracks = {t.track_id for t in skeletons.tracks(fitted.id)}
    assert tracks == {t.track_id for t in skeletons.tracks(source.id)}
    # the man (the tallest track): his thigh keeps one length in every frame; it moved
    man = max((skeletons.load_series(fitted.id, t) for t in tracks),
              key=lambda s: int(s.valid.sum()) * float(np.nanmax(np.ptp(s.keypoints_2d[..., 1],
                                                                          axis=1))))  # fmt: skip
    ok = man.valid
    thigh = np.linalg.norm(man.joints_3d[ok, 25] - man.joints_3d[ok, 23], axis=-1)
    assert ok.sum() >= 25 and np.ptp(thigh) < 1e-4
    before = skeletons.load_series(source.id, man.track_id)
    assert np.abs(before.joints_3d[ok] - man.joints_3d[ok]).max() > 0.01
    # asked again: the same fitted run, nothing fitted twice
    again = process_recording(database, rec.id, options=opts,
                              chunk_frames=CHUNK)  # fmt: skip
    assert again.id == fitted.id


def test_only_a_finished_run_with_people_is_fitted(database):
    from clinic_app.services.fitting import fit_run

    session = add_session(database)
    rec = records.import_recording(database, session, shared_file("pose2sim/single_cam01.mp4"),
                                   camera_name="phone")  # fmt: skip
    runs = RunRepository(database)
    run = runs.create_run(rec.id, "blazepose", "1", PlacementMethod.METRIC_HEIGHT, {})
    with pytest.raises(InvalidInput, match=f"Run {run.id} is pending; finish it"):
        fit_run(database, run.id)
    runs.set_status(run.id, RunStatus.DONE)
    with pytest.raises(InvalidInput, match=f"Run {run.id} holds no person to fit"):
        fit_run(database, run.id)
    assert len(runs.runs_for_recording(rec.id)) == 1  # nothing derived
