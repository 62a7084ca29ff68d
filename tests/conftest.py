"""Shared test set-up: offscreen Qt, a private app home, and the reference data in ../shared."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

# Before anything can load Qt: no screen on the test machines.
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
os.environ.setdefault("MPLBACKEND", "Agg")

REPO_ROOT = Path(__file__).resolve().parents[1]
SHARED_DATA = REPO_ROOT.parent / "shared" / "data"


@pytest.fixture(autouse=True)
def _private_app_home(tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch):
    """Every test gets its own CLINIC_APP_HOME, so no test touches a real user's files."""
    home = tmp_path_factory.mktemp("clinic_home")
    monkeypatch.setenv("CLINIC_APP_HOME", str(home))
    monkeypatch.delenv("CLINIC_DB_URL", raising=False)
    yield home


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """../shared/data (real recordings made by others), read in place; skip where absent."""
    if not SHARED_DATA.is_dir():
        pytest.skip(f"reference data not found at {SHARED_DATA} (../shared is absent)")
    return SHARED_DATA


def shared_file(relative: str) -> Path:
    """A file under ../shared/data, or skip the test with a clear message."""
    path = SHARED_DATA / relative
    if not path.is_file():
        pytest.skip(f"reference file {relative} not found under {SHARED_DATA}")
    return path
