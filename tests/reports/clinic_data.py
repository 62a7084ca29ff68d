"""A clinic database with a child's processed sessions, written through the real services.

Recordings are real video files imported by services.records (the Pose2Sim clips from
../shared/data, and short clips this module writes with OpenCV where more sessions are needed,
since one file can be imported only once); skeleton series are known motions committed through
the SkeletonRepository exactly as the processing pipeline commits them.
"""

from __future__ import annotations

import datetime as dt
from pathlib import Path

import numpy as np

from clinic_app.domain.skeleton import RoleCue, TrackChunk
from clinic_app.persistence.database import Database
from clinic_app.persistence.repositories import RunRepository, SkeletonRepository
from clinic_app.services import records
from tests.metrics.motions import abduction_direction, set_arm, standing

CHILD, THERAPIST = "C017", "T-PJ"
CHILD_HEIGHT_M, THERAPIST_HEIGHT_M = 1.05, 1.70
FOCAL = {"id": None, "name": "Santos et al. (paper)", "slope": 164.47, "intercept": 135.23}


def write_clip(path: Path, frames: int, fps: float = 30.0, seed: int = 0) -> Path:
    """A small real video file (mp4v) with content unique to `seed`."""
    import cv2

    rng = np.random.default_rng(seed)
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, (64, 48))
    base = rng.integers(0, 255, (48, 64, 3), dtype=np.uint8)
    for k in range(frames):
        writer.write(np.roll(base, k, axis=1))
    writer.release()
    return path


def register_people(db: Database) -> None:
    records.register_patient(db, CHILD, "child", birth_year_month="2020-03")
    records.add_height(db, CHILD, "2026-01-10", CHILD_HEIGHT_M)
    records.register_patient(db, THERAPIST, "therapist")
    records.add_height(db, THERAPIST, "2025-06-01", THERAPIST_HEIGHT_M)


def person_motion(n: int, fps: float, peak_deg: float, centre, scale: float, lag_s: float = 0.0
                  ) -> np.ndarray:
    """Both arms raised sideways and lowered, between 10 degrees and peak_deg, at 0.5 Hz."""
    j = standing(n, centre=centre, scale=scale)
    t = np.arange(n) / fps - lag_s
    angle = 10 + (peak_deg - 10) * (0.5 - 0.5 * np.cos(2 * np.pi * 0.5 * t))
    for side in ("left", "right"):
        set_arm(j, side, abduction_direction(side, angle), scale=scale)
    return j


def _chunk(track_id: int, role: str, joints: np.ndarray, valid: np.ndarray, conf: float
           ) -> TrackChunk:
    n, nj = joints.shape[:2]
    keep = np.flatnonzero(valid)
    j = joints[keep].astype(np.float32)
    return TrackChunk(
        track_id=track_id, role=role, role_cue=RoleCue.SUIT if role == "therapist"
        else RoleCue.GEOMETRY, convention="blazepose33", frames=keep.astype(np.int32),
        joints_3d=j, keypoints_2d=np.zeros((keep.size, nj, 2), np.float32),
        confidences=np.full((keep.size, nj), conf, np.float32),
        boxes=np.tile(np.array([10, 10, 50, 40], np.float32), (keep.size, 1)),
        valid=np.ones(keep.size, bool))


def add_processed_session(db: Database, day: dt.date, video: Path, child_peak_deg: float,
                          child_coverage: float = 1.0, confidence: float = 0.9) -> int:
    """A session with one recording processed into a child and a therapist track; its run id."""
    session = records.create_session(db, CHILD, THERAPIST, day, activity="imitation game")
    rec = records.import_recording(db, session.id, video)
    n, fps = rec.frame_count, rec.fps
    runs = RunRepository(db)
    run = runs.create_run(rec.id, "blazepose", "0.10.14", "crmh-p",
                          {"placement": {"method": "crmh-p", "mu": 2.0, "focal_model": FOCAL}})
    runs.set_status(run.id, "running")
    child = person_motion(n, fps, child_peak_deg, (-0.3, 0.25, 2.3), CHILD_HEIGHT_M / 1.7,
                          lag_s=0.3)
    adult = person_motion(n, fps, 100.0, (0.6, 0.0, 2.6), 1.0)
    valid = np.arange(n) < round(child_coverage * n)
    SkeletonRepository(db).commit_chunk(
        run.id, 0, n, [_chunk(1, "child", child, valid, confidence),
                       _chunk(2, "therapist", adult, np.ones(n, bool), 0.95)], None)
    runs.set_status(run.id, "done", fps_measured=12.0)
    return run.id


def build_history(db: Database, tmp: Path, shared_videos: list[Path]) -> list[dt.date]:
    """Five months of sessions: the child's arm peak rises 70 -> 110 degrees; the third session
    is poorly reconstructed (child in view 30 % of the time)."""
    register_people(db)
    days = [dt.date(2026, 3, 2), dt.date(2026, 4, 6), dt.date(2026, 5, 4), dt.date(2026, 6, 1),
            dt.date(2026, 7, 6)]
    peaks = [70.0, 80.0, 90.0, 100.0, 110.0]
    videos = list(shared_videos)
    while len(videos) < len(days):
        videos.append(write_clip(tmp / f"clip{len(videos)}.mp4", 240, seed=len(videos)))
    for k, (day, peak) in enumerate(zip(days, peaks, strict=True)):
        add_processed_session(db, day, videos[k], peak, child_coverage=0.3 if k == 2 else 1.0)
    return days
