"""Fuzz-style: every command's arguments drawn from awkward values (hypothesis); each command
line exits 0 or 2 with a sentence, never a traceback, and a refusal changes no row.

The templates and the pool of values are clinic_app.benchmarks.robustness's (the same cases
`clinic-app bench robustness` counts). Bounded in time: a fixed number of examples, each a
command run in this process on a real SQLite file with a real (tiny) imported video.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from clinic_app.benchmarks import robustness


@pytest.fixture(scope="module")
def clinic(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fuzz_clinic")
    return robustness.build_clinic(Path(folder))


@settings(max_examples=120, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(data=st.data(), template=st.sampled_from(robustness.TEMPLATES))
def test_every_command_line_is_handled(clinic, data, template):
    db_file, paths = clinic
    if template[0] == "process":  # the model on a video is another suite's; bad ids only
        template = tuple("{BADID}" if p == "{ID}" else p for p in template)
    argv = robustness.fill(template, lambda pool: data.draw(st.sampled_from(pool)), paths)
    argv = tuple(data.draw(st.sampled_from(("0", "-1", str(2**64), "x")))
                 if a == "{BADID}" else a for a in argv)
    outcome = robustness.run_case(db_file, argv)
    assert not outcome.lost, (argv, "the database or the recording was destroyed")
    assert "Traceback" not in outcome.stderr, (argv, outcome.stderr[-2000:])
    assert outcome.code in (0, 2), (argv, outcome.code, outcome.stderr[-500:])
    if outcome.code != 0:
        assert not outcome.changed, (argv, "a refusal changed the database")


def test_the_bench_counts_cases(clinic, capsys):
    import argparse

    assert robustness.run(argparse.Namespace(cases=len(robustness.TEMPLATES), seed=1,
                                             show=5)) == 0
    out = capsys.readouterr().out
    assert f"{len(robustness.TEMPLATES)} cases tried" in out and " 0 failed" in out
