"""Tracker on constructed people: ids kept, short losses survived, swaps undone, exact resume."""

from __future__ import annotations

import json

import numpy as np

from clinic_app.domain.skeleton import PersonFrame
from clinic_app.pose.tracking import (
    Tracker,
    TrackerParams,
    left_right_pairs,
    mirror_permutation,
)

J = 33
PERM = mirror_permutation("blazepose33", J)


def _template() -> np.ndarray:
    """Joint positions in a unit box (x, y in 0..1), left joints on the image's right."""
    rng = np.random.default_rng(7)
    t = np.zeros((J, 2))
    t[:] = (0.5, 0.5)
    t[0] = (0.5, 0.08)
    for a, b in left_right_pairs("blazepose33", J):
        dx, y = rng.uniform(0.1, 0.4), rng.uniform(0.05, 0.95)
        t[a] = (0.5 + dx, y)
        t[b] = (0.5 - dx, y)
    return t


TEMPLATE = _template()


def _person(x0: float, y0: float, w: float = 100.0, h: float = 200.0,
            score: float = 0.9) -> PersonFrame:
    kp = TEMPLATE * (w, h) + (x0, y0)
    joints = np.zeros((J, 3))
    joints[:, :2] = (TEMPLATE - 0.5) * (0.5, 1.7)
    joints[:, 2] = np.linspace(-0.1, 0.1, J)
    return PersonFrame(
        box_xyxy=np.array([x0, y0, x0 + w, y0 + h], np.float32),
        keypoints_2d=kp.astype(np.float32), confidences=np.full(J, 0.9, np.float32),
        joints_3d=joints.astype(np.float32), cam=np.array([1.0, 0.0, 0.0], np.float32),
        score=score,
    )


def _frame(people: list[tuple[PersonFrame, tuple[int, int, int]]]) -> np.ndarray:
    img = np.full((480, 900, 3), 128, np.uint8)
    for person, bgr in people:
        x0, y0, x1, y1 = (int(v) for v in person.box_xyxy)
        img[max(0, y0):y1, max(0, x0):x1] = bgr
    return img


def test_two_walking_people_keep_their_ids() -> None:
    tracker = Tracker(fps=30.0)
    ids = []
    for f in range(100):
        a, b = _person(50 + 2 * f, 100), _person(600 - f, 150, w=60, h=120)
        out = tracker.update(f, [b, a] if f % 2 else [a, b])  # order of detections varies
        assert len(out) == 2
        ids.append((a.track_id, b.track_id))
    assert set(ids) == {(0, 1)}


def _meet_and_turn_back(use_frames: bool) -> set[tuple[int | None, int | None]]:
    """Two people walk into each other, overlap completely, and walk back where they came from."""
    red, blue = (30, 30, 220), (220, 60, 20)
    tracker = Tracker(fps=30.0)
    ids = set()
    for f in range(60):
        k = f if f < 30 else 60 - f
        a, b = _person(100 + 8 * k, 100), _person(580 - 8 * k, 100, h=204)
        frame = _frame([(a, red), (b, blue)]) if use_frames else None
        tracker.update(f, [a, b], frame)
        ids.add((a.track_id, b.track_id))
    return ids


def test_people_who_meet_and_turn_back_are_told_apart_by_appearance() -> None:
    # Motion alone follows each track straight on through the meeting point: ids swap.
    assert _meet_and_turn_back(use_frames=False) == {(0, 1), (1, 0)}
    # The torso colours keep them apart.
    assert _meet_and_turn_back(use_frames=True) == {(0, 1)}


def test_short_loss_survived_long_loss_gets_new_id() -> None:
    tracker = Tracker(fps=30.0, params=TrackerParams(max_lost_s=2.0))
    for f in range(20):
        tracker.update(f, [_person(100 + f, 100)])
    back = _person(100 + 50, 100)  # hidden for 1 s, moved 30 px
    tracker.update(50, [back])
    assert back.track_id == 0
    late = _person(160, 100)
    tracker.update(50 + 90, [late])  # gone 3 s > 2 s
    assert late.track_id == 1


def test_weak_unmatched_detection_starts_no_track() -> None:
    tracker = Tracker(fps=30.0)
    out = tracker.update(0, [_person(100, 100, score=0.2)])
    assert out == [] and tracker.next_id == 0


def _run(tracker: Tracker, frames: range) -> list[tuple[int, int | None, list[float]]]:
    red, blue = (30, 30, 220), (220, 60, 20)
    out = []
    for f in frames:
        people = [_person(100 + 3 * f, 100), _person(700 - 3 * f, 120, w=70, h=140)]
        if 40 <= f < 55:
            people = people[:1]  # the child is hidden for half a second
        frame = _frame([(people[0], red)] + ([(people[1], blue)] if len(people) > 1 else []))
        for p in tracker.update(f, people, frame):
            out.append((f, p.track_id, p.keypoints_2d.ravel().tolist()))
    return out


def test_state_round_trip_resumes_exactly() -> None:
    whole = _run(Tracker(fps=30.0), range(100))
    first = Tracker(fps=30.0)
    part1 = _run(first, range(45))
    state = json.loads(json.dumps(first.get_state()))
    second = Tracker(fps=30.0)
    second.set_state(state)
    part2 = _run(second, range(45, 100))
    assert part1 + part2 == whole
    assert second.get_state() == json.loads(json.dumps(second.get_state()))
    assert {tid for _, tid, _ in whole} == {0, 1}


def test_a_swapped_body_keeps_its_track() -> None:
    tracker = Tracker(fps=30.0)
    for f in range(10):
        tracker.update(f, [_person(100 + f, 100), _person(500, 100)])
    swapped = _person(110, 100)
    swapped.keypoints_2d = swapped.keypoints_2d[PERM]
    swapped.confidences = swapped.confidences[PERM]
    other = _person(500, 100)
    tracker.update(10, [other, swapped])
    assert (swapped.track_id, other.track_id) == (0, 1)


def test_a_pair_is_not_matched_only_so_that_another_pair_can_be() -> None:
    """MMASD as: the child (cheap on the child's track, fair on a stray's lost track) and a
    stray skeleton beside him (just acceptable on the child's track, on nothing else). Two
    matched pairs (0.3 + 0.65) cost more than the child on his own track and the stray
    starting its own (0.1 + half the limit each for a new and an unmatched track)."""
    from clinic_app.pose.tracking import _assign

    no = 1e6
    cost = np.array([[0.1, 0.3], [0.65, no]])
    assert _assign(cost, max_cost=0.7) == {0: 0}
    # where both are clearly someone's, both are matched
    assert _assign(np.array([[0.1, no], [no, 0.2]]), max_cost=0.7) == {0: 0, 1: 1}
    assert _assign(np.zeros((0, 2)), max_cost=0.7) == {}
