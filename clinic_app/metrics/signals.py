"""Signal helpers shared by the measures: contiguous valid runs, zero-phase low-pass, speed.

A stored series has gaps (frames where the person was not reconstructed); derivatives and
filters are only taken inside runs of consecutive valid frames, never across a gap.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

#: Positions are low-passed before differentiation: pose-estimation jitter would otherwise
#: dominate velocities and jerk. 8 Hz keeps voluntary movement and pathological tremor
#: (3-8 Hz) while removing frame-to-frame noise (Winter, Biomechanics, 4th ed., ch. 3).
DEFAULT_CUTOFF_HZ = 8.0

#: Gaps up to this long (a few lost frames) are bridged by linear interpolation before
#: filtering, so that one dropped frame does not cut a movement in two (Winter's practice
#: for marker gaps); longer gaps end a run.
MAX_FILL_S = 0.2


def contiguous_runs(frames: np.ndarray, valid: np.ndarray, min_length: int = 2) -> list[slice]:
    """Slices of positions where frames are consecutive integers and valid is True."""
    frames = np.asarray(frames, dtype=np.int64)
    ok = np.asarray(valid, dtype=bool)
    n = frames.shape[0]
    if n == 0:
        return []
    follows = np.zeros(n, dtype=bool)  # frame k continues the run of frame k - 1
    follows[1:] = ok[:-1] & ok[1:] & (frames[1:] == frames[:-1] + 1)
    ends_here = np.ones(n, dtype=bool)
    ends_here[:-1] = ~follows[1:]
    starts = np.flatnonzero(ok & ~follows)
    stops = np.flatnonzero(ok & ends_here) + 1
    return [slice(int(a), int(b)) for a, b in zip(starts, stops, strict=True)
            if b - a >= min_length]


def lowpass(x: np.ndarray, fs: float, cutoff_hz: float = DEFAULT_CUTOFF_HZ, order: int = 2
            ) -> np.ndarray:
    """Zero-phase Butterworth low-pass along axis 0 (filtfilt doubles the order to 4).

    Returns x unchanged when the cut-off is at or above Nyquist or the run is too short.
    """
    from scipy.signal import sosfiltfilt

    x = np.asarray(x, dtype=np.float64)
    if cutoff_hz >= fs / 2 or x.shape[0] < 4:
        return x
    sos = _butter(order, cutoff_hz / (fs / 2))
    padlen = min(3 * (2 * len(sos) + 1), x.shape[0] - 1)
    return sosfiltfilt(sos, x, axis=0, padlen=padlen)


@lru_cache(maxsize=32)
def _butter(order: int, normalised_cutoff: float) -> np.ndarray:
    from scipy.signal import butter

    return butter(order, normalised_cutoff, output="sos")


def densify(frames: np.ndarray, valid: np.ndarray, values: np.ndarray, fs: float,
            max_fill_s: float = MAX_FILL_S) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Values on every frame from the first to the last valid one, short gaps interpolated.

    Returns (dense_frames (M,), dense_values (M, ...) with NaN in the long gaps, observed (M,)
    True where the frame was really reconstructed). `values` rows with any NaN count as
    missing.
    """
    frames = np.asarray(frames, dtype=np.int64)
    values = np.asarray(values, dtype=np.float64)
    ok = np.asarray(valid, dtype=bool) & np.all(
        np.isfinite(values.reshape(values.shape[0], -1)), axis=1)
    if not ok.any():
        return np.zeros(0, np.int64), np.zeros((0, *values.shape[1:])), np.zeros(0, bool)
    f, v = frames[ok], values[ok]
    order = np.argsort(f, kind="stable")
    f, v = f[order], v[order]
    dense_frames = np.arange(f[0], f[-1] + 1)
    dense = np.full((dense_frames.size, *values.shape[1:]), np.nan)
    observed = np.zeros(dense_frames.size, dtype=bool)
    dense[f - f[0]] = v
    observed[f - f[0]] = True
    missing = np.flatnonzero(~observed)
    if missing.size:
        seen = f - f[0]
        nxt = np.searchsorted(seen, missing)  # the observed frame after each missing one
        a, b = seen[nxt - 1], seen[nxt]
        short = (b - a - 1) <= int(round(max_fill_s * fs))
        p, a, b = missing[short], a[short], b[short]
        w = ((p - a) / (b - a)).reshape(-1, *([1] * (values.ndim - 1)))
        dense[p] = dense[a] * (1 - w) + dense[b] * w
    return dense_frames, dense, observed


def velocity(positions: np.ndarray, fs: float) -> np.ndarray:
    """Central-difference velocity (units/s) of a contiguous (n, ..., 3) position run."""
    return np.gradient(np.asarray(positions, dtype=np.float64), 1.0 / fs, axis=0)


def true_segments(mask: np.ndarray, merge_gap: int, min_length: int) -> list[slice]:
    """Runs of True in `mask`, joining runs separated by fewer than merge_gap False samples."""
    mask = np.asarray(mask, dtype=bool)
    if not mask.any():
        return []
    edges = np.flatnonzero(np.diff(np.concatenate(([0], mask.astype(np.int8), [0]))))
    starts, stops = edges[0::2], edges[1::2]
    merged: list[list[int]] = [[int(starts[0]), int(stops[0])]]
    for s, e in zip(starts[1:], stops[1:], strict=True):
        if s - merged[-1][1] < merge_gap:
            merged[-1][1] = int(e)
        else:
            merged.append([int(s), int(e)])
    return [slice(s, e) for s, e in merged if e - s >= min_length]
