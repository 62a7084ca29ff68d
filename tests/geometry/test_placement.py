"""Placement (eq. 1-2), its inverse, and the three placement methods on projected bodies."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.focal import PAPER_FOCAL_MODEL, FocalModel
from clinic_app.domain.processing import PlacementMethod
from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.geometry.placement import (
    Placer,
    box_size_px,
    depth_from_weak_perspective,
    focal_from_known_depth,
    make_placer,
    place_joints,
    project_points,
    solve_translation_lsq,
    translation_from_weak_perspective,
)
from clinic_app.geometry.stature import estimate_stature_m
from tests.geometry._synth import COCO_STANDING_1_70, K_640, weak_perspective_person

finite = dict(allow_nan=False, allow_infinity=False)


@settings(max_examples=60, deadline=None)
@given(
    tx=st.floats(-1.5, 1.5, **finite),
    ty=st.floats(-1.0, 1.0, **finite),
    tz=st.floats(0.8, 6.0, **finite),
    f=st.floats(200, 2000, **finite),
    alpha=st.floats(40, 900, **finite),
)
def test_eq1_eq2_round_trip(tx: float, ty: float, tz: float, f: float, alpha: float) -> None:
    """A cam built from a translation by the projection convention gives the translation back."""
    w, h = 1280, 720
    centre = np.array([500.0, 300.0])
    s = 2 * f / (alpha * tz)  # eq. 2 with mu = 2
    root_px = f * np.array([tx, ty]) / tz + np.array([w / 2, h / 2])
    xy = (root_px - centre) * 2 / alpha
    box = np.array(
        [centre[0] - alpha / 2, centre[1] - alpha / 3, centre[0] + alpha / 2, centre[1] + alpha / 3]
    )
    t = translation_from_weak_perspective(np.array([s, *xy]), box, (w, h), f)
    np.testing.assert_allclose(t, [tx, ty, tz], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(focal_from_known_depth(tz, s, box_size_px(box)), f, rtol=1e-9)
    np.testing.assert_allclose(depth_from_weak_perspective(s, alpha, f), tz, rtol=1e-9)


def test_vectorised_over_people_and_frames() -> None:
    rng = np.random.default_rng(3)
    cam = np.stack(
        [rng.uniform(0.5, 1.5, (5, 2)), rng.normal(size=(5, 2)), rng.normal(size=(5, 2))], -1
    )
    boxes = np.concatenate([rng.uniform(0, 100, (5, 2, 2)), rng.uniform(200, 400, (5, 2, 2))], -1)
    f = rng.uniform(300, 600, (5, 2))
    t = translation_from_weak_perspective(cam, boxes, (640, 480), f)
    assert t.shape == (5, 2, 3)
    one = translation_from_weak_perspective(cam[3, 1], boxes[3, 1], (640, 480), f[3, 1])
    np.testing.assert_allclose(t[3, 1], one)


def test_depth_is_nan_for_a_degenerate_camera() -> None:
    d = depth_from_weak_perspective(np.array([0.0, -1.0, 1.0]), 100.0, 500.0)
    assert np.isnan(d[:2]).all() and d[2] == pytest.approx(10.0)


def test_lsq_translation_is_exact_for_a_perspective_body() -> None:
    rng = np.random.default_rng(1)
    X = rng.normal(scale=0.3, size=(4, 17, 3))
    t = np.array([[0.3, -0.1, 2.5], [-1.0, 0.4, 4.0], [0.0, 0.0, 1.3], [0.5, 0.2, 3.0]])
    uv = project_points(X + t[:, None], K_640)
    w = np.ones((4, 17))
    w[2, :15] = 0.0  # only two usable joints for person 2
    np.testing.assert_allclose(solve_translation_lsq(X, uv, w, K_640), t, atol=1e-6)
    w[3, :16] = 0.0  # one usable joint: not enough
    assert np.isnan(solve_translation_lsq(X, uv, w, K_640)[3]).all()


def _scaled(height_m: float) -> np.ndarray:
    return COCO_STANDING_1_70 * height_m / float(estimate_stature_m(COCO_STANDING_1_70, "coco17"))


def test_crmh_with_the_true_focal_places_an_adult() -> None:
    t = np.array([0.4, 0.2, 2.5])
    person = weak_perspective_person(_scaled(1.75), t, K_640)
    placer = make_placer("crmh", focal_px=K_640.fx)
    got = placer.place([person], [1.75], (640, 480))[0]
    # weak perspective is an approximation: a few cm at 2.5 m
    np.testing.assert_allclose(got, t, atol=0.06)


def test_one_focal_pushes_a_child_back_and_crmh_p_brings_it_forward() -> None:
    """The paper's claim: with an adult-sized body, one f puts a child too far; f(height) fixes it."""
    adult_model = _scaled(1.70)
    child = _scaled(1.05)
    t = np.array([0.2, 0.3, 2.2])
    # calibration frames at known depths give each height its own f (eq. 2 solved for f)
    f_by_height = {}
    for height in (1.05, 1.75):
        body = _scaled(height)
        p = weak_perspective_person(
            body, np.array([0.0, 0.3, 2.5]), K_640, joints_model=adult_model
        )
        f_by_height[height] = float(focal_from_known_depth(2.5, p.cam[0], box_size_px(p.box_xyxy)))
    slope = (f_by_height[1.75] - f_by_height[1.05]) / 0.70
    model = FocalModel(None, "test", slope, f_by_height[1.75] - slope * 1.75)
    person = weak_perspective_person(child, t, K_640, joints_model=adult_model)
    crmh = make_placer(PlacementMethod.CRMH, focal_px=f_by_height[1.75]).place(
        [person], [1.05], (640, 480)
    )[0]
    crmh_p = make_placer("crmh-p", focal_model=model).place([person], [1.05], (640, 480))[0]
    assert crmh[2] > 1.4 * t[2]  # an adult-sized child reads as far away
    assert crmh_p[2] == pytest.approx(t[2], rel=0.03)
    # eq. 1 divides the lateral offsets by the same personalised f: they grow by f_true / f_child
    # (a property of the method, visible in the placement benchmark's RMSE)
    inflation = K_640.fx / model.focal_px(1.05)
    np.testing.assert_allclose(crmh_p[:2], t[:2] * inflation, rtol=0.05)


