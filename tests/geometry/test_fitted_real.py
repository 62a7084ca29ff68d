"""Fitted placement of the real man (Pose2Sim, BlazePose at 640 px) against the TRC reference.

The figures are `clinic-app bench accuracy`'s (the same code); the bounds are the levels
reached, a little loosened for other platforms' numerics.
"""

from __future__ import annotations

import pytest

from tests.conftest import shared_file

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def figures():
    from clinic_app.benchmarks.accuracy import measure
    from clinic_app.domain.errors import ModelFilesMissing

    data = shared_file("pose2sim/single_triangulated.trc").parent
    try:
        return measure(data, ["cam01", "cam02"])
    except ModelFilesMissing as exc:
        pytest.skip(f"BlazePose model files not installed: {exc.user_message}")


@pytest.mark.parametrize("view", ["cam01", "cam02"])
def test_fitted_depth_bias_is_within_5_cm(figures, view):
    fitted = figures["views"][view]["placements"]["fitted"]
    assert abs(fitted["depth_bias_m"]) < 0.05, fitted["depth_bias_m"]
    assert fitted["frames"] >= 95


@pytest.mark.parametrize("view", ["cam01", "cam02"])
def test_fitted_pelvis_and_legs_beat_metric_height(figures, view):
    placements = figures["views"][view]["placements"]
    fitted, metric = placements["fitted"]["per_joint_m"], placements["metric-height"]["per_joint_m"]
    for joint in ("pelvis", "left_hip", "right_hip", "left_ankle", "right_ankle"):
        assert fitted[joint] < metric[joint], (joint, fitted[joint], metric[joint])
    assert fitted["pelvis"] < 0.08


@pytest.mark.parametrize("view", ["cam01", "cam02"])
def test_fitted_error_is_below_metric_heights_at_the_level_reached(figures, view):
    """Levels reached (absolute, root-aligned): 0.121 / 0.111 m on cam01, 0.129 / 0.128 m on
    cam02 (held out), against metric-height's 0.143 / 0.151 m absolute."""
    placements = figures["views"][view]["placements"]
    fitted = placements["fitted"]
    assert fitted["rmse_m"] < placements["metric-height"]["rmse_m"]
    assert fitted["rmse_m"] < placements["crmh-p"]["rmse_m"]
    assert fitted["rmse_m"] < 0.133 and fitted["rmse_root_aligned_m"] < 0.133


@pytest.mark.parametrize("view", ["cam01", "cam02"])
def test_what_limits_the_fit_is_the_depth_of_the_body_parts(figures, view):
    """The diagnosis the benchmark prints, held: the root-aligned error is mostly depth; with
    each joint at the reference's depth on its own ray little is left; no clock offset or
    left/right mix-up remains; with the reference's own bone directions as its prior the fit's
    shape comes near 0.08 m (its 3D directions, not the 2D joints, are what limits it)."""
    v = figures["views"][view]
    why = v["placements"]["fitted"]["breakdown"]
    assert why["depth_m"] > 1.8 * why["lateral_m"], why
    assert why["on_reference_depth_root_aligned_m"] < 0.055, why
    # no clock offset worth having: the best shift gains under 5 mm
    assert why["best_shift_rmse_m"] > v["placements"]["fitted"]["rmse_m"] - 0.005, why
    assert not any(why["swapped_frames"].values()), why["swapped_frames"]
    limit = v["fitted_reference_directions"]["rmse_root_aligned_m"]
    assert limit < 0.095 and limit < v["placements"]["fitted"]["rmse_root_aligned_m"] - 0.03
    # given the reference's proportions as well, the fit's shape is within the 0.08 m target;
    # the proportions alone (with the backend's directions) gain little
    limits = v["fitted_limits"]
    assert limits["proportions and directions"]["rmse_root_aligned_m"] < 0.08, limits
    assert limits["proportions"]["rmse_root_aligned_m"] > 0.1, limits
