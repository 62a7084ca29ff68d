"""`clinic-app bench accuracy`: metric 3D of each placement against the Pose2Sim reference.

Set-up: ../shared/data/pose2sim/single_cam01.mp4 and single_cam02.mp4 (1080 x 1920, 60 fps,
100 frames), each through its own calibrated camera (calibration.toml: cam_01, cam_02), against
single_triangulated.trc (a multi-camera triangulation of OpenPose BODY_25B joints). The man's
height is the reference's own: the median stature of its skeleton (geometry.stature, body25b's
ratio). The bundled BlazePose backend reads each clip at 640 px long side, as processing does;
the man is the tallest person in 2D, his left/right swaps are repaired as processing does
(pose.swaps); keypoints are mapped back to full-frame pixels.

Placements: crmh-p with the focal model derived from the camera's intrinsics (what processing
uses for a calibrated camera), metric-height, and fitted (services.fitting, from the per-frame
metric-height placement and the stored 2D joints, as after processing). Printed per view:
absolute and root-aligned RMSE (eq. 5, mean over frames), depth bias (+ = too far), per joint
(like with like: the nose for the head, geometry.correspondence); then the pose backend's
frames per second (process CPU time), the fit's time, and the frames per second of the two
together, for this 100-frame clip and for a long recording (the fit's cost is mostly per
iteration: over a 600-frame window it costs far less per frame). Anything tuned was tuned on
cam01; cam02 is the check.

What limits each placement (metrics.error_breakdown): the root-aligned error split into lateral
and depth parts, the error left with every joint at the reference's depth on its own camera ray
(what the 2D joints and the joint definitions alone leave), the best clock shift, frames better
with left and right exchanged, the worst frames; and the fit with the reference's own bone
directions as its prior in place of the backend body's (what perfect 3D directions would give:
a limit, not a placement), and with parts of the reference only (limits too): each bone's
depth sign (what resolving the one view's front/behind ambiguity perfectly would give), each
bone's depth component with the backend's sign, the reference's bone-length proportions (the
recorded stature still sets the scale), and those proportions with the reference's directions.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

DESCRIPTION = "metric 3D accuracy of crmh-p, metric-height and fitted against the Pose2Sim TRC"
VIEWS = ("cam01", "cam02")
PLACEMENTS = ("crmh-p", "metric-height", "fitted")
LONG_SIDE = 640


def _default_dir() -> Path:
    return Path(__file__).resolve().parents[2].parent / "shared" / "data" / "pose2sim"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--data", type=Path, default=None,
                        help="the Pose2Sim demo folder (default: ../shared/data/pose2sim)")
    parser.add_argument("--views", nargs="+", default=list(VIEWS), choices=VIEWS)
    parser.add_argument("--json", type=Path, default=None, help="also write the figures here")
    parser.add_argument("--decoder", choices=("pyav", "opencv"), default="pyav",
                        help="video decoder (default pyav, as processing; opencv: the decoding "
                        "before it, to check that the decoder changes no figure)")


def reference(data: Path) -> dict[str, Any]:
    """The TRC in world metres, its stature, and the cameras."""
    from clinic_app.geometry.stature import estimate_stature_m
    from clinic_app.io.pose2sim_calibration import read_pose2sim_calibration
    from clinic_app.io.trc import read_trc

    trc = read_trc(data / "single_triangulated.trc")
    cameras = read_pose2sim_calibration(data / "calibration.toml")
    world = trc.points[..., [2, 0, 1]]  # MANIFEST: X_world = Z_trc, Y_world = X_trc, Z_world = Y_trc
    stature = float(np.nanmedian(estimate_stature_m(trc.points, "body25b")))
    return {"world": world, "stature_m": stature, "cameras": cameras}


def track_man(video: Path, decoder: str = "pyav") -> tuple[Any, float, tuple[int, int], int]:
    """(SkeletonSeries of the man in full-frame px with root-relative joints, pose CPU s, size,
    frames): the tallest person in 2D of every frame, swaps repaired."""
    from clinic_app.domain.skeleton import SkeletonSeries, TrackRole
    from clinic_app.io.decoding import DecodeOptions
    from clinic_app.pose.factory import create_estimator
    from clinic_app.pose.swaps import SwapRepair
    from clinic_app.pose.video import FrameSource

    estimator = create_estimator("blazepose")
    frames: list[tuple[int, list[Any]]] = []
    cpu = time.process_time()
    try:
        with FrameSource(video, max_long_side=LONG_SIDE,
                         decode=DecodeOptions(decoder=decoder)) as source:
            for i, frame in source:
                people = estimator.estimate(frame, i)
                man = max(people, key=lambda p: float(np.ptp(p.keypoints_2d[:, 1])), default=None)
                frames.append((i, [dataclasses.replace(man, track_id=0)] if man is not None
                                   else []))
            scale, fps = source.scale, float(source.info.fps)
            size = source.info.width, source.info.height
    finally:
        estimator.close()
    cpu = time.process_time() - cpu
    SwapRepair(convention=estimator.convention, fps=fps).repair(frames)
    n = len(frames)
    found: list[Any] = [f[1][0] if f[1] else None for f in frames]
    ok = np.array([p is not None for p in found])

    def stack(attr: str, shape: tuple[int, ...], div: float = 1.0) -> np.ndarray:
        out = np.full((n, *shape), np.nan, dtype=np.float32)
        for k, p in enumerate(found):
            if p is not None:
                out[k] = np.asarray(getattr(p, attr)) / div
        return out

    series = SkeletonSeries(
        run_id=None, track_id=0, role=TrackRole.UNKNOWN, convention=estimator.convention,
        frames=np.arange(n, dtype=np.int32), joints_3d=stack("joints_3d", (33, 3)),
        keypoints_2d=stack("keypoints_2d", (33, 2), scale), confidences=stack("confidences", (33,)),
        boxes=stack("box_xyxy", (4,), scale), valid=ok, fps=fps,
    )  # fmt: skip
    return series, cpu, size, n


#: The reference's BODY_25B keypoints standing for the fitted skeleton's joints (directions
#: only: its Head is the head top, not the ears' midpoint, which points the same way).
_REFERENCE_FIT = {
    "left_hip": "LHip", "right_hip": "RHip", "left_knee": "LKnee", "right_knee": "RKnee",
    "left_ankle": "LAnkle", "right_ankle": "RAnkle", "left_heel": "LHeel", "right_heel": "RHeel",
    "left_toe": "LBigToe", "right_toe": "RBigToe", "left_shoulder": "LShoulder",
    "right_shoulder": "RShoulder", "left_elbow": "LElbow", "right_elbow": "RElbow",
    "left_wrist": "LWrist", "right_wrist": "RWrist", "head": "Head", "nose": "Nose",
}  # fmt: skip


def reference_fit_joints(truth: np.ndarray) -> np.ndarray:
    """(F, 21, 3) reference BODY_25B joints -> (F, 20, 3) joints of the fitted skeleton."""
    from clinic_app.geometry.anthropometry import FIT_JOINTS
    from clinic_app.geometry.conventions import get_convention

    conv = get_convention("body25b")
    out = np.full(truth.shape[:1] + (len(FIT_JOINTS), 3), np.nan)
    for j, name in enumerate(FIT_JOINTS):
        if name in _REFERENCE_FIT:
            out[:, j] = truth[:, conv.index(_REFERENCE_FIT[name])]
    out[:, FIT_JOINTS.index("pelvis")] = out[:, [1, 2]].mean(axis=1)
    out[:, FIT_JOINTS.index("neck")] = out[:, [12, 13]].mean(axis=1)
    return out


#: Bone groups whose reference lengths mean what the fitted skeleton's do (the reference's
#: Head is the head top, not the ears' midpoint, so neck and face are left out).
_REFERENCE_GROUPS = ("hip", "thigh", "shank", "trunk", "shoulder", "upper_arm", "forearm")


def reference_proportions(truth: np.ndarray) -> dict[str, float]:
    """Median bone-group lengths (m) of the reference (F, 21, 3) BODY_25B joints."""
    from clinic_app.geometry.anthropometry import BONE_GROUP, FIT_PARENTS

    ref = reference_fit_joints(truth)
    per_group: dict[str, list[float]] = {}
    for j, group in BONE_GROUP.items():
        if group in _REFERENCE_GROUPS:
            bone = np.linalg.norm(ref[:, j] - ref[:, FIT_PARENTS[j]], axis=-1)
            per_group.setdefault(group, []).append(float(np.nanmedian(bone)))
    return {g: float(np.mean(v)) for g, v in per_group.items()}


def mixed_prior(backend_fit: np.ndarray, reference_fit: np.ndarray, take: str) -> np.ndarray:
    """(F, 20, 3) prior joints with bone directions partly the reference's: take "sign" (each
    bone's depth sign the reference's, the rest the backend's) or "depth" (each bone's depth
    component the reference's, its sign and its lateral direction the backend's)."""
    from clinic_app.geometry.anthropometry import FIT_PARENTS

    parents = np.array(FIT_PARENTS)
    b = backend_fit[:, 1:] - backend_fit[:, parents[1:]]
    r = reference_fit[:, 1:] - reference_fit[:, parents[1:]]
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    r = r / np.linalg.norm(r, axis=-1, keepdims=True)
    known = np.isfinite(r).all(-1)
    if take == "sign":
        z = np.where(known, np.sign(r[..., 2]) * np.abs(b[..., 2]), b[..., 2])
    else:
        z = np.where(known, np.sign(b[..., 2]) * np.abs(r[..., 2]), b[..., 2])
    lateral = b[..., :2] / np.linalg.norm(b[..., :2], axis=-1, keepdims=True).clip(1e-9)
    lateral = lateral * np.sqrt(np.clip(1 - z**2, 0, 1))[..., None]
    dirs = np.concatenate([lateral, z[..., None]], -1)
    out = np.zeros_like(backend_fit)
    for j in range(1, len(parents)):
        out[:, j] = out[:, parents[j]] + dirs[:, j - 1]
    return out


def place(series: Any, method: str, intrinsics: Any, height_m: float, size: tuple[int, int],
          prior_fit_joints_m: np.ndarray | None = None,
          proportions_m: dict[str, float] | None = None):
    """The man placed by `method` (crmh-p, metric-height or fitted): (joints, fit seconds).
    prior_fit_joints_m: the fit's preferred bone directions instead of the backend body's;
    proportions_m: bone-group lengths for the fit's proportions instead of the tables'."""
    from clinic_app.geometry.focal_fit import focal_model_from_intrinsics
    from clinic_app.geometry.placement import make_placer
    from clinic_app.pose.blazepose import BODY_STATURE_M
    from clinic_app.services.fitting import fit_series
    from clinic_app.services.replacement import replace_series

    if method == "crmh-p":
        model = focal_model_from_intrinsics(0.5 * (intrinsics.fx + intrinsics.fy), BODY_STATURE_M,
                                            name="intrinsics")  # fmt: skip
        placer = make_placer("crmh-p", focal_model=model)
    else:
        placer = make_placer("metric-height", intrinsics=intrinsics)
    placed = replace_series(series, placer, height_m, size)
    if method != "fitted":
        return placed.joints_3d, 0.0
    t0 = time.process_time()
    fitted = fit_series(placed, intrinsics, height_m, size, prior_fit_joints_m=prior_fit_joints_m,
                        proportions_m=proportions_m)
    return fitted.joints_3d, time.process_time() - t0


def _long_window_fit_ms(series: Any, intrinsics: Any, height_m: float,
                        size: tuple[int, int]) -> float:
    """Fit CPU ms per frame over one full window (services.fitting.WINDOW_FRAMES) of a long
    recording: the clip played forwards, backwards, forwards... (motion stays continuous).
    The fit's cost is mostly per iteration, not per frame, so a 100-frame clip overstates it."""
    import dataclasses as dc

    from clinic_app.services.fitting import WINDOW_FRAMES

    order = np.concatenate([np.arange(len(series)), np.arange(len(series))[::-1]])
    idx = np.resize(order, WINDOW_FRAMES)
    long = dc.replace(
        series, frames=np.arange(WINDOW_FRAMES, dtype=np.int32), joints_3d=series.joints_3d[idx],
        keypoints_2d=series.keypoints_2d[idx], confidences=series.confidences[idx],
        boxes=series.boxes[idx], valid=series.valid[idx],
    )  # fmt: skip
    _, seconds = place(long, "fitted", intrinsics, height_m, size)
    return 1e3 * seconds / WINDOW_FRAMES


