"""Dynamic time warping with a Sakoe-Chiba band (Sakoe & Chiba 1978, IEEE TASSP 26(1)).

Small and self-contained: the imitation measure aligns a few hundred samples of four angles per
segment, for which a banded O(n * band) dynamic programme in numpy rows is fast enough and adds
no compiled dependency.
"""

from __future__ import annotations

import numpy as np


def dtw_distance(a: np.ndarray, b: np.ndarray, band: int | None = None) -> float:
    """Mean per-step Euclidean cost along the optimal warping path (units of a and b).

    a: (n, d), b: (m, d); band: the largest |i - j * n / m| allowed (None: unconstrained).
    Identical inputs give 0. The cost is averaged over the path's steps so that it reads in the
    input's units (degrees for angle series), whatever the segment's length.
    """
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if a.ndim == 1:
        a = a[:, None]
    if b.ndim == 1:
        b = b[:, None]
    n, m = a.shape[0], b.shape[0]
    if n == 0 or m == 0:
        return float("nan")
    w = max(n, m) if band is None else max(int(band), abs(n - m))
    inf = np.inf
    cost = np.full((n + 1, m + 1), inf)
    steps = np.zeros((n + 1, m + 1))
    cost[0, 0] = 0.0
    # the band's columns of every row, and all local costs at once (one numpy call, not n)
    centres = np.rint(np.arange(1, n + 1) * m / n).astype(np.int64)
    los = np.maximum(1, centres - w)
    his = np.minimum(m, centres + w)
    offsets = np.arange(int((his - los).max()) + 1)
    cols = np.minimum(los[:, None] + offsets[None, :], m)
    local_all = np.sqrt(np.sum((a[:, None, :] - b[cols - 1]) ** 2, axis=2))
    for i in range(1, n + 1):
        lo, hi = int(los[i - 1]), int(his[i - 1])
        local = local_all[i - 1, : hi - lo + 1]
        diag, up = cost[i - 1, lo - 1: hi], cost[i - 1, lo: hi + 1]
        diag_steps, up_steps = steps[i - 1, lo - 1: hi], steps[i - 1, lo: hi + 1]
        best = np.where(diag <= up, diag, up)
        best_steps = np.where(diag <= up, diag_steps, up_steps)
        # The left neighbour lies in this row: D[j] = c[j] + min(best[j], D[j-1]) unrolls to
        # D[j] = C[j] + min_{k<=j} (best[k] - C[k-1]) with C the running sum of c, which
        # numpy's minimum.accumulate computes without a Python loop.
        csum = np.cumsum(local)
        shifted = np.concatenate(([0.0], csum[:-1]))
        vals = best - shifted
        run_min = np.minimum.accumulate(vals)
        k_at = np.arange(vals.size)
        k_star = np.maximum.accumulate(np.where(vals == run_min, k_at, 0))
        cost[i, lo: hi + 1] = csum + run_min
        steps[i, lo: hi + 1] = best_steps[k_star] + (k_at - k_star + 1)
    total = cost[n, m]
    return float(total / steps[n, m]) if np.isfinite(total) else float("nan")
