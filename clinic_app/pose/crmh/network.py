"""CRMH's whole network (an "SMPLRCNN": Faster R-CNN R-50-FPN with an SMPL head) and the strict
load of the authors' checkpoint.

Top-level modules under the configuration's names: `backbone`, `neck`, `rpn_head`, `bbox_head`,
`smpl_head` (the RoI extractors hold no weights). Inference as CRMH's test configuration: RPN
proposals, box head, person boxes above score 0.05 kept by NMS at IoU 0.5 (at most 100), then
the application's detection threshold (0.5, as the authors' demo), then the SMPL head on each
kept box (14x14 RoIAlign) and the SMPL body.

The published checkpoint is an mmcv runner dictionary (`state_dict`, `meta`, `optimizer`). Its
state dict also holds the SMPL model's arrays (`smpl_head.smpl.*`, and `smpl_head.loss.*` from
the training loss): the SMPL licence binds them, so they are checked to be only that and then
ignored; the body comes from the user's SMPL file. Every other key must match the network's
one for one, name and shape, or the load is refused naming the differences.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import torch
from torch import nn

from clinic_app.domain.errors import InvalidInput
from clinic_app.pose.crmh.backbone import FPN, PYRAMID_STRIDES, ResNet50
from clinic_app.pose.crmh.heads import (
    BOX_ROI_SIZE,
    BOX_STDS,
    SMPL_ROI_SIZE,
    SharedFCBBoxHead,
    SMPLHead,
)
from clinic_app.pose.crmh.ops import multilevel_roi_align, nms
from clinic_app.pose.crmh.rpn import RPN_POST_NMS, RPNHead, decode_boxes
from clinic_app.pose.crmh.smpl import SMPLBody
from clinic_app.pose.crmh.smpl_files import SMPLModelData

ROI_STRIDES = PYRAMID_STRIDES[:4]
RCNN_SCORE_THRESHOLD = 0.05
RCNN_NMS_IOU = 0.5
RCNN_MAX_PER_IMAGE = 100
#: Prefixes of checkpoint keys that hold SMPL's own arrays, not learnt weights.
SMPL_DATA_PREFIXES = ("smpl_head.smpl.", "smpl_head.loss.")


@dataclass
class Detections:
    """One image's people, in network-input px: boxes (K, 4) xyxy, scores (K,), the SMPL
    parameters (rotmats (K, 24, 3, 3), betas (K, 10), camera (K, 3) as (s, tx, ty) relative to
    the box), and the body: vertices (K, 6890, 3), joints (K, 35, 3) metres, SMPL frame."""

    boxes: torch.Tensor
    scores: torch.Tensor
    rotmats: torch.Tensor
    betas: torch.Tensor
    camera: torch.Tensor
    vertices: torch.Tensor
    joints: torch.Tensor


class CRMHNetwork(nn.Module):
    def __init__(self, smpl: SMPLModelData) -> None:
        super().__init__()
        self.backbone = ResNet50()
        self.neck = FPN()
        self.rpn_head = RPNHead()
        self.bbox_head = SharedFCBBoxHead()
        self.smpl_head = SMPLHead(smpl.mean_pose, smpl.mean_shape)
        self.body = SMPLBody(smpl)  # buffers only, none persistent: not in state_dict()
        self.eval()

    @torch.inference_mode()
    def detect(self, images: torch.Tensor, image_hw: list[tuple[int, int]],
               score_threshold: float = 0.5, max_people: int = RCNN_MAX_PER_IMAGE,
               timings: dict[str, float] | None = None,
               proposals: int = RPN_POST_NMS) -> list[Detections]:
        """images (N, 3, H, W) normalised and padded; image_hw: each image's size before padding.

        At most max_people bodies per image, the best-scoring; proposals: RPN proposals per
        image (CRMH's 1000 by default). timings (if given) gains the
        wall-clock seconds of "detect" (backbone to boxes) and "landmarks" (SMPL head, body).
        """
        t0 = time.perf_counter()
        feats = self.neck(self.backbone(images))
        rpn_outs = self.rpn_head(feats)
        found = []
        for i, hw in enumerate(image_hw):
            boxes, scores = self._boxes(feats, i, self.rpn_head.proposals(rpn_outs, i, hw,
                                                                        proposals), hw)
            keep = torch.nonzero(scores >= score_threshold).flatten()[:max_people]
            found.append((boxes[keep], scores[keep]))
        t1 = time.perf_counter()
        results = [self._bodies(feats, i, b, s) for i, (b, s) in enumerate(found)]
        if timings is not None:
            timings["detect"] = timings.get("detect", 0.0) + t1 - t0
            timings["landmarks"] = timings.get("landmarks", 0.0) + time.perf_counter() - t1
        return results

    def _rois(self, image: int, boxes: torch.Tensor) -> torch.Tensor:
        return torch.cat([boxes.new_full((boxes.shape[0], 1), float(image)), boxes], dim=1)

    def _boxes(self, feats: list[torch.Tensor], image: int, proposals: torch.Tensor,
               hw: tuple[int, int]) -> tuple[torch.Tensor, torch.Tensor]:
        """Person boxes and scores after the box head and NMS, best first."""
        roi_feats = multilevel_roi_align(feats[:4], self._rois(image, proposals), BOX_ROI_SIZE,
                                         ROI_STRIDES)
        probs, deltas = self.bbox_head(roi_feats)
        score = probs[:, 1]
        boxes = decode_boxes(proposals, deltas[:, 4:8], BOX_STDS, hw)
        ok = score > RCNN_SCORE_THRESHOLD
        boxes, score = boxes[ok], score[ok]
        keep = nms(boxes, score, RCNN_NMS_IOU)[:RCNN_MAX_PER_IMAGE]
        return boxes[keep], score[keep]

    def _bodies(self, feats: list[torch.Tensor], image: int, boxes: torch.Tensor,
                scores: torch.Tensor) -> Detections:
        roi_feats = multilevel_roi_align(feats[:4], self._rois(image, boxes), SMPL_ROI_SIZE,
                                         ROI_STRIDES)
        smpl = self.smpl_head(roi_feats)
        body = self.body(smpl["betas"], smpl["rotmats"])
        return Detections(boxes, scores, smpl["rotmats"], smpl["betas"], smpl["camera"],
                          body["vertices"], body["crmh_joints"])


def published_state_dict(raw: object, source: str) -> dict[str, torch.Tensor]:
    """The network's weights out of an mmcv checkpoint dictionary (or a bare state dict)."""
    state = raw.get("state_dict", raw) if isinstance(raw, dict) else None
    if not isinstance(state, dict) or not all(isinstance(v, torch.Tensor) for v in state.values()):
        raise InvalidInput("{source} is not a CRMH checkpoint: it holds no state_dict of "
                           "tensors. Use the checkpoint the CRMH authors publish.",
                           source=source)
    return {k.removeprefix("module."): v for k, v in state.items()}


def load_checkpoint(network: CRMHNetwork, path: str | Path) -> dict[str, object]:
    """Load the authors' weights strictly; returns the checkpoint's `meta` (or {}).

    torch.load runs with weights_only=True: a checkpoint can hold tensors and plain values,
    never code.
    """
    path = Path(path)
    try:
        raw = torch.load(path, map_location="cpu", weights_only=True)
    except FileNotFoundError:
        raise InvalidInput("The CRMH checkpoint {path} does not exist.", path=path) from None
    except Exception as exc:  # a damaged file, or one that needs code to unpickle
        raise InvalidInput("{path} cannot be read as a CRMH checkpoint (a torch file of "
                           "tensors); use the checkpoint the CRMH authors publish.",
                           path=path,
                           details=f"{type(exc).__name__}: {exc}") from exc
    load_state(network, published_state_dict(raw, str(path)), str(path))
    meta = raw.get("meta") if isinstance(raw, dict) else None
    return meta if isinstance(meta, dict) else {}


def load_state(network: CRMHNetwork, state: dict[str, torch.Tensor], source: str) -> None:
    """Published-layout weights into the network: SMPL's arrays dropped, the rest one for one."""
    weights = {k: v for k, v in state.items() if not k.startswith(SMPL_DATA_PREFIXES)}
    own = network.state_dict()
    missing = sorted(set(own) - set(weights))
    unexpected = sorted(set(weights) - set(own))
    wrong = sorted(k for k in set(own) & set(weights) if own[k].shape != weights[k].shape)
    if missing or unexpected or wrong:
        parts = []
        for label, keys in (("missing", missing), ("unexpected", unexpected),
                            ("of another shape", wrong)):
            if keys:
                parts.append(f"{len(keys)} {label} (first: {keys[0]})")
        raise InvalidInput("{source} is not the CRMH network's checkpoint: weights {parts}. "
                           "Use the checkpoint the CRMH authors publish.",
                           source=source, parts='; '.join(parts),
                           details="\n".join(missing + unexpected + wrong)[:4000])
    network.load_state_dict(weights, strict=True)