#: What each limit takes from the reference (the rest is the backend body's and the tables').
LIMITS = {
    "depth signs": "each bone's depth sign",
    "depth components": "each bone's depth component (its sign the backend's)",
    "proportions": "the bone lengths' proportions",
    "proportions and directions": "the proportions and every bone direction",
}


def _limits(series: Any, intrinsics: Any, height_m: float, size: tuple[int, int],
            truth: np.ndarray) -> dict[str, dict[str, float]]:
    """The fit with parts of the reference in place of the backend's 3D or the tables (module
    docstring): absolute and root-aligned RMSE and depth bias of each (limits, not placements)."""
    from clinic_app.geometry.placement import make_placer
    from clinic_app.metrics.accuracy import placement_accuracy
    from clinic_app.pose.skeleton_fit import to_fit_joints
    from clinic_app.services.replacement import replace_series

    placed = replace_series(series, make_placer("metric-height", intrinsics=intrinsics),
                            height_m, size)  # fmt: skip
    backend = to_fit_joints(placed.joints_3d.astype(np.float64), series.convention)
    backend = backend - backend[:, :1]
    reference = reference_fit_joints(truth)
    lengths = reference_proportions(truth)
    runs: dict[str, tuple[np.ndarray | None, dict[str, float] | None]] = {
        "depth signs": (mixed_prior(backend, reference, "sign"), None),
        "depth components": (mixed_prior(backend, reference, "depth"), None),
        "proportions": (None, lengths),
        "proportions and directions": (reference, lengths),
    }
    out = {}
    for name, (prior, proportions) in runs.items():
        joints, _ = place(series, "fitted", intrinsics, height_m, size, prior, proportions)
        acc = placement_accuracy("fitted", joints, series.convention, truth, "body25b")
        out[name] = {"rmse_m": acc.rmse_m, "rmse_root_aligned_m": acc.rmse_root_aligned_m,
                     "depth_bias_m": acc.depth_bias_m}  # fmt: skip
    return out


