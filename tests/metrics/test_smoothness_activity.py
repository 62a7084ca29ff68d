"""Smoothness, activity, proximity and coverage on motions with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.metrics.activity import activity
from clinic_app.metrics.coverage import coverage
from clinic_app.metrics.joints import joint_index
from clinic_app.metrics.proximity import body_centre, distance_series, proximity
from clinic_app.metrics.signals import contiguous_runs, densify
from clinic_app.metrics.smoothness import log_dimensionless_jerk, path_smoothness, sparc
from tests.metrics.motions import min_jerk, standing

FS = 30.0
IDX = joint_index("blazepose33")


def _reach(n: int = 45, tremor_m: float = 0.0, tremor_hz: float = 5.0) -> np.ndarray:
    p = min_jerk(n, np.array([0.0, 0.0, 2.0]), np.array([0.35, -0.2, 1.8]))
    t = np.arange(n) / FS
    p[:, 1] += tremor_m * np.sin(2 * np.pi * tremor_hz * t)
    p[:, 0] += tremor_m * np.cos(2 * np.pi * tremor_hz * t * 1.1)
    return p


def test_minimum_jerk_reach_has_the_textbook_ldlj_and_sparc() -> None:
    fs = 200.0
    p = min_jerk(400, np.zeros(3), np.array([0.3, 0.0, 0.0]))
    v = np.gradient(p, 1 / fs, axis=0)
    # Dimensionless jerk of a minimum-jerk profile: 720 / 1.875^2 (Hogan & Sternad 2009)
    assert log_dimensionless_jerk(v, fs) == pytest.approx(-np.log(720 / 1.875 ** 2), abs=0.05)
    assert -1.6 < sparc(np.linalg.norm(v, axis=1), fs) < -1.3
    # the value does not depend on the reach's size
    assert log_dimensionless_jerk(3 * v, fs) == pytest.approx(log_dimensionless_jerk(v, fs))


def test_tremor_lowers_both_smoothness_measures() -> None:
    smooth, shaky = _reach(), _reach(tremor_m=0.012)
    for f in (sparc, ):
        s = f(np.linalg.norm(np.gradient(smooth, 1 / FS, axis=0), axis=1), FS)
        t = f(np.linalg.norm(np.gradient(shaky, 1 / FS, axis=0), axis=1), FS)
        assert t < s
    frames, valid = np.arange(45), np.ones(45, bool)
    a = path_smoothness(smooth, frames, valid, FS)
    b = path_smoothness(shaky, frames, valid, FS)
    assert a.movements >= 1 and b.movements >= 1
    assert b.sparc < a.sparc - 0.2
    assert b.ldlj < a.ldlj - 0.5


def test_session_smoothness_scores_each_movement_and_skips_gaps() -> None:
    rest = np.repeat(_reach()[:1], 30, axis=0)
    back = _reach()[::-1]
    path = np.concatenate([rest, _reach(), rest[:20] + (_reach()[-1] - rest[0]), back, rest])
    n = path.shape[0]
    frames = np.arange(n)
    sm = path_smoothness(path, frames, np.ones(n, bool), FS)
    assert sm.movements == 2
    assert -2.0 < sm.sparc < -1.2
    valid = np.ones(n, bool)
    valid[50] = False  # one lost frame in the middle of the first reach is bridged
    assert path_smoothness(path, frames, valid, FS).movements == 2
    slow = np.concatenate([rest, _reach(90), rest + (_reach(90)[-1] - rest[0])])
    valid = np.ones(slow.shape[0], bool)
    assert path_smoothness(slow, np.arange(slow.shape[0]), valid, FS).movements == 1
    valid[70:80] = False  # a long gap (1/3 s) in the middle cuts it into two movements
    assert path_smoothness(slow, np.arange(slow.shape[0]), valid, FS).movements == 2
    nothing = path_smoothness(rest, np.arange(30), np.ones(30, bool), FS)
    assert nothing.movements == 0 and np.isnan(nothing.sparc)


def test_still_person_is_inactive_and_moving_one_is_active() -> None:
    n = 300
    still = standing(n)
    rng = np.random.default_rng(0)
    still_noisy = still + rng.normal(0, 0.002, still.shape)  # 2 mm pose jitter
    frames, valid = np.arange(n), np.ones(n, bool)
    a = activity(still_noisy, frames, valid, FS, IDX)
    assert a.quantity_of_motion_m_s < 0.05 and a.active_share < 0.05
    moving = standing(n)
    # sway the whole body sideways at 0.5 Hz, 0.3 m amplitude: mean speed 4 * A * f = 0.6 m/s
    t = np.arange(n) / FS
    moving[:, :, 0] += 0.3 * np.sin(2 * np.pi * 0.5 * t)[:, None]
    b = activity(moving, frames, valid, FS, IDX)
    assert b.quantity_of_motion_m_s == pytest.approx(0.6, rel=0.05)
    assert 0.8 < b.active_share <= 1.0
    assert b.observed_s == pytest.approx(n / FS)


def test_proximity_on_known_distances() -> None:
    n = 100
    child = standing(n, centre=(0.0, 0.3, 2.5))
    adult = standing(n, centre=(1.0, 0.0, 2.5))
    adult[50:, :, 0] += 1.0  # the therapist steps away to 2 m half-way
    frames = np.arange(n)
    f, d = distance_series(body_centre(child, IDX), frames, body_centre(adult[10:], IDX), frames[10:])
    assert f[0] == 10 and d.size == 90
    assert d[0] == pytest.approx(1.0) and d[-1] == pytest.approx(2.0)  # height ignored
    p = proximity(d)
    assert p.close_share == pytest.approx(40 / 90)
    assert p.frames == 90


def test_coverage_counts_frames_exactly() -> None:
    child = np.array([0, 1, 2, 3, 5, 8, 9, 9])  # a duplicate frame is counted once
    adult = np.array([2, 3, 4, 5, 6, 120])  # 120 lies outside a 10-frame recording
    c = coverage(10, child, adult)
    assert (c.child_frames, c.therapist_frames, c.both_frames) == (7, 5, 3)
    assert c.child == pytest.approx(0.7) and c.both == pytest.approx(0.3)
    assert np.isnan(coverage(0, child, adult).child)


def test_contiguous_runs_break_at_gaps_and_invalid_frames() -> None:
    frames = np.array([0, 1, 2, 4, 5, 6, 7, 8])
    valid = np.array([1, 1, 1, 1, 1, 0, 1, 1], bool)
    runs = contiguous_runs(frames, valid)
    assert [(r.start, r.stop) for r in runs] == [(0, 3), (3, 5), (6, 8)]


def test_densify_bridges_short_gaps_only() -> None:
    frames = np.array([0, 1, 3, 20, 21])
    values = np.array([[0.0], [1.0], [3.0], [20.0], [21.0]])
    dense_frames, dense, observed = densify(frames, np.ones(5, bool), values, fs=30.0)
    assert dense_frames.tolist() == list(range(22))
    assert dense[2, 0] == pytest.approx(2.0)  # one frame bridged
    assert np.all(np.isnan(dense[4:20, 0]))  # 16 frames (0.53 s) are not
    assert observed.sum() == 5 and not observed[2]


def test_continuous_waving_is_scored_half_cycle_by_half_cycle() -> None:
    n = 300  # 10 s of waving at 0.5 Hz: ten strokes from turning point to turning point
    t = np.arange(n) / FS
    path = np.zeros((n, 3))
    path[:, 0] = 0.25 * np.cos(2 * np.pi * 0.5 * t)
    path[:, 2] = 2.0
    frames, valid = np.arange(n), np.ones(n, bool)
    smooth = path_smoothness(path, frames, valid, FS)
    assert 8 <= smooth.movements <= 11
    assert smooth.sparc > -1.8 and smooth.ldlj > -4.5  # half-sine strokes: LDLJ -ln(pi^4 / 2)
    shaky = path.copy()
    shaky[:, 0] += 0.006 * np.sin(2 * np.pi * 5.0 * t)  # a 5 Hz tremor along the stroke
    tremor = path_smoothness(shaky, frames, valid, FS)
    assert tremor.movements <= smooth.movements + 1  # its dips do not cut the strokes
    assert tremor.sparc < smooth.sparc - 0.3 and tremor.ldlj < smooth.ldlj - 1.0
