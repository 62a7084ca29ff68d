"""One person followed twice: when a younger region's skeleton lies on an older one's.

Each rule was measured on real video, and each keeps real people apart. With r = `same_person_distance` x the larger box side, the younger skeleton is a
duplicate when at least `duplicate_fraction` of its joints lie within r of the same
joint of the older one (left and right may be swapped), or, for a region started in
this frame, within r of any joint of the older one: a detection that takes one body's
upper half for a whole person puts most of its joints on that body. Established
regions are not judged by the second rule, because a person passing behind another
has many joints near the other's (measured on multi_cam01: the man behind the
woman, up to 0.82 of his joints, at pose flags of 0.99-1.0). Real people side by side
score 0.0 on both. An established skeleton the model is unsure of (pose flag below
SETTLED_SCORE) with that many joints on an older one's (`unsure_on`) is a region sliding off
its person onto the one beside (MMASD ce: the child's region, 0.64 of its joints on the
standing adult at a flag of 0.60): it is not reported as a person in that frame, but its
region goes on following, since a low flag alone does not lose anyone. On the labelled
clips and the Pose2Sim ones, real people reported together at such a flag had at most
0.21 of their joints near the other's (single_cam02, the bystander behind the man). Whatever its age, a younger
skeleton whose confident joints cover the same part of the image as an older one's
(box IoU >= DUPLICATE_BOX_IOU) is a duplicate too: one region drifting over two
people seated side by side gives a skeleton mixing both, on top of each one's own
(MMASD sac, as); a child behind an adult is smaller than the adult, so their boxes'
IoU stays lower (multi_cam01, the man behind the woman: 0.37). Two skeletons whose boxes
overlap less (box IoU >= SHARED_BOX_IOU) are one person too where they agree on the joints
both see (`joint_agreement`: at least `duplicate_fraction` of the joints confident in both, and
MIN_SHARED_JOINTS of them, within SHARED_JOINT_DISTANCE of the larger body's size): two regions
on one seated woman (MMASD sac) read her hidden legs differently, so all 33 joints do not
agree, nor do the boxes, but the joints both see do; real people close together share few
joints so placed (on the labelled clips and the Pose2Sim ones at most 0.44 of them where their
boxes overlap that much). A region started in this
frame whose joints lie on the people already followed, a few on one and the rest on another,
is a duplicate too (`made_of_others`): a skeleton with its head on a child's chest and its
limbs on the adult beside him (MMASD bs) is the two of them, not a third person.
A younger skeleton whose legs lie on an older one's legs while its upper body lies elsewhere
spans two people (`legs_on`): one region reaching from an adult's head down to the child's
legs beside him (MMASD as, a skeleton with the therapist's head and the child's legs). Its
legs are the older one's, so they are taken from it (`without_legs`: their confidence set to
0) and the rest, the upper body, stays its own person.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from clinic_app.geometry.conventions import get_convention
from clinic_app.pose.blazepose.landmarks import LandmarkResult
from clinic_app.pose.blazepose.search import MIN_SEARCH_SCORE

#: An established skeleton below this pose flag is one the model is unsure of (`unsure_on`;
#: search.MIN_SEARCH_SCORE, the flag of a person clearly seen).
SETTLED_SCORE = MIN_SEARCH_SCORE
#: BlazePose 33: each joint's left/right counterpart
FLIP_INDEX = get_convention("blazepose33").mirror_permutation()
#: Two skeletons over the same part of the image are one person (see the module docstring).
DUPLICATE_BOX_IOU = 0.55
#: Less overlap than that, and agreement on the joints both skeletons see (module docstring).
SHARED_BOX_IOU = 0.3
SHARED_JOINT_DISTANCE = 0.15
MIN_SHARED_JOINTS = 8
#: BlazePose 33: the upper body (head, arms, hands) and the legs (knees, ankles, feet) of
#: `legs_on`; the hips, between the two, go with the legs when they are taken.
UPPER_JOINTS = np.arange(0, 23)
LEG_JOINTS = np.arange(25, 33)
LOWER_JOINTS = np.arange(23, 33)
#: A younger skeleton spans two people where at least this many of its confident legs' joints
#: agree with an older one's (within SHARED_JOINT_DISTANCE, as `joint_agreement`).
MIN_SHARED_LEG_JOINTS = 4


def is_duplicate(younger: LandmarkResult, older: LandmarkResult, *, is_new: bool,
                 same_person_distance: float, duplicate_fraction: float) -> bool:
    """Whether `younger` (a region started in this frame when is_new) is `older`'s person."""
    ki, kj = younger.keypoints_2d, older.keypoints_2d
    radius = _radius(ki, kj, same_person_distance)
    same = np.linalg.norm(ki - kj, axis=-1)
    mirrored = np.linalg.norm(ki - kj[FLIP_INDEX], axis=-1)
    if (np.minimum(same, mirrored) < radius).mean() >= duplicate_fraction:
        return True
    overlap = box_iou(confident_box(younger), confident_box(older))
    if overlap >= DUPLICATE_BOX_IOU:
        return True
    if overlap >= SHARED_BOX_IOU and joint_agreement(younger, older) >= duplicate_fraction:
        return True
    if not is_new:
        return False
    return on_joints_of(younger, older, same_person_distance) >= duplicate_fraction or part_of(
        ki, kj)


