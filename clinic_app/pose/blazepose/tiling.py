"""Windows the detector sees: the letterboxed full frame plus overlapping square tiles.

The detector works at 224 x 224, so on a whole 1080 x 1920 frame a person 480 px tall shrinks to
56 px and is no longer found (a child far from the camera, a bystander at the back of the room).
Square tiles whose side is a fraction of the frame's short side magnify everyone by 1 /
fraction relative to the short side; they overlap so that a person cut by one tile's edge is
whole in its neighbour. Detections from all windows are merged by weighted NMS in frame pixels.
"""

from __future__ import annotations

import math

import numpy as np

from clinic_app.pose.blazepose.detector import Window

#: tile side as a fraction of the frame's short side, and the overlap between neighbours
TILE_FRACTION = 0.6
TILE_OVERLAP = 0.25


def _starts(length: int, side: int, step: float) -> list[int]:
    if length <= side:
        return [(length - side) // 2]
    count = math.ceil((length - side) / step) + 1
    return [int(round(v)) for v in np.linspace(0, length - side, count)]


def tile_windows(
    width: int, height: int, fraction: float = TILE_FRACTION, overlap: float = TILE_OVERLAP
) -> list[Window]:
    """Overlapping square tiles covering a width x height frame, row by row."""
    if not 0.0 < fraction <= 1.0:
        raise ValueError("tile fraction must be in (0, 1]")
    if not 0.0 <= overlap < 1.0:
        raise ValueError("tile overlap must be in [0, 1)")
    side = max(16, int(round(min(width, height) * fraction)))
    step = side * (1.0 - overlap)
    return [
        Window(float(x), float(y), float(side))
        for y in _starts(height, side, step)
        for x in _starts(width, side, step)
    ]


def detection_windows(width: int, height: int, *, tiles: bool = True,
                      fraction: float = TILE_FRACTION, overlap: float = TILE_OVERLAP) -> list[Window]:
    """The full frame first, then (if tiles) the tiles."""
    windows = [Window.letterboxed(width, height)]
    if tiles:
        windows += tile_windows(width, height, fraction, overlap)
    return windows
