"""The BlazePose full landmark model on one rotated region: 33 joints in the frame and in metres.

pose_landmark_full.tflite sees a 256 x 256 RGB crop in [0, 1] (the region turned upright) and
returns 39 landmarks x (x, y, z, visibility logit, presence logit) in crop pixels (0-32 the body,
33 hip centre and 34 body-circle point for the next region, 35-38 unused here), a pose flag
(probability that a person is in the crop), a segmentation mask, a 64 x 64 x 39 heatmap and
39 x 3 world landmarks in metres, hip-centred, in the upright crop's axes. Constants follow
mediapipe 0.10.14's pose_landmark_by_roi graph (sigmoid on visibility and presence; heatmap
refinement with a 7 x 7 kernel where its peak is at least 0.5; world landmarks turned back by
the region's rotation).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from clinic_app.pose.blazepose.roi import (
    Region,
    crop,
    crop_points_to_frame,
    crop_to_frame_matrix,
    region_from_keypoints,
    rotate_xy,
)

INPUT_SIZE = 256
NUM_LANDMARKS = 39
NUM_BODY = 33
HEATMAP_KERNEL = 7
HEATMAP_MIN_CONFIDENCE = 0.5


def _sigmoid(x: np.ndarray) -> np.ndarray:
    return 1.0 / (1.0 + np.exp(-np.clip(x, -80.0, 80.0)))


def segmentation_to_frame(
    logits: np.ndarray, region: Region, width: int, height: int
) -> np.ndarray:
    """(height, width) float32 0..1: the crop's segmentation logits laid back onto the frame."""
    import cv2

    prob = _sigmoid(logits.astype(np.float32)).astype(np.float32)
    matrix = crop_to_frame_matrix(region, logits.shape[0])
    return cv2.warpAffine(prob, matrix, (width, height), flags=cv2.INTER_LINEAR,
                          borderMode=cv2.BORDER_CONSTANT, borderValue=0.0)


@dataclass
class LandmarkResult:
    """One person's landmarks from one region."""

    keypoints_2d: np.ndarray  # (33, 2) frame px
    visibility: np.ndarray  # (33,) 0..1: the joint is in view, not hidden
    presence: np.ndarray  # (33,) 0..1: the joint is inside the crop
    world: np.ndarray  # (33, 3) metres, hip-centred, camera axes (x right, y down, z forward)
    pose_score: float  # the pose flag, 0..1
    next_region: Region  # where to look in the next frame (from landmarks 33, 34)
    segmentation: np.ndarray | None = None  # (256, 256) logits in the crop, when asked for


def refine_from_heatmap(points_norm: np.ndarray, heatmap_logits: np.ndarray) -> np.ndarray:
    """(J, 2) crop-normalised points moved to the heatmap's local centre of mass (mediapipe rule).

    heatmap_logits: (64, 64, >=J). For joint j the 7 x 7 cells around its predicted cell (cut at
    the heatmap border) are weighted by sigmoid(logit); where their peak is below 0.5, or the
    point lies off the heatmap, the point stays put. Positions are cell index / 64, as mediapipe
    writes them.
    """
    size_h, size_w = heatmap_logits.shape[:2]
    n = points_norm.shape[0]
    half = (HEATMAP_KERNEL - 1) // 2
    cols = np.floor(points_norm[:, 0] * size_w).astype(np.int64)
    rows = np.floor(points_norm[:, 1] * size_h).astype(np.int64)
    inside = (cols >= 0) & (cols < size_w) & (rows >= 0) & (rows < size_h)
    offsets = np.arange(-half, half + 1)
    rr = rows[:, None] + offsets  # (J, 7)
    cc = cols[:, None] + offsets
    valid = ((rr >= 0) & (rr < size_h))[:, :, None] & ((cc >= 0) & (cc < size_w))[:, None, :]
    patch = heatmap_logits[
        np.clip(rr, 0, size_h - 1)[:, :, None],
        np.clip(cc, 0, size_w - 1)[:, None, :],
        np.arange(n)[:, None, None],
    ].astype(np.float64)
    conf = np.where(valid, _sigmoid(patch), 0.0)  # (J, 7, 7)
    total = conf.sum(axis=(1, 2))
    ok = inside & (conf.max(axis=(1, 2)) >= HEATMAP_MIN_CONFIDENCE) & (total > 0)
    safe = np.where(total > 0, total, 1.0)
    col_mean = (conf.sum(axis=1) * cc).sum(axis=1) / safe
    row_mean = (conf.sum(axis=2) * rr).sum(axis=1) / safe
    out = points_norm.copy()
    out[ok, 0] = col_mean[ok] / size_w
    out[ok, 1] = row_mean[ok] / size_h
    return out


