"""Pose backends chosen by name; each backend module is imported only when it is asked for."""

from __future__ import annotations

import importlib
from typing import Any

from clinic_app.domain.errors import InvalidInput
from clinic_app.pose.base import PoseEstimator

#: name -> (module, factory function); the module is imported on first use.
_BACKENDS: dict[str, tuple[str, str]] = {
    "blazepose": ("clinic_app.pose.blazepose.backend", "BlazePoseEstimator"),
}


def register_backend(name: str, module: str, attribute: str) -> None:
    """Add a backend (e.g. CRMH) without this module importing it."""
    _BACKENDS[name] = (module, attribute)


def available_backends() -> list[str]:
    return sorted(_BACKENDS)


def create_estimator(name: str = "blazepose", **options: Any) -> PoseEstimator:
    """A ready estimator for backend `name`; options go to the backend's constructor.

    Unknown names are refused with the list of known ones; missing model files surface as
    ModelFilesMissing from the backend itself.
    """
    try:
        module_name, attribute = _BACKENDS[name]
    except KeyError:
        raise InvalidInput(
            f"Unknown pose backend {name!r}; choose one of: {', '.join(available_backends())}."
        ) from None
    module = importlib.import_module(module_name)
    factory = getattr(module, attribute)
    return factory(**options)
