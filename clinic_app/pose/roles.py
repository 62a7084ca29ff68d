"""Which track is the therapist and which the child, and which cue decided it.

Cues, strongest first (each decision is recorded as a `RoleCue`):

1. **manual**: a role the user stored for a track wins over everything.
2. **suit**: the therapist wears a blue suit. A track whose torso shows enough pixels in the
   clinic's HSV range (OpenCV ranges, H 0..180; the authors' default [90, 140, 0] to
   [150, 255, 174]) in enough of its frames is the therapist; the other people are the child.
3. **geometry**: where no suit is seen, the two recorded heights are tried both ways round on
   the two main tracks. Each person is placed (with the run's own placer: CRMH-p's f comes
   from the height, metric-height scales the body to it) under each assignment, and
   clinic_app.geometry.floor scores it: the spread of the camera-to-floor distances the two
   people's feet give under one shared floor pitch, plus how far the placed statures are from
   the records. Feet stay on the floor when a child sits, so the floor term holds in any
   posture. The assignment with the lower cost wins if it is lower by a clear margin over
   enough shared frames. (A head-to-body proportion does not separate children from adults:
   it is not used.)
4. **only-person**: a single person in view, and the session has only one role to give.

Everything else stays `unknown`. The evidence is accumulated frame by frame and kept in a
plain-JSON state, so a resumed run decides exactly as an uninterrupted one.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.patients import Role
from clinic_app.domain.skeleton import PersonFrame, RoleCue, TrackRole
from clinic_app.pose.tracking import torso_hsv

UNKNOWN_ROLE = TrackRole.UNKNOWN.value
_STATE_VERSION = 3
_MAX_GEOMETRY_SAMPLES = 3000  # per track: enough for medians, a bounded resume state



def _tid(person: PersonFrame) -> int:
    """The track id the tracker gave this person."""
    if person.track_id is None:
        raise ValueError("a person reached role or chunk handling without a track id")
    return int(person.track_id)

@dataclass(frozen=True)
class RoleParams:
    """The suit's colour range (OpenCV HSV) and how much evidence each cue needs."""

    suit_hsv_low: tuple[int, int, int] = (90, 140, 0)
    suit_hsv_high: tuple[int, int, int] = (150, 255, 174)
    suit_pixel_fraction: float = 0.3  # of the torso's pixels, for a frame to show the suit
    suit_frame_ratio: float = 0.5  # of a track's frames, for the track to be the therapist
    min_suit_frames: int = 3
    geometry_min_frames: int = 10  # sampled frames with both people seen
    geometry_stride: int = 3  # every n-th frame is placed both ways for the geometric cue
    geometry_margin_m: float = 0.05  # the better assignment's cost lower by at least this
    stature_weight: float = 1.0  # weight of the stature term against the floor term

    def __post_init__(self) -> None:
        for name in ("suit_hsv_low", "suit_hsv_high"):
            v = getattr(self, name)
            if len(v) != 3 or not all(0 <= int(c) <= 255 for c in v) or int(v[0]) > 180:
                raise InvalidInput(
                    f"The suit colour {name.split('_')[-1]} bound must be three numbers "
                    "H (0-180), S (0-255), V (0-255)."
                )
        if any(int(a) > int(b) for a, b in zip(self.suit_hsv_low, self.suit_hsv_high, strict=True)):
            raise InvalidInput("Each lower suit colour bound must be at most the upper one.")
        if not (0.0 < self.suit_pixel_fraction <= 1.0 and 0.0 < self.suit_frame_ratio <= 1.0):
            raise InvalidInput("The suit fractions must be between 0 and 1.")

    def as_dict(self) -> dict[str, Any]:
        return {k: list(v) if isinstance(v, tuple) else v for k, v in dataclasses.asdict(self).items()}


def suit_fraction(hsv_pixels: np.ndarray, params: RoleParams) -> float:
    """Fraction of HSV pixels (n, 3) inside the suit range, bounds included (cv2.inRange)."""
    if hsv_pixels.size == 0:
        return 0.0
    lo = np.asarray(params.suit_hsv_low, np.int32)
    hi = np.asarray(params.suit_hsv_high, np.int32)
    px = hsv_pixels.astype(np.int32)
    inside = np.all((px >= lo) & (px <= hi), axis=1)
    return float(inside.mean())


@dataclass
class _TrackEvidence:
    frames: int = 0  # frames with a readable torso
    suit_frames: int = 0
    seen: int = 0  # frames the track was present at all
    box_height_px: float = 0.0  # sum over the frames seen, for the mean apparent size


