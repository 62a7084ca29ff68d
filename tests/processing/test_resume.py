"""Real video end to end: ids kept through the clip, and a killed or cancelled run resumed
gives exactly the series of an uninterrupted run (multi_cam01.mp4 at 640 px)."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.domain.errors import Cancelled
from clinic_app.domain.processing import RunStatus
from clinic_app.domain.task import TaskContext
from clinic_app.persistence.database import open_database
from clinic_app.persistence.repositories import RunRepository, SkeletonRepository
from clinic_app.services.processing import process_recording
from tests.conftest import shared_file
from tests.processing.helpers import (
    CHUNK,
    CLI_OPTIONS,
    add_recording,
    add_session,
    assert_same_series,
    kill_cli_part_way,
    options,
    stored_arrays,
)

pytestmark = pytest.mark.slow
VIDEO = "pose2sim/multi_cam01.mp4"


@pytest.fixture(scope="module")
def baseline(tmp_path_factory: pytest.TempPathFactory):
    """One uninterrupted run of the whole clip, in its own migrated SQLite file."""
    video = shared_file(VIDEO)
    path = tmp_path_factory.mktemp("baseline") / "clinic.sqlite3"
    db = open_database(path)
    rec = add_recording(db, add_session(db), video)
    run = process_recording(db, rec.id, options=options(), chunk_frames=CHUNK)
    arrays = stored_arrays(db, run.id)
    tracks = SkeletonRepository(db).tracks(run.id)
    db.dispose()
    return {"run": run, "arrays": arrays, "tracks": tracks, "frames": rec.frame_count}


def test_run_is_done_and_records_how_it_was_made(baseline) -> None:
    run = baseline["run"]
    assert run.status is RunStatus.DONE and run.frames_done == baseline["frames"] == 100
    p = run.parameters
    assert p["versions"]["clinic_app"] and p["versions"]["ai-edge-litert"] != "absent"
    assert p["versions"]["backend"] == run.backend_version
    assert p["placement"]["method"] == "crmh-p" and p["placement"]["focal_model"]["slope"] > 0
    assert p["heights_m"] == {"child": 1.10, "therapist": 1.75}
    assert p["max_long_side"] == 640 and p["filter"]["max_gap_s"] > 0


def test_both_people_keep_their_track_ids_through_the_clip(baseline) -> None:
    raw = {tid: a for (tid, filtered), a in baseline["arrays"].items() if not filtered}
    by_length = sorted(raw, key=lambda t: -int(raw[t]["valid"].sum()))
    main = by_length[:2]
    for tid in main:
        a = raw[tid]
        assert int(a["valid"].sum()) >= 95, f"track {tid} seen in {int(a['valid'].sum())} frames"
        # The same person all along: the box centre never jumps across the picture.
        centres = (a["boxes"][:, :2] + a["boxes"][:, 2:]) / 2
        steps = np.linalg.norm(np.diff(centres, axis=0), axis=1)
        assert steps.max() < 0.1 * 1920, f"track {tid} jumps {steps.max():.0f} px"
    # No other long-lived track stands in for one of them part of the time.
    others = [t for t in by_length[2:] if int(raw[t]["valid"].sum()) >= 10]
    for tid in others:  # e.g. the bystander: elsewhere in the picture
        far = np.linalg.norm(
            raw[tid]["boxes"][:, :2].mean(0) - raw[main[0]]["boxes"][:, :2].mean(0))
        assert far > 100
    roles = {t.track_id: (t.role, t.role_cue) for t in baseline["tracks"]}
    assert {roles[t][0] for t in main} <= {"child", "therapist", "other", "unknown"}


def test_sigkill_part_way_then_resume_gives_the_same_series(baseline, tmp_path) -> None:
    video = shared_file(VIDEO)
    url = str(tmp_path / "killed.sqlite3")
    db = open_database(url)
    rec = add_recording(db, add_session(db), video)
    stored = kill_cli_part_way(url, rec.id, 2 * CHUNK, CLI_OPTIONS)
    assert 0 < stored < 100
    killed = RunRepository(db).runs_for_recording(rec.id)[-1]
    assert killed.status is RunStatus.RUNNING  # it never had the chance to say otherwise
    run = process_recording(db, rec.id, options=options(), chunk_frames=CHUNK)
    assert run.id == killed.id and run.status is RunStatus.DONE and run.frames_done == 100
    assert_same_series(stored_arrays(db, run.id), baseline["arrays"])
    db.dispose()


@pytest.mark.parametrize("ahead", [False, True], ids=["in-loop", "estimating-ahead"])
def test_cancel_then_resume_gives_the_same_series(baseline, database, ahead) -> None:
    """Also with the estimator ahead of the loop: the state stored at a cut must be the one
    after the cut's frame, not after the frames estimated beyond it."""
    rec = add_recording(database, add_session(database), shared_file(VIDEO))
    task = TaskContext()
    task.on_progress = lambda fraction, message: task.cancel() if fraction >= 0.5 else None
    with pytest.raises(Cancelled):
        process_recording(database, rec.id, options=options(estimate_ahead=ahead),
                          chunk_frames=CHUNK, task=task)
    cancelled = RunRepository(database).runs_for_recording(rec.id)[-1]
    assert cancelled.status is RunStatus.CANCELLED and 0 < cancelled.frames_done < 100
    run = process_recording(database, rec.id, options=options(estimate_ahead=ahead),
                            chunk_frames=CHUNK)
    assert run.id == cancelled.id and run.status is RunStatus.DONE
    assert_same_series(stored_arrays(database, run.id), baseline["arrays"])


def test_estimating_ahead_gives_the_series_of_estimating_in_the_loop(baseline, database) -> None:
    """The baseline called the estimator in the processing loop (the default); the same run
    with the estimator in its own thread ahead of the loop stores exactly the same series."""
    rec = add_recording(database, add_session(database), shared_file(VIDEO))
    run = process_recording(database, rec.id, options=options(estimate_ahead=True),
                            chunk_frames=CHUNK)
    assert run.status is RunStatus.DONE and run.frames_done == 100
    assert_same_series(stored_arrays(database, run.id), baseline["arrays"])


def test_lanes_estimating_ahead_cancelled_and_resumed_give_the_same_series(baseline,
                                                                          database) -> None:
    """A frame's model runs shared out over lanes (pose.blazepose.lanes), the estimator ahead
    of the loop, cancelled half way and resumed: the baseline's series exactly, and the lanes'
    threads ended with each run."""
    import threading

    lanes = options(estimate_ahead=True, estimator={"lanes": True})
    rec = add_recording(database, add_session(database), shared_file(VIDEO))
    task = TaskContext()
    task.on_progress = lambda fraction, message: task.cancel() if fraction >= 0.5 else None
    with pytest.raises(Cancelled):
        process_recording(database, rec.id, options=lanes, chunk_frames=CHUNK, task=task)
    assert not [t for t in threading.enumerate() if t.name.startswith("blazepose-lane")]
    run = process_recording(database, rec.id, options=lanes, chunk_frames=CHUNK)
    assert run.status is RunStatus.DONE and run.frames_done == 100
    assert_same_series(stored_arrays(database, run.id), baseline["arrays"])
    assert not [t for t in threading.enumerate() if t.name.startswith("blazepose-lane")]