def on_joints_of(younger: LandmarkResult, older: LandmarkResult,
                 same_person_distance: float) -> float:
    """Share (0..1) of `younger`'s 33 joints within r of any joint of `older` (r as in
    `is_duplicate`: same_person_distance x the larger extent of the two skeletons)."""
    ki, kj = younger.keypoints_2d, older.keypoints_2d
    gaps = np.linalg.norm(ki[:, None, :] - kj[None, :, :], axis=-1).min(axis=1)
    return float((gaps < _radius(ki, kj, same_person_distance)).mean())


def _radius(ki: np.ndarray, kj: np.ndarray, same_person_distance: float) -> float:
    """r of the module docstring: same_person_distance x the larger extent of two skeletons."""
    return same_person_distance * max(float(np.ptp(ki, axis=0).max()),
                                      float(np.ptp(kj, axis=0).max()))


def unsure_on(younger: LandmarkResult, older: LandmarkResult, *, same_person_distance: float,
              duplicate_fraction: float) -> bool:
    """Whether an established skeleton the model is unsure of (pose flag below
    SETTLED_SCORE) lies on `older`'s joints as a new region's duplicate does (module
    docstring): not a person to report in this frame."""
    return bool(younger.pose_score < SETTLED_SCORE
                and on_joints_of(younger, older, same_person_distance) >= duplicate_fraction)


def joint_agreement(a: LandmarkResult, b: LandmarkResult) -> float:
    """Share (0..1) of the joints confident in both skeletons that lie within
    SHARED_JOINT_DISTANCE x the larger confident extent of each other (left and right may be
    swapped); 0 where fewer than MIN_SHARED_JOINTS are confident in both."""
    ok_a = a.visibility * a.presence >= 0.5
    ok_b = b.visibility * b.presence >= 0.5
    both = ok_a & ok_b
    if both.sum() < MIN_SHARED_JOINTS:
        return 0.0
    ka, kb = a.keypoints_2d, b.keypoints_2d
    size = max(float(np.ptp(confident_box(a).reshape(2, 2), axis=0).max()),
               float(np.ptp(confident_box(b).reshape(2, 2), axis=0).max()))
    gap = np.minimum(np.linalg.norm(ka - kb, axis=-1),
                     np.linalg.norm(ka - kb[FLIP_INDEX], axis=-1))
    return float((gap[both] < SHARED_JOINT_DISTANCE * size).mean())


