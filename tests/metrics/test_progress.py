"""Trend lines across sessions: known slopes, the OLS standard error, poor sessions kept apart."""

from __future__ import annotations

import datetime as dt

import numpy as np
import pytest

from clinic_app.metrics.progress import DAYS_PER_MONTH, ProgressPoint, fit_trend, measure_progress

START = dt.date(2026, 1, 5)


def _pts(values, months, poor=()):
    return [ProgressPoint(i + 1, START + dt.timedelta(days=round(m * DAYS_PER_MONTH)), v,
                          poor_quality=i in poor)
            for i, (v, m) in enumerate(zip(values, months, strict=True))]


def test_exact_line_gives_its_slope_and_zero_error() -> None:
    days = [0, 30, 61, 91, 152]
    months = [d / DAYS_PER_MONTH for d in days]
    trend = fit_trend(_pts([40 + 2.5 * m for m in months], months))
    assert trend is not None
    assert trend.slope_per_month == pytest.approx(2.5, abs=1e-9)
    assert trend.intercept == pytest.approx(40.0, abs=1e-9)
    assert trend.slope_se == pytest.approx(0.0, abs=1e-9)
    assert trend.r2 == pytest.approx(1.0)


def test_noisy_line_matches_scipy_linregress_and_its_interval() -> None:
    from scipy import stats

    rng = np.random.default_rng(3)
    months = np.arange(12) * 0.75
    values = 60 - 1.2 * months + rng.normal(0, 2.0, months.size)
    pts = _pts(values, months)
    trend = fit_trend(pts)
    t = np.array([(p.day - START).days / DAYS_PER_MONTH for p in pts])
    ref = stats.linregress(t, values)
    assert trend.slope_per_month == pytest.approx(ref.slope)
    assert trend.slope_se == pytest.approx(ref.stderr)
    half = stats.t.ppf(0.975, months.size - 2) * ref.stderr
    assert (trend.ci_low, trend.ci_high) == pytest.approx((ref.slope - half, ref.slope + half))
    assert trend.significant  # -1.2/month over 8 months with noise 2
    # the band of the fitted mean is narrowest at the mean month and matches the OLS formula
    s = np.sqrt(np.sum((values - (ref.intercept + ref.slope * t)) ** 2) / (t.size - 2))
    mid = START + dt.timedelta(days=round(t.mean() * DAYS_PER_MONTH))
    expected = stats.t.ppf(0.975, t.size - 2) * s / np.sqrt(t.size)
    assert trend.band_half_width(mid) == pytest.approx(expected, rel=1e-3)
    assert trend.band_half_width(pts[-1].day) > trend.band_half_width(mid)


def test_poor_sessions_are_kept_as_points_but_not_fitted() -> None:
    months = [0, 1, 2, 3]
    values = [10.0, 11.0, 500.0, 13.0]
    progress = measure_progress("child.x", _pts(values, months, poor={2}))
    assert len(progress.points) == 4 and progress.points[2].poor_quality
    assert progress.trend.n == 3
    assert progress.trend.slope_per_month == pytest.approx(1.0, abs=0.02)


def test_too_few_sessions() -> None:
    assert fit_trend(_pts([1.0], [0])) is None
    assert fit_trend(_pts([1.0, float("nan"), 2.0], [0, 1, 1], poor={2})) is None
    two = fit_trend(_pts([1.0, 2.0], [0, 1]))
    assert two.n == 2 and np.isnan(two.slope_se) and not two.significant
