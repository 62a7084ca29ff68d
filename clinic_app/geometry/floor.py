"""The floor under the people, and which recorded height belongs to which person.

Role assignment asks: of the two ways to give the two recorded heights to the two people, which
one puts both on one floor and makes their placed statures agree with the records? Placement
depends on the assignment (CRMH-p's f comes from the height; metric-height scales the body to
it), so the caller places the people under each assignment and `choose_height_assignment`
scores the results.

Camera frame, metres (x right, y down, z forward). A floor plane is n . p + d = 0 with the unit
normal n pointing up (towards -y), so `height_above` is positive above the floor.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from clinic_app.domain.errors import FittingError
from clinic_app.geometry.conventions import (
    COMMON_JOINTS,
    JointConvention,
    get_convention,
    to_common,
)
from clinic_app.geometry.stature import estimate_stature_m

_ANKLES = (COMMON_JOINTS.index("left_ankle"), COMMON_JOINTS.index("right_ankle"))
_FOOT_NAMES = ("heel", "foot_index", "big_toe", "foot", "toe", "ankle")


@dataclass(frozen=True)
class FloorPlane:
    normal: np.ndarray  # (3,) unit, pointing up (n_y < 0)
    offset: float  # d in n . p + d = 0
    n_points: int = 0
    rms_m: float = float("nan")

    def height_above(self, points_m: np.ndarray) -> np.ndarray:
        """(..., 3) -> (...) signed height above the floor, metres."""
        return np.asarray(points_m, dtype=np.float64) @ self.normal + self.offset


def foot_points(joints_3d: np.ndarray, convention: str | JointConvention) -> np.ndarray:
    """(..., J, 3) placed joints -> (..., 3): the lowest foot point (largest y) of each skeleton.

    Uses heels/toes where the convention has them, else the ankles; NaN where none is valid.
    """
    conv = get_convention(convention)
    joints = np.asarray(joints_3d, dtype=np.float64)
    idx = [
        i
        for i, name in enumerate(conv.joints)
        if any(name.lower().replace("_", "").find(k.replace("_", "")) >= 0 for k in _FOOT_NAMES)
        and "hand" not in name.lower()
    ]
    if idx:
        feet = joints[..., idx, :]
    else:
        feet = to_common(joints, conv)[..., list(_ANKLES), :]
    y = np.where(np.isfinite(feet[..., 1]), feet[..., 1], -np.inf)
    best = np.argmax(y, axis=-1)
    out = np.take_along_axis(feet, best[..., None, None], axis=-2)[..., 0, :]
    none = ~np.isfinite(y).any(-1) | ~np.isfinite(np.max(y, axis=-1))
    out[none] = np.nan
    return out


def _plane_from(points: np.ndarray) -> tuple[np.ndarray, float]:
    centre = points.mean(0)
    _, _, vt = np.linalg.svd(points - centre)
    n = vt[-1]
    if n[1] > 0:
        n = -n
    return n, float(-n @ centre)


def _roll_free_plane(points: np.ndarray) -> tuple[np.ndarray, float]:
    """Plane containing the camera's x axis direction: y = a z + b (no roll), least squares."""
    A = np.stack([points[:, 2], np.ones(len(points))], -1)
    (a, b), *_ = np.linalg.lstsq(A, points[:, 1], rcond=None)
    n = np.array([0.0, -1.0, a])
    norm = np.linalg.norm(n)
    return n / norm, float(b / norm)


def fit_floor_plane(
    points_m: np.ndarray,
    *,
    threshold_m: float = 0.04,
    iterations: int = 200,
    seed: int = 0,
) -> FloorPlane:
    """Floor plane through foot points (M, 3), RANSAC over triples then a least-squares refit.

    When the points do not span a plane (one person walking along a line), the floor is taken
    to contain the camera's x axis (no camera roll), which two dimensions determine.
    """
    p = np.asarray(points_m, dtype=np.float64).reshape(-1, 3)
    p = p[np.isfinite(p).all(1)]
    if len(p) < 2 or np.ptp(p[:, 2]) < 0.05 and np.ptp(p[:, 0]) < 0.05:
        raise FittingError(
            "The floor cannot be found: the feet were seen in too few places; "
            "use a longer part of the recording."
        )
    centred = p - p.mean(0)
    sv = np.linalg.svd(centred, compute_uv=False)
    planar = len(p) >= 3 and sv[1] > 0.1 * sv[0] and sv[1] > 0.05 * np.sqrt(len(p))
    if not planar:
        n, d = _roll_free_plane(p)
        inliers = np.abs(p @ n + d) <= threshold_m
        if inliers.sum() >= 2:
            n, d = _roll_free_plane(p[inliers])
    else:
        rng = np.random.default_rng(seed)
        best, best_count = None, -1
        for _ in range(iterations):
            tri = p[rng.choice(len(p), 3, replace=False)]
            normal = np.cross(tri[1] - tri[0], tri[2] - tri[0])
            norm = np.linalg.norm(normal)
            if norm < 1e-9:
                continue
            normal = normal / norm
            count = int((np.abs((p - tri[0]) @ normal) <= threshold_m).sum())
            if count > best_count:
                best, best_count = (normal, tri[0]), count
        assert best is not None
        normal, origin = best
        inliers = np.abs((p - origin) @ normal) <= threshold_m
        n, d = _plane_from(p[inliers])
    resid = p[inliers] @ n + d
    return FloorPlane(n, d, int(inliers.sum()), float(np.sqrt(np.mean(resid**2))))


