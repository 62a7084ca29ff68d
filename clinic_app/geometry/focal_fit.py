"""Fitting the CRMH-p focal model f = slope * height + intercept with RANSAC (paper, sec. II-B).

Samples come from frames where a person of known height stands at a known depth Z; eq. 2 solved
for f gives f_i = Z_i s_i alpha_i / mu (geometry.placement.focal_from_known_depth). A depth
error dZ moves f by the same relative amount, and perspective makes dZ = -Z^2 / (h f) dy
(eq. 3), so a sample's uncertainty grows as sigma_i ~ Z_i^2. The paper's weighted loss (eq. 4)

    L = sum_i w_i (f_i - f^_i)^2 / sum_i w_i,     w_i = 1 / sigma_i^2 = 1 / Z_i^4 (up to a factor)

judges the consensus; "plain" uses w_i = 1 (the paper's Table 1 shows it picking worse lines).

The RANSAC here: every pair of samples with distinct heights (all pairs when there are at most
`iterations` of them, else a seeded random draw) proposes a line; a sample is an inlier when its
standardised residual |r_i| sqrt(w_i / mean w) is below the threshold; the proposal with the
most inliers wins, ties going to the lowest loss over its inliers; the winner is refitted by
weighted least squares on its inliers. Deterministic for a given seed.
"""

from __future__ import annotations

import datetime as dt
import itertools
from dataclasses import dataclass
from typing import Literal

import numpy as np

from clinic_app.domain.errors import FittingError
from clinic_app.domain.focal import FocalModel

LossName = Literal["weighted", "plain"]


@dataclass(frozen=True)
class FocalFit:
    """A fitted focal line and what it was fitted on (arrays in sample order)."""

    slope: float
    intercept: float
    r2: float
    inliers: np.ndarray  # (n,) bool
    residuals: np.ndarray  # (n,) px, f_i - f^_i
    loss: float  # eq. 4 over the inliers, px^2
    n_samples: int
    loss_name: str
    threshold_px: float = float("nan")
    weights: np.ndarray | None = None  # (n,) normalised to mean 1

    @property
    def n_inliers(self) -> int:
        return int(np.count_nonzero(self.inliers))

    def focal_px(self, height_m: np.ndarray | float) -> np.ndarray:
        return self.slope * np.asarray(height_m, dtype=np.float64) + self.intercept

    def to_focal_model(self, name: str, camera_id: int | None = None) -> FocalModel:
        return FocalModel(
            id=None,
            name=name,
            slope=self.slope,
            intercept=self.intercept,
            r2=self.r2,
            sample_count=self.n_samples,
            fit_method=f"ransac-{self.loss_name}",
            camera_id=camera_id,
            fitted_at=dt.datetime.now(dt.UTC),
        )


def depth_weights(depths_m: np.ndarray) -> np.ndarray:
    """w_i = 1 / sigma_i^2 with sigma_i ~ Z_i^2 (eq. 3), normalised to mean 1."""
    w = 1.0 / np.asarray(depths_m, dtype=np.float64) ** 4
    return w / w.mean()


