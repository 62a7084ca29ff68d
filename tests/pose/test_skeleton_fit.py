"""Fitted placement recovers a known skeleton's 3D from its own noisy projection (CMU motion)."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.domain.errors import FittingError, InvalidInput
from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.geometry.anthropometry import (
    ADULT_FRACTIONS,
    BONE_GROUP,
    FIT_JOINTS,
    FIT_PARENTS,
    proportions_for,
    stature_of,
)
from clinic_app.pose.skeleton_fit import fit_skeleton, to_convention
from tests.conftest import shared_file

CAMERA = CameraIntrinsics(1060.0, 1060.0, 958.2, 534.6, 1920, 1080)
#: fit joint -> CMU joint giving its direction from its parent
_CMU = {
    "left_hip": "LeftHip", "right_hip": "RightHip", "left_knee": "LeftKnee",
    "right_knee": "RightKnee", "left_ankle": "LeftAnkle", "right_ankle": "RightAnkle",
    "left_toe": "LeftToe", "right_toe": "RightToe", "left_shoulder": "LeftShoulder",
    "right_shoulder": "RightShoulder", "left_elbow": "LeftElbow", "right_elbow": "RightElbow",
    "left_wrist": "LeftWrist", "right_wrist": "RightWrist", "head": "Head",
}  # fmt: skip


def _truth(height_m: float, frames: int = 40, depth_m: float = 2.5) -> np.ndarray:
    """(F, 20, 3) the CMU walk retargeted onto the fit skeleton of a person of `height_m`."""
    from clinic_app.io.bvh import CMU_METRES_PER_UNIT, read_bvh

    motion = read_bvh(shared_file("cmu_bvh/131_01.bvh"))
    names = motion.joint_names
    pos = motion.forward_kinematics(CMU_METRES_PER_UNIT, frames=np.arange(0, 3 * frames, 3))
    pos = pos * np.array([1.0, -1.0, -1.0])  # Y up -> y down (camera axes), right-handed
    cmu = {n: pos[:, names.index(n)] for n in names}
    joint = {"pelvis": (cmu["LeftHip"] + cmu["RightHip"]) / 2,
             "neck": (cmu["LeftShoulder"] + cmu["RightShoulder"]) / 2}  # fmt: skip
    for fit_name, cmu_name in _CMU.items():
        joint[fit_name] = cmu[cmu_name]
    up = joint["neck"] - joint["pelvis"]
    right = joint["right_hip"] - joint["left_hip"]
    forward = np.cross(up, right)
    forward /= np.linalg.norm(forward, axis=-1, keepdims=True)
    lengths = proportions_for(height_m).per_joint()
    out = np.zeros((len(up), len(FIT_JOINTS), 3))
    out[:, 0] = [0.3, 0.0, depth_m]
    for j in range(1, len(FIT_JOINTS)):
        name, parent = FIT_JOINTS[j], FIT_PARENTS[j]
        if name in ("right_hip", "right_shoulder"):
            d = -(out[:, j - 1] - out[:, parent])  # mirrored: pelvis/neck stay midpoints
        elif name in joint:
            d = joint[name] - joint[FIT_JOINTS[parent]]
        elif name.endswith("heel"):
            d = -forward + np.array([0.0, 0.3, 0.0])
        elif name == "nose":
            d = forward - 0.2 * up / np.linalg.norm(up, axis=-1, keepdims=True)
        else:  # neck: up the trunk
            d = up
        d = d / np.linalg.norm(d, axis=-1, keepdims=True)
        out[:, j] = out[:, parent] + lengths[j] * d
    return out


def _project(points: np.ndarray) -> np.ndarray:
    from clinic_app.geometry.projection import project_points

    return project_points(points, CAMERA)


@pytest.mark.parametrize("height_m", [1.05, 1.75])
def test_recovers_a_known_skeleton_from_its_noisy_projection(height_m):
    """3 px of 2D noise, a backend body 4 cm off per joint and a first guess 0.3 m too far:
    joints within 5 cm RMSE, the root within 5 cm of depth, bones exactly constant."""
    rng = np.random.default_rng(1)
    truth = _truth(height_m)
    kp = _project(truth) + rng.normal(scale=3.0, size=truth.shape[:-1] + (2,))
    conf = np.ones(kp.shape[:-1])
    body = truth - truth[:, :1] + rng.normal(scale=0.04, size=truth.shape)
    guess = truth[:, 0] + np.array([0.05, -0.05, 0.3])
    fit = fit_skeleton(kp, conf, body, "fit20", CAMERA, height_m, guess, fps=40.0)
    err = np.linalg.norm(fit.joints_m - truth, axis=-1)
    assert np.sqrt((err**2).mean()) < 0.05, np.sqrt((err**2).mean())
    assert np.abs(fit.joints_m[:, 0, 2] - truth[:, 0, 2]).mean() < 0.05
    assert np.median(fit.reprojection_px) < 5.0
    bones = np.linalg.norm(fit.joints_m[:, 1:] - fit.joints_m[:, list(FIT_PARENTS[1:])], axis=-1)
    assert np.ptp(bones, axis=0).max() < 1e-5  # constant over the frames (float32)
    true_bones = proportions_for(height_m).per_joint()[1:]
    long = [FIT_JOINTS.index(n) - 1 for n in ("left_knee", "left_ankle", "neck", "left_elbow",
                                               "left_wrist")]  # fmt: skip
    assert np.allclose(bones[0, long], true_bones[long], rtol=0.05), bones[0] / true_bones
    # short bones (heel 3-4 cm, face) are a few pixels long: within 20 %
    assert np.allclose(bones[0], true_bones, rtol=0.2), bones[0] / true_bones
    for j, group in BONE_GROUP.items():
        assert bones[0, j - 1] == pytest.approx(fit.lengths_m[group], rel=1e-5)


def test_the_backend_body_decides_which_way_a_limb_points_in_depth():
    """With a perfect projection, a bone towards or away from the camera looks the same:
    the fit follows the backend's depth order, not its mirror image."""
    truth = _truth(1.62)
    kp = _project(truth)
    fit = fit_skeleton(kp, np.ones(kp.shape[:-1]), truth - truth[:, :1], "fit20", CAMERA, 1.62,
                       truth[:, 0], fps=40.0)  # fmt: skip
    assert np.sqrt((np.linalg.norm(fit.joints_m - truth, axis=-1) ** 2).mean()) < 0.02


