"""Correcting the height (y) coordinate for the camera's tilt (the paper's alignment step).

A camera pitched down by a small angle theta sees a level floor as a plane whose y (camera
frame, down) changes linearly with depth: y_floor ~ y0 + tan(theta) z. The paper "estimated a
linear model to correct the Kinect camera angle along the y-axis" so that the heights of the
skeletons agree with the reference before comparing. Here the correction is

    y' = y - (a z + b)          (metres; a = dy/dz, b = offset)

fitted either against reference joints (y_est - y_ref = a z + b, least squares over every valid
joint of every frame) or from points known to lie at one height above a level floor (feet of a
standing person: y = a z + b + const).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clinic_app.domain.errors import FittingError


@dataclass(frozen=True)
class TiltCorrection:
    """y' = y - (slope * z + offset_m); slope is dimensionless (tan of the pitch)."""

    slope: float
    offset_m: float
    n_points: int = 0
    rms_m: float = float("nan")  # residual after the fit

    @property
    def pitch_deg(self) -> float:
        return float(np.degrees(np.arctan(self.slope)))

    def apply(self, points_m: np.ndarray) -> np.ndarray:
        """(..., 3) camera-frame points -> the same with y corrected (a copy)."""
        p = np.array(points_m, dtype=np.float64, copy=True)
        p[..., 1] -= self.slope * p[..., 2] + self.offset_m
        return p


IDENTITY_TILT = TiltCorrection(0.0, 0.0)


def _line_fit(z: np.ndarray, dy: np.ndarray, what: str) -> TiltCorrection:
    ok = np.isfinite(z) & np.isfinite(dy)
    z, dy = z[ok], dy[ok]
    if z.size < 2 or np.ptp(z) < 0.05:
        raise FittingError(
            "The tilt correction needs {what} spread over at least 5 cm of depth; use frames "
            "where the person walks towards or away from the camera.", what=what
        )
    A = np.stack([z, np.ones_like(z)], -1)
    (slope, offset), *_ = np.linalg.lstsq(A, dy, rcond=None)
    rms = float(np.sqrt(np.mean((dy - A @ [slope, offset]) ** 2)))
    return TiltCorrection(float(slope), float(offset), int(z.size), rms)


def fit_tilt_correction(estimated_m: np.ndarray, reference_m: np.ndarray) -> TiltCorrection:
    """Fit y_est - y_ref = a z_est + b over corresponding joints, (..., 3) each (NaN ignored)."""
    est = np.asarray(estimated_m, dtype=np.float64).reshape(-1, 3)
    ref = np.asarray(reference_m, dtype=np.float64).reshape(-1, 3)
    if est.shape != ref.shape:
        raise FittingError(
            "The tilt correction needs the same joints in the estimate and the reference."
        )
    return _line_fit(est[:, 2], est[:, 1] - ref[:, 1], "joints")


def fit_tilt_from_floor_points(
    points_m: np.ndarray, height_above_floor_m: float = 0.0
) -> TiltCorrection:
    """Fit from points at one known height above a level floor (e.g. the ankles of a standing person).

    After correction those points have y = -height_above_floor_m (y is down, floor at y = 0).
    """
    p = np.asarray(points_m, dtype=np.float64).reshape(-1, 3)
    fit = _line_fit(p[:, 2], p[:, 1], "floor points")
    return TiltCorrection(fit.slope, fit.offset_m - height_above_floor_m, fit.n_points, fit.rms_m)