def weighted_median(values: np.ndarray, weights: np.ndarray | None = None) -> float:
    """The median of `values` where each counts with its weight (>= 0): the smallest value
    at which the weights reach half their sum, or the mean of it and the next where they
    reach it exactly (so equal weights give np.median)."""
    v = np.asarray(values, dtype=np.float64).ravel()
    if weights is None:
        return float(np.median(v))
    w = np.asarray(weights, dtype=np.float64).ravel()
    order = np.argsort(v, kind="stable")
    v, total = v[order], np.cumsum(w[order])
    half = 0.5 * total[-1]
    k = int(np.searchsorted(total, half))
    if k + 1 < len(v) and np.isclose(total[k], half, rtol=1e-12, atol=0.0):
        nxt = k + 1 + int(np.searchsorted(total[k + 1:], total[k], side="right"))
        return 0.5 * float(v[k] + v[min(nxt, len(v) - 1)])
    return float(v[k])


def shared_floor_offsets(feet: Sequence[np.ndarray],
                         weights: Sequence[np.ndarray] | None = None) -> np.ndarray:
    """Each person's floor distance (m) under one floor orientation shared by all.

    feet[k] (M_k, 3): person k's foot points over time. The floor is taken to contain the
    camera's x axis (no roll); its pitch is fitted on every person's feet, each centred on its
    own mean, so a tilted floor cannot absorb people standing on different planes. A person
    seen on the floor plane has offset = the camera's height above the floor along the normal.
    With no depth spread at all the floor is taken as level. weights[k] (M_k,), where given:
    how much each foot point counts, in the pitch's least squares and the offsets' medians
    (a frame whose skeleton the model is unsure of, its feet placed anywhere, counts less).
    """
    ws = ([np.ones(len(f)) for f in feet] if weights is None
          else [np.asarray(w, dtype=np.float64) for w in weights])
    centred = [(f - np.average(f, axis=0, weights=w), w) for f, w in zip(feet, ws, strict=True)
               if len(f) and w.sum() > 0]
    if centred:
        c = np.concatenate([f for f, _ in centred])
        w = np.concatenate([w for _, w in centred])
        szz = float((w * c[:, 2] ** 2).sum())
        a = float((w * c[:, 1] * c[:, 2]).sum() / szz) if szz > 1e-4 else 0.0
    else:
        a = 0.0
    n = np.array([0.0, -1.0, a]) / np.hypot(1.0, a)
    return np.array([weighted_median(-(f @ n), None if weights is None else w) if len(f)
                     else np.nan for f, w in zip(feet, ws, strict=True)])


@dataclass(frozen=True)
class AssignmentScore:
    """How well one assignment of recorded heights to people fits (lower cost is better)."""

    order: tuple[int, ...]  # order[k] = index of the recorded height given to person k
    floor_rms_m: float  # feet distance from one common floor plane
    stature_error_m: float  # mean |placed stature - recorded height|
    cost: float


@dataclass(frozen=True)
class AssignmentChoice:
    best: AssignmentScore
    scores: tuple[AssignmentScore, ...]

    @property
    def margin(self) -> float:
        """Cost gap to the runner-up (metres); small means the geometry barely decides."""
        costs = sorted(s.cost for s in self.scores)
        return float(costs[1] - costs[0]) if len(costs) > 1 else float("inf")


def score_assignment(
    placed: Sequence[np.ndarray],
    heights_m: Sequence[float],
    convention: str | JointConvention,
    *,
    order: tuple[int, ...] = (0, 1),
    floor: FloorPlane | None = None,
    stature_ratio: float | None = None,
    stature_weight: float = 1.0,
) -> AssignmentScore:
    """Score people placed under one assignment: placed[k] (F, J, 3) got heights_m[order[k]].

    Floor term: with a known `floor`, the RMS over people of their median foot height above it;
    without, the spread of the camera-to-floor distances that each person's feet give under one
    shared floor orientation (`shared_floor_offsets`). Stature term: mean |placed stature -
    recorded height|. Both metres.
    """
    feet = [
        foot_points(np.asarray(p, dtype=np.float64).reshape(-1, *np.shape(p)[-2:]), convention)
        for p in placed
    ]
    feet = [f[np.isfinite(f).all(1)] for f in feet]
    if floor is not None:
        per_person = [float(np.median(floor.height_above(f))) if len(f) else np.nan for f in feet]
        floor_rms = float(np.sqrt(np.nanmean(np.square(per_person))))
    else:
        offsets = shared_floor_offsets(feet)
        floor_rms = float(np.nanstd(offsets))
    errors = []
    for k, p in enumerate(placed):
        st = estimate_stature_m(np.asarray(p, dtype=np.float64), convention, ratio=stature_ratio)
        errors.append(abs(float(np.nanmedian(st)) - float(heights_m[order[k]])))
    stature_error = float(np.nanmean(errors))
    return AssignmentScore(
        order, floor_rms, stature_error, floor_rms + stature_weight * stature_error
    )


def choose_height_assignment(
    place: Callable[[Sequence[float]], Sequence[np.ndarray]],
    heights_m: Sequence[float],
    convention: str | JointConvention,
    *,
    floor: FloorPlane | None = None,
    stature_ratio: float | None = None,
    stature_weight: float = 1.0,
) -> AssignmentChoice:
    """Try every way to give `heights_m` to the people; `place(h)` returns each person's placed
    joints (F, J, 3) when person k has height h[k]. The lowest cost wins."""
    scores = []
    for order in itertools.permutations(range(len(heights_m))):
        given = [heights_m[i] for i in order]
        scores.append(
            score_assignment(
                place(given), heights_m, convention, order=order, floor=floor,
                stature_ratio=stature_ratio, stature_weight=stature_weight,
            )
        )  # fmt: skip
    best = min(scores, key=lambda s: s.cost)
    return AssignmentChoice(best, tuple(scores))
