"""The skeleton array codec: one chunk of one track as a compact binary payload, never pickle.

Layout of a payload for n frames of J joints (all little-endian, in this order):

    frames        int32   (n,)
    joints_3d     float32 (n, J, 3)   metres, camera frame
    keypoints_2d  float32 (n, J, 2)   px
    confidences   float32 (n, J)      0..1
    boxes         float32 (n, 4)      xyxy px
    valid         bits    ceil(n/8)   np.packbits of the (n,) bool mask

That is 4 + 24 J + 16 bytes plus one bit per frame: 812 bytes per person-frame for J = 33
(BlazePose), under the 1 KB target uncompressed. Codec "f32" (the default) stores it raw: the
fastest to write and read. Codec "f32z" byte-shuffles the 4-byte words (all first bytes, then
all second bytes..., as Blosc does: exponents sit together and deflate well) and compresses
with zlib level 1: about 20 % smaller on jittery real-valued data, about 3x slower to write.
The shape (n, J) and the dtype are stored in their own columns beside the payload.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass

import numpy as np

CODEC_RAW = "f32"
CODEC_ZLIB = "f32z"
CODECS = (CODEC_RAW, CODEC_ZLIB)
ZLIB_LEVEL = 1


@dataclass
class ChunkArrays:
    """The arrays of one chunk, in the shapes of SkeletonSeries."""

    frames: np.ndarray  # (n,) int32
    joints_3d: np.ndarray  # (n, J, 3) float32
    keypoints_2d: np.ndarray  # (n, J, 2) float32
    confidences: np.ndarray  # (n, J) float32
    boxes: np.ndarray  # (n, 4) float32
    valid: np.ndarray  # (n,) bool

    @property
    def n_frames(self) -> int:
        return int(self.frames.shape[0])

    @property
    def n_joints(self) -> int:
        return int(self.joints_3d.shape[1])


def check_shapes(arrays: ChunkArrays) -> tuple[int, int]:
    """(n, J) of a chunk, or ValueError naming the array whose shape is wrong."""
    frames = np.asarray(arrays.frames)
    if frames.ndim != 1:
        raise ValueError(f"frames must be 1-D, got shape {frames.shape}")
    n = frames.shape[0]
    j3 = np.asarray(arrays.joints_3d)
    if j3.ndim != 3 or j3.shape[0] != n or j3.shape[2] != 3:
        raise ValueError(f"joints_3d must be ({n}, J, 3), got {j3.shape}")
    j = j3.shape[1]
    expected = {
        "keypoints_2d": (n, j, 2),
        "confidences": (n, j),
        "boxes": (n, 4),
        "valid": (n,),
    }
    for name, shape in expected.items():
        got = np.shape(getattr(arrays, name))
        if tuple(got) != shape:
            raise ValueError(f"{name} must be {shape}, got {tuple(got)}")
    return n, j


def encode(arrays: ChunkArrays, codec: str = CODEC_ZLIB) -> bytes:
    """The payload of a chunk (layout in the module docstring)."""
    if codec not in CODECS:
        raise ValueError(f"unknown skeleton codec {codec!r}")
    check_shapes(arrays)
    parts = [
        np.ascontiguousarray(arrays.frames, dtype="<i4").tobytes(),
        np.ascontiguousarray(arrays.joints_3d, dtype="<f4").tobytes(),
        np.ascontiguousarray(arrays.keypoints_2d, dtype="<f4").tobytes(),
        np.ascontiguousarray(arrays.confidences, dtype="<f4").tobytes(),
        np.ascontiguousarray(arrays.boxes, dtype="<f4").tobytes(),
        np.packbits(np.asarray(arrays.valid, dtype=bool)).tobytes(),
    ]
    if codec == CODEC_RAW:
        return b"".join(parts)
    words = np.frombuffer(b"".join(parts[:-1]), dtype=np.uint8).reshape(-1, 4)
    return zlib.compress(np.ascontiguousarray(words.T).tobytes() + parts[-1], ZLIB_LEVEL)


def payload_size(n: int, j: int) -> int:
    """Uncompressed bytes of a chunk of n frames of j joints."""
    return 4 * n + 4 * n * j * 3 + 4 * n * j * 2 + 4 * n * j + 4 * n * 4 + (n + 7) // 8


#: Bounds of a stored chunk's shape: a crafted row cannot ask for gigabytes (a chunk is at
#: most a few thousand frames; the largest skeleton convention has 33 joints).
MAX_CHUNK_FRAMES = 1_000_000
MAX_JOINTS = 256


def _inflate(payload: bytes, expected: int) -> bytes:
    """zlib payload inflated to at most `expected` bytes: a zlib bomb stops there."""
    try:
        inflater = zlib.decompressobj()
        out = inflater.decompress(payload, expected)
        if inflater.unconsumed_tail or not inflater.eof:
            raise ValueError(f"skeleton chunk inflates beyond the {expected} bytes of its shape")
    except zlib.error as exc:
        raise ValueError(f"skeleton chunk is not valid zlib data: {exc}") from None
    return out


def decode(payload: bytes, codec: str, n: int, j: int) -> ChunkArrays:
    """The arrays of a payload of n frames of j joints (read-only views where possible).

    Everything is checked before any array is built (ValueError naming what is wrong): the
    codec, the shape within bounds, and the decompressed size, which may never exceed what
    the shape needs (a 2 MB zlib bomb cannot grow into gigabytes).
    """
    if codec not in CODECS:
        raise ValueError(f"unknown skeleton codec {codec!r}")
    if not (isinstance(n, int) and isinstance(j, int) and 0 <= n <= MAX_CHUNK_FRAMES
            and 1 <= j <= MAX_JOINTS):
        raise ValueError(f"skeleton chunk shape {n!r} frames x {j!r} joints is out of bounds")
    if not isinstance(payload, (bytes, bytearray, memoryview)):
        raise ValueError("skeleton chunk payload is not bytes")
    expected = payload_size(n, j)
    if codec == CODEC_ZLIB:
        shuffled = _inflate(bytes(payload), expected)
        if len(shuffled) != expected:
            raise ValueError(f"skeleton chunk holds {len(shuffled)} bytes, expected {expected} "
                             f"for {n} frames x {j} joints")
        n_words = (len(shuffled) - (n + 7) // 8) // 4
        planes = np.frombuffer(shuffled, dtype=np.uint8, count=n_words * 4).reshape(4, n_words)
        raw = np.ascontiguousarray(planes.T).tobytes() + shuffled[n_words * 4:]
    else:
        raw = bytes(payload)
    if len(raw) != payload_size(n, j):
        raise ValueError(
            f"skeleton chunk holds {len(raw)} bytes, expected {payload_size(n, j)} for "
            f"{n} frames x {j} joints"
        )
    offset = 0

    def take(dtype: str, count: int, shape: tuple[int, ...]) -> np.ndarray:
        nonlocal offset
        arr = np.frombuffer(raw, dtype=dtype, count=count, offset=offset).reshape(shape)
        offset += arr.nbytes
        return arr

    frames = take("<i4", n, (n,))
    joints = take("<f4", n * j * 3, (n, j, 3))
    kp = take("<f4", n * j * 2, (n, j, 2))
    conf = take("<f4", n * j, (n, j))
    boxes = take("<f4", n * 4, (n, 4))
    bits = np.frombuffer(raw, dtype=np.uint8, count=(n + 7) // 8, offset=offset)
    valid = np.unpackbits(bits, count=n).astype(bool)
    return ChunkArrays(frames, joints, kp, conf, boxes, valid)


def concatenate(chunks: list[ChunkArrays], j: int) -> ChunkArrays:
    """Chunks (already in frame order) as one set of arrays; empty arrays for no chunks."""
    if not chunks:
        return ChunkArrays(
            np.zeros(0, np.int32),
            np.zeros((0, j, 3), np.float32),
            np.zeros((0, j, 2), np.float32),
            np.zeros((0, j), np.float32),
            np.zeros((0, 4), np.float32),
            np.zeros(0, bool),
        )
    return ChunkArrays(
        *(np.concatenate([getattr(c, name) for c in chunks]) for name in (
            "frames", "joints_3d", "keypoints_2d", "confidences", "boxes", "valid"
        ))
    )
