"""`clinic-app bench calibration`: placing people without a calibrated camera, against the truth.

On the Pose2Sim clips (../shared/data/pose2sim: single_cam01, single_cam02, multi_cam01) each
clip is imported into a fresh database without a camera and processed once (BlazePose). The
man (1.664 m) and, in multi_cam01, the second person (given `--second-height`) are set by hand
as therapist and child (this benchmark is about the camera, not about role assignment), then
the same stored keypoints are placed four ways, each a new run through the product's own
services, and exported to CSV:
- paper: the paper's focal model (its Kinect and network), `--focal-model paper`;
- default: no camera known, the default camera for the frame size (domain.camera_kinds);
- people: a camera attached with `recordings set-camera`, then `cameras self-calibrate`;
- truth: calibration.toml's intrinsics of the clip's camera, attached with set-camera.
Per way: fx and its error against calibration.toml; for self-calibration also the camera's
height above the floor and its tilt against the truth (floor: the world's z = 0 plane, where
the reference's heels stand); the man's absolute 3D RMSE (eq. 5, common joints, mean over
frames) and hip depth bias (mean z error of the pelvis, + = too far) from the exported CSV
against the triangulated reference in the camera's frame.

The MMASD clips (../shared/data/mmasd, no truth) are then self-calibrated with the heights of
`--child-height` and `--therapist-height`: the focal lengths found should agree across clips of
one room and be plausible for the 200 x 115 px frames.
"""

from __future__ import annotations

import argparse
import csv
import math
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

DESCRIPTION = "placement without calibration: paper vs default vs self-calibrated vs true camera"
CLIPS = (("single_cam01", "cam_01"), ("single_cam02", "cam_02"), ("multi_cam01", "cam_01"))
MAN_M = 1.664
WAYS = ("paper", "default", "people", "truth")


def _shared() -> Path:
    return Path(__file__).resolve().parents[2].parent / "shared" / "data"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--data", type=Path, default=None, help="../shared/data by default")
    parser.add_argument("--max-long-side", type=int, default=960, metavar="PX",
                        help="processing size (default 960)")
    parser.add_argument("--second-height", type=float, default=1.60,
                        help="height given to multi_cam01's second person (default 1.60 m)")
    parser.add_argument("--child-height", type=float, default=1.15, help="MMASD child (m)")
    parser.add_argument("--therapist-height", type=float, default=1.68, help="MMASD therapist (m)")
    parser.add_argument("--no-mmasd", action="store_true", help="skip the MMASD clips")
    parser.add_argument("--clips", nargs="*", default=None, help="only these Pose2Sim clips")


def _reference(data: Path, cam_key: str) -> tuple[np.ndarray, Any]:
    """The man's triangulated joints (F, 21, 3) in the camera's frame, and that camera."""
    from clinic_app.io.pose2sim_calibration import read_pose2sim_calibration
    from clinic_app.io.trc import read_trc

    trc = read_trc(data / "pose2sim" / "single_triangulated.trc")
    cam = read_pose2sim_calibration(data / "pose2sim" / "calibration.toml")[cam_key]
    world = trc.points[..., [2, 0, 1]]  # MANIFEST: X_world = Z_trc, Y_world = X_trc, Z_world = Y_trc
    return cam.world_to_camera(world), cam


def true_camera_pose(cam: Any) -> tuple[float, float, float]:
    """(height above the world's z = 0 floor (m), pitch down (deg), roll (deg)) of a Pose2Sim
    camera, in geometry.self_calibration's terms."""
    r = np.asarray(cam.rotation)
    centre = -r.T @ np.asarray(cam.translation)
    down = r @ np.array([0.0, 0.0, -1.0])  # the world's down in camera axes
    pitch = math.degrees(math.asin(float(down[2])))
    roll = math.degrees(math.atan2(float(down[0]), float(down[1])))
    return float(centre[2]), pitch, roll


def _export(db: Any, run_id: int, folder: Path, track: int, convention: str) -> np.ndarray:
    """The track's joints (F, J, 3) read back from the run's CSV export (NaN where absent)."""
    from clinic_app.geometry.conventions import get_convention
    from clinic_app.services.export import export_run_csv

    path = folder / f"run{run_id}.csv"
    export_run_csv(db, run_id, path)
    names = {n: j for j, n in enumerate(get_convention(convention).joints)}
    out = np.full((100, len(names), 3), np.nan)
    with path.open(newline="", encoding="utf-8") as fh:
        for row in csv.DictReader(fh):
            if int(row["track"]) == track and int(row["frame"]) < 100:
                out[int(row["frame"]), names[row["joint"]]] = (
                    float(row["x"]), float(row["y"]), float(row["z"]))
    return out


