"""Imitation (DTW with the best lag) on series with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.metrics.dtw import dtw_distance
from clinic_app.metrics.imitation import arm_features, imitation, segment_imitation
from clinic_app.metrics.joints import joint_index
from tests.metrics.motions import abduction_direction, set_arm, standing

FPS = 30.0
IDX = joint_index("blazepose33")


def _gestures(n: int, seed: int) -> np.ndarray:
    """A non-periodic arm-angle pattern (n, 4) degrees: smoothed random walk."""
    rng = np.random.default_rng(seed)
    steps = rng.normal(0, 1, (n, 4))
    kernel = np.hanning(31)
    walk = np.stack([np.convolve(np.cumsum(steps[:, k]), kernel / kernel.sum(), "same")
                     for k in range(4)], axis=1)
    return 60 + 8 * walk


def test_dtw_of_identical_series_is_zero_and_grows_with_difference() -> None:
    a = _gestures(200, 1)
    assert dtw_distance(a, a, band=10) == 0.0
    still = np.full((50, 4), 30.0)
    assert dtw_distance(still, still + 5.0, band=10) == pytest.approx(10.0)  # |(5, 5, 5, 5)|
    assert 0 < dtw_distance(a, a + 5.0, band=10) <= 10.0
    # a time-warped copy is closer under DTW than point by point
    t = np.linspace(0, 1, 200)
    warped = np.stack([np.interp(t ** 1.2, t, a[:, k]) for k in range(4)], axis=1)
    assert dtw_distance(a, warped, band=20) < np.mean(np.linalg.norm(a - warped, axis=1))


def test_identical_segment_has_distance_zero_and_lag_zero() -> None:
    a = _gestures(300, 2)
    seg = segment_imitation(a, a, fs=10.0)
    assert seg.distance_deg == 0.0 and seg.lag_s == 0.0 and not seg.mirrored


@pytest.mark.parametrize("lag_frames", [12, 27, -9])
def test_lagged_copy_recovers_its_lag(lag_frames: int) -> None:
    n = 60 * 30
    therapist = _gestures(n + 200, 3)
    child = np.roll(therapist, lag_frames, axis=0)[100: 100 + n]  # child(t) = therapist(t - lag)
    therapist = therapist[100: 100 + n]
    frames = np.arange(n)
    result = imitation(child, frames, therapist, frames, FPS)
    assert len(result.segments) == 2  # two 30 s segments
    assert result.lag_s == pytest.approx(lag_frames / FPS, abs=1 / 10.0 + 1e-9)
    assert result.distance_deg < 1.0


def test_mirrored_imitation_is_recognised() -> None:
    a = _gestures(300, 4)
    mirrored = a[:, [2, 3, 0, 1]]
    seg = segment_imitation(mirrored, a, fs=10.0)
    assert seg.mirrored and seg.distance_deg == 0.0


def test_unrelated_movement_is_far_and_no_overlap_gives_nan() -> None:
    n = 900
    a, b = _gestures(n, 5), _gestures(n, 6)
    frames = np.arange(n)
    far = imitation(a, frames, b, frames, FPS)
    near = imitation(a, frames, a + np.random.default_rng(0).normal(0, 1, a.shape), frames, FPS)
    assert far.distance_deg > 5 * near.distance_deg
    apart = imitation(a, frames, b, frames + n, FPS)
    assert np.isnan(apart.distance_deg) and apart.segments == ()


def test_arm_features_from_joints() -> None:
    n = 10
    j = standing(n)
    set_arm(j, "left", abduction_direction("left", np.full(n, 90.0)), elbow_flex_deg=45.0)
    f = arm_features(j, IDX)
    np.testing.assert_allclose(f[0], [90.0, 45.0, 0.0, 0.0], atol=1e-6)
