"""What makes two processing runs the same: the settings that change the result, not how it ran.

A run stores all of its parameters (services.processing.run_parameters), for provenance. Some of
them say only how the work was executed: the library versions installed beside the backend, the
model threads (the queue shares the cores out by the number of workers), the device, and the
decoding library (PyAV or OpenCV deliver the same frames at the same size; OpenCV is a fallback
for files FFmpeg refuses). They are recorded, never compared: upgrading numpy, processing with
another worker count, or on another workstation, must not process a finished recording again.

Settings added after older runs were stored are compared only where they differ from what those
runs did before the setting existed (every frame analysed, the deblocking filter kept), so a
database made by an older version still finds its finished runs.
"""

from __future__ import annotations

import copy
import json
from collections.abc import Mapping
from typing import Any

#: Parameters (paths of keys) that record how a run was executed and change nothing in its result.
EXECUTION_ONLY: tuple[tuple[str, ...], ...] = (
    ("versions", "clinic_app"),
    ("versions", "ai-edge-litert"),
    ("versions", "numpy"),
    ("versions", "opencv-python-headless"),
    ("versions", "av"),
    ("estimator", "num_threads"),
    ("estimator", "lanes"),
    ("estimator", "device"),
    ("decoding", "decoder"),
)

#: Result-changing settings added later, at the value every run had before they existed.
IMPLIED_BEFORE: tuple[tuple[tuple[str, ...], Any], ...] = (
    (("analysis_step",), 1),
    (("decoding", "skip_loop_filter"), False),
)


def _drop(params: dict[str, Any], path: tuple[str, ...]) -> None:
    node: Any = params
    for key in path[:-1]:
        node = node.get(key) if isinstance(node, dict) else None
        if node is None:
            return
    if isinstance(node, dict):
        node.pop(path[-1], None)


def _get(params: Mapping[str, Any], path: tuple[str, ...]) -> Any:
    node: Any = params
    for key in path:
        if not isinstance(node, Mapping) or key not in node:
            return _MISSING
        node = node[key]
    return node


_MISSING = object()


def result_parameters(parameters: Mapping[str, Any]) -> dict[str, Any]:
    """The parameters that change a run's result (a copy; EXECUTION_ONLY removed, settings at
    their IMPLIED_BEFORE value removed, mappings left empty removed)."""
    out = copy.deepcopy(dict(parameters))
    for path in EXECUTION_ONLY:
        _drop(out, path)
    for path, implied in IMPLIED_BEFORE:
        if _get(out, path) == implied:
            _drop(out, path)
    for key in {path[0] for path in (*EXECUTION_ONLY, *(p for p, _ in IMPLIED_BEFORE))}:
        if out.get(key) == {}:
            del out[key]
    return out


def identity_key(parameters: Mapping[str, Any]) -> str:
    """Canonical JSON of result_parameters: equal for runs that give the same result.

    TypeError for values that are not plain JSON (numbers, text, lists, mappings)."""
    return json.dumps(result_parameters(parameters), sort_keys=True, separators=(",", ":"))
