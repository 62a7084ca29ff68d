"""`clinic-app validate`: a recording's runs against a reference, the paper's way (sec. III).

For each placement processed for the recording (its newest finished run), the person who best
matches the reference is compared with it: 3D RMSE per frame averaged (eq. 5), root-aligned,
depth bias, per joint (like with like, geometry.correspondence), per depth range (the therapy
zone 1.9-2.5 m and either side), the pelvis depth over time, the share of reference frames in
which the person was reconstructed, and the run's frames per second. Dice needs person masks,
which a TRC or Kinect reference does not carry; it is reported as not measured.

Alignment: in time, the reference's frames are matched to the recording's by time stamp plus an
offset, given or found by cross-correlating the pelvis's vertical motion (the lag with the
highest normalised correlation within +-`max_lag_s`). In space, with the camera's extrinsics
(a Pose2Sim calibration) the reference is moved into the camera frame exactly; without them a
rigid fit (rotation and translation, no scale: Kabsch) on the common joints moves it onto each
estimate, which leaves the shape and depth-scale errors but hides a constant offset.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.processing import RunStatus
from clinic_app.geometry import rotations
from clinic_app.services.references import Reference, load_reference  # noqa: F401 - re-export

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database

#: Depth ranges of the table (metres, reference pelvis): the paper's therapy zone and beside it.
DEPTH_RANGES = (("near (< 1.9 m)", 0.0, 1.9), ("zone (1.9-2.5 m)", 1.9, 2.5),
                ("far (> 2.5 m)", 2.5, 99.0))  # fmt: skip


def rigid_fit(source: np.ndarray, target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R, t) minimising |R source + t - target| over the finite point pairs (Kabsch)."""
    a, b = source.reshape(-1, 3), target.reshape(-1, 3)
    ok = np.isfinite(a).all(1) & np.isfinite(b).all(1)
    if ok.sum() < 3:
        raise InvalidInput("The reference and the recording share too few joints to align.")
    return rotations.rigid_fit(a[ok], b[ok])