def measure(data: Path, views: list[str], decoder: str = "pyav") -> dict[str, Any]:
    """Everything the benchmark prints, as plain data (see the module docstring)."""
    import torch  # noqa: F401 - imported once per process, as processing does, not per fit

    from clinic_app.domain.sessions import CameraIntrinsics
    from clinic_app.metrics.accuracy import placement_accuracy
    from clinic_app.metrics.error_breakdown import error_breakdown, joint_offsets_2d

    ref = reference(data)
    out: dict[str, Any] = {"stature_m": ref["stature_m"], "views": {}}
    for view in views:
        camera = ref["cameras"][f"cam_0{view[-1]}"]
        series, pose_cpu, size, n = track_man(data / f"single_{view}.mp4", decoder)
        k = camera.intrinsics
        # the calibration states 1088 px wide; the clip is 1080 wide on the same pixel grid
        intrinsics = CameraIntrinsics(k.fx, k.fy, k.cx, k.cy, *size)
        truth = camera.world_to_camera(ref["world"])
        view_out: dict[str, Any] = {"frames": n, "pose_cpu_s": pose_cpu, "placements": {}}
        view_out["joint_offsets_2d"] = joint_offsets_2d(series.keypoints_2d, series.convention,
                                                        truth, "body25b", intrinsics)
        for method in PLACEMENTS:
            joints, fit_s = place(series, method, intrinsics, ref["stature_m"], size)
            acc = placement_accuracy(method, joints, series.convention, truth, "body25b")
            why = error_breakdown(joints, series.convention, truth, "body25b")
            view_out["placements"][method] = acc.as_dict() | {"fit_cpu_s": fit_s,
                                                              "breakdown": why.as_dict()}
        # what the fit would reach with perfect 3D bone directions (a limit, not a placement)
        joints, _ = place(series, "fitted", intrinsics, ref["stature_m"], size,
                          reference_fit_joints(truth))
        view_out["fitted_reference_directions"] = placement_accuracy(
            "fitted", joints, series.convention, truth, "body25b").as_dict()
        view_out["fitted_limits"] = _limits(series, intrinsics, ref["stature_m"], size, truth)
        view_out["fit_ms_per_frame_long"] = _long_window_fit_ms(series, intrinsics,
                                                                 ref["stature_m"], size)
        fit_s = view_out["placements"]["fitted"]["fit_cpu_s"]
        view_out["pose_fps"] = n / pose_cpu if pose_cpu > 0 else float("nan")
        view_out["fps_with_fitting"] = n / (pose_cpu + fit_s) if pose_cpu + fit_s > 0 else 0.0
        per_frame_s = pose_cpu / n + view_out["fit_ms_per_frame_long"] / 1e3
        view_out["fps_with_fitting_long"] = 1.0 / per_frame_s if per_frame_s > 0 else 0.0
        out["views"][view] = view_out
    return out


