"""`clinic-app bench session`: a long 1080p two-person recording processed end to end.

Builds, in a temporary folder (never kept), an H.264 mp4 of `--minutes` minutes at the clip's
size and rate from the real two-person clip ../shared/data/pose2sim/multi_cam01.mp4
(1088 x 1920, 60 fps, 100 frames), played forwards and backwards in turn so that the people
move without jumps; then imports it into a fresh SQLite database and processes it as the
clinic would (`process` at the processing size, two people and a bystander, every chunk
committed). Prints frames per second end to end (import to the finished run), the process's
CPU milliseconds per frame (all threads), and the projected time of one hour of such a
recording. With --compare the same recording is processed a second time with the decoding
before PyAV (OpenCV read + resize), with --compare-ahead with the estimator in its own thread
ahead of the processing loop, with --compare-lanes with a frame's model runs shared out over a
lane per thread (clinic_app.pose.blazepose.lanes), in the same run, so that they are measured
on the same load; the process's CPU is split by thread as in `bench pose`.

Building the file is not timed. The default (10 minutes, 36,000 frames) takes most of an hour
on two busy cores; --minutes 1 gives the same per-frame figures sooner.
"""

from __future__ import annotations

import argparse
import fractions
import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any

DESCRIPTION = ("session: a long 1080p H.264 two-person recording end to end (fps, CPU ms per "
               "frame, the projected hour)")

