"""Model files chosen one by one (Settings' model files, `clinic-app models set`), and the state
of every file a backend needs: found, missing, wrong shape or wrong checksum, with where to
obtain it.

Which files a backend can be given and how each is checked is the backend's own knowledge
(its descriptor's `files_module`); a backend without one reads only its model folder. A file is
recorded only when it checks as usable, with the sha256 it has then, so that a later check
can tell the chosen file from one that replaced or damaged it.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from types import ModuleType
from typing import Any

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.model_files import ChosenModelFile, file_sha256
from clinic_app.pose.factory import BackendDescriptor
from clinic_app.services.settings import AppSettings


def files_module(backend: BackendDescriptor) -> ModuleType | None:
    """The module that lists and checks the backend's files, or None (folder only)."""
    return importlib.import_module(backend.files_module) if backend.files_module else None


def choosable_files(backend: BackendDescriptor) -> tuple[str, ...]:
    """The file names that can be chosen one by one for `backend` (none for most backends)."""
    module = files_module(backend)
    return tuple(module.FILE_NAMES) if module is not None else ()


def file_states(settings: AppSettings, backend: BackendDescriptor, *,
                folder: Path | None = None) -> list[Any]:
    """The state of each file `backend` would use under `settings` (FileState of the backend's
    files module), as `models check` lists them and processing checks them."""
    from clinic_app.services.clinic import model_folder

    module = files_module(backend)
    if module is None:
        raise InvalidInput("The {backend_name} backend takes no model files chosen one by one.",
                           backend_name=backend.name)
    return list(module.check_files(folder or model_folder(settings),
                                   chosen=settings.model_files))


def file_state(settings: AppSettings, backend: BackendDescriptor, name: str) -> Any:
    """The state of one file (what Settings shows beside its path)."""
    from clinic_app.services.clinic import model_folder

    module = files_module(backend)
    if module is None or name not in module.FILE_NAMES:
        raise InvalidInput("The {backend_name} backend has no model file {name!r}.",
                           backend_name=backend.name, name=name)
    return module.check_file(model_folder(settings), name, settings.model_files)


def choose_file(settings: AppSettings, backend: BackendDescriptor, name: str,
                path: str | Path) -> AppSettings:
    """`settings` with file `name` read from `path` and its sha256 recorded; InvalidInput with
    the reason (missing, unreadable, wrong arrays) when the file cannot be used, and nothing
    changed."""
    location = Path(path).expanduser().resolve()
    module = files_module(backend)
    if module is None or name not in module.FILE_NAMES:
        known = ", ".join(choosable_files(backend)) or "none"
        raise InvalidInput("The {backend_name} backend has no model file {name!r}; the files "
                           "it can be given are: {known}.",
                           backend_name=backend.name, name=name, known=known)
    trial = dict(settings.model_files) | {name: ChosenModelFile(str(location))}
    from clinic_app.services.clinic import model_folder

    state = module.check_file(model_folder(settings), name, trial)
    if not state.usable:
        raise InvalidInput("{location} cannot be used as {name}: {module}.",
                           location=location, name=name, module=module.describe([state]))
    trial[name] = ChosenModelFile(str(location), file_sha256(location))
    return settings.replace(model_files=trial)


def forget_file(settings: AppSettings, name: str) -> AppSettings:
    """`settings` with file `name` read from the model folder again."""
    return settings.replace(model_files={k: v for k, v in settings.model_files.items()
                                         if k != name})