def _man_track(db: Any, run_id: int, ref_px: np.ndarray) -> tuple[int, str, list[int]]:
    """The track nearest the man's projected reference hips, its convention, the others by
    length."""
    from clinic_app.geometry.conventions import COMMON_JOINTS, to_common
    from clinic_app.persistence.repositories import SkeletonRepository

    skeletons = SkeletonRepository(db)
    pelvis = COMMON_JOINTS.index("pelvis")
    best, conv, dist = -1, "", math.inf
    tracks = sorted(skeletons.tracks(run_id), key=lambda t: -t.frames_valid)
    for t in tracks:
        s = skeletons.load_series(run_id, t.track_id)
        kp = to_common(s.keypoints_2d.astype(np.float64), s.convention)[:, pelvis]
        f = s.frames[s.valid]
        f = f[f < len(ref_px)]
        if len(f) < 10:
            continue
        d = float(np.median(np.linalg.norm(kp[np.isin(s.frames, f)] - ref_px[f], axis=-1)))
        if d < dist:
            best, conv, dist = t.track_id, s.convention, d
    return best, conv, [t.track_id for t in tracks if t.track_id != best]


def measure_clip(data: Path, clip: str, cam_key: str, *, max_long_side: int,
                 second_height: float) -> dict[str, Any]:
    from clinic_app.geometry.conventions import COMMON_JOINTS, to_common
    from clinic_app.metrics.validation import compare_skeletons
    from clinic_app.persistence.database import open_database
    from clinic_app.persistence.repositories import SkeletonRepository
    from clinic_app.services import records
    from clinic_app.services.camera_calibration import (
        calibrate_camera_from_people,
        set_recording_camera,
    )
    from clinic_app.services.camera_model import intrinsics_for_frames
    from clinic_app.services.processing import ProcessingOptions, _placer, process_recording
    from clinic_app.services.replacement import replace_with_roles

    ref, cam = _reference(data, cam_key)
    out: dict[str, Any] = {"clip": clip, "truth_pose": true_camera_pose(cam)}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        db = open_database(folder / "clinic.sqlite3")
        try:
            records.register_patient(db, "C1", "child")
            records.register_patient(db, "T1", "therapist")
            records.add_height(db, "C1", "2024-01-01", second_height)
            records.add_height(db, "T1", "2024-01-01", MAN_M)
            session = records.create_session(db, "C1", "T1", "2024-06-01")
            rec = records.import_recording(db, int(session.id or 0), data / "pose2sim" / f"{clip}.mp4")
            t0 = time.process_time()
            run0 = process_recording(db, int(rec.id or 0), options=ProcessingOptions(
                max_long_side=max_long_side), chunk_frames=50)
            out["process_cpu_s"] = time.process_time() - t0
            k_true, _ = intrinsics_for_frames(cam.intrinsics, rec.width, rec.height)
            ref_px = ref[..., :2] / ref[..., 2:] * [k_true.fx, k_true.fy] + [k_true.cx, k_true.cy]
            ref_px = to_common(ref_px, "body25b")[:, COMMON_JOINTS.index("pelvis")]
            man, conv, others = _man_track(db, int(run0.id or 0), ref_px)
            skeletons = SkeletonRepository(db)
            skeletons.set_manual_role(int(run0.id or 0), man, "therapist")
            if clip.startswith("multi") and others:
                skeletons.set_manual_role(int(run0.id or 0), others[0], "child")
            for t in others[1 if clip.startswith("multi") else 0:]:
                skeletons.set_manual_role(int(run0.id or 0), t, "unknown")
            runs: dict[str, Any] = {}
            focal: dict[str, float] = {}
            runs["default"] = replace_with_roles(db, int(run0.id or 0))
            paper = _placer(db, rec, ProcessingOptions(focal_model="paper"))
            runs["paper"] = replace_with_roles(db, int(runs["default"].id or 0), placement=paper)
            from clinic_app.pose.blazepose import BODY_STATURE_M

            focal["paper"] = float(paper[1]["focal_model"]["slope"] * BODY_STATURE_M)
            # the newest run is the paper's; set-camera keeps a run's explicit paper choice,
            # so the next placements start from the default camera's run again
            runs["default"] = replace_with_roles(db, int(runs["default"].id or 0))
            focal["default"] = float(runs["default"].parameters["placement"]["camera"]["focal_px"])
            records.add_camera(db, "unknown phone", kind="phone")
            set_recording_camera(db, int(rec.id or 0), "unknown phone", replace=False)
            t0 = time.process_time()
            people = calibrate_camera_from_people(db, "unknown phone", replace=True)
            out["calibrate_cpu_s"] = time.process_time() - t0
            runs["people"] = people.replaced[-1]
            focal["people"] = people.pose.focal_px
            out["pose"] = people.pose
            records.add_camera(db, "true", intrinsics=cam.intrinsics, calibration_source="pose2sim")
            _, out["note"], true_runs = set_recording_camera(db, int(rec.id or 0), "true")
            runs["truth"] = true_runs[-1]
            focal["truth"] = 0.5 * (k_true.fx + k_true.fy)
            pelvis = COMMON_JOINTS.index("pelvis")
            results = {}
            for way in WAYS:
                est = _export(db, int(runs[way].id or 0), folder, man, conv)
                r = compare_skeletons(est, conv, ref, "body25b")
                e, g = to_common(est, conv)[:, pelvis, 2], to_common(ref, "body25b")[:, pelvis, 2]
                ok = np.isfinite(e) & np.isfinite(g)
                results[way] = (focal[way], r.rmse_m, float(np.mean(e[ok] - g[ok])),
                                float(np.mean(g[ok])))
            out["results"] = results
        finally:
            db.dispose()
    return out


