"""Undoing whole-body left/right swaps of a tracked person.

A pose model sometimes returns a person with every left joint labelled right and vice versa
(it takes a person facing the camera for one seen from behind). In single_cam02.mp4 this
happened in 27 of 100 frames, in runs of 1 to 7 frames. A frame-to-frame test (is the flipped
pose closer to the previous one?) makes things worse there: the model passes through
intermediate poses over a frame or two, a missed flip is then copied forward, and 54 frames
ended up wrong.

What works is the body's *orientation* m: the mean over shoulders and hips of
(x_left - x_right) / box size. A person who really turns round passes through a side view,
where |m| is small; a swap jumps from +m to -m with no side view between. So the frames are
cut into chains wherever |m| <= `min_orientation` (or the person is missing for a moment),
and within a chain every frame is given the orientation most of the chain's frames have;
frames against it are relabelled (`tracking.repair_swap`). On single_cam02 this leaves 1
wrong frame of 100 (the probe script compared with the reference projected through cam_02),
and it changes nothing on clips without swaps.

The processing service calls `repair` on each committed chunk; a chain still open at the end
keeps its vote count in the JSON state, so later frames follow the majority of everything the
chain has seen, and a resumed run decides exactly as an uninterrupted one.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.skeleton import PersonFrame
from clinic_app.pose.tracking import flip_permutation, left_right_pairs, repair_swap

_CONF_MIN = 0.3
_TORSO = ("shoulder", "hip")


def _torso_pairs(convention: str, n_joints: int) -> list[tuple[int, int]]:
    """(left, right) indices of the shoulders and hips."""
    try:
        from clinic_app.geometry.conventions import get_convention

        conv = get_convention(convention)
        return [(conv.index(f"left_{j}"), conv.index(f"right_{j}")) for j in _TORSO]
    except (ImportError, KeyError, InvalidInput):
        if n_joints == 33:  # blazepose33
            return [(11, 12), (23, 24)]
        raise InvalidInput(f"The convention {convention} names no shoulders and hips.") from None


def orientation(person: PersonFrame, pairs: list[tuple[int, int]]) -> float:
    """m = mean (x_left - x_right) / box size over confident shoulders and hips; nan if none.

    Positive when the person's left is on the image's right (facing the camera).
    """
    kp = np.asarray(person.keypoints_2d, np.float64)
    conf = np.asarray(person.confidences, np.float64)
    box = np.asarray(person.box_xyxy, np.float64)
    alpha = max(1.0, float(np.max(box[2:] - box[:2])))
    diffs = [kp[a, 0] - kp[b, 0] for a, b in pairs if conf[a] >= _CONF_MIN and conf[b] >= _CONF_MIN]
    return float(np.mean(diffs)) / alpha if diffs else float("nan")


@dataclass
class SwapRepair:
    """Relabels the frames of each track that go against their chain's orientation."""

    convention: str = "blazepose33"
    min_orientation: float = 0.05  # |m| at or below this: a side view, the chain ends
    max_gap_frames: int = 5  # missing longer than this: the chain ends
    chains: dict[int, dict[str, int]] = field(default_factory=dict)  # track -> votes, last
    repaired: int = 0

    def repair(self, frames: list[tuple[int, list[PersonFrame]]]) -> int:
        """Undo swaps in place in consecutive frames [(frame_index, people)]; returns how many."""
        per_track: dict[int, list[tuple[int, PersonFrame]]] = {}
        for index, people in frames:
            for p in people:
                if p.track_id is not None:
                    per_track.setdefault(int(p.track_id), []).append((index, p))
        count = 0
        for tid, seq in sorted(per_track.items()):
            count += self._repair_track(tid, seq)
        self.repaired += count
        return count

    def _repair_track(self, tid: int, seq: list[tuple[int, PersonFrame]]) -> int:
        n = np.asarray(seq[0][1].keypoints_2d).shape[0]
        pairs = _torso_pairs(self.convention, n)
        perm = flip_permutation(left_right_pairs(self.convention, n), n)
        m = np.array([orientation(p, pairs) for _, p in seq])
        clear = np.isfinite(m) & (np.abs(m) > self.min_orientation)
        # Chains: runs of clear frames without a long absence. The first may continue the
        # chain left open by the previous batch.
        open_chain = self.chains.get(tid)
        continues = bool(
            open_chain is not None and clear[0]
            and seq[0][0] - open_chain["last"] - 1 <= self.max_gap_frames
        )
        chains: list[list[int]] = []
        current: list[int] = []
        for k, (index, _) in enumerate(seq):
            if current and (not clear[k] or index - seq[current[-1]][0] - 1 > self.max_gap_frames):
                chains.append(current)
                current = []
            if clear[k]:
                current.append(k)
        if current:
            chains.append(current)
        count = 0
        self.chains.pop(tid, None)
        for c_i, chain in enumerate(chains):
            votes = int(np.sum(np.sign(m[chain])))
            if c_i == 0 and continues and chain[0] == 0 and open_chain is not None:
                votes += int(open_chain["votes"])
            sign = 1.0 if votes >= 0 else -1.0
            for k in chain:
                if np.sign(m[k]) != sign:
                    repair_swap(seq[k][1], perm)
                    count += 1
            if chain[-1] == len(seq) - 1:  # still open at the end of the batch
                self.chains[tid] = {"votes": votes, "last": int(seq[chain[-1]][0])}
        return count

    def get_state(self) -> dict[str, Any]:
        return {"version": 1, "repaired": self.repaired,
                "chains": {str(t): dict(c) for t, c in self.chains.items()}}

    def set_state(self, state: dict[str, Any]) -> None:
        if int(state.get("version", -1)) != 1:
            raise InvalidInput("The saved swap-repair state is from another version; "
                               "process the recording again from the start.")
        self.repaired = int(state["repaired"])
        self.chains = {int(t): {"votes": int(c["votes"]), "last": int(c["last"])}
                       for t, c in state["chains"].items()}
