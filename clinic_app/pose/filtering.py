"""Temporal filtering of a tracked person's skeleton: short gaps filled, jitter smoothed.

The raw series stays stored as the estimator gave it; what this module returns is a second
series marked `filtered=True`. Two steps, in this order:

1. **Gap filling.** A run of at most `max_gap_frames` frames where the person was missed,
   with the person seen on both sides, is filled by linear interpolation of the placed joints
   (metres), the 2D keypoints (px) and the box (px). Longer gaps stay invalid: guessing a
   child's movement over seconds would put made-up data into a clinical report. Filled frames
   carry the lower of the two neighbouring confidences, per joint, so that downstream measures
   can weigh them down.
2. **One Euro smoothing** (Casiez, Roussel, Vogel, CHI 2012) of the joints and keypoints: a
   first-order low-pass whose cut-off rises with speed, so that a still child's jitter is
   removed while a fast arm movement is not lagged. It restarts after every remaining gap.

Everything is pure numpy and works on whole series (offline), so the filtered result does not
depend on how the run was split into chunks or interrupted and resumed.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.skeleton import SkeletonSeries, TrackChunk


@dataclass(frozen=True)
class FilterParams:
    """How a series is filtered.

    min_cutoff_hz: cut-off of the low-pass at rest (Hz); lower removes more jitter of a still
    person. beta: how fast the cut-off rises with speed (1/unit of the signal: per metre for
    joints); higher lags less on fast moves. d_cutoff_hz: cut-off of the speed estimate.
    max_gap_s: longest gap (seconds) filled by interpolation.
    """

    min_cutoff_hz: float = 1.5
    beta: float = 0.5
    d_cutoff_hz: float = 1.0
    max_gap_s: float = 0.5
    beta_2d: float = 0.005  # per pixel: keypoints move hundreds of px where joints move 1 m

    def __post_init__(self) -> None:
        if not (self.min_cutoff_hz > 0 and self.d_cutoff_hz > 0):
            raise InvalidInput("The filter cut-off frequencies must be above 0 Hz.")
        if self.beta < 0 or self.beta_2d < 0:
            raise InvalidInput("The filter's speed coefficient (beta) cannot be negative.")
        if self.max_gap_s < 0:
            raise InvalidInput("The longest gap to fill cannot be negative.")

    def as_dict(self) -> dict[str, float]:
        return dataclasses.asdict(self)


def _alpha(cutoff_hz: np.ndarray | float, dt_s: float) -> np.ndarray | float:
    """Smoothing factor of a first-order low-pass with the given cut-off for a step dt_s."""
    tau = 1.0 / (2.0 * math.pi * cutoff_hz)
    return 1.0 / (1.0 + tau / dt_s)


def _euro_step(
    xk: np.ndarray, prev: np.ndarray, dprev: np.ndarray, dt_s: float, *,
    min_cutoff_hz: float, beta: float, d_cutoff_hz: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One step of the One Euro filter: (output, new state, new speed state).

    NaN elements pass through and leave the state as it was; an element whose state is NaN
    starts afresh from its value.
    """
    fresh = np.isnan(prev) & ~np.isnan(xk)
    prev = np.where(fresh, xk, prev)
    dx = np.where(np.isnan(xk) | fresh, 0.0, (xk - prev) / dt_s)
    dx_hat = dprev + _alpha(d_cutoff_hz, dt_s) * (dx - dprev)
    a = _alpha(min_cutoff_hz + beta * np.abs(dx_hat), dt_s)
    out = np.where(np.isnan(xk), xk, prev + a * (xk - prev))
    return out, np.where(np.isnan(xk), prev, out), dx_hat


def one_euro(
    signal: np.ndarray,
    times_s: np.ndarray,
    *,
    min_cutoff_hz: float,
    beta: float,
    d_cutoff_hz: float,
) -> np.ndarray:
    """One Euro filter along axis 0 of `signal` (T, ...), each element on its own.

    x^_k = a(fc_k) x_k + (1 - a(fc_k)) x^_{k-1},  fc_k = min_cutoff + beta |dx^_k|,
    dx^_k = low-pass (d_cutoff) of (x_k - x^_{k-1}) / dt_k, a(fc) = 1 / (1 + 1 / (2 pi fc dt)).
    NaN elements pass through unfiltered and do not disturb the state.
    """
    x = np.asarray(signal, dtype=np.float64)
    out = np.empty_like(x)
    if x.shape[0] == 0:
        return out
    out[0] = x[0]
    prev = x[0].copy()
    dprev = np.zeros_like(prev)
    for k in range(1, x.shape[0]):
        dt_s = float(times_s[k] - times_s[k - 1])
        if dt_s <= 0:
            raise InvalidInput("Frame times must increase to filter a series.")
        out[k], prev, dprev = _euro_step(
            x[k], prev, dprev, dt_s, min_cutoff_hz=min_cutoff_hz, beta=beta,
            d_cutoff_hz=d_cutoff_hz,
        )
    return out


