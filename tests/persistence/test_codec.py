"""The skeleton array codec: exact round trips, compact sizes, and refusal of bad payloads."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clinic_app.persistence import codec


def arrays(n: int, j: int = 33, seed: int = 0) -> codec.ChunkArrays:
    rng = np.random.default_rng(seed)
    valid = rng.random(n) > 0.3
    joints = rng.normal(size=(n, j, 3)).astype(np.float32)
    joints[~valid] = np.nan
    return codec.ChunkArrays(
        frames=np.arange(100, 100 + n, dtype=np.int32),
        joints_3d=joints,
        keypoints_2d=rng.normal(size=(n, j, 2)).astype(np.float32),
        confidences=rng.random((n, j)).astype(np.float32),
        boxes=rng.random((n, 4)).astype(np.float32),
        valid=valid,
    )


@pytest.mark.parametrize("name", codec.CODECS)
@pytest.mark.parametrize("n", [1, 7, 8, 9, 301])
def test_round_trip_is_bit_exact(name, n):
    a = arrays(n)
    payload = codec.encode(a, name)
    b = codec.decode(payload, name, n, 33)
    for field in ("frames", "joints_3d", "keypoints_2d", "confidences", "boxes", "valid"):
        x, y = getattr(a, field), getattr(b, field)
        assert x.shape == y.shape and x.dtype == y.dtype, field
        assert x.tobytes() == y.tobytes(), field  # NaN included, bit for bit


def test_sizes_per_person_frame():
    n = 300
    raw = codec.encode(arrays(n), codec.CODEC_RAW)
    assert len(raw) == codec.payload_size(n, 33)
    assert len(raw) / n < 813  # 812 bytes + 1 bit per person-frame for 33 joints
    assert len(codec.encode(arrays(n), codec.CODEC_ZLIB)) < len(raw)


def test_no_pickle_and_bad_payloads_are_refused():
    payload = codec.encode(arrays(10), codec.CODEC_RAW)
    assert not payload.startswith(b"\x80")  # not a pickle stream
    with pytest.raises(ValueError, match="expected"):
        codec.decode(payload[:-5], codec.CODEC_RAW, 10, 33)
    with pytest.raises(ValueError, match="unknown"):
        codec.decode(payload, "pickle", 10, 33)


def test_wrong_shapes_name_the_array():
    a = arrays(5)
    a.boxes = a.boxes[:, :3]
    with pytest.raises(ValueError, match="boxes"):
        codec.encode(a)


@settings(max_examples=40, deadline=None)
@given(n=st.integers(0, 40), j=st.integers(1, 40), seed=st.integers(0, 2**32 - 1),
       name=st.sampled_from(codec.CODECS))
def test_round_trip_any_bit_pattern(n, j, seed, name):
    """Arbitrary float32 bits (NaN payloads, infinities, subnormals) come back unchanged."""
    rng = np.random.default_rng(seed)

    def bits(*shape: int) -> np.ndarray:
        return rng.integers(0, 2**32, size=shape, dtype=np.uint32).view(np.float32)

    a = codec.ChunkArrays(
        frames=rng.integers(-2**31, 2**31 - 1, size=n, dtype=np.int32),
        joints_3d=bits(n, j, 3), keypoints_2d=bits(n, j, 2), confidences=bits(n, j),
        boxes=bits(n, 4), valid=rng.random(n) > 0.5,
    )
    b = codec.decode(codec.encode(a, name), name, n, j)
    for field in ("frames", "joints_3d", "keypoints_2d", "confidences", "boxes", "valid"):
        assert getattr(a, field).tobytes() == getattr(b, field).tobytes(), field


def test_crafted_payloads_are_refused_before_decoding():
    """Codec, shape and decompressed size are checked first; a zlib bomb stops at its shape."""
    import resource
    import zlib

    bomb = zlib.compress(b"\0" * (200 * 1024 * 1024), 9)  # 200 MB of zeros in ~200 KB
    assert len(bomb) < 1024 * 1024
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    with pytest.raises(ValueError, match="beyond"):
        codec.decode(bomb, codec.CODEC_ZLIB, 10, 33)
    grown_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before
    assert grown_kb < 50 * 1024  # not the 200 MB the bomb holds
    rng = np.random.default_rng(3)
    with pytest.raises(ValueError, match="not valid zlib"):
        codec.decode(rng.bytes(5000), codec.CODEC_ZLIB, 4, 33)
    with pytest.raises(ValueError, match="unknown skeleton codec"):
        codec.decode(b"", "pickle", 4, 33)
    with pytest.raises(ValueError, match="out of bounds"):
        codec.decode(b"", codec.CODEC_RAW, 2**40, 33)
    with pytest.raises(ValueError, match="out of bounds"):
        codec.decode(b"", codec.CODEC_RAW, 4, 0)
    with pytest.raises(ValueError, match="expected"):
        codec.decode(rng.bytes(100), codec.CODEC_RAW, 4, 33)
