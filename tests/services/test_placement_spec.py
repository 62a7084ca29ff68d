"""PlacementSpec: the one value a run's placement is written as, read back and described by."""

from __future__ import annotations

import pytest

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.focal import PAPER_FOCAL_MODEL
from clinic_app.domain.placement import PlacementSpec
from clinic_app.domain.processing import PlacementMethod
from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.services.reports import focal_description

K = CameraIntrinsics(1060.0, 1058.0, 960.0, 540.0, 1920, 1080)

#: What runs stored before PlacementSpec existed (services.processing wrote these dicts).
STORED = [
    {"method": "crmh-p", "mu": 2.0,
     "focal_model": {"id": None, "name": "Santos et al. (paper)", "slope": 164.47,
                     "intercept": 135.23, "fit_method": "ransac-weighted", "source": "general",
                     "camera_calibrated": False}},
    {"method": "crmh-p", "mu": 2.0,
     "focal_model": {"id": 4, "name": "Room 2", "slope": 300.0, "intercept": 12.5,
                     "fit_method": "ransac-weighted", "source": "camera"}},
    {"method": "crmh", "mu": 2.0, "focal_px": 1059.0},
    {"method": "crmh-p", "mu": 2.0,
     "camera": {"source": "default", "calibrated": False,
                "sentence": "Camera not calibrated: assumed to be a phone camera."},
     "focal_model": {"id": None, "name": "default phone camera (blazepose)", "slope": 500.0,
                     "intercept": 0.0, "fit_method": "intrinsics", "source": "default",
                     "camera_calibrated": False}},
    {"method": "crmh", "mu": 2.0, "focal_px": None},
    {"method": "metric-height", "mu": 2.0,
     "intrinsics": {"fx": 1060.0, "fy": 1058.0, "cx": 960.0, "cy": 540.0, "width": 1920,
                    "height": 1080}},
]


@pytest.mark.parametrize("stored", STORED)
def test_stored_placements_read_back_to_the_same_json(stored):
    """The same keys as before: old runs read the same and still match a new request."""
    assert PlacementSpec.from_json(stored).to_json() == stored


def test_the_description_says_the_method_the_model_and_whether_the_camera_is_calibrated():
    general = PlacementSpec(PlacementMethod.CRMH_P, focal_model=PAPER_FOCAL_MODEL,
                            focal_source="general", calibrated=False)
    assert not general.camera_calibrated
    assert general.describe() == (
        "CRMH-p: the focal length follows each person's height (f = 164.47 h + 135.23 px "
        "(Santos et al. (paper))); the camera is uncalibrated, so depths are approximate.")
    stored = PlacementSpec.from_json(STORED[3])
    assert not stored.camera_calibrated and stored.describe().endswith(
        "depths are approximate. Camera not calibrated: assumed to be a phone camera.")
    metric = PlacementSpec(PlacementMethod.METRIC_HEIGHT, intrinsics=K)
    assert metric.camera_calibrated and "fx 1060.0 px" in metric.describe()
    assert PlacementSpec(PlacementMethod.CRMH, focal_px=1059.0).focal_text() == (
        "f = 1059.0 px (one focal length)")


def test_reports_describe_the_run_from_its_spec():
    params = {"placement": STORED[1]}
    assert focal_description(params, "crmh-p") == "f = 300.00 h + 12.50 px (Room 2)"
    assert focal_description({}, "crmh-p") == "not recorded"
    assert focal_description({}, "metric-height") == "camera intrinsics"


def test_a_bad_spec_is_refused_with_a_sentence():
    with pytest.raises(InvalidInput, match="Unknown placement method 'bev'"):
        PlacementSpec.from_json({"method": "bev"})
    with pytest.raises(InvalidInput, match="recorded no placement method"):
        PlacementSpec.from_json({})
    assert PlacementSpec.from_json({}, default_method="crmh").method is PlacementMethod.CRMH
