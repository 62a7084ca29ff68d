"""Where the joints the measures need sit in each skeleton convention.

The measures name joints anatomically ("left_shoulder"); the geometry core's convention table
(clinic_app.geometry.conventions: BlazePose's 33 landmarks of the bundled backend, the Kinect
v2's 25 joints, ...) turns those names into array indices.
"""

from __future__ import annotations

from dataclasses import dataclass

from clinic_app.domain.errors import InvalidInput

#: The joints a measure may ask for.
JOINT_NAMES = (
    "nose",
    "left_shoulder", "right_shoulder",
    "left_elbow", "right_elbow",
    "left_wrist", "right_wrist",
    "left_hip", "right_hip",
    "left_knee", "right_knee",
    "left_ankle", "right_ankle",
)

#: Bones whose length is compared with the recorded height (fraction of stature,
#: Drillis & Contini 1966 segment proportions as tabulated by Winter, Biomechanics 2009).
BONE_STATURE_RATIO = {
    "upper_arm": (("left_shoulder", "left_elbow"), ("right_shoulder", "right_elbow"), 0.186),
    "forearm": (("left_elbow", "left_wrist"), ("right_elbow", "right_wrist"), 0.146),
    "thigh": (("left_hip", "left_knee"), ("right_hip", "right_knee"), 0.245),
    "shank": (("left_knee", "left_ankle"), ("right_knee", "right_ankle"), 0.246),
}


@dataclass(frozen=True)
class JointIndex:
    """Indices of the named joints in one convention's (J, 3) arrays."""

    convention: str
    index: dict[str, int]

    def __getitem__(self, name: str) -> int:
        return self.index[name]


#: Where a convention has no nose (Kinect v2), the head joint stands in for it.
_FALLBACKS = {"nose": ("head",)}


def joint_index(convention: str) -> JointIndex:
    """The indices of JOINT_NAMES in a skeleton convention of clinic_app.geometry.conventions.

    Raises InvalidInput for an unknown convention or one lacking a joint the measures need.
    """
    from clinic_app.geometry.conventions import get_convention

    conv = get_convention(convention)
    index: dict[str, int] = {}
    for name in JOINT_NAMES:
        for candidate in (name, *_FALLBACKS.get(name, ())):
            if conv.has(candidate):
                index[name] = conv.index(candidate)
                break
        else:
            raise InvalidInput(
                "The {conv_name} skeleton has no {name}, which the motor-skill measures need.",
                conv_name=conv.name, name=name.replace('_', ' ')
            )
    return JointIndex(convention=conv.name, index=index)
