"""`clinic-app bench placement`: crmh vs crmh-p vs metric-height on real human motion.

Set-up (issue 3, "Measure"):
- Motion: the CMU mocap clip ../shared/data/cmu_bvh/131_01.bvh ('start walk stop', 120 Hz),
  every `--stride`-th frame, root-relative (the walk's travel is replaced by the protocol's
  fixed depths, the pose and the crouch are kept).
- Bodies of height 0.85, 1.05, 1.41, 1.62 and 1.75 m: the clip retargeted by scaling its bone
  offsets, with child proportions for the small ones (legs relatively shorter, head relatively
  larger: leg factor 0.82/0.87/0.95/1/1, head factor 1.45/1.30/1.10/1/1), then scaled to the
  height (top of the head's end site to the lowest foot in the rest pose).
- Placed at depths 1.3, 1.9, 2.2, 2.5 and 3.0 m (the paper's protocol), 0.25 m to the right,
  feet on a level floor 1.0 m below the camera.
- Camera: 1920 x 1080 px, fx = fy = 1060 px, principal point (958.2, 534.6) (a Kinect v2
  colour camera's order of values; not exactly centred, as real cameras are not).
- 2D joints: perspective projection + Gaussian noise of `--noise-px` px (default 3).
- Simulated body regressor, erring the way real ones do: it predicts the ADULT clip (adult
  proportions, 1.70 m) in the right pose whatever the person's size, with 1.5 cm of joint
  noise; its weak-perspective camera is fitted to the noisy 2D joints inside their box
  (geometry.weak_perspective.fit_weak_perspective, as the BlazePose backend does).
- crmh: one f, calibrated as the paper did, from a 1.75 m adult standing at a known 2.2 m.
- crmh-p: the focal model is NOT the paper's Kinect numbers: it is fitted with this project's
  weighted RANSAC (geometry.focal_fit) on simulated calibration frames of six therapists
  (1.55-1.85 m) at known depths (2.2 m for four, 2.5 and 3.1 m for two), as the paper did, plus
  one sample whose stated depth is wrong by 0.4 m (RANSAC should drop it).
- crmh-p+lat (beyond the paper): crmh-p with eq. 1's sideways/vertical offsets divided by the
  calibrated camera f (crmh's) instead of the personalised one; the depth is crmh-p's.
- metric-height: the stated intrinsics and the recorded height; the cmu31 stature ratio is
  fitted on the calibration therapists' reference bodies (geometry.stature.fit_stature_ratio).
- Every method gives the body the person's recorded height as the application does
  (geometry.placement.height_scale for crmh and crmh-p; metric-height scales it itself).
Printed: 3D RMSE (eq. 5, common joints, mean over frames) and depth bias (mean z error) per
height and depth, then per height and depth range; then the bone lengths of retargeted child
motion (the clip scaled uniformly to 0.85-1.20 m, and with child proportions) against the
child's own, with the body at the regressor's size and at the recorded height, as placed per
frame and as the filtered series processing stores beside it (pose.filtering, its default
parameters), with the worst bone named. A bone's length is its median over frames; the
regressor's per-frame joint noise does move it: |b + n| is longer than |b| on average, by
about sigma^2 / |b| for 3D noise sigma, which is 3-10 % on the child's 5-10 cm bones (neck,
head, chest links, feet) with this simulation's 1.5 cm at adult size; a uniform scale cannot
cause it (it scales every bone alike). The filtered series removes most of that jitter.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from clinic_app.domain.sessions import CameraIntrinsics

DESCRIPTION = (
    "placement accuracy: crmh vs crmh-p vs metric-height on the CMU clip (RMSE, depth bias)"
)

HEIGHTS_M = (0.85, 1.05, 1.41, 1.62, 1.75)
DEPTHS_M = (1.3, 1.9, 2.2, 2.5, 3.0)
RANGES = (("near (1.3)", 1.0, 1.6), ("zone (1.9-2.5)", 1.8, 2.6), ("far (3.0)", 2.9, 3.1))
ADULT_M = 1.70
CAMERA_HEIGHT_M = 1.0
LATERAL_M = 0.25
_LEGS = ("LeftKnee", "LeftAnkle", "LeftToe", "RightKnee", "RightAnkle", "RightToe")
_HEAD = ("Head",)
CALIBRATION = ((1.55, 2.2), (1.62, 2.2), (1.68, 2.2), (1.75, 2.2), (1.80, 2.5), (1.85, 3.1))
#: A seventh calibration sample whose person stood 0.4 m further than the depth written down.
MISLABELLED = (1.70, 2.2)
CAMERA = CameraIntrinsics(1060.0, 1060.0, 958.2, 534.6, 1920, 1080)
#: Children's heights whose bone lengths are compared (the issue's 0.85-1.20 m), at 2.2 m.
BONE_HEIGHTS_M = (0.85, 1.00, 1.20)
_MIN_BONE_M = 0.05  # shorter bones (zero-length BVH links, fingers) are left out


def _default_bvh() -> Path:
    return Path(__file__).resolve().parents[2].parent / "shared" / "data" / "cmu_bvh" / "131_01.bvh"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--bvh", type=Path, default=None, help="BVH clip (default: the CMU clip in ../shared)"
    )
    parser.add_argument("--stride", type=int, default=5, help="use every N-th frame (default 5)")
    parser.add_argument(
        "--noise-px", type=float, default=3.0, help="2D joint noise, px (default 3)"
    )
    parser.add_argument("--seed", type=int, default=0)


def _factors(height_m: float) -> tuple[float, float]:
    xs = [0.85, 1.05, 1.41, 1.62]
    return float(np.interp(height_m, xs, [0.82, 0.87, 0.95, 1.0])), float(
        np.interp(height_m, xs, [1.45, 1.30, 1.10, 1.0])
    )


def _body(motion, frames: np.ndarray, height_m: float, proportions: bool) -> np.ndarray:
    """(F, 31, 3) root-relative joints in camera axes (x right, y down, z forward), metres."""
    from dataclasses import replace

    from clinic_app.io.bvh import CMU_METRES_PER_UNIT

    leg, head = _factors(height_m) if proportions else (1.0, 1.0)
    offsets = motion.offsets.copy()
    ends = motion.end_site_offsets.copy()
    for j, name in enumerate(motion.joint_names):
        if name in _LEGS:
            offsets[j] *= leg
        if name in _HEAD:
            offsets[j] *= head
    for k, p in enumerate(motion.end_site_parents):
        if motion.joint_names[p] in _LEGS:
            ends[k] *= leg
        if motion.joint_names[p] in _HEAD:
            ends[k] *= head
    m = replace(motion, offsets=offsets, end_site_offsets=ends)
    rest = m.forward_kinematics(CMU_METRES_PER_UNIT, include_end_sites=True, rest_pose=True)[0]
    scale = height_m / float(rest[:, 1].max() - rest[:, 1].min())
    pos = m.forward_kinematics(CMU_METRES_PER_UNIT * scale, frames=frames)
    rel = pos - pos[:, :1]
    return rel * np.array([1.0, -1.0, -1.0])  # Y up -> y down, keep right-handed


def _people(true_rel, model_rel, depth_m, k, noise_px, rng):
    """PersonFrames the simulated regressor returns, and the true placed joints."""
    from clinic_app.domain.skeleton import PersonFrame
    from clinic_app.geometry.placement import project_points
    from clinic_app.geometry.weak_perspective import fit_weak_perspective

    feet_y = true_rel[:, :, 1].max(1)
    t = np.stack(
        [
            np.full(len(true_rel), LATERAL_M),
            CAMERA_HEIGHT_M - feet_y,
            np.full(len(true_rel), depth_m),
        ],
        -1,
    )
    true = true_rel + t[:, None]
    kp = project_points(true, k) + rng.normal(scale=noise_px, size=true.shape[:-1] + (2,))
    lo, hi = kp.min(1), kp.max(1)
    margin = 0.05 * (hi - lo).max(1, keepdims=True)
    boxes = np.concatenate([lo - margin, hi + margin], -1)
    model = model_rel + rng.normal(scale=0.015, size=model_rel.shape)
    conf = np.ones(kp.shape[:-1])
    cams = fit_weak_perspective(model, kp, conf, boxes)
    people = [
        PersonFrame(box_xyxy=boxes[i], keypoints_2d=kp[i], confidences=conf[i], joints_3d=model[i],
                    cam=cams[i], convention="cmu31")
        for i in range(len(true))
    ]  # fmt: skip
    return people, true


@dataclass
class PlacementBench:
    """What `measure` found; results[(method, height, depth)] = (rmse, depth bias, pelvis error, n)."""

    frames: int
    f_crmh: float
    fit: object  # geometry.focal_fit.FocalFit (weighted)
    plain_fit: object
    stature_ratio: float
    regressor_stature_m: float
    results: dict[tuple[str, float, float], tuple[float, float, float, int]] = field(
        default_factory=dict
    )
    place_ms: dict[str, float] = field(default_factory=dict)  # one frame, two people
    #: (method, height, proportions, at recorded height) -> (mean over bones of the median
    #: |placed / true length - 1| over frames, the worst bone's)
    bones: dict[tuple[str, float, bool, bool], tuple[float, float]] = field(default_factory=dict)
    #: the same for the filtered series (pose.filtering's defaults), at the recorded height
    bones_filtered: dict[tuple[str, float, bool], tuple[float, float]] = field(
        default_factory=dict
    )
    #: (method, height, proportions, filtered) -> the worst bone at the recorded height
    worst_bone: dict[tuple[str, float, bool, bool], str] = field(default_factory=dict)


METHODS = ("crmh", "crmh-p", "crmh-p+lat", "metric-height")


def measure(
    bvh_path: Path,
    *,
    stride: int = 5,
    noise_px: float = 3.0,
    seed: int = 0,
    heights_m: tuple[float, ...] = HEIGHTS_M,
    depths_m: tuple[float, ...] = DEPTHS_M,
) -> PlacementBench:
    """Run the simulation described in the module docstring (RecordingError for a bad clip)."""
    from clinic_app.geometry.conventions import COMMON_JOINTS, to_common
    from clinic_app.geometry.focal_fit import fit_focal_line
    from clinic_app.geometry.placement import (
        box_size_px,
        focal_from_known_depth,
        height_scale,
        make_placer,
    )
    from clinic_app.geometry.stature import estimate_stature_m, fit_stature_ratio
    from clinic_app.io.bvh import read_bvh
    from clinic_app.metrics.validation import compare_skeletons

    rng = np.random.default_rng(seed)
    motion = read_bvh(bvh_path)
    frames = np.arange(0, motion.frame_count, max(1, stride))
    k = CAMERA
    size = (k.width, k.height)
    model_rel = _body(motion, frames, ADULT_M, proportions=False)

    # calibration: six therapists at known depths (+ one mislabelled sample), standing frames
    calib_h, calib_f, calib_z, calib_bodies = [], [], [], []
    window = slice(0, min(12, len(frames)))
    for height, depth in CALIBRATION + (MISLABELLED,):
        true_rel = _body(motion, frames[window], height, proportions=True)
        stood = depth + (0.4 if (height, depth) == MISLABELLED else 0.0)
        people, _ = _people(true_rel, model_rel[window], stood, k, noise_px, rng)
        f = [
            float(focal_from_known_depth(depth, p.cam[0], box_size_px(p.box_xyxy))) for p in people
        ]
        calib_h.append(height)
        calib_f.append(float(np.median(f)))
        calib_z.append(depth)
        calib_bodies.append((true_rel, height))
    h_arr, f_arr, z_arr = np.array(calib_h), np.array(calib_f), np.array(calib_z)
    fit = fit_focal_line(h_arr, f_arr, z_arr, loss="weighted", seed=seed)
    plain = fit_focal_line(h_arr, f_arr, z_arr, loss="plain", seed=seed)
    f_crmh = calib_f[CALIBRATION.index((1.75, 2.2))]
    ratio = fit_stature_ratio(
        np.concatenate([b for b, _ in calib_bodies[:-1]]),
        np.concatenate([np.full(len(b), h) for b, h in calib_bodies[:-1]]),
        "cmu31",
    )
    placers = {
        "crmh": make_placer("crmh", focal_px=f_crmh),
        "crmh-p": make_placer("crmh-p", focal_model=fit.to_focal_model("benchmark calibration")),
        "crmh-p+lat": make_placer(
            "crmh-p",
            focal_model=fit.to_focal_model("benchmark calibration"),
            lateral_focal_px=f_crmh,
        ),
        "metric-height": make_placer("metric-height", intrinsics=k, stature_ratio=ratio),
    }
    bench = PlacementBench(
        frames=len(frames), f_crmh=f_crmh, fit=fit, plain_fit=plain, stature_ratio=ratio,
        regressor_stature_m=float(np.median(estimate_stature_m(model_rel, "cmu31", ratio=ratio))),
    )  # fmt: skip
    pelvis = COMMON_JOINTS.index("pelvis")
    pair, _ = _people(model_rel[:2], model_rel[:2], 2.2, k, noise_px, rng)
    for name, placer in placers.items():
        t0 = time.perf_counter()
        for _ in range(300):
            placer.place(pair, [1.05, 1.75], size)
        bench.place_ms[name] = (time.perf_counter() - t0) / 300 * 1e3
    for height in heights_m:
        true_rel = _body(motion, frames, height, proportions=True)
        for depth in depths_m:
            people, true = _people(true_rel, model_rel, depth, k, noise_px, rng)
            heights = [height] * len(people)
            model = np.stack([p.joints_3d for p in people])
            for name, placer in placers.items():
                t = placer.place(people, heights, size)
                scale = placer.body_scale(people, heights)  # type: ignore[attr-defined]
                scale = scale * height_scale(model, "cmu31", height, placer=placer)
                placed = model * scale[:, None, None] + t[:, None]
                r = compare_skeletons(placed, "cmu31", true, "cmu31")
                root = np.linalg.norm(
                    to_common(placed, "cmu31")[:, pelvis] - to_common(true, "cmu31")[:, pelvis],
                    axis=-1,
                )
                bench.results[(name, height, depth)] = (
                    r.rmse_m, r.depth_bias_m, float(np.mean(root)), r.n_frames,
                )  # fmt: skip
    for height in BONE_HEIGHTS_M:
        for proportions in (False, True):
            true_rel = _body(motion, frames, height, proportions=proportions)
            people, true = _people(true_rel, model_rel, 2.2, k, noise_px, rng)
            heights = [height] * len(people)
            model = np.stack([p.joints_3d for p in people])
            for name, placer in placers.items():
                own = placer.body_scale(people, heights)  # type: ignore[attr-defined]
                for at_height in (False, True):
                    scale = own * (height_scale(model, "cmu31", height, placer=placer)
                                   if at_height else 1.0)
                    if not at_height and getattr(placer, "scales_body", False):
                        scale = np.ones(len(people))  # the regressor's own size
                    bench.bones[(name, height, proportions, at_height)] = bone_errors(
                        model * scale[:, None, None], true)
                placed = model * (own * height_scale(model, "cmu31", height, placer=placer)
                                  )[:, None, None]  # fmt: skip
                smooth = _filtered(placed, motion.fps / max(1, stride))
                bench.bones_filtered[(name, height, proportions)] = bone_errors(smooth, true)
                for filtered, joints in ((False, placed), (True, smooth)):
                    bench.worst_bone[(name, height, proportions, filtered)] = worst_bone(
                        joints, true)
    return bench


def _filtered(joints: np.ndarray, fps: float) -> np.ndarray:
    """(F, 31, 3) placed joints -> the filtered series processing stores (default filter)."""
    from clinic_app.domain.skeleton import SkeletonSeries, TrackRole
    from clinic_app.pose.filtering import filter_series

    n = len(joints)
    series = SkeletonSeries(
        run_id=None, track_id=0, role=TrackRole.UNKNOWN, convention="cmu31",
        frames=np.arange(n, dtype=np.int32), joints_3d=joints.astype(np.float32),
        keypoints_2d=np.zeros((n, joints.shape[1], 2), np.float32),
        confidences=np.ones((n, joints.shape[1]), np.float32),
        boxes=np.zeros((n, 4), np.float32), valid=np.ones(n, bool), fps=fps,
    )  # fmt: skip
    return filter_series(series).joints_3d.astype(np.float64)


def _bone_ratios(placed: np.ndarray, true: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """Each compared bone's median placed / true length - 1, and the bones' names."""
    from clinic_app.geometry.conventions import get_convention

    conv = get_convention("cmu31")
    bones = np.array(conv.bones)

    def lengths(j: np.ndarray) -> np.ndarray:
        return np.linalg.norm(j[:, bones[:, 0]] - j[:, bones[:, 1]], axis=-1)

    ref = np.median(lengths(true), axis=0)
    keep = ref > _MIN_BONE_M
    names = [f"{conv.joints[a]}-{conv.joints[b]}" for a, b in bones[keep]]
    return np.median(lengths(placed), axis=0)[keep] / ref[keep] - 1.0, names


def worst_bone(placed: np.ndarray, true: np.ndarray) -> str:
    """The bone whose median length is furthest from the true one, e.g. 'Neck-Head +4.1%'."""
    ratios, names = _bone_ratios(placed, true)
    k = int(np.argmax(np.abs(ratios)))
    return f"{names[k]} {ratios[k]:+.1%}"


def bone_errors(placed: np.ndarray, true: np.ndarray) -> tuple[float, float]:
    """(mean over bones, worst bone) of |placed / true - 1| of each bone's length as the
    skeleton holds it (the median over frames; the regressor's per-frame joint noise lengthens
    the short bones, module docstring); (F, 31, 3) cmu31 joints, metres."""
    err = np.abs(_bone_ratios(placed, true)[0])
    return float(err.mean()), float(err.max())


def run(args: argparse.Namespace) -> int:
    from clinic_app.domain.errors import ClinicError

    path = args.bvh or _default_bvh()
    if not path.is_file():
        print(f"The CMU clip was not found at {path}; pass --bvh PATH.")
        return 2
    started = time.perf_counter()
    try:
        b = measure(path, stride=args.stride, noise_px=args.noise_px, seed=args.seed)
    except ClinicError as exc:
        print(exc.user_message)
        return 2
    k = CAMERA
    fit, plain = b.fit, b.plain_fit
    print(
        f"placement benchmark: {path.name}, {b.frames} frames (stride {args.stride}), "
        f"2D noise {args.noise_px:.1f} px, camera fx=fy={k.fx:.0f} px, "
        f"principal point ({k.cx}, {k.cy}), {k.width}x{k.height}"
    )
    print(f"crmh focal (1.75 m adult at a known 2.2 m): {b.f_crmh:.1f} px")
    print(
        f"crmh-p focal model, weighted RANSAC on {fit.n_samples} calibration samples "  # type: ignore[attr-defined]
        f"({fit.n_inliers} inliers): f = {fit.slope:.2f} * h {fit.intercept:+.2f}, "  # type: ignore[attr-defined]
        f"R^2 {fit.r2:.4f}; mislabelled sample "  # type: ignore[attr-defined]
        f"{'rejected' if not fit.inliers[-1] else 'KEPT'}"  # type: ignore[attr-defined]
    )
    print(
        f"  plain-loss RANSAC: f = {plain.slope:.2f} * h {plain.intercept:+.2f}, "  # type: ignore[attr-defined]
        f"R^2 {plain.r2:.4f}, {plain.n_inliers} inliers"  # type: ignore[attr-defined]
    )
    print(
        f"cmu31 stature ratio fitted on the calibration bodies: {b.stature_ratio:.4f} "
        f"(default 1.115); the regressor's body reads {b.regressor_stature_m:.3f} m"
    )
    print("columns per method: 3D RMSE (eq. 5, m) | depth bias (m, + = too far) | pelvis error (m)")
    print()
    _table(b, [(f"{d:.1f}", d - 0.05, d + 0.05) for d in DEPTHS_M], "depth")
    print()
    _table(b, list(RANGES), "range")
    print()
    print("bone lengths of retargeted child motion vs the child's own, at 2.2 m: mean over bones "
          "/ worst bone of |error| of each bone's median length")
    print(f"{'height':>6} {'clip':>18} | " + " | ".join(
        f"{m:>13} regressor  own height" for m in METHODS))
    for height in BONE_HEIGHTS_M:
        for proportions in (False, True):
            cells = []
            for m in METHODS:
                a = b.bones[(m, height, proportions, False)]
                o = b.bones[(m, height, proportions, True)]
                cells.append(f"{a[0]:>13.1%}/{a[1]:<5.0%} {o[0]:>5.1%}/{o[1]:<4.0%}")
            label = "child proportions" if proportions else "scaled uniformly"
            print(f"{height:>6.2f} {label:>18} | " + " | ".join(cells))
    print("the same at the recorded height, placed per frame and as the filtered series "
          "processing stores (mean / worst bone, and which bone is worst)")
    for height in BONE_HEIGHTS_M:
        for proportions in (False, True):
            cells = []
            for m in METHODS:
                o, f = b.bones[(m, height, proportions, True)], b.bones_filtered[(m, height, proportions)]
                cells.append(f"{m} {o[0]:.1%}/{o[1]:.1%} ({b.worst_bone[(m, height, proportions, False)]})"
                             f" filtered {f[0]:.1%}/{f[1]:.1%} "
                             f"({b.worst_bone[(m, height, proportions, True)]})")
            label = "child proportions" if proportions else "scaled uniformly"
            print(f"{height:>6.2f} {label:>18} | " + " | ".join(cells))
    print()
    print("time to place one frame of two people (mean of 300 calls):")
    for name, ms in b.place_ms.items():
        print(f"  {name:>13}: {ms:.3f} ms")
    print(f"elapsed {time.perf_counter() - started:.1f} s")
    return 0


def _table(b: PlacementBench, ranges: list[tuple[str, float, float]], label: str) -> None:
    head = f"{'height':>6} {label:>15} | " + " | ".join(
        f"{n:>13}  rmse   bias  pelvis" for n in METHODS
    )
    print(head)
    print("-" * len(head))
    heights = sorted({h for _, h, _ in b.results})
    depths = sorted({d for _, _, d in b.results})
    for height in heights:
        for name_r, lo, hi in ranges:
            cells = []
            for m in METHODS:
                vals = [b.results[(m, height, d)] for d in depths if lo < d < hi]
                if not vals:
                    break
                w = [v[3] for v in vals]
                rm, bias, root = (np.average([v[i] for v in vals], weights=w) for i in range(3))
                cells.append(f"{rm:>19.3f} {bias:+.3f} {root:7.3f}")
            if cells:
                print(f"{height:>6.2f} {name_r:>15} | " + " | ".join(cells))
