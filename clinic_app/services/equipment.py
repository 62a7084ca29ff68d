"""Recordings, cameras and focal models: what the pipeline needs besides the patient records.

A recording is checked completely (exists, readable, a video, not imported before) before
anything is stored. The focal model is CRMH-p's f(height_m) = slope * height_m + intercept (px);
the paper's model is installed as the active one by the first migration.
"""

from __future__ import annotations

import logging
import math
import os
from collections.abc import Sequence
from pathlib import Path

from clinic_app.domain.errors import DuplicateError, InvalidInput, NotFound
from clinic_app.domain.focal import FocalModel
from clinic_app.domain.ids import stored_id
from clinic_app.domain.sentence import Sentence
from clinic_app.domain.sessions import Camera, CameraIntrinsics, SessionRecording
from clinic_app.persistence import audit, records
from clinic_app.persistence.database import Database

log = logging.getLogger(__name__)

CAMERA_NAME_MAX = 100


def import_recording(
    db: Database,
    session_id: int,
    path: str | os.PathLike[str],
    *,
    camera_name: str | None = None,
) -> SessionRecording:
    """Register a video file of a session (its fps, frames, size and sha256, read from the file).

    The camera is looked up by name and created (with the video's image size) if new.
    A damaged file follows io.video.check_readable: refused (RecordingError saying how many of
    how many frames can be read) below 90 % readable, else imported with its readable frames
    and a logged warning.
    RecordingError for a missing, unreadable or non-video file, DuplicateError for a file whose
    content was imported before; in both cases nothing is stored.
    """
    from clinic_app.io.video import check_readable, probe_video, sha256_of

    with db.session(write=False) as s:
        records.get_session(s, int(session_id))  # NotFound before reading a large file
    file = Path(path).expanduser()
    info, warning = check_readable(file, probe_video(file))
    if warning is not None:
        log.warning(warning)
    digest = sha256_of(file)
    if camera_name is not None:
        camera_name = _camera_name(camera_name)
    with db.session() as s:
        session = records.get_session(s, int(session_id))
        existing = records.recording_by_sha256(s, digest)
        if existing is not None:
            from clinic_app.persistence.overview import recording_names

            existing_id = stored_id(existing.id, "recording")
            named = recording_names(s, [existing_id]).get(existing_id)
            where = (Sentence("into {recording}", recording=named.short()) if named is not None
                     else Sentence("as recording {recording}", recording=existing.id))
            raise DuplicateError(
                "{file_name} was already imported {where}; the same file is not imported twice.",
                file_name=file.name, where=where,
                details=named.details() if named is not None else None,
            )
        camera_id = None
        if camera_name:
            camera = records.camera_by_name(s, camera_name) or records.insert_camera(
                s, Camera(id=None, name=camera_name, width=info.width, height=info.height)
            )
            camera_id = camera.id
        rec = records.insert_recording(
            s,
            session_id=session.id,
            file_path=str(file.resolve()),
            sha256=digest,
            fps=info.fps,
            frame_count=info.frame_count,
            width=info.width,
            height=info.height,
            duration_s=info.duration_s,
            camera_id=camera_id,
        )
        child = records.patient_by_id(s, session.child_id)
        audit.record(s, entity="recording", entity_id=rec.id, action="create",
                     patient_code=child.code if child else None, after=rec)
        return rec


def list_recordings(db: Database, session_id: int | None = None, *,
                    include_archived: bool = False) -> list[SessionRecording]:
    """Recordings by id; an archived child's only when asked (`include_archived`), and one
    session of an archived child is refused with a sentence unless asked."""
    from clinic_app.services.archived import refuse_archived

    with db.session(write=False) as s:
        if session_id is not None:
            session = records.get_session(s, int(session_id))
            child = records.patient_by_id(s, session.child_id)
            if child is not None:
                refuse_archived(child, include_archived, "recording lists")
        return records.list_recordings(s, int(session_id) if session_id is not None else None,
                                       include_archived=include_archived)


def get_recording(db: Database, recording_id: int) -> SessionRecording:
    with db.session(write=False) as s:
        return records.recording(s, int(recording_id))


# -- cameras --------------------------------------------------------------------------------


#: Longest focal model name (the column's length).
FOCAL_NAME_MAX = 200
#: The largest image side (px) a camera may have: beyond any sensor, and within every
#: database's integer column (PostgreSQL's INTEGER stops at 2147483647).
MAX_IMAGE_SIDE_PX = 100_000


def _camera_name(name: str) -> str:
    text = str(name or "").strip()
    if not text or len(text) > CAMERA_NAME_MAX:
        raise InvalidInput("A camera name must be 1 to {camera_name_max} characters.",
                           camera_name_max=CAMERA_NAME_MAX)
    if any(ord(c) < 32 or ord(c) == 127 for c in text):
        raise InvalidInput("A camera name may not hold control characters (tabs, line breaks, "
                           "NUL); type it again.")
    return text


