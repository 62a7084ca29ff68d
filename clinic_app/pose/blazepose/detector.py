"""The BlazePose person detector: any square window of a frame -> every person in it.

pose_detection.tflite sees 224 x 224 RGB in [-1, 1] and predicts, per anchor, a box around the
head (the detector is face-anchored; it is used only to merge duplicates) and four
keypoints (0 hip centre, 1 a point on the circle around the whole body, 2 shoulder centre,
3 a point on the circle around the upper body) plus a score logit. Constants follow
mediapipe 0.10.14's pose_detection_cpu graph (TensorsToDetectionsCalculator: x/y/w/h scale 224,
reverse output order, sigmoid score clipped at +-100, min score 0.5; NonMaxSuppression:
weighted, IoU 0.3). Unlike mediapipe's pose graph we keep every detection, not only the first.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from clinic_app.pose.blazepose.anchors import INPUT_SIZE, ssd_anchor_centres
from clinic_app.pose.blazepose.roi import box_iou

SCORE_CLIP = 100.0
MIN_SCORE = 0.5
NMS_IOU = 0.3


@dataclass(frozen=True)
class Window:
    """A square part of the frame (px) that the detector sees at 224 x 224; may overhang."""

    x0: float
    y0: float
    side: float

    @classmethod
    def letterboxed(cls, width: int, height: int) -> Window:
        """The whole frame padded to a square around its centre (keep_aspect_ratio)."""
        side = max(width, height)
        return cls(float((width - side) // 2), float((height - side) // 2), float(side))


@dataclass
class Detection:
    """One person found by the detector, in frame pixels."""

    box_xyxy: np.ndarray  # (4,) the box around the head
    keypoints: np.ndarray  # (4, 2)
    score: float


class PoseDetector:
    """Runs pose_detection.tflite on windows of a frame and decodes every detection."""

    def __init__(self, model_path: Path, *, num_threads: int = 2, min_score: float = MIN_SCORE,
                 nms_iou: float = NMS_IOU) -> None:
        from ai_edge_litert.interpreter import Interpreter

        self._interpreter = Interpreter(model_path=str(model_path), num_threads=num_threads)
        self._interpreter.allocate_tensors()
        self._input = self._interpreter.get_input_details()[0]["index"]
        outputs = {tuple(d["shape"][-1:]): d["index"] for d in self._interpreter.get_output_details()}
        self._boxes_out = outputs[(12,)]
        self._scores_out = outputs[(1,)]
        self.anchors = ssd_anchor_centres()
        self.min_score = float(min_score)
        self.nms_iou = float(nms_iou)

    def _window_image(self, frame_bgr: np.ndarray, window: Window) -> np.ndarray:
        """The window as the detector's (1, 224, 224, 3) RGB float input in [-1, 1]."""
        import cv2

        k = window.side / INPUT_SIZE
        if k > 1.0:
            small = self._downscale(frame_bgr, window)
        else:
            # input pixel u covers [x0 + u k, x0 + (u + 1) k) of the frame; OpenCV pixel centres
            matrix = np.array([[k, 0.0, window.x0 + 0.5 * k - 0.5],
                               [0.0, k, window.y0 + 0.5 * k - 0.5]])
            small = cv2.warpAffine(
                frame_bgr, matrix, (INPUT_SIZE, INPUT_SIZE),
                flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                borderMode=cv2.BORDER_CONSTANT, borderValue=(0, 0, 0),
            )
        rgb = cv2.cvtColor(small, cv2.COLOR_BGR2RGB)
        return (rgb.astype(np.float32) * np.float32(2.0 / 255.0) - np.float32(1.0))[None]

    @staticmethod
    def _downscale(frame_bgr: np.ndarray, window: Window) -> np.ndarray:
        """Area-averaged shrink of the window (warpAffine has no area filter).

        The part of the window inside the frame is shrunk first (INTER_AREA, cheap), then laid
        into the 224 x 224 input by an exact affine map, so padding never costs a frame-sized
        copy and the decoded coordinates stay exact (window.x0 + u * side / 224).
        """
        import cv2

        h, w = frame_bgr.shape[:2]
        k = INPUT_SIZE / window.side
        px0, py0 = max(0, int(np.floor(window.x0))), max(0, int(np.floor(window.y0)))
        px1 = min(w, int(np.ceil(window.x0 + window.side)))
        py1 = min(h, int(np.ceil(window.y0 + window.side)))
        part = frame_bgr[py0:py1, px0:px1]
        new_w = max(1, int(round((px1 - px0) * k)))
        new_h = max(1, int(round((py1 - py0) * k)))
        small = cv2.resize(part, (new_w, new_h), interpolation=cv2.INTER_AREA)
        sx, sy = new_w / (px1 - px0), new_h / (py1 - py0)
        step = window.side / INPUT_SIZE
        # input pixel (u, v) -> small pixel; pixel centres: (u + 0.5) * step - 0.5 in the frame
        matrix = np.array(
            [
                [step * sx, 0.0, (window.x0 - px0 + 0.5 * step) * sx - 0.5],
                [0.0, step * sy, (window.y0 - py0 + 0.5 * step) * sy - 0.5],
            ]
        )
        return cv2.warpAffine(
            small, matrix, (INPUT_SIZE, INPUT_SIZE),
            flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
            borderMode=cv2.BORDER_CONSTANT, borderValue=(0, 0, 0),
        )

    def raw_detections(self, frame_bgr: np.ndarray, window: Window) -> tuple[np.ndarray, np.ndarray]:
        """Scores (K,) and decoded boxes+keypoints (K, 12) in frame px above min_score."""
        self._interpreter.set_tensor(self._input, self._window_image(frame_bgr, window))
        self._interpreter.invoke()
        raw = self._interpreter.get_tensor(self._boxes_out)[0]
        logits = self._interpreter.get_tensor(self._scores_out)[0, :, 0]
        scores = 1.0 / (1.0 + np.exp(-np.clip(logits.astype(np.float64), -SCORE_CLIP, SCORE_CLIP)))
        keep = np.flatnonzero(scores >= self.min_score)
        if keep.size == 0:
            return np.zeros(0, np.float64), np.zeros((0, 12), np.float64)
        raw = raw[keep].astype(np.float64) / INPUT_SIZE
        anchors = self.anchors[keep].astype(np.float64)
        cx = raw[:, 0] + anchors[:, 0]
        cy = raw[:, 1] + anchors[:, 1]
        w, h = raw[:, 2], raw[:, 3]
        kps = raw[:, 4:12].reshape(-1, 4, 2) + anchors[:, None, :]
        norm = np.concatenate(
            [np.stack([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2], axis=1), kps.reshape(-1, 8)],
            axis=1,
        )
        # normalised 0..1 spans the window's edges; frame px use OpenCV's pixel centres
        offset = np.tile([window.x0, window.y0], 6) - 0.5
        return scores[keep].astype(np.float64), norm * window.side + offset

    def detect(self, frame_bgr: np.ndarray, windows: Sequence[Window]) -> list[Detection]:
        """Every person in the union of the windows, merged by weighted NMS in frame px."""
        return self.merge([self.raw_detections(frame_bgr, window) for window in windows])

    def merge(self, raws: Sequence[tuple[np.ndarray, np.ndarray]]) -> list[Detection]:
        """The windows' raw_detections, in window order, merged by weighted NMS."""
        return weighted_nms(np.concatenate([s for s, _ in raws]),
                            np.concatenate([c for _, c in raws]), self.nms_iou)

    def close(self) -> None:
        self._interpreter = None  # type: ignore[assignment]


def weighted_nms(scores: np.ndarray, coords: np.ndarray, iou_threshold: float) -> list[Detection]:
    """mediapipe's WEIGHTED non-maximum suppression on (K,) scores and (K, 12) box+keypoints.

    The best remaining detection gathers every other one overlapping its box by more than
    iou_threshold; the merged box and keypoints are their score-weighted mean, the score the best.
    """
    order = np.argsort(-scores, kind="stable")
    remaining = order
    boxes = coords[:, :4]
    out: list[Detection] = []
    while remaining.size:
        best = remaining[0]
        iou = box_iou(boxes[best][None], boxes[remaining])[0]
        group = remaining[iou > iou_threshold]
        group = group if group.size else remaining[:1]
        if best not in group:
            group = np.concatenate([[best], group])
        weights = scores[group]
        merged = (coords[group] * weights[:, None]).sum(axis=0) / weights.sum()
        out.append(Detection(merged[:4].copy(), merged[4:].reshape(4, 2).copy(), float(scores[best])))
        remaining = remaining[~np.isin(remaining, group)]
    return out
