"""`clinic-app bench stages`: per-stage timings of the bundled BlazePose backend on a real clip.

    clinic-app bench stages [--clip PATH] [--long-side 640] [--frames 100]
        [--detect-interval 10] [--no-tiles] [--threads 2] [--repeat 50]

Default clip: ../shared/data/pose2sim/multi_cam01.mp4 (the man and a woman in front, plus a
small bystander at the back that only the tiles find). Figures: wall-clock ms per frame for
decoding (in its own thread, so mostly hidden), detection (all windows, amortised over the
schedule), landmarks (all people), post-processing; ms per detector window and per landmark
run; the estimator's frames per second with decoding overlapped.

Measured on the project's 2-core machine (load 1-3, so read the CPU ms and the per-call minimum
rather than the wall figures): the landmark model without its segmentation head (pruning.py,
bit-identical outputs) takes 4.4-4.9 ms per call instead of 7.8-9 ms, and the process's CPU
time falls from about 80-89 to 50-58 ms per frame. Tried and not kept as the default: two
regions at once on two interpreters with one XNNPACK thread each (as fast as one interpreter
with two threads, 29.8/28.3 vs 31.2/33.8 fps, same CPU time; now the backend's `lanes`
option, measured by `bench pose --compare-lanes`); one XNNPACK thread instead of two (19-21 vs
24-30 fps end to end). Python around the model (crop 0.1 ms, colour and scaling 0.04,
heatmap refinement 0.08, get_tensor copies 0.01) is under 0.3 ms of each run.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
import warnings
from pathlib import Path
from typing import Any

from clinic_app.benchmarks.pose import DEFAULT_VIDEO

DESCRIPTION = "stages: BlazePose's detector and landmark model per call and per frame"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--clip", type=Path, default=DEFAULT_VIDEO,
                        help=f"the recording to time (default {DEFAULT_VIDEO})")
    parser.add_argument("--long-side", type=int, default=640)
    parser.add_argument("--frames", type=int, default=100)
    parser.add_argument("--detect-interval", type=int, default=10)
    parser.add_argument("--no-tiles", action="store_true")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=50,
                        help="repetitions of the per-call timing on the first frame")


def run(args: argparse.Namespace) -> int:
    from clinic_app.domain.errors import RecordingError
    from clinic_app.pose.factory import create_estimator

    if not Path(args.clip).is_file():
        raise RecordingError(f"The clip {args.clip} was not found; pass one with --clip PATH.")
    warnings.simplefilter("ignore")
    from clinic_app.pose.video import FrameSource

    estimator: Any = create_estimator(  # BlazePose: its detector, landmarks and counts
        "blazepose", detect_interval=args.detect_interval, tiles=not args.no_tiles,
        num_threads=args.threads,
    )
    people = 0
    decode_wait = 0.0
    per_frame: list[float] = []
    with FrameSource(args.clip, max_long_side=args.long_side) as source:
        frames = iter(source)
        n = 0
        cpu_start = time.process_time()
        t_start = time.perf_counter()
        while n < args.frames:
            t0 = time.perf_counter()
            try:
                index, frame = next(frames)
            except StopIteration:
                break
            decode_wait += time.perf_counter() - t0
            if n == 0:
                first_frame = frame
            t1 = time.perf_counter()
            people += len(estimator.estimate(frame, index))
            per_frame.append(time.perf_counter() - t1)
            n += 1
        wall = time.perf_counter() - t_start
        cpu = time.process_time() - cpu_start
        size = source.size
    t, c = estimator.timings, estimator.counts
    print(f"clip {args.clip.name} at {size[0]}x{size[1]}, {n} frames, "
          f"detect every {args.detect_interval} frames, tiles {'off' if args.no_tiles else 'on'}, "
          f"{args.threads} threads")
    print(f"people per frame            {people / n:.2f}")
    print(f"decode wait      ms/frame   {1000 * decode_wait / n:.2f}")
    print(f"detect           ms/frame   {1000 * t['detect'] / n:.2f}   "
          f"({c['detector_runs']} detector windows, "
          f"{1000 * t['detect'] / max(1, c['detector_runs']):.2f} ms each)")
    print(f"landmarks        ms/frame   {1000 * t['landmarks'] / n:.2f}   "
          f"({c['landmark_runs']} runs, {1000 * t['landmarks'] / max(1, c['landmark_runs']):.2f} "
          "ms per person)")
    print(f"postprocess      ms/frame   {1000 * t['postprocess'] / n:.2f}")
    print(f"estimate median  ms/frame   {1000 * statistics.median(per_frame):.2f}")
    print(f"total            ms/frame   {1000 * wall / n:.2f}   = {n / wall:.1f} fps")
    _per_call(estimator, first_frame, args.repeat)
    print(f"process CPU      ms/frame   {1000 * cpu / n:.2f}   (all threads, decoding included; "
          f"on {os.cpu_count()} idle cores the wall time is at best this / {os.cpu_count()})")
    if hasattr(os, "getloadavg"):
        print(f"load average (1 min) {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores "
              "(other work on the machine slows every figure)")
    estimator.close()
    return 0


def _per_call(estimator, frame, repeat: int) -> None:
    """Min and median of one detector window and one landmark run (min ~ an idle machine)."""
    import statistics

    from clinic_app.pose.blazepose.detector import Window
    from clinic_app.pose.blazepose.roi import Region

    h, w = frame.shape[:2]
    window = Window.letterboxed(w, h)
    region = Region(w / 2, h / 2, 0.6 * max(w, h), 0.0)
    for label, call in (
        ("detector window ", lambda: estimator.detector.raw_detections(frame, window)),
        ("landmark run    ", lambda: estimator.landmarks.run(frame, region)),
    ):
        call()
        times = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            call()
            times.append(1000 * (time.perf_counter() - t0))
        print(f"{label} ms/call    min {min(times):.2f}  median {statistics.median(times):.2f}"
              f"  ({repeat} calls, input preparation included)")
