"""Self-calibration from people of known height: the CMU motion through a known camera."""

from __future__ import annotations

import math

import numpy as np
import pytest

from clinic_app.domain.errors import FittingError
from clinic_app.geometry import self_calibration as sc
from tests.conftest import shared_file

W, H = 1920, 1080
F_TRUE, HEIGHT_TRUE = 1200.0, 1.80  # px; camera 1.80 m above the floor


def _rotation(pitch: float, roll: float) -> np.ndarray:
    """World (gravity-aligned, y down) to camera, pitched down by `pitch`, rolled by `roll`."""
    rx = np.array([[1, 0, 0], [0, math.cos(pitch), -math.sin(pitch)],
                   [0, math.sin(pitch), math.cos(pitch)]])
    rz = np.array([[math.cos(-roll), -math.sin(-roll), 0], [math.sin(-roll), math.cos(-roll), 0],
                   [0, 0, 1]])
    return rz @ rx


@pytest.fixture(scope="module")
def cmu():
    from clinic_app.io.bvh import read_bvh

    return read_bvh(shared_file("cmu_bvh/131_01.bvh"))


def _scene(motion, pitch_deg: float, roll_deg: float, noise_px: float, seed: int = 1):
    """A child (1.10 m) and an adult (1.75 m) doing the CMU clip's motion while crossing the
    room (the child from 2.5 to 4.5 m, the adult from 5 to 3 m), seen by the camera; the
    observations of their standing frames, chosen from the skeleton."""
    from clinic_app.benchmarks.placement import _body

    frames = np.arange(0, motion.frame_count, 2)
    r = _rotation(math.radians(pitch_deg), math.radians(roll_deg))
    rng = np.random.default_rng(seed)
    parts, counts = [], []
    for group, (h, x0, z0, dx, dz) in enumerate([(1.10, -1.0, 2.5, 0.8, 2.0),
                                                 (1.75, 1.0, 5.0, -1.2, -2.0)]):
        rel = _body(motion, frames, h, proportions=True)  # y down, root-relative, metres
        s = np.linspace(0.0, 1.0, len(rel))
        t = np.stack([x0 + dx * s, HEIGHT_TRUE - rel[:, :, 1].max(1), z0 + dz * s], -1)
        cam = (rel + t[:, None]) @ r.T
        kp = cam[..., :2] / cam[..., 2:] * F_TRUE + np.array([W / 2, H / 2])
        kp += rng.normal(scale=noise_px, size=kp.shape)
        body = rel @ r.T  # the regressor's body, in camera axes
        ok = sc.standing_frames(body, kp, np.ones(kp.shape[:2]), "cmu31", (W, H))
        counts.append(int(ok.sum()))
        parts.append(sc.observations(kp[ok], "cmu31", h, frames[ok], group=group))
    return sc.StandingObservations.concatenate(parts), counts


def test_a_tilted_camera_is_recovered_from_two_people_of_known_height(cmu) -> None:
    obs, counts = _scene(cmu, pitch_deg=18.0, roll_deg=4.0, noise_px=3.0)
    assert all(c >= 20 for c in counts), counts  # both people stand in some frames
    # the prior is 25 % off: the people, not the prior, must set f
    pose = sc.fit_camera_from_people(obs, (W, H), prior_focal_px=0.75 * F_TRUE)
    assert not pose.focal_from_prior
    assert pose.focal_px == pytest.approx(F_TRUE, rel=0.10)
    assert pose.height_m == pytest.approx(HEIGHT_TRUE, abs=0.12)
    assert pose.pitch_deg == pytest.approx(18.0, abs=3.0)
    assert pose.roll_deg == pytest.approx(4.0, abs=2.0)
    # the bootstrap spread is an honest error bar: the truth lies within 3 sd
    assert abs(pose.focal_px - F_TRUE) < 3 * pose.focal_sd_px
    assert 0 < pose.focal_rel_sd < 0.25


def test_a_level_camera_leaves_the_focal_length_to_the_prior_and_says_so(cmu) -> None:
    # Without tilt, f and every depth scale together: the people cannot tell f.
    obs, _ = _scene(cmu, pitch_deg=0.0, roll_deg=0.0, noise_px=3.0)
    pose = sc.fit_camera_from_people(obs, (W, H), prior_focal_px=1.1 * F_TRUE, prior_sd_log=0.15)
    assert pose.focal_from_prior and pose.focal_px == pytest.approx(1.1 * F_TRUE, rel=0.01)
    assert pose.focal_sd_px == pytest.approx(0.15 * pose.focal_px)  # the prior's own spread


def test_sitting_and_crouching_frames_are_not_standing() -> None:
    from tests.geometry._synth import COCO_STANDING_1_70

    standing = COCO_STANDING_1_70.copy()
    seated = standing.copy()
    # knees forward to the hips' height, feet below the knees: a chair's posture
    for hip, knee, ankle in ((11, 13, 15), (12, 14, 16)):
        seated[knee] = seated[hip] + np.array([0.0, 0.0, -0.45])
        seated[ankle] = seated[knee] + np.array([0.0, 0.45, 0.0])
    bodies = np.stack([standing, seated])
    f = 1000.0
    pts = bodies + np.array([0.0, 0.0, 4.0])
    kp = pts[..., :2] / pts[..., 2:] * f + np.array([320.0, 240.0])
    ok = sc.standing_frames(bodies, kp, np.ones(kp.shape[:2]), "coco17", (640, 480))
    assert ok.tolist() == [True, False]


def test_too_few_standing_frames_is_a_sentence() -> None:
    obs = sc.StandingObservations(np.zeros((3, 2)), np.ones((3, 2)), np.ones(3), np.zeros(3),
                                  np.zeros(3, int))
    with pytest.raises(FittingError, match="standing upright"):
        sc.fit_camera_from_people(obs, (640, 480), prior_focal_px=500.0)
