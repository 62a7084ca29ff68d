"""`clinic-app bench pose`: end-to-end processing speed on a two-person clip, split by stage.

Processes a real recording (by default ../shared/data/pose2sim/multi_cam01.mp4, scaled so its
long side is 640 px) through the whole service into a fresh SQLite file: decoding (in its own
thread), detection, landmarks, tracking and roles, placement, database commits. Prints the
frames per second and milliseconds per frame of each stage, next to the target (30 fps with
two people on a 2-core machine). Stage times are those of the service itself (its `timings`):
"wait (next frame)" is the time the processing loop waited for its next frame from the reader
thread (with --compare-ahead, estimated too by the estimating thread ahead of it,
clinic_app.pose.ahead: it then holds the models' time the loop did not hide). The decoder's own cost is measured apart, on the same frames. --compare-ahead
processes the clip again with the estimator in its own thread ahead of the loop and prints
both, with a digest of every stored array to show the results are the same; --repeat N
processes the clip N times and prints the median run with the slowest and fastest beside it
(on a shared machine the same work moved between 30 and 50 fps from one minute to the next,
so one run says little about the target); --compare-lanes
processes it twice more with a frame's model runs shared out over a lane per thread
(clinic_app.pose.blazepose.lanes), in the loop and estimating ahead. With lanes the stage
times stay the loop's own: "detect" is the detector and the finder in the calling lane while
the helper lanes already make the followed regions' landmark runs (and share the detector's
windows), "landmarks" the rest of those runs and the wait for them.

On a machine shared with other work the wall-clock figures move with the load, so the process's
CPU time per frame (all its threads: decoding, both models, tracking, database) is printed as
well: it moves much less, and on N idle cores the loop can at best run at N / that. It is
split by thread (decoding, estimating, the loop; "other" is the rest: the models' and FFmpeg's
own worker threads, loading the models). The
default clip has two participants and a small bystander whom only the detector's tiles find;
--no-tiles measures the two participants alone.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any

DESCRIPTION = "pose: end-to-end fps and per-stage split on a two-person clip (target 30 fps)"

TARGET_FPS = 30.0
DEFAULT_VIDEO = (
    Path(__file__).resolve().parents[2].parent / "shared" / "data" / "pose2sim" / "multi_cam01.mp4"
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--video", type=Path, default=DEFAULT_VIDEO,
                        help=f"two-person recording (default {DEFAULT_VIDEO})")
    parser.add_argument("--max-long-side", type=int, default=640,
                        help="scale the clip to this long side (default 640; 0 = full size)")
    parser.add_argument("--from-full-size", action="store_true",
                        help="decode the full-size file and scale each frame in the pipeline, "
                        "instead of processing a copy of the clip written at that size once "
                        "(the clip a 640 px camera would have recorded)")
    parser.add_argument("--frames", type=int, default=0, help="frames to process (0 = all)")
    parser.add_argument("--chunk-frames", type=int, default=120, help="frames per commit")
    parser.add_argument("--no-tiles", action="store_true",
                        help="full-frame detection only: on the default clip the two "
                             "participants without the bystander")
    parser.add_argument("--threads", type=int, default=0,
                        help="XNNPACK threads per model (default: the backend's)")
    parser.add_argument("--analysis-fps", type=float, default=None,
                        help="analyse at most this many frames per second (default: all)")
    parser.add_argument("--compare", action="store_true",
                        help="process the clip a second time with OpenCV decoding (the "
                        "decoding before PyAV) and print both, measured in one run")
    parser.add_argument("--compare-ahead", action="store_true",
                        help="process the clip a second time with the estimator in its own "
                        "thread ahead of the processing loop (clinic_app.pose.ahead) and print "
                        "both, measured in one run")
    parser.add_argument("--compare-lanes", action="store_true",
                        help="process the clip twice more with a frame's model runs shared out "
                        "over a lane per thread (clinic_app.pose.blazepose.lanes), in the loop "
                        "and estimating ahead, and print all three, measured in one run")
    parser.add_argument("--repeat", type=int, default=1,
                        help="process the clip this many times with the default settings and "
                             "print the slowest, median and fastest run (the machine's own "
                             "speed moves between runs; the other figures are the median run's)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def _decode_only(video: Path, max_long_side: int | None, frames: int | None,
                 decoder: str = "pyav") -> tuple[float, float]:
    """(wall s, process CPU s) per frame to decode and scale the frames in this thread alone,
    with the pipeline's decoder ("pyav": io.decoding's choices) or OpenCV's read + resize (the
    decoding before PyAV)."""
    from clinic_app.io.decoding import DecodeOptions, decoder_for
    from clinic_app.io.video import probe_video

    info = probe_video(video)
    scale = 1.0
    if max_long_side and max(info.width, info.height) > max_long_side:
        scale = max_long_side / max(info.width, info.height)
    size = (max(1, round(info.width * scale)), max(1, round(info.height * scale)))
    options = DecodeOptions(decoder=decoder)
    decode = decoder_for(video, options)
    n, t0, c0 = 0, time.perf_counter(), time.process_time()
    for _ in decode(video, size, scale, 0, options, lambda: False):
        n += 1
        if frames is not None and n >= frames:
            break
    return ((time.perf_counter() - t0) / max(1, n), (time.process_time() - c0) / max(1, n))


def series_digest(db: Any, run_id: int) -> str:
    """sha256 of every array a run stored (raw and filtered series, in track order): equal
    digests, equal results."""
    import hashlib

    import numpy as np

    from clinic_app.persistence.repositories import SkeletonRepository

    digest = hashlib.sha256()
    repo = SkeletonRepository(db)
    for filtered in (False, True):
        for s in sorted(repo.load_run_series(run_id, filtered=filtered), key=lambda s: s.track_id):
            digest.update(f"{s.track_id}:{filtered}:{s.role}".encode())
            for array in (s.frames, s.joints_3d, s.keypoints_2d, s.confidences, s.boxes, s.valid):
                digest.update(np.ascontiguousarray(array).tobytes())
    return digest.hexdigest()


def thread_cpu_ms(timings: dict[str, float], process_cpu_s: float, frames: int
                  ) -> dict[str, float]:
    """CPU ms per frame of each of a run's threads (services.processing.THREAD_CPU); "other"
    is the rest of the process: the models' own worker threads, model loading, the start."""
    from clinic_app.services.processing import THREAD_CPU

    out = {name.removeprefix("cpu ").removesuffix(" thread"): 1000.0 * timings.get(name, 0.0)
           / max(1, frames) for name in THREAD_CPU}
    out["other"] = max(0.0, 1000.0 * process_cpu_s / max(1, frames) - sum(out.values()))
    return out