def mmasd_focals(data: Path, child_m: float, therapist_m: float) -> list[tuple[str, Any]]:
    """Each MMASD clip processed and self-calibrated on its own: (clip, CameraPose or the
    sentence why not)."""
    from clinic_app.domain.errors import ClinicError
    from clinic_app.persistence.database import open_database
    from clinic_app.services import records
    from clinic_app.services.camera_calibration import (
        calibrate_camera_from_people,
        set_recording_camera,
    )
    from clinic_app.services.processing import ProcessingOptions, process_recording

    out: list[tuple[str, Any]] = []
    for gif in sorted((data / "mmasd").glob("*.gif")):
        if gif.name.startswith("malformed"):
            continue
        with tempfile.TemporaryDirectory() as tmp:
            db = open_database(Path(tmp) / "clinic.sqlite3")
            try:
                records.register_patient(db, "C1", "child")
                records.register_patient(db, "T1", "therapist")
                records.add_height(db, "C1", "2024-01-01", child_m)
                records.add_height(db, "T1", "2024-01-01", therapist_m)
                session = records.create_session(db, "C1", "T1", "2024-06-01")
                rec = records.import_recording(db, int(session.id or 0), gif)
                process_recording(db, int(rec.id or 0), options=ProcessingOptions(
                    max_long_side=None), chunk_frames=60)
                records.add_camera(db, "room", kind="phone")
                set_recording_camera(db, int(rec.id or 0), "room", replace=False)
                out.append((gif.stem, calibrate_camera_from_people(db, "room", replace=False).pose))
            except ClinicError as exc:
                out.append((gif.stem, exc.user_message))
            finally:
                db.dispose()
    return out


def run(args: argparse.Namespace) -> int:
    data = args.data or _shared()
    if not (data / "pose2sim" / "calibration.toml").is_file():
        print(f"The Pose2Sim reference data was not found under {data}; pass --data PATH.")
        return 2
    started = time.perf_counter()
    print(f"calibration benchmark: Pose2Sim clips at {args.max_long_side} px, the man "
          f"{MAN_M} m, multi_cam01's second person {args.second_height} m")
    print("per way: fx (px, error vs calibration.toml) | man's absolute 3D RMSE (m) | hip depth "
          "bias (m, + = too far)")
    for clip, cam_key in CLIPS:
        if args.clips and clip not in args.clips:
            continue
        r = measure_clip(data, clip, cam_key, max_long_side=args.max_long_side,
                         second_height=args.second_height)
        h, pitch, roll = r["truth_pose"]
        p = r["pose"]
        truth_f, truth_rmse, truth_bias, _ = r["results"]["truth"]
        print(f"\n{clip} ({cam_key}; man's hips at {r['results']['truth'][3]:.2f} m; "
              f"processing {r['process_cpu_s']:.1f} s CPU, self-calibration "
              f"{r['calibrate_cpu_s']:.1f} s CPU)")
        for way in WAYS:
            f, rmse, bias, _ = r["results"][way]
            print(f"  {way:>8}: fx {f:7.1f} ({100 * (f / truth_f - 1):+6.1f} %) | RMSE "
                  f"{rmse:.3f} ({rmse - truth_rmse:+.3f} vs truth) | bias {bias:+.3f} "
                  f"({bias - truth_bias:+.3f} vs truth)")
        print(f"  self-calibration: fx {p.focal_px:.0f} ± {p.focal_sd_px:.0f} px from "
              f"{p.n_observations} standing frames; camera height {p.height_m:.2f} ± "
              f"{p.height_sd_m:.2f} m (truth {h:.2f}), tilt {p.pitch_deg:.1f} ± "
              f"{p.pitch_sd_deg:.1f}° (truth {pitch:.1f}), roll {p.roll_deg:.1f} ± "
              f"{p.roll_sd_deg:.1f}° (truth {roll:.1f})"
              + ("; f kept from the phone prior: the people did not narrow it"
                 if p.focal_from_prior else ""))
        if r.get("note"):
            print(f"  note: {r['note']}")
    if not args.no_mmasd and (data / "mmasd").is_dir():
        print(f"\nMMASD self-calibration (child {args.child_height} m, therapist "
              f"{args.therapist_height} m; 200x115 px, no truth):")
        for clip, pose in mmasd_focals(data, args.child_height, args.therapist_height):
            if isinstance(pose, str):
                print(f"  {clip}: not calibrated: {pose}")
            else:
                print(f"  {clip}: fx {pose.focal_px:.0f} ± {pose.focal_sd_px:.0f} px "
                      f"(prior {pose.prior_focal_px:.0f}), height {pose.height_m:.2f} ± "
                      f"{pose.height_sd_m:.2f} m, tilt {pose.pitch_deg:.1f}°, "
                      f"{pose.n_observations} frames"
                      + (" (f from the prior)" if pose.focal_from_prior else ""))
    print(f"\nelapsed {time.perf_counter() - started:.1f} s")
    return 0
