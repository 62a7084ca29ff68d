"""Skeleton conventions: names, bones, mirroring and the mappings through the common set."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.domain.errors import InvalidInput
from clinic_app.geometry.conventions import (
    COMMON_JOINTS,
    convention_names,
    get_convention,
    map_joints,
    normalise_name,
    to_common,
)
from tests.conftest import shared_file

REQUIRED = (
    "smpl24",
    "crmh",
    "blazepose33",
    "coco17",
    "body25",
    "body25b",
    "kinect_v2",
    "azure_kinect32",
    "common",
)
SIZES = {
    "smpl24": 24,
    "blazepose33": 33,
    "coco17": 17,
    "body25": 25,
    "body25b": 21,
    "kinect_v2": 25,
    "azure_kinect32": 32,
    "common": 15,
}


@pytest.mark.parametrize("name", REQUIRED)
def test_every_convention_is_well_formed(name: str) -> None:
    conv = get_convention(name)
    if name in SIZES:
        assert conv.num_joints == SIZES[name]
    for a, b in conv.bones:
        assert 0 <= a < conv.num_joints and 0 <= b < conv.num_joints and a != b
    perm = conv.mirror_permutation()
    np.testing.assert_array_equal(perm[perm], np.arange(conv.num_joints))
    assert len(conv.left_right_pairs) >= 6  # shoulders, elbows, wrists, hips, knees, ankles
    m = conv.common_matrix()
    np.testing.assert_allclose(m.sum(1), 1.0)


def test_spellings_resolve_to_one_joint() -> None:
    assert normalise_name("RHip") == normalise_name("right_hip") == normalise_name("HipRight")
    assert get_convention("kinect_v2").index("left_shoulder") == 4
    assert get_convention("body25b").index("left_wrist") == 20
    with pytest.raises(InvalidInput, match="not part of the coco17"):
        get_convention("coco17").index("spine_base")
    with pytest.raises(InvalidInput, match="Unknown skeleton convention"):
        get_convention("h36m17")


def test_pelvis_and_neck_are_means_of_two_joints_in_every_convention() -> None:
    rng = np.random.default_rng(0)
    for name in convention_names():
        if name == "common":  # already holds the means
            continue
        conv = get_convention(name)
        joints = rng.normal(size=(3, conv.num_joints, 3))
        common = to_common(joints, name)
        lh, rh = conv.index("left_hip"), conv.index("right_hip")
        np.testing.assert_allclose(common[:, 0], (joints[:, lh] + joints[:, rh]) / 2)
        ls, rs = conv.index("left_shoulder"), conv.index("right_shoulder")
        np.testing.assert_allclose(common[:, 1], (joints[:, ls] + joints[:, rs]) / 2)
        ci = COMMON_JOINTS.index("right_knee")
        np.testing.assert_allclose(common[:, ci], joints[:, conv.index("right_knee")])


def test_map_joints_forms_missing_joints_and_leaves_the_rest_nan() -> None:
    coco = np.arange(17 * 2, dtype=float).reshape(17, 2)
    body25 = map_joints(coco, "coco17", "body25")
    conv = get_convention("body25")
    np.testing.assert_allclose(body25[conv.index("neck")], (coco[5] + coco[6]) / 2)
    np.testing.assert_allclose(body25[conv.index("mid_hip")], np.full(2, np.nan))
    np.testing.assert_allclose(body25[conv.index("left_ear")], coco[3])
    assert np.isnan(body25[conv.index("left_heel")]).all()
    # a NaN source joint gives NaN, never half a joint
    coco[5] = np.nan
    assert np.isnan(to_common(coco, "coco17")[1]).all()
    with pytest.raises(InvalidInput, match="has 17 joints"):
        to_common(np.zeros((16, 3)), "coco17")


def test_mirroring_swaps_sides() -> None:
    conv = get_convention("blazepose33")
    joints = np.zeros((33, 3))
    joints[conv.index("left_wrist"), 0] = 1.0
    mirrored = joints[conv.mirror_permutation()]
    assert (
        mirrored[conv.index("right_wrist"), 0] == 1.0
        and mirrored[conv.index("left_wrist"), 0] == 0.0
    )


def test_body25b_matches_the_reference_trc_header() -> None:
    path = shared_file("pose2sim/single_triangulated.trc")
    header = path.read_text().splitlines()[3].split("\t")
    names = [h for h in header[2:] if h.strip()]
    assert tuple(names) == get_convention("body25b").joints
