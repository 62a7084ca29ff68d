"""The core's values in the window's words and language: a recording's name, its state, a
person's role (gui.i18n translates; domain.overview and domain.skeleton say what the values
are)."""

from __future__ import annotations

from typing import Any

from clinic_app.domain.overview import STATE_WORDS, RecordingName
from clinic_app.gui.i18n import N_, date_text, language, number, percent, tr

#: STATE_WORDS' texts, marked for the catalogue (the domain module knows nothing of the GUI;
#: a test checks that these are all of them)
STATES = (N_("not processed yet"), N_("waiting to be processed"),
          N_("interrupted (resume it on the Processing page)"),
          N_("stopped part-way (resume continues where it stopped)"), N_("processing failed"),
          N_("processed"))

#: single words the core stores and the window shows through `known` (a person's sex, a
#: height's source, a role's cue, where a camera's calibration came from, the backends)
CORE_WORDS = (N_("female"), N_("male"), N_("other"), N_("measured"), N_("reported"),
              N_("manual"), N_("suit"), N_("geometry"), N_("stature"), N_("registered"),
              N_("only-person"), N_("short"), N_("unknown"), N_("checkerboard"), N_("people"),
              N_("bundled multi-person BlazePose (LiteRT, CPU)"),
              N_("CRMH (Jiang et al. 2020) in torch: the authors' checkpoint and a user-supplied "
                 "SMPL model"), N_("no cue decided"), N_("set by the user"),
              N_("found"), N_("missing"), N_("wrong shape"), N_("wrong checksum"))


def state_text(status: str | None) -> str:
    """The latest run's status (None: never processed) in words."""
    from clinic_app.domain.overview import state_words

    return tr(state_words(status)) if (status is None or str(status) in STATE_WORDS) \
        else str(status)


def failure_text(name: RecordingName | None) -> str:
    """Why the latest run failed, in the current language ("" where it did not fail). The run
    keeps the core's sentence as its English text; it is read back into its template here
    (gui.i18n.core_message), as a person's role reason is."""
    from clinic_app.gui.i18n import core_message

    if name is None or name.latest_status != "failed" or not name.latest_error:
        return ""
    reason = core_message(name.latest_error)
    if not reason:  # a text that is no core sentence (none is known): shown as it was kept
        return tr("Processing failed (as recorded, in English): {reason}",
                  reason=name.latest_error)
    return tr("Processing failed: {reason}", reason=reason)


def recording_text(name: RecordingName) -> str:
    """'C017 · 02/03/2026 · imitation game · clip_a.mp4' (the activity where noted)."""
    parts = [name.child_code, date_text(name.session_date)]
    if name.activity:
        parts.append(name.activity)
    parts.append(name.file_name)
    return "  \u00b7  ".join(parts)


def recording_details(name: RecordingName) -> str:
    """The ids, for a details line only."""
    if name.latest_run_id is not None:
        return tr("recording {recording} of session {session}, run {run}",
                  recording=name.recording_id, session=name.session_id, run=name.latest_run_id)
    return tr("recording {recording} of session {session}", recording=name.recording_id,
              session=name.session_id)


def role_label(role: object) -> str:
    """'Child', 'Therapist', 'Someone else', 'Not a person' or 'Not decided'."""
    from clinic_app.gui.skeleton_style import ROLE_LABELS

    return tr(ROLE_LABELS.get(str(role), str(role)))


def camera_words(parameters: dict[str, Any]) -> str | None:
    """Where a run's camera model came from (services.camera_model.camera_line): the core's
    own sentence in English; in another language the same facts from the stored fields (the
    core's sentence is English prose). None for runs recorded before it was kept."""
    from clinic_app.services.camera_model import TYPICAL_DEPTH_M, camera_line

    if language() == "en":
        return camera_line(parameters)
    info = parameters.get("placement") if isinstance(parameters, dict) else None
    cam = info.get("camera") if isinstance(info, dict) else None
    if not isinstance(cam, dict) or not cam.get("sentence"):
        return None
    source, rel = str(cam.get("source", "")), cam.get("depth_uncertainty")
    spread = "" if rel is None else tr(
        " Distances about \u00b1{percent} of each distance (\u00b1{metres} m at {depth} m).",
        percent=percent(float(rel)), metres=number(float(rel) * TYPICAL_DEPTH_M, 2),
        depth=f"{TYPICAL_DEPTH_M:.0f}")
    if source == "camera":
        return tr("Camera calibrated with people at known distances.")
    if source == "intrinsics":
        return tr("Camera calibrated: its measured intrinsics give the focal length.")
    if source == "people":
        return tr("Warning: camera not calibrated; its focal length was estimated from the "
                  "people's recorded heights.") + spread
    if source == "general":
        return tr("Warning: the clinic's general focal model was used; distances may be off by "
                  "an unknown amount.")
    return tr("Warning: camera not calibrated; a typical camera of its kind was assumed. "
              "Calibrate it on the Calibration page.") + spread
