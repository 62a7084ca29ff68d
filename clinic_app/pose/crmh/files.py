"""Which files the CRMH backend needs, where they come from, and what state they are in.

Nothing here may be shipped or downloaded by the application (the SMPL licence and the CRMH
authors' terms): the clinic obtains them and either chooses each file where it is (Settings'
model files, `clinic-app models set`) or puts it in the model folder (Settings' model folder,
`CLINIC_MODELS_DIR`, or `resources/models/` of a checkout) under these names. The body model is
either one `crmh_smpl.npz` made by `clinic-app models convert-smpl`, or the official SMPL .pkl
with CRMH's three companion files beside it. Their checksums are not published, so a file is
checked by reading it (the right arrays in the right shapes, a checkpoint whose weights match
the network key for key) and, where it was chosen by hand, against the sha256 it had when it
was chosen (domain.model_files).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from clinic_app.domain.errors import ClinicError, InvalidInput, ModelFilesMissing
from clinic_app.domain.model_files import ChosenModelFile, file_sha256
from clinic_app.domain.sentence import Sentence, joined

CHECKPOINT = "crmh_checkpoint.pt"
SMPL_NPZ = "crmh_smpl.npz"
SMPL_PKL = "SMPL_NEUTRAL.pkl"
REGRESSOR_EXTRA = "J_regressor_extra.npy"
REGRESSOR_H36M = "J_regressor_h36m.npy"
MEAN_PARAMS = "neutral_smpl_mean_params.h5"
CRMH_DATA = Sentence("the CRMH authors' repository ({url}, README: the data folder and the "
                     "pretrained model)", url="https://github.com/JiangWenPL/multiperson")
#: where to obtain each file: core sentences (Settings shows them in the window's language)
WHERE: dict[str, str] = {
    CHECKPOINT: Sentence("the pretrained CRMH model from {source}, renamed {name}",
                         source=CRMH_DATA, name=CHECKPOINT),
    SMPL_NPZ: Sentence("made by `clinic-app models convert-smpl` from {pkl} and the three files "
                       "below", pkl=SMPL_PKL),
    SMPL_PKL: Sentence("the neutral SMPL model from {url} (or SMPLify's {name}), renamed {name}",
                       url="https://smpl.is.tue.mpg.de", name=SMPL_PKL),
    REGRESSOR_EXTRA: CRMH_DATA,
    REGRESSOR_H36M: CRMH_DATA,
    MEAN_PARAMS: CRMH_DATA,
}
#: Every file the backend may read, in the order they are listed.
FILE_NAMES = (CHECKPOINT, SMPL_NPZ, SMPL_PKL, REGRESSOR_EXTRA, REGRESSOR_H36M, MEAN_PARAMS)

FOUND, MISSING, WRONG_SHAPE, WRONG_CHECKSUM = "found", "missing", "wrong shape", "wrong checksum"
#: name -> the file chosen for it (the others are looked for in the model folder)
Chosen = Mapping[str, ChosenModelFile]


@dataclass(frozen=True)
class FileState:
    """One file: found, missing, wrong shape (unreadable, or the wrong arrays) or wrong
    checksum (not the file that was chosen), where it was looked for, and the fix."""

    name: str
    path: Path
    state: str
    where: str
    detail: str = ""
    chosen: bool = False  # the path was chosen by hand (else: the model folder's file)

    @property
    def usable(self) -> bool:
        return self.state == FOUND


def file_path(folder: Path, name: str, chosen: Chosen | None = None) -> Path:
    """Where file `name` is read from: the path chosen for it, else the model folder's."""
    if chosen and name in chosen and chosen[name].path:
        return chosen[name].location
    return folder / name


def _probe(folder: Path, name: str, chosen: Chosen | None, check: object) -> FileState:
    path = file_path(folder, name, chosen)
    picked = bool(chosen and name in chosen and chosen[name].path)
    if not path.is_file():
        return FileState(name, path, MISSING, WHERE[name], chosen=picked)
    expected = chosen[name].sha256 if picked and chosen else ""
    if expected:
        try:
            actual = file_sha256(path)
        except OSError as exc:
            return FileState(name, path, WRONG_SHAPE, WHERE[name],
                             Sentence("it cannot be read ({reason})",
                                      reason=exc.strerror or type(exc).__name__), picked)
        if actual != expected:
            return FileState(name, path, WRONG_CHECKSUM, WHERE[name],
                             Sentence("its sha256 {actual}... is not the {expected}... it had "
                                      "when it was chosen (replaced or damaged since); choose "
                                      "it again if the new file is the right one",
                                      actual=actual[:12], expected=expected[:12]), picked)
    try:
        check(path)  # type: ignore[operator]
    except ClinicError as exc:
        return FileState(name, path, WRONG_SHAPE, WHERE[name], exc.user_message, picked)
    return FileState(name, path, FOUND, WHERE[name], chosen=picked)


