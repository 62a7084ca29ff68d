"""C3D motion-capture files (read and written with ezc3d, the format's maintained library).

Points are stored in millimetres (POINT:UNITS "mm", as motion-capture systems write them) and
read back in metres from whatever units the file states. Missing points: NaN here, the C3D
residual -1 there.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from clinic_app.domain.errors import InvalidInput

_UNIT_TO_M = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}


@dataclass(frozen=True)
class C3dData:
    """markers in order; points (N, M, 3) metres (NaN where missing); rate in Hz."""

    markers: tuple[str, ...]
    points: np.ndarray
    rate_hz: float
    first_frame: int


def _check_complete(p: Path) -> None:
    """Refuse a file shorter than its own header says (ezc3d does not return on some).

    The 512-byte header (16-bit words, 1-based): word 1 byte 2 is 0x50; word 2 points per
    frame, word 3 analog values per frame, words 4-5 first and last frame, words 7-8 the scale
    (float32, negative: points stored as floats), word 9 the data's first 512-byte block.
    """
    import struct

    size = p.stat().st_size
    with p.open("rb") as fh:
        head = fh.read(512)
    if len(head) < 512 or head[1] != 0x50:
        raise InvalidInput("{p_name} is not a C3D file (its 512-byte header is missing).",
                           p_name=p.name)
    param_block = head[0]
    with p.open("rb") as fh:
        fh.seek(max(param_block - 1, 0) * 512)
        param_head = fh.read(4)
    if len(param_head) < 4:
        raise InvalidInput("{p_name} is cut short before its parameters; export it again.",
                           p_name=p.name)
    if param_head[3] != 84:  # only Intel byte order is checked further (DEC/MIPS are rare)
        return
    points, analog, first, last = struct.unpack_from("<HHHH", head, 2)
    scale = struct.unpack_from("<f", head, 12)[0]
    data_block = struct.unpack_from("<H", head, 16)[0]
    frames = max(int(last) - int(first) + 1, 0)
    width = 4 if scale < 0 else 2
    need = (max(data_block, 1) - 1) * 512 + frames * (4 * points + analog) * width
    if size < need:
        raise InvalidInput(
            "{p_name} is cut short: its header announces {frames} frames of {points} points "
            "({need} bytes) but the file has {size} bytes; export it again.",
            p_name=p.name, frames=frames, points=points, need=need, size=size
        )


def read_c3d(path: str | os.PathLike[str]) -> C3dData:
    """The points of a C3D file, or InvalidInput saying what is wrong with it."""
    import ezc3d

    p = Path(path)
    if not p.is_file():
        raise InvalidInput("The C3D file {p} does not exist.", p=p)
    _check_complete(p)
    try:
        c3d = ezc3d.c3d(str(p))
    except (RuntimeError, ValueError, IndexError) as exc:
        raise InvalidInput(
            "{p_name} is not a readable C3D file (it may be cut short or of another format).",
            p_name=p.name
        ) from exc
    try:
        params = c3d["parameters"]["POINT"]
        labels = tuple(str(s).strip() for s in params["LABELS"]["value"])
        rate = float(np.ravel(params["RATE"]["value"])[0])
        units = str(params["UNITS"]["value"][0]).strip().lower() if "UNITS" in params else "mm"
        data = np.asarray(c3d["data"]["points"], dtype=np.float64)  # (4, M, N)
        first = int(np.ravel(c3d["header"]["points"]["first_frame"])[0])
    except (KeyError, IndexError, TypeError) as exc:
        raise InvalidInput("{p_name}: the C3D file lacks its POINT labels, rate or data.",
                           p_name=p.name) from exc
    if units not in _UNIT_TO_M:
        raise InvalidInput("{p_name}: unknown C3D point units {units!r} (expected mm, cm or m).",
                           p_name=p.name, units=units)
    if data.ndim != 3 or data.shape[1] != len(labels):
        raise InvalidInput("{p_name}: {labels} point labels but data for {shape}.",
                           p_name=p.name, labels=len(labels), shape=data.shape[1])
    pts = np.transpose(data[:3], (2, 1, 0)) * _UNIT_TO_M[units]
    residual = c3d["data"]["meta_points"]["residuals"] if "meta_points" in c3d["data"] else None
    if residual is not None:
        res = np.asarray(residual, dtype=np.float64)[0].T  # (N, M)
        pts[res < 0] = np.nan
    return C3dData(labels, pts, rate, first)


def write_c3d(
    path: str | os.PathLike[str],
    markers: tuple[str, ...] | list[str],
    points_m: np.ndarray,
    rate_hz: float,
) -> Path:
    """Write (N, M, 3) points in metres to a C3D file (millimetres inside; whole or nothing)."""
    import ezc3d

    from clinic_app.io.atomic import atomic_write

    pts = np.asarray(points_m, dtype=np.float64)
    if pts.ndim != 3 or pts.shape[1] != len(markers) or pts.shape[2] != 3 or not len(pts):
        raise InvalidInput("A C3D needs (frames, {markers} markers, 3) points; got {shape}.",
                           markers=len(markers), shape=pts.shape)  # fmt: skip
    if not rate_hz > 0:
        raise InvalidInput("A C3D needs a positive frame rate.")
    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = [float(rate_hz)]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = list(markers)
    c3d["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    data = np.ones((4, len(markers), len(pts)))
    missing = ~np.isfinite(pts).all(-1)  # (N, M)
    data[:3] = np.transpose(np.nan_to_num(pts) * 1000.0, (2, 1, 0))
    c3d["data"]["points"] = data
    residuals = np.where(missing.T, -1.0, 0.0)[None]  # (1, M, N)
    c3d["data"]["meta_points"] = {"residuals": residuals,
                                  "camera_masks": np.zeros((7, len(markers), len(pts)), bool)}
    target = Path(path)
    with tempfile.TemporaryDirectory() as scratch_dir:
        scratch = Path(scratch_dir) / "points.c3d"  # ezc3d adds .c3d to any other name
        c3d.write(str(scratch))
        with atomic_write(target, "wb") as fh:
            fh.write(scratch.read_bytes())
    return target