def scaled_copy(video: Path, long_side: int, folder: Path) -> Path:
    """The clip written once at `long_side` px (mp4v), as a camera of that size records it,
    so that the benchmark decodes what such a clinic camera delivers."""
    import cv2

    cap = cv2.VideoCapture(str(video))
    fps = cap.get(cv2.CAP_PROP_FPS) or 30.0
    w, h = int(cap.get(cv2.CAP_PROP_FRAME_WIDTH)), int(cap.get(cv2.CAP_PROP_FRAME_HEIGHT))
    scale = min(1.0, long_side / max(w, h))
    size = (max(2, round(w * scale / 2) * 2), max(2, round(h * scale / 2) * 2))
    out_path = folder / f"{video.stem}_{long_side}px.mp4"
    out = cv2.VideoWriter(str(out_path), cv2.VideoWriter.fourcc(*"mp4v"), fps, size)
    try:
        while True:
            ok, frame = cap.read()
            if not ok:
                break
            out.write(cv2.resize(frame, size, interpolation=cv2.INTER_AREA))
    finally:
        cap.release()
        out.release()
    return out_path


def measure(video: Path, max_long_side: int | None, frames: int | None,
            chunk_frames: int, estimator: dict[str, Any] | None = None,
            decoder: str = "pyav", analysis_fps: float | None = None,
            estimate_ahead: bool = False) -> dict[str, Any]:
    import scipy.optimize  # noqa: F401 - its one-time import is not a per-frame cost

    from clinic_app.benchmarks.fixture import bench_recording
    from clinic_app.io.decoding import DecodeOptions
    from clinic_app.persistence.database import open_database
    from clinic_app.persistence.repositories import SkeletonRepository
    from clinic_app.services.processing import ProcessingOptions, process_recording

    with tempfile.TemporaryDirectory(prefix="clinic-bench-pose-") as tmp:
        db = open_database(Path(tmp) / "bench.sqlite3")
        try:
            rec_id, rec = bench_recording(db, video)
            timings: dict[str, float] = {}
            opts = ProcessingOptions(max_long_side=max_long_side, max_frames=frames,
                                     estimator=dict(estimator or {}),
                                     decode=DecodeOptions(decoder=decoder),
                                     analysis_fps=analysis_fps, estimate_ahead=estimate_ahead)
            t0, cpu0 = time.perf_counter(), time.process_time()
            run = process_recording(db, rec_id, options=opts, chunk_frames=chunk_frames,
                                    timings=timings)
            wall, cpu = time.perf_counter() - t0, time.process_time() - cpu0
            assert run.id is not None
            tracks = SkeletonRepository(db).tracks(run.id)
            digest = series_digest(db, run.id)
        finally:
            db.dispose()
    n = run.frames_done
    stages = {
        "wait (next frame)": timings.get("decode", 0.0),
        "detect": timings.get("detect", 0.0),
        "landmarks": timings.get("landmarks", 0.0),
        "pose other": max(0.0, timings.get("estimate", 0.0) - timings.get("detect", 0.0)
                          - timings.get("landmarks", 0.0)),
        "tracking+roles": timings.get("tracking", 0.0),
        "placement": timings.get("placement", 0.0),
        "database": timings.get("database", 0.0),
    }
    loop = sum(stages.values())
    people = sorted((t.frames_valid for t in tracks), reverse=True)
    person_frames = sum(people)
    return {
        "video": str(video), "frames": n, "decoder": decoder, "estimate_ahead": estimate_ahead,
        "frame_size_long_side": max_long_side or max(int(rec.width), int(rec.height)),
        "fps_end_to_end": n / wall if wall > 0 else 0.0,
        "fps_pipeline": run.fps_measured,
        "wall_s": wall, "start_up_s": max(0.0, wall - loop),
        "ms_per_frame": {k: 1000.0 * v / max(1, n) for k, v in stages.items()},
        "cpu_ms_per_frame": 1000.0 * cpu / max(1, n),
        "cpu_ms_per_frame_by_thread": thread_cpu_ms(timings, cpu, n),
        "landmarks_ms_per_person_frame": 1000.0 * stages["landmarks"] / max(1, person_frames),
        "estimator_options": dict(estimator or {}),
        "decode_alone_ms_per_frame": {
            name: {"wall": 1000.0 * w, "cpu": 1000.0 * c}
            for name in ("opencv", "pyav")
            for w, c in [_decode_only(video, max_long_side, frames or None, name)]},
        "tracks_frames_valid": people, "series_sha256": digest,
        "target_fps": TARGET_FPS,
        "cpu_count": os.cpu_count(),
        "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
    }