def legs_on(younger: LandmarkResult, older: LandmarkResult, *,
            duplicate_fraction: float) -> bool:
    """Whether `younger`'s legs are `older`'s while its upper body is not (module docstring):
    at least `duplicate_fraction` of the leg joints confident in both, and
    MIN_SHARED_LEG_JOINTS of them, lie within SHARED_JOINT_DISTANCE x the larger confident
    extent of the same joint of `older` (left and right may be swapped), and less than
    `duplicate_fraction` of the upper-body joints confident in both do."""
    ok_y = younger.visibility * younger.presence >= 0.5
    ok_o = older.visibility * older.presence >= 0.5
    both = ok_y & ok_o
    if both[LEG_JOINTS].sum() < MIN_SHARED_LEG_JOINTS:
        return False
    ky, ko = younger.keypoints_2d, older.keypoints_2d
    size = max(float(np.ptp(confident_box(younger).reshape(2, 2), axis=0).max()),
               float(np.ptp(confident_box(older).reshape(2, 2), axis=0).max()))
    near = np.minimum(np.linalg.norm(ky - ko, axis=-1),
                      np.linalg.norm(ky - ko[FLIP_INDEX], axis=-1)) < SHARED_JOINT_DISTANCE * size
    legs = near[LEG_JOINTS][both[LEG_JOINTS]]
    upper = near[UPPER_JOINTS][both[UPPER_JOINTS]]
    return bool(legs.sum() >= MIN_SHARED_LEG_JOINTS and legs.mean() >= duplicate_fraction
                and (upper.size == 0 or upper.mean() < duplicate_fraction))


def without_legs(result: LandmarkResult) -> LandmarkResult:
    """`result` with its hips and legs (LOWER_JOINTS) no longer confident (visibility 0)."""
    visibility = result.visibility.copy()
    visibility[LOWER_JOINTS] = 0.0
    return dataclasses.replace(result, visibility=visibility)


def confident_box(result: LandmarkResult) -> np.ndarray:
    """xyxy px of the joints the model is confident about (all joints if fewer than five)."""
    ok = result.visibility * result.presence >= 0.5
    pts = result.keypoints_2d[ok] if ok.sum() >= 5 else result.keypoints_2d
    return np.concatenate([pts.min(axis=0), pts.max(axis=0)])


def box_iou(a: np.ndarray, b: np.ndarray) -> float:
    ix = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - ix * iy
    return float(ix * iy / union) if union > 0 else 0.0


def part_of(inner: np.ndarray, outer: np.ndarray, inside: float = 0.9,
            smaller: float = 0.7) -> bool:
    """Whether a skeleton lies within another's box at a fraction of its size: one body's legs
    or upper half taken for a whole person by a tile (measured on single_cam02: a whole
    skeleton squeezed onto the man's legs). A child beside or in front of an adult is not
    inside the adult's box, so only a region new in this frame is judged by it."""
    lo, hi = outer.min(axis=0), outer.max(axis=0)
    within = ((inner >= lo) & (inner <= hi)).all(axis=1).mean()
    return bool(within >= inside
                and np.ptp(inner, axis=0).max() < smaller * np.ptp(outer, axis=0).max())


def made_of_others(younger: LandmarkResult, others: list[LandmarkResult], *,
                   same_person_distance: float, duplicate_fraction: float) -> bool:
    """Whether at least `duplicate_fraction` of a new skeleton's joints lie within r of a joint
    of the people already followed, taken together (r as in `is_duplicate`, with the largest
    of them), and on more than one of them."""
    if len(others) < 2:
        return False
    ki = younger.keypoints_2d
    radius = same_person_distance * max(float(np.ptp(k.keypoints_2d, axis=0).max())
                                        for k in [younger, *others])
    gaps = np.stack([np.linalg.norm(ki[:, None, :] - o.keypoints_2d[None, :, :], axis=-1)
                     .min(axis=1) for o in others])  # (others, joints)
    near = gaps < radius
    on_someone = near.any(axis=0)
    owners = np.argmin(gaps, axis=0)[on_someone]
    return bool(on_someone.mean() >= duplicate_fraction and len(set(owners.tolist())) > 1)
