"""3D skeleton drawings of representative frames (matplotlib mplot3d, Agg), PNG for the PDF.

The camera frame (x right, y down, z forward) is drawn as (x, z, -y): up on the page is up in
the room and depth recedes, as if looking over the camera's shoulder.
"""

from __future__ import annotations

import numpy as np

from clinic_app.reports.charts import _figure, png_bytes
from clinic_app.reports.model import Snapshot

ROLE_COLOURS = {"child": "#1f5fa8", "therapist": "#e67e22", "unknown": "#7f8c8d"}


def _time(seconds: float) -> str:
    m, s = divmod(int(round(seconds)), 60)
    return f"{m}:{s:02d}"


def snapshot_figure(snapshots: tuple[Snapshot, ...] | list[Snapshot], captions: list[str],
                    width_in: float = 7.0, height_in: float = 2.6) -> bytes:
    """All snapshots side by side, on the same axis limits so sizes compare."""
    fig = _figure(width_in, height_in)
    pts = [p.joints for s in snapshots for p in s.people]
    allj = np.concatenate([p[np.all(np.isfinite(p), axis=1)] for p in pts]) if pts else np.zeros((0, 3))
    if allj.size:
        lo, hi = allj.min(axis=0), allj.max(axis=0)
        centre, half = (lo + hi) / 2, max(float(np.max(hi - lo)) / 2, 0.5)
    else:
        centre, half = np.zeros(3), 1.0
    for k, snap in enumerate(snapshots):
        ax = fig.add_subplot(1, len(snapshots), k + 1, projection="3d")
        for person in snap.people:
            j = person.joints
            colour = ROLE_COLOURS.get(person.role, ROLE_COLOURS["unknown"])
            for a, b in snap.bones:
                seg = j[[a, b]]
                if np.all(np.isfinite(seg)):
                    ax.plot(seg[:, 0], seg[:, 2], -seg[:, 1], color=colour, linewidth=1.2)
            ok = np.all(np.isfinite(j), axis=1)
            ax.scatter(j[ok, 0], j[ok, 2], -j[ok, 1], color=colour, s=2)
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[2] - half, centre[2] + half)
        ax.set_zlim(-centre[1] - half, -centre[1] + half)
        ax.view_init(elev=12, azim=-90)
        ax.set_xlabel("x (m)", fontsize=5, labelpad=-8)
        ax.set_ylabel("z (m)", fontsize=5, labelpad=-8)
        ax.tick_params(labelsize=4, pad=-3)
        ax.set_title(captions[k] if k < len(captions) else "", fontsize=6)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.02, top=0.92, wspace=0.0)
    return png_bytes(fig)


def caption_time(seconds: float) -> str:
    return _time(seconds)
