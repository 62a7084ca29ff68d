"""`clinic-app bench storage`: write and read back a long two-person session's skeletons.

By default one hour at 30 fps (108,000 frames) of two people with 33 joints, written through
SkeletonRepository.commit_chunk exactly as the processing service does (chunk by chunk, each
with its resume state) into a fresh SQLite file, then one person's whole series read back.
Targets (issue 2): >= 50,000 person-frames written per second, < 1 s to read one series,
<= 1 KB per person-frame in the database file.

The motion is synthetic but shaped like real data (smooth joint paths, small jitter, about 10 %
of frames where a person is lost and the arrays hold NaN), because compression depends on it.
"""

from __future__ import annotations

import argparse
import datetime as dt
import tempfile
import time
from pathlib import Path
from typing import Any

DESCRIPTION = "skeleton storage: person-frames written/s, series read time, bytes per person-frame"

TARGET_WRITE_PF_S = 50_000
TARGET_READ_S = 1.0
TARGET_BYTES_PF = 1024


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--minutes", type=float, default=60.0, help="session length (default 60)")
    parser.add_argument("--fps", type=float, default=30.0)
    parser.add_argument("--people", type=int, default=2)
    parser.add_argument("--joints", type=int, default=33)
    parser.add_argument("--chunk-frames", type=int, default=300,
                        help="frames per committed chunk (default 300 = 10 s at 30 fps)")
    parser.add_argument("--codec", choices=["f32", "f32z"], default="f32",
                        help="f32: raw float32 (the default); f32z: byte-shuffled zlib")
    parser.add_argument("--file", type=Path, help="SQLite file to write (default: a temp file)")


class _Motion:
    """Smooth synthetic joint paths for one person (metres / px), deterministic per seed."""

    def __init__(self, joints: int, seed: int) -> None:
        import numpy as np

        rng = np.random.default_rng(seed)
        self.rng = rng
        self.base = rng.normal(0, 0.3, size=(joints, 3)).astype(np.float32)
        self.base[:, 2] += 2.2  # in the therapy zone, 1.9-2.5 m from the camera
        self.freq = rng.uniform(0.1, 1.5, size=(joints, 3)).astype(np.float32)
        self.phase = rng.uniform(0, 2 * np.pi, size=(joints, 3)).astype(np.float32)
        self.joints = joints

    def chunk(self, start: int, stop: int, fps: float) -> dict[str, Any]:
        import numpy as np

        n = stop - start
        t = (np.arange(start, stop, dtype=np.float32) / fps)[:, None, None]
        joints = self.base + 0.15 * np.sin(self.freq * t + self.phase)
        joints += self.rng.normal(0, 0.003, size=joints.shape).astype(np.float32)
        kp = joints[..., :2] / joints[..., 2:3] * 500.0 + np.float32(320.0)
        conf = np.clip(0.8 + self.rng.normal(0, 0.1, size=(n, self.joints)), 0, 1)
        valid = self.rng.random(n) > 0.1
        lo, hi = kp.min(axis=1), kp.max(axis=1)
        boxes = np.concatenate([lo, hi], axis=1)
        for arr in (joints, kp, boxes):
            arr[~valid] = np.nan
        conf[~valid] = 0
        return {
            "frames": np.arange(start, stop, dtype=np.int32),
            "joints_3d": joints.astype(np.float32),
            "keypoints_2d": kp.astype(np.float32),
            "confidences": conf.astype(np.float32),
            "boxes": boxes.astype(np.float32),
            "valid": valid,
        }


def _recording(db, frame_count: int, fps: float) -> int:
    """A patient, session and recording row for the run to hang on (no video file needed)."""
    from clinic_app.persistence import records
    from clinic_app.services import records as svc

    svc.register_patient(db, "BENCH-C", "child")
    session = svc.create_session(db, "BENCH-C", None, dt.date.today())
    with db.session() as s:
        rec = records.insert_recording(
            s, session_id=session.id, file_path="(synthetic)", sha256="0" * 64, fps=fps,
            frame_count=frame_count, width=640, height=480, duration_s=frame_count / fps,
        )
    return int(rec.id)  # type: ignore[arg-type]


def run(args: argparse.Namespace) -> int:
    from clinic_app.domain.skeleton import TrackChunk, TrackRole
    from clinic_app.persistence.database import open_database
    from clinic_app.persistence.repositories import RunRepository, SkeletonRepository

    frames = int(round(args.minutes * 60 * args.fps))
    with tempfile.TemporaryDirectory(prefix="clinic_bench_") as tmp:
        path = args.file or Path(tmp) / "bench.sqlite3"
        if path.exists():
            print(f"{path} exists; give a new file.")
            return 2
        db = open_database(path)
        rec_id = _recording(db, frames, args.fps)
        runs, skel = RunRepository(db), SkeletonRepository(db, codec_name=args.codec)
        run_id = int(runs.create_run(rec_id, "bench", "0", "crmh-p", {"bench": True}).id or 0)
        people = [_Motion(args.joints, seed=k) for k in range(args.people)]
        size_before = path.stat().st_size

        commit_s = 0.0
        wall0 = time.perf_counter()
        for start in range(0, frames, args.chunk_frames):
            stop = min(start + args.chunk_frames, frames)
            chunks = [
                TrackChunk(track_id=k, role=(TrackRole.CHILD, TrackRole.THERAPIST)[k % 2], role_cue="suit",
                           convention="blazepose33", **motion.chunk(start, stop, args.fps))
                for k, motion in enumerate(people)
            ]
            t0 = time.perf_counter()
            skel.commit_chunk(run_id, start, stop, chunks, {"next_frame": stop})
            commit_s += time.perf_counter() - t0
        wall_s = time.perf_counter() - wall0

        read_times = []
        for _ in range(3):
            t0 = time.perf_counter()
            series = skel.load_series(run_id, 0)
            read_times.append(time.perf_counter() - t0)
        assert len(series) == frames and int(series.frames[-1]) == frames - 1
        db.dispose()  # the last connection to close folds the WAL into the file
        wal = path.with_name(path.name + "-wal")
        size_bytes = path.stat().st_size + (wal.stat().st_size if wal.exists() else 0)
        size_bytes -= size_before

    pf = frames * args.people
    write_rate = pf / commit_s
    read_s = min(read_times)
    bytes_pf = size_bytes / pf
    print(f"storage benchmark: {args.minutes:g} min at {args.fps:g} fps = {frames} frames x "
          f"{args.people} people x {args.joints} joints, chunks of {args.chunk_frames} frames, "
          f"codec {args.codec}, SQLite")
    print(f"  write: {pf} person-frames in {commit_s:.2f} s of commit_chunk "
          f"({wall_s:.2f} s with data generation) = {write_rate:,.0f} person-frames/s "
          f"[target >= {TARGET_WRITE_PF_S:,}: {'ok' if write_rate >= TARGET_WRITE_PF_S else 'MISSED'}]")
    print(f"  read one person's series ({frames} frames): {read_s:.3f} s best of 3 "
          f"(all: {', '.join(f'{t:.3f}' for t in read_times)}) "
          f"[target < {TARGET_READ_S:g} s: {'ok' if read_s < TARGET_READ_S else 'MISSED'}]")
    print(f"  file growth: {size_bytes / 1e6:.1f} MB = {bytes_pf:.0f} bytes per person-frame "
          f"[target <= {TARGET_BYTES_PF}: {'ok' if bytes_pf <= TARGET_BYTES_PF else 'MISSED'}]")
    return 0
