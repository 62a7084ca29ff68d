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
    """Measured: fitted 0.133 / 0.138 m against metric-height 0.142 / 0.155 m absolute."""
    placements = figures["views"][view]["placements"]
    fitted = placements["fitted"]
    assert fitted["rmse_m"] < placements["metric-height"]["rmse_m"]
    assert fitted["rmse_m"] < placements["crmh-p"]["rmse_m"]
    assert fitted["rmse_m"] < 0.145 and fitted["rmse_root_aligned_m"] < 0.15
