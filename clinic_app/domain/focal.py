"""The focal model of CRMH-p: f(height) = slope * height_m + intercept (pixels)."""

from __future__ import annotations

import datetime as dt
from dataclasses import dataclass

#: The paper's fitted model (Table 1, weighted sum of squares, R^2 0.9959).
PAPER_SLOPE = 164.47
PAPER_INTERCEPT = 135.23
PAPER_R2 = 0.9959


@dataclass(frozen=True)
class FocalModel:
    id: int | None
    name: str
    slope: float
    intercept: float
    r2: float | None = None
    sample_count: int | None = None
    fit_method: str = "ransac-weighted"
    camera_id: int | None = None
    fitted_at: dt.datetime | None = None
    active: bool = False

    def focal_px(self, height_m: float) -> float:
        """The personalised focal length for a person of `height_m` metres."""
        return self.slope * height_m + self.intercept


PAPER_FOCAL_MODEL = FocalModel(
    id=None,
    name="Santos et al. (paper)",
    slope=PAPER_SLOPE,
    intercept=PAPER_INTERCEPT,
    r2=PAPER_R2,
    sample_count=6,
    fit_method="ransac-weighted",
    active=True,
)
