"""All measures of one processed recording: the child, the therapist and the pair.

Input is what the SkeletonRepository returns for a run: one SkeletonSeries per track, each with
a role. Several tracks of one role (a person lost and found again) are merged frame by frame,
keeping the track with the higher mean confidence where two overlap.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.skeleton import SkeletonSeries
from clinic_app.metrics.activity import activity
from clinic_app.metrics.angles import joint_angles
from clinic_app.metrics.catalogue import PEAK_ANGLES, PERSON_MEASURES, SESSION_MEASURES
from clinic_app.metrics.clock import analysed, on_even_clock
from clinic_app.metrics.coverage import Coverage, coverage
from clinic_app.metrics.imitation import Imitation, SegmentImitation, arm_features, imitation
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
            "The {role}'s tracks of this run use different skeletons ({conventions}); process "
            "the recording again with one backend.",
            role=role, conventions=', '.join(sorted(conventions))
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
        if name.split("_", 1)[1] in PEAK_ANGLES:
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
                             person_roles: Sequence[str] = ROLES,
                             analysis_step: int = 1) -> SessionMeasures:
    """Every measure of one processed recording.

    total_frames: the recording's frame count (coverage's denominator); default the span of the
    stored frames. child_height_m: the child's height on the session date (bone-length check).
    person_roles: whose PERSON_MEASURES to compute (a report about the child needs only the
    child's; the others are NaN). analysis_step: the run analysed every n-th frame (its
    parameters' analysis_step); its frames are measured as samples at fps / n.
    """
    stride = int(analysis_step)  # an analysis rate of fps / stride (metrics.clock)
    if stride > 1:
        series = [analysed(s, stride) for s in series]
        if total_frames is not None:
            total_frames = -(-int(total_frames) // stride)  # the frames analysed
    counted = {role: merge_role(series, role) for role in ROLES}  # the file's own frames
    # speeds and lags on an even clock (metrics.clock: a variable frame rate is resampled)
    even = [on_even_clock(s) for s in series]
    tracks = counted if all(a is b for a, b in zip(even, series, strict=True)) else {
        role: merge_role(even, role) for role in ROLES}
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
    child, therapist = counted["child"], counted["therapist"]
    cov = coverage(total_frames,
                   child.frames if child else np.zeros(0, np.int64),
                   therapist.frames if therapist else np.zeros(0, np.int64))
    quality = assess_quality(
        cov.child,
        child.confidences if child else None,
        child.joints if child else None,
        child.valid if child else None,
        indices.get("child"),
        child_height_m,
    )
    child, therapist = tracks["child"], tracks["therapist"]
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
    ordered = {f"{r}.{m.key}": values[f"{r}.{m.key}"] for r in ROLES for m in PERSON_MEASURES}
    ordered.update({m.key: values[m.key] for m in SESSION_MEASURES})
    return SessionMeasures(ordered, cov, quality, imit, fps)


# --- JSON form, for the stored measures (persistence.measures_store) -------------------------

#: Bump whenever any measure's code changes what it returns: stored measures computed by an
#: older version are then no longer read (services.measures puts it in their key).
MEASURES_VERSION = 3  # 2: imitation from 1.5 s stretches (was 5 s); 3: ISB angles

#: JSON has no NaN or infinity (PostgreSQL's json type refuses Python's NaN token), so the
#: non-finite floats are written as these strings; a float field never holds any other string.
_NON_FINITE = {"NaN": math.nan, "Infinity": math.inf, "-Infinity": -math.inf}


def _float_json(x: float) -> float | str:
    x = float(x)
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "Infinity" if x > 0 else "-Infinity"
    return x


def _float_from(v: object) -> float:
    if isinstance(v, str):
        if v not in _NON_FINITE:
            raise ValueError(f"{v!r} is not a stored number")
        return _NON_FINITE[v]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{v!r} is not a stored number")
    return float(v)


def _extra_json(value: object) -> object:
    """A value of SessionMeasures.extra, tagged where plain JSON would lose its type."""
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        return {"$float": _float_json(value)}
    if isinstance(value, (list, tuple)):
        items = [_extra_json(v) for v in value]
        return {"$tuple": items} if isinstance(value, tuple) else items
    if isinstance(value, dict) and all(isinstance(k, str) for k in value):
        return {"$dict": {k: _extra_json(v) for k, v in value.items()}}
    raise TypeError(f"{type(value).__name__} in SessionMeasures.extra has no JSON form")


def _extra_from(value: object) -> object:
    if isinstance(value, list):
        return [_extra_from(v) for v in value]
    if isinstance(value, dict):
        (tag, inner), = value.items()
        if tag == "$float":
            return _float_from(inner)
        if tag == "$tuple" and isinstance(inner, list):
            return tuple(_extra_from(v) for v in inner)
        if tag == "$dict" and isinstance(inner, dict):
            return {k: _extra_from(v) for k, v in inner.items()}
        raise ValueError(f"unknown stored extra tag {tag!r}")
    return value


def measures_to_json(m: SessionMeasures) -> dict[str, object]:
    """SessionMeasures as plain JSON data (no NaN tokens), read back exactly by
    measures_from_json; TypeError if `extra` holds something JSON cannot say."""
    imit = None
    if m.imitation is not None:
        imit = {
            "distance_deg": _float_json(m.imitation.distance_deg),
            "lag_s": _float_json(m.imitation.lag_s),
            "segments": [
                {"start_s": _float_json(s.start_s), "stop_s": _float_json(s.stop_s),
                 "lag_s": _float_json(s.lag_s), "distance_deg": _float_json(s.distance_deg),
                 "mirrored": bool(s.mirrored)}
                for s in m.imitation.segments
            ],
        }
    return {
        "values": {k: _float_json(v) for k, v in m.values.items()},
        "coverage": {"total_frames": int(m.coverage.total_frames),
                     "child_frames": int(m.coverage.child_frames),
                     "therapist_frames": int(m.coverage.therapist_frames),
                     "both_frames": int(m.coverage.both_frames)},
        "quality": {"flags": [str(f) for f in m.quality.flags],
                    "median_confidence": _float_json(m.quality.median_confidence),
                    "bone_ratios": {k: _float_json(v) for k, v in m.quality.bone_ratios.items()}},
        "imitation": imit,
        "fps": _float_json(m.fps),
        "extra": {k: _extra_json(v) for k, v in m.extra.items()},
    }


def measures_from_json(data: Mapping[str, Any]) -> SessionMeasures:
    """The SessionMeasures that measures_to_json wrote; ValueError if `data` is not that form
    (a stored payload from an unknown format is then recomputed, not trusted)."""
    try:
        cov, qual, imit = data["coverage"], data["quality"], data["imitation"]
        imitation = None
        if imit is not None:
            imitation = Imitation(
                distance_deg=_float_from(imit["distance_deg"]), lag_s=_float_from(imit["lag_s"]),
                segments=tuple(
                    SegmentImitation(start_s=_float_from(s["start_s"]),
                                     stop_s=_float_from(s["stop_s"]),
                                     lag_s=_float_from(s["lag_s"]),
                                     distance_deg=_float_from(s["distance_deg"]),
                                     mirrored=bool(s["mirrored"]))
                    for s in imit["segments"]))
        return SessionMeasures(
            values={str(k): _float_from(v) for k, v in data["values"].items()},
            coverage=Coverage(total_frames=int(cov["total_frames"]),
                              child_frames=int(cov["child_frames"]),
                              therapist_frames=int(cov["therapist_frames"]),
                              both_frames=int(cov["both_frames"])),
            quality=Quality(flags=tuple(str(f) for f in qual["flags"]),
                            median_confidence=_float_from(qual["median_confidence"]),
                            bone_ratios={str(k): _float_from(v)
                                         for k, v in qual["bone_ratios"].items()}),
            imitation=imitation,
            fps=_float_from(data["fps"]),
            extra={str(k): _extra_from(v) for k, v in data["extra"].items()},
        )
    except (KeyError, TypeError, AttributeError) as exc:
        raise ValueError(f"not stored measures: {exc}") from exc
