"""The focal model's RANSAC fit: the paper's tables, outliers, determinism, refusals."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clinic_app.domain.errors import FittingError, InvalidInput
from clinic_app.domain.focal import PAPER_FOCAL_MODEL
from clinic_app.geometry.focal_fit import fit_focal_line, height_for_focal

TABLE_2 = {1.41: 367.13, 1.62: 401.67, 1.75: 423.05}
TABLE_5_CHILDREN = (282.45, 290.21, 274.68, 309.62)
TABLE_5_THERAPISTS = (414.83, 411.54, 398.38, 403.32)


def test_paper_model_gives_table_2() -> None:
    for height, focal in TABLE_2.items():
        assert PAPER_FOCAL_MODEL.focal_px(height) == pytest.approx(focal, abs=0.005)


def test_fit_on_the_papers_samples_recovers_the_papers_model() -> None:
    """Table 5's focal lengths read back as heights and refitted give the paper's line again."""
    focals = np.array(TABLE_5_CHILDREN + TABLE_5_THERAPISTS + tuple(TABLE_2.values()))
    heights = height_for_focal(PAPER_FOCAL_MODEL, focals)
    # children of 2-3 years are 0.8-1.1 m; the therapists are adults
    assert (0.8 < heights[:4]).all() and (heights[:4] < 1.1).all()
    assert (1.55 < heights[4:8]).all() and (heights[4:8] < 1.75).all()
    depths = np.array([2.2] * 4 + [2.2, 2.2, 2.5, 3.1] + [2.2] * 3)
    fit = fit_focal_line(heights, focals, depths)
    assert fit.slope == pytest.approx(164.47, abs=1e-6)
    assert fit.intercept == pytest.approx(135.23, abs=1e-6)
    assert fit.r2 == pytest.approx(1.0)
    np.testing.assert_allclose(fit.focal_px(list(TABLE_2)), list(TABLE_2.values()), atol=0.005)
    model = fit.to_focal_model("refit", camera_id=7)
    assert model.camera_id == 7 and model.fit_method == "ransac-weighted"
    assert model.focal_px(1.62) == pytest.approx(401.67, abs=0.005)


@settings(max_examples=40, deadline=None)
@given(
    slope=st.floats(50, 400),
    intercept=st.floats(-100, 300),
    n_outliers=st.integers(0, 4),
    seed=st.integers(0, 2**16),
)
def test_known_line_recovered_under_injected_outliers(
    slope: float, intercept: float, n_outliers: int, seed: int
) -> None:
    rng = np.random.default_rng(seed)
    n = 14
    heights = rng.uniform(0.8, 1.9, n)
    depths = rng.uniform(1.3, 3.1, n)
    focal = slope * heights + intercept + 300  # keep f positive
    noise = rng.normal(scale=0.5, size=n) * (depths / 2.2) ** 2
    observed = focal + noise
    bad = rng.choice(n, size=n_outliers, replace=False)
    observed[bad] += rng.choice([-1, 1], n_outliers) * rng.uniform(60, 150, n_outliers)
    for loss in ("weighted", "plain"):
        fit = fit_focal_line(heights, observed, depths, loss=loss, seed=seed)
        assert not fit.inliers[bad].any()
        assert fit.slope == pytest.approx(slope, abs=8.0)
        assert fit.intercept == pytest.approx(intercept + 300, abs=12.0)


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), data_seed=st.integers(0, 2**16))
def test_seeded_sampling_is_deterministic(seed: int, data_seed: int) -> None:
    rng = np.random.default_rng(data_seed)
    h = rng.uniform(0.8, 1.9, 60)
    z = rng.uniform(1.3, 3.1, 60)
    f = 160 * h + 140 + rng.normal(scale=3.0, size=60) * z**2
    a = fit_focal_line(h, f, z, iterations=50, seed=seed)
    b = fit_focal_line(h, f, z, iterations=50, seed=seed)
    assert (a.slope, a.intercept, a.r2) == (b.slope, b.intercept, b.r2)
    np.testing.assert_array_equal(a.inliers, b.inliers)


def test_weighted_loss_trusts_near_samples_over_far_noisy_ones() -> None:
    """Samples far from the camera are noisier (sigma ~ Z^2): the weighted fit discounts them."""
    errors = {"weighted": [], "plain": []}
    for seed in range(30):
        rng = np.random.default_rng(seed)
        h = np.repeat([1.55, 1.62, 1.68, 1.75, 1.80, 1.85], 2)
        z = np.tile([2.0, 3.5], 6)
        f = 164.47 * h + 135.23 + rng.normal(size=12) * 1.0 * (z / 2.0) ** 2 * 3
        for loss in errors:
            fit = fit_focal_line(h, f, z, loss=loss, threshold_px=1e6)  # no outliers: pure WLS
            errors[loss].append(abs(fit.focal_px(1.0) - PAPER_FOCAL_MODEL.focal_px(1.0)))
    assert np.mean(errors["weighted"]) < np.mean(errors["plain"])


@pytest.mark.parametrize(
    ("heights", "focals", "depths", "needle"),
    [
        ([1.6, 1.6, 1.6], [400, 401, 399], [2.2, 2.2, 2.5], "two different heights"),
        ([1.6, -1.7], [400, 410], [2.2, 2.2], "positive height"),
        ([1.6, 1.7], [400, 410], [2.2, 0.0], "positive depth"),
        ([1.6, 1.7], [400, np.nan], [2.2, 2.2], "no focal length"),
        ([1.6, 1.7, 1.8], [400, 410], [2.2, 2.2, 2.2], "one height, one focal length"),
    ],
)
def test_bad_samples_are_refused(heights, focals, depths, needle: str) -> None:
    with pytest.raises(FittingError, match=needle) as info:
        fit_focal_line(np.array(heights), np.array(focals), np.array(depths))
    assert isinstance(info.value, InvalidInput)
