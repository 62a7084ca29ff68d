"""`clinic-app cameras|focal|tracks` end to end, in-process through the real entry point, on a
real SQLite file; bad input gives its sentence, exit code 2, and stores nothing."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tests.conftest import shared_file


def run_json(cli, *argv: str):
    code, out, err = cli(*argv, "--json")
    assert code == 0, err
    return json.loads(out)


def refused(cli, *argv: str, message: str) -> None:
    code, out, err = cli(*argv)
    assert code == 2, (out, err)
    assert message in err, err


CAL = "pose2sim/calibration.toml"


def test_cameras_add_list_show(cli):
    code, out, _ = cli("cameras", "add", "room 2", "--size", "640x480", "--fx", "600", "--fy",
                       "601", "--cx", "320", "--cy", "240")
    assert code == 0 and "Added camera 1 'room 2' with intrinsics (typed in)" in out
    cam = run_json(cli, "cameras", "add", "cam01", "--from-pose2sim", str(shared_file(CAL)),
                   "--camera", "cam_01")
    assert cam["intrinsics"]["fx"] == pytest.approx(1681.245, abs=0.01)
    assert cam["width"] == 1088 and len(cam["distortion"]) == 4
    assert run_json(cli, "cameras", "add", "phone")["intrinsics"] is None

    listed = run_json(cli, "cameras", "list")
    assert [c["name"] for c in listed] == ["cam01", "phone", "room 2"]  # by name
    code, out, _ = cli("cameras", "list")
    assert code == 0 and out.split()[:4] == ["id", "name", "kind", "image"] and "1681.245" in out
    shown = run_json(cli, "cameras", "show", "cam01")
    assert shown["camera"]["id"] == 2 and shown["focal_models"] == []
    code, out, _ = cli("cameras", "show", "2")
    assert code == 0 and "cam01" in out and "focal models:" in out


def _cameras(cli) -> list:
    return run_json(cli, "cameras", "list")


def test_cameras_add_refuses_bad_input_and_stores_nothing(cli, tmp_path):
    cli("cameras", "add", "taken")
    before = _cameras(cli)
    refused(cli, "cameras", "add", "taken", message="A camera named 'taken' already exists")
    refused(cli, "cameras", "add", "x", "--fx", "600", message="need all of --fx, --fy, --cx, --cy")
    refused(cli, "cameras", "add", "x", "--size", "640by480",
            message="image size as two whole numbers like 1920x1080")
    refused(cli, "cameras", "add", "x", "--size", "640x480", "--fx", "600", "--fy", "600",
            "--cx", "900", "--cy", "240", message="principal point (cx, cy) must lie inside")
    refused(cli, "cameras", "add", "x", "--from-pose2sim", str(shared_file(CAL)),
            message="describes 4 cameras")
    refused(cli, "cameras", "add", "x", "--from-pose2sim", str(shared_file(CAL)), "--camera",
            "cam_09", message="no camera 'cam_09'")
    refused(cli, "cameras", "add", "x", "--from-pose2sim", str(tmp_path / "absent.toml"),
            message="cannot be read")
    refused(cli, "cameras", "add", "x", "--camera", "cam_01", message="give the file too")
    blank = tmp_path / "blank.png"
    import cv2

    cv2.imwrite(str(blank), np.full((120, 160), 255, np.uint8))
    refused(cli, "cameras", "add", "x", "--checkerboard", str(blank), str(blank), str(blank),
            message="found in 0 of 3 photos")
    refused(cli, "cameras", "show", "nope", message="There is no camera 'nope'")
    assert _cameras(cli) == before


def _checkerboard_photos(folder, k: np.ndarray, size: tuple[int, int]) -> list[str]:
    """A 9 x 6 inner-corner board of 25 mm squares photographed by camera `k` from 5 poses."""
    import cv2

    sq, margin = 40, 40  # texture px per square, white border px
    texture = np.full((7 * sq + 2 * margin, 10 * sq + 2 * margin), 255, np.uint8)
    for r in range(7):
        for c in range(10):
            if (r + c) % 2 == 0:
                y, x = margin + r * sq, margin + c * sq
                texture[y:y + sq, x:x + sq] = 0
    a = 0.025 / sq  # metres per texture px; inner corner (0, 0) at texture px margin + sq
    tex_to_board = np.array([[a, 0, -a * (margin + sq)], [0, a, -a * (margin + sq)], [0, 0, 1]])
    centre = np.array([4 * 0.025, 2.5 * 0.025, 0.0])
    paths = []
    for i, (rx, ry) in enumerate([(0.0, 0.0), (0.45, 0.0), (-0.4, 0.2), (0.0, 0.5), (0.3, -0.45)]):
        rot, _ = cv2.Rodrigues(np.array([rx, ry, 0.1 * i]))
        t = -rot @ centre + np.array([0.0, 0.0, 0.55])
        h = k @ np.column_stack([rot[:, 0], rot[:, 1], t]) @ tex_to_board
        photo = cv2.warpPerspective(texture, h, size, borderValue=255)
        path = folder / f"board{i}.png"
        cv2.imwrite(str(path), photo)
        paths.append(str(path))
    return paths


def test_cameras_add_from_checkerboard_photos(cli, tmp_path):
    k = np.array([[600.0, 0, 320], [0, 600.0, 240], [0, 0, 1]])
    photos = _checkerboard_photos(tmp_path, k, (640, 480))
    code, out, err = cli("cameras", "add", "board cam", "--checkerboard", *photos, "--board", "9x6",
                         "--square-mm", "25")
    assert code == 0, err
    assert "checkerboard in 5 photos" in out
    cam = run_json(cli, "cameras", "show", "board cam")["camera"]
    assert cam["intrinsics"]["fx"] == pytest.approx(600, rel=0.02)
    assert cam["intrinsics"]["cy"] == pytest.approx(240, abs=10)
    assert (cam["width"], cam["height"]) == (640, 480)


#: The paper's line with about 1 px of noise, and a mistyped sample (line 7).
SAMPLES = ("height_m,depth_m,focal_px\n1.10,2.0,316.95\n1.20,2.3,331.49\n1.41,2.2,367.63\n"
           "1.62,1.9,401.07\n1.75,2.5,424.25\n1.30,3.0,520\n1.50,2.1,381.54\n")


def test_focal_derive_fit_list_show_activate(cli, tmp_path):
    cli("cameras", "add", "cam01", "--from-pose2sim", str(shared_file(CAL)), "--camera", "cam_01")
    code, out, err = cli("focal", "derive", "cam01")
    assert code == 0, err
    assert "Stored focal model 2 'cam01 intrinsics (blazepose)'" in out and "(active)" in out
    derived = run_json(cli, "focal", "show", "2")[0]
    assert derived["fit_method"] == "intrinsics" and derived["camera_id"] == 1
    assert derived["slope"] > 5 * 164.47 and derived["intercept"] == 0

    csv = tmp_path / "samples.csv"
    csv.write_text(SAMPLES)
    code, out, err = cli("focal", "fit", str(csv), "--name", "paper again")
    assert code == 0, err
    assert "f = 163.89 px/m x height + 136.04 px" in out and "inliers 6 of 7" in out
    table = out.splitlines()
    assert any("samples.csv line 7" in line and line.rstrip().endswith("no") for line in table)
    result = run_json(cli, "focal", "fit", str(csv), "--name", "plain", "--loss", "plain",
                      "--camera", "cam01", "--inactive")
    assert result["model"]["camera_id"] == 1 and result["model"]["active"] is False
    assert [s["inlier"] for s in result["samples"]] == [True] * 5 + [False, True]
    assert result["slope"] == pytest.approx(164.47, abs=1.0) and result["loss"] == "plain"

    models = run_json(cli, "focal", "list")
    assert [(m["id"], m["active"]) for m in models] == [(1, False), (2, True), (3, True), (4, False)]
    code, out, _ = cli("focal", "activate", "1")
    assert code == 0 and "now active for every camera" in out
    assert [m["active"] for m in run_json(cli, "focal", "list")] == [True, True, False, False]
    code, out, _ = cli("focal", "activate", "4")
    assert code == 0 and "now active for camera 1" in out
    assert [m["active"] for m in run_json(cli, "focal", "list")] == [True, False, False, True]
    code, out, _ = cli("focal", "list")
    assert code == 0 and "slope (px/m)" in out.splitlines()[0] and "intrinsics" in out


@pytest.mark.parametrize("content, message", [
    ("height,depth,f\n1.1,2,300\n", "needs a header row with the columns height_m, depth_m"),
    ("height_m,depth_m,focal_px\n1.1,2,abc\n", "line 2: the focal length 'abc' is not a number"),
    ("height_m,depth_m,focal_px\n1.1,2,300\n1.1,2.5,300\n", "two people of different heights"),
    ("height_m,depth_m,focal_px\n1.1,40,300\n1.5,2,300\n", "depth of 40 m is outside"),
    ("height_m,depth_m,focal_px\n", "holds no samples"),
])
def test_focal_fit_refuses_bad_csv_and_stores_nothing(cli, tmp_path, content, message):
    csv = tmp_path / "bad.csv"
    csv.write_text(content)
    before = run_json(cli, "focal", "list")
    refused(cli, "focal", "fit", str(csv), "--name", "bad", message=message)
    assert run_json(cli, "focal", "list") == before


def test_focal_refuses_unknown_things_and_missing_intrinsics(cli, tmp_path):
    cli("cameras", "add", "phone", "--size", "1080x1920")
    before = run_json(cli, "focal", "list")
    refused(cli, "focal", "derive", "phone", message="The camera 'phone' has no intrinsics")
    refused(cli, "focal", "derive", "nope", message="There is no camera 'nope'")
    refused(cli, "focal", "show", "7", message="There is no focal model 7")
    refused(cli, "focal", "activate", "x", message="A focal model id is a number")
    refused(cli, "focal", "fit", str(tmp_path / "absent.csv"), "--name", "n",
            message="does not exist")
    csv = tmp_path / "s.csv"
    csv.write_text(SAMPLES)
    refused(cli, "focal", "fit", str(csv), "--name", "n", "--camera", "nope",
            message="There is no camera 'nope'")
    assert run_json(cli, "focal", "list") == before


@pytest.mark.slow
def test_tracks_of_a_processed_run_and_the_intrinsics_focal_model(cli):
    """A short real run filmed by a calibrated camera: CRMH-p used the model its intrinsics
    imply; its tracks are listed and a role is set by hand, then given back to the cues."""
    cli("cameras", "add", "cam01", "--from-pose2sim", str(shared_file(CAL)), "--camera", "cam_01")
    cli("patients", "add", "C1", "--role", "child")
    cli("heights", "add", "C1", "1.10", "--date", "2024-01-01")
    cli("patients", "add", "T1", "--role", "therapist")
    cli("heights", "add", "T1", "1.66", "--date", "2024-01-01")
    session = run_json(cli, "sessions", "add", "C1", "--therapist", "T1", "--date", "2024-02-01")[0]
    rec = run_json(cli, "recordings", "import", str(session["id"]),
                   str(shared_file("pose2sim/multi_cam01.mp4")), "--camera", "cam01")[0]
    assert rec["camera_id"] == 1
    run = run_json(cli, "process", str(rec["id"]), "--max-frames", "12", "--max-long-side",
                   "640", "--no-filter", "--swap-window", "0.1", "--quiet")[0]
    used = run["parameters"]["placement"]["focal_model"]
    assert used["source"] == "intrinsics" and used["fit_method"] == "intrinsics"
    assert used["slope"] > 5 * 164.47 and used["id"] is None

    tracks = run_json(cli, "tracks", "list", str(run["id"]))
    assert len(tracks) >= 2 and all(t["frames_valid"] > 0 for t in tracks)
    first = tracks[0]["track_id"]
    code, out, _ = cli("tracks", "list", str(run["id"]))
    assert code == 0 and out.split()[:5] == ["track", "role", "suggested", "cue", "confidence"]
    assert all(t["confirmed"] is False and 0.0 <= t["role_confidence"] <= 1.0 for t in tracks)
    assert all(t["suggested_role"] == t["role"] and t["role_reason"] for t in tracks)
    code, out, err = cli("tracks", "set-role", str(run["id"]), str(first), "child")
    assert code == 0 and "role set to child by hand" in out
    # the people are placed again with the corrected heights, as a new run derived from it
    derived = int(out.split(" as run ")[1].split(";")[0])
    assert derived != run["id"]
    moved = {t["track_id"]: t for t in run_json(cli, "tracks", "list", str(derived))}
    assert moved[first]["role"] == "child" and moved[first]["manual_role"] == "child"
    after = {t["track_id"]: t for t in run_json(cli, "tracks", "list", str(run["id"]))}
    assert after[first]["role"] == "child" and after[first]["manual_role"] == "child"
    history = run_json(cli, "patients", "history", "C1")
    assert history[-1]["entity"] == "track_role"
    back = run_json(cli, "tracks", "set-role", str(run["id"]), str(first), "auto")[0]
    assert back["manual_role"] is None and back["confirmed"] is False
    assert back.pop("new_run_id") > derived  # the new run's id, also in --json
    other = run_json(cli, "tracks", "set-role", str(run["id"]), str(first), "other",
                     "--no-replace")[0]
    assert other["role"] == "other" and other["confirmed"] and other["new_run_id"] is None
    run_json(cli, "tracks", "set-role", str(run["id"]), str(first), "auto", "--no-replace")

    refused(cli, "tracks", "list", "99", message="There is no processing run 99")
    refused(cli, "tracks", "set-role", "99", "1", "child", message="There is no processing run 99")
    refused(cli, "tracks", "set-role", str(run["id"]), "77", "child",
            message=f"Run {run['id']} has no tracked person 77")
    refused(cli, "tracks", "set-role", str(run["id"]), "one", "child",
            message="A track id is a number")
    with pytest.raises(SystemExit) as exc:  # argparse refuses an unknown role itself
        cli("tracks", "set-role", str(run["id"]), str(first), "parent")
    assert exc.value.code == 2
    final = {t["track_id"]: t for t in run_json(cli, "tracks", "list", str(run["id"]))}
    assert final[first] == back  # the refusals changed nothing