def test_metric_height_scales_an_adult_sized_child_to_its_height() -> None:
    child = _scaled(1.05)
    t = np.array([-0.3, 0.35, 2.2])
    person = weak_perspective_person(child, t, K_640, joints_model=_scaled(1.70))
    placer = make_placer("metric-height", intrinsics=K_640)
    np.testing.assert_allclose(placer.place([person], [1.05], (640, 480))[0], t, atol=1e-6)
    placed = place_joints(placer, [person], [1.05], (640, 480))
    np.testing.assert_allclose(placed[0], child + t, atol=1e-6)
    np.testing.assert_allclose(person.translation, t, atol=1e-6)
    # with no height on record the body keeps the model's (adult) scale and lands too far
    far = placer.place([person], [None], (640, 480))[0]
    assert far[2] == pytest.approx(t[2] * 1.70 / 1.05, rel=0.02)


def test_metric_height_uses_intrinsics_of_a_resized_video() -> None:
    t = np.array([0.1, 0.2, 3.0])
    small = K_640.scaled_to(320, 240)
    person = weak_perspective_person(_scaled(1.62), t, small)
    placer = make_placer("metric-height", intrinsics=K_640)
    np.testing.assert_allclose(placer.place([person], [1.62], (320, 240))[0], t, atol=1e-6)


def test_metric_height_falls_back_to_eq2_without_2d_joints() -> None:
    t = np.array([0.0, 0.3, 2.5])
    person = weak_perspective_person(_scaled(1.75), t, K_640)
    person.confidences = np.zeros_like(person.confidences)
    got = make_placer("metric-height", intrinsics=K_640).place([person], [1.75], (640, 480))[0]
    np.testing.assert_allclose(got, t, atol=0.08)


def test_crmh_p_without_a_height_uses_the_bodys_own_stature() -> None:
    t = np.array([0.0, 0.3, 2.5])
    person = weak_perspective_person(_scaled(1.70), t, K_640)
    placer = make_placer("crmh-p", focal_model=PAPER_FOCAL_MODEL)
    own = placer.place([person], [None], (640, 480))[0]
    at_170 = placer.place([person], [1.70], (640, 480))[0]
    np.testing.assert_allclose(own, at_170, rtol=1e-6)
    assert isinstance(placer, Placer)
    assert placer.place([], [], (640, 480)).shape == (0, 3)


def test_paper_focal_model_reproduces_table_2() -> None:
    placer = make_placer("crmh-p", focal_model=PAPER_FOCAL_MODEL)
    np.testing.assert_allclose(
        placer.focal_for([None] * 3, [1.41, 1.62, 1.75]), [367.13, 401.67, 423.05], atol=0.01
    )


