"""Pose backends, each described once by a `BackendDescriptor`; a backend's module is imported
only when an estimator is asked for.

The descriptor says what a service needs to know about a backend without importing it: the
joint convention it returns, the stature of its root-relative body (what a focal model derived
from camera intrinsics divides by; None where the body takes each person's own size), its
version, and the model files it needs in the model folder. Services ask the descriptor
(`get_backend(name).body_stature_m`), never compare a backend's name.

`BackendRegistry` is a plain mapping of descriptors. The process-wide `BACKENDS` holds the
bundled ones; the clinic (services.clinic) carries its own registry to the processing child,
so a backend registered at run time (a plug-in, a test) is the one that child runs.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from clinic_app.domain.errors import InvalidInput
from clinic_app.pose.base import PoseEstimator

DEFAULT_BACKEND = "blazepose"


@dataclass(frozen=True)
class BackendDescriptor:
    """What a pose backend is, said once (plain data: it travels to a child process).

    module/factory: where the estimator class (or factory function) lives, imported on first
    use. convention: joint order of its skeletons (geometry.conventions). body_stature_m: the
    stature (m) of the root-relative body it regresses, the same for everyone (BlazePose's
    adult-sized world landmarks), or None where the body has the person's own size.
    model_files: file names it needs in the model folder; models_option: the constructor
    keyword that takes the model folder (None: the backend finds its own files);
    files_option: the keyword that takes the files chosen by hand (Settings' model files,
    name -> ChosenModelFile; None: the backend reads only its folder); files_module: the
    module that lists and checks those files (FILE_NAMES, check_file, check_files, describe).
    """

    name: str
    module: str
    factory: str
    convention: str
    version: str
    body_stature_m: float | None = None
    model_files: tuple[str, ...] = ()
    models_option: str | None = "models_dir"
    description: str = ""
    files_option: str | None = None
    files_module: str | None = None

    def create(self, model_dir: str | Path | None = None, *,
               model_files: Mapping[str, Any] | None = None, **options: Any) -> PoseEstimator:
        """A ready estimator; `model_dir` None: the backend's default model folder;
        `model_files`: files chosen by hand, for a backend that takes them (else unused)."""
        if model_dir is not None and self.models_option is not None:
            options = {self.models_option: model_dir} | options
        if model_files and self.files_option is not None:
            options = {self.files_option: dict(model_files)} | options
        module = importlib.import_module(self.module)
        return getattr(module, self.factory)(**options)


def _blazepose() -> BackendDescriptor:
    from clinic_app.pose.blazepose import BODY_STATURE_M
    from clinic_app.pose.models import MODEL_FILES, WHEEL_VERSION

    return BackendDescriptor(
        name="blazepose", module="clinic_app.pose.blazepose.backend",
        factory="BlazePoseEstimator", convention="blazepose33",
        version=f"blazepose-full/mediapipe-{WHEEL_VERSION}", body_stature_m=BODY_STATURE_M,
        model_files=tuple(MODEL_FILES), models_option="models_dir",
        description="bundled multi-person BlazePose (LiteRT, CPU)",
    )


def _crmh() -> BackendDescriptor:
    from clinic_app.pose.crmh import CONVENTION
    from clinic_app.pose.crmh import files as crmh_files

    return BackendDescriptor(
        name="crmh", module="clinic_app.pose.crmh.backend", factory="CRMHEstimator",
        convention=CONVENTION, version="crmh-r50-fpn", body_stature_m=None,
        model_files=(crmh_files.CHECKPOINT, crmh_files.SMPL_NPZ), models_option="models_dir",
        files_option="model_files", files_module="clinic_app.pose.crmh.files",
        description="CRMH (Jiang et al. 2020) in torch: the authors' checkpoint and a "
        "user-supplied SMPL model",
    )


@dataclass
class BackendRegistry(Mapping[str, BackendDescriptor]):
    """name -> descriptor; unknown names are refused with the list of known ones."""

    descriptors: dict[str, BackendDescriptor] = field(default_factory=dict)

    def __getitem__(self, name: str) -> BackendDescriptor:
        try:
            return self.descriptors[name]
        except KeyError:
            raise InvalidInput(
                "Unknown pose backend {name!r}; choose one of: {value}.",
                name=name, value=', '.join(sorted(self))
            ) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self.descriptors)

    def __len__(self) -> int:
        return len(self.descriptors)

    def register(self, descriptor: BackendDescriptor) -> BackendDescriptor:
        self.descriptors[descriptor.name] = descriptor
        return descriptor

    def copy(self) -> BackendRegistry:
        return BackendRegistry(dict(self.descriptors))

    def create(self, name: str = DEFAULT_BACKEND, model_dir: str | Path | None = None,
               **options: Any) -> PoseEstimator:
        return self[name].create(model_dir, **options)


#: The bundled backends (the process-wide registry).
BACKENDS = BackendRegistry({"blazepose": _blazepose(), "crmh": _crmh()})


def register_backend(descriptor: BackendDescriptor) -> BackendDescriptor:
    """Add a backend (e.g. CRMH) to the process-wide registry without importing it."""
    return BACKENDS.register(descriptor)


def get_backend(name: str) -> BackendDescriptor:
    """The descriptor of backend `name`, or InvalidInput naming the known ones."""
    return BACKENDS[name]


def available_backends() -> list[str]:
    return sorted(BACKENDS)


def create_estimator(name: str = DEFAULT_BACKEND, **options: Any) -> PoseEstimator:
    """A ready estimator for backend `name`; options go to the backend's constructor.

    Unknown names are refused with the list of known ones; missing model files surface as
    ModelFilesMissing from the backend itself.
    """
    return BACKENDS.create(name, **options)