def test_child_proportions_add_up_to_the_stature():
    assert stature_of(ADULT_FRACTIONS) == pytest.approx(1.0, abs=0.005)
    child, adult = proportions_for(1.0), proportions_for(1.75)
    assert child.lengths_m["thigh"] / 1.0 < adult.lengths_m["thigh"] / 1.75  # shorter legs
    assert child.lengths_m["neck"] / 1.0 > adult.lengths_m["neck"] / 1.75  # larger head
    with pytest.raises(InvalidInput, match="metres"):
        proportions_for(170.0)


def test_nothing_to_fit_gives_a_sentence():
    kp = np.zeros((3, 20, 2))
    with pytest.raises(FittingError, match="no frame has a usable 2D joint"):
        fit_skeleton(kp, np.zeros((3, 20)), np.zeros((3, 20, 3)), "fit20", CAMERA, 1.7,
                     np.ones((3, 3)))  # fmt: skip
    with pytest.raises(InvalidInput, match="does not know the coco17"):
        fit_skeleton(np.zeros((3, 17, 2)), np.ones((3, 17)), np.zeros((3, 17, 3)), "coco17",
                     CAMERA, 1.7, np.ones((3, 3)))  # fmt: skip


def test_joints_the_skeleton_does_not_fit_follow_their_nearest_fitted_joint():
    """BlazePose's ears and fingers keep their offsets from the fitted head and wrists."""
    from clinic_app.geometry.joint_sets import BLAZEPOSE33
    from clinic_app.pose.skeleton_fit import FIT_SOURCES

    truth = _truth(1.7, frames=2)
    i = BLAZEPOSE33.index
    body = np.zeros((2, 33, 3))
    for name, (src, *_rest) in FIT_SOURCES["blazepose33"].items():
        body[:, i(src)] = truth[:, FIT_JOINTS.index(name)]
    head = truth[:, FIT_JOINTS.index("head")]
    body[:, i("left_ear")], body[:, i("right_ear")] = head + [0.07, 0, 0], head - [0.07, 0, 0]
    for n in BLAZEPOSE33:
        if "eye" in n or "mouth" in n:
            body[:, i(n)] = head + [0.0, 0.02, -0.08]
    for side in ("left", "right"):
        for finger in ("index", "pinky", "thumb"):
            body[:, i(f"{side}_{finger}")] = truth[:, FIT_JOINTS.index(f"{side}_wrist")] + 0.06
    fit = truth + np.array([0.1, 0.2, 0.3])  # the fitted skeleton: elsewhere
    out = to_convention(fit, body, "blazepose33")
    assert np.allclose(out[:, i("left_knee")], fit[:, FIT_JOINTS.index("left_knee")])
    ears = out[:, [i("left_ear"), i("right_ear")]].mean(axis=1)
    assert np.allclose(ears, fit[:, FIT_JOINTS.index("head")])
    assert np.allclose(out[:, i("right_pinky")], fit[:, FIT_JOINTS.index("right_wrist")] + 0.06)
    assert np.allclose(out[:, i("left_eye")], fit[:, FIT_JOINTS.index("head")] + [0, 0.02, -0.08])
