"""Temporal filtering on constructed series: jitter reduced, short gaps filled, long gaps kept."""

from __future__ import annotations

import json

import numpy as np
import pytest

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.skeleton import SkeletonSeries, TrackChunk
from clinic_app.pose.filtering import (
    FilterParams,
    StreamFilter,
    filter_series,
    gap_may_be_filled,
    one_euro,
)

J = 33


def _series(joints: np.ndarray, valid: np.ndarray, fps: float = 30.0,
            frames: np.ndarray | None = None) -> SkeletonSeries:
    n = joints.shape[0]
    frames = np.arange(n, dtype=np.int32) if frames is None else frames
    kp = joints[..., :2] * 100.0 + 300.0
    boxes = np.tile(np.array([100, 100, 300, 500], np.float32), (n, 1))
    conf = np.full((n, J), 0.9, np.float32)
    joints = joints.copy()
    joints[~valid] = np.nan
    return SkeletonSeries(
        run_id=1, track_id=0, role="child", convention="blazepose33", frames=frames,
        joints_3d=joints.astype(np.float32), keypoints_2d=kp.astype(np.float32),
        confidences=conf, boxes=boxes, valid=valid.copy(), fps=fps,
    )


def test_one_euro_reduces_jitter_of_a_still_person() -> None:
    rng = np.random.default_rng(0)
    n = 300
    truth = np.tile(np.linspace(-0.5, 0.5, J)[None, :, None], (n, 1, 3)) + 2.0
    noisy = truth + rng.normal(0.0, 0.01, truth.shape)
    series = _series(noisy, np.ones(n, bool))
    out = filter_series(series)
    assert out.filtered and not series.filtered
    raw_err = np.sqrt(np.mean((noisy[30:] - truth[30:]) ** 2))
    filt_err = np.sqrt(np.mean((out.joints_3d[30:] - truth[30:]) ** 2))
    assert filt_err < 0.5 * raw_err
    # The raw series is not modified.
    np.testing.assert_array_equal(series.joints_3d, noisy.astype(np.float32))


def test_one_euro_follows_a_fast_move_with_little_lag() -> None:
    t = np.arange(60) / 30.0
    x = np.where(t < 1.0, 0.0, 1.0)[:, None]  # a 1 m step
    y = one_euro(x, t, min_cutoff_hz=1.5, beta=0.5, d_cutoff_hz=1.0)
    y_slow = one_euro(x, t, min_cutoff_hz=1.5, beta=0.0, d_cutoff_hz=1.0)
    after = np.flatnonzero(t >= 1.0)[:5]
    assert np.all(y[after] > y_slow[after])  # speed raises the cut-off
    assert y[-1, 0] == pytest.approx(1.0, abs=0.02)


def test_short_gap_filled_long_gap_kept() -> None:
    n = 100
    line = np.linspace(0.0, 1.0, n)
    joints = np.repeat(line[:, None, None], J, axis=1).repeat(3, axis=2)
    valid = np.ones(n, bool)
    valid[20:25] = False  # 5 frames at 30 fps: filled (max_gap 0.5 s = 15 frames)
    valid[50:80] = False  # 30 frames: kept missing
    series = _series(joints, valid)
    # Without smoothing (a very high cut-off) the fill is the straight line between the ends.
    raw_like = FilterParams(min_cutoff_hz=1e6, beta=0.0, max_gap_s=0.5)
    out = filter_series(series, raw_like)
    expected = np.r_[np.arange(0, 50), np.arange(80, 100)]
    np.testing.assert_array_equal(out.frames, expected)
    assert out.valid.all() and out.filtered
    np.testing.assert_allclose(out.joints_3d[20:25, 0, 0], line[20:25], atol=1e-5)
    assert (out.confidences[20:25] == 0.9).all()
    smoothed = filter_series(series, FilterParams(max_gap_s=0.5))
    np.testing.assert_array_equal(smoothed.frames, expected)
    assert np.isfinite(smoothed.joints_3d).all()


