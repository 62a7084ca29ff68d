"""A second pose backend for tests: it sees nobody, and counts the frames it was shown.

Registered by a test (clinic_app.pose.factory.BackendDescriptor), it proves that the backend
the settings name is the one processing runs; nothing else in it is under test.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from clinic_app.domain.skeleton import PersonFrame

NAME = "test-nobody"
VERSION = "nobody-1"
#: frames shown to estimators of this process (a processing child counts its own)
FRAMES_SEEN: list[int] = []


class NobodyEstimator:
    name = NAME
    version = VERSION
    convention = "blazepose33"

    def __init__(self, *, models_dir: Any = None, **options: Any) -> None:
        self.models_dir = models_dir
        self.options = options
        self.timings: dict[str, float] = {"detect": 0.0, "landmarks": 0.0}
        self.parameters = {"sees": "nobody"}

    def estimate(self, frame_bgr: np.ndarray, frame_index: int) -> list[PersonFrame]:
        FRAMES_SEEN.append(int(frame_index))
        return []

    def reset(self) -> None:
        pass

    def close(self) -> None:
        pass

    def get_state(self) -> dict[str, Any]:
        return {"seen": len(FRAMES_SEEN)}

    def set_state(self, state: dict[str, Any]) -> None:
        pass


def descriptor():
    from clinic_app.pose.factory import BackendDescriptor

    return BackendDescriptor(name=NAME, module=__name__, factory="NobodyEstimator",
                             convention="blazepose33", version=VERSION, body_stature_m=None,
                             description="sees nobody (tests)")
