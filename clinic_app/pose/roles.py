"""Who each tracked person is, from evidence over the whole track, and how sure that is.

Cues, strongest first (each decision is a `RoleDecision`: role, cue, confidence 0..1, reason):

1. **manual**: a role the user stored for a track wins over everything.
2. **participants**: a track seen for less than `min_participant_s`, or in under
   `participant_share` of the frames of the most-seen track, is no participant: it is left
   `unknown` (cue "short") and blocks no decision.
3. **suit**: the therapist wears the clinic's suit (Settings; OpenCV HSV). A track whose torso
   is mostly the suit's colour (a median share of at least `suit_pixel_fraction`) in most of
   its frames (`suit_frame_ratio`) is the therapist.
4. **stature**: the participants' upright sizes at a common floor (pose.role_evidence: trunk
   and head in px over the floor contact's row, so sitting, kneeling and standing people and
   near and far ones compare). The child is the clearly smallest participant (at most
   `child_size_ratio` of the largest; a "person" under `min_size_ratio` of it is no child:
   a robot, a toy), and clearly smaller than the next person too (`min_stature_confidence`).
   Of the others, the therapist is the adult who most shares the child's
   posture and is most fully in view (a seated operator or a helper cut by the frame's edge is
   less so); the rest are "other" (parents, operators, helpers).
5. **registered**: only the child registered for the session: the main long track is the
   child, every other participant is "other".
6. **geometry**: where stature cannot tell and both heights are on record, the heights are
   tried both ways round on the two main tracks whose skeletons are read often enough; each person is placed (with the run's own
   placer) and clinic_app.geometry.floor scores it: the spread of the camera-to-floor
   distances the feet give under one shared floor pitch, plus how far the placed statures are
   from the records; each frame weighted by how sure the model was of both skeletons. The
   lower cost by a clear margin over enough shared frames wins, unless the person it makes
   the child is no smaller at the common floor than the other.
7. **only-person**: a single participant and one role to give.

A frame whose skeleton the model doubts (a pose flag under `evidence_min_pose_flag`: a person
reported through a poor frame) is no evidence of size or geometry. Everything else stays
`unknown`. The evidence is accumulated frame by frame and kept in a
plain-JSON state, so a resumed run decides exactly as an uninterrupted one.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.patients import Role
from clinic_app.domain.sentence import Sentence
from clinic_app.domain.skeleton import PersonFrame, RoleCue, TrackRole
from clinic_app.pose import role_evidence as rev
from clinic_app.pose.tracking import torso_hsv

UNKNOWN_ROLE = TrackRole.UNKNOWN.value
OTHER_ROLE = TrackRole.OTHER.value
_STATE_VERSION = 5
_MAX_GEOMETRY_SAMPLES = 3000  # per track: enough for medians, a bounded resume state
_MAX_SIZE_SAMPLES = 3000
_SIZE_COLUMNS = 7  # _TrackEvidence.sizes
_PLACED_COLUMNS = 11  # RoleAssigner.placed
#: The clinic's suit by default: a saturated blue (OpenCV hue 100-130, i.e. 200-260 degrees).
#: The authors' published range starts at hue 90, which takes in teal and cyan shirts.
DEFAULT_SUIT_LOW, DEFAULT_SUIT_HIGH = (100, 140, 30), (130, 255, 200)


class RoleDecision(NamedTuple):
    """One track's role, the cue that decided it, how sure it is (0..1) and why, in words."""

    role: str
    cue: str
    confidence: float | None = None
    reason: str | None = None


UNDECIDED = RoleDecision(UNKNOWN_ROLE, RoleCue.UNKNOWN.value, 0.0, "no cue decided")


def _tid(person: PersonFrame) -> int:
    """The track id the tracker gave this person."""
    if person.track_id is None:
        raise ValueError("a person reached role or chunk handling without a track id")
    return int(person.track_id)


