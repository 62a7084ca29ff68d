"""A camera calibrated from the people it films: focal length, height and tilt above the floor.

Single-view metrology with people of known height (Criminisi, Reid & Zisserman 2000; Lv, Zhao &
Nevatia 2006; Krahnstoever & Mendonca 2005): a standing person's foot point lies on the floor
and their head point a known height straight above it. For a pinhole camera with focal length
f (px, fx = fy, principal point at the image centre) at height H above the floor, pitched down
by theta and rolled by phi, the floor is {p : g . p = H} in camera coordinates with the unit
down direction

    g = (sin phi cos theta, cos phi cos theta, sin theta).

The foot's image ray d = ((u - cx) / f, (v - cy) / f, 1) meets the plane g . p = H - e_foot at
P_foot = (H - e_foot) / (g . d) d; the head is P_head = P_foot - (e_head - e_foot) g, and its
projection is compared with the detected head point. A robust least squares (scipy's soft-L1)
over every standing frame gives (f, H, theta, phi); residuals are relative to the person's
height in the image, so near and far people count alike. The robust loss applies to the people's
residuals only, never to the prior.

Why f is observable at all: without tilt, scaling f and every depth by one factor leaves the
image unchanged (f / Z is all a level camera sees). With tilt, the vertical lines of standing
people converge on the vertical vanishing point at (f / tan theta) below the centre while the
horizon sits f tan theta above it; their product is f^2 (Lv et al. 2006, eq. 4). A nearly level
camera therefore determines f poorly, and the fit says so: a weak prior on f (the default
camera's field of view, with its range) keeps a degenerate fit sane, and a block bootstrap over
the frames gives each parameter's standard deviation. The spread of ln f is measured with a
prior ten times wider (what the people alone say); where it is not smaller than the prior's,
the people did not decide f: the prior's f is kept, only the height and tilt are fitted, and
`focal_from_prior` says so. Otherwise the people's and the prior's spreads are combined.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from clinic_app.domain.errors import FittingError
from clinic_app.geometry.conventions import (
    COMMON_JOINTS,
    JointConvention,
    get_convention,
    to_common,
)

_C = {name: i for i, name in enumerate(COMMON_JOINTS)}
#: Below this many standing frames (after selection) the fit is refused.
MIN_OBSERVATIONS = 20
#: A camera filming a therapy room stands on a table, a tripod or a wall: metres above the floor.
PLAUSIBLE_HEIGHT_M = (0.3, 5.0)


def head_point_height_m(height_m: np.ndarray | float) -> np.ndarray:
    """Height above the floor (m) of the common `head` point (between the ears) of a person of
    `height_m`: the crown-to-ear distance is about 7.5 % of an adult's stature and about 10 % of
    a small child's, whose head is relatively larger (anthropometric tables, vertex-tragion)."""
    h = np.asarray(height_m, dtype=np.float64)
    return h * (1.0 - np.interp(h, [1.0, 1.7], [0.100, 0.075]))


def ankle_height_m(height_m: np.ndarray | float) -> np.ndarray:
    """Height of the ankle joints above the floor (m): 3.9 % of stature (Drillis & Contini)."""
    return 0.039 * np.asarray(height_m, dtype=np.float64)


@dataclass(frozen=True)
class StandingObservations:
    """Head and foot image points (px) of standing people, and those points' heights (m)."""

    head_px: np.ndarray  # (N, 2)
    foot_px: np.ndarray  # (N, 2)
    head_m: np.ndarray  # (N,) height of the head point above the floor
    foot_m: np.ndarray  # (N,) height of the foot point above the floor
    group: np.ndarray  # (N,) int: frames of one group are resampled together (bootstrap)

    def __len__(self) -> int:
        return int(self.head_px.shape[0])

    @staticmethod
    def concatenate(parts: list[StandingObservations]) -> StandingObservations:
        if not parts:
            empty = np.zeros((0, 2))
            return StandingObservations(empty, empty, np.zeros(0), np.zeros(0), np.zeros(0, int))
        return StandingObservations(*(np.concatenate([getattr(p, a) for p in parts]) for a in
                                      ("head_px", "foot_px", "head_m", "foot_m", "group")))


