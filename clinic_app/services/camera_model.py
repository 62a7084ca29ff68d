"""Which camera model places a recording's people, and what that means for its distances.

In this order (the first that exists wins):
1. "camera": a focal model fitted for the recording's camera (calibration samples);
2. "intrinsics": the camera's measured intrinsics (checkerboard, a calibration file, typed in);
3. "people": intrinsics self-calibrated from the people's recorded heights
   (services.camera_calibration), with their bootstrap uncertainty;
4. "general": a focal model the clinic fitted and activated for every camera;
5. "default": a default camera for the frame size and the camera's kind (domain.camera_kinds).
The paper's own focal model (its Kinect and the CRMH network) is used only when asked for by
name ("paper"): with another camera and body model it puts people metres too near.

Every choice carries a sentence in plain words for the run's record, `process`, the review
header and the report's methods section, and an approximate depth uncertainty.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from clinic_app.domain.camera_kinds import camera_kind
from clinic_app.domain.errors import InvalidInput, NotFound
from clinic_app.domain.focal import PAPER_FOCAL_MODEL, FocalModel
from clinic_app.domain.sessions import Camera, CameraIntrinsics

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database
    from clinic_app.pose.factory import BackendDescriptor

#: The depth at which a relative depth uncertainty is turned into metres in sentences.
TYPICAL_DEPTH_M = 3.0
FOCAL_MODEL_CHOICES = ("auto", "paper")


def is_paper_model(model: FocalModel) -> bool:
    return (model.camera_id is None and math.isclose(model.slope, PAPER_FOCAL_MODEL.slope)
            and math.isclose(model.intercept, PAPER_FOCAL_MODEL.intercept))


def intrinsics_for_frames(k: CameraIntrinsics, width: int, height: int,
                          camera_name: str = "the camera") -> tuple[CameraIntrinsics, str | None]:
    """The intrinsics for frames of width x height px, and a sentence when they were adapted.

    Same shape (aspect within 0.5 %): scaled evenly. A few pixels more or less on a side (at
    most 16, as video encoders pad or crop to macroblocks, e.g. 1088 for 1080): the focal length
    is kept and the principal point moved by half the difference (a centred crop). Anything
    else is refused (InvalidInput): pixels stretched unevenly would distort every distance.
    """
    if (k.width, k.height) == (width, height):
        return k, None
    size = f"{camera_name} was calibrated at {k.width}x{k.height} px and these frames are " \
           f"{width}x{height} px"
    sx, sy = width / k.width, height / k.height
    if abs(sx / sy - 1) <= 0.005:
        s = 0.5 * (sx + sy)
        scaled = CameraIntrinsics(k.fx * s, k.fy * s, k.cx * sx, k.cy * sy, width, height)
        return scaled, f"{size}: the calibration was scaled by {s:.3f} (the same shape)."
    if abs(width - k.width) <= 16 and abs(height - k.height) <= 16:
        dx, dy = (width - k.width) / 2, (height - k.height) / 2
        cropped = CameraIntrinsics(k.fx, k.fy, k.cx + dx, k.cy + dy, width, height)
        return cropped, (f"{size}: taken as the same picture cropped or padded at its edges "
                         "(the focal length kept, the centre moved).")
    raise InvalidInput("{size}, another shape; calibrate the camera at this frame size or "
                       "attach another camera.", size=size)


@dataclass(frozen=True)
class CameraChoice:
    """The camera model of a run: where it came from and what it means."""

    source: str  # camera, intrinsics, people, general, default, paper
    focal_model: FocalModel | None  # CRMH-p's model (derived from the intrinsics where known)
    intrinsics: CameraIntrinsics | None  # the pinhole camera assumed (None for fitted models)
    depth_uncertainty: float | None  # relative (fraction of each distance); None: unknown
    sentence: str
    note: str | None = None  # a frame-size adaptation

    @property
    def calibrated(self) -> bool:
        return self.source in ("camera", "intrinsics")

    def as_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"source": self.source, "calibrated": self.calibrated,
                               "sentence": self.sentence}
        if self.depth_uncertainty is not None:
            out["depth_uncertainty"] = round(float(self.depth_uncertainty), 4)
        if self.intrinsics is not None:
            out["focal_px"] = round(0.5 * (self.intrinsics.fx + self.intrinsics.fy), 2)
        if self.note:
            out["note"] = self.note
        return out


def _metres(rel: float) -> str:
    return f"about ±{rel * 100:.0f} % of each distance (±{rel * TYPICAL_DEPTH_M:.2f} m at " \
           f"{TYPICAL_DEPTH_M:.0f} m)"


def _derived(camera: Camera | None, k: CameraIntrinsics, backend: str | BackendDescriptor,
             name: str) -> FocalModel | None:
    from clinic_app.geometry.focal_fit import focal_model_from_intrinsics
    from clinic_app.services.focal import backend_body_stature_m

    try:
        stature = backend_body_stature_m(backend)
    except InvalidInput:
        return None  # a backend of unknown body size: CRMH-p cannot use the intrinsics
    return focal_model_from_intrinsics(0.5 * (k.fx + k.fy), stature, name=name,
                                       camera_id=camera.id if camera else None)


def choose_camera_model(db: Database, camera: Camera | None, width: int, height: int, *,
                        backend: str | BackendDescriptor = "blazepose",
                        focal_model: str | None = None) -> CameraChoice:
    """The camera model for frames of width x height px of `camera` (None: no camera known).

    backend: the pose backend's name or descriptor (its body stature turns intrinsics into a
    focal model; pose.factory).

    focal_model: None or "auto" for the order in the module docstring, "paper" for the paper's.
    """
    descriptor = backend
    backend = backend if isinstance(backend, str) else backend.name
    from clinic_app.services import records

    choice = (focal_model or "auto").strip().lower()
    if choice not in FOCAL_MODEL_CHOICES:
        raise InvalidInput("Unknown focal model {focal_model!r}; choose auto (the best the "
                           "clinic has) or paper (the paper's Kinect set-up).",
                           focal_model=focal_model)
    if choice == "paper":
        return CameraChoice("paper", PAPER_FOCAL_MODEL, None, None,
                            "The paper's focal model (its Kinect camera and body model) was "
                            "asked for: distances are right only for that set-up.")
    try:
        model = records.active_focal_model(db, camera.id if camera else None)
    except NotFound:
        model = None
    if camera is not None and model is not None and model.camera_id == camera.id:
        return CameraChoice("camera", model, None, None,
                            f"Camera {camera.name!r} calibrated with people at known "
                            f"distances (focal model {model.name!r}).")
    if camera is not None and camera.intrinsics is not None:
        k, note = intrinsics_for_frames(camera.intrinsics, width, height, f"camera {camera.name!r}")
        if camera.calibration_source == "people":
            info = camera.calibration or {}
            rel = float(info.get("focal_sd_px", math.nan)) / max(float(info.get("focal_px", 1.0)), 1.0)
            rel = rel if math.isfinite(rel) else 0.15
            if info.get("prior_decided"):
                kind = camera_kind(camera.kind)
                sentence = (f"Camera {camera.name!r} not calibrated: its height and tilt were "
                            "estimated from the people's recorded heights, but they did not "
                            f"tell its focal length, so that of a typical {kind.description} "
                            f"is used; distances {_metres(rel)}.")
            else:
                sentence = (f"Camera {camera.name!r} not calibrated: its focal length and "
                            "height were estimated from the people's recorded heights; "
                            f"distances {_metres(rel)}.")
            return CameraChoice("people", _derived(camera, k, descriptor, f"{camera.name} "
                                f"from people ({backend})"), k, rel, sentence, note)
        source = camera.calibration_source or "manual"
        return CameraChoice("intrinsics", _derived(camera, k, descriptor, f"{camera.name} "
                            f"intrinsics ({backend})"), k, None,
                            f"Camera {camera.name!r} calibrated ({source}).", note)
    if model is not None and not is_paper_model(model):
        return CameraChoice("general", model, None, None,
                            f"The clinic's general focal model {model.name!r} (fitted for "
                            "another camera, maybe): distances may be off by an unknown amount.")
    kind = camera_kind(camera.kind if camera else None)
    k = kind.intrinsics(width, height)
    rel = kind.depth_uncertainty
    what = f"camera {camera.name!r}" if camera is not None else "the recording's camera"
    sentence = (f"Camera not calibrated: {what} is assumed to be a {kind.description} "
                f"({kind.fov_deg:.0f}° field of view, {kind.fov_range_deg[0]:.0f}-"
                f"{kind.fov_range_deg[1]:.0f}° for such cameras); distances {_metres(rel)}. "
                "Calibrate it, or estimate it from the people (`clinic-app cameras "
                "self-calibrate`).")
    return CameraChoice("default", _derived(camera, k, descriptor, f"default {kind.name} camera "
                        f"({backend})"), k, rel, sentence)


def camera_line(parameters: dict[str, Any]) -> str | None:
    """A run's camera provenance in one line ("Warning: " first where the camera is not
    calibrated), from its stored parameters; None for runs recorded before it was kept."""
    info = parameters.get("placement") if isinstance(parameters, dict) else None
    cam = info.get("camera") if isinstance(info, dict) else None
    if not isinstance(cam, dict) or not cam.get("sentence"):
        return None
    line = ("" if cam.get("calibrated") else "Warning: ") + str(cam["sentence"])
    return f"{line} {cam['note']}" if cam.get("note") else line