@dataclass(frozen=True)
class RoleParams:
    """The suit's colour range (OpenCV HSV) and how much evidence each cue needs."""

    suit_hsv_low: tuple[int, int, int] = DEFAULT_SUIT_LOW
    suit_hsv_high: tuple[int, int, int] = DEFAULT_SUIT_HIGH
    suit_pixel_fraction: float = 0.4  # median share of the torso's pixels in the suit colour
    suit_frame_ratio: float = 0.6  # of a track's frames, for the track to be the therapist
    min_suit_frames: int = 5
    min_participant_s: float = 0.5  # a track seen for less is no participant
    participant_share: float = 0.2  # ... nor one seen in under this share of the longest's
    child_size_ratio: float = 0.85  # the child is at most this share of the largest's size
    min_size_ratio: float = 0.35  # under this share of the largest, not a child (a robot)
    min_size_frames: int = 5
    min_stature_confidence: float = 0.5  # the child clearly smaller than the next person
    geometry_min_frames: int = 10  # sampled frames with both people seen
    geometry_stride: int = 3  # every n-th frame is placed both ways for the geometric cue
    geometry_margin_m: float = 0.05  # the better assignment's cost lower by at least this
    stature_weight: float = 1.0  # weight of the stature term against the floor term
    #: a frame whose skeleton's pose flag is under this is no evidence of size or geometry
    evidence_min_pose_flag: float = 0.5
    #: a geometry frame counts with (the lower mean joint confidence of the two skeletons) to
    #: this power: 0.9 counts 0.66 of a sure frame, 0.7 0.24, 0.6 0.13
    geometry_confidence_power: float = 4.0

    def __post_init__(self) -> None:
        for name in ("suit_hsv_low", "suit_hsv_high"):
            v = getattr(self, name)
            if len(v) != 3 or not all(0 <= int(c) <= 255 for c in v) or int(v[0]) > 180:
                raise InvalidInput(
                    "The suit colour {name} bound must be three numbers H (0-180), S (0-255), "
                    "V (0-255).", name=name.split('_')[-1]
                )
        if any(int(a) > int(b) for a, b in zip(self.suit_hsv_low, self.suit_hsv_high, strict=True)):
            raise InvalidInput("Each lower suit colour bound must be at most the upper one.")
        if not (0.0 < self.suit_pixel_fraction <= 1.0 and 0.0 < self.suit_frame_ratio <= 1.0):
            raise InvalidInput("The suit fractions must be between 0 and 1.")

    def as_dict(self) -> dict[str, Any]:
        return {k: list(v) if isinstance(v, tuple) else v for k, v in dataclasses.asdict(self).items()}


def suit_fraction(hsv_pixels: np.ndarray, params: RoleParams) -> float:
    """Fraction of HSV pixels (n, 3) inside the suit range, bounds included (cv2.inRange)."""
    return rev.suit_share(hsv_pixels, params.suit_hsv_low, params.suit_hsv_high)


@dataclass
class _TrackEvidence:
    frames: int = 0  # frames with a readable torso
    suit_frames: int = 0  # ... whose torso was mostly the suit's colour
    suit_share_sum: float = 0.0
    seen: int = 0  # frames the track was present at all
    box_height_px: float = 0.0  # sum over the frames seen, for the mean apparent size
    #: rows [upright size px, floor row px, feet seen 0/1, posture code, frame height px,
    #: pose flag, mean joint confidence] (role_evidence.skeleton_quality)
    sizes: list[list[float]] = field(default_factory=list)
    postures: dict[str, int] = field(default_factory=dict)  # frame -> posture code, bounded


