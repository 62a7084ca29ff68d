"""Movement smoothness of the wrists: spectral arc length (SPARC) and log dimensionless jerk.

Both are dimensionless and both read "closer to zero is smoother" (they are negative):

- SPARC (Balasubramanian, Melendez-Calderon, Roby-Brami & Burdet 2015, J NeuroEng Rehabil
  12:112; first as SAL in Balasubramanian et al. 2012, IEEE TBME 59(8)): minus the arc length of
  the speed profile's normalised Fourier magnitude spectrum, from 0 Hz up to an adaptive cut-off
  (the last frequency below fc = 10 Hz where the magnitude is above 0.05). A minimum-jerk reach
  gives about -1.40 (padlevel 4); tremor and stop-start movement lengthen the arc.
- LDLJ (Hogan & Sternad 2009, J Mot Behav 41(6); velocity form of Balasubramanian et al.
  2015): -ln( T^3 / v_peak^2 * integral |d^2 v / dt^2|^2 dt ), T the duration, v_peak the
  peak speed. A minimum-jerk reach gives -ln(720 / 1.875^2) = -5.32 whatever its size and
  duration.

Over a session the wrist's path is cut into movements (speed above ONSET_SPEED_M_S for at least
MIN_MOVEMENT_S, brief dips merged; gaps up to signals.MAX_FILL_S bridged), each widened to the
speed minima around it (movement_bounds) and cut at its deep speed minima (split_at_minima:
waving is a series of movements, a tremor's dips are not deep enough to cut), each movement is scored, and the session's value is the
median over movements.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clinic_app.metrics.signals import (
    contiguous_runs,
    densify,
    lowpass,
    true_segments,
    velocity,
)

ONSET_SPEED_M_S = 0.15
MIN_MOVEMENT_S = 0.4
MERGE_GAP_S = 0.25
SPLIT_FRACTION = 0.2


def sparc(speed: np.ndarray, fs: float, padlevel: int = 4, fc: float = 10.0,
          amp_th: float = 0.05) -> float:
    """Spectral arc length of a speed profile (m/s samples at fs Hz); dimensionless, < 0."""
    speed = np.asarray(speed, dtype=np.float64)
    if speed.size < 3 or not np.all(np.isfinite(speed)) or np.max(np.abs(speed)) <= 0:
        return float("nan")
    nfft = int(2 ** (np.ceil(np.log2(speed.size)) + padlevel))
    freq = np.arange(nfft) * (fs / nfft)
    mag = np.abs(np.fft.fft(speed, nfft))
    mag = mag / mag.max()
    keep = freq <= fc
    f_sel, m_sel = freq[keep], mag[keep]
    above = np.flatnonzero(m_sel >= amp_th)
    f_sel, m_sel = f_sel[above[0]: above[-1] + 1], m_sel[above[0]: above[-1] + 1]
    if f_sel.size < 2:
        return float("nan")
    df = np.diff(f_sel) / (f_sel[-1] - f_sel[0])
    return float(-np.sum(np.sqrt(df ** 2 + np.diff(m_sel) ** 2)))


def log_dimensionless_jerk(vel: np.ndarray, fs: float) -> float:
    """LDLJ of a velocity profile (n, 3) or speed (n,) in m/s at fs Hz; dimensionless, < 0."""
    v = np.asarray(vel, dtype=np.float64)
    if v.ndim == 1:
        v = v[:, None]
    if v.shape[0] < 5 or not np.all(np.isfinite(v)):
        return float("nan")
    dt = 1.0 / fs
    duration = v.shape[0] * dt
    peak = float(np.max(np.linalg.norm(v, axis=1)))
    if peak <= 0:
        return float("nan")
    jerk = np.diff(v, 2, axis=0) / dt ** 2
    integral = float(np.sum(jerk ** 2) * dt)
    if integral <= 0:
        return float("nan")
    return float(-np.log(duration ** 3 / peak ** 2 * integral))


@dataclass(frozen=True)
class Smoothness:
    """Median SPARC and LDLJ over the detected movements (dimensionless), and their count."""

    sparc: float
    ldlj: float
    movements: int


def movement_bounds(speed: np.ndarray, cores: list[slice]) -> list[slice]:
    """Each movement's core (speed above the onset) widened to the speed minima around it.

    Cutting a movement where its speed crosses a fixed threshold truncates the bell of its
    speed profile, and the truncation alone lowers SPARC and LDLJ; movements are scored from
    the speed minimum before to the speed minimum after (rest to rest for a discrete reach,
    turning point to turning point for a continuous gesture), never overlapping a neighbour.
    """
    out: list[slice] = []
    floor = 0
    for k, core in enumerate(cores):
        start = core.start
        while start > floor and speed[start - 1] < speed[start]:
            start -= 1
        ceiling = cores[k + 1].start if k + 1 < len(cores) else speed.size
        stop = core.stop
        while stop < ceiling and speed[stop] < speed[stop - 1]:
            stop += 1
        out.append(slice(start, stop))
        floor = stop
    return out


def split_at_minima(speed: np.ndarray, bound: slice, min_len: int) -> list[slice]:
    """A stretch of continuous movement cut at its deep speed minima (turning points).

    A minimum deeper than SPLIT_FRACTION of the stretch's peak speed ends one movement and
    starts the next (waving back and forth is a series of movements); the shallow dips of a
    tremor are not deep enough, so tremor stays inside its movement and lowers its score.
    Pieces shorter than min_len samples join their neighbour.
    """
    v = speed[bound]
    if v.size < 3:
        return [bound]
    interior = np.flatnonzero((v[1:-1] <= v[:-2]) & (v[1:-1] < v[2:])) + 1
    cuts = [int(k) for k in interior if v[k] < SPLIT_FRACTION * float(v.max())]
    edges = [0]
    for k in cuts:
        if k - edges[-1] >= min_len and v.size - k >= min_len:
            edges.append(k)
    edges.append(v.size)
    return [slice(bound.start + a, bound.start + b) for a, b in zip(edges[:-1], edges[1:],
                                                                      strict=True)]


def path_smoothness(positions: np.ndarray, frames: np.ndarray, valid: np.ndarray, fs: float
                    ) -> Smoothness:
    """Smoothness of one point's path (n, 3) metres over a session, movement by movement."""
    sparcs: list[float] = []
    ldljs: list[float] = []
    dense_frames, dense, _ = densify(frames, valid, positions, fs)
    finite = np.all(np.isfinite(dense), axis=1)
    min_len = max(5, int(round(MIN_MOVEMENT_S * fs)))
    for run in contiguous_runs(dense_frames, finite, min_length=min_len):
        vel = velocity(lowpass(dense[run], fs), fs)
        speed = np.linalg.norm(vel, axis=1)
        cores = true_segments(speed > ONSET_SPEED_M_S, int(round(MERGE_GAP_S * fs)), min_len)
        for seg in (part for bound in movement_bounds(speed, cores)
                    for part in split_at_minima(speed, bound, min_len)):
            sparcs.append(sparc(speed[seg], fs))
            ldljs.append(log_dimensionless_jerk(vel[seg], fs))
    if not sparcs:
        return Smoothness(float("nan"), float("nan"), 0)
    return Smoothness(float(np.nanmedian(sparcs)), float(np.nanmedian(ldljs)), len(sparcs))
