"""The SMPL body model and CRMH's companion files, read as plain numpy arrays.

The official SMPL model (`basicModel_neutral_lbs_10_207_0_v1.0.0.pkl`, or SMPLify's
`SMPL_NEUTRAL.pkl`) is a Python 2 pickle whose arrays are chumpy objects. chumpy does not install
on a current Python, and unpickling an arbitrary file runs arbitrary code, so `load_smpl_pkl`
uses a restricted unpickler: it admits numpy arrays, scipy sparse matrices and chumpy arrays
(mapped to a stand-in that keeps their data, `x`), and refuses everything else. CRMH also uses
two extra joint regressors (`J_regressor_extra.npy`, 9 joints; `J_regressor_h36m.npy`, 17
joints) and the SMPL mean parameters (`neutral_smpl_mean_params.h5`: `pose` (72,) axis-angle,
`shape` (10,)) that its SMPL head starts from. `write_smpl_npz` gathers them into one `.npz`
(`load_smpl_npz` reads it back), which the application then uses. Units: metres (vertices,
blend shapes), radians (axis-angle pose).
"""

from __future__ import annotations

import io
import pickle
import zipfile
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.io.atomic import atomic_write

NUM_VERTICES = 6890
NUM_JOINTS = 24
NUM_FACES = 13776
NUM_BETAS = 10
NUM_POSE_BLEND = 9 * (NUM_JOINTS - 1)  # 207: (R_k - I) of every joint but the root
#: Marks a file written by write_smpl_npz (and its layout's version).
NPZ_FORMAT = 1
SMPL_SOURCE = ("the SMPL website (https://smpl.is.tue.mpg.de, registration and licence "
               "needed): the neutral model, basicModel_neutral_lbs_10_207_0_v1.0.0.pkl")


@dataclass(frozen=True)
class SMPLModelData:
    """One SMPL model as arrays (float64 unless said): what linear blend skinning needs.

    v_template (6890, 3) m; shapedirs (6890, 3, 10) m per shape coefficient; posedirs
    (6890, 3, 207) m per element of the 23 (R_k - I); J_regressor (24, 6890) dense; weights
    (6890, 24) skinning weights, rows summing to 1; parents (24,) int, -1 at the root; faces
    (13776, 3) int. Optional: J_regressor_extra (9, 6890), J_regressor_h36m (17, 6890), and the
    mean parameters mean_pose (72,) rad, mean_shape (10,).
    """

    v_template: np.ndarray
    shapedirs: np.ndarray
    posedirs: np.ndarray
    J_regressor: np.ndarray
    weights: np.ndarray
    parents: np.ndarray
    faces: np.ndarray
    J_regressor_extra: np.ndarray | None = None
    J_regressor_h36m: np.ndarray | None = None
    mean_pose: np.ndarray | None = None
    mean_shape: np.ndarray | None = None

    def with_companions(self, *, extra: np.ndarray | None = None, h36m: np.ndarray | None = None,
                        mean: tuple[np.ndarray, np.ndarray] | None = None) -> SMPLModelData:
        """The same model with the regressors / mean parameters added (checked)."""
        changes: dict[str, Any] = {}
        if extra is not None:
            changes["J_regressor_extra"] = _regressor(extra, 9, "J_regressor_extra")
        if h36m is not None:
            changes["J_regressor_h36m"] = _regressor(h36m, 17, "J_regressor_h36m")
        if mean is not None:
            changes["mean_pose"], changes["mean_shape"] = _mean(*mean)
        return replace(self, **changes)


def _shape_error(name: str, what: str, got: Any, source: str) -> InvalidInput:
    return InvalidInput(
        "{source} is not an SMPL model file this application can use: its {name} should be "
        "{what} but is {got}; use the neutral SMPL model from {smpl_source}.",
        source=source, name=name, what=what, got=got, smpl_source=SMPL_SOURCE)


