"""Scoring a run's tracks against the by-eye labels: found, phantom, duplicate, roles right.

A track's box in a frame is the extent of its confident joints (confidence >= 0.5, at least
five of them; else the stored box of all 33 keypoints, which reaches into hidden limbs). It
matches a labelled person's box when their IoU is at least MATCH_IOU, or when the track's box
lies mostly inside the person's (a skeleton on the visible upper half of a seated person); its
match strength is the IoU, or half the share of the track's box inside in the second case.

Per frame, tracks are given to the labelled people in view one to one, strongest match first.
- found: a labelled person is found in a frame when a track was given to them.
- duplicate: a track matching a person already given another track in that frame (one person
  found twice, by two tiles, two scales or two regions); counted in person-frames.
- phantom: a track of at least PHANTOM_S seconds that is given to nobody and is no duplicate
  in at least half of its frames, outside the labels' ambiguous regions (a skeleton on a
  sofa, a robot, a poster).
- roles right (therapy clips): each labelled child or therapist's main track (the one found
  most often on them) carries a role the label accepts, and no track of PHANTOM_S or more
  that is mostly someone else carries the role "child". Other adults count as right with
  "unknown" too: the role only matters for the child and the therapist.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from clinic_app.benchmarks.labels import LabelledClip

MATCH_IOU = 0.3
INSIDE_SHARE = 0.7  # of the track's box inside the person's box
PHANTOM_S = 0.5
CONFIDENT = 0.5


@dataclass
class TrackObservation:
    """A stored track as the scoring sees it: frames (N,), boxes (N, 4) px, its role."""

    track_id: int
    role: str
    frames: np.ndarray
    boxes: np.ndarray
    #: why the run gave the role (the cue's words, with its margin), where known
    role_reason: str | None = None


def track_boxes(keypoints_2d: np.ndarray, confidences: np.ndarray, boxes: np.ndarray,
                min_joints: int = 5) -> np.ndarray:
    """(N, 4) xyxy px per frame: the extent of the confident joints where there are enough."""
    out = np.asarray(boxes, np.float64).copy()
    kp = np.asarray(keypoints_2d, np.float64)
    ok = np.asarray(confidences) >= CONFIDENT
    for k in range(out.shape[0]):
        if ok[k].sum() >= min_joints:
            pts = kp[k][ok[k]]
            out[k] = [*pts.min(axis=0), *pts.max(axis=0)]
    return out


def match_strength(track_box: np.ndarray, label_box: np.ndarray) -> float:
    """0 (no match) .. 1: see the module docstring."""
    ix = max(0.0, min(track_box[2], label_box[2]) - max(track_box[0], label_box[0]))
    iy = max(0.0, min(track_box[3], label_box[3]) - max(track_box[1], label_box[1]))
    inter = ix * iy
    area_t = max(1e-9, (track_box[2] - track_box[0]) * (track_box[3] - track_box[1]))
    area_l = max(1e-9, (label_box[2] - label_box[0]) * (label_box[3] - label_box[1]))
    iou = inter / (area_t + area_l - inter)
    if iou >= MATCH_IOU:
        return float(iou)
    inside = inter / area_t
    if inside >= INSIDE_SHARE and inter / area_l >= 0.15:
        return 0.5 * float(inside)
    return 0.0


@dataclass
class ClipScore:
    name: str
    frames: int
    visible: dict[str, int] = field(default_factory=dict)  # person id -> frames in view
    found: dict[str, int] = field(default_factory=dict)  # person id -> frames found
    #: person id -> the frames in view where they were not found
    missed: dict[str, list[int]] = field(default_factory=dict)
    duplicate_frames: int = 0
    phantom_tracks: list[int] = field(default_factory=list)
    tracks: int = 0
    main_track: dict[str, int | None] = field(default_factory=dict)
    roles: dict[str, str] = field(default_factory=dict)  # person id -> main track's role
    roles_right: bool | None = None
    role_errors: list[str] = field(default_factory=list)

    def share(self, clip: LabelledClip, role: str) -> float | None:
        """Share of the frames in view where the (non-partial) people of `role` were found."""
        ids = [p.id for p in clip.with_role(role) if not p.partial]
        seen = sum(self.visible.get(i, 0) for i in ids)
        return None if seen == 0 else sum(self.found.get(i, 0) for i in ids) / seen


def _in_ambiguous(clip: LabelledClip, box: np.ndarray) -> bool:
    return any(match_strength(box, np.array(a.box)) > 0.0 for a in clip.ambiguous)


def score_clip(clip: LabelledClip, tracks: list[TrackObservation], fps: float | None = None,
               frames: int | None = None) -> ClipScore:
    """The figures of one run of `clip` (see the module docstring); frames: those processed."""
    n_frames = int(frames or clip.frames)
    fps = float(fps or clip.fps)
    score = ClipScore(name=clip.name, frames=n_frames, tracks=len(tracks))
    by_frame: dict[int, list[tuple[int, np.ndarray]]] = {}
    for t in tracks:
        for f, b in zip(t.frames.tolist(), t.boxes, strict=True):
            by_frame.setdefault(int(f), []).append((t.track_id, np.asarray(b, np.float64)))
    given: dict[int, Counter[str]] = {t.track_id: Counter() for t in tracks}
    counted: Counter[int] = Counter()  # frames of each track outside ambiguous regions
    for person in clip.people:
        score.visible[person.id] = int(sum(1 for f in range(n_frames) if person.visible_at(f)))
        score.found[person.id] = 0
        score.missed[person.id] = []
    for f in range(n_frames):
        present = by_frame.get(f, [])
        people = [p for p in clip.people if p.visible_at(f)]
        boxes = {p.id: p.box_at(f) for p in people}
        pairs = sorted(
            ((match_strength(b, boxes[p.id]), tid, p.id) for tid, b in present for p in people),
            reverse=True,
        )
        taken_t: set[int] = set()
        taken_p: set[str] = set()
        for strength, tid, pid in pairs:
            if strength <= 0.0 or tid in taken_t or pid in taken_p:
                continue
            taken_t.add(tid)
            taken_p.add(pid)
            given[tid][pid] += 1
            score.found[pid] += 1
        for p in people:
            if p.id not in taken_p:
                score.missed[p.id].append(f)
        for tid, b in present:
            if tid in taken_t:
                counted[tid] += 1
                continue
            if any(match_strength(b, boxes[p.id]) > 0.0 for p in people):
                score.duplicate_frames += 1
                given[tid]["(duplicate)"] += 1
                counted[tid] += 1
            elif not _in_ambiguous(clip, b):
                counted[tid] += 1
    min_frames = PHANTOM_S * fps
    long_tracks = [t for t in tracks if len(t.frames) >= min_frames]
    for t in long_tracks:
        matched = sum(given[t.track_id].values())
        if counted[t.track_id] >= min_frames and matched < 0.5 * counted[t.track_id]:
            score.phantom_tracks.append(t.track_id)
    _score_roles(clip, tracks, long_tracks, given, score)
    return score


def _score_roles(clip: LabelledClip, tracks: list[TrackObservation],
                 long_tracks: list[TrackObservation], given: dict[int, Counter[str]],
                 score: ClipScore) -> None:
    role_of = {t.track_id: t.role for t in tracks}
    for person in clip.people:
        best = max(given, key=lambda tid: given[tid][person.id], default=None)
        if best is None or given[best][person.id] == 0:
            score.main_track[person.id] = None
            continue
        score.main_track[person.id] = best
        score.roles[person.id] = role_of[best]
    if not clip.is_therapy:
        return
    errors = []
    for person in clip.people:
        role = score.roles.get(person.id)
        accept = set(person.accept) | ({"unknown"} if person.role == "other" else set())
        if person.role in ("child", "therapist") and role is None:
            errors.append(f"{person.id} not found")
        elif role is not None and role not in accept:
            errors.append(f"{person.id} called {role}")
    child_ids = {p.id for p in clip.with_role("child")}
    for t in long_tracks:
        mostly = given[t.track_id].most_common(1)
        if t.role == "child" and (not mostly or mostly[0][0] not in child_ids):
            errors.append(f"track {t.track_id} ({mostly[0][0] if mostly else 'nobody'}) "
                          "called child")
    score.role_errors = errors
    score.roles_right = not errors
