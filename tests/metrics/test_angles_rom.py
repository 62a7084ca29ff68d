"""Joint angles and ranges of motion on motions with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.domain.errors import InvalidInput
from clinic_app.metrics.angles import joint_angles
from clinic_app.metrics.joints import joint_index
from clinic_app.metrics.rom import range_of_motion
from tests.metrics.motions import (
    UP,
    abduction_direction,
    flexion_direction,
    set_arm,
    standing,
)

IDX = joint_index("blazepose33")


def _rotate_about_y(j: np.ndarray, deg: float) -> np.ndarray:
    a = np.radians(deg)
    r = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    centre = np.nanmean(j[:, [23, 24]], axis=1, keepdims=True)
    return (j - centre) @ r.T + centre


@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize("turn_deg", [0.0, 35.0, -70.0])
def test_arm_raised_sideways_to_90_gives_abduction_90(side: str, turn_deg: float) -> None:
    n = 60
    j = standing(n)
    set_arm(j, side, abduction_direction(side, np.full(n, 90.0)))
    j = _rotate_about_y(j, turn_deg)  # the person turned: the angle is relative to the trunk
    rom = range_of_motion(joint_angles(j, IDX)[f"{side}_shoulder_abduction"])
    assert rom.high_deg == pytest.approx(90.0, abs=2.0)
    assert rom.n_frames == n


def test_abduction_sweep_gives_its_range_and_the_other_arm_rests() -> None:
    n = 200
    sweep = np.linspace(10.0, 150.0, n)
    j = standing(n)
    set_arm(j, "left", abduction_direction("left", sweep))
    angles = joint_angles(j, IDX)
    rom = range_of_motion(angles["left_shoulder_abduction"])
    assert rom.low_deg == pytest.approx(np.percentile(sweep, 5), abs=1.0)
    assert rom.high_deg == pytest.approx(np.percentile(sweep, 95), abs=1.0)
    assert range_of_motion(angles["right_shoulder_abduction"]).range_deg == pytest.approx(0, abs=1)


def test_forward_raise_is_flexion_not_abduction_and_elbow_bend_is_measured() -> None:
    n = 40
    j = standing(n)
    set_arm(j, "right", flexion_direction(np.full(n, 90.0)), elbow_flex_deg=60.0)
    set_arm(j, "left", flexion_direction(np.full(n, -30.0)))  # extension behind the body
    a = joint_angles(j, IDX)
    assert np.nanmedian(a["right_shoulder_flexion"]) == pytest.approx(90.0, abs=1.0)
    assert np.all(np.isnan(a["right_shoulder_abduction"]))  # arm along the frontal axis
    assert np.nanmedian(a["right_elbow_flexion"]) == pytest.approx(60.0, abs=1.0)
    assert np.nanmedian(a["left_shoulder_flexion"]) == pytest.approx(-30.0, abs=1.0)
    assert np.nanmedian(a["left_elbow_flexion"]) == pytest.approx(0.0, abs=1.0)


def test_hip_and_knee_flexion_of_a_raised_knee() -> None:
    n = 30
    j = standing(n)
    hip, knee, ankle = j[:, 23], j[:, 25], j[:, 27]
    thigh = np.linalg.norm(knee - hip, axis=1, keepdims=True)
    shank = np.linalg.norm(ankle - knee, axis=1, keepdims=True)
    # thigh forward and horizontal (hip flexion 90), shank hanging down (knee flexion 90)
    j[:, 25] = hip + thigh * np.array([0.0, 0.0, -1.0])
    j[:, 27] = j[:, 25] - UP * shank
    a = joint_angles(j, IDX)
    assert np.median(a["left_hip_flexion"]) == pytest.approx(90.0, abs=1.0)
    assert np.median(a["left_knee_flexion"]) == pytest.approx(90.0, abs=1.0)
    assert np.median(a["right_knee_flexion"]) == pytest.approx(0.0, abs=1.0)


def test_rom_ignores_outliers_and_needs_enough_frames() -> None:
    rng = np.random.default_rng(1)
    a = rng.uniform(20, 80, 1000)
    a[:10] = 400.0  # 1 % mis-reconstructed frames
    rom = range_of_motion(a)
    assert 75 < rom.high_deg < 80 and 20 < rom.low_deg < 25
    few = range_of_motion(np.array([10.0, 20.0, np.nan]))
    assert np.isnan(few.range_deg) and few.n_frames == 2
    masked = range_of_motion(a, valid=np.arange(1000) >= 10)
    assert masked.n_frames == 990 and masked.high_deg < 80


def test_kinect_and_unknown_conventions() -> None:
    assert joint_index("kinect_v2")["left_wrist"] == 6
    with pytest.raises(InvalidInput, match="Unknown skeleton convention"):
        joint_index("no-such-skeleton")
