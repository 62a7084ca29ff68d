"""Role cues on real pixels and with the session's registered participants.

The suit cue is tried on a real frame (Pose2Sim's man, found by the bundled model) whose torso
is recoloured, keeping the frame's own light and texture: a teal T-shirt is no suit, a suit of
the clinic's configured colour is.
"""

from __future__ import annotations

import copy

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


# -- the role evidence of a real run: MMASD `as` processed by the real model -------------------


@pytest.fixture(scope="module")
def as_evidence():
    """MMASD as (the child, the therapist whose legs are behind the table and the robot, a
    half-hidden helper) through the whole service as `bench children` runs it: (the run's
    final role evidence, its score against the by-eye labels)."""
    import tempfile
    from pathlib import Path

    from clinic_app.benchmarks.fixture import bench_recording
    from clinic_app.benchmarks.labels import SHARED_DATA, clip_by_name
    from clinic_app.benchmarks.people_score import TrackObservation, score_clip, track_boxes
    from clinic_app.persistence.database import open_database
    from clinic_app.persistence.repositories import RunRepository, SkeletonRepository
    from clinic_app.services.processing import ProcessingOptions, process_recording

    if not SHARED_DATA.is_dir():
        pytest.skip(f"the shared reference data is not at {SHARED_DATA}")
    clip = clip_by_name("as")
    with tempfile.TemporaryDirectory(prefix="clinic-as-roles-") as tmp:
        db = open_database(Path(tmp) / "as.sqlite3")
        try:
            rec_id, _ = bench_recording(db, clip.path(), therapist_height_m=1.70)
            run = process_recording(db, rec_id, options=ProcessingOptions())
            assert run.id is not None
            state = RunRepository(db).get_resume_state(run.id)
            repo = SkeletonRepository(db)
            roles = {info.track_id: info.role for info in repo.tracks(run.id)}
            tracks = [TrackObservation(track_id=s.track_id, role=roles[s.track_id],
                                       frames=s.frames[s.valid],
                                       boxes=track_boxes(s.keypoints_2d[s.valid],
                                                         s.confidences[s.valid],
                                                         s.boxes[s.valid]))
                      for s in repo.load_run_series(run.id)]
            frames = run.frames_done
        finally:
            db.dispose()
    assert state is not None
    return state["roles"], score_clip(clip, tracks, frames=frames)


def _assigner(state, **params) -> RoleAssigner:
    roles = RoleAssigner(heights={"child": 1.10, "therapist": 1.70}, params=RoleParams(**params))
    roles.set_state(copy.deepcopy(state))
    return roles


def _margin(roles: RoleAssigner, child: int, therapist: int) -> float:
    """How much better (m) the right assignment's cost is than the wrong one's."""
    scores = roles.geometry_scores(child, therapist)
    assert scores is not None
    return scores[1] - scores[0]


@pytest.mark.slow
def test_as_roles_come_from_the_floor_geometry_by_a_margin_that_weighing_frames_grows(
        as_evidence) -> None:
    """The child and the therapist of `as` are told apart by the floor geometry alone (their
    sizes at the common floor are too alike). Weighing each frame by how confident the two
    skeletons' joints are widens the margin (measured: 0.068 m with every frame alike, 0.085 m
    weighed; the bar is 0.05 m), and the roles the run stored are right."""
    state, score = as_evidence
    assert score.roles_right, score.role_errors
    child, therapist = score.main_track["child"], score.main_track["therapist"]
    assert child is not None and therapist is not None
    weighed = _assigner(state)
    alike = _assigner(state, geometry_confidence_power=0.0)
    assert _margin(weighed, child, therapist) >= _margin(alike, child, therapist) + 0.005
    assert _margin(weighed, child, therapist) >= weighed.params.geometry_margin_m
    decided = weighed.decide()
    assert decided[child][:2] == ("child", RoleCue.GEOMETRY)
    assert decided[therapist][:2] == ("therapist", RoleCue.GEOMETRY)


@pytest.mark.slow
def test_frames_the_model_doubts_are_reported_but_are_no_role_evidence(as_evidence) -> None:
    """The therapist of `as` is reported in frames where his pose flag falls under 0.5 (his
    skeleton still plausible as a new person); those frames are tracked but are no evidence of
    size or geometry. A few such frames whose feet are placed 0.4 m off (as a doubtful
    skeleton's may be) leave the decision as it was; taken as evidence, they tip it."""
    state, score = as_evidence
    therapist, child = score.main_track["therapist"], score.main_track["child"]
    roles = _assigner(state)
    flags = np.array([r[5] for r in roles.evidence[therapist].sizes])
    assert ((flags >= 0.2) & (flags < 0.5)).sum() >= 2, np.round(np.sort(flags)[:6], 2)
    assert len(roles._sure_sizes(roles.evidence[therapist])) == int((flags >= 0.5).sum())

    doubted = copy.deepcopy(state)
    rows = doubted["placed"][str(therapist)]
    for row in rows[::8]:  # one sampled frame in eight: a pose flag of 0.3, the feet further
        row[9] = 0.3
        row[3] += 0.4
        row[7] += 0.4
    bar = roles.params.geometry_margin_m
    left_out = _assigner(doubted)
    assert _margin(left_out, child, therapist) >= bar  # measured 0.077 m
    decided = left_out.decide()
    assert (decided[child].role, decided[therapist].role) == ("child", "therapist")
    taken = _margin(_assigner(doubted, evidence_min_pose_flag=0.0), child, therapist)
    assert taken < bar, taken  # measured -0.017 m: the wrong way round
