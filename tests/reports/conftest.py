"""A clinic database holding a child's processed history, for the report and CLI tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.conftest import shared_file


@pytest.fixture
def history(database, tmp_path: Path):
    """(database, session days): five processed sessions of C017, the third one poor."""
    from tests.reports.clinic_data import build_history

    videos = [shared_file(f"pose2sim/{name}") for name in
              ("single_cam01.mp4", "single_cam02.mp4", "multi_cam01.mp4")]
    days = build_history(database, tmp_path, videos)
    return database, days
