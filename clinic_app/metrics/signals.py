"""Signal helpers shared by the measures: contiguous valid runs, zero-phase low-pass, speed.

A stored series has gaps (frames where the person was not reconstructed); derivatives and
filters are only taken inside runs of consecutive valid frames, never across a gap.
"""

from __future__ import annotations

import numpy as np

#: Positions are low-passed before differentiation: pose-estimation jitter would otherwise
#: dominate velocities and jerk. 8 Hz keeps voluntary movement and pathological tremor
#: (3-8 Hz) while removing frame-to-frame noise (Winter, Biomechanics, 4th ed., ch. 3).
DEFAULT_CUTOFF_HZ = 8.0


def contiguous_runs(frames: np.ndarray, valid: np.ndarray, min_length: int = 2) -> list[slice]:
    """Slices of positions where frames are consecutive integers and valid is True."""
    frames = np.asarray(frames)
    ok = np.asarray(valid, dtype=bool)
    runs: list[slice] = []
    start: int | None = None
    for k in range(len(frames) + 1):
        breaks = (
            k == len(frames)
            or not ok[k]
            or (start is not None and frames[k] != frames[k - 1] + 1)
        )
        if breaks and start is not None:
            if k - start >= min_length:
                runs.append(slice(start, k))
            start = None
        if k < len(frames) and ok[k] and start is None:
            start = k
    return runs


def lowpass(x: np.ndarray, fs: float, cutoff_hz: float = DEFAULT_CUTOFF_HZ, order: int = 2
            ) -> np.ndarray:
    """Zero-phase Butterworth low-pass along axis 0 (filtfilt doubles the order to 4).

    Returns x unchanged when the cut-off is at or above Nyquist or the run is too short.
    """
    from scipy.signal import butter, sosfiltfilt

    x = np.asarray(x, dtype=np.float64)
    if cutoff_hz >= fs / 2 or x.shape[0] < 4:
        return x
    sos = butter(order, cutoff_hz / (fs / 2), output="sos")
    padlen = min(3 * (2 * len(sos) + 1), x.shape[0] - 1)
    return sosfiltfilt(sos, x, axis=0, padlen=padlen)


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
