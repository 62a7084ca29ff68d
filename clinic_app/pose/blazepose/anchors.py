"""SSD anchors of the BlazePose detector, as mediapipe's SsdAnchorsCalculator lays them out.

pose_detection.tflite predicts 2254 boxes, each relative to one anchor: 28x28 cells x 2 at
stride 8, 14x14 x 2 at stride 16 and 7x7 x 6 for the three stride-32 layers merged. With
`fixed_anchor_size` every anchor is 1 x 1 (normalised), so only the centres matter.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

#: pose_detection_cpu graph: SsdAnchorsCalculatorOptions
INPUT_SIZE = 224
STRIDES = (8, 16, 32, 32, 32)
ASPECT_RATIOS = (1.0,)
INTERPOLATED_SCALE_ASPECT_RATIO = 1.0
ANCHOR_OFFSET = 0.5


def ssd_anchor_centres(
    input_size: int = INPUT_SIZE,
    strides: Sequence[int] = STRIDES,
    aspect_ratios: Sequence[float] = ASPECT_RATIOS,
    offset: float = ANCHOR_OFFSET,
) -> np.ndarray:
    """(N, 2) anchor centres (x, y) normalised to the detector input, in the model's order.

    Consecutive layers with the same stride share one feature map; each contributes one anchor
    per aspect ratio plus one interpolated-scale anchor per cell (mediapipe's rule).
    """
    centres: list[np.ndarray] = []
    layer = 0
    while layer < len(strides):
        per_cell = 0
        last = layer
        while last < len(strides) and strides[last] == strides[layer]:
            per_cell += len(aspect_ratios) + (1 if INTERPOLATED_SCALE_ASPECT_RATIO > 0 else 0)
            last += 1
        cells = math.ceil(input_size / strides[layer])
        ys, xs = np.meshgrid(np.arange(cells), np.arange(cells), indexing="ij")
        grid = np.stack([(xs + offset) / cells, (ys + offset) / cells], axis=-1).reshape(-1, 2)
        centres.append(np.repeat(grid, per_cell, axis=0))
        layer = last
    return np.concatenate(centres).astype(np.float32)
