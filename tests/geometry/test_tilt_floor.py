"""Tilt correction, floor plane and the choice of which recorded height belongs to whom."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.domain.errors import FittingError
from clinic_app.geometry.floor import (
    choose_height_assignment,
    fit_floor_plane,
    foot_points,
    shared_floor_offsets,
    weighted_median,
)
from clinic_app.geometry.placement import make_placer, place_joints
from clinic_app.geometry.stature import estimate_stature_m
from clinic_app.geometry.tilt import fit_tilt_correction, fit_tilt_from_floor_points
from tests.geometry._synth import COCO_STANDING_1_70, K_640, weak_perspective_person


def _pitch(points: np.ndarray, deg: float) -> np.ndarray:
    """Points seen by a camera pitched down by `deg` (rotation about the camera x axis)."""
    a = np.radians(deg)
    r = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    return points @ r.T


def test_tilt_fitted_against_a_reference_removes_the_pitch() -> None:
    rng = np.random.default_rng(0)
    ref = np.stack(
        [rng.uniform(-1, 1, 400), rng.uniform(-0.8, 0.9, 400), rng.uniform(1.3, 3.5, 400)], -1
    )
    est = ref.copy()
    est[:, 1] += 0.07 * est[:, 2] - 0.03  # a tilted, offset estimate
    tilt = fit_tilt_correction(est.reshape(40, 10, 3), ref.reshape(40, 10, 3))
    assert tilt.slope == pytest.approx(0.07, abs=1e-9)
    assert tilt.pitch_deg == pytest.approx(np.degrees(np.arctan(0.07)))
    np.testing.assert_allclose(tilt.apply(est), ref, atol=1e-9)


def test_tilt_from_feet_on_a_level_floor() -> None:
    z = np.linspace(1.3, 3.0, 30)
    feet = np.stack([np.zeros_like(z), np.full_like(z, 1.2), z], -1)  # floor 1.2 m below the camera
    seen = _pitch(feet, 4.0)
    tilt = fit_tilt_from_floor_points(seen, height_above_floor_m=0.0)
    corrected = tilt.apply(seen)
    assert np.ptp(corrected[:, 1]) < 0.01  # level again (small-angle linear model)
    assert abs(tilt.pitch_deg) == pytest.approx(4.0, abs=0.3)
    with pytest.raises(FittingError, match="5 cm of depth"):
        fit_tilt_from_floor_points(np.array([[0, 1.2, 2.0], [0.1, 1.2, 2.0]]))


def test_floor_plane_from_two_people_walking() -> None:
    rng = np.random.default_rng(1)
    z = rng.uniform(1.5, 3.2, 80)
    x = np.concatenate([rng.uniform(-1.0, -0.3, 40), rng.uniform(0.3, 1.0, 40)])
    feet = _pitch(np.stack([x, np.full(80, 1.1), z], -1), 6.0)
    feet[:5, 1] -= 0.5  # a few feet in the air (a jump, a bad frame)
    plane = fit_floor_plane(feet + rng.normal(scale=0.005, size=feet.shape))
    assert plane.normal[1] < 0
    np.testing.assert_allclose(np.median(np.abs(plane.height_above(feet[5:]))), 0.0, atol=0.01)
    assert plane.height_above(feet[:5]).min() > 0.4
    # one person on a line: no plane is defined, so the roll-free floor is used
    line = _pitch(np.stack([np.zeros(20), np.full(20, 1.1), np.linspace(1.5, 3, 20)], -1), 6.0)
    flat = fit_floor_plane(line)
    np.testing.assert_allclose(flat.height_above(line), 0.0, atol=1e-6)


def test_foot_points_take_the_lowest_foot_joint() -> None:
    joints = COCO_STANDING_1_70[None].repeat(3, 0) + np.array([0, 0, 2.5])
    joints[1, 15, 1] += 0.1  # left ankle lower in frame 1
    feet = foot_points(joints, "coco17")
    assert feet[1, 1] == pytest.approx(joints[1, 15, 1])
    joints[2, 15:] = np.nan
    assert np.isnan(foot_points(joints, "coco17")[2]).all()


def test_the_assignment_that_puts_both_on_one_floor_wins() -> None:
    """An adult and a child walking about; placing them with swapped heights puts their feet on
    two different (parallel) planes, the true assignment on one."""
    base = COCO_STANDING_1_70 / float(estimate_stature_m(COCO_STANDING_1_70, "coco17"))
    heights = (1.05, 1.75)  # recorded: child first
    floor_y = 1.0  # camera 1 m above the floor
    frames: list[list] = []
    for x_adult, z_adult, x_child, z_child in (
        (-0.6, 2.0, 0.5, 2.4), (-0.4, 2.6, 0.7, 1.9), (-0.9, 3.0, 0.2, 2.8), (0.0, 1.8, 1.0, 3.1),
    ):  # fmt: skip
        people = []
        for h, x, z in ((1.75, x_adult, z_adult), (1.05, x_child, z_child)):  # person 0: adult
            body = base * h
            t = np.array([x, floor_y - body[:, 1].max(), z])
            people.append(weak_perspective_person(body, t, K_640, joints_model=base * 1.70))
        frames.append(people)
    placer = make_placer("metric-height", intrinsics=K_640)

    def place(given: list[float]) -> list[np.ndarray]:
        placed = [place_joints(placer, people, given, (640, 480)) for people in frames]
        return [np.stack([f[k] for f in placed]) for k in range(2)]

    choice = choose_height_assignment(place, heights, "coco17")
    assert choice.best.order == (1, 0)  # the adult gets 1.75, the child 1.05
    assert choice.best.floor_rms_m < 0.01
    assert choice.margin > 0.1

    # with the floor known (fitted from the true feet), the same choice
    true_feet = np.concatenate([foot_points(p, "coco17") for p in place([1.75, 1.05])])
    known = fit_floor_plane(true_feet)
    again = choose_height_assignment(place, heights, "coco17", floor=known)
    assert again.best.order == (1, 0) and again.margin > 0.1


def test_weighted_median_and_floor_offsets_weigh_each_foot_point() -> None:
    assert weighted_median(np.array([3.0, 1.0, 2.0])) == 2.0
    assert weighted_median(np.array([1.0, 2.0, 10.0]), np.array([1.0, 1.0, 5.0])) == 10.0
    # Two people on one floor 1.2 m under a camera pitched by 0.1 rad, walking in depth; one
    # foot point of the second person is 0.6 m off the floor (a misplaced skeleton).
    rng = np.random.default_rng(3)
    a = 0.1

    def walk(near_m: float) -> np.ndarray:
        z = rng.uniform(near_m, near_m + 1.0, 20)
        return np.stack([np.zeros(20), 1.2 + a * z, z], 1)  # y down: the floor lower further

    first, second = walk(1.5), walk(3.5)
    second[0, 1] -= 0.6
    second[0, 2] += 1.5
    alike = shared_floor_offsets([first, second])
    weights = [np.ones(20), np.r_[0.0, np.ones(19)]]
    weighed = shared_floor_offsets([first, second], weights)
    assert abs(weighed[0] - weighed[1]) < 1e-9 < abs(alike[0] - alike[1])
    assert np.allclose(shared_floor_offsets([first, second], [np.ones(20)] * 2), alike)
