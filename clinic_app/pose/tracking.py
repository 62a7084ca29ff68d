"""Persistent track ids across frames, and repair of whole-body left/right swaps.

Each frame's people are matched to the known tracks by the Hungarian method
(scipy.optimize.linear_sum_assignment) on a cost that mixes three cues, each in 0..1:

- box overlap: 1 - IoU with the track's box moved by its recent velocity;
- keypoint distance: mean 2D distance of confident joints, in units of the track's box size
  (alpha = max side), the allowance growing with the time the track has been lost;
- appearance: Bhattacharyya distance of hue/saturation histograms of the torso, which keeps
  the therapist and the child apart when they come close together.

A track missed for up to `max_lost_s` seconds keeps its id and is matched again when the
person reappears (a child hidden behind the therapist for a moment). The keypoint cue takes
the smaller of the distances with and without a left/right flip, so that a swapped body is
still matched to its own track; `SwapRepair` (clinic_app.pose.swaps) then undoes the swap.

The whole state is plain JSON (`get_state`/`set_state`), so that a run interrupted between
two committed chunks resumes with exactly the same ids and decisions. Arrays are kept in
float64 and written with Python's shortest round-trip float repr: nothing is rounded.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.skeleton import PersonFrame
from clinic_app.geometry.conventions import JointConvention, get_convention

#: Shoulders and hips of blazepose33: the torso whose colours identify a person.
TORSO_JOINTS = (11, 12, 23, 24)

_CONF_MIN = 0.3  # a joint below this confidence is not used for matching or swap tests
_STATE_VERSION = 1


def _convention(convention: str, n_joints: int) -> JointConvention:
    conv = get_convention(convention)
    if conv.num_joints != n_joints:
        raise InvalidInput("A {convention} skeleton has {num_joints} joints, not {n_joints}.",
                           convention=convention, num_joints=conv.num_joints, n_joints=n_joints)
    return conv


def left_right_pairs(convention: str, n_joints: int) -> tuple[tuple[int, int], ...]:
    """The (left, right) joint index pairs of a convention (clinic_app.geometry's table)."""
    return _convention(convention, n_joints).left_right_pairs


def mirror_permutation(convention: str, n_joints: int) -> np.ndarray:
    """Index array that exchanges each left joint with its right partner (the convention's)."""
    return _convention(convention, n_joints).mirror_permutation()


def repair_swap(person: PersonFrame, perm: np.ndarray) -> None:
    """Undo a whole-body left/right swap of `person` in place: every joint takes its partner's label.

    The 2D keypoints, confidences and 3D joints are relabelled alike. On real video
    (single_cam02.mp4 against its reference) the relabelled 3D body of a swapped frame was
    closer to the neighbouring correct frames than the relabelled body mirrored in depth, so
    the depth is left as the estimator gave it.
    """
    person.keypoints_2d = np.asarray(person.keypoints_2d)[perm].copy()
    person.confidences = np.asarray(person.confidences)[perm].copy()
    person.joints_3d = np.asarray(person.joints_3d)[perm].copy()


def box_iou(a: np.ndarray, b: np.ndarray) -> float:
    """Intersection over union of two xyxy boxes (px)."""
    ix = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return float(inter / union) if union > 0 else 0.0


def torso_box(person: PersonFrame, frame_shape: tuple[int, ...]) -> tuple[int, int, int, int] | None:
    """Pixel region (x0, y0, x1, y1) of the person's torso, clipped to the frame.

    From the confident shoulders and hips where at least three are seen, else the upper middle
    of the box (where a seated or partly hidden person's torso usually is).
    """
    h, w = int(frame_shape[0]), int(frame_shape[1])
    kp = np.asarray(person.keypoints_2d, dtype=np.float64)
    conf = np.asarray(person.confidences, dtype=np.float64)
    idx = [j for j in TORSO_JOINTS if j < kp.shape[0] and conf[j] >= _CONF_MIN]
    if len(idx) >= 3:
        pts = kp[idx]
        x0, y0 = pts.min(axis=0)
        x1, y1 = pts.max(axis=0)
        # Shrink towards the centre: the arms and background hug the joint hull.
        cx, cy, hw, hh = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) * 0.35, (y1 - y0) * 0.4
        x0, x1, y0, y1 = cx - hw, cx + hw, cy - hh, cy + hh
    else:
        bx0, by0, bx1, by1 = (float(v) for v in person.box_xyxy)
        bw, bh = bx1 - bx0, by1 - by0
        x0, x1, y0, y1 = bx0 + 0.3 * bw, bx1 - 0.3 * bw, by0 + 0.2 * bh, by0 + 0.5 * bh
    xi0, yi0 = max(0, int(math.floor(x0))), max(0, int(math.floor(y0)))
    xi1, yi1 = min(w, int(math.ceil(x1))), min(h, int(math.ceil(y1)))
    if xi1 - xi0 < 3 or yi1 - yi0 < 3:
        return None
    return xi0, yi0, xi1, yi1


