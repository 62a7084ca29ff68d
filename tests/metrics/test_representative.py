"""Representative frames for the report's snapshots."""

from __future__ import annotations

import numpy as np

from clinic_app.metrics.representative import representative_frames
from tests.metrics.motions import abduction_direction, set_arm, standing


def test_highest_arm_and_spread_frames() -> None:
    n = 90
    j = standing(n)
    angle = np.full(n, 20.0)
    angle[61] = 150.0  # the arm goes up once
    set_arm(j, "right", abduction_direction("right", angle))
    picks = representative_frames(np.arange(n), j, "blazepose33", count=3)
    assert 61 in picks and len(picks) == 3 and picks == sorted(picks)
    assert representative_frames(np.arange(0), j[:0], "blazepose33") == []
    assert len(representative_frames(np.arange(2), j[:2], "blazepose33", count=3)) == 2
