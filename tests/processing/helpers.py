"""Shared set-up for the processing tests: a child, a therapist, a session and a recording."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from clinic_app.domain.sessions import SessionRecording
from clinic_app.persistence.database import Database
from clinic_app.persistence.repositories import SkeletonRepository
from clinic_app.services import records
from clinic_app.services.processing import ProcessingOptions

#: Short real-video runs: frames scaled to 640 px on the long side, chunks of 20 frames, a
#: swap window (and look-ahead) of 0.2 s so that chunks are committed during a 100-frame clip.
OPTIONS = dict(max_long_side=640, swap_window_s=0.2)
CHUNK = 20
CLI_OPTIONS = ["--max-long-side", "640", "--swap-window", "0.2", "--chunk-frames", str(CHUNK)]


def options(**changes) -> ProcessingOptions:
    return ProcessingOptions(**(OPTIONS | changes))


def add_session(db: Database, *, child: str = "C001", therapist: str | None = "T001",
                day: str = "2024-06-01") -> int:
    """A session of a 1.10 m child with a 1.75 m therapist; returns its id."""
    records.register_patient(db, child, "child")
    records.add_height(db, child, "2024-01-10", 1.10)
    if therapist is not None:
        records.register_patient(db, therapist, "therapist")
        records.add_height(db, therapist, "2024-01-10", 1.75)
    return records.create_session(db, child, therapist, day).id


def add_recording(db: Database, session_id: int, path: Path) -> SessionRecording:
    return records.import_recording(db, session_id, path)


def stored_arrays(db: Database, run_id: int) -> dict[tuple[int, bool], dict[str, np.ndarray]]:
    """Every stored array of a run by (track, filtered), for exact comparison."""
    repo = SkeletonRepository(db)
    out = {}
    for filtered in (False, True):
        for s in repo.load_run_series(run_id, filtered=filtered):
            out[(s.track_id, filtered)] = {
                "frames": s.frames, "joints_3d": s.joints_3d, "keypoints_2d": s.keypoints_2d,
                "confidences": s.confidences, "boxes": s.boxes, "valid": s.valid,
                "role": np.array(s.role),
            }
    return out


def assert_same_series(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for key in a:
        for name in a[key]:
            np.testing.assert_array_equal(a[key][name], b[key][name], err_msg=f"{key} {name}")


def kill_cli_part_way(db_url: str, recording_id: int, frames_before_kill: int,
                      extra: list[str], timeout_s: float = 120.0) -> int:
    """Run `clinic-app process` in a child process and SIGKILL it once enough is committed.

    Returns the frames stored when it was killed.
    """
    from clinic_app.persistence.database import open_database
    from clinic_app.persistence.repositories import RunRepository

    cmd = [sys.executable, "-m", "clinic_app", "--db", db_url, "process", str(recording_id),
           "--quiet", *extra]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            env=os.environ.copy())
    db = open_database(db_url, upgrade=False)
    try:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            runs = RunRepository(db).runs_for_recording(recording_id)
            if runs and runs[-1].frames_done >= frames_before_kill:
                break
            if proc.poll() is not None:
                raise AssertionError(f"the child ended before the kill: {proc.stderr.read()!r}")
            time.sleep(0.02)
        else:
            raise AssertionError("the child stored nothing in time")
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
        assert proc.returncode == -signal.SIGKILL
        return RunRepository(db).runs_for_recording(recording_id)[-1].frames_done
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stderr.close()
        db.dispose()