def _dense(value: Any) -> np.ndarray:
    """A numpy array from a numpy array, a scipy sparse matrix or a chumpy stand-in."""
    if isinstance(value, _ChumpyArray):
        value = value.data
    if hasattr(value, "toarray"):  # scipy.sparse
        value = value.toarray()
    return np.asarray(value)


def _model_from_mapping(raw: dict[str, Any], source: str) -> SMPLModelData:
    """Check the arrays' shapes and build the model; every failure names the array."""
    needed = ("v_template", "shapedirs", "posedirs", "J_regressor", "weights", "kintree_table", "f")
    missing = [k for k in needed if k not in raw]
    if missing:
        raise InvalidInput("{source} is not an SMPL model file: it has no {missing}; use the "
                           "neutral SMPL model from {smpl_source}.",
                           source=source, missing=', '.join(missing), smpl_source=SMPL_SOURCE)
    arr = {k: _dense(raw[k]) for k in needed}
    expect = {
        "v_template": (NUM_VERTICES, 3), "posedirs": (NUM_VERTICES, 3, NUM_POSE_BLEND),
        "J_regressor": (NUM_JOINTS, NUM_VERTICES), "weights": (NUM_VERTICES, NUM_JOINTS),
        "kintree_table": (2, NUM_JOINTS), "f": (NUM_FACES, 3),
    }
    for name, shape in expect.items():
        if arr[name].shape != shape:
            raise _shape_error(name, f"an array of shape {shape}", arr[name].shape, source)
    sd = arr["shapedirs"]
    if sd.ndim != 3 or sd.shape[:2] != (NUM_VERTICES, 3) or sd.shape[2] < NUM_BETAS:
        raise _shape_error("shapedirs", f"(6890, 3, >= {NUM_BETAS})", sd.shape, source)
    parents = arr["kintree_table"][0].astype(np.int64)
    parents[0] = -1  # the official file stores the root's parent as 2**32 - 1
    if any(not 0 <= parents[i] < i for i in range(1, NUM_JOINTS)):
        raise InvalidInput("{source}: the kinematic tree is not SMPL's (each joint's parent "
                           "must come before it); use the neutral SMPL model from "
                           "{smpl_source}.",
                           source=source, smpl_source=SMPL_SOURCE)
    faces = arr["f"].astype(np.int64)
    if faces.min() < 0 or faces.max() >= NUM_VERTICES:
        raise _shape_error("f", "vertex indices 0..6889", f"{faces.min()}..{faces.max()}", source)
    return SMPLModelData(
        v_template=arr["v_template"].astype(np.float64),
        shapedirs=sd[:, :, :NUM_BETAS].astype(np.float64),
        posedirs=arr["posedirs"].astype(np.float64),
        J_regressor=arr["J_regressor"].astype(np.float64),
        weights=arr["weights"].astype(np.float64),
        parents=parents, faces=faces)