def _angle_deg(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """The angle at b (degrees) of the chains a-b-c, (N, 3) each; NaN where undefined."""
    u, v = a - b, c - b
    nu, nv = np.linalg.norm(u, axis=-1), np.linalg.norm(v, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos = np.einsum("nd,nd->n", u, v) / (nu * nv)
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def _up(j3: np.ndarray) -> np.ndarray:
    """(N, 3) the body's own up direction (pelvis to neck), unit."""
    up = j3[:, _C["neck"]] - j3[:, _C["pelvis"]]
    with np.errstate(invalid="ignore", divide="ignore"):
        return up / np.linalg.norm(up, axis=-1, keepdims=True)


def _feet(common: np.ndarray) -> np.ndarray:
    return common[:, (_C["left_ankle"], _C["right_ankle"])].mean(axis=1)


def uprightness(joints_3d: np.ndarray, convention: str | JointConvention) -> np.ndarray:
    """(N,) the head's height above the ankles (their midpoint) along the body's vertical, over
    the posture-free bone chain (geometry.stature): near 1 standing, well below it sitting,
    crouching or bending."""
    from clinic_app.geometry.stature import bone_chain_length_m

    j3 = to_common(np.asarray(joints_3d, np.float64), convention)
    extent = np.einsum("nd,nd->n", j3[:, _C["head"]] - _feet(j3), _up(j3))
    with np.errstate(invalid="ignore", divide="ignore"):
        return extent / bone_chain_length_m(joints_3d, convention)


def standing_frames(joints_3d: np.ndarray, keypoints_2d: np.ndarray, confidences: np.ndarray,
                    convention: str | JointConvention, image_size: tuple[int, int], *,
                    min_upright: float = 0.93, min_knee_deg: float = 130.0,
                    min_hip_deg: float = 130.0, min_confidence: float = 0.5,
                    max_lift: float = 0.08, max_lean_deg: float = 30.0,
                    min_body_px: float = 30.0) -> np.ndarray:
    """(N,) bool: frames where the person stands upright with both feet on the floor.

    Chosen from the skeleton, not the box: the 3D body upright (`uprightness` >= min_upright:
    not sitting, crouching or bending), no knee bent past min_knee_deg (hip-knee-ankle) and no
    hip past min_hip_deg (shoulder-hip-knee), both ankles level along the body's vertical (within
    max_lift of the leg's length: no foot lifted, as in a step's double support), head, hips
    and ankles detected with min_confidence, the head above the feet in the image within
    max_lean_deg of the image's vertical, and the feet inside the frame (a cut-off foot has no
    floor point).
    """
    conv = get_convention(convention)
    j3 = to_common(np.asarray(joints_3d, np.float64), conv)
    kp = to_common(np.asarray(keypoints_2d, np.float64), conv)
    conf = to_common(np.asarray(confidences, np.float64)[..., None], conv)[..., 0]
    with np.errstate(invalid="ignore"):
        ok = uprightness(joints_3d, conv) >= min_upright
        for side in ("left", "right"):
            hip, knee, ankle = (j3[:, _C[f"{side}_{p}"]] for p in ("hip", "knee", "ankle"))
            ok &= _angle_deg(hip, knee, ankle) >= min_knee_deg
            ok &= _angle_deg(j3[:, _C[f"{side}_shoulder"]], hip, knee) >= min_hip_deg
        leg = np.linalg.norm(j3[:, _C["left_hip"]] - j3[:, _C["left_ankle"]], axis=-1)
        lift = np.einsum("nd,nd->n", j3[:, _C["left_ankle"]] - j3[:, _C["right_ankle"]], _up(j3))
        ok &= np.abs(lift) <= max_lift * leg
    needed = [_C[k] for k in ("head", "left_hip", "right_hip", "left_ankle", "right_ankle")]
    ok &= (conf[:, needed] >= min_confidence).all(axis=1)
    head, foot = kp[:, _C["head"]], _feet(kp)
    ankles = kp[:, (_C["left_ankle"], _C["right_ankle"])]
    d = foot - head  # image y grows downwards: standing people have d_y > 0
    body = np.linalg.norm(d, axis=-1)
    w, h = image_size
    with np.errstate(invalid="ignore", divide="ignore"):
        lean = np.degrees(np.arctan2(np.abs(d[:, 0]), d[:, 1]))
        ok &= (d[:, 1] > 0) & (lean <= max_lean_deg) & (body >= min_body_px)
        ok &= ((ankles[..., 0] > 1) & (ankles[..., 0] < w - 1) & (ankles[..., 1] > 1)
               & (ankles[..., 1] < h - 1)).all(axis=1)
    return ok & np.isfinite(head).all(axis=1) & np.isfinite(foot).all(axis=1)


def posture_scale(upright: np.ndarray, *, standing_percentile: float = 95.0) -> np.ndarray:
    """(N,) how tall the person stands in each frame relative to their tallest frames: the
    uprightness over its `standing_percentile` over the track, in [0.8, 1]. A person balancing
    with bent knees has their head lower than their recorded height says."""
    u = np.asarray(upright, np.float64)
    finite = u[np.isfinite(u)]
    if finite.size == 0:
        return np.ones_like(u)
    with np.errstate(invalid="ignore"):
        return np.clip(u / np.percentile(finite, standing_percentile), 0.8, 1.0)


def observations(keypoints_2d: np.ndarray, convention: str | JointConvention,
                 height_m: float, frames: np.ndarray, *, posture: np.ndarray | None = None,
                 group: int = 0, block_frames: int = 30) -> StandingObservations:
    """Head (between the ears) and foot (between the ankles) image points of the given frames
    of one person of `height_m`; posture (N,) scales the head's height above the ankles
    (`posture_scale`); bootstrap groups of `block_frames` consecutive frames (neighbouring
    frames err alike, so they are resampled together)."""
    kp = to_common(np.asarray(keypoints_2d, np.float64), convention)
    n = kp.shape[0]
    head, foot = kp[:, _C["head"]], _feet(kp)
    frames = np.asarray(frames, np.int64).reshape(n)
    ankle = np.broadcast_to(ankle_height_m(height_m), (n,)).copy()
    above = np.broadcast_to(head_point_height_m(height_m), (n,)) - ankle
    if posture is not None:
        above = above * np.asarray(posture, np.float64).reshape(n)
    return StandingObservations(head, foot, ankle + above, ankle,
                                group * 1_000_000 + frames // max(1, block_frames))


@dataclass(frozen=True)
class CameraPose:
    """A camera fitted from people: focal length (px), height above the floor (m), pitch (deg,
    positive looking down) and roll (deg), each with its bootstrap standard deviation."""

    focal_px: float
    height_m: float
    pitch_deg: float
    roll_deg: float
    focal_sd_px: float
    height_sd_m: float
    pitch_sd_deg: float
    roll_sd_deg: float
    n_observations: int
    n_groups: int
    residual_rms: float  # head-point residual, fraction of the person's image height
    prior_focal_px: float
    prior_sd_log: float
    #: True when the people did not narrow the prior on f (the people-only bootstrap spread of
    #: ln f at least the prior's): f is then the prior's; only the height and tilt were fitted.
    focal_from_prior: bool = False

    @property
    def focal_rel_sd(self) -> float:
        return self.focal_sd_px / self.focal_px

    @property
    def prior_decided(self) -> bool:
        return self.focal_from_prior


def _down(pitch: float, roll: float) -> np.ndarray:
    return np.array([math.sin(roll) * math.cos(pitch), math.cos(roll) * math.cos(pitch),
                     math.sin(pitch)])


def predict_head_px(params: np.ndarray, obs: StandingObservations,
                    centre: tuple[float, float]) -> np.ndarray:
    """(N, 2) where the head points of `obs` fall for params (log f, pitch, roll, H); NaN where
    a foot ray does not meet the floor in front of the camera."""
    f = math.exp(params[0])
    g = _down(params[1], params[2])
    cx, cy = centre
    d = np.stack([(obs.foot_px[:, 0] - cx) / f, (obs.foot_px[:, 1] - cy) / f,
                  np.ones(len(obs))], axis=-1)
    gd = d @ g
    with np.errstate(invalid="ignore", divide="ignore"):
        lam = np.where(gd > 1e-6, (params[3] - obs.foot_m) / gd, np.nan)
        foot = lam[:, None] * d
        head = foot - (obs.head_m - obs.foot_m)[:, None] * g[None, :]
        z = np.where(head[:, 2] > 1e-3, head[:, 2], np.nan)
        return np.stack([f * head[:, 0] / z + cx, f * head[:, 1] / z + cy], axis=-1)


_SCALE = 0.02  # soft-L1 scale: 2 % of the person's image height


def _residuals(params: np.ndarray, obs: StandingObservations, centre: tuple[float, float],
               prior: tuple[float, float]) -> np.ndarray:
    """Soft-L1 residuals of the head points (as square roots of the loss, so that least
    squares minimises the robust cost) and the prior's plain residual (never made robust:
    the prior must keep its full weight however far the data pull)."""
    pred = predict_head_px(params, obs, centre)
    size = np.linalg.norm(obs.foot_px - obs.head_px, axis=-1)[:, None]
    r = ((pred - obs.head_px) / size).ravel()
    r = np.where(np.isfinite(r), r, 1.0)  # a foot above the horizon: a large, finite residual
    robust = _SCALE * np.sign(r) * np.sqrt(2.0 * (np.sqrt(1.0 + (r / _SCALE) ** 2) - 1.0))
    log_f0, sd = prior
    return np.concatenate([robust, [_SCALE * (params[0] - log_f0) / sd]])


def _solve(obs: StandingObservations, centre: tuple[float, float], prior: tuple[float, float],
           starts: list[np.ndarray], fixed_log_f: float | None = None) -> tuple[np.ndarray, float]:
    """The best of the fits from `starts`; fixed_log_f pins ln f (only H and the tilt move)."""
    from scipy.optimize import least_squares

    lower = np.array([math.log(50.0), math.radians(-45), math.radians(-45), 0.1])
    upper = np.array([math.log(50_000.0), math.radians(85), math.radians(45), 20.0])
    if fixed_log_f is not None:
        lower[0], upper[0] = fixed_log_f - 1e-9, fixed_log_f + 1e-9
    best, best_cost = starts[0], math.inf
    for x0 in starts:
        x0 = np.array(x0, dtype=np.float64)
        if fixed_log_f is not None:
            x0[0] = fixed_log_f
        sol = least_squares(_residuals, np.clip(x0, lower, upper), bounds=(lower, upper),
                            args=(obs, centre, prior), x_scale=[0.1, 0.05, 0.05, 0.2])
        if sol.cost < best_cost:
            best, best_cost = sol.x, float(sol.cost)
    return best, best_cost


def fit_camera_from_people(obs: StandingObservations, image_size: tuple[int, int], *,
                           prior_focal_px: float, prior_sd_log: float = 0.25,
                           bootstrap: int = 40, seed: int = 0) -> CameraPose:
    """The camera that makes every standing person's head sit their height above their feet.

    prior_focal_px, prior_sd_log: a weak log-normal prior on f (the default camera's focal
    length and its relative range), which matters only where the people cannot decide f.
    FittingError with a sentence when there are too few standing frames.
    """
    ok = np.isfinite(obs.head_px).all(axis=1) & np.isfinite(obs.foot_px).all(axis=1)
    obs = StandingObservations(obs.head_px[ok], obs.foot_px[ok], obs.head_m[ok], obs.foot_m[ok],
                               obs.group[ok])
    if len(obs) < MIN_OBSERVATIONS:
        raise FittingError(
            "Only {obs} frames show a person of known height standing upright with both feet "
            "in view; at least {min_observations} are needed to calibrate the camera from the "
            "people. Record people standing and walking, or calibrate with a checkerboard.",
            obs=len(obs), min_observations=MIN_OBSERVATIONS)
    w, h = image_size
    centre = (w / 2.0, h / 2.0)
    prior = (math.log(prior_focal_px), float(prior_sd_log))
    starts = [np.array([math.log(prior_focal_px * k), math.radians(p), 0.0, hc])
              for k in (0.7, 1.0, 1.4) for p in (0.0, 15.0, 35.0) for hc in (1.0, 2.0)]
    # What the people alone say about f: a fit and a bootstrap under a prior ten times wider
    # (a bootstrap under the real prior would only echo the prior where the data are silent).
    weak = (prior[0], 10.0 * prior[1])
    x_data, _ = _solve(obs, centre, weak, starts)
    sd_data = _bootstrap(obs, centre, weak, x_data, bootstrap, seed)
    fixed = bool(np.isfinite(sd_data[0]) and sd_data[0] >= prior_sd_log)
    if fixed:
        # The people did not narrow the prior (a nearly level camera, people at one place):
        # keep the prior's focal length and fit only the camera's height and tilt with it.
        x, _ = _solve(obs, centre, prior, [x_data, *starts], fixed_log_f=prior[0])
        sd = _bootstrap(obs, centre, prior, x, bootstrap, seed, fixed_log_f=prior[0])
        sd[0] = prior_sd_log
    else:
        x, _ = _solve(obs, centre, prior, [x_data])
        sd = _bootstrap(obs, centre, prior, x, bootstrap, seed)
        if np.isfinite(sd_data[0]) and sd_data[0] > 0:  # the people's and the prior's, combined
            sd[0] = (sd_data[0] ** -2 + prior_sd_log ** -2) ** -0.5
    pred = predict_head_px(x, obs, centre)
    size = np.linalg.norm(obs.foot_px - obs.head_px, axis=-1)
    rel = np.linalg.norm(pred - obs.head_px, axis=-1) / size
    groups = np.unique(obs.group)
    f = math.exp(x[0])
    height, pitch, roll = float(x[3]), math.degrees(x[1]), math.degrees(x[2])
    if not (PLAUSIBLE_HEIGHT_M[0] <= height <= PLAUSIBLE_HEIGHT_M[1] and -30 <= pitch <= 80
            and abs(roll) <= 30 and prior_focal_px / 3 <= f <= 3 * prior_focal_px):
        raise FittingError(
            "The people's heights do not fit one plausible camera (focal length {f:.0f} px, "
            "{height:.2f} m above the floor, tilted {pitch:.0f}°, rolled {roll:.0f}°). Check "
            "that the child and the therapist have the right roles and heights, or calibrate "
            "the camera with a checkerboard.",
            f=f, height=height, pitch=pitch, roll=roll)
    return CameraPose(
        focal_px=f, height_m=float(x[3]), pitch_deg=math.degrees(x[1]),
        roll_deg=math.degrees(x[2]), focal_sd_px=float(f * sd[0]), height_sd_m=float(sd[3]),
        pitch_sd_deg=float(math.degrees(sd[1])), roll_sd_deg=float(math.degrees(sd[2])),
        n_observations=len(obs), n_groups=len(groups),
        residual_rms=float(np.sqrt(np.nanmean(rel ** 2))), prior_focal_px=float(prior_focal_px),
        prior_sd_log=float(prior_sd_log), focal_from_prior=fixed)


def _bootstrap(obs: StandingObservations, centre: tuple[float, float],
               prior: tuple[float, float], x: np.ndarray, n: int, seed: int,
               fixed_log_f: float | None = None) -> np.ndarray:
    """(4,) standard deviations of (ln f, pitch, roll, H) over `n` block-bootstrap refits."""
    groups = np.unique(obs.group)
    index = {g: np.flatnonzero(obs.group == g) for g in groups}
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(max(0, n)):
        pick = np.concatenate([index[g] for g in rng.choice(groups, size=len(groups))])
        sample = StandingObservations(obs.head_px[pick], obs.foot_px[pick], obs.head_m[pick],
                                      obs.foot_m[pick], obs.group[pick])
        draws.append(_solve(sample, centre, prior, [x], fixed_log_f)[0])
    if len(draws) < 2:
        return np.full(4, np.nan)
    return np.asarray(np.std(np.array(draws), axis=0, ddof=1), dtype=np.float64)