def _validated(
    heights_m: np.ndarray, focal_px: np.ndarray, depths_m: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    h, f, z = (np.asarray(a, dtype=np.float64).reshape(-1) for a in (heights_m, focal_px, depths_m))
    if not (h.shape == f.shape == z.shape):
        raise FittingError(
            "The focal model needs one height, one focal length and one depth per sample; got "
            "{size}, {size2} and {size3}.", size=h.size, size2=f.size, size3=z.size
        )
    for name, arr in (("height", h), ("focal length", f), ("depth", z)):
        if not np.isfinite(arr).all():
            raise FittingError(
                "A calibration sample has no {name} (NaN); remove it and fit again.", name=name
            )
        if (arr <= 0).any():
            raise FittingError(
                "Every calibration sample needs a positive {name}; sample {np} has {arr:g}.",
                name=name, np=int(np.flatnonzero(arr <= 0)[0]) + 1, arr=arr[arr <= 0][0]
            )
    if np.unique(h).size < 2:
        raise FittingError(
            "The focal model needs people of at least two different heights; "
            "add calibration frames of a second person."
        )
    return h, f, z


def _wls(h: np.ndarray, f: np.ndarray, w: np.ndarray) -> tuple[float, float]:
    sw = w.sum()
    hm, fm = (w * h).sum() / sw, (w * f).sum() / sw
    var = (w * (h - hm) ** 2).sum()
    slope = (w * (h - hm) * (f - fm)).sum() / var
    return float(slope), float(fm - slope * hm)


def _r2(h: np.ndarray, f: np.ndarray, w: np.ndarray, slope: float, intercept: float) -> float:
    fm = (w * f).sum() / w.sum()
    ss_tot = (w * (f - fm) ** 2).sum()
    ss_res = (w * (f - slope * h - intercept) ** 2).sum()
    return float(1.0 - ss_res / ss_tot) if ss_tot > 0 else 1.0


def fit_focal_line(
    heights_m: np.ndarray,
    focal_px: np.ndarray,
    depths_m: np.ndarray,
    *,
    loss: LossName = "weighted",
    threshold_px: float | None = None,
    iterations: int = 500,
    seed: int = 0,
) -> FocalFit:
    """RANSAC line through (height m, f px) samples measured at depths Z m.

    threshold_px: inlier bound on the standardised residual, px. Default: 2.5 robust sigmas of
    the least-median-of-squares proposal (Rousseeuw's scale), at least 1e-6 of the median f.
    """
    if loss not in ("weighted", "plain"):
        raise FittingError("Unknown RANSAC loss '{loss}'; use 'weighted' or 'plain'.", loss=loss)
    h, f, z = _validated(heights_m, focal_px, depths_m)
    n = h.size
    w = depth_weights(z) if loss == "weighted" else np.ones(n)
    sqrt_w = np.sqrt(w)

    pairs = [(i, j) for i, j in itertools.combinations(range(n), 2) if h[i] != h[j]]
    if len(pairs) > iterations:
        rng = np.random.default_rng(seed)
        chosen = rng.choice(len(pairs), size=iterations, replace=False)
        pairs = [pairs[k] for k in np.sort(chosen)]
    pi = np.array([p[0] for p in pairs])
    pj = np.array([p[1] for p in pairs])
    slopes = (f[pj] - f[pi]) / (h[pj] - h[pi])
    intercepts = f[pi] - slopes * h[pi]
    std_res = np.abs(f[None, :] - (slopes[:, None] * h[None, :] + intercepts[:, None])) * sqrt_w

    if threshold_px is None:
        med = np.median(std_res**2, axis=1)
        best = int(np.argmin(med))
        scale = 1.4826 * (1.0 + 5.0 / max(n - 2, 1)) * np.sqrt(med[best])
        threshold = max(2.5 * scale, 1e-6 * float(np.median(f)))
    else:
        if not threshold_px > 0:
            raise FittingError(
                "The RANSAC threshold must be a positive number of pixels, not {threshold_px}.",
                threshold_px=threshold_px
            )
        threshold = float(threshold_px)

    inlier_sets = std_res <= threshold
    counts = inlier_sets.sum(1)
    losses = np.where(inlier_sets, std_res**2, 0.0).sum(1) / np.maximum(
        (inlier_sets * w[None, :]).sum(1), 1e-300
    )
    order = np.lexsort((losses, -counts))
    inliers = inlier_sets[order[0]].copy()
    if np.unique(h[inliers]).size < 2:  # cannot happen for a proposal's own pair; kept as a guard
        inliers[:] = True
    slope, intercept = _wls(h[inliers], f[inliers], w[inliers])
    # one refinement: samples within the threshold of the refitted line
    refined = np.abs(f - slope * h - intercept) * sqrt_w <= threshold
    if refined.sum() >= inliers.sum() and np.unique(h[refined]).size >= 2:
        inliers = refined
        slope, intercept = _wls(h[inliers], f[inliers], w[inliers])
    residuals = f - (slope * h + intercept)
    final_loss = float((w[inliers] * residuals[inliers] ** 2).sum() / w[inliers].sum())
    return FocalFit(
        slope=slope,
        intercept=intercept,
        r2=_r2(h[inliers], f[inliers], w[inliers], slope, intercept),
        inliers=inliers,
        residuals=residuals,
        loss=final_loss,
        n_samples=n,
        loss_name=loss,
        threshold_px=threshold,
        weights=w,
    )


def height_for_focal(model: FocalModel, focal_px: np.ndarray | float) -> np.ndarray:
    """The height (m) a focal model gives a focal length: the inverse of f(height)."""
    return (np.asarray(focal_px, dtype=np.float64) - model.intercept) / model.slope


def focal_model_from_intrinsics(
    focal_px_camera: float,
    body_stature_m: float,
    *,
    name: str,
    camera_id: int | None = None,
    mu: float = 2.0,
) -> FocalModel:
    """The CRMH-p focal model a calibrated camera implies for a backend's body (no samples needed).

    A weak-perspective camera (s, x, y) fitted to a body of stature H_body (the backend's
    root-relative body, adult-sized whatever the person's size) spans s * alpha / 2 px per metre
    of that body. The person's real height h at real depth Z spans f_cam * h / Z px in a
    pinhole camera of focal length f_cam (px), so

        s * alpha / 2 = f_cam * h / (H_body * Z).

    Eq. 2, d = mu f / (s alpha), then gives d = (mu / 2) f H_body Z / (f_cam h), which is Z
    exactly when

        f(h) = (2 / mu) * (f_cam / H_body) * h        (slope f_cam / H_body for mu = 2, intercept 0).

    focal_px_camera: the camera's focal length in px of the frames that are placed (the mean of
    fx and fy for square-ish pixels); body_stature_m: H_body, metres, measured with the same
    stature definition (geometry.stature) as the recorded heights. fit_method is "intrinsics";
    r2 and sample_count are None (nothing was fitted).
    """
    f_cam, h_body = float(focal_px_camera), float(body_stature_m)
    if not (np.isfinite(f_cam) and f_cam > 0):
        raise FittingError(
            "The camera's focal length must be a positive number of pixels, not "
            "{focal_px_camera}.", focal_px_camera=focal_px_camera
        )
    if not (np.isfinite(h_body) and 0.3 < h_body < 3.0):
        raise FittingError(
            "The body stature of the pose model must be a plausible height in metres, not "
            "{body_stature_m}.", body_stature_m=body_stature_m
        )
    if not (np.isfinite(mu) and mu > 0):
        raise FittingError("mu must be a positive number, not {mu}.", mu=mu)
    return FocalModel(
        id=None,
        name=name,
        slope=(2.0 / float(mu)) * f_cam / h_body,
        intercept=0.0,
        r2=None,
        sample_count=None,
        fit_method="intrinsics",
        camera_id=camera_id,
        fitted_at=dt.datetime.now(dt.UTC),
    )