class _ChumpyArray:
    """Stands in for chumpy.Ch while unpickling: keeps the state, whose `x` is the array."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.state: dict[str, Any] = {}

    def __setstate__(self, state: Any) -> None:
        self.state = state if isinstance(state, dict) else {"x": state}

    @property
    def data(self) -> np.ndarray:
        if "x" not in self.state:
            raise InvalidInput("A chumpy array in the SMPL file holds no data (`x`); the file "
                               "is not a plain SMPL model. Use the model from {smpl_source}.",
                               smpl_source=SMPL_SOURCE)
        return np.asarray(self.state["x"])


def _scipy_sparse(name: str) -> Any:
    import scipy.sparse

    return getattr(scipy.sparse, name)


class _SMPLUnpickler(pickle.Unpickler):
    """Admits only what an SMPL model pickle holds; never imports chumpy or runs other code."""

    _NUMPY = {"_reconstruct", "ndarray", "dtype", "scalar", "_frombuffer"}
    _SPARSE = {"csc_matrix", "csr_matrix", "coo_matrix"}
    _BUILTINS: dict[str, Any] = {"object": object, "set": set, "frozenset": frozenset}

    def find_class(self, module: str, name: str) -> Any:
        if module.split(".")[0] == "chumpy":
            return _ChumpyArray
        if (module, name) in {("copyreg", "_reconstructor"), ("copy_reg", "_reconstructor")}:
            import copyreg

            return getattr(copyreg, "_reconstructor")  # noqa: B009 (private, untyped)
        if module in {"builtins", "__builtin__"} and name in self._BUILTINS:
            return self._BUILTINS[name]
        if (module, name) == ("_codecs", "encode"):  # bytes in a protocol-0 pickle
            import codecs

            return codecs.encode
        if module.split(".")[0] == "numpy" and name in self._NUMPY:
            if name in {"ndarray", "dtype"}:
                return getattr(np, name)
            from numpy._core import multiarray

            return getattr(multiarray, name)
        if module.startswith("scipy.sparse") and name in self._SPARSE:
            return _scipy_sparse(name)
        raise pickle.UnpicklingError(f"{module}.{name} has no place in an SMPL model file")


def load_smpl_pkl(path: str | Path) -> SMPLModelData:
    """The official SMPL .pkl (Python 2 pickle with chumpy arrays), read without chumpy."""
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            raw = _SMPLUnpickler(fh, encoding="latin1").load()
    except OSError as exc:
        raise InvalidInput("The SMPL model file {path} cannot be read: {strerror}.",
                           path=path, strerror=exc.strerror) from exc
    except (pickle.UnpicklingError, EOFError, ValueError, TypeError, AttributeError) as exc:
        raise InvalidInput("{path} is not an SMPL model file (.pkl) this application can read; "
                           "use the neutral SMPL model from {smpl_source}.",
                           path=path, smpl_source=SMPL_SOURCE,
                           details=f"{type(exc).__name__}: {exc}") from exc
    if not isinstance(raw, dict):
        raise InvalidInput("{path} is not an SMPL model file: it holds no table of arrays.",
                           path=path)
    return _model_from_mapping(raw, str(path))


def load_smpl_npz(path: str | Path) -> SMPLModelData:
    """An SMPL .npz: the one write_smpl_npz writes, or any .npz with the .pkl's array names."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as npz:
            raw = {k: npz[k] for k in npz.files}
    except OSError as exc:
        raise InvalidInput("The SMPL model file {path} cannot be read: {exc}.", path=path, exc=exc) from exc
    except (ValueError, zipfile.BadZipFile) as exc:  # object arrays (smplx's npz) or not a zip
        raise InvalidInput(
            "{path} is not an SMPL .npz this application can read (it holds Python objects or "
            "is not an .npz); give the official .pkl instead, or convert it with `clinic-app "
            "models convert-smpl`.", path=path, details=str(exc)) from exc
    model = _model_from_mapping(raw, str(path))
    if "J_regressor_extra" in raw or "J_regressor_h36m" in raw or "mean_pose" in raw:
        mean = (raw["mean_pose"], raw["mean_shape"]) if "mean_pose" in raw else None
        model = model.with_companions(extra=raw.get("J_regressor_extra"),
                                      h36m=raw.get("J_regressor_h36m"), mean=mean)
    return model


def load_smpl(path: str | Path) -> SMPLModelData:
    """SMPL from a .pkl or .npz, chosen by the file's first bytes (a zip is an .npz)."""
    path = Path(path)
    if not path.is_file():
        raise InvalidInput("The SMPL model file {path} does not exist; obtain it from "
                           "{smpl_source}.",
                           path=path, smpl_source=SMPL_SOURCE)
    with open(path, "rb") as fh:
        head = fh.read(4)
    return load_smpl_npz(path) if head.startswith(b"PK") else load_smpl_pkl(path)


def _regressor(value: Any, rows: int, name: str) -> np.ndarray:
    arr = _dense(value).astype(np.float64)
    if arr.shape != (rows, NUM_VERTICES):
        raise InvalidInput("{name} should be a ({rows}, {num_vertices}) joint regressor but "
                           "its shape is {shape}; use the file CRMH's data folder provides.",
                           name=name, rows=rows, num_vertices=NUM_VERTICES, shape=arr.shape)
    return arr


