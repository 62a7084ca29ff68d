"""`clinic-app bench metrics`: every motor-skill measure of a long two-person session.

By default one hour at 30 fps (108,000 frames) of a child and a therapist in the bundled
backend's blazepose33 order: both wave their arms (the child following the therapist by half a
second at full progress), sway and step about, with 5 mm pose jitter, 5 % of single frames lost and a lost
stretch of a few seconds every few minutes, as real reconstructions have. Target (issue 4): all
measures in under 10 s.
"""

from __future__ import annotations

import argparse
import time
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np

DESCRIPTION = "all motor-skill measures of a one-hour two-person session (target < 10 s)"
TARGET_S = 10.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--minutes", type=float, default=60.0, help="session length (default 60)")
    parser.add_argument("--fps", type=float, default=30.0)
    parser.add_argument("--repeat", type=int, default=1, help="timed repetitions (best is kept)")


def synthetic_person(n: int, fps: float, *, centre: tuple[float, float, float], scale: float,
                     lag_s: float, seed: int, amplitude_deg: tuple[float, float] = (40.0, 40.0),
                     jitter_m: float = 0.005, lost_share: float = 0.05
                     ) -> tuple[np.ndarray, np.ndarray]:
    """(joints (n, 33, 3) metres in the camera frame, valid (n,)) of a person playing.

    Arms swing sideways around 50 degrees of abduction by amplitude_deg (left, right).
    """
    import numpy as np

    rng = np.random.default_rng(seed)
    t = np.arange(n) / fps
    j = np.zeros((n, 33, 3))
    up, right = np.array([0.0, -1.0, 0.0]), np.array([-1.0, 0.0, 0.0])
    sway = np.stack([0.3 * np.sin(2 * np.pi * t / 47.0), np.zeros(n),
                     0.2 * np.sin(2 * np.pi * t / 71.0)], axis=1)
    hip = np.asarray(centre) + sway
    for side, sh_i, el_i, wr_i, hip_i, kn_i, an_i in (("left", 11, 13, 15, 23, 25, 27),
                                                      ("right", 12, 14, 16, 24, 26, 28)):
        out = right if side == "right" else -right
        h = hip + out * 0.1 * scale
        s = hip + up * 0.5 * scale + out * 0.18 * scale
        amp = amplitude_deg[0] if side == "left" else amplitude_deg[1]
        angle = np.radians(50 + amp * np.sin(2 * np.pi * 0.3 * (t - lag_s)))[:, None]
        arm = np.cos(angle) * -up + np.sin(angle) * out
        j[:, hip_i], j[:, sh_i] = h, s
        j[:, el_i] = s + 0.30 * scale * arm
        j[:, wr_i] = j[:, el_i] + 0.25 * scale * arm
        j[:, kn_i] = h - up * 0.42 * scale
        j[:, an_i] = j[:, kn_i] - up * 0.42 * scale
    rest = [k for k in range(33) if k not in (11, 12, 13, 14, 15, 16, 23, 24, 25, 26, 27, 28)]
    j[:, rest] = (hip + up * 0.75 * scale)[:, None, :]
    j += rng.normal(0.0, jitter_m, j.shape)
    valid = rng.random(n) >= lost_share
    for start in range(int(120 * fps), n, int(240 * fps)):  # lost for 3 s every 4 minutes
        valid[start: start + int(3 * fps)] = False
    j[~valid] = np.nan
    return j.astype(np.float32), valid


def synthetic_session(minutes: float, fps: float, seed: int = 0, progress: float = 1.0):
    """Two SkeletonSeries (child, therapist) of a session `minutes` long.

    progress 0..1 shapes the child as months of therapy would: a wider arm range (the right arm
    ahead of the left), steadier movement and a shorter imitation lag as it grows.
    """
    import numpy as np

    from clinic_app.domain.skeleton import SkeletonSeries, TrackRole

    n = int(round(minutes * 60 * fps))
    out = []
    for k, role in enumerate(("child", "therapist")):
        if role == "child":
            joints, valid = synthetic_person(
                n, fps, centre=(-0.3, 0.25, 2.3), scale=0.62, seed=seed * 10 + k,
                amplitude_deg=(22.0 + 14.0 * progress, 28.0 + 14.0 * progress),
                jitter_m=0.008 - 0.004 * progress, lag_s=1.2 - 0.7 * progress)
        else:
            joints, valid = synthetic_person(n, fps, centre=(0.6, 0.0, 2.6), scale=1.0,
                                             seed=seed * 10 + k, lag_s=0.0)
        out.append(SkeletonSeries(
            run_id=None, track_id=k + 1, role=TrackRole(role), convention="blazepose33",
            frames=np.arange(n, dtype=np.int32), joints_3d=joints,
            keypoints_2d=np.zeros((n, 33, 2), np.float32),
            confidences=np.where(valid[:, None], 0.9, 0.0).astype(np.float32)
            * np.ones((1, 33), np.float32),
            boxes=np.zeros((n, 4), np.float32), valid=valid, fps=fps))
    return out, n


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from clinic_app.metrics.session_measures import compute_session_measures

    series, n = synthetic_session(args.minutes, args.fps)
    compute_session_measures(series[:1], total_frames=min(n, 600))  # imports, not timed
    times, cpu = [], []
    result = None
    for _ in range(max(1, args.repeat)):
        t0, c0 = time.perf_counter(), time.process_time()
        result = compute_session_measures(series, total_frames=n, child_height_m=1.05)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    best = min(times)
    assert result is not None
    finite = sum(1 for v in result.values.values() if np.isfinite(v))
    print(f"session: {args.minutes:g} min at {args.fps:g} fps = {n} frames x 2 people")
    print(f"measures: {len(result.values)} values ({finite} finite), "
          f"{len(result.imitation.segments) if result.imitation else 0} imitation segments")
    print(f"time: {best:.2f} s wall, {min(cpu):.2f} s CPU (best of {len(times)}; "
          f"target < {TARGET_S:g} s for 60 min)")
    print(f"rate: {2 * n / best:,.0f} person-frames/s")
    print(f"check: coverage child {result.values['coverage_child']:.1f} %, imitation lag "
          f"{result.values['imitation_lag']:.2f} s (built with 0.50 s)")
    return 0
