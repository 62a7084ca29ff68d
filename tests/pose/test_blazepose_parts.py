"""The BlazePose building blocks without the models: anchors, NMS, regions, crops, tiles."""

from __future__ import annotations

import math

import numpy as np
import pytest

from clinic_app.pose.blazepose.anchors import ssd_anchor_centres
from clinic_app.pose.blazepose.detector import Window, weighted_nms
from clinic_app.pose.blazepose.roi import (
    Region,
    crop,
    crop_points_to_frame,
    region_from_keypoints,
    rotate_xy,
)
from clinic_app.pose.blazepose.tiling import detection_windows, tile_windows


def test_anchor_layout_matches_the_model_outputs():
    anchors = ssd_anchor_centres()
    assert anchors.shape == (2254, 2)
    # 28x28 cells, two anchors each, first; cell centres at (i + 0.5) / 28
    np.testing.assert_allclose(anchors[0], anchors[1])
    np.testing.assert_allclose(anchors[2], [1.5 / 28, 0.5 / 28], rtol=1e-6)
    np.testing.assert_allclose(anchors[1568], [0.5 / 14, 0.5 / 14], rtol=1e-6)
    # the three stride-32 layers share a 7x7 map with 6 anchors per cell
    np.testing.assert_allclose(anchors[-6:], np.tile([6.5 / 7, 6.5 / 7], (6, 1)), rtol=1e-6)


def _det(box, score, shift=0.0):
    kps = np.array([[box[0] + 5, box[1] + 50], [box[0] + 5, box[1] - 50], [0, 0], [0, 0]])
    return np.concatenate([np.asarray(box, float) + shift, (kps + shift).ravel()]), score


def test_weighted_nms_merges_overlaps_and_keeps_separate_people():
    rows = [_det([0, 0, 10, 10], 0.9), _det([1, 1, 11, 11], 0.6), _det([100, 0, 110, 10], 0.7)]
    coords = np.stack([r[0] for r in rows])
    scores = np.array([r[1] for r in rows])
    out = weighted_nms(scores, coords, 0.3)
    assert len(out) == 2
    assert out[0].score == pytest.approx(0.9)
    # score-weighted mean of the two overlapping boxes
    np.testing.assert_allclose(out[0].box_xyxy, (0.9 * coords[0, :4] + 0.6 * coords[1, :4]) / 1.5)
    np.testing.assert_allclose(out[1].box_xyxy, [100, 0, 110, 10])


def test_region_from_keypoints_turns_the_body_upright():
    # hips at (100, 200), body-circle point straight above: no rotation, side 2 * r * 1.25
    r = region_from_keypoints(np.array([100.0, 200.0]), np.array([100.0, 120.0]))
    assert (r.cx, r.cy) == (100.0, 200.0)
    assert r.size == pytest.approx(2 * 80 * 1.25)
    assert r.rotation == pytest.approx(0.0, abs=1e-12)
    # circle point to the right: the person lies on their side, turned by 90 degrees
    r = region_from_keypoints(np.array([100.0, 200.0]), np.array([180.0, 200.0]))
    assert r.rotation == pytest.approx(math.pi / 2)


def test_crop_and_back_projection_agree():
    """A bright dot lands in the crop where crop_points_to_frame says the crop sees it."""
    frame = np.zeros((400, 600, 3), np.uint8)
    frame[148:153, 398:403] = 255  # dot centred at (400, 150)
    region = Region(cx=350.0, cy=180.0, size=160.0, rotation=0.6)
    patch = crop(frame, region, 256, replicate=False)
    ys, xs = np.nonzero(patch[..., 0] > 128)
    centre_norm = np.array([[xs.mean() + 0.5, ys.mean() + 0.5]]) / 256
    np.testing.assert_allclose(crop_points_to_frame(centre_norm, region)[0], [400, 150], atol=0.3)


def test_world_rotation_is_a_rotation_about_the_camera_axis():
    pts = np.array([[1.0, 0.0, 0.3], [0.0, 2.0, -0.1]])
    out = rotate_xy(pts, math.pi / 2)
    np.testing.assert_allclose(out, [[0.0, 1.0, 0.3], [-2.0, 0.0, -0.1]], atol=1e-12)


def test_tiles_cover_the_frame_with_overlap():
    width, height = 363, 640
    tiles = tile_windows(width, height)
    side = tiles[0].side
    assert side == pytest.approx(round(0.6 * width))
    covered = np.zeros((height, width), bool)
    for t in tiles:
        covered[int(t.y0):int(t.y0 + t.side), int(t.x0):int(t.x0 + t.side)] = True
    assert covered.all()
    xs = sorted({t.x0 for t in tiles})
    assert xs[1] - xs[0] < side  # neighbours overlap
    windows = detection_windows(width, height)
    assert windows[0] == Window.letterboxed(width, height) and len(windows) == len(tiles) + 1
    assert detection_windows(width, height, tiles=False) == windows[:1]


