"""TRC and C3D written and read back equal (C3D by ezc3d itself); Azure Kinect JSON read;
every importer refuses a truncated file with a sentence."""

from __future__ import annotations

import json

import numpy as np
import pytest

from clinic_app.domain.errors import InvalidInput
from clinic_app.io.azure_kinect import read_azure_kinect_json
from clinic_app.io.c3d import read_c3d, write_c3d
from clinic_app.io.trc import read_trc, write_trc
from tests.conftest import shared_file

MARKERS = ("RHip", "LHip", "Nose")


def _points(n: int = 12) -> np.ndarray:
    pts = np.random.default_rng(3).normal(scale=0.5, size=(n, len(MARKERS), 3)) + [0, 0, 3.0]
    pts[4, 2] = np.nan  # a missing point
    return pts


def test_trc_written_reads_back_equal_and_as_plain_columns(tmp_path):
    pts = _points()
    path = write_trc(tmp_path / "p.trc", MARKERS, pts, 60.0, frame_numbers=np.arange(10, 22))
    back = read_trc(path)
    assert back.markers == MARKERS and back.rate_hz == 60.0 and back.units == "m"
    assert np.array_equal(back.frame_numbers, np.arange(10, 22))
    assert np.allclose(back.points, pts, atol=1e-6, equal_nan=True)
    # independently of our reader: five header lines, then Frame#, Time, X1 Y1 Z1 ... per row
    rows = [line.split("\t") for line in path.read_text().splitlines()[5:]]
    assert len(rows) == 12 and all(len(r) == 2 + 3 * len(MARKERS) for r in rows)
    assert float(rows[1][1]) == pytest.approx(1 / 60, abs=1e-6)
    assert float(rows[0][2 + 3 * 2 + 2]) == pytest.approx(pts[0, 2, 2], abs=1e-6)
    assert rows[4][2 + 3 * 2] == ""  # missing: an empty cell, as Pose2Sim writes


def test_the_pose2sim_reference_round_trips(tmp_path):
    ref = read_trc(shared_file("pose2sim/single_triangulated.trc"))
    back = read_trc(write_trc(tmp_path / "r.trc", ref.markers, ref.points, ref.rate_hz))
    assert np.allclose(back.points, ref.points, atol=1e-6, equal_nan=True)


def test_c3d_written_reads_back_equal_through_ezc3d(tmp_path):
    import ezc3d

    pts = _points()
    path = write_c3d(tmp_path / "p.c3d", MARKERS, pts, 60.0)
    raw = ezc3d.c3d(str(path))
    assert tuple(raw["parameters"]["POINT"]["LABELS"]["value"]) == MARKERS
    assert raw["parameters"]["POINT"]["UNITS"]["value"][0] == "mm"
    mm = np.asarray(raw["data"]["points"])[:3].transpose(2, 1, 0)
    ok = np.isfinite(pts).all(-1)
    assert np.allclose(mm[ok] / 1000.0, pts[ok], atol=1e-6)
    back = read_c3d(path)
    assert back.markers == MARKERS and back.rate_hz == 60.0
    assert np.allclose(back.points, pts, atol=1e-6, equal_nan=True)


def _azure(frames: int = 3) -> dict:
    from clinic_app.geometry.joint_sets import AZURE_KINECT32

    return {
        "k4abt_sdk_version": "1.1.2",
        "joint_names": [n.upper() for n in AZURE_KINECT32],
        "frames": [{"frame_id": k, "timestamp_usec": 1_000_000 + 33_333 * k, "num_bodies": 1,
                    "bodies": [{"body_id": 1,
                                "joint_positions": [[10.0 * j, -5.0, 2000.0 + k] for j in range(32)],
                                "joint_orientations": [[1.0, 0, 0, 0]] * 32}]}
                   for k in range(frames)],
    }  # fmt: skip


def test_azure_kinect_json_reads_in_metres(tmp_path):
    path = tmp_path / "ak.json"
    path.write_text(json.dumps(_azure(), indent=4))
    rec = read_azure_kinect_json(path)
    body = rec.main_body()
    assert body.shape == (3, 32, 3) and rec.fps == pytest.approx(30.0, rel=1e-3)
    assert body[2, 5] == pytest.approx([0.05, -0.005, 2.002])


def test_truncated_files_are_refused_with_a_sentence(tmp_path):
    trc = write_trc(tmp_path / "p.trc", MARKERS, _points(), 60.0)
    lines = trc.read_text().splitlines()
    cut = tmp_path / "cut.trc"
    cut.write_text("\n".join(lines[:10]) + "\n")
    with pytest.raises(InvalidInput, match="holds 5 frames of the 12 its header states"):
        read_trc(cut)
    c3d = write_c3d(tmp_path / "p.c3d", MARKERS, _points(200), 60.0)
    short = tmp_path / "cut.c3d"
    short.write_bytes(c3d.read_bytes()[:1200])
    with pytest.raises(InvalidInput, match="cut.c3d is cut short"):
        read_c3d(short)
    text = json.dumps(_azure(), indent=4)
    ak = tmp_path / "cut.json"
    ak.write_text(text[: len(text) // 2])
    with pytest.raises(InvalidInput, match=r"cut.json is not complete JSON \(line \d+"):
        read_azure_kinect_json(ak)
    broken = _azure()
    broken["frames"][1]["bodies"][0]["joint_positions"] = [[0, 0, 0]] * 20
    ak.write_text(json.dumps(broken))
    with pytest.raises(InvalidInput, match="frame 1: a body lacks its id or 32 joint positions"):
        read_azure_kinect_json(ak)