def torso_hsv(person: PersonFrame, frame_bgr: np.ndarray) -> np.ndarray | None:
    """The torso's pixels in OpenCV HSV (H 0..180, S and V 0..255), shape (n, 3) uint8."""
    region = torso_box(person, frame_bgr.shape)
    if region is None:
        return None
    import cv2

    x0, y0, x1, y1 = region
    hsv = cv2.cvtColor(np.ascontiguousarray(frame_bgr[y0:y1, x0:x1]), cv2.COLOR_BGR2HSV)
    return hsv.reshape(-1, 3)


def hs_histogram(hsv_pixels: np.ndarray, h_bins: int = 16, s_bins: int = 8) -> np.ndarray:
    """Normalised hue/saturation histogram (sums to 1) of HSV pixels, float64."""
    h = hsv_pixels[:, 0].astype(np.int64) * h_bins // 180
    s = hsv_pixels[:, 1].astype(np.int64) * s_bins // 256
    hist = np.bincount(np.clip(h, 0, h_bins - 1) * s_bins + np.clip(s, 0, s_bins - 1),
                       minlength=h_bins * s_bins).astype(np.float64)
    return hist / max(1.0, hist.sum())


def bhattacharyya(p: np.ndarray, q: np.ndarray) -> float:
    """Bhattacharyya distance 0 (same) .. 1 (disjoint) of two normalised histograms."""
    return float(math.sqrt(max(0.0, 1.0 - float(np.sum(np.sqrt(p * q))))))


def _assign(cost: np.ndarray, max_cost: float) -> dict[int, int]:
    """person index -> track index of the cheapest assignment, where leaving a person and a
    track both unmatched costs `max_cost` (half each): a pair is matched only where that is
    cheaper, and no pair is matched merely so that another pair can be.

    A plain assignment matches as many pairs as it can: with a child, the child's track and a
    stray skeleton beside the child, it gave the stray the child's track and the child a
    stray's lost track (MMASD as), because two matched pairs beat one.
    """
    from scipy.optimize import linear_sum_assignment

    n, t = cost.shape
    big = 1e6
    ext = np.full((n + t, t + n), big)
    ext[:n, :t] = cost
    ext[:n, t:][np.arange(n), np.arange(n)] = 0.5 * max_cost  # a person starts a track
    ext[n:, :t][np.arange(t), np.arange(t)] = 0.5 * max_cost  # a track stays unmatched
    ext[n:, t:] = 0.0
    rows, cols = linear_sum_assignment(ext)
    return {int(i): int(k) for i, k in zip(rows, cols, strict=True)
            if i < n and k < t and cost[i, k] < big}


@dataclass(frozen=True)
class TrackerParams:
    """Weights and limits of the matching; times in seconds, distances in box sizes."""

    w_iou: float = 0.3
    w_keypoints: float = 0.4
    w_appearance: float = 0.3
    max_cost: float = 0.7
    max_appearance: float = 0.9  # a pair less alike than this is never the same person
    occlusion_iou: float = 0.1  # appearance is not learnt while boxes overlap more than this
    max_lost_s: float = 3.0
    lost_growth_per_s: float = 1.0  # keypoint allowance grows by this many box sizes per second
    min_new_score: float = 0.5  # a detection weaker than this does not start a track
    appearance_rate: float = 0.1  # how fast the appearance model follows (0..1 per frame)

    def as_dict(self) -> dict[str, float]:
        return dataclasses.asdict(self)


