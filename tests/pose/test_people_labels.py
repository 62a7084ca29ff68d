"""The by-eye labels of the reference clips: well formed, and true to the files they describe."""

from __future__ import annotations

import json

import numpy as np
import pytest

from clinic_app.benchmarks.labels import (
    LABELS_PATH,
    SHARED_DATA,
    clip_by_name,
    load_labels,
)
from clinic_app.domain.errors import InvalidInput


def test_every_clip_has_its_child_or_adult_and_boxes_inside_the_frame() -> None:
    clips = load_labels()
    assert {c.name for c in clips} >= {"as", "bs", "ce", "mfs", "ms", "sac", "sq",
                                       "single_cam01", "single_cam02", "multi_cam01"}
    for clip in clips:
        therapy = clip.file.startswith("mmasd/")
        assert clip.is_therapy == therapy, clip.name
        if therapy:
            assert len(clip.with_role("child")) == 1, clip.name
        for person in clip.people:
            for a, b in person.visible:
                assert 0 <= a <= b < clip.frames, (clip.name, person.id)
            for frame in (0, clip.frames // 2, clip.frames - 1):
                x0, y0, x1, y1 = person.box_at(frame)
                assert -1 <= x0 < x1 <= clip.width + 1, (clip.name, person.id)
                assert -1 <= y0 < y1 <= clip.height + 1, (clip.name, person.id)


def test_boxes_are_interpolated_between_key_frames_and_held_outside() -> None:
    child = clip_by_name("as").with_role("child")[0]
    first, last = child.keys[0], child.keys[-1]
    np.testing.assert_allclose(child.box_at(-5), first[1:])
    np.testing.assert_allclose(child.box_at(500), last[1:])
    mid = (child.keys[0, 0] + child.keys[1, 0]) / 2
    np.testing.assert_allclose(child.box_at(int(mid)), (child.keys[0, 1:] + child.keys[1, 1:]) / 2)


def test_a_malformed_label_file_is_refused_with_a_sentence(tmp_path) -> None:
    data = json.loads(LABELS_PATH.read_text())
    data["clips"][0]["people"][0]["role"] = "parent"
    bad = tmp_path / "labels.json"
    bad.write_text(json.dumps(data))
    with pytest.raises(InvalidInput, match="roles must be among"):
        load_labels(bad)


def test_labels_match_the_frame_counts_and_sizes_of_the_files() -> None:
    if not SHARED_DATA.is_dir():
        pytest.skip(f"the shared reference data is not at {SHARED_DATA}")
    import cv2

    for clip in load_labels():
        cap = cv2.VideoCapture(str(clip.path()))
        n, shape = 0, None
        while True:
            ok, frame = cap.read()
            if not ok:
                break
            n, shape = n + 1, frame.shape
        cap.release()
        assert n == clip.frames, clip.name
        assert shape is not None and shape[:2] == (clip.height, clip.width), clip.name
