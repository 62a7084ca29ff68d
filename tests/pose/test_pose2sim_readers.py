"""TRC and Pose2Sim calibration readers on the real reference files."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.domain.errors import InvalidInput
from clinic_app.io.pose2sim_calibration import read_pose2sim_calibration
from clinic_app.io.trc import read_trc
from tests.conftest import shared_file


def test_trc_reads_the_triangulated_reference():
    trc = read_trc(shared_file("pose2sim/single_triangulated.trc"))
    assert trc.rate_hz == 60 and trc.units == "m"
    assert trc.points.shape == (100, 21, 3)
    assert trc.markers[0] == "RHip" and trc.markers[-1] == "LWrist"
    assert list(trc.frame_numbers[:3]) == [1, 2, 3]
    assert trc.times_s[1] == pytest.approx(2 / 60)
    assert np.isfinite(trc.points).all()
    # Y is up in Pose2Sim's TRC: the head is well above the heels.
    assert (trc.marker("Head")[:, 1] - trc.marker("RHeel")[:, 1]).min() > 0.9
    with pytest.raises(InvalidInput, match="no marker 'Tail'"):
        trc.marker("Tail")


def test_trc_refuses_other_files(tmp_path):
    bad = tmp_path / "notes.trc"
    bad.write_text("hello\nworld\n")
    with pytest.raises(InvalidInput, match="is not a TRC file"):
        read_trc(bad)
    with pytest.raises(InvalidInput, match="cannot be read"):
        read_trc(tmp_path / "absent.trc")


def test_trc_missing_cells_are_nan(tmp_path):
    text = (
        "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
        "100\t100\t2\t2\tmm\n"
        "Frame#\tTime\tA\t\t\tB\t\t\n"
        "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
        "1\t0.00\t1000\t2000\t3000\t\t\t\n"
        "2\t0.01\t1\t2\t3\t4\t5\t6\n"
    )
    path = tmp_path / "x.trc"
    path.write_text(text)
    trc = read_trc(path)
    np.testing.assert_allclose(trc.marker("A")[0], [1.0, 2.0, 3.0])
    assert np.isnan(trc.marker("B")[0]).all()
    np.testing.assert_allclose(trc.marker("B")[1], [0.004, 0.005, 0.006])


def test_calibration_reads_four_cameras_with_proper_rotations():
    cameras = read_pose2sim_calibration(shared_file("pose2sim/calibration.toml"))
    assert sorted(cameras) == ["cam_01", "cam_02", "cam_03", "cam_04"]
    cam = cameras["cam_01"]
    assert (cam.intrinsics.width, cam.intrinsics.height) == (1088, 1920)
    assert cam.intrinsics.fx == pytest.approx(1681.2449, abs=1e-3)
    assert len(cam.distortion) == 4
    np.testing.assert_allclose(cam.rotation @ cam.rotation.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(cam.rotation) == pytest.approx(1.0)


def test_reference_projects_onto_the_man_in_cam01():
    """MANIFEST's axis note: the man's hips about 3.5 m away, in the picture, upright."""
    trc = read_trc(shared_file("pose2sim/single_triangulated.trc"))
    cam = read_pose2sim_calibration(shared_file("pose2sim/calibration.toml"))["cam_01"]
    world = trc.points[..., [2, 0, 1]]
    hips = cam.world_to_camera(world[:, [trc.markers.index("RHip"), trc.markers.index("LHip")]])
    assert 2.8 < hips[..., 2].mean() < 3.8
    px = cam.project(world)
    assert ((px[..., 0] > 0) & (px[..., 0] < 1080) & (px[..., 1] > 0) & (px[..., 1] < 1920)).all()
    head, heel = trc.markers.index("Head"), trc.markers.index("RHeel")
    assert (px[:, head, 1] < px[:, heel, 1] - 500).all()  # head above heel by > 500 px


def test_calibration_refuses_other_files(tmp_path):
    bad = tmp_path / "calib.toml"
    bad.write_text("this = is = not toml")
    with pytest.raises(InvalidInput, match="not a valid TOML"):
        read_pose2sim_calibration(bad)
    empty = tmp_path / "empty.toml"
    empty.write_text("[metadata]\nadjusted = false\n")
    with pytest.raises(InvalidInput, match="describes no camera"):
        read_pose2sim_calibration(empty)
