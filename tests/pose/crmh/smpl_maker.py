"""A structurally valid SMPL-format model made up by the tests (the real one is licensed).

6890 vertices shaped like a standing body about 1.7 m tall, the 24 joints of SMPL's kinematic
tree, a sparse joint regressor (each joint the mean of nearby vertices), skinning weights on the
nearest joints, small shape and pose blend shapes, 13776 faces. Written as the official .pkl is
(a pickle whose arrays are chumpy objects, the regressor a scipy sparse matrix) and as .npz.
"""

from __future__ import annotations

import pickle
import sys
import types
from pathlib import Path

import numpy as np
import scipy.sparse

from clinic_app.geometry.joint_sets import SMPL_PARENTS

#: Rough rest positions of SMPL's 24 joints (m, y up, x to the body's left), T-pose-like.
JOINT_POSITIONS = np.array([
    [0.0, 0.0, 0.0], [0.09, -0.08, 0.0], [-0.09, -0.08, 0.0], [0.0, 0.1, 0.0],
    [0.1, -0.45, 0.0], [-0.1, -0.45, 0.0], [0.0, 0.25, 0.0], [0.1, -0.85, 0.0],
    [-0.1, -0.85, 0.0], [0.0, 0.3, 0.0], [0.12, -0.9, 0.1], [-0.12, -0.9, 0.1],
    [0.0, 0.5, 0.0], [0.08, 0.45, 0.0], [-0.08, 0.45, 0.0], [0.0, 0.6, 0.0],
    [0.18, 0.45, 0.0], [-0.18, 0.45, 0.0], [0.45, 0.45, 0.0], [-0.45, 0.45, 0.0],
    [0.7, 0.45, 0.0], [-0.7, 0.45, 0.0], [0.78, 0.45, 0.0], [-0.78, 0.45, 0.0],
])


def make_smpl_arrays(seed: int = 0) -> dict[str, object]:
    rng = np.random.default_rng(seed)
    owner = rng.integers(0, 24, 6890)
    v = JOINT_POSITIONS[owner] + rng.normal(0.0, 0.04, (6890, 3))
    rows, cols = [], []
    for k in range(24):
        near = np.argsort(np.linalg.norm(v - JOINT_POSITIONS[k], axis=1))[:12]
        rows += [k] * len(near)
        cols += near.tolist()
    jreg = scipy.sparse.csc_matrix((np.full(len(rows), 1.0 / 12), (rows, cols)), shape=(24, 6890))
    dist = np.linalg.norm(v[:, None, :] - JOINT_POSITIONS[None], axis=2)
    weights = np.exp(-dist / 0.05)
    weights[dist > np.sort(dist, axis=1)[:, 2:3]] = 0.0  # the three nearest joints
    weights /= weights.sum(1, keepdims=True)
    return {
        "v_template": v,
        "shapedirs": rng.normal(0.0, 0.01, (6890, 3, 10)),
        "posedirs": rng.normal(0.0, 0.002, (6890, 3, 207)).astype(np.float32),
        "J_regressor": jreg,
        "weights": weights,
        "kintree_table": np.array([[2**32 - 1] + list(SMPL_PARENTS[1:]), list(range(24))],
                                  dtype=np.int64),
        # every vertex in some face (as in SMPL), so mesh readers keep them all
        "f": rng.permutation(np.resize(np.arange(6890), 13776 * 3)).reshape(13776, 3)
        .astype(np.uint32),
        "bs_type": "lrotmin",
        "bs_style": "lbs",
    }


def write_smpl_pkl(path: Path, arrays: dict[str, object]) -> Path:
    """Pickle as the official file: v_template, shapedirs, posedirs as chumpy.ch.Ch objects."""
    ch = types.ModuleType("chumpy.ch")

    class Ch:  # what chumpy's arrays pickle as: an object whose state holds the data in `x`
        def __init__(self, x: np.ndarray) -> None:
            self.x = x
            self._dirty_vars = set()

    Ch.__module__ = "chumpy.ch"
    Ch.__qualname__ = "Ch"
    ch.Ch = Ch
    pkg = types.ModuleType("chumpy")
    pkg.ch = ch
    saved = {name: sys.modules.get(name) for name in ("chumpy", "chumpy.ch")}
    sys.modules["chumpy"], sys.modules["chumpy.ch"] = pkg, ch
    try:
        data = dict(arrays)
        for name in ("v_template", "shapedirs", "posedirs"):
            data[name] = Ch(np.asarray(arrays[name]))
        with open(path, "wb") as fh:
            pickle.dump(data, fh, protocol=2)
    finally:
        for name, module in saved.items():
            if module is None:
                sys.modules.pop(name, None)
            else:
                sys.modules[name] = module
    return path


def write_smpl_plain_npz(path: Path, arrays: dict[str, object]) -> Path:
    """The same model as an .npz with the .pkl's array names (dense regressor)."""
    plain = {k: (v.toarray() if hasattr(v, "toarray") else v) for k, v in arrays.items()
             if not isinstance(v, str)}
    np.savez(path, **plain)
    return path


def write_crmh_models(folder: Path, smpl_pkl: Path) -> Path:
    """`folder` with crmh_smpl.npz (made-up body, made-up regressors and mean) and no
    checkpoint: enough for the CRMH backend with random weights."""
    import h5py

    from clinic_app.pose.crmh.smpl_files import convert_smpl

    rng = np.random.default_rng(1)
    extra = rng.dirichlet(np.ones(6890), 9)
    h36m = rng.dirichlet(np.ones(6890), 17)
    np.save(folder / "J_regressor_extra.npy", extra)
    np.save(folder / "J_regressor_h36m.npy", h36m)
    with h5py.File(folder / "neutral_smpl_mean_params.h5", "w") as h5:
        h5["pose"] = rng.normal(0.0, 0.2, 72)
        h5["shape"] = rng.normal(0.0, 0.5, 10)
    convert_smpl(smpl_pkl, folder / "crmh_smpl.npz", extra=folder / "J_regressor_extra.npy",
                 h36m=folder / "J_regressor_h36m.npy",
                 mean=folder / "neutral_smpl_mean_params.h5")
    return folder