def run(args: argparse.Namespace) -> int:
    from clinic_app.domain.errors import RecordingError

    if not args.video.is_file():
        raise RecordingError(f"The benchmark video {args.video} is not there; pass --video FILE.")
    estimator: dict[str, Any] = {}
    if args.no_tiles:
        estimator["tiles"] = False
    if args.threads:
        estimator["num_threads"] = args.threads
    with tempfile.TemporaryDirectory(prefix="clinic-bench-clip-") as tmp:
        video, long_side = args.video, args.max_long_side or None
        if long_side and not args.from_full_size:
            video, long_side = scaled_copy(args.video, long_side, Path(tmp)), None
        runs = [measure(video, long_side, args.frames or None, args.chunk_frames, estimator,
                        analysis_fps=args.analysis_fps) for _ in range(max(1, args.repeat))]
        figures = median_run(runs)
        if args.compare:
            figures["before"] = measure(video, long_side, args.frames or None,
                                        args.chunk_frames, estimator, decoder="opencv",
                                        analysis_fps=args.analysis_fps)
        if args.compare_lanes:
            for key, ahead in (("lanes", False), ("lanes_ahead", True)):
                figures[key] = measure(video, long_side, args.frames or None,
                                       args.chunk_frames, estimator | {"lanes": True},
                                       analysis_fps=args.analysis_fps, estimate_ahead=ahead)
        if args.compare_ahead:
            figures["ahead"] = measure(video, long_side, args.frames or None,
                                       args.chunk_frames, estimator,
                                       analysis_fps=args.analysis_fps, estimate_ahead=True)
    figures["source_video"] = str(args.video)
    figures["clip"] = ("scaled per frame in the pipeline" if args.from_full_size or
                       not args.max_long_side else f"copy written at {args.max_long_side} px")
    if args.json:
        print(json.dumps(figures, indent=2))
        return 0
    print(f"pose benchmark: {figures['source_video']} ({figures['clip']})")
    print(f"  {figures['frames']} frames, long side {figures['frame_size_long_side']} px, "
          f"{figures['cpu_count']} CPUs, load average {figures['load_average']}")
    if figures["estimator_options"]:
        print(f"  estimator options: {figures['estimator_options']}")
    print(f"  end to end (incl. model load): {figures['fps_end_to_end']:.1f} fps "
          f"({figures['wall_s']:.1f} s)")
    print(f"  processing loop:               {figures['fps_pipeline'] or 0:.1f} fps "
          f"(target {TARGET_FPS:.0f})")
    print("  per stage, ms per frame:")
    for name, ms in figures["ms_per_frame"].items():
        print(f"    {name:<16}{ms:8.2f}")
    for name, ms in figures["decode_alone_ms_per_frame"].items():
        print(f"    {'decode ' + name:<16}{ms['wall']:8.2f}  (CPU {ms['cpu']:.2f}; alone, "
              "hidden by the reader thread" + ("; the pipeline's)" if name == "pyav" else ")"))
    print(f"  landmarks per person found: {figures['landmarks_ms_per_person_frame']:.2f} ms")
    cpus = figures["cpu_count"] or 1
    print(f"  process CPU, all threads:   {figures['cpu_ms_per_frame']:.2f} ms per frame "
          f"(on {cpus} idle cores at best {1000.0 * cpus / figures['cpu_ms_per_frame']:.0f} fps)"
          if figures["cpu_ms_per_frame"] > 0 else "")
    threads = "  ".join(f"{k} {v:.1f}" for k, v in figures["cpu_ms_per_frame_by_thread"].items())
    print(f"  CPU ms per frame by thread: {threads}")
    print(f"  frames per track: {figures['tracks_frames_valid']}")
    if "repeats" in figures:
        _print_repeats(figures["repeats"])
    if "before" in figures:
        _print_before_now(figures["before"], figures, "before (OpenCV decoding) -> now (PyAV)")
    if "lanes" in figures:
        _print_before_now(figures, figures["lanes"], "one lane (the default) -> a lane per thread")
        _print_before_now(figures, figures["lanes_ahead"],
                          "one lane (the default) -> a lane per thread, estimating ahead")
    if "ahead" in figures:
        _print_before_now(figures, figures["ahead"],
                          "estimator in the loop (the default) -> estimating ahead")
    return 0