@dataclass
class _Track:
    id: int
    box: np.ndarray  # (4,) float64
    keypoints: np.ndarray  # (J, 2) float64
    confidences: np.ndarray  # (J,) float64
    velocity: np.ndarray  # (2,) px per frame of the box centre
    last_frame: int
    hits: int = 1
    hist: np.ndarray | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "id": self.id, "box": self.box.tolist(), "keypoints": self.keypoints.tolist(),
            "confidences": self.confidences.tolist(), "velocity": self.velocity.tolist(),
            "last_frame": self.last_frame, "hits": self.hits,
            "hist": None if self.hist is None else self.hist.tolist(),
        }

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> _Track:
        return cls(
            id=int(d["id"]), box=np.array(d["box"], np.float64),
            keypoints=np.array(d["keypoints"], np.float64).reshape(-1, 2),
            confidences=np.array(d["confidences"], np.float64),
            velocity=np.array(d["velocity"], np.float64), last_frame=int(d["last_frame"]),
            hits=int(d["hits"]), hist=None if d["hist"] is None else np.array(d["hist"], np.float64),
        )


@dataclass
class Tracker:
    """Gives each person a persistent `track_id`, across short losses and left/right swaps.

    Call `update(frame_index, people, frame_bgr)` once per frame, in frame order.
    """

    fps: float = 30.0
    params: TrackerParams = field(default_factory=TrackerParams)
    convention: str = "blazepose33"
    tracks: list[_Track] = field(default_factory=list)
    next_id: int = 0
    _perm: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if self.fps <= 0:
            raise InvalidInput("The video's frame rate must be above 0 to track people.")

    def _permutation(self, n_joints: int) -> np.ndarray:
        if self._perm is None or self._perm.shape[0] != n_joints:
            self._perm = mirror_permutation(self.convention, n_joints)
        return self._perm

    # -- matching ---------------------------------------------------------------------
    def _keypoint_distances(self, people: list[PersonFrame], frame_index: int,
                            perm: np.ndarray) -> np.ndarray:
        """(N people, T tracks) mean distance (px) of the joints confident in both, each track's
        keypoints moved to where its velocity predicts them; the smaller of the distances with
        and without a left/right flip; nan where fewer than three joints are shared."""
        kp = np.stack([np.asarray(q.keypoints_2d, np.float64) for q in people])  # (N, J, 2)
        conf = np.stack([np.asarray(q.confidences, np.float64) for q in people]) >= _CONF_MIN
        lost = np.array([frame_index - t.last_frame for t in self.tracks], np.float64)
        ref = np.stack([t.keypoints + t.velocity * n for t, n in zip(self.tracks, lost, strict=True)])
        ref_ok = np.stack([t.confidences for t in self.tracks]) >= _CONF_MIN  # (T, J)
        out = []
        for k, c in ((kp, conf), (kp[:, perm], conf[:, perm])):
            both = c[:, None, :] & ref_ok[None, :, :]  # (N, T, J)
            dist = np.linalg.norm(k[:, None] - ref[None], axis=-1)
            count = both.sum(-1)
            with np.errstate(invalid="ignore", divide="ignore"):
                mean = np.where(both, dist, 0.0).sum(-1) / count
            out.append(np.where(count >= 3, mean, np.nan))
        return np.fmin(out[0], out[1])

    def _cost(self, track: _Track, person: PersonFrame, hist: np.ndarray | None,
              frame_index: int, d_keypoints: float) -> float:
        p = self.params
        lost = frame_index - track.last_frame
        predicted = track.box + np.tile(track.velocity * lost, 2)
        alpha = max(1.0, float(np.max(track.box[2:] - track.box[:2])))
        allowance = alpha * (1.0 + p.lost_growth_per_s * (lost - 1) / self.fps)
        box = np.asarray(person.box_xyxy, np.float64)
        if math.isnan(d_keypoints):  # too few joints: box centres stand in
            d = float(np.linalg.norm((box[:2] + box[2:]) / 2 - (predicted[:2] + predicted[2:]) / 2))
        else:
            d = d_keypoints
        nd = d / allowance
        if nd >= 1.0:
            return math.inf
        app = 0.5 if hist is None or track.hist is None else bhattacharyya(hist, track.hist)
        if app > p.max_appearance:
            return math.inf
        cost = p.w_iou * (1.0 - box_iou(predicted, box)) + p.w_keypoints * nd + p.w_appearance * app
        return cost if cost <= p.max_cost else math.inf

    def update(self, frame_index: int, people: list[PersonFrame],
               frame_bgr: np.ndarray | None = None) -> list[PersonFrame]:
        """Set `track_id` on each person (in place) and return the people.

        Detections too weak to start a track and not matched to one are dropped from the
        returned list (they would be a one-frame ghost in the stored series).
        """

        p = self.params
        self.tracks = [t for t in self.tracks
                       if (frame_index - t.last_frame) / self.fps <= p.max_lost_s]
        hists: list[np.ndarray | None] = []
        for person in people:
            pixels = None if frame_bgr is None else torso_hsv(person, frame_bgr)
            hists.append(None if pixels is None or len(pixels) == 0 else hs_histogram(pixels))
        boxes = [np.asarray(q.box_xyxy, np.float64) for q in people]
        for i in range(len(people)):
            # Behind someone (their feet higher in the image: further from the camera), the
            # torso may show the other person: its colours are neither used nor learnt.
            if any(box_iou(boxes[i], boxes[k]) > p.occlusion_iou and boxes[k][3] >= boxes[i][3]
                   for k in range(len(people)) if k != i):
                hists[i] = None
        matched: dict[int, int] = {}  # person index -> track index
        if people and self.tracks:
            perm = self._permutation(np.asarray(people[0].keypoints_2d).shape[0])
            cost = np.full((len(people), len(self.tracks)), 1e6)
            dists = self._keypoint_distances(people, frame_index, perm)
            for i, person in enumerate(people):
                for k, track in enumerate(self.tracks):
                    c = self._cost(track, person, hists[i], frame_index, float(dists[i, k]))
                    if math.isfinite(c):
                        cost[i, k] = c
            matched = _assign(cost, p.max_cost)
        kept: list[PersonFrame] = []
        for i, person in enumerate(people):
            if i in matched:
                track = self.tracks[matched[i]]
                self._refresh(track, person, hists[i], frame_index)
            elif person.score >= p.min_new_score:
                track = self._new_track(person, hists[i], frame_index)
            else:
                continue
            person.track_id = track.id
            kept.append(person)
        return kept

    def _new_track(self, person: PersonFrame, hist: np.ndarray | None, frame_index: int) -> _Track:
        track = _Track(
            id=self.next_id, box=np.asarray(person.box_xyxy, np.float64).copy(),
            keypoints=np.asarray(person.keypoints_2d, np.float64).copy(),
            confidences=np.asarray(person.confidences, np.float64).copy(),
            velocity=np.zeros(2), last_frame=frame_index, hist=hist,
        )
        self.next_id += 1
        self.tracks.append(track)
        return track

    def _refresh(self, track: _Track, person: PersonFrame, hist: np.ndarray | None,
                 frame_index: int) -> None:
        box = np.asarray(person.box_xyxy, np.float64)
        gap = max(1, frame_index - track.last_frame)
        step = ((box[:2] + box[2:]) - (track.box[:2] + track.box[2:])) / 2 / gap
        track.velocity = 0.5 * track.velocity + 0.5 * step
        track.box = box.copy()
        track.keypoints = np.asarray(person.keypoints_2d, np.float64).copy()
        track.confidences = np.asarray(person.confidences, np.float64).copy()
        track.last_frame = frame_index
        track.hits += 1
        if hist is not None:
            if track.hist is None:
                track.hist = hist
            else:
                r = self.params.appearance_rate
                track.hist = (1.0 - r) * track.hist + r * hist

    # -- resume -----------------------------------------------------------------------
    def get_state(self) -> dict[str, Any]:
        """Everything needed to continue exactly where this tracker is, as plain JSON."""
        return {
            "version": _STATE_VERSION, "next_id": self.next_id,
            "tracks": [t.to_json() for t in self.tracks],
        }

    def set_state(self, state: dict[str, Any]) -> None:
        if int(state.get("version", -1)) != _STATE_VERSION:
            raise InvalidInput("The saved tracking state is from another version; "
                               "process the recording again from the start.")
        self.next_id = int(state["next_id"])
        self.tracks = [_Track.from_json(d) for d in state["tracks"]]
