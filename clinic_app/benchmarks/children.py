"""`clinic-app bench children`: who is found, and named, on real therapy footage of children.

Each labelled clip (tests/data/people_labels.json: the seven MMASD play-therapy clips, small
200 x 115 px recordings with furniture, a NAO robot and other adults, and the Pose2Sim clips
with their bystander) is processed through the whole service into a fresh SQLite file, for a
session that registers a child (1.10 m) and a therapist (1.70 m), with the clinic's default
options. The stored raw tracks are scored against the labels (clinic_app.benchmarks.
people_score): the share of the labelled frames where the child and the therapist are found,
phantom tracks (longer than 0.5 s and matching no labelled person), duplicate person-frames
(one person found twice), whether the roles stored by the run, before anyone confirms them,
are right, and the processing loop's frames per second. Targets (issue "Children on real
therapy footage"): child >= 90 %, therapist >= 95 %, no phantom, no duplicate, roles right in
at least 6 of the 7 therapy clips.

Pose2Sim clips are processed at 640 px long side as `bench pose` does; their adults are
scored in the therapist column (there is no child) and they take no part in the roles count.

With --misses, each scored person's missed frames are split (clinic_app.benchmarks.misses)
into those where the landmark model, run on regions placed on the labelled box, sees the
person (lost by the following: better tracking and search could get them) and those where it
does not (beyond the model on these pixels), with the labelled heights of the latter.

The bone lengths of a retargeted child motion (the CMU clip scaled to 0.85-1.20 m) against
the child's own are measured by `clinic-app bench placement`, which has that motion.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any

from clinic_app.benchmarks.labels import LabelledClip, load_labels
from clinic_app.benchmarks.people_score import ClipScore, TrackObservation, score_clip, track_boxes

DESCRIPTION = ("children: child/therapist found, phantoms, duplicates, roles and fps on the "
               "labelled therapy clips")

TARGETS = {"child": 0.90, "therapist": 0.95, "roles_right_of_7": 6}
POSE2SIM_LONG_SIDE = 640


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--clips", nargs="*", default=None,
                        help="clip names to run (default: every labelled clip)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    parser.add_argument("--misses", action="store_true",
                        help="split each person's missed frames into those the landmark model "
                             "sees from a region on the labelled box and those it does not")


def process_clip(clip: LabelledClip, estimator: dict[str, Any] | None = None,
                 ) -> tuple[list[TrackObservation], float, int]:
    """Process `clip` in a fresh database; (raw tracks, loop fps, frames processed)."""
    from clinic_app.benchmarks.fixture import bench_recording
    from clinic_app.persistence.database import open_database
    from clinic_app.persistence.repositories import SkeletonRepository
    from clinic_app.services.processing import ProcessingOptions, process_recording

    long_side = None if clip.is_therapy else POSE2SIM_LONG_SIDE
    with tempfile.TemporaryDirectory(prefix="clinic-bench-children-") as tmp:
        db = open_database(Path(tmp) / "bench.sqlite3")
        try:
            rec_id, rec = bench_recording(db, clip.path(), therapist_height_m=1.70)
            opts = ProcessingOptions(max_long_side=long_side, estimator=dict(estimator or {}))
            t0 = time.perf_counter()
            run = process_recording(db, rec_id, options=opts)
            wall = time.perf_counter() - t0
            assert run.id is not None
            repo = SkeletonRepository(db)
            infos = {info.track_id: info for info in repo.tracks(run.id)}
            roles = {t: info.role for t, info in infos.items()}
            tracks = []
            for series in repo.load_run_series(run.id):  # the raw series, before filtering
                ok = series.valid
                tracks.append(TrackObservation(
                    track_id=series.track_id, role=roles[series.track_id],
                    frames=series.frames[ok],
                    boxes=track_boxes(series.keypoints_2d[ok], series.confidences[ok],
                                      series.boxes[ok]),
                    role_reason=_reason(infos[series.track_id]),
                ))
        finally:
            db.dispose()
    fps = run.fps_measured or (run.frames_done / wall if wall > 0 else 0.0)
    return tracks, float(fps), int(run.frames_done)


def _reason(info: Any) -> str | None:
    if info.role_reason is None:
        return None
    confidence = "" if info.role_confidence is None else f" {info.role_confidence:.2f}"
    return f"{info.role_cue}{confidence}: {info.role_reason}"


def measure(names: list[str] | None = None, misses: bool = False) -> list[dict[str, Any]]:
    from clinic_app.benchmarks.misses import break_down, open_landmarks

    rows = []
    landmarks = open_landmarks() if misses else None
    try:
        for clip in load_labels():
            if names and clip.name not in names:
                continue
            if not clip.path().is_file():
                raise FileNotFoundError(clip.path())
            tracks, fps, frames = process_clip(clip)
            s = score_clip(clip, tracks, frames=frames)
            row = _row(clip, s, fps, tracks)
            if landmarks is not None:
                long_side = None if clip.is_therapy else POSE2SIM_LONG_SIDE
                row["misses"] = {pid: b.as_dict() for pid, b in
                                 break_down(clip, s.missed, landmarks, long_side).items()}
            rows.append(row)
    finally:
        if landmarks is not None:
            landmarks.close()
    return rows


def _row(clip: LabelledClip, s: ClipScore, fps: float,
         tracks: list[TrackObservation] | None = None) -> dict[str, Any]:
    def found(role: str) -> tuple[int, int]:
        ids = [p.id for p in clip.with_role(role) if not p.partial]
        return sum(s.found[i] for i in ids), sum(s.visible[i] for i in ids)

    adults = ["therapist"] if clip.is_therapy else ["therapist", "other"]
    t_found = [found(r) for r in adults]
    return {
        "clip": clip.name, "therapy": clip.is_therapy, "frames": s.frames,
        "child_found": found("child")[0], "child_visible": found("child")[1],
        "therapist_found": sum(a for a, _ in t_found),
        "therapist_visible": sum(b for _, b in t_found),
        "found_per_person": {p.id: [s.found[p.id], s.visible[p.id]] for p in clip.people},
        "phantom_tracks": s.phantom_tracks, "duplicate_frames": s.duplicate_frames,
        "tracks": s.tracks, "roles": s.roles, "roles_right": s.roles_right,
        "role_errors": s.role_errors, "fps": fps,
        "role_reasons": _role_reasons(clip, s, tracks or []),
    }


def _role_reasons(clip: LabelledClip, s: ClipScore,
                  tracks: list[TrackObservation]) -> dict[str, str]:
    """Labelled person -> why their main track got its role (cue, confidence, the words
    with the decision's margin, e.g. the geometry's two costs), for the scored people."""
    reasons = {t.track_id: t.role_reason for t in tracks}
    out = {}
    for p in clip.people:
        tid = s.main_track.get(p.id)
        if tid is not None and reasons.get(tid):
            out[p.id] = str(reasons[tid])
    return out


def _pct(a: int, b: int) -> str:
    return "   -  " if b == 0 else f"{100.0 * a / b:5.1f}%"


def print_table(rows: list[dict[str, Any]]) -> None:
    print(f"{'clip':<13}{'frames':>7}{'child':>9}{'therapist':>11}{'phantoms':>10}"
          f"{'dupl.':>7}{'tracks':>8}{'roles':>7}{'fps':>7}")
    for r in rows:
        roles = "-" if r["roles_right"] is None else ("right" if r["roles_right"] else "wrong")
        print(f"{r['clip']:<13}{r['frames']:>7}"
              f"{_pct(r['child_found'], r['child_visible']):>9}"
              f"{_pct(r['therapist_found'], r['therapist_visible']):>11}"
              f"{len(r['phantom_tracks']):>10}{r['duplicate_frames']:>7}{r['tracks']:>8}"
              f"{roles:>7}{r['fps']:>7.1f}")
    therapy = [r for r in rows if r["therapy"]]
    for label, group in (("therapy", therapy), ("all", rows)):
        if not group:
            continue
        frames = sum(r["frames"] for r in group)
        right = sum(1 for r in group if r["roles_right"])
        judged = sum(1 for r in group if r["roles_right"] is not None)
        print(f"{'total ' + label:<13}{frames:>7}"
              f"{_pct(sum(r['child_found'] for r in group), sum(r['child_visible'] for r in group)):>9}"
              f"{_pct(sum(r['therapist_found'] for r in group), sum(r['therapist_visible'] for r in group)):>11}"
              f"{sum(len(r['phantom_tracks']) for r in group):>10}"
              f"{sum(r['duplicate_frames'] for r in group):>7}"
              f"{sum(r['tracks'] for r in group):>8}"
              f"{(f'{right}/{judged}' if judged else '-'):>7}"
              f"{frames / max(1e-9, sum(r['frames'] / max(1e-9, r['fps']) for r in group)):>7.1f}")
    print(f"targets: child >= {100 * TARGETS['child']:.0f}%, therapist >= "
          f"{100 * TARGETS['therapist']:.0f}%, no phantom, no duplicate, roles right in >= "
          f"{TARGETS['roles_right_of_7']} of 7 therapy clips")
    for r in rows:
        if r["role_errors"]:
            print(f"  {r['clip']}: roles: {'; '.join(r['role_errors'])}")
    print("why each scored person got their role (cue, confidence: reason; geometry's "
          "confidence is its cost margin over 0.20 m, the bar 0.05 m; stature's is 0.5 where "
          "the child is 85 % of the next person's size, 1.0 from 70 %):")
    for r in rows:
        for pid, why in r.get("role_reasons", {}).items():
            print(f"  {r['clip']:<13}{pid:<16}{why}")
    if any("misses" in r for r in rows):
        print_misses(rows)


def print_misses(rows: list[dict[str, Any]]) -> None:
    print("missed frames of each scored person: seen by the landmark model from a region on "
          "the labelled box (lost by the following) / not seen (labelled height px)")
    seen = missed = 0
    for r in rows:
        for pid, m in r.get("misses", {}).items():
            if not m["missed"]:
                continue
            seen += m["seen"]
            missed += m["missed"]
            heights = m["unseen_height_px"]
            tall = (f", {min(heights):.0f}-{max(heights):.0f} px tall" if heights else "")
            print(f"  {r['clip']:<13}{pid:<16} missed {m['missed']:>4}: seen {m['seen']:>4}, "
                  f"not seen {len(m['unseen']):>4}{tall}")
    print(f"  total: {missed} missed, {seen} of them seen by the landmark model")


def run(args: argparse.Namespace) -> int:
    rows = measure(args.clips, misses=args.misses)
    if args.json:
        print(json.dumps({"clips": rows, "targets": TARGETS, "cpu_count": os.cpu_count()},
                         indent=2))
        return 0
    print(f"children benchmark: {len(rows)} labelled clips, {os.cpu_count()} CPUs, "
          f"load average {list(os.getloadavg()) if hasattr(os, 'getloadavg') else None}")
    print_table(rows)
    return 0