def run(args: argparse.Namespace) -> int:
    from clinic_app.domain.errors import ClinicError
    from clinic_app.services.fitting import WINDOW_FRAMES

    data = args.data or _default_dir()
    if not (data / "single_triangulated.trc").is_file():
        print(f"The Pose2Sim demo was not found in {data}; pass --data FOLDER.")
        return 2
    try:
        figures = measure(data, list(args.views), args.decoder)
    except ClinicError as exc:
        print(exc.user_message)
        return 2
    print(f"accuracy benchmark: Pose2Sim single-person clips, the man's stature from the "
          f"reference {figures['stature_m']:.3f} m; metres, camera frame; tuned on cam01 only")
    for view, v in figures["views"].items():
        print()
        print(f"{view}: {v['frames']} frames | pose {v['pose_fps']:.1f} fps (process CPU) | "
              f"fit {v['placements']['fitted']['fit_cpu_s']:.2f} s | with fitting "
              f"{v['fps_with_fitting']:.1f} fps")
        print(f"  long recording: fit {v['fit_ms_per_frame_long']:.1f} ms/frame over "
              f"{WINDOW_FRAMES}-frame windows; pose and fit together "
              f"{v['fps_with_fitting_long']:.1f} fps")
        print(f"  {'placement':>13} | {'rmse':>6} {'root-al':>7} {'d.bias':>7} | x/y/z rmse")
        for name, p in v["placements"].items():
            ax = "/".join(f"{a:.3f}" for a in p["per_axis_rmse_m"])
            print(f"  {name:>13} | {p['rmse_m']:6.3f} {p['rmse_root_aligned_m']:7.3f} "
                  f"{p['depth_bias_m']:+7.3f} | {ax}")
        print(f"  per joint rmse (depth bias): {' | '.join(PLACEMENTS)}")
        joints = list(v["placements"]["fitted"]["per_joint_m"])
        for j in joints:
            cells = [f"{v['placements'][m]['per_joint_m'][j]:.3f} "
                     f"({v['placements'][m]['per_joint_depth_bias_m'][j]:+.3f})"
                     for m in PLACEMENTS]  # fmt: skip
            print(f"    {j:>14}: " + " | ".join(cells))
        offsets = " | ".join(f"{j} {dx:+.0f} {dy:+.0f} ({m:.3f})"
                             for j, (dx, dy, m) in v["joint_offsets_2d"].items())
        print(f"  2D joints against the reference's projected (median dx dy px, median metres "
              f"at its depth): {offsets}")
        o = v["fitted_reference_directions"]
        print(f"  fitted with the reference's bone directions as its prior (perfect 3D "
              f"directions, a limit): {o['rmse_m']:.3f} {o['rmse_root_aligned_m']:.3f} "
              f"{o['depth_bias_m']:+.3f}")
        for name, o in v["fitted_limits"].items():
            print(f"  fitted with {LIMITS[name]} from the reference (a limit): {o['rmse_m']:.3f} "
                  f"{o['rmse_root_aligned_m']:.3f} {o['depth_bias_m']:+.3f}")
        print("  where the root-aligned error lies (metres): lateral (x, y) / depth (z); "
              "absolute and root-aligned with each joint at the reference's depth on its own "
              "ray; best clock shift; frames better with left and right exchanged")
        for name, p in v["placements"].items():
            b = p["breakdown"]
            swaps = ", ".join(f"{k} {len(f)}" for k, f in b["swapped_frames"].items())
            worst = ", ".join(f"{f} ({e:.2f})" for f, e in b["worst_frames"][:3])
            print(f"  {name:>13} | {b['lateral_m']:.3f} / {b['depth_m']:.3f} | "
                  f"{b['on_reference_depth_m']:.3f} {b['on_reference_depth_root_aligned_m']:.3f} "
                  f"| shift {b['best_shift_frames']:+d} ({b['best_shift_rmse_m']:.3f}) | "
                  f"swaps {swaps} | worst frames {worst}")
    if args.json is not None:
        from clinic_app.io.atomic import atomic_write

        with atomic_write(args.json, "w") as fh:
            json.dump(figures, fh, indent=2)
        print(f"figures written to {args.json}")
    return 0