def test_frames_never_listed_are_filled_too() -> None:
    n = 10
    joints = np.zeros((n, J, 3))
    frames = np.array([0, 1, 2, 3, 6, 7, 8, 9, 10, 11], np.int32)  # 4 and 5 never listed
    joints[:, :, 0] = frames[:, None]
    out = filter_series(_series(joints, np.ones(n, bool), frames=frames),
                        FilterParams(min_cutoff_hz=1e6, beta=0.0, max_gap_s=0.1))
    np.testing.assert_array_equal(out.frames, np.arange(12))
    np.testing.assert_allclose(out.joints_3d[4:6, 0, 0], [4.0, 5.0], atol=1e-5)


def test_filled_frames_keep_one_body_scale_each() -> None:
    import dataclasses

    n = 10
    frames = np.array([0, 1, 2, 3, 6, 7, 8, 9, 10, 11], np.int32)  # 4 and 5 filled
    scale = np.array([1.0] * 4 + [0.6] * 6, np.float32)  # the body scaled to the height
    series = dataclasses.replace(_series(np.zeros((n, J, 3)), np.ones(n, bool), frames=frames),
                                 body_scale=scale)
    out = filter_series(series, FilterParams(max_gap_s=0.1))
    assert len(out.body_scale) == len(out.frames) == 12
    np.testing.assert_allclose(out.body_scale[[3, 4, 5, 6]], [1.0, 1.0, 1.0, 0.6])


def _chunk(series: SkeletonSeries, lo: int, hi: int) -> TrackChunk:
    k = (series.frames >= lo) & (series.frames < hi)
    return TrackChunk(track_id=0, role="child", role_cue="suit", convention="blazepose33",
                      frames=series.frames[k], joints_3d=series.joints_3d[k],
                      keypoints_2d=series.keypoints_2d[k], confidences=series.confidences[k],
                      boxes=series.boxes[k], valid=series.valid[k])


def test_chunked_filtering_equals_whole_series_and_resumes_from_json() -> None:
    rng = np.random.default_rng(2)
    n = 240
    joints = np.cumsum(rng.normal(0, 0.01, (n, J, 3)), axis=0)
    valid = np.ones(n, bool)
    valid[30:36] = False
    valid[100:160] = False
    valid[200:203] = False
    series = _series(joints, valid)
    params = FilterParams()
    whole = StreamFilter(30.0, params).filter_track(_chunk(series, 0, n))
    # Cut where no fillable gap is open (as the processing service does), with a JSON hop.
    sf = StreamFilter(30.0, params)
    parts, lo = [], 0
    for hi in (20, 90, 130, 190, n):
        assert not gap_may_be_filled(sf.last_frame(0) if lo else None, lo, sf.max_gap_frames)
        part = sf.filter_track(_chunk(series, lo, hi))
        if part is not None:
            parts.append(part)
        state = json.loads(json.dumps(sf.get_state(), allow_nan=False))
        sf = StreamFilter(30.0, params)
        sf.set_state(state)
        lo = hi
    np.testing.assert_array_equal(np.concatenate([p.frames for p in parts]), whole.frames)
    np.testing.assert_array_equal(np.concatenate([p.joints_3d for p in parts]), whole.joints_3d)
    np.testing.assert_array_equal(np.concatenate([p.keypoints_2d for p in parts]),
                                  whole.keypoints_2d)


def test_open_gap_is_reported_until_too_long_to_fill() -> None:
    assert gap_may_be_filled(10, 11, 15) is False  # seen on the last frame
    assert gap_may_be_filled(10, 12, 15) is True
    assert gap_may_be_filled(10, 26, 15) is True
    assert gap_may_be_filled(10, 27, 15) is False  # 16 missing: never filled
    assert gap_may_be_filled(None, 5, 15) is False


def test_bad_parameters_are_refused() -> None:
    with pytest.raises(InvalidInput):
        FilterParams(min_cutoff_hz=0.0)
    with pytest.raises(InvalidInput):
        FilterParams(beta=-1.0)
