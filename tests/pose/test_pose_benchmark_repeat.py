"""`bench pose --repeat`: the median run is reported, with every run beside it."""

from __future__ import annotations

from clinic_app.benchmarks.pose import _print_repeats, median_run


def _run(fps: float, cpu: float, digest: str = "a") -> dict:
    return {"fps_pipeline": fps, "fps_end_to_end": fps - 2, "cpu_ms_per_frame": cpu,
            "series_sha256": digest, "load_average": [1.0, 1.0, 1.0], "frames": 100}


def test_the_median_run_by_loop_fps_is_reported_with_every_run() -> None:
    runs = [_run(31.0, 55.0), _run(26.0, 64.0), _run(44.0, 40.0), _run(29.0, 60.0),
            _run(35.0, 50.0)]
    figures = median_run(runs)
    assert figures["fps_pipeline"] == 31.0
    assert figures["cpu_ms_per_frame"] == 55.0
    assert [r["fps_pipeline"] for r in figures["repeats"]] == [31.0, 26.0, 44.0, 29.0, 35.0]


def test_an_even_count_reports_the_slower_middle_run_and_one_run_has_no_repeats() -> None:
    assert median_run([_run(30.0, 1), _run(20.0, 2), _run(40.0, 3), _run(25.0, 4)]
                      )["fps_pipeline"] == 25.0
    single = median_run([_run(33.0, 50.0)])
    assert single["fps_pipeline"] == 33.0 and "repeats" not in single


def test_the_summary_counts_runs_at_the_target_and_flags_different_series(capsys) -> None:
    _print_repeats(median_run([_run(31.0, 55.0), _run(26.0, 64.0), _run(44.0, 40.0, "b")]
                              )["repeats"])
    out = capsys.readouterr().out
    assert "26.0 / 31.0 / 44.0" in out
    assert "runs at or above it: 2 of 3" in out
    assert "DIFFERENT between runs" in out
