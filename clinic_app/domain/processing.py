"""Processing runs: one pass of a pose backend and a placement method over a recording."""

from __future__ import annotations

import datetime as dt
import enum
from dataclasses import dataclass, field
from typing import Any


class RunStatus(enum.StrEnum):
    PENDING = "pending"
    RUNNING = "running"
    CANCELLED = "cancelled"
    FAILED = "failed"
    DONE = "done"


class PlacementMethod(enum.StrEnum):
    CRMH = "crmh"  # one focal length for everyone (the original model)
    CRMH_P = "crmh-p"  # focal length from each person's height (the paper)
    METRIC_HEIGHT = "metric-height"  # intrinsics known: scale body to height, LSQ translation
    FITTED = "fitted"  # intrinsics known: the person's own skeleton fitted to the 2D joints


@dataclass(frozen=True)
class ProcessingRun:
    id: int | None
    recording_id: int
    backend: str
    backend_version: str
    placement: PlacementMethod
    parameters: dict[str, Any] = field(default_factory=dict)
    status: RunStatus = RunStatus.PENDING
    started_at: dt.datetime | None = None
    finished_at: dt.datetime | None = None
    frames_done: int = 0
    fps_measured: float | None = None
    error: str | None = None