def _positive(value: float | int | None, what: str) -> None:
    if value is not None and not (math.isfinite(float(value)) and float(value) > 0):
        raise InvalidInput("The camera's {what} must be a positive number, not {value}.",
                           what=what, value=value)
    if value is not None and what.startswith(("image", "width", "height")) and \
            float(value) > MAX_IMAGE_SIDE_PX:
        raise InvalidInput("The camera's {what} of {value} px is beyond any camera (at most "
                           "{max_image_side_px:,} px); check the number.",
                           what=what, value=value, max_image_side_px=MAX_IMAGE_SIDE_PX)


def add_camera(
    db: Database,
    name: str,
    *,
    width: int | None = None,
    height: int | None = None,
    intrinsics: CameraIntrinsics | None = None,
    distortion: Sequence[float] | None = None,
    kind: str | None = None,
    calibration_source: str | None = None,
) -> Camera:
    """A camera by name, with its image size in px and, if known, intrinsics and distortion.

    kind: domain.camera_kinds (its field-of-view prior where it has no intrinsics);
    calibration_source: where the intrinsics came from ("manual" when not said).
    """
    from clinic_app.domain.camera_kinds import camera_kind

    name = _camera_name(name)
    if kind is not None:
        kind = camera_kind(kind).name
    _positive(width, "image width")
    _positive(height, "image height")
    if intrinsics is not None:
        for what in ("fx", "fy", "width", "height"):
            _positive(getattr(intrinsics, what), what)
    dist = None
    if distortion is not None:
        dist = tuple(float(d) for d in distortion)
        if len(dist) not in (4, 5, 8, 12, 14) or not all(math.isfinite(d) for d in dist):
            raise InvalidInput(
                "Distortion must be 4, 5, 8, 12 or 14 finite OpenCV coefficients (k1 k2 p1 p2 k3...)."
            )
    with db.session() as s:
        if records.camera_by_name(s, name) is not None:
            raise DuplicateError("A camera named {name!r} already exists.", name=name)
        return records.insert_camera(
            s, Camera(id=None, name=name, width=width, height=height,
                      intrinsics=intrinsics, distortion=dist, kind=kind,
                      calibration_source=(calibration_source or "manual") if intrinsics else None)
        )


def get_camera(db: Database, name_or_id: str | int) -> Camera:
    """A camera by id (an int) or by name (text; a name of digits falls back to the id)."""
    with db.session(write=False) as s:
        if isinstance(name_or_id, int):
            cam = records.camera_by_id(s, name_or_id)
        else:
            cam = records.camera_by_name(s, str(name_or_id).strip())
            if cam is None and str(name_or_id).strip().isdigit():
                cam = records.camera_by_id(s, int(name_or_id))
        if cam is None:
            raise NotFound("There is no camera {name_or_id!r}.", name_or_id=name_or_id)
        return cam


def list_cameras(db: Database) -> list[Camera]:
    with db.session(write=False) as s:
        return records.list_cameras(s)


# -- focal models ---------------------------------------------------------------------------


def active_focal_model(db: Database, camera_id: int | None = None) -> FocalModel:
    """The model CRMH-p uses: the camera's own active one, else the active general one."""
    with db.session(write=False) as s:
        model = records.active_focal_model(s, camera_id)
    if model is None:
        raise NotFound(
            "No focal model is active; fit one with `clinic-app focal fit` or activate one."
        )
    return model


def save_focal_model(db: Database, model: FocalModel, *, activate: bool = True) -> FocalModel:
    """Store a fitted model; with `activate` it becomes the one used for its camera (or all)."""
    if not (math.isfinite(model.slope) and math.isfinite(model.intercept)):
        raise InvalidInput("A focal model's slope and intercept must be finite numbers.")
    if model.slope <= 0:
        raise InvalidInput(
            "A focal model must grow with height (slope {slope:g} px/m is not positive).",
            slope=model.slope
        )
    if not model.name.strip():
        raise InvalidInput("A focal model needs a name.")
    if len(model.name) > FOCAL_NAME_MAX or "\x00" in model.name:
        raise InvalidInput("A focal model's name must be 1 to {focal_name_max} characters of "
                           "text ({model_name} given).",
                           focal_name_max=FOCAL_NAME_MAX, model_name=len(model.name))
    with db.session() as s:
        if model.camera_id is not None and records.camera_by_id(s, model.camera_id) is None:
            raise NotFound("There is no camera {camera_id}.", camera_id=model.camera_id)
        return records.insert_focal_model(s, model, activate=activate)


def list_focal_models(db: Database) -> list[FocalModel]:
    with db.session(write=False) as s:
        return records.list_focal_models(s)
