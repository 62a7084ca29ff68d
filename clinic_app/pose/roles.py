"""Which track is the therapist and which the child, and which cue decided it.

Cues, strongest first (each decision is recorded as a `RoleCue`):

1. **manual**: a role the user stored for a track wins over everything.
2. **suit**: the therapist wears a blue suit. A track whose torso shows enough pixels in the
   clinic's HSV range (OpenCV ranges, H 0..180; the authors' default [90, 140, 0] to
   [150, 255, 174]) in enough of its frames is the therapist; the other people are the child.
3. **geometry**: where no suit is seen, the two recorded heights are tried both ways round on
   the two main tracks. Scaled to its recorded height H, a person's feet lie at
   y_feet = H * r in the camera frame, with r = (t_y + foot_y) / stature_own the foot height
   in units of the body's own stature under eq. 1-2 (t_y and the body's own scale do not depend
   on the focal length). Two people on one floor seen by a roughly level camera have the same
   y_feet (the camera's height above the floor), posture notwithstanding: a seated child's
   feet are still on the floor. The assignment whose two floor heights agree better, by a
   clear margin over enough shared frames, wins. (A head-to-body proportion does not separate
   children from adults: it is not used.)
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
from clinic_app.domain.skeleton import PersonFrame, RoleCue
from clinic_app.pose.tracking import torso_hsv

UNKNOWN_ROLE = "unknown"
_STATE_VERSION = 1
_FOOT_JOINTS = ("left_ankle", "right_ankle", "left_heel", "right_heel")
_MAX_GEOMETRY_SAMPLES = 5000  # per pair of tracks: enough for a median, bounded state size


@dataclass(frozen=True)
class RoleParams:
    """The suit's colour range (OpenCV HSV) and how much evidence each cue needs."""

    suit_hsv_low: tuple[int, int, int] = (90, 140, 0)
    suit_hsv_high: tuple[int, int, int] = (150, 255, 174)
    suit_pixel_fraction: float = 0.3  # of the torso's pixels, for a frame to show the suit
    suit_frame_ratio: float = 0.5  # of a track's frames, for the track to be the therapist
    min_suit_frames: int = 3
    geometry_min_frames: int = 10  # frames with both people seen
    geometry_margin: float = 0.7  # the better assignment's floor mismatch below this x the other
    mu: float = 2.0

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


def foot_height_ratio(person: PersonFrame, image_size: tuple[int, int], mu: float = 2.0) -> float:
    """r = (t_y + foot_y) / own stature: the feet's height in the camera frame per metre of body.

    Under eq. 1-2 the x and y of the translation do not depend on f (only the depth does), so
    any focal length serves; scaling the body to a height H puts the feet at H * r.
    NaN when the stature or the feet cannot be read.
    """
    from clinic_app.geometry.conventions import get_convention
    from clinic_app.geometry.placement import translation_from_weak_perspective
    from clinic_app.geometry.stature import estimate_stature_m

    conv = get_convention(person.convention)
    joints = np.asarray(person.joints_3d, np.float64)
    feet = [conv.index(n) for n in _FOOT_JOINTS if conv.has(n)]
    if not feet:
        return math.nan
    own = float(estimate_stature_m(joints, conv))
    if not (np.isfinite(own) and own > 0):
        return math.nan
    t = translation_from_weak_perspective(
        np.asarray(person.cam, np.float64), np.asarray(person.box_xyxy, np.float64),
        image_size, 1000.0, mu,
    )
    foot_y = float(np.mean(joints[feet, 1]))
    value = (float(t[1]) + foot_y) / own
    return value if np.isfinite(value) else math.nan


@dataclass
class _TrackEvidence:
    frames: int = 0  # frames with a readable torso
    suit_frames: int = 0
    seen: int = 0  # frames the track was present at all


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
    evidence: dict[int, _TrackEvidence] = field(default_factory=dict)
    pairs: dict[str, list[list[float]]] = field(default_factory=dict)  # "a,b" -> [[r_a, r_b]...]

    def observe(self, people: list[PersonFrame], frame_bgr: np.ndarray | None,
                image_size: tuple[int, int]) -> None:
        """Add one frame's evidence; people must carry track ids (see Tracker.update)."""
        ratios: dict[int, float] = {}
        for person in people:
            if person.track_id is None:
                continue
            ev = self.evidence.setdefault(int(person.track_id), _TrackEvidence())
            ev.seen += 1
            pixels = None if frame_bgr is None else torso_hsv(person, frame_bgr)
            if pixels is not None and len(pixels) > 0:
                ev.frames += 1
                if suit_fraction(pixels, self.params) >= self.params.suit_pixel_fraction:
                    ev.suit_frames += 1
            r = foot_height_ratio(person, image_size, self.params.mu)
            if math.isfinite(r):
                ratios[int(person.track_id)] = r
        ids = sorted(ratios)
        for i, a in enumerate(ids):
            for b in ids[i + 1:]:
                samples = self.pairs.setdefault(f"{a},{b}", [])
                if len(samples) < _MAX_GEOMETRY_SAMPLES:
                    samples.append([ratios[a], ratios[b]])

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
        """Tracks by how often they were seen, most first (ties by id)."""
        return sorted((t for t in self.evidence if t not in exclude),
                      key=lambda t: (-self.evidence[t].seen, t))

    def geometry_scores(self, a: int, b: int) -> tuple[float, float, int] | None:
        """Median floor-height mismatch (m) with a as the child, and with a as the therapist."""
        hc, ht = self.heights.get(Role.CHILD), self.heights.get(Role.THERAPIST)
        if hc is None or ht is None:
            return None
        key, flip = (f"{a},{b}", False) if a < b else (f"{b},{a}", True)
        samples = np.asarray(self.pairs.get(key, []), np.float64).reshape(-1, 2)
        if flip:
            samples = samples[:, ::-1]
        if samples.shape[0] == 0:
            return None
        a_child = float(np.median(np.abs(hc * samples[:, 0] - ht * samples[:, 1])))
        a_therapist = float(np.median(np.abs(ht * samples[:, 0] - hc * samples[:, 1])))
        return a_child, a_therapist, int(samples.shape[0])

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
                m = self.params.geometry_margin
                if a_child < m * a_therapist:
                    out[main[0]] = (Role.CHILD.value, RoleCue.GEOMETRY.value)
                    out[main[1]] = (Role.THERAPIST.value, RoleCue.GEOMETRY.value)
                elif a_therapist < m * a_child:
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
            "pairs": {k: [list(map(float, s)) for s in v] for k, v in self.pairs.items()},
        }

    def set_state(self, state: dict[str, Any]) -> None:
        if int(state.get("version", -1)) != _STATE_VERSION:
            raise InvalidInput("The saved role evidence is from another version; "
                               "process the recording again from the start.")
        self.evidence = {int(t): _TrackEvidence(**e) for t, e in state["evidence"].items()}
        self.pairs = {k: [list(s) for s in v] for k, v in state["pairs"].items()}
