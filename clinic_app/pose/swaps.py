"""Undoing whole-body left/right swaps of a tracked person.

A pose model sometimes returns a person with every left joint labelled right and vice versa
(it takes a person facing the camera for one seen from behind). In single_cam02.mp4 this
happens in about a third of the frames, in runs of 1 to 17 frames. A frame-to-frame test (is
the flipped pose closer to the previous one?) makes things worse there: the model passes
through intermediate poses over a frame or two, a missed flip is then copied forward, and
more than half the frames ended up wrong.

What works is the body's *orientation* m: the mean over shoulders and hips of
(x_left - x_right) / box size. A person who really turns round passes through a side view,
where |m| is small; a swap jumps from +m to -m with no side view between. So the frames are
cut into chains wherever |m| <= `min_orientation` (or the person is missing for a moment),
and within a chain each frame takes the orientation most frames within `window_s` either
side have; frames against it are relabelled (`tracking.repair_swap`). On single_cam02 this
leaves no swapped frame of 100 (tests/pose/test_swaps.py compares with the reference
projected through cam_02), and it changes nothing on clips without swaps.

The processing service calls `repair` on each chunk with a look-ahead of one window past the
chunk (`until`), and an open chain keeps its last window of votes in the JSON state, so
chunked repair equals repairing the whole series and a resumed run decides as an
uninterrupted one.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.skeleton import PersonFrame
from clinic_app.pose.tracking import mirror_permutation, repair_swap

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
        raise InvalidInput("The convention {convention} names no shoulders and hips.",
                           convention=convention) from None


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
    """Relabels the frames of each track that go against the orientation around them.

    Within a chain, each frame takes the orientation most frames of the chain within
    `window_s` seconds either side have (a swapped run is a short minority; a real turn that
    skipped the side view still switches over at its middle instead of flipping the rest of a
    long chain). The last `window_s` of an open chain are kept for the next batch.
    """

    convention: str = "blazepose33"
    fps: float = 30.0
    min_orientation: float = 0.05  # |m| at or below this: a side view, the chain ends
    max_gap_frames: int = 5  # missing longer than this: the chain ends
    window_s: float = 1.5
    #: track -> the open chain's last frames as [frame, sign of m] (raw, before repair)
    chains: dict[int, list[list[int]]] = field(default_factory=dict)
    repaired: int = 0

    @property
    def window_frames(self) -> int:
        return max(1, int(round(self.window_s * self.fps)))

    def repair(self, frames: list[tuple[int, list[PersonFrame]]], until: int | None = None) -> int:
        """Undo swaps in place in consecutive frames [(frame_index, people)]; returns how many.

        Frames from `until` on are a look-ahead: they vote but are neither repaired nor kept
        for the next batch (they come again, as the next batch's own frames). With a look-ahead
        of at least `window_frames`, batches give exactly what one batch of everything gives.
        """
        per_track: dict[int, list[tuple[int, PersonFrame]]] = {}
        for index, people in frames:
            for p in people:
                if p.track_id is not None:
                    per_track.setdefault(int(p.track_id), []).append((index, p))
        count = 0
        for tid, seq in sorted(per_track.items()):
            if until is not None and seq[0][0] >= until:
                continue  # only in the look-ahead: judged with the next batch
            count += self._repair_track(tid, seq, until)
        if frames:  # chains that can no longer continue are forgotten
            first = frames[0][0]
            self.chains = {t: c for t, c in self.chains.items()
                           if first - c[-1][0] - 1 <= self.max_gap_frames or t in per_track}
        self.repaired += count
        return count

    def _repair_track(self, tid: int, seq: list[tuple[int, PersonFrame]],
                      until: int | None) -> int:
        n = np.asarray(seq[0][1].keypoints_2d).shape[0]
        pairs = _torso_pairs(self.convention, n)
        perm = mirror_permutation(self.convention, n)
        m = np.array([orientation(p, pairs) for _, p in seq])
        clear = np.isfinite(m) & (np.abs(m) > self.min_orientation)
        index = np.array([i for i, _ in seq], np.int64)
        # Chains: runs of clear frames without a long absence, as (frame, sign) lists. The
        # first may continue the chain left open by the previous batch.
        history = self.chains.pop(tid, [])
        chains: list[tuple[list[list[int]], list[int]]] = []  # (carried, positions in seq)
        current: list[int] = []
        carried: list[list[int]] = []
        if history and clear[0] and index[0] - history[-1][0] - 1 <= self.max_gap_frames:
            carried = history
        for k in range(len(seq)):
            if current and (not clear[k] or index[k] - index[current[-1]] - 1 > self.max_gap_frames):
                chains.append((carried, current))
                current, carried = [], []
            if clear[k]:
                current.append(k)
        if current:
            chains.append((carried, current))
        count = 0
        w = self.window_frames
        done = [k for k in range(len(seq)) if until is None or index[k] < until]
        last_committed = done[-1] if done else -1
        for carried, chain in chains:
            frames_c = np.array([f for f, _ in carried] + [int(index[k]) for k in chain], np.int64)
            signs_c = np.array([s for _, s in carried] + [int(np.sign(m[k])) for k in chain],
                               np.int64)
            csum = np.concatenate([[0], np.cumsum(signs_c)])
            lo = np.searchsorted(frames_c, frames_c - w, side="left")
            hi = np.searchsorted(frames_c, frames_c + w, side="right")
            votes = csum[hi] - csum[lo]
            committed = [j for j, k in enumerate(chain, start=len(carried))
                         if until is None or index[k] < until]
            for j in committed:
                k = chain[j - len(carried)]
                sign = 1 if votes[j] >= 0 else -1
                if signs_c[j] != sign:
                    repair_swap(seq[k][1], perm)
                    count += 1
            if committed and chain[committed[-1] - len(carried)] == last_committed:
                # Open at the end of what is committed: keep its last window for the next batch.
                end = committed[-1]
                keep = frames_c[: end + 1] >= frames_c[end] - w
                self.chains[tid] = [[int(f), int(s)] for f, s in
                                    zip(frames_c[: end + 1][keep], signs_c[: end + 1][keep],
                                        strict=True)]
        return count

    def get_state(self) -> dict[str, Any]:
        return {"version": 2, "repaired": self.repaired,
                "chains": {str(t): [list(r) for r in c] for t, c in self.chains.items()}}

    def set_state(self, state: dict[str, Any]) -> None:
        if int(state.get("version", -1)) != 2:
            raise InvalidInput("The saved swap-repair state is from another version; "
                               "process the recording again from the start.")
        self.repaired = int(state["repaired"])
        self.chains = {int(t): [[int(f), int(s)] for f, s in c] for t, c in state["chains"].items()}
