"""Finding people the face-anchored detector cannot see, and telling people from phantoms.

BlazePose's detector is anchored on the face. Where people are small in the frame their faces
are a few pixels (MMASD's 200 x 115 px therapy clips: people 50-115 px tall, faces about
7 px and blurred by the dataset's authors), and no tiling or up-scaling brings back detail that
is not there: on those clips the detector, on the full frame and on tiles up to 5x magnified,
found the child in 2 of 76 frames of one clip and put most of its detections off the people.
The landmark model, which sees the whole body, does far better on the same pixels: run on a
coarse grid of square regions it gave a pose flag above 0.99 on the child and the adults and
below 0.1 on nearly every region of furniture, wall or robot. So where the expected smallest
person is shorter than DETECTOR_MIN_PERSON_PX, the backend also sweeps such a grid, a few
regions per frame (`body_search_regions`), and follows what it finds.

A skeleton is kept only where it is plausible as a person in this frame (`plausible`): its
confident joints span at least MIN_SKELETON_FRACTION of the frame's short side (a head-sized
skeleton on a poster or a knob is not a person), most of them lie inside the frame (a body
hallucinated above the top edge is not), the torso joints are seen, and, where the hips are seen, it is not much wider than tall,
as a skeleton stretched over two or three people seated side by side is (such skeletons lie
across the image, so the body's own axis does not tell them from a person lying down: a
person lying across the view is not followed). Limb proportions are not judged: foreshortening (a forearm pointing at the camera) gives real bodies any ratio.
"""

from __future__ import annotations

import math

import numpy as np

from clinic_app.pose.blazepose.roi import Region

#: People shorter than this (px, in the frame the backend sees) are not found by the detector.
#: Measured: MMASD people 50-115 px are missed on the full frame and on tiles; the Pose2Sim
#: bystander (about 160 px tall at 640 px long side) is found on tiles.
DETECTOR_MIN_PERSON_PX = 128.0
#: The smallest person expected, as a share of the frame's height (a child sitting far back).
MIN_PERSON_FRACTION = 0.4
#: Grid regions: sizes from the smallest person to the frame's height, each GRID_GROWTH larger,
#: stepped by half their side (a person is never more than a quarter off a region's centre,
#: which the landmark model still takes: neighbouring regions on MMASD's people all scored
#: above 0.99). On a 200 x 115 frame: 57 regions, swept in 15 frames at 4 per frame.
GRID_GROWTH = 1.4
GRID_STEP = 0.5
#: A grid region whose pose flag reaches SEARCH_REFINE_SCORE is looked at again in the region
#: its own landmarks give; there the flag must reach MIN_SEARCH_SCORE to start a person
#: (furniture, walls and robots score below 0.1 nearly everywhere).
SEARCH_REFINE_SCORE = 0.5
MIN_SEARCH_SCORE = 0.9

#: plausibility
MIN_SKELETON_FRACTION = 0.1
MIN_SKELETON_PX = 12.0
MIN_INSIDE_SHARE = 0.6
CONFIDENT = 0.5
TORSO = (11, 12, 23, 24)
#: The landmark model's own mean joint confidence (visibility x presence) to start a person,
#: and to keep following one. Measured on the labelled MMASD clips: skeletons on people 0.86-
#: 0.96 (median; 10th percentile 0.73-0.94, a helper mostly hidden by a table 0.78), on the
#: toy robot, furniture and between people 0.72 (10th percentile 0.43). At 0.75 the seated
#: woman of sac (dark clothes, 0.70-0.75) was no longer found; 0.7 keeps her and leaves one
#: skeleton of more than half a second on the toy robot of bs.
MIN_NEW_CONFIDENCE = 0.7
MIN_FOLLOWED_CONFIDENCE = 0.5
#: Widest body (width over height of its confident joints in the image) taken for one person. Measured on
#: the labelled clips: skeletons on a person 0.3-1.9 (99th percentile; seated cross-legged,
#: arms out), skeletons stretched over two or three seated people about 2.3-3.9.
MAX_BODY_ASPECT = 2.2
#: A new person's confident hips may lie above their confident shoulders (image y) by at most
#: this share of the torso's length: a skeleton standing on its head, the hips a person's
#: shoulders and the head on the child's chest beside him, is no new person (MMASD as, 0.9-1.0
#: over its eight frames; people standing, seated, lying or leaning lie below 0). Someone
#: already followed is not judged by it (a child bending to touch the floor).
MAX_HIPS_ABOVE_SHOULDERS = 0.5


