"""OptiTrack Motive CSV exports (format 1.21): rigid bodies, their markers, loose markers.

The file: one line of metadata as key,value pairs; a blank line; then header rows for the
column type (Rigid Body, Rigid Body Marker, Marker, Bone, ...), the name, the ID, the property
(Rotation, Position, Error Per Marker, Marker Quality) and the axis (X, Y, Z, W); then one row
per frame with Frame and Time first. Empty cells mean the marker was not seen (NaN here).
Positions are converted to metres; axes stay Motive's (Y up by default).
"""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from clinic_app.domain.errors import RecordingError

_UNITS = {"meters": 1.0, "centimeters": 0.01, "millimeters": 0.001}


@dataclass(frozen=True)
class MotiveTrack:
    """One named thing over the take: a rigid body, a bone or a marker."""

    kind: str  # "Rigid Body", "Rigid Body Marker", "Marker", "Bone", ...
    name: str
    position_m: np.ndarray  # (F, 3)
    rotation: np.ndarray | None = None  # (F, 4) quaternion x, y, z, w (or Euler if exported so)
    extra: dict[str, np.ndarray] = field(default_factory=dict)  # e.g. "Marker Quality": (F,)


@dataclass(frozen=True)
class MotiveTake:
    metadata: dict[str, str]
    frame: np.ndarray  # (F,) int
    time_s: np.ndarray  # (F,)
    tracks: tuple[MotiveTrack, ...]

    @property
    def frame_rate(self) -> float:
        return float(self.metadata.get("Export Frame Rate", "nan"))

    def rigid_bodies(self) -> dict[str, MotiveTrack]:
        return {t.name: t for t in self.tracks if t.kind in ("Rigid Body", "Bone")}

    def markers(self) -> dict[str, MotiveTrack]:
        return {t.name: t for t in self.tracks if "Marker" in t.kind}

    def positions(self, names: list[str]) -> np.ndarray:
        """(F, len(names), 3) positions of the named tracks, metres."""
        by_name = {t.name: t for t in self.tracks}
        missing = [n for n in names if n not in by_name]
        if missing:
            raise RecordingError("The take has no track named {missing}.",
                                 missing=', '.join(missing))
        return np.stack([by_name[n].position_m for n in names], 1)


def read_motive_csv(path: str | os.PathLike[str]) -> MotiveTake:
    """Read a Motive CSV export; RecordingError with one sentence when it is not one."""
    p = Path(path)
    try:
        with p.open(newline="", encoding="utf-8-sig", errors="replace") as fh:
            rows = list(csv.reader(fh))
    except OSError as exc:
        raise RecordingError("The OptiTrack file {p} cannot be read: {strerror}.",
                             p=p, strerror=exc.strerror) from exc
    if not rows or len(rows[0]) < 2 or rows[0][0] != "Format Version":
        raise RecordingError(
            "{p_name} is not an OptiTrack Motive CSV export (no 'Format Version').", p_name=p.name
        )
    meta = {rows[0][i]: rows[0][i + 1] for i in range(0, len(rows[0]) - 1, 2)}
    if meta.get("Format Version") not in ("1.21", "1.22", "1.23", "1.2"):
        raise RecordingError(
            "{p_name} is Motive CSV format {meta}; clinic_app reads 1.2x.",
            p_name=p.name, meta=meta.get('Format Version')
        )
    unit = _UNITS.get(meta.get("Length Units", "Meters").lower())
    if unit is None:
        raise RecordingError(
            "{p_name} uses length units '{meta}', which are unknown.",
            p_name=p.name, meta=meta.get('Length Units')
        )
    # header rows: find the one starting with "Frame"
    try:
        axis_row = next(i for i, r in enumerate(rows) if r and r[0] == "Frame")
    except StopIteration:
        raise RecordingError("{p_name} has no 'Frame,Time,...' header row.", p_name=p.name) from None
    kinds, names, props, axes = (rows[axis_row - k] for k in (4, 3, 1, 0))
    width = len(axes)
    data_rows = [r for r in rows[axis_row + 1 :] if any(c.strip() for c in r)]
    if not data_rows:
        raise RecordingError("{p_name} holds no frames.", p_name=p.name)
    table = np.full((len(data_rows), width), np.nan)
    for k, r in enumerate(data_rows):
        if len(r) > width:
            raise RecordingError("{p_name} frame row {k} has more columns than the header.",
                                 p_name=p.name, k=k + 1)
        for c, cell in enumerate(r):
            if cell.strip():
                try:
                    table[k, c] = float(cell)
                except ValueError:
                    raise RecordingError(
                        "{p_name} frame row {k} holds text '{cell}' where a number belongs.",
                        p_name=p.name, k=k + 1, cell=cell
                    ) from None
    groups: dict[tuple[str, str], dict[str, list[int]]] = {}
    for c in range(2, width):
        key = (kinds[c] if c < len(kinds) else "", names[c] if c < len(names) else "")
        prop = props[c] if c < len(props) else ""
        groups.setdefault(key, {}).setdefault(prop, []).append(c)
    tracks = []
    for (kind, name), by_prop in groups.items():
        if not name:
            continue
        pos_cols = by_prop.get("Position")
        if not pos_cols or len(pos_cols) != 3:
            continue
        rot_cols = by_prop.get("Rotation")
        extra = {
            k: table[:, v[0]]
            for k, v in by_prop.items()
            if k not in ("Position", "Rotation") and len(v) == 1
        }
        tracks.append(
            MotiveTrack(
                kind=kind,
                name=name,
                position_m=table[:, pos_cols] * unit,
                rotation=table[:, rot_cols] if rot_cols else None,
                extra=extra,
            )
        )
    return MotiveTake(meta, table[:, 0].astype(np.int64), table[:, 1], tuple(tracks))