@pytest.mark.parametrize(
    ("method", "kwargs", "needle"),
    [
        ("crmh", {}, "focal length"),
        ("crmh", {"focal_px": -3.0}, "focal length"),
        ("crmh-p", {}, "focal model"),
        ("metric-height", {}, "intrinsics"),
        ("bev", {}, "Unknown placement method"),
        ("crmh", {"focal_px": 500.0, "mu": 0.0}, "mu"),
    ],
)
def test_bad_configuration_is_refused_with_a_sentence(
    method: str, kwargs: dict, needle: str
) -> None:
    with pytest.raises(InvalidInput, match=needle):
        make_placer(method, **kwargs)


def test_bad_heights_are_refused() -> None:
    person = weak_perspective_person(_scaled(1.7), np.array([0, 0, 2.0]), K_640)
    placer = make_placer("metric-height", intrinsics=CameraIntrinsics(500, 500, 320, 240, 640, 480))
    with pytest.raises(InvalidInput, match="centimetres"):
        placer.place([person], [170.0], (640, 480))
    with pytest.raises(InvalidInput, match="one height"):
        placer.place([person], [], (640, 480))


def test_placement_accepts_exactly_the_heights_the_records_accept() -> None:
    """One range: what a record refuses, placement refuses; what it accepts, placement places."""
    from clinic_app.domain.patients import MAX_HEIGHT_M, MIN_HEIGHT_M

    person = weak_perspective_person(_scaled(1.7), np.array([0, 0, 2.0]), K_640)
    placer = make_placer("crmh-p", focal_model=PAPER_FOCAL_MODEL)
    for h in (MIN_HEIGHT_M, MAX_HEIGHT_M):
        assert np.isfinite(placer.place([person], [h], (640, 480))).all()
    for h in (0.47, MAX_HEIGHT_M + 0.01):
        with pytest.raises(InvalidInput, match=f"{MIN_HEIGHT_M:.2f}-{MAX_HEIGHT_M:.2f} m"):
            placer.place([person], [h], (640, 480))


def test_crmh_p_with_the_cameras_focal_for_the_lateral_offsets() -> None:
    child, adult_model = _scaled(1.05), _scaled(1.70)
    t = np.array([0.2, 0.3, 2.2])
    person = weak_perspective_person(child, t, K_640, joints_model=adult_model)
    f_child = K_640.fx * 1.05 / 1.70
    model = FocalModel(None, "linear", K_640.fx / 1.70, 0.0)
    got = make_placer("crmh-p", focal_model=model, lateral_focal_px=K_640.fx).place(
        [person], [1.05], (640, 480)
    )[0]
    np.testing.assert_allclose(got, t, rtol=0.05)
    assert model.focal_px(1.05) == pytest.approx(f_child)
    with pytest.raises(InvalidInput, match="positive"):
        make_placer("crmh-p", focal_model=model, lateral_focal_px=0.0)


def test_a_person_without_a_readable_camera_gets_nan_not_a_crash() -> None:
    t = np.array([0.0, 0.3, 2.5])
    good = weak_perspective_person(_scaled(1.75), t, K_640)
    bad = weak_perspective_person(_scaled(1.75), t, K_640)
    bad.cam = np.array([np.nan, np.nan, np.nan])
    got = make_placer("crmh", focal_px=K_640.fx).place([good, bad], [1.75, 1.75], (640, 480))
    assert np.isfinite(got[0]).all() and np.isnan(got[1]).all()
    # metric-height: a body with lost joints keeps the model's scale and still gets placed
    lost = weak_perspective_person(_scaled(1.75), t, K_640)
    lost.joints_3d = lost.joints_3d.copy()
    lost.joints_3d[5] = np.nan  # a shoulder: no stature can be read
    placer = make_placer("metric-height", intrinsics=K_640)
    assert placer.body_scale([lost], [1.20])[0] == 1.0
    np.testing.assert_allclose(placer.place([lost], [1.20], (640, 480))[0], t, atol=1e-6)


@settings(max_examples=40, deadline=None)
@given(
    tx=st.floats(-1.0, 1.0, **finite),
    ty=st.floats(-0.5, 1.0, **finite),
    tz=st.floats(1.2, 4.0, **finite),
    height=st.floats(0.8, 2.0, **finite),
    model_height=st.floats(1.4, 1.9, **finite),
)
def test_metric_height_recovers_any_placement_without_noise(
    tx: float, ty: float, tz: float, height: float, model_height: float
) -> None:
    t = np.array([tx, ty, tz])
    person = weak_perspective_person(_scaled(height), t, K_640, joints_model=_scaled(model_height))
    got = make_placer("metric-height", intrinsics=K_640).place([person], [height], (640, 480))[0]
    np.testing.assert_allclose(got, t, atol=1e-6)