DEFAULT_CLIP = (
    Path(__file__).resolve().parents[2].parent / "shared" / "data" / "pose2sim" / "multi_cam01.mp4"
)
#: an hour of HD in half an hour: twice the recording's rate, end to end
TARGET_SPEED = 2.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--clip", type=Path, default=DEFAULT_CLIP,
                        help=f"the real clip the recording is built from (default {DEFAULT_CLIP})")
    parser.add_argument("--minutes", type=float, default=10.0,
                        help="length of the recording built (default 10)")
    parser.add_argument("--max-long-side", type=int, default=640,
                        help="processing size, px (default 640; 0 = full size)")
    parser.add_argument("--analysis-fps", type=float, default=None,
                        help="analyse at most this many frames per second (default: every frame)")
    parser.add_argument("--compare", action="store_true",
                        help="also process it with OpenCV decoding (the decoding before PyAV)")
    parser.add_argument("--compare-ahead", action="store_true",
                        help="also process it with the estimator in its own thread ahead of the "
                        "processing loop (clinic_app.pose.ahead)")
    parser.add_argument("--compare-lanes", action="store_true",
                        help="also process it with a frame's model runs shared out over a "
                        "lane per thread (clinic_app.pose.blazepose.lanes)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def build_recording(clip: Path, minutes: float, folder: Path) -> tuple[Path, int, float]:
    """(path, frames, fps) of an H.264 mp4 of `minutes` made of `clip` forwards and backwards."""
    import av

    with av.open(str(clip)) as src:
        stream = src.streams.video[0]
        rate = stream.average_rate or fractions.Fraction(60)
        frames = [f.to_ndarray(format="yuv420p") for f in src.decode(stream)]
        width, height = stream.codec_context.width, stream.codec_context.height
    cycle = frames + frames[-2:0:-1]
    total = max(1, int(round(minutes * 60 * float(rate))))
    path = folder / f"session_{minutes:g}min.mp4"
    with av.open(str(path), "w") as out:
        video = out.add_stream("libx264", rate=rate)
        video.width, video.height, video.pix_fmt = width, height, "yuv420p"
        video.options = {"preset": "veryfast", "crf": "23"}
        for k in range(total):
            frame = av.VideoFrame.from_ndarray(cycle[k % len(cycle)], format="yuv420p")
            out.mux(video.encode(frame))
        out.mux(video.encode())
    return path, total, float(rate)


def process_once(video: Path, max_long_side: int | None, analysis_fps: float | None,
                 decoder: str, estimate_ahead: bool = False,
                 lanes: bool = False) -> dict[str, Any]:
    """Import and process `video` into a fresh database; the figures of that one run."""
    from clinic_app.benchmarks.fixture import bench_recording
    from clinic_app.benchmarks.pose import series_digest, thread_cpu_ms
    from clinic_app.io.decoding import DecodeOptions
    from clinic_app.persistence.database import open_database
    from clinic_app.persistence.repositories import SkeletonRepository
    from clinic_app.services.processing import ProcessingOptions, process_recording

    with tempfile.TemporaryDirectory(prefix="clinic-bench-session-db-") as tmp:
        db = open_database(Path(tmp) / "bench.sqlite3")
        try:
            t0, cpu0 = time.perf_counter(), time.process_time()
            rec_id, rec = bench_recording(db, video)
            opts = ProcessingOptions(max_long_side=max_long_side, analysis_fps=analysis_fps,
                                     decode=DecodeOptions(decoder=decoder),
                                     estimate_ahead=estimate_ahead,
                                     estimator={"lanes": True} if lanes else {})
            timings: dict[str, float] = {}
            run = process_recording(db, rec_id, options=opts, timings=timings)
            wall, cpu = time.perf_counter() - t0, time.process_time() - cpu0
            assert run.id is not None
            person_frames = sum(t.frames_valid for t in SkeletonRepository(db).tracks(run.id))
            digest = series_digest(db, run.id)
        finally:
            db.dispose()
        db_bytes = sum(f.stat().st_size for f in Path(tmp).glob("bench.sqlite3*"))
    frames = int(rec.frame_count)
    fps = frames / wall if wall > 0 else 0.0
    speed = fps / float(rec.fps) if rec.fps else 0.0
    return {
        "decoder": decoder, "estimate_ahead": estimate_ahead, "lanes": lanes, "frames": frames,
        "recording_fps": float(rec.fps),
        "size": [int(rec.width), int(rec.height)], "wall_s": wall,
        "fps_end_to_end": fps, "speed_x_real_time": speed,
        "cpu_ms_per_frame": 1000.0 * cpu / max(1, frames),
        "cpu_ms_per_frame_by_thread": thread_cpu_ms(timings, cpu, frames),
        "series_sha256": digest,
        "projected_hour_min": 60.0 / speed if speed > 0 else float("inf"),
        "person_frames": int(person_frames), "database_mb": db_bytes / 1e6,
        "analysis_step": run.parameters.get("analysis_step", 1),
    }


def cpu_bound(r: dict[str, Any], cpus: int) -> str:
    """The arithmetic of the target: on `cpus` idle cores a run goes at most cpus / its CPU
    time per frame, whatever its threads; the target needs the CPU time below a budget."""
    best = 1000.0 * cpus / r["cpu_ms_per_frame"] if r["cpu_ms_per_frame"] > 0 else 0.0
    budget = 1000.0 * cpus / (TARGET_SPEED * r["recording_fps"]) if r["recording_fps"] else 0.0
    return (f"on {cpus} idle cores at best {best:.0f} fps ({best / r['recording_fps']:.2f} x "
            f"real time); {TARGET_SPEED:g} x needs at most {budget:.1f} ms CPU per frame "
            f"of the file") if r["recording_fps"] else ""


def run(args: argparse.Namespace) -> int:
    from clinic_app.domain.errors import RecordingError

    if not args.clip.is_file():
        raise RecordingError(f"The benchmark clip {args.clip} is not there; pass --clip FILE.")
    if not args.minutes > 0:
        raise RecordingError("The recording must last more than 0 minutes (--minutes).")
    long_side = args.max_long_side or None
    figures: dict[str, Any] = {"clip": str(args.clip), "minutes": args.minutes,
                               "cpu_count": os.cpu_count(), "runs": []}
    with tempfile.TemporaryDirectory(prefix="clinic-bench-session-") as tmp:
        t0 = time.perf_counter()
        video, n, rate = build_recording(args.clip, args.minutes, Path(tmp))
        figures["build_s"] = time.perf_counter() - t0
        variants = ([("pyav", False, False)] + ([("opencv", False, False)] if args.compare else [])
                    + ([("pyav", True, False)] if args.compare_ahead else [])
                    + ([("pyav", False, True)] if args.compare_lanes else []))
        for decoder, ahead, lanes in variants:
            figures["runs"].append(process_once(video, long_side, args.analysis_fps, decoder,
                                                ahead, lanes))
    figures["load_average"] = list(os.getloadavg()) if hasattr(os, "getloadavg") else None
    if args.json:
        print(json.dumps(figures, indent=2))
        return 0
    first = figures["runs"][0]
    print(f"session benchmark: {args.minutes:g} min built from {args.clip.name} "
          f"({first['frames']} frames, {first['size'][0]}x{first['size'][1]} at "
          f"{first['recording_fps']:g} fps, H.264; built in {figures['build_s']:.0f} s, "
          "not timed)")
    print(f"  processing size {long_side or 'full'} px, analysis step "
          f"{first['analysis_step']}, {figures['cpu_count']} CPUs, load average "
          f"{figures['load_average']}")
    for r in figures["runs"]:
        label = ("OpenCV (before)" if r["decoder"] == "opencv" else "PyAV, ahead"
                 if r["estimate_ahead"] else "PyAV, lanes" if r["lanes"]
                 else "PyAV (now)")
        print(f"  {label:<16} {r['fps_end_to_end']:6.1f} fps end to end "
              f"({r['speed_x_real_time']:.2f} x real time; target {TARGET_SPEED:g} x), "
              f"CPU {r['cpu_ms_per_frame']:.1f} ms/frame, one hour of this recording in "
              f"{r['projected_hour_min']:.0f} min; {r['person_frames']} person-frames, "
              f"database {r['database_mb']:.1f} MB")
        threads = "  ".join(f"{k} {v:.1f}" for k, v in r["cpu_ms_per_frame_by_thread"].items())
        same = ("" if r is first or r["decoder"] != first["decoder"] else
                "; stored series " + ("identical to the first" if r["series_sha256"] ==
                                      first["series_sha256"] else "DIFFERENT from the first"))
        print(f"  {'':<16} CPU ms per frame by thread: {threads}{same}")
        print(f"  {'':<16} {cpu_bound(r, figures['cpu_count'] or 1)}")
    return 0
