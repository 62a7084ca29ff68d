"""The kinematic skeleton that `fitted` placement fits, and its bone lengths from a stature.

Twenty joints in a tree rooted at the pelvis (the midpoint of the hip joints), each bone a
segment of constant length. Lengths are fractions of the stature H from anthropometric segment
tables (Drillis & Contini 1966, as tabulated by Winter, "Biomechanics and Motor Control of
Human Movement", Fig. 4.1): thigh 0.245 H, shank 0.246 H, ankle height 0.039 H, hip to
shoulder 0.288 H, shoulder breadth 0.259 H, upper arm 0.186 H, forearm 0.146 H, foot 0.152 H.
Children are not scaled adults: relative to stature their legs are shorter and their head larger
(Snyder et al. 1977, "Anthropometry of infants, children and youths"; at about 0.85 m of
stature the legs are some 18 % shorter and the head some 45 % larger relative to H than in an
adult, converging to adult proportions by about 1.6 m). The lengths are renormalised so that the
standing chain (floor to ankle, shank, thigh, trunk, neck to ear, ear to vertex) adds up to H,
which fixes the skeleton's metric scale: in one view depth and size trade against each other,
and the recorded height is what breaks the tie.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clinic_app.domain.errors import InvalidInput

#: Joints of the fitted skeleton (names as in the common set where one exists).
FIT_JOINTS: tuple[str, ...] = (
    "pelvis", "left_hip", "right_hip", "left_knee", "right_knee", "left_ankle", "right_ankle",
    "left_heel", "right_heel", "left_toe", "right_toe", "neck", "left_shoulder",
    "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist", "head", "nose",
)  # fmt: skip
#: Parent of each joint (-1: the root). Joint j's bone is (FIT_PARENTS[j], j).
FIT_PARENTS: tuple[int, ...] = (-1, 0, 0, 1, 2, 3, 4, 5, 6, 5, 6, 0, 11, 11, 12, 13, 14, 15, 11, 18)
#: Bone groups sharing one length (left and right alike): joint index -> group name.
BONE_GROUP: dict[int, str] = {
    1: "hip", 2: "hip", 3: "thigh", 4: "thigh", 5: "shank", 6: "shank", 7: "heel", 8: "heel",
    9: "foot", 10: "foot", 11: "trunk", 12: "shoulder", 13: "shoulder", 14: "upper_arm",
    15: "upper_arm", 16: "forearm", 17: "forearm", 18: "neck", 19: "face",
}  # fmt: skip
GROUPS: tuple[str, ...] = tuple(dict.fromkeys(BONE_GROUP.values()))
#: Adult lengths as fractions of stature. "hip" is half the distance between the hip joints
#: as 2D pose models mark them (a little wider than the hip joint centres), "neck" runs from the
#: shoulder midpoint to the midpoint of the ears, "face" from there to the nose.
ADULT_FRACTIONS: dict[str, float] = {
    "hip": 0.060, "thigh": 0.245, "shank": 0.246, "heel": 0.042, "foot": 0.115, "trunk": 0.288,
    "shoulder": 0.110, "upper_arm": 0.186, "forearm": 0.146, "neck": 0.112, "face": 0.055,
}  # fmt: skip
#: Floor to ankle joint, and ear level to the top of the head (fractions of stature).
ANKLE_HEIGHT, EAR_TO_VERTEX = 0.039, 0.069
#: Groups in the standing chain from the ankle up to the ears.
STATURE_CHAIN: tuple[str, ...] = ("shank", "thigh", "trunk", "neck")
_LEG, _HEAD = ("thigh", "shank", "heel", "foot"), ("neck", "face")


def child_factors(height_m: float) -> tuple[float, float]:
    """(leg, head) length factors relative to adult proportions for a person of this stature."""
    xs = [0.85, 1.05, 1.41, 1.62]
    return (
        float(np.interp(height_m, xs, [0.82, 0.87, 0.95, 1.0])),
        float(np.interp(height_m, xs, [1.45, 1.30, 1.10, 1.0])),
    )


@dataclass(frozen=True)
class BodyProportions:
    """Bone lengths (metres) per group for one person, summing to their stature."""

    height_m: float
    lengths_m: dict[str, float]

    def per_joint(self) -> np.ndarray:
        """(J,) length of the bone ending at each joint of FIT_JOINTS (0 for the root)."""
        out = np.zeros(len(FIT_JOINTS))
        for j, g in BONE_GROUP.items():
            out[j] = self.lengths_m[g]
        return out


def stature_of(fractions: dict[str, float]) -> float:
    """The standing height the fractions add up to (1.0 for a consistent set)."""
    return ANKLE_HEIGHT + EAR_TO_VERTEX + sum(fractions[g] for g in STATURE_CHAIN)


def proportions_for(height_m: float) -> BodyProportions:
    """Bone lengths for a person of stature `height_m` (child proportions below ~1.6 m)."""
    if not (0.5 <= float(height_m) <= 2.5):
        raise InvalidInput(
            "A stature of {height_m:.2f} m cannot be fitted; enter the height in metres.",
            height_m=float(height_m)
        )
    leg, head = child_factors(float(height_m))
    frac = dict(ADULT_FRACTIONS)
    for g in _LEG:
        frac[g] *= leg
    for g in _HEAD:
        frac[g] *= head
    ear_to_vertex = EAR_TO_VERTEX * head
    chain = ANKLE_HEIGHT * leg + ear_to_vertex + sum(frac[g] for g in STATURE_CHAIN)
    k = float(height_m) / chain
    return BodyProportions(float(height_m), {g: v * k for g, v in frac.items()})
