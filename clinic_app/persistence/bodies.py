"""The body model's parameters of a track's frames (CRMH: SMPL), stored beside its skeletons.

One payload per raw skeleton chunk that has them (`skeleton_chunks.body_payload`): little-endian
int32 frames (n), then float32 (n, BODY_PARAMS + 4) rows (the parameters, the scale and the
translation that placed the body; domain.skeleton.TrackChunk.body), zlib-compressed. About 1 KB
per person and frame before compression: the mesh itself (6890 vertices) is rebuilt from them
when it is asked for, never stored.
"""

from __future__ import annotations

import zlib

import numpy as np

from clinic_app.domain.errors import DatabaseError, InvalidInput
from clinic_app.domain.skeleton import BODY_PARAMS

ROW = BODY_PARAMS + 4


def check(body: np.ndarray | None, n_frames: int, track_id: int) -> np.ndarray | None:
    """`body` as (n_frames, ROW) float32, or InvalidInput naming the track."""
    if body is None:
        return None
    arr = np.asarray(body, dtype=np.float32)
    if arr.shape != (n_frames, ROW):
        raise InvalidInput("Track {track_id}'s body parameters have shape {shape}, not "
                           "({n_frames}, {row}); nothing was stored.",
                           track_id=track_id, shape=arr.shape, n_frames=n_frames, row=ROW)
    return arr


def encode(frames: np.ndarray, body: np.ndarray) -> bytes:
    raw = np.asarray(frames, "<i4").tobytes() + np.asarray(body, "<f4").tobytes()
    return zlib.compress(raw, 6)


def decode(payload: bytes, n_frames: int) -> tuple[np.ndarray, np.ndarray]:
    """(frames (n,) int32, body (n, ROW) float32) of one stored payload."""
    try:
        raw = zlib.decompress(payload)
    except zlib.error as exc:
        raise DatabaseError("A stored body payload is damaged; process the recording again "
                            "to rebuild its meshes.") from exc
    if len(raw) != n_frames * 4 * (1 + ROW):
        raise DatabaseError("A stored body payload has the wrong size; process the recording "
                            "again to rebuild its meshes.")
    frames = np.frombuffer(raw, "<i4", n_frames).astype(np.int32)
    body = np.frombuffer(raw, "<f4", n_frames * ROW, offset=4 * n_frames)
    return frames, body.reshape(n_frames, ROW).astype(np.float32)
