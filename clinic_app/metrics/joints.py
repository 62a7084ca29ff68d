"""Where the joints the measures need sit in each skeleton convention.

The measures name joints anatomically ("left_shoulder"); this table maps those names to indices
of the conventions that reach the measures: BlazePose's 33 landmarks (the bundled backend) and
the Kinect v2's 25 joints (imported recordings). `clinic_app.geometry.conventions` is asked for
any other convention it knows.
"""

from __future__ import annotations

from dataclasses import dataclass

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

_BLAZEPOSE33 = {
    "nose": 0,
    "left_shoulder": 11, "right_shoulder": 12,
    "left_elbow": 13, "right_elbow": 14,
    "left_wrist": 15, "right_wrist": 16,
    "left_hip": 23, "right_hip": 24,
    "left_knee": 25, "right_knee": 26,
    "left_ankle": 27, "right_ankle": 28,
}

# Kinect v2 JointType order (SpineBase 0 ... ThumbRight 24); "nose" is its Head joint.
_KINECT_V2 = {
    "nose": 3,
    "left_shoulder": 4, "right_shoulder": 8,
    "left_elbow": 5, "right_elbow": 9,
    "left_wrist": 6, "right_wrist": 10,
    "left_hip": 12, "right_hip": 16,
    "left_knee": 13, "right_knee": 17,
    "left_ankle": 14, "right_ankle": 18,
}

_TABLES: dict[str, dict[str, int]] = {
    "blazepose33": _BLAZEPOSE33,
    "mediapipe33": _BLAZEPOSE33,
    "kinect_v2": _KINECT_V2,
    "kinect_v2_25": _KINECT_V2,
    "kinectv2": _KINECT_V2,
}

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


def _from_geometry(convention: str) -> dict[str, int] | None:
    """Ask the geometry core's convention table, if it knows this convention by joint names."""
    try:
        from clinic_app.geometry.conventions import get_convention  # type: ignore[attr-defined]
    except ImportError:
        return None
    try:
        conv = get_convention(convention)
    except Exception:  # noqa: BLE001 - an unknown name there is an unknown name here
        return None
    names = getattr(conv, "joint_names", None) or getattr(conv, "names", None)
    if not names:
        return None
    lookup = {str(n).lower(): i for i, n in enumerate(names)}
    found = {name: lookup[name] for name in JOINT_NAMES if name in lookup}
    return found if len(found) == len(JOINT_NAMES) else None


def joint_index(convention: str) -> JointIndex:
    """The indices of JOINT_NAMES for a skeleton convention; ValueError if unknown."""
    key = convention.lower()
    table = _TABLES.get(key) or _from_geometry(convention)
    if table is None:
        raise ValueError(
            f"the skeleton convention {convention!r} has no joint table for the measures"
        )
    return JointIndex(convention=key, index=dict(table))