def test_heatmap_refinement_moves_points_to_the_local_peak():
    from clinic_app.pose.blazepose.landmarks import refine_from_heatmap

    heat = np.full((64, 64, 3), -20.0)
    heat[30, 40, 0] = 20.0  # one sharp peak at column 40, row 30 for joint 0
    heat[10:13, 10:13, 1] = 0.0  # joint 1: peak only 0.5 ... still refined
    heat[50, 50, 2] = -1.0  # joint 2: peak below 0.5 -> unchanged
    points = np.array([[41.2 / 64, 31.7 / 64], [11.5 / 64, 11.5 / 64], [50.5 / 64, 50.5 / 64]])
    out = refine_from_heatmap(points, heat)
    np.testing.assert_allclose(out[0], [40 / 64, 30 / 64], atol=1e-6)
    np.testing.assert_allclose(out[1], [11 / 64, 11 / 64], atol=1e-6)
    np.testing.assert_allclose(out[2], points[2])
    off = np.array([[1.5, 0.5], [0.5, 0.5], [0.5, 0.5]])  # joint 0 off the heatmap
    assert refine_from_heatmap(off, heat)[0].tolist() == [1.5, 0.5]


@pytest.mark.parametrize("window", [Window(-420.0, 0.0, 1920.0), Window(130.0, 250.0, 648.0),
                                    Window(-37.0, 1500.0, 700.0)])
def test_detector_input_maps_frame_pixels_exactly(window):
    """A bright square lands in the 224 px input where the decoding will put it back."""
    from clinic_app.pose.blazepose.detector import INPUT_SIZE, PoseDetector

    frame = np.zeros((1920, 1080, 3), np.uint8)
    cx, cy = window.x0 + 0.37 * window.side, window.y0 + 0.61 * window.side
    cx, cy = min(max(cx, 60), 1020), min(max(cy, 60), 1860)
    frame[int(cy) - 40:int(cy) + 40, int(cx) - 40:int(cx) + 40] = 255
    small = PoseDetector._downscale(frame, window).astype(float)[..., 0]
    ys, xs = np.nonzero(small > 0)
    w = small[ys, xs]
    u, v = (xs * w).sum() / w.sum(), (ys * w).sum() / w.sum()
    step = window.side / INPUT_SIZE
    # decoding: input pixel u's centre is frame x0 + (u + 0.5) * step - 0.5 (OpenCV centres);
    # the square's centre is at index int(cx) - 0.5
    assert window.x0 + (u + 0.5) * step - 0.5 == pytest.approx(int(cx) - 0.5, abs=0.15 * step)
    assert window.y0 + (v + 0.5) * step - 0.5 == pytest.approx(int(cy) - 0.5, abs=0.15 * step)


def test_an_enlarged_region_keeps_clear_of_the_other_people() -> None:
    """A lost person's larger region grows up to the factor, but never over a neighbour's
    centre (MMASD as: it slid onto the child beside the adult)."""
    from clinic_app.pose.blazepose.roi import Region, enlarged_clear_of

    lost = Region(100.0, 100.0, 100.0, 0.0)
    alone = enlarged_clear_of(lost, 1.4, [Region(300.0, 100.0, 80.0, 0.0)])
    assert alone is not None and alone.size == pytest.approx(140.0)
    near = enlarged_clear_of(lost, 1.4, [Region(165.0, 120.0, 80.0, 0.0)])
    assert near is not None and near.size == pytest.approx(130.0)  # its edge at x = 165
    assert enlarged_clear_of(lost, 1.4, [Region(150.0, 100.0, 80.0, 0.0)]) is None
    # turned by 45 degrees, the square's corner points at the neighbour: it reaches them sooner
    turned = Region(100.0, 100.0, 100.0, math.pi / 4)
    assert enlarged_clear_of(turned, 1.4, [Region(165.0, 100.0, 80.0, 0.0)]) is None


def test_a_lost_person_is_looked_for_in_turn_in_their_region_a_larger_one_and_beside_it() -> None:
    from clinic_app.pose.blazepose.finding import LOST_SHIFT, lost_variant
    from clinic_app.pose.blazepose.roi import Region

    last = Region(100.0, 80.0, 100.0, 0.0)
    neighbour = Region(165.0, 80.0, 80.0, 0.0)
    tried = [lost_variant(last, f, [neighbour]) for f in range(8)]
    assert tried[0] == last and tried[4] == last
    assert tried[1].size == pytest.approx(130.0)  # larger, up to the neighbour's centre
    assert {round(r.cx - last.cx, 6) for r in tried[2:4]} == {100 * LOST_SHIFT, -100 * LOST_SHIFT}
    assert all(r.cy == last.cy for r in tried)
