"""What a recording is called on screen, in the clinic's words: the child, the session's date,
the activity and the file (a database id only in a details line), and its processing state as a
sentence rather than a status code."""

from __future__ import annotations

import datetime as dt
from dataclasses import dataclass

#: The latest run's status, as the therapist reads it (services.runs' RunStatus values).
STATE_WORDS: dict[str, str] = {
    "none": "not processed yet",
    "pending": "waiting to be processed",
    "running": "interrupted (resume it on the Processing page)",
    "cancelled": "stopped part-way (resume continues where it stopped)",
    "failed": "processing failed",
    "done": "processed",
}


def state_words(status: str | None) -> str:
    """`status` (None: never processed) as words; an unknown status is shown as it is."""
    key = "none" if status is None else str(status)
    return STATE_WORDS.get(key, key)


@dataclass(frozen=True)
class RecordingName:
    """A recording as the clinic names it."""

    recording_id: int
    session_id: int
    child_code: str
    session_date: dt.date
    activity: str
    file_name: str
    #: the latest run's status (None: never processed) and its id
    latest_status: str | None = None
    latest_run_id: int | None = None
    #: why the latest run failed, as the run keeps it (a core sentence's English text)
    latest_error: str | None = None

    def text(self) -> str:
        """'C017 · 2026-03-02 · imitation game · clip_a.mp4' (the activity where noted)."""
        parts = [self.child_code, self.session_date.isoformat()]
        if self.activity:
            parts.append(self.activity)
        parts.append(self.file_name)
        return "  \u00b7  ".join(parts)

    def short(self) -> str:
        """'C017's session of 2026-03-02 (clip_a.mp4)', for a sentence."""
        return f"{self.child_code}'s session of {self.session_date.isoformat()} ({self.file_name})"

    def details(self) -> str:
        """The ids, for a details line only."""
        run = f", run {self.latest_run_id}" if self.latest_run_id is not None else ""
        return f"recording {self.recording_id} of session {self.session_id}{run}"

    def state(self) -> str:
        return state_words(self.latest_status)
