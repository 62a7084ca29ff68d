"""BVH, Kinect v2 CSV and OptiTrack Motive CSV readers on the real files in ../shared/data."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from clinic_app.domain.errors import RecordingError
from clinic_app.geometry.conventions import get_convention
from clinic_app.io.bvh import CMU_METRES_PER_UNIT, read_bvh
from clinic_app.io.kinect_v2 import TRACKED, read_kinect_v2_csv
from clinic_app.io.optitrack import read_motive_csv
from tests.conftest import shared_file


def test_cmu_bvh_hierarchy_and_forward_kinematics() -> None:
    motion = read_bvh(shared_file("cmu_bvh/131_01.bvh"))
    assert motion.joint_names == get_convention("cmu31").joints
    assert motion.frame_count == 994 and motion.fps == pytest.approx(120.0, rel=1e-3)
    pos = motion.forward_kinematics(CMU_METRES_PER_UNIT)
    assert pos.shape == (994, 31, 3)
    conv = get_convention("cmu31")
    # bone lengths are constant over the clip (rigid segments), e.g. the left thigh
    thigh = np.linalg.norm(pos[:, conv.index("LeftHip")] - pos[:, conv.index("LeftKnee")], axis=-1)
    assert np.ptp(thigh) < 1e-9
    offset = np.linalg.norm(motion.offsets[conv.index("LeftKnee")]) * CMU_METRES_PER_UNIT
    assert thigh[0] == pytest.approx(offset)
    # the head stays above the feet (Y up; the subject crouches for a while in the middle),
    # the feet stay near the floor
    head_y = pos[:, conv.index("Head"), 1]
    feet_y = np.minimum(pos[:, conv.index("LeftToe"), 1], pos[:, conv.index("RightToe"), 1])
    assert (head_y - feet_y > 0.5).all() and np.median(head_y - feet_y) > 1.2
    assert abs(np.median(feet_y)) < 0.1
    # the root moves: 'start walk stop'
    travel = np.linalg.norm(pos[-1, 0, [0, 2]] - pos[0, 0, [0, 2]])
    assert travel > 1.0
    rest = motion.forward_kinematics(CMU_METRES_PER_UNIT, include_end_sites=True, rest_pose=True)
    assert rest.shape == (1, 31 + len(motion.end_site_parents), 3)


def test_bvh_rejects_a_truncated_file(tmp_path: Path) -> None:
    text = shared_file("cmu_bvh/131_01.bvh").read_text()
    bad = tmp_path / "cut.bvh"
    bad.write_text(text[: len(text) // 2].rsplit("\n", 1)[0])
    with pytest.raises(RecordingError, match="truncated|unequal"):
        read_bvh(bad)
    (tmp_path / "x.bvh").write_text("not a bvh\n")
    with pytest.raises(RecordingError, match="not a BVH"):
        read_bvh(tmp_path / "x.bvh")


def test_kinect_v2_csv() -> None:
    rec = read_kinect_v2_csv(shared_file("kinect_v2/wavehand.csv"))
    assert rec.frame_count == 154 and rec.joints_m.shape == (154, 25, 3)
    assert rec.fps == pytest.approx(30.0, rel=0.02)
    assert (rec.tracking_state == TRACKED).mean() > 0.9
    conv = get_convention("kinect_v2")
    cv = rec.to_opencv()
    # OpenCV frame: y down, so the head is above (smaller y than) the spine base
    assert (cv[:, conv.index("Head"), 1] < cv[:, conv.index("SpineBase"), 1]).all()
    # a person facing the camera: their left shoulder is on the image's right (+x)
    assert (
        np.median(cv[:, conv.index("ShoulderLeft"), 0] - cv[:, conv.index("ShoulderRight"), 0]) > 0
    )
    assert 1.0 < np.median(cv[:, 0, 2]) < 4.5
    assert read_kinect_v2_csv(shared_file("kinect_v2/joints.csv")).frame_count == 371


def test_kinect_v2_names_a_bad_line(tmp_path: Path) -> None:
    lines = shared_file("kinect_v2/wavehand.csv").read_text().splitlines()
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(lines[:3] + [lines[3].rsplit(",", 6)[0]]) + "\n")
    with pytest.raises(RecordingError, match="line 4"):
        read_kinect_v2_csv(bad)


def test_motive_csv() -> None:
    take = read_motive_csv(shared_file("optitrack/motive_take_v1.21.csv"))
    assert take.frame_rate == 120.0 and take.frame.shape == (250,)
    np.testing.assert_allclose(np.diff(take.time_s), 1 / 120, atol=1e-5)
    body = take.rigid_bodies()["Rigid Body 1"]
    assert body.rotation is not None
    np.testing.assert_allclose(np.linalg.norm(body.rotation, axis=1), 1.0, atol=1e-4)
    markers = take.markers()
    assert {"Rigid Body 1_1", "Unlabeled:108"} <= set(markers)
    # the rigid body's markers keep their distances (it is rigid): within a millimetre
    m = take.positions(["Rigid Body 1:Marker1", "Rigid Body 1:Marker2"])
    d = np.linalg.norm(m[:, 0] - m[:, 1], axis=-1)
    assert np.nanmax(d) - np.nanmin(d) < 1e-3
    with pytest.raises(RecordingError, match="no track named"):
        take.positions(["Skeleton:Hip"])


def test_motive_rejects_other_files(tmp_path: Path) -> None:
    other = tmp_path / "k.csv"
    other.write_text(shared_file("kinect_v2/wavehand.csv").read_text())
    with pytest.raises(RecordingError, match="not an OptiTrack"):
        read_motive_csv(other)
