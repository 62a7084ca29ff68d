"""All measures of one processed recording: the child, the therapist and the pair.

Input is what the SkeletonRepository returns for a run: one SkeletonSeries per track, each with
a role. Several tracks of one role (a person lost and found again) are merged frame by frame,
keeping the track with the higher mean confidence where two overlap.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.skeleton import SkeletonSeries
from clinic_app.metrics.activity import activity
from clinic_app.metrics.angles import joint_angles
from clinic_app.metrics.catalogue import PERSON_MEASURES, SESSION_MEASURES
from clinic_app.metrics.coverage import Coverage, coverage
from clinic_app.metrics.imitation import Imitation, arm_features, imitation
from clinic_app.metrics.joints import JointIndex, joint_index
from clinic_app.metrics.proximity import body_centre, distance_series, proximity
from clinic_app.metrics.quality import Quality, assess_quality
from clinic_app.metrics.rom import range_of_motion
from clinic_app.metrics.smoothness import path_smoothness

ROLES = ("child", "therapist")


@dataclass(frozen=True)
class PersonTrack:
    """One role's valid frames only, sorted by frame: frames (n,), joints (n, J, 3) m."""

    role: str
    convention: str
    frames: np.ndarray
    joints: np.ndarray
    confidences: np.ndarray
    fps: float

    @property
    def valid(self) -> np.ndarray:
        return np.ones(self.frames.shape[0], dtype=bool)


@dataclass
class SessionMeasures:
    """Values keyed "child.<measure>", "therapist.<measure>" and "<session measure>"."""

    values: dict[str, float]
    coverage: Coverage
    quality: Quality
    imitation: Imitation | None = None
    fps: float = 30.0
    extra: dict[str, object] = field(default_factory=dict)


def merge_role(series: Sequence[SkeletonSeries], role: str) -> PersonTrack | None:
    """The tracks of one role merged into one valid-frames-only track (None if absent)."""
    mine = [s for s in series if s.role == role and len(s) and np.any(s.valid)]
    if not mine:
        return None
    conventions = {s.convention for s in mine}
    if len(conventions) > 1:
        raise InvalidInput(
            f"The {role}'s tracks of this run use different skeletons "
            f"({', '.join(sorted(conventions))}); process the recording again with one backend."
        )
    frames, score, owner, rows = [], [], [], []
    for k, s in enumerate(mine):
        v = np.flatnonzero(np.asarray(s.valid, dtype=bool))
        frames.append(np.asarray(s.frames, dtype=np.int64)[v])
        conf = np.asarray(s.confidences)[v]
        score.append(np.full(v.size, float(np.nanmean(conf)) if conf.size else 0.0))
        owner.append(np.full(v.size, k))
        rows.append(v)
    f, sc, who, row = (np.concatenate(x) for x in (frames, score, owner, rows))
    order = np.lexsort((-sc, f))  # by frame, best track first
    f, who, row = f[order], who[order], row[order]
    keep = np.concatenate(([True], f[1:] != f[:-1]))
    f, who, row = f[keep], who[keep], row[keep]
    first = mine[0]
    joints = np.empty((f.size, *first.joints_3d.shape[1:]), dtype=np.float32)
    confs = np.empty((f.size, *first.confidences.shape[1:]), dtype=np.float32)
    for k, s in enumerate(mine):
        take = who == k
        joints[take] = s.joints_3d[row[take]]
        confs[take] = s.confidences[row[take]]
    return PersonTrack(role, first.convention, f, joints, confs, float(first.fps))


def person_values(track: PersonTrack, idx: JointIndex) -> dict[str, float]:
    """The PERSON_MEASURES of one person (unit as in the catalogue)."""
    out: dict[str, float] = {}
    angles = joint_angles(track.joints, idx)
    for name, series in angles.items():
        rom = range_of_motion(series)
        out[f"{name}_rom"] = rom.range_deg
        if "shoulder" in name:
            out[f"{name}_peak"] = rom.high_deg
    for side in ("left", "right"):
        sm = path_smoothness(track.joints[:, idx[f"{side}_wrist"]], track.frames, track.valid,
                             track.fps)
        out[f"{side}_wrist_sparc"] = sm.sparc
        out[f"{side}_wrist_ldlj"] = sm.ldlj
    act = activity(track.joints, track.frames, track.valid, track.fps, idx)
    out["quantity_of_motion"] = act.quantity_of_motion_m_s
    out["time_active"] = 100.0 * act.active_share
    return {m.key: out.get(m.key, float("nan")) for m in PERSON_MEASURES}


def compute_session_measures(series: Sequence[SkeletonSeries], total_frames: int | None = None,
                             child_height_m: float | None = None,
                             person_roles: Sequence[str] = ROLES) -> SessionMeasures:
    """Every measure of one processed recording.

    total_frames: the recording's frame count (coverage's denominator); default the span of the
    stored frames. child_height_m: the child's height on the session date (bone-length check).
    person_roles: whose PERSON_MEASURES to compute (a report about the child needs only the
    child's; the others are NaN).
    """
    tracks = {role: merge_role(series, role) for role in ROLES}
    fps = next((float(s.fps) for s in series if s.fps), 30.0)
    if total_frames is None:
        seen = [s.frames for s in series if len(s)]
        total_frames = int(max(int(f.max()) for f in seen) + 1) if seen else 0
    values: dict[str, float] = {}
    indices: dict[str, JointIndex] = {}
    for role, track in tracks.items():
        if track is not None:
            indices[role] = joint_index(track.convention)
        if track is not None and role in person_roles:
            for key, value in person_values(track, indices[role]).items():
                values[f"{role}.{key}"] = value
        else:
            values.update({f"{role}.{m.key}": float("nan") for m in PERSON_MEASURES})
    child, therapist = tracks["child"], tracks["therapist"]
    cov = coverage(total_frames,
                   child.frames if child else np.zeros(0, np.int64),
                   therapist.frames if therapist else np.zeros(0, np.int64))
    values["coverage_child"] = 100.0 * cov.child
    values["coverage_therapist"] = 100.0 * cov.therapist
    values["coverage_both"] = 100.0 * cov.both
    imit: Imitation | None = None
    values.update(proximity_median=float("nan"), proximity_close=float("nan"),
                  imitation_distance=float("nan"), imitation_lag=float("nan"))
    if child is not None and therapist is not None:
        ci, ti = indices["child"], indices["therapist"]
        _, dist = distance_series(body_centre(child.joints, ci), child.frames,
                                  body_centre(therapist.joints, ti), therapist.frames)
        prox = proximity(dist)
        values["proximity_median"] = prox.median_m
        values["proximity_close"] = 100.0 * prox.close_share
        imit = imitation(arm_features(child.joints, ci), child.frames,
                         arm_features(therapist.joints, ti), therapist.frames, fps)
        values["imitation_distance"] = imit.distance_deg
        values["imitation_lag"] = imit.lag_s
    quality = assess_quality(
        cov.child,
        child.confidences if child else None,
        child.joints if child else None,
        child.valid if child else None,
        indices.get("child"),
        child_height_m,
    )
    ordered = {f"{r}.{m.key}": values[f"{r}.{m.key}"] for r in ROLES for m in PERSON_MEASURES}
    ordered.update({m.key: values[m.key] for m in SESSION_MEASURES})
    return SessionMeasures(ordered, cov, quality, imit, fps)