class LandmarkModel:
    """Runs pose_landmark_full.tflite on regions of a frame.

    The model is loaded without the outputs that are not read (pruning.py): without
    `segmentation` its 256 x 256 mask head is cut off (about half the model's time), without
    `refine` its heatmap head too. The outputs kept are bit-identical to the full model's. A
    run asking for the mask on a model loaded without it reloads the model with the mask once.
    """

    def __init__(self, model_path: Path, *, num_threads: int = 2, refine: bool = True,
                 segmentation: bool = False) -> None:
        self._model_path = Path(model_path)
        self._num_threads = int(num_threads)
        self.refine = refine
        self._load(segmentation)

    def _load(self, segmentation: bool) -> None:
        from ai_edge_litert.interpreter import Interpreter

        from clinic_app.pose.blazepose.pruning import load_pruned

        drop: list[tuple[int, ...]] = []
        if not segmentation:
            drop.append((INPUT_SIZE, INPUT_SIZE, 1))
        if not self.refine:
            drop.append((64, 64, NUM_LANDMARKS))
        self._interpreter = Interpreter(
            model_content=load_pruned(self._model_path, drop), num_threads=self._num_threads
        )
        self._interpreter.allocate_tensors()
        self._input = self._interpreter.get_input_details()[0]["index"]
        by_shape = {tuple(d["shape"][1:]): d["index"] for d in self._interpreter.get_output_details()}
        self._landmarks_out = by_shape[(NUM_LANDMARKS * 5,)]
        self._flag_out = by_shape[(1,)]
        self._heatmap_out = by_shape.get((64, 64, NUM_LANDMARKS))
        self._segmentation_out = by_shape.get((INPUT_SIZE, INPUT_SIZE, 1))
        self._world_out = by_shape[(NUM_LANDMARKS * 3,)]

    @property
    def outputs(self) -> set[str]:
        """Which optional outputs the loaded model computes ("heatmap", "segmentation")."""
        return {name for name, index in (("heatmap", self._heatmap_out),
                                         ("segmentation", self._segmentation_out))
                if index is not None}

    def run(
        self, frame_bgr: np.ndarray, region: Region, *, with_segmentation: bool = False
    ) -> LandmarkResult:
        import cv2

        if with_segmentation and self._segmentation_out is None:
            self._load(segmentation=True)
        if self.refine and self._heatmap_out is None:
            self._load(segmentation=self._segmentation_out is not None)
        patch = crop(frame_bgr, region, INPUT_SIZE, replicate=True)
        rgb = cv2.cvtColor(patch, cv2.COLOR_BGR2RGB).astype(np.float32) * np.float32(1.0 / 255.0)
        self._interpreter.set_tensor(self._input, rgb[None])
        self._interpreter.invoke()
        raw = self._interpreter.get_tensor(self._landmarks_out)[0].reshape(NUM_LANDMARKS, 5)
        flag = float(self._interpreter.get_tensor(self._flag_out)[0, 0])
        world = self._interpreter.get_tensor(self._world_out)[0].reshape(NUM_LANDMARKS, 3)
        points = raw[:, :2].astype(np.float64) / INPUT_SIZE
        if self.refine:
            assert self._heatmap_out is not None
            heatmap = self._interpreter.get_tensor(self._heatmap_out)[0]
            points[:NUM_BODY] = refine_from_heatmap(points[:NUM_BODY], heatmap)
        in_frame = crop_points_to_frame(points, region)
        next_region = region_from_keypoints(in_frame[33], in_frame[34])
        return LandmarkResult(
            keypoints_2d=in_frame[:NUM_BODY],
            visibility=_sigmoid(raw[:NUM_BODY, 3].astype(np.float64)),
            presence=_sigmoid(raw[:NUM_BODY, 4].astype(np.float64)),
            world=rotate_xy(world[:NUM_BODY].astype(np.float64), region.rotation),
            pose_score=flag,
            next_region=next_region,
            segmentation=(
                self._interpreter.get_tensor(self._segmentation_out)[0, :, :, 0].copy()
                if with_segmentation and self._segmentation_out is not None
                else None
            ),
        )

    def close(self) -> None:
        self._interpreter = None  # type: ignore[assignment]
