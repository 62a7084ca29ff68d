"""A made-up SMPL model (see smpl_maker) in a model folder, shared by the CRMH tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.pose.crmh.smpl_maker import make_smpl_arrays, write_crmh_models, write_smpl_pkl


@pytest.fixture(scope="session")
def smpl_arrays() -> dict[str, object]:
    return make_smpl_arrays()


@pytest.fixture(scope="session")
def smpl_pkl(tmp_path_factory: pytest.TempPathFactory, smpl_arrays) -> Path:
    return write_smpl_pkl(tmp_path_factory.mktemp("smpl") / "SMPL_NEUTRAL.pkl", smpl_arrays)


@pytest.fixture(scope="session")
def crmh_models(tmp_path_factory: pytest.TempPathFactory, smpl_pkl: Path) -> Path:
    """A model folder with crmh_smpl.npz (made-up body, made-up regressors and mean) and no
    checkpoint: enough for the backend with random weights."""
    return write_crmh_models(tmp_path_factory.mktemp("crmh_models"), smpl_pkl)