def load_regressor(path: str | Path, rows: int) -> np.ndarray:
    """A joint regressor .npy ((rows, 6890): 9 for J_regressor_extra, 17 for H36M)."""
    path = Path(path)
    try:
        value = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise InvalidInput("The joint regressor {path} cannot be read as a .npy array.", path=path,
                           details=str(exc)) from exc
    return _regressor(value, rows, path.name)


def _mean(pose: Any, shape: Any) -> tuple[np.ndarray, np.ndarray]:
    pose = np.asarray(pose, dtype=np.float64).reshape(-1)
    shape = np.asarray(shape, dtype=np.float64).reshape(-1)
    if pose.shape != (3 * NUM_JOINTS,) or shape.shape != (NUM_BETAS,):
        raise InvalidInput("The SMPL mean parameters should be a pose of 72 and a shape of 10 "
                           "values, not {shape} and {shape2}.",
                           shape=pose.shape[0], shape2=shape.shape[0])
    return pose, shape


def load_mean_params(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(pose (72,) rad axis-angle, shape (10,)) from neutral_smpl_mean_params.h5."""
    import h5py

    path = Path(path)
    try:
        with h5py.File(path, "r") as h5:
            return _mean(h5["pose"][()], h5["shape"][()])
    except (OSError, KeyError) as exc:
        raise InvalidInput("{path} is not the SMPL mean-parameter file (an HDF5 file with "
                           "`pose` and `shape`).", path=path, details=str(exc)) from exc


def write_smpl_npz(model: SMPLModelData, path: str | Path) -> Path:
    """One .npz with the model and whatever companions it carries, written whole or not at all."""
    arrays: dict[str, np.ndarray] = {
        "clinic_smpl_format": np.asarray(NPZ_FORMAT),
        "v_template": model.v_template, "shapedirs": model.shapedirs,
        "posedirs": model.posedirs, "J_regressor": model.J_regressor,
        "weights": model.weights, "f": model.faces,
        "kintree_table": np.stack([model.parents, np.arange(NUM_JOINTS)]).astype(np.int64),
    }
    for name in ("J_regressor_extra", "J_regressor_h36m", "mean_pose", "mean_shape"):
        value = getattr(model, name)
        if value is not None:
            arrays[name] = value
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)  # type: ignore[arg-type]  # uncompressed: written in a second
    target = Path(path)
    with atomic_write(target, "wb") as out:
        out.write(buffer.getvalue())
    return target


def convert_smpl(smpl: str | Path, out: str | Path, *, extra: str | Path | None = None,
                 h36m: str | Path | None = None, mean: str | Path | None = None) -> SMPLModelData:
    """The official files -> one .npz (clinic-app models convert-smpl)."""
    model = load_smpl(smpl).with_companions(
        extra=None if extra is None else load_regressor(extra, 9),
        h36m=None if h36m is None else load_regressor(h36m, 17),
        mean=None if mean is None else load_mean_params(mean))
    write_smpl_npz(model, out)
    return model


def placeholder_model() -> SMPLModelData:
    """An all-zero model of SMPL's shapes with SMPL's tree: builds a network whose weights are
    being checked, where no body is computed."""
    from clinic_app.geometry.joint_sets import SMPL_PARENTS

    return SMPLModelData(
        v_template=np.zeros((NUM_VERTICES, 3)), shapedirs=np.zeros((NUM_VERTICES, 3, NUM_BETAS)),
        posedirs=np.zeros((NUM_VERTICES, 3, NUM_POSE_BLEND)),
        J_regressor=np.zeros((NUM_JOINTS, NUM_VERTICES)),
        weights=np.zeros((NUM_VERTICES, NUM_JOINTS)), parents=np.asarray(SMPL_PARENTS),
        faces=np.zeros((NUM_FACES, 3), dtype=np.int64))
