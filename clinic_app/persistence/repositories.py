"""Processing runs and their skeleton series, for the (resumable) processing service.

Each method opens its own short unit of work and returns domain objects or numpy arrays, never
ORM rows, so results can cross threads (the GUI reads while a worker writes). A run's frames are
committed chunk by chunk: each chunk and the run's progress (frames_done, resume_state) land in
one transaction, so a crash or a cancel loses at most the chunk in flight and a resumed run
continues exactly where the stored frames end.
"""

from __future__ import annotations

from clinic_app.persistence.measures_store import MeasuresRepository
from clinic_app.persistence.runs import RunRepository, parameters_key, resume_state_json
from clinic_app.persistence.skeletons import TRACK_ROLES, SkeletonRepository

__all__ = [
    "MeasuresRepository",
    "TRACK_ROLES",
    "RunRepository",
    "SkeletonRepository",
    "parameters_key",
    "resume_state_json",
]