@dataclass
class RoleAssigner:
    """Accumulates role evidence per track (`observe`) and decides roles (`decide`).

    heights: the recorded height (m) of each role in the session, None if not on record;
    the therapist's key is absent when the session has no therapist registered.
    manual: track_id -> role stored by the user.
    """

    heights: dict[str, float | None]
    params: RoleParams = field(default_factory=RoleParams)
    manual: dict[int, str] = field(default_factory=dict)
    placer: Any = None  # clinic_app.geometry.placement.Placer; None: no geometric cue
    convention: str = "blazepose33"
    fps: float = 30.0
    evidence: dict[int, _TrackEvidence] = field(default_factory=dict)
    #: track -> rows [frame, foot xyz as child, stature as child, foot xyz as therapist,
    #: stature as therapist, pose flag, mean joint confidence] (metres, camera frame), every
    #: geometry_stride-th frame
    placed: dict[int, list[list[float]]] = field(default_factory=dict)

    def observe(self, people: list[PersonFrame], frame_bgr: np.ndarray | None,
                frame_index: int | None = None) -> None:
        """Add one frame's evidence; people carry track ids (Tracker.update) and pixel
        coordinates of `frame_bgr` (whose height the floor rows are measured against)."""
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
                share = suit_fraction(pixels, self.params)
                ev.frames += 1
                ev.suit_share_sum += share
                if share >= self.params.suit_pixel_fraction:
                    ev.suit_frames += 1
            height_px = frame_bgr.shape[0] if frame_bgr is not None else None
            if height_px is None:
                box_bottom = float(box[3]) if box.shape == (4,) else 0.0
                height_px = max(1, int(math.ceil(box_bottom)))
            posture = rev.posture(person)
            size = rev.size_at_floor(person, int(height_px))
            if size is not None and len(ev.sizes) < _MAX_SIZE_SAMPLES:
                upright, floor, feet = size
                ev.sizes.append([upright, floor, float(feet), float(posture), float(height_px),
                                 *rev.skeleton_quality(person)])
            if frame_index is not None and len(ev.postures) < _MAX_SIZE_SAMPLES:
                ev.postures[str(int(frame_index))] = posture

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
        for p in tracked:
            row[_tid(p)] += list(rev.skeleton_quality(p))
        for tid, values in row.items():
            samples = self.placed.setdefault(tid, [])
            if len(samples) < _MAX_GEOMETRY_SAMPLES and all(map(math.isfinite, values)):
                samples.append(values)

    # -- the evidence, judged over each track ------------------------------------------------
    def participants(self, exclude: set[int] = frozenset()) -> list[int]:  # type: ignore[assignment]
        """Tracks seen long enough to be a session's participant: the often seen ones first,
        larger in the image first, then the others, most seen first."""
        tracks = [t for t in self.evidence if t not in exclude]
        if not tracks:
            return []
        most = max(self.evidence[t].seen for t in self.evidence)
        need = max(self.params.min_participant_s * self.fps, self.params.participant_share * most)
        keep = [t for t in tracks if self.evidence[t].seen >= need]

        def key(t: int) -> tuple[int, float, int, int]:
            # seen in at least half as many frames as the most-seen: larger in the image first
            # (a bystander at the back of the room is as present as the child but smaller)
            ev = self.evidence[t]
            often = ev.seen * 2 >= most
            size = ev.box_height_px / ev.seen if ev.seen else 0.0
            return (0 if often else 1, -size if often else 0.0, -ev.seen, t)

        return sorted(keep, key=key)

    def suit_evidence(self, tid: int) -> tuple[float, float]:
        """(share of frames whose torso is mostly suit, mean share of torso pixels)."""
        ev = self.evidence.get(tid)
        if ev is None or ev.frames == 0:
            return 0.0, 0.0
        return ev.suit_frames / ev.frames, ev.suit_share_sum / ev.frames

    def _suit_track(self, candidates: list[int]) -> int | None:
        p = self.params
        best, best_ratio = None, 0.0
        for tid in sorted(candidates):
            ev = self.evidence[tid]
            if ev.suit_frames < p.min_suit_frames or ev.frames == 0:
                continue
            ratio = ev.suit_frames / ev.frames
            if ratio >= p.suit_frame_ratio and ratio > best_ratio:
                best, best_ratio = tid, ratio
        return best

    def horizon_row(self) -> float:
        """The image row (px) where the floor's horizon lies, fitted on all tracks at once.

        A person of upright size U at depth Z on a floor seen from a camera at height C is
        f U / Z px tall and stands (floor_row - horizon) = f C / Z px below the horizon, so
        upright_px / (floor_row - horizon) is the same in every frame of one person, whatever
        the distance. The horizon is the row that makes it most constant over each track's
        frames where the person stands with the feet seen (people who walk nearer and further
        pin it down; a seated person's floor contact, crossed legs or knees, moves with the
        legs' pose rather than with the depth, and would fit noise); a small prior keeps it
        at the frame's top edge (a camera looking down at a room) where nobody moves in depth.
        """
        rows = [np.asarray([r for r in self._sure_sizes(ev) if r[2] > 0
                            and int(r[3]) == rev.STANDING], np.float64).reshape(-1, _SIZE_COLUMNS)
                for ev in self.evidence.values()]
        rows = [r for r in rows if len(r) >= self.params.min_size_frames]
        if not rows:
            return 0.0
        frame_h = float(max(r[:, 4].max() for r in rows))
        lowest = float(min(r[:, 1].min() for r in rows))
        candidates = np.linspace(-frame_h, lowest - 0.05 * frame_h, 60)

        def cost(y_h: float) -> float:
            spread = sum(float(np.var(np.log(r[:, 0] / (r[:, 1] - y_h)))) * len(r) for r in rows)
            return spread / sum(len(r) for r in rows) + 0.002 * (y_h / frame_h) ** 2

        return float(min(candidates, key=cost)) if lowest > 0 else 0.0

    def _sure_sizes(self, ev: _TrackEvidence) -> list[list[float]]:
        """The size rows of frames whose skeleton the landmark model was sure of (pose flag
        of at least evidence_min_pose_flag): a person held through a few poor frames
        (pose.blazepose.backend) is still followed there, but a skeleton the model doubts
        is drawn anywhere near the person, and one such frame is enough to move a median
        made of a few dozen."""
        bar = self.params.evidence_min_pose_flag
        return [r for r in ev.sizes if r[5] >= bar]

    def size(self, tid: int, horizon: float | None = None) -> float | None:
        """Median upright size at the common floor: upright px / (floor row - horizon row)."""
        ev = self.evidence.get(tid)
        if ev is None or len(ev.sizes) < self.params.min_size_frames:
            return None
        y_h = self.horizon_row() if horizon is None else horizon
        r = np.asarray(self._sure_sizes(ev), np.float64).reshape(-1, _SIZE_COLUMNS)
        # Only frames whose floor contact is seen: the feet, or for someone sitting (told by
        # the skeleton's thighs) the hips and knees they sit on. A person cut by the frame's
        # bottom edge (or turned away, feet hidden) has no readable size, and a wrong child
        # is worse than none.
        contact = (r[:, 2] > 0) | ((r[:, 3] == rev.SITTING) & (r[:, 1] < r[:, 4] - 1.0))
        below = (r[:, 1] > y_h + 1.0) & contact
        if int(below.sum()) < self.params.min_size_frames:
            return None
        return float(np.median(r[below, 0] / (r[below, 1] - y_h)))

    def _posture_shares(self, tid: int) -> dict[int, float]:
        rows = self.evidence[tid].sizes
        if not rows:
            return {}
        codes = np.array([int(r[3]) for r in rows])
        return {c: float(np.mean(codes == c)) for c in rev.POSTURE_NAMES}

    def _posture_words(self, tid: int) -> str:
        shares = self._posture_shares(tid)
        if not shares:
            return Sentence("posture not seen")
        code = max(shares, key=lambda c: shares[c])
        return Sentence("{posture} {share:.0%} of the time", posture=rev.POSTURE_NAMES[code],
                        share=shares[code])

    def _agreement(self, a: int, b: int) -> float:
        """Share of the frames both were seen in which a and b had the same posture."""
        pa, pb = self.evidence[a].postures, self.evidence[b].postures
        shared = [f for f in pa if f in pb and pa[f] != rev.UNKNOWN_POSTURE]
        if not shared:
            return 0.0
        return float(np.mean([pa[f] == pb[f] for f in shared]))

    def _in_view(self, tid: int) -> float:
        rows = self.evidence[tid].sizes
        return float(np.mean([r[2] for r in rows])) if rows else 0.0

    def _stature_child(self, candidates: list[int], largest: float | None = None
                       ) -> tuple[int, float, str] | None:
        """(child track, confidence, reason) where the sizes single one out clearly."""
        p = self.params
        y_h = self.horizon_row()
        sized = [(self.size(t, y_h), t) for t in candidates]
        known = sorted((s, t) for s, t in sized if s is not None)
        if not known:
            return None
        top = max([s for s, _ in known] + ([largest] if largest else []))
        plausible = [(s, t) for s, t in known if s >= p.min_size_ratio * top]
        if len(plausible) < 2 and largest is None:
            return None
        small, child = plausible[0] if plausible else (None, None)
        if small is None or child is None or small > p.child_size_ratio * top:
            return None
        nxt = plausible[1][0] if len(plausible) > 1 else top
        conf = float(np.clip((1.0 - small / nxt) / (2 * (1.0 - p.child_size_ratio)), 0.0, 1.0))
        if conf < p.min_stature_confidence:
            return None  # not clearly smaller than the next person: another cue decides
        reason = Sentence("smallest at the common floor: {share:.0%} of the largest "
                          "participant's upright size ({posture})", share=small / top,
                          posture=self._posture_words(child))
        return child, conf, reason

    def _therapist_among(self, adults: list[int], child: int | None) -> tuple[int, float, str]:
        """The adult most like the child's partner: sharing the child's posture, in view,
        present; with the confidence of the margin over the next one."""
        most = max(self.evidence[t].seen for t in adults)

        def score(t: int) -> float:
            agree = self._agreement(t, child) if child is not None else 0.0
            return agree + self._in_view(t) + self.evidence[t].seen / most

        ranked = sorted(adults, key=lambda t: (-score(t), t))
        best = ranked[0]
        margin = score(best) - score(ranked[1]) if len(ranked) > 1 else 1.0
        conf = float(np.clip(0.5 + margin, 0.0, 1.0)) if len(ranked) > 1 else 0.8
        reason = Sentence("the adult beside the child: same posture in {agreement:.0%} of "
                          "shared frames, feet in view {in_view:.0%}, {posture}",
                          agreement=self._agreement(best, child) if child is not None else 0.0,
                          in_view=self._in_view(best), posture=self._posture_words(best))
        return best, conf, reason

    def geometry_scores(self, a: int, b: int) -> tuple[float, float, int] | None:
        """Cost (m) with a as the child and b the therapist, the other way round, and the
        number of shared frames; None without both heights or shared frames.

        Cost = spread of the two people's camera-to-floor distances under one shared floor
        pitch (geometry.floor.shared_floor_offsets) + stature_weight * mean |placed stature -
        recorded height|, over the frames where the model was sure of both skeletons (pose
        flags of evidence_min_pose_flag), each weighted by how confident their joints were
        (geometry_confidence_power).
        """
        from clinic_app.geometry.floor import shared_floor_offsets, weighted_median

        hc, ht = self.heights.get(Role.CHILD), self.heights.get(Role.THERAPIST)
        if hc is None or ht is None:
            return None
        ra = np.asarray(self.placed.get(a, []), np.float64).reshape(-1, _PLACED_COLUMNS)
        rb = np.asarray(self.placed.get(b, []), np.float64).reshape(-1, _PLACED_COLUMNS)
        shared, ia, ib = np.intersect1d(ra[:, 0], rb[:, 0], return_indices=True)
        if shared.size == 0:
            return None
        ra, rb = ra[ia], rb[ib]
        # frames where the model was sure of both skeletons (see _sure_sizes): a doubtful
        # skeleton's feet placed off the floor tilt the floor fitted on every foot
        bar = self.params.evidence_min_pose_flag
        sure = (ra[:, 9] >= bar) & (rb[:, 9] >= bar)
        if not sure.any():
            return None
        ra, rb, shared = ra[sure], rb[sure], shared[sure]
        child, therapist = slice(1, 4), slice(5, 8)

        # Each frame counts as much as the model is sure of both skeletons' joints: one frame
        # of a half-hidden person, placed off the floor, otherwise tilts the floor fitted on
        # every foot as much as a clear frame does (role margins measured per clip: `bench
        # children`, tests/pose/test_role_evidence.py).
        w = np.minimum(ra[:, 10], rb[:, 10]).clip(0.0, 1.0) ** self.params.geometry_confidence_power
        if not w.sum() > 0:
            return None

        def cost(first: np.ndarray, first_col: slice, first_h: float, second: np.ndarray,
                 second_col: slice, second_h: float) -> float:
            offsets = shared_floor_offsets([first[:, first_col], second[:, second_col]], [w, w])
            st = [abs(weighted_median(first[:, first_col.stop], w) - first_h),
                  abs(weighted_median(second[:, second_col.stop], w) - second_h)]
            return float(np.std(offsets)) + self.params.stature_weight * float(np.mean(st))

        a_child = cost(ra, child, hc, rb, therapist, ht)
        a_therapist = cost(ra, therapist, ht, rb, child, hc)
        return a_child, a_therapist, int(shared.size)

    # -- decisions ------------------------------------------------------------------------
    def decide(self) -> dict[int, RoleDecision]:
        """track_id -> RoleDecision for every track seen so far (and every manual one)."""
        out: dict[int, RoleDecision] = {
            int(t): RoleDecision(str(r), RoleCue.MANUAL.value, 1.0, "set by the user")
            for t, r in self.manual.items()}
        taken = {d.role for d in out.values()}
        people = self.participants(set(out))
        for tid in self.evidence:
            if tid not in out and tid not in people:
                out[tid] = RoleDecision(UNKNOWN_ROLE, RoleCue.SHORT.value, 0.0,
                                        Sentence("seen in only {frames} frames",
                                                 frames=self.evidence[tid].seen))
        free = list(people)
        child_free = Role.CHILD.value not in taken
        therapist_free = (Role.THERAPIST.value not in taken
                          and Role.THERAPIST.value in self.heights)
        suit = self._suit_track(free) if Role.THERAPIST.value not in taken else None
        if suit is not None:
            frames, share = self.suit_evidence(suit)
            out[suit] = RoleDecision(Role.THERAPIST.value, RoleCue.SUIT.value,
                                     float(min(1.0, frames)),
                                     Sentence("suit colour on {share:.0%} of the torso, in "
                                              "{frames:.0%} of the frames", share=share,
                                              frames=frames))
            free.remove(suit)
            therapist_free = False
        if child_free and free:
            found = self._stature_child(free, self.size(suit) if suit is not None else None)
            if found is not None:
                child, conf, reason = found
                out[child] = RoleDecision(Role.CHILD.value, RoleCue.STATURE.value, conf, reason)
                free.remove(child)
                child_free = False
                if therapist_free and free:
                    t, c, why = self._therapist_among(free, child)
                    out[t] = RoleDecision(Role.THERAPIST.value, RoleCue.STATURE.value,
                                          min(c, conf), why)
                    free.remove(t)
                    therapist_free = False
        rest_cue = RoleCue.STATURE
        if child_free and free and Role.THERAPIST.value not in self.heights:
            rest_cue = RoleCue.REGISTERED
            # only the child registered: the main long track is the child
            main = max(free, key=lambda t: (self.evidence[t].seen, -t))
            second = max((self.evidence[t].seen for t in free if t != main), default=0)
            conf = 1.0 - second / max(1, self.evidence[main].seen)
            cue = RoleCue.ONLY_PERSON if len(free) == 1 else RoleCue.REGISTERED
            out[main] = RoleDecision(Role.CHILD.value, cue.value, float(max(conf, 0.5)),
                                     Sentence("only the child is registered; seen in {frames} "
                                              "frames, the most",
                                              frames=self.evidence[main].seen))
            free.remove(main)
            child_free = False
        # Only skeletons read often enough (hips and shoulders seen) take part: a landmark fit
        # on someone mostly out of view places a body anywhere.
        readable = [t for t in free if len(self.evidence[t].sizes) >= self.params.min_size_frames]
        if child_free and therapist_free and len(readable) >= 2:
            decided = self._geometry(readable[0], readable[1])
            if decided is not None:
                out.update(decided)
                rest_cue = RoleCue.GEOMETRY
                free = [t for t in free if t not in decided]
                child_free = therapist_free = False
        if (child_free or therapist_free) and len(free) == 1 and not (
                child_free and therapist_free):
            left = Role.CHILD.value if child_free else Role.THERAPIST.value
            cue = (RoleCue.SUIT if suit is not None else
                   RoleCue.MANUAL if taken else RoleCue.ONLY_PERSON)
            out[free[0]] = RoleDecision(left, cue.value, 0.5 if suit is None else out[suit][2],
                                        Sentence("the one participant besides the suit")
                                        if suit is not None
                                        else Sentence("the one participant left"))
            free = []
            child_free = therapist_free = False
        for tid in free:
            if not child_free:  # the session's roles are given: the rest are someone else
                out[tid] = RoleDecision(OTHER_ROLE, rest_cue.value, 0.5,
                                        Sentence("another participant ({posture})",
                                                 posture=self._posture_words(tid)))
            else:
                out[tid] = UNDECIDED
        return out

    def _geometry(self, a: int, b: int) -> dict[int, RoleDecision] | None:
        scores = self.geometry_scores(a, b)
        p = self.params
        if scores is None or scores[2] < p.geometry_min_frames:
            return None
        a_child, a_therapist, n = scores
        conf = float(np.clip(abs(a_child - a_therapist) / (4 * p.geometry_margin_m), 0.0, 1.0))
        why = Sentence("heights tried both ways on {frames} frames: cost {low:.2f} m against "
                       "{high:.2f} m", frames=n, low=min(a_child, a_therapist),
                       high=max(a_child, a_therapist))
        if a_child + p.geometry_margin_m <= a_therapist:
            child, therapist = a, b
        elif a_therapist + p.geometry_margin_m <= a_child:
            child, therapist = b, a
        else:
            return None
        y_h = self.horizon_row()
        sizes = self.size(child, y_h), self.size(therapist, y_h)
        if sizes[0] is not None and sizes[1] is not None and sizes[0] >= sizes[1]:
            # The heights fit better the other way round than the people's own sizes at the
            # common floor say: two adults (Pose2Sim multi_cam01) or a misread skeleton; a
            # wrong child is worse than none.
            return None
        return {child: RoleDecision(Role.CHILD.value, RoleCue.GEOMETRY.value, conf, why),
                therapist: RoleDecision(Role.THERAPIST.value, RoleCue.GEOMETRY.value, conf, why)}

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
