"""`fitted` placement: one person's kinematic skeleton fitted to their 2D joints over all frames.

Why: the body regressor's 3D is adult-sized, uses its own joint definitions and sometimes has a
limb in front that is behind; the 2D joints are far better. With the camera's intrinsics and the
person's recorded height known, a skeleton with that person's bone lengths
(geometry.anthropometry) whose projection matches the 2D joints is pinned in metric 3D.

Unknowns: per frame the root (pelvis) position r_t (m) and one direction per bone; per person a
log-factor per bone group refining the anthropometric proportions, renormalised so that the
standing chain keeps the recorded stature (the scale that one view cannot see). Joints follow
by forward kinematics, X_j = X_parent(j) + L_j d_j / |d_j|, so bone lengths are exactly constant
over the frames. The hips (and the shoulders) share one axis each way from the pelvis (neck), so
the pelvis is exactly their midpoint, as in the common joint set. Minimised together (L-BFGS in
torch, all frames at once):

- reprojection: sum_j c_j rho(|pi(X_j) - u_j| / (tau H_px)), c_j the 2D confidence, pi the
  pinhole camera, H_px the person's 2D height, rho(e) = log(1 + e^2) (robust to a bad joint);
- prior: w_p (1 - cos(d_j, b_j)), b_j the backend's bone direction (it knows which limb is in
  front, which one view's projection does not say), or directions the caller gives, smoothed
  over time first (a Gaussian of `prior_smooth_s`: the backend's per-frame depth jitters);
- smoothness: w_s |X_j(t+1) - 2 X_j(t) + X_j(t-1)|^2 / (H^2 dt^4), per second^2 of stature;
- joint limits: w_l relu(bend)^2 where a knee bends forwards;
- proportions: w_g sum (log-factor / sigma)^2, sigma = 3 % (one view sees a bone's length only
  where it lies across the line of sight, and a few px of 2D error are several per cent).

torch is imported lazily (only here); the loss is a few thousand small tensors, so the CPU is
the right device and no GPU is asked for.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from clinic_app.domain.errors import FittingError, InvalidInput
from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.geometry.anthropometry import (
    BONE_GROUP,
    FIT_JOINTS,
    FIT_PARENTS,
    GROUPS,
    STATURE_CHAIN,
    proportions_for,
)

#: For each convention: fit joint -> the convention's joints whose mean it is observed as.
#: Joints left out (e.g. pelvis, neck: formed from hips and shoulders) are not observed.
FIT_SOURCES: dict[str, Mapping[str, tuple[str, ...]]] = {
    "blazepose33": {
        **{f"{s}_{j}": (f"{s}_{j}",) for s in ("left", "right")
           for j in ("hip", "knee", "ankle", "heel", "shoulder", "elbow", "wrist")},
        "left_toe": ("left_foot_index",), "right_toe": ("right_foot_index",),
        "head": ("left_ear", "right_ear"), "nose": ("nose",),
    },
    "fit20": {name: (name,) for name in FIT_JOINTS if name not in ("pelvis", "neck")},
}  # fmt: skip
#: Per convention, the stature the skeleton is built for, relative to the recorded one: a 2D
#: model marks its joints where its annotators clicked, not at the anatomical joint centres the
#: segment tables measure, so its 2D skeleton is a little smaller or larger than the anatomical
#: one. Fitted on pose2sim single_cam01 only (depth bias 0 there; `clinic-app bench accuracy`
#: reports cam02 as the check): BlazePose's 2D skeleton reads 3.8 % small.
FIT_STATURE_SCALE: dict[str, float] = {"blazepose33": 0.962, "fit20": 1.0}


@dataclass(frozen=True)
class FitWeights:
    """Weights of the loss terms (module docstring); tuned on single_cam01 only."""

    tau: float = 0.01  # robust scale of the reprojection error, fraction of the 2D height
    #: The 2D joints fix each bone's depth offset up to its sign once the body's depth is
    #: known; how near the body stands, and with it how far each bone leans towards the
    #: camera, is the prior's to decide. It must weigh enough to decide it, not the number of
    #: steps: at 0.5, 400 steps instead of 150 moved the depth bias by 5-12 cm (Pose2Sim).
    #: At 30 with 500 steps and the prior smoothed over 0.1 s, cam01's absolute RMSE went from
    #: 0.128 to 0.121 m and cam02's from 0.132 to 0.129 m (weight 10, 300 steps, unsmoothed
    #: before); `clinic-app bench accuracy`.
    prior: float = 30.0
    #: Gaussian sigma (seconds) of the prior body's smoothing over time, before its directions
    #: are taken (0: per frame as the backend gave it).
    prior_smooth_s: float = 0.1
    smooth: float = 2e-4
    limits: float = 10.0
    proportions: float = 0.05
    proportion_sigma: float = 0.03  # how far a bone group may stray from the tables (log)
    iterations: int = 500  # L-BFGS steps after the roots' 30
    #: L-BFGS memory (pairs of steps kept): 10 gave the figures 20 did, the steps 20 % cheaper
    history: int = 10


@dataclass
class SkeletonFit:
    """The fitted skeleton: joints (F, 20, 3) camera-frame metres, bone lengths per group."""

    joints_m: np.ndarray
    lengths_m: dict[str, float]
    reprojection_px: np.ndarray  # (F,) median 2D error per frame
    loss: float
    timings_s: dict[str, float] = field(default_factory=dict)


def fit_index(convention: str) -> tuple[np.ndarray, np.ndarray]:
    """(20, k) source indices per fit joint (tiled) and (20,) whether it is observed."""
    from clinic_app.geometry.conventions import get_convention

    conv = get_convention(convention) if convention != "fit20" else None
    try:
        sources = FIT_SOURCES[convention]
    except KeyError:
        raise InvalidInput(
            "Fitted placement does not know the {convention} skeleton yet; use metric-height.",
            convention=convention
        ) from None
    rows, seen = [], []
    for name in FIT_JOINTS:
        src = sources.get(name)
        if not src:
            rows.append([0, 0])
            seen.append(False)
            continue
        idx = [conv.index(s) if conv else FIT_JOINTS.index(s) for s in src]
        rows.append(idx * (2 // len(idx)))
        seen.append(True)
    return np.array(rows, dtype=np.intp), np.array(seen)


def to_fit_joints(joints: np.ndarray, convention: str) -> np.ndarray:
    """(..., J, D) of `convention` -> (..., 20, D) fit joints; pelvis/neck from hips/shoulders."""
    idx, seen = fit_index(convention)
    out = np.asarray(joints, dtype=np.float64)[..., idx, :].mean(axis=-2)
    out[..., ~seen, :] = np.nan
    out[..., 0, :] = out[..., [1, 2], :].mean(axis=-2)
    out[..., 11, :] = out[..., [12, 13], :].mean(axis=-2)
    return out


def smoothed_in_time(values: np.ndarray, sigma_frames: float) -> np.ndarray:
    """(F, ...) values smoothed along axis 0 by a Gaussian of `sigma_frames`; NaN-safe (a NaN
    stays NaN and is left out of its neighbours' means); sigma 0 or less: unchanged."""
    from scipy.ndimage import gaussian_filter1d

    values = np.asarray(values, np.float64)
    if sigma_frames <= 0 or len(values) < 2:
        return values
    ok = np.isfinite(values)
    total = gaussian_filter1d(np.where(ok, values, 0.0), sigma_frames, axis=0, mode="nearest")
    weight = gaussian_filter1d(ok.astype(np.float64), sigma_frames, axis=0, mode="nearest")
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(ok, total / weight, np.nan)


def _bone_directions(fit_joints: np.ndarray) -> np.ndarray:
    """(F, 20, 3) joints -> (F, 20, 3) unit bone directions (joint 0: zero); NaN-safe."""
    parents = np.array(FIT_PARENTS)
    d = fit_joints[:, 1:] - fit_joints[:, parents[1:]]
    n = np.linalg.norm(d, axis=-1, keepdims=True)
    d = np.where(np.isfinite(d).all(-1, keepdims=True) & (n > 1e-9), d / np.maximum(n, 1e-9), 0.0)
    # a joint the backend does not give (heel, toe in some conventions): point down-forward
    d[~d.any(-1)] = np.array([0.0, 0.7, 0.7])
    return np.concatenate([np.zeros_like(d[:, :1]), d], axis=1)


def fit_skeleton(
    keypoints_px: np.ndarray,
    confidences: np.ndarray,
    backend_joints_m: np.ndarray,
    convention: str,
    intrinsics: CameraIntrinsics,
    height_m: float,
    initial_root_m: np.ndarray,
    *,
    fps: float = 30.0,
    weights: FitWeights | None = None,
    prior_fit_joints_m: np.ndarray | None = None,
    proportions_m: Mapping[str, float] | None = None,
) -> SkeletonFit:
    """Fit one person's skeleton over F consecutive frames (FittingError if nothing to fit).

    keypoints_px (F, J, 2) in the pixels `intrinsics` describe, confidences (F, J) 0..1,
    backend_joints_m (F, J, 3) root-relative camera-axis metres, initial_root_m (F, 3) a first
    guess of the pelvis (e.g. metric-height's), fps the frames' rate (for smoothness).
    prior_fit_joints_m (F, 20, 3): joints of FIT_JOINTS whose bone directions the prior prefers
    instead of the backend body's (another body model's, or a reference's to measure what
    better 3D directions would give).
    proportions_m: bone-group lengths in metres (of GROUPS; e.g. a reference's) to start from
    instead of the anthropometric tables' (groups left out keep those); they give the
    proportions only: the standing chain is scaled to `height_m` as always.
    """
    import time

    import torch

    w = weights or FitWeights()
    started = time.perf_counter()
    if not (0.5 <= float(height_m) <= 2.5):
        raise InvalidInput(
            "A recorded height of {height_m:.2f} m cannot be fitted; enter it in metres.",
            height_m=float(height_m)
        )
    height_m = float(height_m) * FIT_STATURE_SCALE.get(convention, 1.0)
    idx, seen = fit_index(convention)
    kp = np.asarray(keypoints_px, np.float64)[:, idx].mean(axis=2)  # (F, 20, 2)
    conf = np.asarray(confidences, np.float64)[:, idx].min(axis=2)
    conf = np.where(seen[None] & np.isfinite(kp).all(-1) & np.isfinite(conf), conf, 0.0)
    kp = np.nan_to_num(kp)
    frames = kp.shape[0]
    if frames == 0 or not (conf > 0).any():
        raise FittingError("The skeleton cannot be fitted: no frame has a usable 2D joint.")
    prior_joints = (
        to_fit_joints(backend_joints_m, convention) if prior_fit_joints_m is None
        else np.asarray(prior_fit_joints_m, np.float64)
    )
    prior_dirs = _bone_directions(
        smoothed_in_time(prior_joints - prior_joints[:, :1], w.prior_smooth_s * float(fps))
    )
    root0 = np.asarray(initial_root_m, np.float64)
    if not np.isfinite(root0).all():
        raise FittingError("The skeleton cannot be fitted without a first placement of each frame.")
    base = proportions_for(height_m)
    groups = [GROUPS.index(BONE_GROUP[j]) for j in range(1, len(FIT_JOINTS))]
    chain = [GROUPS.index(g) for g in STATURE_CHAIN]
    given = dict(proportions_m or {})
    base_len = np.array([float(given.get(g, base.lengths_m[g])) for g in GROUPS])
    base_len *= sum(base.lengths_m[g] for g in STATURE_CHAIN) / base_len[chain].sum()
    ys = np.where(conf > 0, kp[..., 1], np.nan)
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a frame with no joint: NaN, as meant
        span = np.nanmax(ys, axis=1) - np.nanmin(ys, axis=1)
        height_px = np.where(np.isfinite(span) & (span > 1), span, np.nanmedian(span))

    t = torch.float32  # millimetres at 10 m are well inside float32; twice as fast as float64
    K = torch.tensor([intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy], dtype=t)
    uv = torch.tensor(kp, dtype=t)
    c = torch.tensor(conf, dtype=t)
    hpx = torch.tensor(height_px, dtype=t)[:, None]
    prior = torch.tensor(prior_dirs[:, 1:], dtype=t)
    base_l = torch.tensor(base_len, dtype=t)
    grp = torch.tensor(groups)
    root = torch.tensor(np.ascontiguousarray(root0), dtype=t).requires_grad_(True)
    dirs = torch.tensor(np.ascontiguousarray(prior_dirs[:, 1:]), dtype=t).requires_grad_(True)
    logf = torch.zeros(len(GROUPS), dtype=t, requires_grad=True)
    parents = list(FIT_PARENTS)
    dt = 1.0 / max(float(fps), 1e-3)
    chain_base = float(base_len[chain].sum())

    def lengths() -> torch.Tensor:
        raw = base_l * torch.exp(logf)
        # keep the standing chain at the recorded stature (the scale one view cannot see)
        return raw * (chain_base / raw[chain].sum())

    # X = root + A (L * unit): A[j, b] = 1 where bone b lies on the path from the root to j
    ancestors = np.zeros((len(FIT_JOINTS), len(FIT_JOINTS) - 1))
    for j in range(1, len(FIT_JOINTS)):
        k = j
        while k > 0:
            ancestors[j, k - 1] = 1.0
            k = parents[k]
    A = torch.tensor(ancestors, dtype=t)
    mirror = torch.ones(len(FIT_JOINTS) - 1, 1, dtype=t)
    mirror[1] = mirror[12] = -1.0  # right hip / right shoulder: the left one's axis reversed
    source = torch.arange(len(FIT_JOINTS) - 1)
    source[1], source[12] = 0, 11

    inv_scale2 = 1.0 / (w.tau * hpx) ** 2
    focal, centre = K[:2], K[2:]

    def forward() -> tuple[torch.Tensor, torch.Tensor]:
        """(joints (F, 20, 3), unit bone directions (F, 19, 3))."""
        unit = dirs / dirs.norm(dim=-1, keepdim=True).clamp_min(1e-9)
        bones = unit[:, source] * mirror * lengths()[grp][:, None]  # (F, 19, 3)
        return root[:, None] + torch.einsum("jb,fbc->fjc", A, bones), unit

    def loss_fn() -> torch.Tensor:
        # as few tensor operations as the terms allow: each costs as much as its numbers here
        X, unit = forward()
        proj = X[..., :2] / X[..., 2:].clamp_min(0.1) * focal + centre
        e2 = ((proj - uv) ** 2).sum(-1) * inv_scale2
        reproj = (c * torch.log1p(e2)).sum() / frames
        pri = w.prior * (1 - (unit * prior).sum(-1)).sum() / frames
        total = reproj + pri
        if frames >= 3:
            acc = X[2:] - 2 * X[1:-1] + X[:-2]
            total = total + w.smooth * (acc**2).sum() / (height_m**2 * dt**4) / frames
        total = total + w.limits * _limit_penalty(X) / frames
        return total + w.proportions * ((logf / w.proportion_sigma) ** 2).sum()

    timings = {"setup": time.perf_counter() - started}
    t1 = time.perf_counter()
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # a few thousand numbers: threads cost more than they give
    try:
        # first the roots alone (the backend's pose, the person's lengths), then everything
        for params, iters in (([root], 30), ([root, dirs, logf], w.iterations)):
            opt = torch.optim.LBFGS(
                params,
                lr=1.0,
                max_iter=iters,
                history_size=w.history,
                line_search_fn="strong_wolfe",
                tolerance_change=1e-10,
            )

            def closure(opt: Any = opt) -> torch.Tensor:
                opt.zero_grad()
                value = loss_fn()
                value.backward()
                return value

            opt.step(closure)
    finally:
        torch.set_num_threads(threads)
    timings["optimise"] = time.perf_counter() - t1
    with torch.no_grad():
        X, _ = forward()
        final = float(loss_fn())
        lens = lengths().numpy()
    joints = X.numpy().astype(np.float64)
    z = np.maximum(joints[..., 2], 0.1)
    proj = np.stack([intrinsics.fx * joints[..., 0] / z + intrinsics.cx,
                     intrinsics.fy * joints[..., 1] / z + intrinsics.cy], -1)  # fmt: skip
    err = np.where(conf > 0, np.linalg.norm(proj - kp, axis=-1), np.nan)
    return SkeletonFit(
        joints_m=joints,
        lengths_m={g: float(v) for g, v in zip(GROUPS, lens, strict=True)},
        reprojection_px=np.nanmedian(err, axis=1),
        loss=final,
        timings_s=timings,
    )


def _limit_penalty(X: Any) -> Any:
    """Hinge limit of the knees: they bend backwards (relative to the pelvis's facing).

    The body's forward direction is the cross product of its up (pelvis to neck) with its
    left-to-right hip axis; a knee whose shank swings in front of the thigh line is penalised by
    how far (squared, in units of the bone direction). Elbows are left free: their hinge plane
    turns with the upper arm, which a trunk frame does not follow.
    """
    import torch

    up = X[:, 11] - X[:, 0]
    right = X[:, 2] - X[:, 1]
    forward = torch.linalg.cross(up, right)  # y down, z away from the camera
    forward = forward / forward.norm(dim=-1, keepdim=True).clamp_min(1e-9)
    a = X[:, 3:5] - X[:, 1:3]  # thighs (left, right): hip to knee
    b = X[:, 5:7] - X[:, 3:5]  # shanks: knee to ankle
    a = a / a.norm(dim=-1, keepdim=True).clamp_min(1e-9)
    b = b / b.norm(dim=-1, keepdim=True).clamp_min(1e-9)
    bend = ((b - a) * forward[:, None]).sum(-1)  # > 0: the shank swings forwards
    return torch.relu(bend).pow(2).sum()


def to_convention(
    fit_joints_m: np.ndarray, backend_joints_m: np.ndarray, convention: str
) -> np.ndarray:
    """(F, 20, 3) fitted joints -> (F, J, 3) in `convention`, for storing beside the others.

    A joint the skeleton fits is its fitted position (for a pair, e.g. the ears forming the
    head, each keeps its backend offset from the pair's mean); a joint it does not fit (eyes,
    fingers) keeps the backend's offset from its nearest fitted joint in the backend body, so
    hands and faces follow the fitted wrists and head.
    """
    idx, seen = fit_index(convention)
    fit = np.asarray(fit_joints_m, np.float64)
    body = np.asarray(backend_joints_m, np.float64)
    n = body.shape[1]
    body_fit = body[:, idx].mean(axis=2)  # (F, 20, 3) the backend's own fit joints
    owner = np.full(n, -1)
    for j in np.flatnonzero(seen):
        for src in set(idx[j].tolist()):
            owner[src] = j
    rest = np.flatnonzero(owner < 0)
    if rest.size:
        anchors = np.flatnonzero(seen)
        dist = np.nanmedian(
            np.linalg.norm(body[:, rest, None] - body_fit[:, None, anchors], axis=-1), axis=0
        )
        owner[rest] = anchors[np.argmin(np.nan_to_num(dist, nan=np.inf), axis=1)]
    return fit[:, owner] + (body - body_fit[:, owner])
