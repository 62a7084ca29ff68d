"""The weak-perspective fit inverts its own projection, and weighs joints by confidence."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.geometry.weak_perspective import fit_weak_perspective, project_weak_perspective


def _body(rng: np.random.Generator, batch: tuple[int, ...] = ()) -> np.ndarray:
    return rng.normal(scale=0.4, size=(*batch, 33, 3))


def test_round_trip_batched():
    rng = np.random.default_rng(3)
    joints = _body(rng, (4, 5))
    cams = np.stack(
        [rng.uniform(0.5, 3.0, (4, 5)), rng.uniform(-0.3, 0.3, (4, 5)), rng.uniform(-0.3, 0.3, (4, 5))],
        axis=-1,
    )
    corner = rng.uniform(0, 500, (4, 5, 2))
    size = rng.uniform(50, 400, (4, 5, 2))
    boxes = np.concatenate([corner, corner + size], axis=-1)
    kps = project_weak_perspective(joints, cams, boxes)
    fitted = fit_weak_perspective(joints, kps, np.ones((4, 5, 33)), boxes)
    assert fitted.shape == (4, 5, 3)
    np.testing.assert_allclose(fitted, cams, rtol=1e-9, atol=1e-9)


def test_matches_the_paper_depth_under_a_pinhole_camera():
    """A body at depth Z seen through focal f gives s with Z = 2 f / (s alpha) (eq. 2)."""
    rng = np.random.default_rng(4)
    joints = _body(rng) * np.array([1, 1, 0.05])  # nearly flat: weak perspective is exact
    f, Z = 1200.0, 3.5
    pts = (joints[:, :2] + np.array([0.2, -0.1])) * f / (Z + joints[:, 2:3]) + np.array([540, 960])
    box = np.concatenate([pts.min(0) - 10, pts.max(0) + 10])
    s, _, _ = fit_weak_perspective(joints, pts, None, box)
    alpha = max(box[2] - box[0], box[3] - box[1])
    assert 2 * f / (s * alpha) == pytest.approx(Z, rel=0.01)


def test_low_confidence_joints_do_not_pull_the_fit():
    rng = np.random.default_rng(5)
    joints = _body(rng)
    box = np.array([100.0, 100.0, 400.0, 500.0])
    cam = np.array([1.4, 0.1, -0.05])
    kps = project_weak_perspective(joints, cam, box)
    conf = np.ones(33)
    kps[5] += 300.0  # one wild joint ...
    conf[5] = 0.0  # ... that the model said it could not see
    np.testing.assert_allclose(fit_weak_perspective(joints, kps, conf, box), cam, atol=1e-9)
    assert not np.allclose(fit_weak_perspective(joints, kps, np.ones(33), box), cam, atol=1e-3)


def test_no_usable_joints_gives_nan_scale():
    joints = np.zeros((33, 3))
    cam = fit_weak_perspective(joints, np.zeros((33, 2)), np.zeros(33), np.array([0, 0, 10, 10.0]))
    assert np.isnan(cam[0])