@dataclass
class RoleAssigner:
    """Accumulates role evidence per track (`observe`) and decides roles (`decide`).

    heights: the recorded height (m) of each role in the session, None if not on record or
    the role is absent (a session without a therapist registered).
    manual: track_id -> role stored by the user.
    """

    heights: dict[str, float | None]
    params: RoleParams = field(default_factory=RoleParams)
    manual: dict[int, str] = field(default_factory=dict)
    placer: Any = None  # clinic_app.geometry.placement.Placer; None: no geometric cue
    convention: str = "blazepose33"
    evidence: dict[int, _TrackEvidence] = field(default_factory=dict)
    #: track -> rows [frame, foot xyz as child, stature as child, foot xyz as therapist,
    #: stature as therapist] (metres, camera frame), every geometry_stride-th frame
    placed: dict[int, list[list[float]]] = field(default_factory=dict)

    def observe(self, people: list[PersonFrame], frame_bgr: np.ndarray | None) -> None:
        """Add one frame's suit evidence; people carry track ids (Tracker.update) and pixel
        coordinates of `frame_bgr`."""
        for person in people:
            if person.track_id is None:
                continue
            ev = self.evidence.setdefault(int(person.track_id), _TrackEvidence())
            ev.seen += 1
            box = np.asarray(person.box_xyxy, dtype=np.float64)
            if box.shape == (4,) and np.isfinite(box).all():
                ev.box_height_px += float(box[3] - box[1])
            pixels = None if frame_bgr is None else torso_hsv(person, frame_bgr)
            if pixels is not None and len(pixels) > 0:
                ev.frames += 1
                if suit_fraction(pixels, self.params) >= self.params.suit_pixel_fraction:
                    ev.suit_frames += 1

    def observe_geometry(self, frame_index: int, people: list[PersonFrame],
                         image_size: tuple[int, int]) -> None:
        """Place each person under both recorded heights (every geometry_stride-th frame).

        people and image_size in pixels of the original frame (what the placer expects).
        """
        hc, ht = self.heights.get(Role.CHILD), self.heights.get(Role.THERAPIST)
        if self.placer is None or hc is None or ht is None or len(people) < 2:
            return
        if frame_index % max(1, self.params.geometry_stride):
            return
        from clinic_app.geometry.floor import foot_points
        from clinic_app.geometry.placement import place_joints
        from clinic_app.geometry.stature import estimate_stature_m

        tracked = [dataclasses.replace(p) for p in people if p.track_id is not None]
        if len(tracked) < 2:
            return
        row: dict[int, list[float]] = {_tid(p): [float(frame_index)] for p in tracked}
        for h in (hc, ht):
            joints = place_joints(self.placer, tracked, [h] * len(tracked), image_size)
            feet = foot_points(joints, self.convention)
            statures = estimate_stature_m(joints, self.convention)
            for p, foot, st in zip(tracked, feet, statures, strict=True):
                row[_tid(p)] += [float(v) for v in foot] + [float(st)]
        for tid, values in row.items():
            samples = self.placed.setdefault(tid, [])
            if len(samples) < _MAX_GEOMETRY_SAMPLES and all(map(math.isfinite, values)):
                samples.append(values)

    # -- decisions ------------------------------------------------------------------------
    def _suit_track(self) -> int | None:
        p = self.params
        best, best_ratio = None, 0.0
        for tid, ev in sorted(self.evidence.items()):
            if ev.suit_frames < p.min_suit_frames or ev.frames == 0:
                continue
            ratio = ev.suit_frames / ev.frames
            if ratio >= p.suit_frame_ratio and ratio > best_ratio:
                best, best_ratio = tid, ratio
        return best

    def _main_tracks(self, exclude: set[int]) -> list[int]:
        """The session's participants first: tracks seen in at least half as many frames as
        the most-seen one, larger in the image first (a bystander at the back of the room is
        as present as the child but smaller); then the rarely seen ones, most seen first."""
        tracks = [t for t in self.evidence if t not in exclude]
        if not tracks:
            return []
        most = max(self.evidence[t].seen for t in tracks)

        def key(t: int) -> tuple[int, float, int, int]:
            ev = self.evidence[t]
            often = ev.seen * 2 >= most
            size = ev.box_height_px / ev.seen if ev.seen else 0.0
            return (0 if often else 1, -size if often else 0.0, -ev.seen, t)

        return sorted(tracks, key=key)

    def geometry_scores(self, a: int, b: int) -> tuple[float, float, int] | None:
        """Cost (m) with a as the child and b the therapist, the other way round, and the
        number of shared frames; None without both heights or shared frames.

        Cost = spread of the two people's camera-to-floor distances under one shared floor
        pitch (geometry.floor.shared_floor_offsets) + stature_weight * mean |placed stature -
        recorded height|.
        """
        from clinic_app.geometry.floor import shared_floor_offsets

        hc, ht = self.heights.get(Role.CHILD), self.heights.get(Role.THERAPIST)
        if hc is None or ht is None:
            return None
        ra = np.asarray(self.placed.get(a, []), np.float64).reshape(-1, 9)
        rb = np.asarray(self.placed.get(b, []), np.float64).reshape(-1, 9)
        shared, ia, ib = np.intersect1d(ra[:, 0], rb[:, 0], return_indices=True)
        if shared.size == 0:
            return None
        ra, rb = ra[ia], rb[ib]
        child, therapist = slice(1, 4), slice(5, 8)

        def cost(first: np.ndarray, first_col: slice, first_h: float, second: np.ndarray,
                 second_col: slice, second_h: float) -> float:
            offsets = shared_floor_offsets([first[:, first_col], second[:, second_col]])
            st = [abs(float(np.median(first[:, first_col.stop])) - first_h),
                  abs(float(np.median(second[:, second_col.stop])) - second_h)]
            return float(np.std(offsets)) + self.params.stature_weight * float(np.mean(st))

        a_child = cost(ra, child, hc, rb, therapist, ht)
        a_therapist = cost(ra, therapist, ht, rb, child, hc)
        return a_child, a_therapist, int(shared.size)

    def decide(self) -> dict[int, tuple[str, str]]:
        """track_id -> (role, cue) for every track seen so far (and every manual one)."""
        out: dict[int, tuple[str, str]] = {}
        for tid, role in self.manual.items():
            out[int(tid)] = (str(role), RoleCue.MANUAL.value)
        free = [t for t in self.evidence if t not in out]
        taken = {r for r, _ in out.values()}
        suit = None if Role.THERAPIST.value in taken else self._suit_track()
        if suit is not None and suit in free:
            out[suit] = (Role.THERAPIST.value, RoleCue.SUIT.value)
            for tid in free:
                if tid != suit:  # the child is the other person
                    out[tid] = (Role.CHILD.value, RoleCue.SUIT.value)
            return out
        if taken & {Role.THERAPIST.value, Role.CHILD.value}:
            # One role stored by the user: the person seen most besides has the other one.
            left = {Role.CHILD.value, Role.THERAPIST.value} - taken
            rest = self._main_tracks(set(out))
            if left and rest:
                out[rest[0]] = (left.pop(), RoleCue.MANUAL.value)
            for tid in free:
                out.setdefault(tid, (UNKNOWN_ROLE, RoleCue.UNKNOWN.value))
            return out
        main = self._main_tracks(set(out))
        if len(main) >= 2:
            scores = self.geometry_scores(main[0], main[1])
            if scores is not None and scores[2] >= self.params.geometry_min_frames:
                a_child, a_therapist, _ = scores
                p = self.params

                def clearly(better: float, worse: float) -> bool:
                    return better + p.geometry_margin_m <= worse

                if clearly(a_child, a_therapist):
                    out[main[0]] = (Role.CHILD.value, RoleCue.GEOMETRY.value)
                    out[main[1]] = (Role.THERAPIST.value, RoleCue.GEOMETRY.value)
                elif clearly(a_therapist, a_child):
                    out[main[0]] = (Role.THERAPIST.value, RoleCue.GEOMETRY.value)
                    out[main[1]] = (Role.CHILD.value, RoleCue.GEOMETRY.value)
        elif len(main) == 1 and Role.THERAPIST.value not in self.heights:
            out[main[0]] = (Role.CHILD.value, RoleCue.ONLY_PERSON.value)
        for tid in free:
            out.setdefault(tid, (UNKNOWN_ROLE, RoleCue.UNKNOWN.value))
        return out

    # -- resume ---------------------------------------------------------------------------
    def get_state(self) -> dict[str, Any]:
        return {
            "version": _STATE_VERSION,
            "evidence": {str(t): dataclasses.asdict(e) for t, e in self.evidence.items()},
            "placed": {str(t): [list(map(float, r)) for r in v] for t, v in self.placed.items()},
        }

    def set_state(self, state: dict[str, Any]) -> None:
        if int(state.get("version", -1)) != _STATE_VERSION:
            raise InvalidInput("The saved role evidence is from another version; "
                               "process the recording again from the start.")
        self.evidence = {int(t): _TrackEvidence(**e) for t, e in state["evidence"].items()}
        self.placed = {int(t): [list(r) for r in v] for t, v in state["placed"].items()}
