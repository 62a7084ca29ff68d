"""Role cues on real pixels and with the session's registered participants.

The suit cue is tried on a real frame (Pose2Sim's man, found by the bundled model) whose torso
is recoloured, keeping the frame's own light and texture: a teal T-shirt is no suit, a suit of
the clinic's configured colour is.
"""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from clinic_app.domain.skeleton import RoleCue
from clinic_app.pose.roles import RoleAssigner, RoleParams
from clinic_app.pose.tracking import torso_box
from tests.conftest import shared_file
from tests.pose.test_roles import _person

TEAL_HS = (88, 170)  # OpenCV hue 88 (176 degrees), a saturated teal T-shirt
NAVY_SUIT_HS = (112, 200)  # a saturated blue suit
RED_SUIT_HS = (2, 200)  # a clinic whose therapists wear red


@pytest.fixture(scope="module")
def man_frames():
    """20 frames of the Pose2Sim man (BGR, 640 px long side) with the person the bundled model
    finds largest in each."""
    from clinic_app.pose.factory import create_estimator

    cap = cv2.VideoCapture(str(shared_file("pose2sim/single_cam01.mp4")))
    est = create_estimator("blazepose")
    out = []
    try:
        for k in range(20):
            ok, frame = cap.read()
            assert ok
            frame = cv2.resize(frame, (360, 640), interpolation=cv2.INTER_AREA)
            people = est.estimate(frame, k)
            assert people, f"nobody found in frame {k}"
            person = max(people, key=lambda p: float(p.box_xyxy[3] - p.box_xyxy[1]))
            person.track_id = 1
            out.append((frame, person))
    finally:
        est.close()
        cap.release()
    return out


def _recoloured(frame: np.ndarray, person, hs: tuple[int, int]) -> np.ndarray:
    """The frame with the person's torso recoloured to hue/saturation `hs`, its own brightness
    kept (clipped to a fabric's range), as a differently dressed person would look."""
    x0, y0, x1, y1 = torso_box(person, frame.shape)
    pad_x, pad_y = (x1 - x0) // 2, (y1 - y0) // 3
    x0, y0 = max(0, x0 - pad_x), max(0, y0 - pad_y)
    x1, y1 = min(frame.shape[1], x1 + pad_x), min(frame.shape[0], y1 + pad_y)
    hsv = cv2.cvtColor(frame, cv2.COLOR_BGR2HSV)
    region = hsv[y0:y1, x0:x1]
    region[..., 0], region[..., 1] = hs
    region[..., 2] = np.clip(region[..., 2], 60, 170)
    return cv2.cvtColor(hsv, cv2.COLOR_HSV2BGR)


def _suit_seen(frames, hs, params: RoleParams) -> tuple[bool, float]:
    roles = RoleAssigner(heights={"child": 1.1, "therapist": 1.7}, params=params)
    for k, (frame, person) in enumerate(frames):
        roles.observe([person], _recoloured(frame, person, hs), k)
    share_frames, share_pixels = roles.suit_evidence(1)
    return roles._suit_track([1]) == 1, share_pixels


@pytest.mark.slow
def test_the_suit_cue_refuses_a_teal_t_shirt_and_accepts_the_configured_suit(man_frames):
    default = RoleParams()
    teal, teal_share = _suit_seen(man_frames, TEAL_HS, default)
    suit, suit_share = _suit_seen(man_frames, NAVY_SUIT_HS, default)
    assert not teal and teal_share < 0.05
    assert suit and suit_share > 0.6
    # The man's own clothes are no suit either.
    roles = RoleAssigner(heights={"child": 1.1, "therapist": 1.7})
    for k, (frame, person) in enumerate(man_frames):
        roles.observe([person], frame, k)
    assert roles._suit_track([1]) is None
    # A clinic whose suit is red: configured, it is found; the blue default does not see it.
    red = RoleParams(suit_hsv_low=(0, 120, 40), suit_hsv_high=(8, 255, 220))
    assert _suit_seen(man_frames, RED_SUIT_HS, red)[0]
    assert not _suit_seen(man_frames, RED_SUIT_HS, default)[0]
    assert not _suit_seen(man_frames, NAVY_SUIT_HS, red)[0]


def test_only_the_child_registered_the_main_track_is_the_child_beside_a_phantom():
    """A 7-frame phantom (and a short one of 20 frames) neither counts as a participant nor
    leaves the child's role unknown, so the child's recorded height is used."""
    roles = RoleAssigner(heights={"child": 1.1})  # no therapist registered for the session
    for k in range(150):
        people = [_person(3, (100 + k % 5, 80, 220, 400))]
        if 40 <= k < 47:
            people.append(_person(8, (400, 300, 440, 360)))  # a skeleton on a sofa
        if 100 <= k < 120:
            people.append(_person(9, (10, 10, 60, 90)))
        roles.observe(people, None, k)
    decided = roles.decide()
    assert decided[3].role == "child" and decided[3].cue in (RoleCue.REGISTERED,
                                                              RoleCue.ONLY_PERSON)
    assert decided[3].confidence is not None and decided[3].confidence >= 0.5
    assert decided[8][:2] == ("unknown", RoleCue.SHORT)
    assert decided[9][:2] == ("unknown", RoleCue.SHORT)


def test_only_the_child_registered_with_two_long_tracks_the_main_one_is_the_child():
    roles = RoleAssigner(heights={"child": 1.1})
    for k in range(120):
        people = [_person(1, (100, 80, 220, 400))]
        if k % 3:
            people.append(_person(2, (300, 60, 440, 420)))  # an adult in two frames of three
        roles.observe(people, None, k)
    decided = roles.decide()
    assert decided[1].role == "child"
    assert decided[2].role in ("other", "unknown")
    assert decided[2].role != "child"
