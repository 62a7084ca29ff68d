"""The CRMH backend as a PoseEstimator: frame in, one PersonFrame per person (SMPL joints in the
`crmh` convention, the box-relative camera that eq. 1-2 place).

The network and the SMPL model are loaded once, when the estimator is made, so a missing or
wrong file stops processing before a run is created, with the list of what to put where.
`random_weights=True` runs the architecture with seeded random weights and no checkpoint (the
values mean nothing: for tests and for measuring the architecture's cost); the SMPL model is
needed all the same. `model_files` names files chosen by hand (Settings' model files: name ->
path and the sha256 it had when chosen); the others are read from the model folder. CRMH looks at every frame afresh: there is no state between frames.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.skeleton import PersonFrame
from clinic_app.pose.crmh import CONVENTION
from clinic_app.pose.crmh import files as crmh_files
from clinic_app.pose.crmh.processing import INPUT_SIZE, people, prepare, stack

VERSION = "crmh-r50-fpn"


def _checkpoint_digest(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        while block := fh.read(1 << 22):
            digest.update(block)
    return digest.hexdigest()[:16]


def resolve_device(device: str) -> str:
    """"cpu", "cuda" (refused where torch sees no CUDA device) or "auto" (CUDA if there)."""
    import torch

    if device == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    if device.startswith("cuda") and not torch.cuda.is_available():
        raise InvalidInput("The CRMH backend was asked to run on the GPU (cuda), but this "
                           "computer's torch sees no CUDA device; choose device cpu.")
    if device != "cpu" and not device.startswith("cuda"):
        raise InvalidInput("Unknown device {device!r} for the CRMH backend; choose cpu, cuda "
                           "or auto.", device=device)
    return device


class CRMHEstimator:
    """CRMH (Jiang et al. 2020) on the frames of a video; see the module docstring."""

    name = "crmh"
    convention = CONVENTION

    def __init__(self, models_dir: str | Path | None = None, *, max_people: int = 10,
                 device: str = "cpu", score_threshold: float = 0.5,
                 input_size: tuple[int, int] | list[int] = INPUT_SIZE,
                 random_weights: bool = False, seed: int = 0, threads: int | None = None,
                 proposals: int = 1000, model_files: dict[str, Any] | None = None) -> None:
        import torch

        from clinic_app.pose.crmh.network import CRMHNetwork, load_checkpoint
        from clinic_app.pose.models import models_dir as default_models_dir

        folder = Path(models_dir) if models_dir else default_models_dir()
        if not 1 <= int(max_people) <= 100:
            raise InvalidInput("The number of people to follow must be 1 to 100.")
        if not 0.0 <= float(score_threshold) <= 1.0:
            raise InvalidInput("The CRMH detection threshold must be between 0 and 1.")
        if not 1 <= int(proposals) <= 5000:
            raise InvalidInput("The number of CRMH region proposals must be 1 to 5000.")
        self.proposals = int(proposals)
        size = (int(input_size[0]), int(input_size[1]))
        if min(size) < 64:
            raise InvalidInput("The CRMH input size must be at least 64 px on each side.")
        chosen = crmh_files.parse_chosen(model_files)
        crmh_files.require_crmh_files(folder, need_checkpoint=not random_weights, chosen=chosen)
        self.device = resolve_device(device)
        if threads:
            torch.set_num_threads(int(threads))
        self.max_people, self.score_threshold, self.input_size = int(max_people), float(
            score_threshold), size
        torch.manual_seed(int(seed))
        net = CRMHNetwork(crmh_files.load_body_model(folder, chosen))
        if random_weights:
            weights = f"random(seed={int(seed)})"
        else:
            checkpoint = crmh_files.file_path(folder, crmh_files.CHECKPOINT, chosen)
            load_checkpoint(net, checkpoint)
            weights = _checkpoint_digest(checkpoint)
        self.network = net.to(self.device).eval()
        self.version = f"{VERSION}/{weights}"
        self.parameters: dict[str, Any] = {
            "input_size": list(size), "score_threshold": self.score_threshold,
            "device": self.device, "weights": weights, "proposals": self.proposals,
        }
        self.timings: dict[str, float] = {"detect": 0.0, "landmarks": 0.0}
        #: the SMPL vertices (K, 6890, 3) m of the people the last estimate() returned, in order
        self.last_vertices: np.ndarray = np.zeros((0, 6890, 3), dtype=np.float32)
        self.faces: np.ndarray = self.network.body.faces.cpu().numpy()

    def estimate(self, frame_bgr: np.ndarray, frame_index: int) -> list[PersonFrame]:
        return self.estimate_many([frame_bgr])[0]

    def estimate_many(self, frames_bgr: list[np.ndarray]) -> list[list[PersonFrame]]:
        """Several frames in one batch (where it pays: a GPU); one list of people per frame."""
        import torch

        inputs = [prepare(f, self.input_size) for f in frames_bgr]
        batch = torch.from_numpy(stack(inputs)).to(self.device)
        found = self.network.detect(batch, [f.resized_hw for f in inputs], self.score_threshold,
                                    self.max_people, self.timings, self.proposals)
        out = []
        for det, inp in zip(found, inputs, strict=True):
            found_people = people(det.boxes.cpu().numpy(), det.scores.cpu().numpy(),
                                  det.camera.cpu().numpy(), det.joints.cpu().numpy(), inp.scale)
            params = torch.cat([det.rotmats.reshape(len(found_people), -1),
                                det.betas.reshape(len(found_people), -1)], dim=1)
            for person, row in zip(found_people, params.cpu().numpy(), strict=True):
                person.body_params = row.astype(np.float32)
            out.append(found_people)
            self.last_vertices = det.vertices.cpu().numpy()
        return out

    def reset(self) -> None:
        self.last_vertices = np.zeros((0, 6890, 3), dtype=np.float32)

    def close(self) -> None:
        self.network = None  # type: ignore[assignment]

    def get_state(self) -> dict[str, Any]:
        return {}

    def set_state(self, state: dict[str, Any]) -> None:
        return None

