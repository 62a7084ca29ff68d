"""The who-is-who pictures: the head is pixelated, the rest of the picture is left as it is."""

from __future__ import annotations

import numpy as np

from clinic_app.geometry.conventions import get_convention
from clinic_app.services.who_is_who import pixelate_faces


def test_the_head_is_pixelated_and_nothing_else_changes() -> None:
    conv = get_convention("blazepose33")
    rng = np.random.default_rng(3)
    image = rng.integers(0, 256, (160, 120, 3), dtype=np.uint8)
    kp = np.full((33, 2), np.nan)
    kp[conv.index("nose")] = (60, 30)
    kp[conv.index("left_eye")] = (64, 26)
    kp[conv.index("right_eye")] = (56, 26)
    kp[conv.index("left_shoulder")] = (80, 60)
    kp[conv.index("right_shoulder")] = (40, 60)
    conf = np.where(np.isfinite(kp[:, 0]), 0.9, 0.0)
    out = pixelate_faces(image, kp, conf, "blazepose33")
    changed = np.any(out != image, axis=2)
    ys, xs = np.nonzero(changed)
    assert changed.sum() > 400  # the head region (about 32 px wide) is replaced
    assert 40 <= xs.min() and xs.max() <= 80 and ys.max() <= 50  # ... and only the head
    head = out[ys.min():ys.max() + 1, xs.min():xs.max() + 1]
    # coarse blocks: far fewer distinct colours than the random pixels it replaced
    assert len(np.unique(head.reshape(-1, 3), axis=0)) < 0.1 * head.shape[0] * head.shape[1]
    np.testing.assert_array_equal(out[100:], image[100:])
    # nobody's head seen: the picture is unchanged
    hidden = pixelate_faces(image, kp, np.zeros(33), "blazepose33")
    np.testing.assert_array_equal(hidden, image)
