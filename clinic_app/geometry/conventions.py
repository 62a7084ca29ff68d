"""Named joint sets (skeleton conventions), their bones, and mappings between them.

Every pose source names its joints differently and puts them at slightly different places in
the body. Comparisons (the paper's eq. 5 RMSE, stature, role assignment) go through one
*common* set of 15 joints. Where a source has no joint for a common one, the common joint is
the mean of two associated joints: the paper's rule for mismatched markers (its Fig. 3, "we had
to use the mean of two associated markers"). Pelvis and neck are formed that way for EVERY
convention (mean of the hips, mean of the shoulders), so that a skeleton's pelvis means the same
point whatever produced it.

Joint arrays are (..., J, D) with any D (2 for pixels, 3 for metres); missing joints are NaN.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cache

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.geometry.joint_sets import (
    AZURE_KINECT32,
    AZURE_KINECT32_BONES,
    BLAZEPOSE33,
    BODY25,
    BODY25B,
    BODY25B_OPENPOSE,
    CMU31,
    CMU_PARENTS,
    COCO17,
    CRMH_EXTRA,
    FACE_BONES,
    FEET_BONES,
    KINECT_V2,
    KINECT_V2_BONES,
    SMPL24,
    SMPL_PARENTS,
    TORSO_BONES,
)

#: The common joint set used for comparisons between conventions.
COMMON_JOINTS: tuple[str, ...] = (
    "pelvis",
    "neck",
    "head",
    "left_shoulder",
    "right_shoulder",
    "left_elbow",
    "right_elbow",
    "left_wrist",
    "right_wrist",
    "left_hip",
    "right_hip",
    "left_knee",
    "right_knee",
    "left_ankle",
    "right_ankle",
)

#: Upper-body subset of the common set (the paper compared upper-body joints).
UPPER_BODY_JOINTS: tuple[str, ...] = COMMON_JOINTS[:9]


def normalise_name(name: str) -> str:
    """A spelling-free key: 'RHip', 'right_hip', 'HipRight', 'Right Hip' all give 'r:hip'."""
    if re.match(r"^[LR][A-Z]", name):  # 'RHip', 'LShoulder' (TRC, CMU)
        return ("l:" if name[0] == "L" else "r:") + re.sub(r"[^a-z0-9]", "", name[1:].lower())
    key = re.sub(r"[^a-z0-9]", "", name.lower())
    for word, side in (("left", "l:"), ("right", "r:")):
        if key.startswith(word) and len(key) > len(word):
            return side + key[len(word) :]
        if key.endswith(word) and len(key) > len(word):
            return side + key[: -len(word)]
    return key


@dataclass(frozen=True)
class JointConvention:
    """A named joint order with its bones and its recipe for the common joint set.

    `common` maps each common joint to the joints of this convention whose mean forms it.
    `stature_ratio` is stature / (bone chain length), see geometry.stature: it belongs to the
    convention because each places its joints at different points of the body.
    """

    name: str
    joints: tuple[str, ...]
    bones: tuple[tuple[int, int], ...]
    common: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    stature_ratio: float = 1.115
    description: str = ""

    def __post_init__(self) -> None:
        keys = [normalise_name(j) for j in self.joints]
        if len(set(keys)) != len(keys):
            raise ValueError(f"convention {self.name} has duplicate joint names")
        object.__setattr__(self, "_keys", {k: i for i, k in enumerate(keys)})

    @property
    def num_joints(self) -> int:
        return len(self.joints)

    def index(self, name: str) -> int:
        """Index of a joint by any usual spelling ('RHip', 'right_hip', 'HipRight')."""
        try:
            return self._keys[normalise_name(name)]  # type: ignore[attr-defined]
        except KeyError:
            raise InvalidInput(
                "The joint '{name}' is not part of the {name2} skeleton.",
                name=name, name2=self.name,
                details=f"joints: {', '.join(self.joints)}",
            ) from None

    def has(self, name: str) -> bool:
        return normalise_name(name) in self._keys  # type: ignore[attr-defined]

    @property
    def left_right_pairs(self) -> tuple[tuple[int, int], ...]:
        """(left, right) index pairs, for mirroring a skeleton that came out swapped."""
        pairs = []
        for i, name in enumerate(self.joints):
            key = normalise_name(name)
            if key.startswith("l:"):
                other = self._keys.get("r:" + key[2:])  # type: ignore[attr-defined]
                if other is not None:
                    pairs.append((i, other))
        return tuple(pairs)

    @cache  # noqa: B019 - conventions are module-level singletons
    def mirror_permutation(self) -> np.ndarray:
        """Index array p such that joints[..., p, :] swaps every left joint with its right.

        The one source of left/right mirroring for every convention (swap repair, tracking,
        duplicate detection); read-only, shared by all callers.
        """
        perm = np.arange(self.num_joints)
        for left, right in self.left_right_pairs:
            perm[left], perm[right] = right, left
        perm.setflags(write=False)
        return perm

    @cache  # noqa: B019 - conventions are module-level singletons
    def common_matrix(self) -> np.ndarray:
        """(Jc, J) averaging matrix: common = M @ joints (rows sum to 1)."""
        mat = np.zeros((len(COMMON_JOINTS), self.num_joints))
        for row, cname in enumerate(COMMON_JOINTS):
            sources = self.common.get(cname, (cname,))
            idx = [self.index(s) for s in sources]
            mat[row, idx] = 1.0 / len(idx)
        return mat

    @cache  # noqa: B019 - conventions are module-level singletons
    def common_gather(self) -> np.ndarray:
        """(Jc, k) source indices per common joint, each row's sources tiled to a common length
        k (the lcm of the counts), so that a plain mean over axis 1 is each row's mean."""
        rows = [
            [self.index(s) for s in self.common.get(cname, (cname,))] for cname in COMMON_JOINTS
        ]
        k = math.lcm(*(len(r) for r in rows))
        return np.array([r * (k // len(r)) for r in rows], dtype=np.intp)

    def __hash__(self) -> int:
        return hash(self.name)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, JointConvention) and other.name == self.name


def _bones(joints: Sequence[str], pairs: Sequence[tuple[str, str]]) -> tuple[tuple[int, int], ...]:
    keys = {normalise_name(j): i for i, j in enumerate(joints)}
    return tuple((keys[normalise_name(a)], keys[normalise_name(b)]) for a, b in pairs)


def _limbs(prefix_l: str = "left_", prefix_r: str = "right_") -> list[tuple[str, str]]:
    out = []
    for p in (prefix_l, prefix_r):
        out += [
            (f"{p}shoulder", f"{p}elbow"),
            (f"{p}elbow", f"{p}wrist"),
            (f"{p}hip", f"{p}knee"),
            (f"{p}knee", f"{p}ankle"),
        ]
    return out


_HIPS = ("left_hip", "right_hip")
_SHOULDERS = ("left_shoulder", "right_shoulder")
_EARS = ("left_ear", "right_ear")
_BASE_COMMON = {"pelvis": _HIPS, "neck": _SHOULDERS}


def _parent_bones(parents: Sequence[int]) -> tuple[tuple[int, int], ...]:
    return tuple((p, i) for i, p in enumerate(parents) if p >= 0)


_CONVENTIONS: dict[str, JointConvention] = {}


def _register(conv: JointConvention) -> JointConvention:
    _CONVENTIONS[conv.name] = conv
    return conv


_register(
    JointConvention(
        "smpl24",
        SMPL24,
        _parent_bones(SMPL_PARENTS),
        {**_BASE_COMMON},
        description="SMPL's 24 joints from its joint regressor",
    )
)
_register(
    JointConvention(
        "crmh",
        SMPL24 + CRMH_EXTRA,
        _parent_bones(SMPL_PARENTS)
        + _bones(SMPL24 + CRMH_EXTRA, FACE_BONES + FEET_BONES[:2] + FEET_BONES[2:4]),
        {**_BASE_COMMON},
        description="SMPL-24 followed by CRMH's vertex joints (nose, eyes, ears, toes, heels)",
    )
)
_register(
    JointConvention(
        "blazepose33",
        BLAZEPOSE33,
        _bones(
            BLAZEPOSE33,
            _limbs()
            + TORSO_BONES
            + [
                ("nose", "left_eye"),
                ("nose", "right_eye"),
                ("left_eye", "left_ear"),
                ("right_eye", "right_ear"),
            ]
            + [(f"{s}_ankle", f"{s}_heel") for s in ("left", "right")]
            + [(f"{s}_heel", f"{s}_foot_index") for s in ("left", "right")]
            + [(f"{s}_wrist", f"{s}_index") for s in ("left", "right")],
        ),
        {**_BASE_COMMON, "head": _EARS},
        # Fitted on real video (tests/services/test_focal.py measures it again): the bundled
        # BlazePose backend over pose2sim/single_cam01.mp4 at 640 px long side, the man's world
        # landmarks in all 100 frames, median bone chain 1.420 m (5-95 %: 1.383-1.469); his
        # stature from the reference TRC with body25b's ratio, median 1.664 m; ratio
        # 1.664 / 1.420 = 1.17 (the anthropometric 1.115 read him 8 cm short).
        stature_ratio=1.17,
        description="MediaPipe BlazePose 33 landmarks (world landmarks hip-centred, metres)",
    )
)
_register(
    JointConvention(
        "coco17",
        COCO17,
        _bones(COCO17, _limbs() + TORSO_BONES + FACE_BONES),
        {**_BASE_COMMON, "head": _EARS},
        description="COCO keypoints (17)",
    )
)
_register(
    JointConvention(
        "body25",
        BODY25,
        _bones(
            BODY25,
            _limbs()
            + TORSO_BONES
            + FACE_BONES
            + FEET_BONES
            + [("neck", "nose"), ("mid_hip", "neck")],
        ),
        {**_BASE_COMMON, "head": _EARS},
        description="OpenPose BODY_25",
    )
)
_register(
    JointConvention(
        "body25b",
        BODY25B,
        _bones(
            BODY25B,
            _limbs()
            + TORSO_BONES
            + FEET_BONES
            + [
                ("neck", "head"),
                ("neck", "nose"),
                ("left_shoulder", "neck"),
                ("right_shoulder", "neck"),
            ],
        ),
        # No ears in the TRC: the head centre is taken between the nose and the head-top marker.
        {**_BASE_COMMON, "head": ("Nose", "Head")},
        # From the Pose2Sim reference (single_triangulated.trc): the head-top keypoint is at
        # most 1.60 m above the heels, + about 6 cm for heel-to-sole and crown, over a median
        # bone chain of 1.615 m. Uncertain by a few per cent (the man's height is not given).
        stature_ratio=1.03,
        description="OpenPose BODY_25B as written to TRC by Pose2Sim (21 markers)",
    )
)
_register(
    JointConvention(
        "body25b_openpose",
        BODY25B_OPENPOSE,
        _bones(
            BODY25B_OPENPOSE, _limbs() + TORSO_BONES + FACE_BONES + FEET_BONES + [("neck", "head")]
        ),
        {**_BASE_COMMON, "head": _EARS},
        description="OpenPose BODY_25B network output (25 keypoints)",
    )
)
_register(
    JointConvention(
        "kinect_v2",
        KINECT_V2,
        _bones(
            KINECT_V2,
            KINECT_V2_BONES,
        ),  # fmt: skip
        {**_BASE_COMMON, "head": ("Head",)},
        description="Kinect v2 body tracking (25 joints)",
    )
)
_register(
    JointConvention(
        "azure_kinect32",
        AZURE_KINECT32,
        _bones(
            AZURE_KINECT32,
            AZURE_KINECT32_BONES,
        ),  # fmt: skip
        {**_BASE_COMMON, "head": _EARS},
        description="Azure Kinect body tracking (32 joints)",
    )
)
_register(
    JointConvention(
        "cmu31",
        CMU31,
        _parent_bones(CMU_PARENTS),
        {**_BASE_COMMON, "head": ("Head",)},
        # fitted on 131_01.bvh's rest pose: head end site to toe 1.3697 m, bone chain 1.3036 m
        stature_ratio=1.0507,
        description="CMU mocap BVH skeleton (31 joints)",
    )
)
_register(
    JointConvention(
        "common",
        COMMON_JOINTS,
        _bones(
            COMMON_JOINTS,
            _limbs()
            + [
                ("pelvis", "neck"),
                ("neck", "head"),
                ("left_shoulder", "neck"),
                ("right_shoulder", "neck"),
            ]
            + [("pelvis", "left_hip"), ("pelvis", "right_hip")],
        ),
        {name: (name,) for name in COMMON_JOINTS},
        description="The common comparison set (15 joints; pelvis/neck = mean of hips/shoulders)",
    )
)


def convention_names() -> tuple[str, ...]:
    return tuple(_CONVENTIONS)


def get_convention(name: str | JointConvention) -> JointConvention:
    """The convention named `name` (e.g. 'blazepose33'); InvalidInput if unknown."""
    if isinstance(name, JointConvention):
        return name
    try:
        return _CONVENTIONS[name]
    except KeyError:
        raise InvalidInput(
            "Unknown skeleton convention '{name}'.", name=name,
            details=f"known: {', '.join(_CONVENTIONS)}",
        ) from None


def to_common(joints: np.ndarray, src: str | JointConvention) -> np.ndarray:
    """(..., J, D) joints of `src` -> (..., 15, D) common joints (means where the rule says).

    A common joint formed from a NaN source joint is NaN (never silently half a joint).
    """
    conv = get_convention(src)
    joints = np.asarray(joints, dtype=np.float64)
    if joints.shape[-2] != conv.num_joints:
        raise InvalidInput(
            "A {conv_name} skeleton has {num_joints} joints, but this one has {shape}.",
            conv_name=conv.name, num_joints=conv.num_joints, shape=joints.shape[-2],
        )
    gather = conv.common_gather()
    # NaN-propagating mean over each row's (tiled) sources: a NaN source gives a NaN joint
    return joints[..., gather, :].mean(axis=-2)


def map_joints(
    joints: np.ndarray, src: str | JointConvention, dst: str | JointConvention
) -> np.ndarray:
    """(..., Js, D) of `src` -> (..., Jd, D) of `dst`; joints `dst` has and `src` cannot form are NaN.

    Goes by name first (same joint in both), then through the common set (means of two joints,
    e.g. a body25 'neck' is taken as the mean of the shoulders when mapping from COCO).
    """
    s, d = get_convention(src), get_convention(dst)
    joints = np.asarray(joints, dtype=np.float64)
    if s == d:
        return joints.copy()
    common = to_common(joints, s)
    out = np.full(joints.shape[:-2] + (d.num_joints, joints.shape[-1]), np.nan)
    common_index = {normalise_name(n): i for i, n in enumerate(COMMON_JOINTS)}
    for j, name in enumerate(d.joints):
        if s.has(name):
            out[..., j, :] = joints[..., s.index(name), :]
        elif normalise_name(name) in common_index:
            out[..., j, :] = common[..., common_index[normalise_name(name)], :]
    return out