def needs_body_search(width: int, height: int,
                      min_person_fraction: float = MIN_PERSON_FRACTION) -> bool:
    """Whether the expected smallest person is too small for the face-anchored detector."""
    return min_person_fraction * min(width, height) < DETECTOR_MIN_PERSON_PX


def body_search_regions(width: int, height: int,
                        min_person_fraction: float = MIN_PERSON_FRACTION) -> list[Region]:
    """Upright square regions covering the frame at every person size, small ones first."""
    from clinic_app.pose.blazepose.roi import ROI_SCALE

    smallest = max(16.0, ROI_SCALE * min_person_fraction * height)
    largest = ROI_SCALE * height
    count = max(1, int(math.ceil(math.log(largest / smallest) / math.log(GRID_GROWTH))) + 1)
    regions = []
    sizes = sorted({round(min(largest, smallest * GRID_GROWTH**k), 1) for k in range(count)})
    if len(sizes) > 1 and sizes[-1] < GRID_GROWTH**0.5 * sizes[-2]:
        sizes.pop(-2)  # the capped largest size nearly repeats the one below it
    for size in sizes:
        step = size * GRID_STEP
        xs = _centres(width, size, step)
        ys = _centres(height, size, step)
        regions += [Region(float(x), float(y), float(size), 0.0) for y in ys for x in xs]
    return regions


def _centres(length: int, size: float, step: float) -> list[float]:
    lo, hi = 0.5 * size * 0.6, length - 0.5 * size * 0.6
    if hi <= lo:
        return [length / 2.0]
    n = int(math.ceil((hi - lo) / step)) + 1
    return [float(v) for v in np.linspace(lo, hi, n)]


def plausible(keypoints: np.ndarray, confidence: np.ndarray, width: int, height: int, *,
              followed: bool = False) -> bool:
    """Whether a skeleton (33 joints, frame px, confidence 0..1) can be a person in this frame.

    A new person needs three of the four torso joints and a mean joint confidence of
    MIN_NEW_CONFIDENCE; someone already followed keeps being followed on two torso joints
    (the hips hidden behind a table or a board) and MIN_FOLLOWED_CONFIDENCE."""
    ok = confidence >= CONFIDENT
    if ok.sum() < 5 or not ok[list(TORSO)].sum() >= (2 if followed else 3):
        return False
    if float(np.mean(confidence)) < (MIN_FOLLOWED_CONFIDENCE if followed else MIN_NEW_CONFIDENCE):
        return False
    pts = keypoints[ok]
    extent = float(np.ptp(pts, axis=0).max())
    if extent < max(MIN_SKELETON_PX, MIN_SKELETON_FRACTION * min(width, height)):
        return False
    inside = ((pts[:, 0] >= -0.5) & (pts[:, 0] <= width - 0.5)
              & (pts[:, 1] >= -0.5) & (pts[:, 1] <= height - 0.5))
    if inside.mean() < MIN_INSIDE_SHARE:
        return False
    if not followed and upside_down(keypoints, ok):
        return False
    return float(np.ptp(pts[:, 0])) <= MAX_BODY_ASPECT * float(np.ptp(pts[:, 1]))


def upside_down(keypoints: np.ndarray, ok: np.ndarray) -> bool:
    """Whether the confident hips lie above the confident shoulders by more than
    MAX_HIPS_ABOVE_SHOULDERS x the torso's length (False where either pair is unseen)."""
    shoulders, hips = [j for j in (11, 12) if ok[j]], [j for j in (23, 24) if ok[j]]
    if not shoulders or not hips:
        return False
    top, bottom = keypoints[shoulders].mean(axis=0), keypoints[hips].mean(axis=0)
    torso = float(np.hypot(*(bottom - top)))
    return bool(torso > 0 and (top[1] - bottom[1]) > MAX_HIPS_ABOVE_SHOULDERS * torso)