def median_run(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """The run with the median processing-loop fps, with every run's figures under "repeats"
    when there were several (their stored series must be the same: the digest is compared)."""
    ordered = sorted(runs, key=lambda r: r["fps_pipeline"] or 0.0)
    figures = dict(ordered[(len(ordered) - 1) // 2])
    if len(runs) > 1:
        figures["repeats"] = [
            {k: r[k] for k in ("fps_pipeline", "fps_end_to_end", "cpu_ms_per_frame",
                               "series_sha256", "load_average")}
            for r in runs]
    return figures


def _print_repeats(repeats: list[dict[str, Any]]) -> None:
    loop = sorted(r["fps_pipeline"] or 0.0 for r in repeats)
    cpu = sorted(r["cpu_ms_per_frame"] for r in repeats)
    same = len({r["series_sha256"] for r in repeats}) == 1
    print(f"  {len(repeats)} runs, in order: loop fps "
          + " ".join(f"{r['fps_pipeline'] or 0:.1f}" for r in repeats))
    print(f"    loop fps slowest / median / fastest: {loop[0]:.1f} / "
          f"{loop[(len(loop) - 1) // 2]:.1f} / {loop[-1]:.1f} (target {TARGET_FPS:.0f}); "
          f"runs at or above it: {sum(f >= TARGET_FPS for f in loop)} of {len(loop)}")
    print(f"    process CPU ms per frame, least / median / most: {cpu[0]:.1f} / "
          f"{cpu[(len(cpu) - 1) // 2]:.1f} / {cpu[-1]:.1f}")
    print(f"    stored series {'identical in every run' if same else 'DIFFERENT between runs'}")


def _print_before_now(before: dict[str, Any], figures: dict[str, Any], title: str) -> None:
    print(f"  {title}, the same clip in this run:")
    print(f"    end to end     {before['fps_end_to_end']:6.1f} -> "
          f"{figures['fps_end_to_end']:6.1f} fps")
    print(f"    loop           {before['fps_pipeline'] or 0:6.1f} -> "
          f"{figures['fps_pipeline'] or 0:6.1f} fps")
    print(f"    process CPU    {before['cpu_ms_per_frame']:6.2f} -> "
          f"{figures['cpu_ms_per_frame']:6.2f} ms per frame")
    for name, ms in figures["cpu_ms_per_frame_by_thread"].items():
        print(f"      {name + ' thread':<18}{before['cpu_ms_per_frame_by_thread'][name]:6.2f} -> "
              f"{ms:6.2f} ms CPU per frame")
    print(f"    loop's wait    {before['ms_per_frame']['wait (next frame)']:6.2f} -> "
          f"{figures['ms_per_frame']['wait (next frame)']:6.2f} ms per frame")
    same = "identical" if before["series_sha256"] == figures["series_sha256"] else "DIFFERENT"
    print(f"    stored series  {same} (frames per track {before['tracks_frames_valid']} -> "
          f"{figures['tracks_frames_valid']})")
