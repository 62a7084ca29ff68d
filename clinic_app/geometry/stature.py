"""A body's stature from its 3D joints, robust to sitting and crouching.

A head-to-foot distance reads short for a seated or crouching child. Bone lengths do not change
with posture, so the stature is taken from the chain ankle-knee-hip (mean of both legs), hip
centre to shoulder centre, and shoulder centre to head centre, times a ratio that belongs to the
joint convention (joints sit at different places in the body in each convention: the ankle joint
is above the sole, the head joint below the crown). The default ratio, 1.115, comes from
anthropometric segment lengths (Drillis & Contini: leg 0.491 H, hip-to-shoulder 0.288 H,
shoulder-to-ear 0.118 H); fit a convention's own ratio with `fit_stature_ratio` on bodies of
known height.
"""

from __future__ import annotations

import warnings

import numpy as np

from clinic_app.domain.errors import FittingError
from clinic_app.geometry.conventions import (
    COMMON_JOINTS,
    JointConvention,
    get_convention,
    to_common,
)

_I = {name: i for i, name in enumerate(COMMON_JOINTS)}


def _dist(common: np.ndarray, a: str, b: str) -> np.ndarray:
    return np.linalg.norm(common[..., _I[a], :] - common[..., _I[b], :], axis=-1)


def bone_chain_length_m(joints_3d: np.ndarray, convention: str | JointConvention) -> np.ndarray:
    """(..., J, 3) -> (...) metres: mean leg + pelvis-to-neck + neck-to-head (posture-free).

    A leg with a missing joint is left out of the mean; NaN where nothing is left.
    """
    common = to_common(np.asarray(joints_3d, dtype=np.float64), convention)
    legs = np.stack(
        [
            _dist(common, f"{side}_hip", f"{side}_knee")
            + _dist(common, f"{side}_knee", f"{side}_ankle")
            for side in ("left", "right")
        ],
        axis=-1,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN rows give NaN, as meant
        leg = np.nanmean(legs, axis=-1)
    return leg + _dist(common, "pelvis", "neck") + _dist(common, "neck", "head")


def estimate_stature_m(
    joints_3d: np.ndarray, convention: str | JointConvention, *, ratio: float | None = None
) -> np.ndarray:
    """(..., J, 3) joints (any posture) -> (...) stature in metres (NaN where joints are missing)."""
    conv = get_convention(convention)
    r = conv.stature_ratio if ratio is None else ratio
    return bone_chain_length_m(joints_3d, conv) * r


def fit_stature_ratio(
    joints_3d: np.ndarray, heights_m: np.ndarray | float, convention: str | JointConvention
) -> float:
    """The convention's stature / bone-chain ratio from bodies of known height (median, robust).

    joints_3d (N, J, 3) metres, heights_m (N,) or one height for all.
    """
    chain = bone_chain_length_m(joints_3d, convention).reshape(-1)
    heights = np.broadcast_to(np.asarray(heights_m, dtype=np.float64), chain.shape)
    ok = np.isfinite(chain) & (chain > 0) & np.isfinite(heights) & (heights > 0)
    if not ok.any():
        raise FittingError(
            "The stature ratio cannot be fitted: no frame has both legs, hips, shoulders and head."
        )
    return float(np.median(heights[ok] / chain[ok]))
