"""TRC marker/keypoint files (OpenSim, Pose2Sim): named 3D points per frame.

Layout: a PathFileType line, a header-name line and its values (DataRate, NumFrames,
NumMarkers, Units, ...), a line with Frame#, Time and one name per marker (each followed by two
empty cells), a line of X1 Y1 Z1 ... labels, then one tab-separated row per frame. Empty cells
are missing points (NaN). Coordinates are converted to metres from the stated Units; axes are
the file's own (Pose2Sim writes Y up), so callers map them to a camera's world themselves.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from clinic_app.domain.errors import InvalidInput

_UNIT_TO_M = {"m": 1.0, "mm": 1e-3, "cm": 1e-2}


@dataclass(frozen=True)
class TrcData:
    """markers: names in column order; points (N, M, 3) metres, NaN where missing."""

    markers: tuple[str, ...]
    frame_numbers: np.ndarray  # (N,) int as written in the file
    times_s: np.ndarray  # (N,)
    points: np.ndarray  # (N, M, 3)
    rate_hz: float
    units: str

    def marker(self, name: str) -> np.ndarray:
        """(N, 3) metres of one marker by name."""
        try:
            return self.points[:, self.markers.index(name)]
        except ValueError:
            raise InvalidInput(
                "The TRC file has no marker {name!r}; it has: {markers}.",
                name=name, markers=', '.join(self.markers)
            ) from None


def read_trc(path: str | os.PathLike[str]) -> TrcData:
    """Read a TRC file, or InvalidInput saying what in it is wrong."""
    p = Path(path)
    try:
        lines = p.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError as exc:
        raise InvalidInput("The TRC file {p} cannot be read: {strerror}.",
                           p=p, strerror=exc.strerror) from exc
    if len(lines) < 5 or not lines[0].startswith("PathFileType"):
        raise InvalidInput("{p_name} is not a TRC file (it should start with 'PathFileType').",
                           p_name=p.name)
    keys = lines[1].split("\t")
    values = lines[2].split("\t")
    header = dict(zip((k.strip() for k in keys), (v.strip() for v in values), strict=False))
    try:
        rate = float(header.get("DataRate") or header["CameraRate"])
        n_markers = int(header["NumMarkers"])
    except (KeyError, ValueError) as exc:
        raise InvalidInput("{p_name}: the TRC header lacks a usable DataRate or NumMarkers.",
                           p_name=p.name) from exc
    units = header.get("Units", "m").strip() or "m"
    if units not in _UNIT_TO_M:
        raise InvalidInput("{p_name}: unknown TRC units {units!r} (expected m, cm or mm).",
                           p_name=p.name, units=units)
    names = [c.strip() for c in lines[3].split("\t")[2:] if c.strip()]
    if len(names) != n_markers:
        raise InvalidInput(
            "{p_name}: the header states {n_markers} markers but names {names}.",
            p_name=p.name, n_markers=n_markers, names=len(names)
        )
    rows = []
    for number, line in enumerate(lines[5:], start=6):
        if not line.strip():
            continue
        cells = line.split("\t")
        if len(cells) < 2 + 3 * n_markers:
            cells += [""] * (2 + 3 * n_markers - len(cells))
        try:
            rows.append([float(c) if c.strip() else np.nan for c in cells[: 2 + 3 * n_markers]])
        except ValueError as exc:
            raise InvalidInput("{p_name}, line {number}: a value is not a number.",
                               p_name=p.name, number=number) from exc
    if not rows:
        raise InvalidInput("{p_name} holds no frames.", p_name=p.name)
    stated = header.get("NumFrames", "")
    if stated.isdigit() and len(rows) < int(stated):
        raise InvalidInput(
            "{p_name} holds {rows} frames of the {stated} its header states (last line "
            "{number}); the file looks cut short: export it again.",
            p_name=p.name, rows=len(rows), stated=stated, number=number
        )
    table = np.asarray(rows, dtype=np.float64)
    points = table[:, 2:].reshape(len(rows), n_markers, 3) * _UNIT_TO_M[units]
    return TrcData(
        markers=tuple(names),
        frame_numbers=table[:, 0].astype(np.int64),
        times_s=table[:, 1],
        points=points,
        rate_hz=rate,
        units=units,
    )


def write_trc(
    path: str | os.PathLike[str],
    markers: tuple[str, ...] | list[str],
    points_m: np.ndarray,
    rate_hz: float,
    *,
    frame_numbers: np.ndarray | None = None,
) -> Path:
    """Write (N, M, 3) points in metres as a TRC file (written whole or not at all).

    NaN points are left empty, as Pose2Sim and OpenSim expect. Frame numbers default to 1..N.
    """
    from clinic_app.io.atomic import atomic_write

    pts = np.asarray(points_m, dtype=np.float64)
    n, m = pts.shape[0], len(markers)
    if pts.shape != (n, m, 3) or n == 0:
        raise InvalidInput("A TRC needs (frames, {m} markers, 3) points; got {shape}.",
                           m=m, shape=pts.shape)
    if not rate_hz > 0:
        raise InvalidInput("A TRC needs a positive frame rate.")
    numbers = np.arange(1, n + 1) if frame_numbers is None else np.asarray(frame_numbers)
    target = Path(path)
    with atomic_write(target, "w", newline="") as fh:
        fh.write(f"PathFileType\t4\t(X/Y/Z)\t{target.name}\n")
        fh.write("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\t"
                 "OrigDataStartFrame\tOrigNumFrames\n")
        fh.write(f"{rate_hz:g}\t{rate_hz:g}\t{n}\t{m}\tm\t{rate_hz:g}\t{int(numbers[0])}\t{n}\n")
        fh.write("Frame#\tTime\t" + "".join(f"{name}\t\t\t" for name in markers) + "\n")
        fh.write("\t\t" + "\t".join(f"X{k}\tY{k}\tZ{k}" for k in range(1, m + 1)) + "\n")
        for i in range(n):
            cells = ["" if not np.isfinite(v) else f"{v:.6f}" for v in pts[i].reshape(-1)]
            fh.write(f"{int(numbers[i])}\t{(numbers[i] - numbers[0]) / rate_hz:.6f}\t"
                     + "\t".join(cells) + "\n")
    return target