def time_offset_s(est_t: np.ndarray, est_sig: np.ndarray, ref_t: np.ndarray,
                  ref_sig: np.ndarray, max_lag_s: float) -> float:
    """The shift (s) to add to reference times that best lines the two signals up.

    Signals are (F, k) (several channels, each correlated and the scores summed); a lag is
    considered only where at least two thirds of the reference overlaps the recording.
    """
    est_sig = np.asarray(est_sig, np.float64).reshape(len(est_t), -1)
    ref_sig = np.asarray(ref_sig, np.float64).reshape(len(ref_t), -1)
    dt = float(np.median(np.diff(ref_t))) if len(ref_t) > 1 else 1.0
    best, best_lag = -np.inf, 0.0
    for lag in np.arange(-max_lag_s, max_lag_s + dt / 2, dt):
        score, used = 0.0, 0
        for c in range(ref_sig.shape[1]):
            e = np.interp(ref_t + lag, est_t, est_sig[:, c], left=np.nan, right=np.nan)
            ok = np.isfinite(e) & np.isfinite(ref_sig[:, c])
            if ok.sum() < max(10, 2 * len(ref_t) // 3):
                continue
            x, y = e[ok] - e[ok].mean(), ref_sig[ok, c] - ref_sig[ok, c].mean()
            score += float((x * y).sum() / (np.sqrt((x**2).sum() * (y**2).sum()) + 1e-12))
            used += 1
        if used == ref_sig.shape[1] and score > best:
            best, best_lag = score, float(lag)
    return best_lag


def motion_signal(common: np.ndarray, in_camera_frame: bool) -> np.ndarray:
    """(F, 15, 3) common joints -> (F, k) channels for time alignment: the frame-to-frame
    motion of pelvis, wrists and ankles, across the image (x, y) in the camera frame, or as
    speeds (any axes) where the reference has its own."""
    idx = [0, 7, 8, 13, 14]  # pelvis, wrists, ankles
    step = np.diff(common[:, idx], axis=0)
    sig = step[..., :2].reshape(len(step), -1) if in_camera_frame else np.linalg.norm(step, axis=-1)
    return np.concatenate([sig[:1], sig], axis=0)


@dataclass
class PlacementValidation:
    run_id: int
    placement: str
    track_id: int
    accuracy: Any  # metrics.accuracy.PlacementAccuracy
    by_range: dict[str, Any] = field(default_factory=dict)  # range -> ValidationResult or None
    found_share: float = 0.0
    fps: float | None = None
    depth_estimate_m: np.ndarray | None = None  # (F_ref,) pelvis z
    offset_s: float = 0.0


@dataclass
class ValidationReport:
    recording_id: int
    reference: str
    aligned_by: str
    reference_depth_m: np.ndarray
    times_s: np.ndarray
    placements: list[PlacementValidation]

    def as_dict(self) -> dict[str, Any]:
        def rng(r: Any) -> Any:
            return None if r is None else {"rmse_m": r.rmse_m, "frames": r.n_frames,
                                           "rmse_root_aligned_m": r.rmse_root_aligned_m,
                                           "depth_bias_m": r.depth_bias_m}  # fmt: skip

        return {
            "recording_id": self.recording_id, "reference": self.reference,
            "aligned_by": self.aligned_by, "dice": "not measured (the reference has no masks)",
            "placements": [
                p.accuracy.as_dict() | {
                    "run_id": p.run_id, "track_id": p.track_id, "found_share": p.found_share,
                    "fps": p.fps, "time_offset_s": p.offset_s,
                    "by_depth_range": {k: rng(v) for k, v in p.by_range.items()},
                } for p in self.placements
            ],
        }  # fmt: skip


def _sampled(series: Any, times: np.ndarray) -> np.ndarray:
    """The series' joints at the reference times (nearest frame; NaN where absent)."""
    out = np.full((len(times), series.joints_3d.shape[1], 3), np.nan)
    if not len(series):
        return out
    frame = np.rint(times * series.fps).astype(int)
    index = {int(f): k for k, f in enumerate(series.frames)}
    for i, f in enumerate(frame):
        k = index.get(int(f))
        if k is not None and series.valid[k]:
            out[i] = series.joints_3d[k]
    return out


def _evaluate(series: Any, ref: Reference, offset_s: float | None, max_lag_s: float,
              placement: str) -> tuple[Any, np.ndarray, float]:
    from clinic_app.geometry.conventions import to_common
    from clinic_app.metrics.accuracy import placement_accuracy

    if offset_s is None:
        est_c = to_common(series.joints_3d.astype(np.float64), series.convention)
        est_c[~series.valid] = np.nan
        est_sig = motion_signal(est_c, ref.in_camera_frame)
        ref_sig = motion_signal(to_common(ref.joints_m, ref.convention), ref.in_camera_frame)
        offset_s = time_offset_s(series.frames / series.fps, est_sig, ref.times_s, ref_sig,
                                 max_lag_s)
    est = _sampled(series, ref.times_s + offset_s)
    truth = ref.joints_m
    if not ref.in_camera_frame:
        r, t = rigid_fit(to_common(truth, ref.convention), to_common(est, series.convention))
        truth = truth @ r.T + t
    return placement_accuracy(placement, est, series.convention, truth, ref.convention), est, \
        offset_s


def validate_recording(db: Database, recording_id: int, ref: Reference, *,
                       offset_s: float | None = None, max_lag_s: float = 2.0) -> ValidationReport:
    """The report for the newest finished run of each placement of `recording_id`."""
    from clinic_app.geometry.conventions import to_common
    from clinic_app.metrics.accuracy import placement_accuracy
    from clinic_app.persistence.repositories import RunRepository, SkeletonRepository

    runs = [run for run in RunRepository(db).runs_for_recording(recording_id)
            if run.status is RunStatus.DONE]  # fmt: skip
    newest: dict[str, Any] = {}
    for run in runs:
        newest[run.placement.value] = run
    if not newest:
        raise InvalidInput("Recording {recording_id} has no finished run to validate; process "
                           "it first.", recording_id=recording_id)
    skeletons = SkeletonRepository(db)
    out: list[PlacementValidation] = []
    for name, run in newest.items():
        best: tuple[Any, ...] | None = None
        for series in skeletons.load_run_series(run.id):
            if not series.valid.any():
                continue
            acc, est, off = _evaluate(series, ref, offset_s, max_lag_s, name)
            if acc.result.n_frames == 0:
                continue
            if best is None or acc.rmse_m < best[0].rmse_m:
                best = (acc, est, off, series)
        if best is None:
            continue
        acc, est, off, series = best
        truth = ref.joints_m
        if not ref.in_camera_frame:
            r, t = rigid_fit(to_common(truth, ref.convention), to_common(est, series.convention))
            truth = truth @ r.T + t
        by_range = {}
        for label, lo, hi in DEPTH_RANGES:
            part = placement_accuracy(name, est, series.convention, truth, ref.convention,
                                      depth_range_m=(lo, hi))  # fmt: skip
            by_range[label] = part.result if part.result.n_frames else None
        found = np.isfinite(est).all(axis=(1, 2))
        out.append(PlacementValidation(
            run.id, name, series.track_id, acc, by_range, float(found.mean()), run.fps_measured,
            to_common(est, series.convention)[:, 0, 2], off,
        ))  # fmt: skip
    if not out:
        raise InvalidInput("No person of the recording overlaps the reference in time; give the "
                           "time offset (--offset) or check that they show the same take.")
    ref_depth = to_common(ref.joints_m, ref.convention)[:, 0, 2]
    return ValidationReport(
        recording_id, ref.source,
        "camera extrinsics" if ref.in_camera_frame else "rigid fit per placement",
        ref_depth if ref.in_camera_frame else np.full(len(ref_depth), np.nan),
        ref.times_s, out,
    )  # fmt: skip
