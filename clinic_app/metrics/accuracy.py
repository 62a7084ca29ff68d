"""One placement's 3D accuracy against a reference: the figures `bench accuracy` and
`validate` print (metres, camera frame).

Absolute RMSE is the paper's eq. 5 per frame averaged over frames; root-aligned subtracts each
skeleton's pelvis first (the body's shape alone); depth bias is the mean z error (positive: the
estimate is too far). Joints are compared like with like (geometry.correspondence).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from clinic_app.geometry.conventions import JointConvention
from clinic_app.geometry.correspondence import like_with_like
from clinic_app.metrics.validation import ValidationResult, compare_skeletons


@dataclass(frozen=True)
class PlacementAccuracy:
    """The figures of one placement; per_joint_m: RMSE over frames of each compared joint."""

    placement: str
    result: ValidationResult
    per_joint_m: dict[str, float] = field(default_factory=dict)
    per_joint_depth_bias_m: dict[str, float] = field(default_factory=dict)

    @property
    def rmse_m(self) -> float:
        return self.result.rmse_m

    @property
    def rmse_root_aligned_m(self) -> float:
        return self.result.rmse_root_aligned_m

    @property
    def depth_bias_m(self) -> float:
        return self.result.depth_bias_m

    def as_dict(self) -> dict[str, object]:
        r = self.result
        return {
            "placement": self.placement,
            "rmse_m": r.rmse_m,
            "rmse_root_aligned_m": r.rmse_root_aligned_m,
            "depth_bias_m": r.depth_bias_m,
            "per_axis_rmse_m": list(r.per_axis_rmse_m),
            "frames": r.n_frames,
            "per_joint_m": self.per_joint_m,
            "per_joint_depth_bias_m": self.per_joint_depth_bias_m,
        }


def placement_accuracy(
    placement: str,
    estimate_m: np.ndarray,
    estimate_convention: str | JointConvention,
    reference_m: np.ndarray,
    reference_convention: str | JointConvention,
    *,
    depth_range_m: tuple[float, float] | None = None,
) -> PlacementAccuracy:
    """The accuracy of (F, Je, 3) placed joints against (F, Jr, 3) reference joints."""
    est, ref, names = like_with_like(
        estimate_m, estimate_convention, reference_m, reference_convention
    )
    result = compare_skeletons(est, "common", ref, "common", depth_range_m=depth_range_m)
    keep = result.frames_kept
    diff = est[keep] - ref[keep]
    with np.errstate(invalid="ignore"):
        sq = np.nanmean(np.sum(diff**2, axis=-1), axis=0) if keep.any() else np.full(15, np.nan)
        bias = np.nanmean(diff[..., 2], axis=0) if keep.any() else np.full(15, np.nan)
    return PlacementAccuracy(
        placement,
        result,
        {n: float(np.sqrt(v)) for n, v in zip(names, sq, strict=True)},
        {n: float(v) for n, v in zip(names, bias, strict=True)},
    )