def gap_may_be_filled(last_valid_frame: int | None, next_frame: int, max_gap_frames: int) -> bool:
    """Whether a person last seen at `last_valid_frame` is in a gap that may still be filled.

    The processing service cuts a chunk before `next_frame` only where no track is in such a
    gap, so that every filled gap lies inside one chunk and chunked filtering equals filtering
    the whole series at once.
    """
    if last_valid_frame is None:
        return False
    missing = next_frame - 1 - last_valid_frame
    return 0 < missing <= max_gap_frames


def _enc(a: np.ndarray) -> list[Any]:
    """An array as nested lists for JSON, NaN as None (JSON has no NaN)."""
    return [None if math.isnan(v) else v for v in np.asarray(a, np.float64).ravel().tolist()]


def _dec(values: list[Any], shape: tuple[int, ...]) -> np.ndarray:
    return np.array([math.nan if v is None else v for v in values], np.float64).reshape(shape)


@dataclass
class _TrackState:
    """A track's filter state: the raw values last seen (gap anchor) and the One Euro state."""

    last_frame: int
    joints: np.ndarray  # raw values at last_frame
    keypoints: np.ndarray
    confidences: np.ndarray
    box: np.ndarray
    prev_j: np.ndarray  # One Euro state of the joints and keypoints
    dprev_j: np.ndarray
    prev_kp: np.ndarray
    dprev_kp: np.ndarray

    def to_json(self) -> dict[str, Any]:
        return {"last_frame": self.last_frame, "n_joints": int(self.joints.shape[0])} | {
            name: _enc(getattr(self, name))
            for name in ("joints", "keypoints", "confidences", "box", "prev_j", "dprev_j",
                         "prev_kp", "dprev_kp")
        }

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> _TrackState:
        j = int(d["n_joints"])
        shapes = {"joints": (j, 3), "keypoints": (j, 2), "confidences": (j,), "box": (4,),
                  "prev_j": (j, 3), "dprev_j": (j, 3), "prev_kp": (j, 2), "dprev_kp": (j, 2)}
        return cls(last_frame=int(d["last_frame"]),
                   **{k: _dec(d[k], shape) for k, shape in shapes.items()})


