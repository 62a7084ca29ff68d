"""Data-quality flags of one session: is this session's reconstruction trustworthy?

A session with a *poor-quality* flag (POOR_FLAGS: low coverage, low confidence, no child) is
still shown in the progress charts, marked, but does not enter the trend line. The bone-length
flag is a caution printed with the session: it says the body's scale is off (distances and
speeds in metres are then off by the same factor), while the angle, smoothness and imitation
measures, which do not depend on the body's size, stay usable; dropping every such session
would leave no trend at all for a backend whose bodies are adult-sized. Flags:

- low-coverage: the child is reconstructed in less than MIN_CHILD_COVERAGE of the frames;
- low-confidence: the median landmark confidence over the child's valid frames is below
  MIN_MEDIAN_CONFIDENCE (the backend's own 0..1 visibility/score);
- implausible-bones: a median bone length (upper arm, forearm, thigh, shank; both sides
  pooled) is outside BONE_RATIO_BOUNDS times the length expected from the recorded height
  (segment proportions of Drillis & Contini 1966, see joints.BONE_STATURE_RATIO). A child placed
  with an adult-sized body (see ARCHITECTURE: BlazePose's world landmarks are adult-sized) is
  caught here;
- no-child: no frame with the child at all;
- roles-unconfirmed: nobody confirmed who is who (review's "Who is who", `tracks set-role`)
  and the cues were not sure of the child's or the therapist's role (confidence under
  MIN_ROLE_CONFIDENCE): every measure of "the child" may be someone else's. A caution, not a
  poor-quality flag: the session still enters the trends.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from clinic_app.domain.skeleton import TrackInfo
from clinic_app.metrics.joints import BONE_STATURE_RATIO, JointIndex

MIN_CHILD_COVERAGE = 0.5
MIN_MEDIAN_CONFIDENCE = 0.5
BONE_RATIO_BOUNDS = (0.7, 1.4)
MAX_BONE_FRAMES = 5000

LOW_COVERAGE = "low-coverage"
LOW_CONFIDENCE = "low-confidence"
IMPLAUSIBLE_BONES = "implausible-bones"
NO_CHILD = "no-child"
ROLES_UNCONFIRMED = "roles-unconfirmed"
MIN_ROLE_CONFIDENCE = 0.6
#: Flags that keep a session out of the trend lines.
POOR_FLAGS = frozenset({LOW_COVERAGE, LOW_CONFIDENCE, NO_CHILD})


@dataclass(frozen=True)
class Quality:
    flags: tuple[str, ...]
    median_confidence: float
    bone_ratios: dict[str, float] = field(default_factory=dict)  # measured / expected

    @property
    def poor(self) -> bool:
        """A flag of POOR_FLAGS is raised: show the session, but leave it out of trends."""
        return any(f in POOR_FLAGS for f in self.flags)


def median_bone_lengths(joints: np.ndarray, valid: np.ndarray, idx: JointIndex
                        ) -> dict[str, float]:
    """Median length (m) of each bone of BONE_STATURE_RATIO over valid frames, sides pooled.

    At most MAX_BONE_FRAMES frames, evenly spread, enter the median (an hour is 108,000): the
    median of a few thousand frames is as good and an hour's check stays fast.
    """
    j = np.asarray(joints)[np.asarray(valid, dtype=bool)]
    if j.shape[0] > MAX_BONE_FRAMES:
        j = j[np.linspace(0, j.shape[0] - 1, MAX_BONE_FRAMES).astype(np.int64)]
    j = j.astype(np.float64)
    out: dict[str, float] = {}
    for bone, (left, right, _) in BONE_STATURE_RATIO.items():
        lengths = [np.linalg.norm(j[:, idx[a]] - j[:, idx[b]], axis=1) for a, b in (left, right)]
        pooled = np.concatenate(lengths) if lengths else np.zeros(0)
        pooled = pooled[np.isfinite(pooled)]
        out[bone] = float(np.median(pooled)) if pooled.size else float("nan")
    return out


def bone_ratios(joints: np.ndarray, valid: np.ndarray, idx: JointIndex, height_m: float
                ) -> dict[str, float]:
    """Measured / expected length per bone for a person of height_m metres."""
    lengths = median_bone_lengths(joints, valid, idx)
    return {bone: lengths[bone] / (BONE_STATURE_RATIO[bone][2] * height_m) for bone in lengths}


def assess_quality(child_coverage: float, child_confidences: np.ndarray | None,
                   child_joints: np.ndarray | None, child_valid: np.ndarray | None,
                   idx: JointIndex | None, child_height_m: float | None) -> Quality:
    """The flags of one session from the child's reconstruction (coverage 0..1)."""
    if child_joints is None or child_valid is None or not np.any(child_valid):
        return Quality((NO_CHILD, LOW_COVERAGE), float("nan"))
    flags: list[str] = []
    if not child_coverage >= MIN_CHILD_COVERAGE:
        flags.append(LOW_COVERAGE)
    conf = np.asarray(child_confidences, dtype=np.float64)[np.asarray(child_valid, dtype=bool)]
    median_conf = float(np.nanmedian(conf)) if conf.size else float("nan")
    if not median_conf >= MIN_MEDIAN_CONFIDENCE:
        flags.append(LOW_CONFIDENCE)
    ratios: dict[str, float] = {}
    if child_height_m and idx is not None:
        ratios = bone_ratios(child_joints, child_valid, idx, child_height_m)
        lo, hi = BONE_RATIO_BOUNDS
        if any(np.isfinite(r) and not lo <= r <= hi for r in ratios.values()):
            flags.append(IMPLAUSIBLE_BONES)
    return Quality(tuple(flags), median_conf, ratios)


def role_flags(tracks: list[TrackInfo] | tuple[TrackInfo, ...]) -> tuple[str, ...]:
    """(ROLES_UNCONFIRMED,) when no one confirmed the roles of a run's tracks and the cues'
    confidence in its child or therapist (or in the lack of one) is low; else ()."""
    if any(t.confirmed for t in tracks):
        return ()
    main = [t for t in tracks if str(t.role) in ("child", "therapist")]
    if len(main) < 2 and tracks:
        return (ROLES_UNCONFIRMED,)  # the child or the therapist was not named at all
    confidences = [t.role_confidence for t in main]
    if any(c is None or c < MIN_ROLE_CONFIDENCE for c in confidences):
        return (ROLES_UNCONFIRMED,)
    return ()