def check_file(folder: Path, name: str, chosen: Chosen | None = None) -> FileState:
    """The state of one of FILE_NAMES (what Settings shows beside the file's path)."""
    from clinic_app.pose.crmh import smpl_files as sf

    checks = {
        CHECKPOINT: _check_checkpoint, SMPL_NPZ: _check_npz, SMPL_PKL: sf.load_smpl,
        REGRESSOR_EXTRA: lambda p: sf.load_regressor(p, 9),
        REGRESSOR_H36M: lambda p: sf.load_regressor(p, 17),
        MEAN_PARAMS: sf.load_mean_params,
    }
    if name not in checks:
        raise InvalidInput("The CRMH backend has no model file {name!r}; its files are "
                           "{file_names}.",
                           name=name, file_names=', '.join(FILE_NAMES))
    return _probe(folder, name, chosen, checks[name])


def _check_checkpoint(path: Path) -> None:
    from clinic_app.pose.crmh.network import CRMHNetwork, load_checkpoint
    from clinic_app.pose.crmh.smpl_files import placeholder_model

    load_checkpoint(CRMHNetwork(placeholder_model()), path)


def check_crmh_files(folder: Path, *, need_checkpoint: bool = True,
                     chosen: Chosen | None = None) -> list[FileState]:
    """The state of every file the backend would use, checkpoint first: each chosen file
    where it was chosen, the others in `folder`.

    With a converted crmh_smpl.npz present the .pkl and its companions are not needed (they
    are then not listed); without it all four are.
    """
    states = []
    if need_checkpoint:
        states.append(check_file(folder, CHECKPOINT, chosen))
    if (file_path(folder, SMPL_NPZ, chosen).is_file()
            or not file_path(folder, SMPL_PKL, chosen).is_file()):
        npz = check_file(folder, SMPL_NPZ, chosen)
        if npz.state != MISSING:
            return states + [npz]
    return states + [check_file(folder, name, chosen)
                     for name in (SMPL_PKL, REGRESSOR_EXTRA, REGRESSOR_H36M, MEAN_PARAMS)]


#: the name a backend's files module gives its whole check (pose.factory's files_module)
check_files = check_crmh_files


def _check_npz(path: Path) -> None:
    from clinic_app.pose.crmh.smpl_files import load_smpl

    model = load_smpl(path)
    if model.mean_pose is None or model.J_regressor_extra is None:
        raise InvalidInput("{path_name} holds the body but not CRMH's regressors and mean "
                           "parameters; make it again with `clinic-app models convert-smpl` "
                           "and all four files.", path_name=path.name)


def describe(states: list[FileState]) -> str:
    """One sentence per file that is not found: what is wrong and where to obtain it, joined
    with "; " (a Sentence of Sentences, which a window translates part by part)."""
    lines: list[str] = []
    for s in states:
        if s.state == MISSING and s.chosen:
            lines.append(Sentence("{name} is missing at {path} (obtain it from {where})",
                                  name=s.name, path=str(s.path), where=s.where))
        elif s.state == MISSING:
            lines.append(Sentence("{name} is missing from {folder} (obtain it from {where})",
                                  name=s.name, folder=str(s.path.parent), where=s.where))
        elif s.state != FOUND:
            lines.append(Sentence("{name} cannot be used ({state}): {detail}", name=s.name,
                                  state=s.state, detail=s.detail))
    return joined(lines)


def require_crmh_files(folder: Path, *, need_checkpoint: bool = True,
                       chosen: Chosen | None = None) -> list[FileState]:
    """The states, or ModelFilesMissing listing every file that is missing or wrong."""
    states = check_crmh_files(folder, need_checkpoint=need_checkpoint, chosen=chosen)
    if any(not s.usable for s in states):
        raise ModelFilesMissing(
            "The CRMH backend cannot start: {states}. Choose the files in Settings (or put "
            "them in the model folder) and check them with `clinic-app models check --backend "
            "crmh`.", states=describe(states),
            details="\n".join(f"{s.name}: {s.state} {s.path}" for s in states))
    return states


def load_body_model(folder: Path, chosen: Chosen | None = None):  # -> SMPLModelData
    """The SMPL model with CRMH's companions, from crmh_smpl.npz or the four official files."""
    from clinic_app.pose.crmh import smpl_files as sf

    def at(name: str) -> Path:
        return file_path(folder, name, chosen)

    if at(SMPL_NPZ).is_file():
        return sf.load_smpl(at(SMPL_NPZ))
    return sf.load_smpl(at(SMPL_PKL)).with_companions(
        extra=sf.load_regressor(at(REGRESSOR_EXTRA), 9),
        h36m=sf.load_regressor(at(REGRESSOR_H36M), 17),
        mean=sf.load_mean_params(at(MEAN_PARAMS)))


def parse_chosen(raw: Mapping[str, object] | None) -> dict[str, ChosenModelFile]:
    """Chosen files from plain data (a settings dict, a child process's options): each value a
    ChosenModelFile, a {"path", "sha256"} dict or a path."""
    out: dict[str, ChosenModelFile] = {}
    for name, value in (raw or {}).items():
        if isinstance(value, ChosenModelFile):
            out[name] = value
        elif isinstance(value, Mapping):
            out[name] = ChosenModelFile(str(value.get("path", "")), str(value.get("sha256", "")))
        else:
            out[name] = ChosenModelFile(str(value))
    return out
