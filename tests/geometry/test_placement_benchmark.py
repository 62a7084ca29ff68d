"""The placement benchmark's simulation on the real CMU clip, on a few frames (the paper's claim)."""

from __future__ import annotations

import argparse

import pytest

from clinic_app.benchmarks import placement as bench
from tests.conftest import shared_file


def test_one_focal_pushes_children_back_and_the_height_methods_do_not() -> None:
    clip = shared_file("cmu_bvh/131_01.bvh")
    b = bench.measure(clip, stride=100, heights_m=(1.05, 1.75), depths_m=(2.2,))
    assert not b.fit.inliers[-1]  # the mislabelled calibration sample is rejected
    assert b.fit.r2 > 0.99
    child = {m: b.results[(m, 1.05, 2.2)] for m in bench.METHODS}
    adult = {m: b.results[(m, 1.75, 2.2)] for m in bench.METHODS}
    assert child["crmh"][1] > 1.0  # one f: a 1.05 m child lands more than a metre too far
    assert abs(child["crmh-p"][1]) < 0.15  # f(height) puts it back at the right depth
    assert child["crmh-p+lat"][2] < child["crmh-p"][2]  # lateral offsets with the camera's f
    assert child["metric-height"][0] < 0.15
    assert adult["crmh"][0] < 0.15 and adult["metric-height"][0] < 0.1


def test_cli_entry_prints_the_table(capsys: pytest.CaptureFixture[str]) -> None:
    clip = shared_file("cmu_bvh/131_01.bvh")
    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    args = parser.parse_args(["--bvh", str(clip), "--stride", "200"])
    assert bench.run(args) == 0
    out = capsys.readouterr().out
    assert (
        "zone (1.9-2.5)" in out and "metric-height" in out and "mislabelled sample rejected" in out
    )
    missing = parser.parse_args(["--bvh", "/nonexistent/clip.bvh"])
    assert bench.run(missing) == 2


def test_a_retargeted_child_has_the_childs_bone_lengths() -> None:
    """The CMU clip scaled to a 0.85-1.20 m child: placed with the recorded height, every method
    gives the bones the child's lengths (within 5 % on average); at the regressor's adult size
    they would be 40-100 % too long."""
    b = bench.measure(shared_file("cmu_bvh/131_01.bvh"), stride=40, heights_m=(1.05,),
                      depths_m=(2.2,))
    for height in bench.BONE_HEIGHTS_M:
        for m in bench.METHODS:
            mean_own, _ = b.bones[(m, height, False, True)]
            mean_adult, _ = b.bones[(m, height, False, False)]
            assert mean_own < 0.05, (m, height, mean_own)
            assert mean_adult > 0.3
            # with a child's proportions a uniform scale cannot fit every bone, but it is
            # much nearer than the adult body
            assert b.bones[(m, height, True, True)][0] < 0.5 * b.bones[(m, height, True, False)][0]


def test_every_bone_of_the_stored_retargeted_child_is_within_5_percent() -> None:
    """The CMU clip scaled uniformly to a 0.85-1.20 m child, placed at the recorded height: in
    the filtered series processing stores, every bone's median length is within 5 % of the
    child's. Per frame the regressor's joint noise lengthens the 5-10 cm bones (neck, head) by
    up to 6-7 %: a bias of the noise (module docstring of the benchmark), not of the scale."""
    b = bench.measure(shared_file("cmu_bvh/131_01.bvh"), heights_m=(1.05,), depths_m=(2.2,))
    raw_worst = []
    for height in bench.BONE_HEIGHTS_M:
        for m in bench.METHODS:
            mean, worst = b.bones_filtered[(m, height, False)]
            assert worst < 0.05, (m, height, worst, b.worst_bone[(m, height, False, True)])
            assert mean < 0.02
            raw_worst.append(b.bones[(m, height, False, True)][1])
    assert max(raw_worst) > 0.05  # what the filter removes: the per-frame noise's bias
