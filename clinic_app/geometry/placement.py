"""Placing each reconstructed person in the camera frame: CRMH (eq. 1-2), CRMH-p, metric height.

A body regressor gives every person a root-relative 3D body and a weak-perspective camera
(s, x, y) relative to the person's box. In the convention used throughout clinic_app a
root-relative joint X (metres) projects to

    (s * X_xy + (x, y)) * alpha / 2 + c          alpha = max box side (px), c = box centre (px)

Perspective projection through a camera of focal length f (px) with the principal point at the
image centre agrees with that, to first order, when the root sits at

    d = mu * f / (s * alpha)                                               (eq. 2, mu = 2)
    t = [d (x alpha / 2 + c_x - w / 2) / f,  d (y alpha / 2 + c_y - h / 2) / f,  d]   (eq. 1)

The paper writes eq. 1 with x_i alpha_i, its x being measured in box sizes; ours is measured in
half box sizes (the (x, y) of the projection above), hence alpha / 2 here. The result is metres
in the OpenCV camera frame (x right, y down, z forward).

Four methods share one interface (`Placer`):
- "crmh": one f for everyone (the original model). A small body reads as a far adult.
- "crmh-p": f from the person's height through the focal model (the paper's contribution).
- "metric-height": with the camera's intrinsics known, the root-relative body is scaled to the
  person's recorded height (stature from bone lengths, geometry.stature) and the translation is
  solved by confidence-weighted linear least squares against the 2D joints, the way
  body-fitting code estimates the camera translation.
- "fitted": metric-height frame by frame, then, over each finished track, the person's own
  skeleton (constant bone lengths from their height) fitted to the 2D joints
  (pose.skeleton_fit).

A person with no height on record keeps the regressor's own scale: crmh-p then uses f of the
stature the body was regressed with (what the model itself assumed), metric-height does not
rescale (nor where the body's stature cannot be read for missing joints). A person whose
weak-perspective camera is unreadable (s NaN or <= 0) gets a NaN translation from crmh and
crmh-p; metric-height then needs at least two usable 2D joints. Nothing raises for one bad
person in a frame; bad configuration and implausible heights raise InvalidInput.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar, Protocol, runtime_checkable

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.focal import FocalModel
from clinic_app.domain.patients import check_height_m
from clinic_app.domain.placement import PlacementSpec
from clinic_app.domain.processing import PlacementMethod
from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.domain.skeleton import PersonFrame
from clinic_app.geometry.projection import project_points, solve_translation_lsq  # noqa: F401
from clinic_app.geometry.stature import estimate_stature_m

#: Height used when neither a record nor the body itself gives one (an adult, metres).
DEFAULT_ADULT_HEIGHT_M = 1.70


def box_size_px(box_xyxy: np.ndarray) -> np.ndarray:
    """alpha = max(x_max - x_min, y_max - y_min) in px, (..., 4) -> (...)."""
    box = np.asarray(box_xyxy, dtype=np.float64)
    return np.maximum(box[..., 2] - box[..., 0], box[..., 3] - box[..., 1])


def box_centre_px(box_xyxy: np.ndarray) -> np.ndarray:
    """(..., 4) xyxy -> (..., 2) centre in px."""
    box = np.asarray(box_xyxy, dtype=np.float64)
    return np.stack([(box[..., 0] + box[..., 2]) / 2, (box[..., 1] + box[..., 3]) / 2], axis=-1)


def depth_from_weak_perspective(
    s: np.ndarray | float,
    box_size_px: np.ndarray | float,
    focal_px: np.ndarray | float,
    mu: float = 2.0,
) -> np.ndarray:
    """Eq. 2: d = mu f / (s alpha), metres. NaN where s * alpha is not positive."""
    s = np.asarray(s, dtype=np.float64)
    denom = s * np.asarray(box_size_px, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        d = mu * np.asarray(focal_px, dtype=np.float64) / denom
    return np.where(denom > 0, d, np.nan)


def focal_from_known_depth(
    depth_m: np.ndarray | float,
    s: np.ndarray | float,
    box_size_px: np.ndarray | float,
    mu: float = 2.0,
) -> np.ndarray:
    """Eq. 2 solved for f: f = Z s alpha / mu (px), from a frame with the person at depth Z (m)."""
    return (
        np.asarray(depth_m, dtype=np.float64)
        * np.asarray(s, dtype=np.float64)
        * np.asarray(box_size_px, dtype=np.float64)
        / mu
    )


def translation_from_weak_perspective(
    cam: np.ndarray,
    box_xyxy: np.ndarray,
    image_size: tuple[int, int],
    focal_px: np.ndarray | float,
    mu: float = 2.0,
    *,
    lateral_focal_px: np.ndarray | float | None = None,
) -> np.ndarray:
    """Eq. 1: (..., 3) cam (s, x, y) and (..., 4) boxes -> (..., 3) root translation, metres.

    `lateral_focal_px` (beyond the paper): divide the image offsets by this focal length (the
    camera's own) instead of `focal_px`. Eq. 1 as written divides them by the personalised f
    too, which moves a child sideways and vertically by f_camera / f_child; the depth (eq. 2)
    is unchanged.
    """
    cam = np.asarray(cam, dtype=np.float64)
    w, h = float(image_size[0]), float(image_size[1])
    alpha = box_size_px(box_xyxy)
    centre = box_centre_px(box_xyxy)
    f = np.asarray(focal_px, dtype=np.float64)
    d = depth_from_weak_perspective(cam[..., 0], alpha, f, mu)
    f_lat = f if lateral_focal_px is None else np.asarray(lateral_focal_px, dtype=np.float64)
    tx = d * (cam[..., 1] * alpha / 2 + centre[..., 0] - w / 2) / f_lat
    ty = d * (cam[..., 2] * alpha / 2 + centre[..., 1] - h / 2) / f_lat
    return np.stack([tx, ty, d], axis=-1)


@runtime_checkable
class Placer(Protocol):
    """Places the people of one frame; `place` returns (N, 3) root translations in metres."""

    name: str

    def place(
        self,
        people: Sequence[PersonFrame],
        heights_m: Sequence[float | None],
        image_size: tuple[int, int],
    ) -> np.ndarray: ...


def _check_heights(people: Sequence[PersonFrame], heights_m: Sequence[float | None]) -> None:
    if len(heights_m) != len(people):
        raise InvalidInput(
            "Placement needs one height (or None) per person: {people} people, {heights_m} "
            "heights.", people=len(people), heights_m=len(heights_m)
        )
    for h in heights_m:
        if h is not None:
            check_height_m(h, advice="correct the person's recorded height (in metres)")


def _stack(people: Sequence[PersonFrame], attr: str, width: int) -> np.ndarray:
    if not people:
        return np.zeros((0, width))
    return np.stack([np.asarray(getattr(p, attr), dtype=np.float64) for p in people])


def _same_shape_groups(people: Sequence[PersonFrame]) -> list[np.ndarray]:
    """Indices of people sharing a convention and joint count (placed together, vectorised)."""
    groups: dict[tuple[str, int], list[int]] = {}
    for i, p in enumerate(people):
        groups.setdefault((p.convention, int(np.shape(p.joints_3d)[0])), []).append(i)
    return [np.array(g, dtype=np.intp) for g in groups.values()]


def _stack_group(people: Sequence[PersonFrame], group: np.ndarray, attr: str) -> np.ndarray:
    return np.stack([np.asarray(getattr(people[i], attr), dtype=np.float64) for i in group])


def _own_stature(person: PersonFrame) -> float:
    """The stature the regressor gave this body (its own scale), or an adult's when unknown."""
    try:
        st = float(estimate_stature_m(person.joints_3d, person.convention))
    except InvalidInput:
        st = float("nan")
    return st if np.isfinite(st) and st > 0 else DEFAULT_ADULT_HEIGHT_M


@dataclass
class CrmhPlacer:
    """Eq. 1-2 with one focal length (px) for everyone: the original CRMH."""

    focal_px: float
    mu: float = 2.0
    name: str = PlacementMethod.CRMH.value
    lateral_focal_px: float | None = None
    #: The placer leaves the body at the regressor's size (see height_scale).
    scales_body: ClassVar[bool] = False

    def focal_for(
        self, people: Sequence[PersonFrame], heights_m: Sequence[float | None]
    ) -> np.ndarray:
        return np.full(len(people), float(self.focal_px))

    def body_scale(
        self, people: Sequence[PersonFrame], heights_m: Sequence[float | None]
    ) -> np.ndarray:
        """Factor applied to the root-relative body before adding the translation (1 here)."""
        return np.ones(len(people))

    def place(
        self,
        people: Sequence[PersonFrame],
        heights_m: Sequence[float | None],
        image_size: tuple[int, int],
    ) -> np.ndarray:
        _check_heights(people, heights_m)
        if not people:
            return np.zeros((0, 3))
        return translation_from_weak_perspective(
            _stack(people, "cam", 3), _stack(people, "box_xyxy", 4), image_size,
            self.focal_for(people, heights_m), self.mu, lateral_focal_px=self.lateral_focal_px,
        )  # fmt: skip


@dataclass
class CrmhPPlacer(CrmhPlacer):
    """CRMH-p: eq. 1-2 with f = focal_model.focal_px(height) for each person."""

    focal_model: FocalModel | None = None
    name: str = PlacementMethod.CRMH_P.value

    def focal_for(
        self, people: Sequence[PersonFrame], heights_m: Sequence[float | None]
    ) -> np.ndarray:
        assert self.focal_model is not None
        out = np.empty(len(people))
        for i, (person, h) in enumerate(zip(people, heights_m, strict=True)):
            height = float(h) if h is not None else _own_stature(person)
            out[i] = self.focal_model.focal_px(height)
        return out


@dataclass
class MetricHeightPlacer:
    """Known intrinsics: scale the body to the recorded height, then least-squares translation.

    `stature_ratio` overrides the joint convention's own ratio (geometry.stature), for a
    convention whose ratio was fitted on this camera's bodies of known height.
    """

    intrinsics: CameraIntrinsics
    mu: float = 2.0
    stature_ratio: float | None = None
    iterations: int = 3
    name: str = PlacementMethod.METRIC_HEIGHT.value
    #: The placer scales each frame's body to the recorded height itself.
    scales_body: ClassVar[bool] = True

    def body_scale(
        self, people: Sequence[PersonFrame], heights_m: Sequence[float | None]
    ) -> np.ndarray:
        scale = np.ones(len(people))
        heights = np.array([np.nan if h is None else float(h) for h in heights_m])
        for group in _same_shape_groups(people):
            st = estimate_stature_m(
                _stack_group(people, group, "joints_3d"), people[group[0]].convention,
                ratio=self.stature_ratio,
            )  # fmt: skip
            h = heights[group]
            ok = np.isfinite(st) & (st > 0) & np.isfinite(h)  # no record: the model's own scale
            scale[group[ok]] = h[ok] / st[ok]
        return scale

    def _intrinsics_for(self, image_size: tuple[int, int]) -> CameraIntrinsics:
        k = self.intrinsics
        if (k.width, k.height) != (int(image_size[0]), int(image_size[1])):
            k = k.scaled_to(int(image_size[0]), int(image_size[1]))
        return k

    def place(
        self,
        people: Sequence[PersonFrame],
        heights_m: Sequence[float | None],
        image_size: tuple[int, int],
    ) -> np.ndarray:
        _check_heights(people, heights_m)
        if not people:
            return np.zeros((0, 3))
        k = self._intrinsics_for(image_size)
        scale = self.body_scale(people, heights_m)
        out = np.full((len(people), 3), np.nan)
        for group in _same_shape_groups(people):
            joints = _stack_group(people, group, "joints_3d") * scale[group, None, None]
            out[group] = solve_translation_lsq(
                joints, _stack_group(people, group, "keypoints_2d"),
                _stack_group(people, group, "confidences"), k, iterations=self.iterations,
            )  # fmt: skip
        for i in (int(v) for v in np.flatnonzero(~np.isfinite(out).all(1))):
            # Too few usable 2D joints: fall back to eq. 1-2 with the camera's own focal
            # length, the body's depth scaled with the body.
            f = 0.5 * (k.fx + k.fy)
            t = translation_from_weak_perspective(
                people[i].cam, people[i].box_xyxy, image_size, f, self.mu
            )
            out[i] = t * scale[i]
        return out


def body_statures_m(bodies: np.ndarray, convention: str, *,
                    ratio: float | None = None) -> np.ndarray:
    """(n,) posture-free statures (m, geometry.stature) of (n, J, 3) root-relative bodies;
    NaN where joints are missing or the convention has no bone chain."""
    arr = np.asarray(bodies, dtype=np.float64)
    if arr.ndim != 3 or arr.shape[0] == 0:
        return np.zeros(0)
    try:
        st = np.asarray(estimate_stature_m(arr, convention, ratio=ratio), np.float64)
    except InvalidInput:
        return np.full(arr.shape[0], np.nan)
    return np.where(np.isfinite(st) & (st > 0), st, np.nan)


def height_scale_for_stature(height_m: float | None, body_stature_m: float | None, *,
                             placer: Placer | None = None) -> float:
    """The factor that gives a backend body of `body_stature_m` its person's recorded height.

    A body regressor predicts an adult-sized body for a child too (BlazePose's world body
    reads 1.3-1.5 m for everyone), so under crmh and crmh-p every length, distance and speed of
    a child would be in adult metres. Scaling the root-relative joints about the root by
    height_m / stature (one factor per person, so the body does not breathe with the
    regressor's per-frame noise) makes the bones the person's own; the root's translation stays
    the placement's (eq. 1-2), whose depth already follows the person's height under crmh-p.

    1.0 where there is no height on record, where the body's stature is unknown, and for a
    placer that scales the body itself (metric-height: `scales_body`).
    """
    if height_m is None or (placer is not None and getattr(placer, "scales_body", False)):
        return 1.0
    h = float(height_m)
    check_height_m(h, advice="correct the person's recorded height (in metres)")
    if body_stature_m is None or not np.isfinite(body_stature_m) or body_stature_m <= 0:
        return 1.0
    return h / float(body_stature_m)


def height_scale(
    bodies: np.ndarray,
    convention: str,
    height_m: float | None,
    *,
    placer: Placer | None = None,
    ratio: float | None = None,
) -> float:
    """height_scale_for_stature with the median stature of (n, J, 3) root-relative bodies of
    one person (metres, the regressor's scale)."""
    st = body_statures_m(bodies, convention, ratio=ratio)
    st = st[np.isfinite(st)]
    return height_scale_for_stature(height_m, float(np.median(st)) if st.size else None,
                                    placer=placer)


@dataclass
class FittedPlacer(MetricHeightPlacer):
    """`fitted`: frame by frame as metric-height (the first guess, and what roles are decided
    on while a recording streams); over a finished track the person's own skeleton is fitted
    to their 2D joints (pose.skeleton_fit, services.fitting)."""

    name: str = PlacementMethod.FITTED.value


def place_joints(
    placer: Placer,
    people: Sequence[PersonFrame],
    heights_m: Sequence[float | None],
    image_size: tuple[int, int],
    body_scale: Sequence[float] | np.ndarray | None = None,
) -> np.ndarray:
    """(N, J, 3) placed joints (camera frame, metres): scaled root-relative body + translation.

    body_scale: (N,) factors for the root-relative bodies on top of the placer's own (see
    height_scale); None: the placer's alone. Also stores each person's translation in
    `PersonFrame.translation`.
    """
    t = placer.place(people, heights_m, image_size)
    scale_fn = getattr(placer, "body_scale", None)
    scale = scale_fn(people, heights_m) if scale_fn is not None else np.ones(len(people))
    if body_scale is not None:
        scale = np.asarray(scale, np.float64) * np.asarray(body_scale, np.float64)
    out = []
    for person, ti, si in zip(people, t, scale, strict=True):
        person.translation = ti
        out.append(np.asarray(person.joints_3d, dtype=np.float64) * si + ti)
    return np.stack(out) if out else np.zeros((0, 0, 3))


def make_placer(
    method: PlacementMethod | str,
    *,
    focal_model: FocalModel | None = None,
    focal_px: float | None = None,
    intrinsics: CameraIntrinsics | None = None,
    mu: float = 2.0,
    stature_ratio: float | None = None,
    lateral_focal_px: float | None = None,
) -> Placer:
    """The placer for `method`; InvalidInput with a clear sentence for a bad configuration.

    stature_ratio: metric-height's stature / bone-chain ratio (default: the convention's).
    lateral_focal_px: crmh-p only, beyond the paper: the camera's own focal length for the
    sideways/vertical part of eq. 1 (see translation_from_weak_perspective).
    """
    try:
        m = PlacementMethod(str(method))
    except ValueError:
        raise InvalidInput(
            "Unknown placement method '{method}'; choose one of {placementmethod}.",
            method=method, placementmethod=', '.join(p.value for p in PlacementMethod)
        ) from None
    if not (mu > 0):
        raise InvalidInput("The CRMH depth factor mu must be positive, not {mu}.", mu=mu)
    if m is PlacementMethod.CRMH:
        if focal_px is None or not np.isfinite(focal_px) or focal_px <= 0:
            raise InvalidInput(
                "CRMH placement needs one focal length in pixels (calibrate it with a person "
                "standing at a known distance, or choose crmh-p with a focal model)."
            )
        return CrmhPlacer(focal_px=float(focal_px), mu=mu)
    if m is PlacementMethod.CRMH_P:
        if focal_model is None:
            raise InvalidInput(
                "CRMH-p placement needs a focal model; fit one from calibration frames or use "
                "the paper's model."
            )
        if lateral_focal_px is not None and not lateral_focal_px > 0:
            raise InvalidInput(
                "The camera's focal length for crmh-p must be a positive number of pixels."
            )
        return CrmhPPlacer(
            focal_px=float(focal_px or 0.0), mu=mu, focal_model=focal_model,
            lateral_focal_px=lateral_focal_px,
        )  # fmt: skip
    if intrinsics is None:
        raise InvalidInput(
            "{value} placement needs the camera's intrinsics; calibrate the camera "
            "(checkerboard) or enter its factory values first.",
            value='Fitted' if m is PlacementMethod.FITTED else 'Metric-height'
        )
    if intrinsics.fx <= 0 or intrinsics.fy <= 0:
        raise InvalidInput("The camera's focal lengths must be positive pixels.")
    cls = FittedPlacer if m is PlacementMethod.FITTED else MetricHeightPlacer
    return cls(intrinsics=intrinsics, mu=mu, stature_ratio=stature_ratio)


def placer_from_spec(spec: PlacementSpec) -> Placer:
    """The placer a PlacementSpec describes (what a run recorded; domain.placement)."""
    extra = {k: v for k, v in (("stature_ratio", spec.stature_ratio),
                               ("lateral_focal_px", spec.lateral_focal_px)) if v is not None}
    return make_placer(spec.method, focal_model=spec.focal_model, focal_px=spec.focal_px,
                       intrinsics=spec.intrinsics, mu=spec.mu, **extra)