@dataclass
class StreamFilter:
    """Gap filling and One Euro smoothing chunk by chunk, with a JSON state for resume.

    Feed each track's raw frames in frame order (`filter_track`); the result for a whole
    series fed at once equals the result for the same series fed in chunks cut where
    `gap_may_be_filled` is False for every track.
    """

    fps: float
    params: FilterParams = field(default_factory=lambda: FilterParams())
    tracks: dict[int, _TrackState] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.fps <= 0:
            raise InvalidInput("The series has no usable frame rate; it cannot be filtered.")

    @property
    def max_gap_frames(self) -> int:
        return int(round(self.params.max_gap_s * self.fps))

    def last_frame(self, track_id: int) -> int | None:
        st = self.tracks.get(track_id)
        return None if st is None else st.last_frame

    def _emit(self, st: _TrackState | None, frame: int, joints: np.ndarray, kp: np.ndarray,
              conf: np.ndarray, box: np.ndarray) -> tuple[_TrackState, np.ndarray, np.ndarray]:
        p = self.params
        if st is None:  # a fresh start: the first value passes unchanged
            st = _TrackState(frame, joints, kp, conf, box, joints.copy(), np.zeros_like(joints),
                             kp.copy(), np.zeros_like(kp))
            return st, joints.copy(), kp.copy()
        dt_s = (frame - st.last_frame) / self.fps
        oj, st.prev_j, st.dprev_j = _euro_step(
            joints, st.prev_j, st.dprev_j, dt_s, min_cutoff_hz=p.min_cutoff_hz, beta=p.beta,
            d_cutoff_hz=p.d_cutoff_hz)
        ok, st.prev_kp, st.dprev_kp = _euro_step(
            kp, st.prev_kp, st.dprev_kp, dt_s, min_cutoff_hz=p.min_cutoff_hz, beta=p.beta_2d,
            d_cutoff_hz=p.d_cutoff_hz)
        st.last_frame, st.joints, st.keypoints, st.confidences, st.box = frame, joints, kp, conf, box
        return st, oj, ok

    def filter_track(self, chunk: TrackChunk, first_frame: int | None = None) -> TrackChunk | None:
        """The filtered counterpart (filtered=True) of one track's raw chunk, None if empty.

        Only the chunk's valid frames are read; the result holds those frames plus the
        filled ones before them, all valid. A gap that would need frames before
        `first_frame` (already stored) is not filled: smoothing restarts after it instead.
        """
        keep = np.asarray(chunk.valid, bool)
        frames = np.asarray(chunk.frames)[keep].astype(np.int64)
        raw = [np.asarray(a, np.float64)[keep] for a in
               (chunk.joints_3d, chunk.keypoints_2d, chunk.confidences, chunk.boxes)]
        st = self.tracks.get(chunk.track_id)
        out_f: list[int] = []
        out: list[list[np.ndarray]] = [[], [], [], []]
        for k, f in enumerate(frames):
            f = int(f)
            vals = [raw[0][k], raw[1][k], raw[2][k], raw[3][k]]
            if st is not None and f <= st.last_frame:
                raise InvalidInput("Frames must be filtered in order, each once.")
            if st is not None:
                gap = f - st.last_frame - 1
                if first_frame is not None and gap > 0 and st.last_frame + 1 < first_frame:
                    st = None  # the gap began in a chunk already stored
                elif 0 < gap <= self.max_gap_frames:
                    anchor = [st.joints, st.keypoints, st.confidences, st.box]
                    for g in range(1, gap + 1):
                        w = g / (gap + 1)
                        j = anchor[0] + (vals[0] - anchor[0]) * w
                        kp = anchor[1] + (vals[1] - anchor[1]) * w
                        conf = np.minimum(anchor[2], vals[2])  # filled: the lower confidence
                        box = anchor[3] + (vals[3] - anchor[3]) * w
                        fill_anchor = [st.joints, st.keypoints, st.confidences, st.box]
                        st, oj, okp = self._emit(st, st.last_frame + 1, j, kp, conf, box)
                        # Interpolation stays anchored on the last *seen* frame.
                        st.joints, st.keypoints, st.confidences, st.box = fill_anchor
                        out_f.append(st.last_frame)
                        for lst, v in zip(out, (oj, okp, conf, box), strict=True):
                            lst.append(v)
                elif gap > self.max_gap_frames:
                    st = None  # too long to fill: smoothing starts afresh
            st, oj, okp = self._emit(st, f, vals[0], vals[1], vals[2], vals[3])
            out_f.append(f)
            for lst, v in zip(out, (oj, okp, vals[2], vals[3]), strict=True):
                lst.append(v)
        if st is not None:
            self.tracks[chunk.track_id] = st
        if not out_f:
            return None
        n = len(out_f)
        return dataclasses.replace(
            chunk,
            frames=np.asarray(out_f, np.int32),
            joints_3d=np.stack(out[0]).astype(np.float32),
            keypoints_2d=np.stack(out[1]).astype(np.float32),
            confidences=np.stack(out[2]).astype(np.float32),
            boxes=np.stack(out[3]).astype(np.float32),
            valid=np.ones(n, bool),
            filtered=True,
        )

    def get_state(self) -> dict[str, Any]:
        return {"version": 1, "tracks": {str(t): s.to_json() for t, s in self.tracks.items()}}

    def set_state(self, state: dict[str, Any]) -> None:
        if int(state.get("version", -1)) != 1:
            raise InvalidInput("The saved filter state is from another version; "
                               "process the recording again from the start.")
        self.tracks = {int(t): _TrackState.from_json(d) for t, d in state["tracks"].items()}


def filter_series(series: SkeletonSeries, params: FilterParams | None = None) -> SkeletonSeries:
    """Gap-filled and One-Euro-smoothed copy of `series`, marked filtered=True.

    Holds the frames seen plus the filled ones (all valid); frames of longer gaps are absent,
    and smoothing restarts after each of them.
    """
    sf = StreamFilter(series.fps, params or FilterParams())
    chunk = TrackChunk(
        track_id=series.track_id, role=series.role, role_cue=series.role_cue,
        convention=series.convention, frames=series.frames, joints_3d=series.joints_3d,
        keypoints_2d=series.keypoints_2d, confidences=series.confidences, boxes=series.boxes,
        valid=series.valid,
    )
    out = sf.filter_track(chunk)
    j = series.joints_3d.shape[1] if series.joints_3d.ndim == 3 else 0
    out_frames = np.zeros(0, np.int32) if out is None else out.frames
    scale = None
    if series.body_scale is not None:
        # one factor per frame of the filtered series, whose frames (gaps filled) differ from
        # the raw ones: each filtered frame takes the factor of the nearest raw frame at or
        # before it
        raw = np.asarray(series.body_scale, np.float32)
        at = np.searchsorted(series.frames, out_frames, side="right") - 1
        scale = (raw[np.clip(at, 0, max(len(raw) - 1, 0))] if len(raw)
                 else np.ones(len(out_frames), np.float32))
    if out is None:
        empty = np.zeros(0, np.int32)
        return dataclasses.replace(
            series, frames=empty, joints_3d=np.zeros((0, j, 3), np.float32),
            keypoints_2d=np.zeros((0, j, 2), np.float32), confidences=np.zeros((0, j), np.float32),
            boxes=np.zeros((0, 4), np.float32), valid=np.zeros(0, bool), filtered=True,
            body_scale=None if scale is None else np.zeros(0, np.float32),
        )
    return dataclasses.replace(
        series, frames=out.frames, joints_3d=out.joints_3d, keypoints_2d=out.keypoints_2d,
        confidences=out.confidences, boxes=out.boxes, valid=out.valid, filtered=True,
        body_scale=scale,
    )
