"""Focal models of CRMH-p as use cases: derive one from a camera's intrinsics, fit one from
samples (a CSV of a calibration session), list, show and activate them.

The paper's model (f = 164.47 h + 135.23 px) was fitted for its Kinect video and the CRMH
network. With another camera and another body regressor it places people at the wrong depth
(about 4x too close with the bundled BlazePose backend on a 1080 x 1920 phone camera). A camera
with known intrinsics implies the right model for a backend whose body has a fixed stature:
f(h) = f_cam h / H_body (geometry.focal_fit.focal_model_from_intrinsics). Without intrinsics, a
model is fitted from frames where people of known height stand at known depths (eq. 2 solved
for f, weighted RANSAC of sec. II-B, services.calibration).
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from clinic_app.domain.errors import FittingError, InvalidInput, NotFound
from clinic_app.domain.focal import FocalModel
from clinic_app.domain.sentence import Sentence
from clinic_app.domain.sessions import Camera, CameraIntrinsics
from clinic_app.persistence import records as rec
from clinic_app.persistence.database import Database
from clinic_app.services.calibration import FocalSample, check_depth, check_height

if TYPE_CHECKING:
    from clinic_app.pose.factory import BackendDescriptor

#: CSV columns of a sample file: either focal_px, or the weak-perspective scale s and the box
#: size alpha (px) from which eq. 2 gives f = Z s alpha / mu.
CSV_FOCAL_COLUMNS = ("height_m", "depth_m", "focal_px")
CSV_SCALE_COLUMNS = ("height_m", "depth_m", "s", "box_size_px")


def backend_body_stature_m(backend: str | BackendDescriptor) -> float:
    """H_body (metres): the stature of a pose backend's root-relative body, as its descriptor
    says (pose.factory); InvalidInput for a backend whose body has no fixed stature."""
    from clinic_app.pose.factory import get_backend

    descriptor = get_backend(backend) if isinstance(backend, str) else backend
    if descriptor.body_stature_m is None:
        raise InvalidInput(
            "The body size of the pose backend {descriptor_name!r} is not known, so no focal "
            "model can be derived for it; fit one from calibration samples with `clinic-app "
            "focal fit`.", descriptor_name=descriptor.name
        )
    return float(descriptor.body_stature_m)


def camera_focal_px(intrinsics: CameraIntrinsics, width: int | None = None,
                    height: int | None = None) -> float:
    """The camera's focal length (px, mean of fx and fy) for frames of width x height px."""
    k = intrinsics
    if width and height and (width, height) != (k.width, k.height):
        k = k.scaled_to(int(width), int(height))
    return 0.5 * (k.fx + k.fy)


def intrinsics_model(camera: Camera, backend: str | BackendDescriptor, *, width: int | None = None,
                     height: int | None = None) -> FocalModel:
    """The model a calibrated camera implies for `backend` (not stored); InvalidInput without
    intrinsics. width/height: the frames it is for (default: the camera's image size)."""
    from clinic_app.geometry.focal_fit import focal_model_from_intrinsics

    if camera.intrinsics is None:
        raise InvalidInput(
            "The camera {camera_name!r} has no intrinsics; add them with `clinic-app cameras "
            "add` (--fx --fy --cx --cy, --from-pose2sim or --checkerboard), or fit a focal "
            "model from samples with `clinic-app focal fit`.", camera_name=camera.name
        )
    f_cam = camera_focal_px(camera.intrinsics, width or camera.width, height or camera.height)
    name = backend if isinstance(backend, str) else backend.name
    return focal_model_from_intrinsics(
        f_cam, backend_body_stature_m(backend),
        name=f"{camera.name} intrinsics ({name})", camera_id=camera.id,
    )


def derive_focal_model(db: Database, camera_name_or_id: str | int, *,
                       backend: str | BackendDescriptor = "blazepose",
                       activate: bool = True) -> FocalModel:
    """Store (and by default activate for the camera) the model its intrinsics imply."""
    from clinic_app.services import records

    camera = records.get_camera(db, camera_name_or_id)
    model = intrinsics_model(camera, backend)
    return records.save_focal_model(db, model, activate=activate)


# -- samples ----------------------------------------------------------------------------------


def _number(value: Any, what: str, where: str) -> float:
    try:
        x = float(str(value).strip().replace(",", ".")) if isinstance(value, str) else float(value)
    except (TypeError, ValueError):
        raise InvalidInput("{where}: the {what} {value!r} is not a number.",
                           where=where, what=what, value=value) from None
    if not math.isfinite(x):
        raise InvalidInput("{where}: the {what} must be a finite number, not {value!r}.",
                           where=where, what=what, value=value)
    return x


def sample_from_mapping(values: Mapping[str, Any], *, label: str = "", mu: float = 2.0) -> FocalSample:
    """A sample from height_m, depth_m and focal_px, or height_m, depth_m, s and box_size_px."""
    from clinic_app.geometry.placement import focal_from_known_depth

    where = label or "A sample"
    for col in ("height_m", "depth_m"):
        if values.get(col) in (None, ""):
            raise InvalidInput("{where} has no {col}.", where=where, col=col)
    h = check_height(_number(values["height_m"], "height", where))
    z = check_depth(_number(values["depth_m"], "depth", where))
    if values.get("focal_px") not in (None, ""):
        f = _number(values["focal_px"], "focal length", where)
        s = _number(values["s"], "scale s", where) if values.get("s") not in (None, "") else math.nan
        alpha = (_number(values["box_size_px"], "box size", where)
                 if values.get("box_size_px") not in (None, "") else math.nan)
    elif values.get("s") not in (None, "") and values.get("box_size_px") not in (None, ""):
        s = _number(values["s"], "scale s", where)
        alpha = _number(values["box_size_px"], "box size", where)
        if not (s > 0 and alpha > 0):
            raise InvalidInput("{where}: the scale s and the box size must be positive.",
                               where=where)
        f = float(focal_from_known_depth(z, s, alpha, mu))
    else:
        raise InvalidInput(
            "{where} needs a focal_px, or both s and box_size_px, besides height_m and depth_m.",
            where=where
        )
    if not f > 0:
        raise InvalidInput("{where}: the focal length must be a positive number of pixels, not "
                           "{f:g}.", where=where, f=f)
    return FocalSample(label, h, z, f, s, alpha)


def read_samples_csv(path: str | os.PathLike[str]) -> list[FocalSample]:
    """Samples from a CSV with a header row (CSV_FOCAL_COLUMNS or CSV_SCALE_COLUMNS)."""
    p = Path(path).expanduser()
    try:
        text = p.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InvalidInput("The sample file {p} does not exist.", p=p) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InvalidInput("The sample file {p} cannot be read as text: {exc}.", p=p, exc=exc) from exc
    reader = csv.DictReader(text.splitlines())
    header = [c.strip() for c in (reader.fieldnames or [])]
    if not ({"height_m", "depth_m"} <= set(header)
            and ("focal_px" in header or {"s", "box_size_px"} <= set(header))):
        raise InvalidInput(
            "{p_name} needs a header row with the columns {csv_focal_columns} (or "
            "{csv_scale_columns}); it has {value}.",
            p_name=p.name, csv_focal_columns=', '.join(CSV_FOCAL_COLUMNS), csv_scale_columns=', '.join(CSV_SCALE_COLUMNS), value=', '.join(header) or 'none'
        )
    samples = []
    for line, row in enumerate(reader, start=2):
        clean = {str(k).strip(): v for k, v in row.items() if k is not None}
        if not any(str(v or "").strip() for v in clean.values()):
            continue
        samples.append(sample_from_mapping(clean, label=Sentence("{file} line {line}",
                                                                  file=p.name, line=line)))
    if not samples:
        raise InvalidInput("{p_name} holds no samples below its header.", p_name=p.name)
    return samples


def fit_focal_model_from_samples(
    db: Database,
    samples: Iterable[FocalSample | Mapping[str, Any]],
    *,
    name: str,
    camera: str | int | None = None,
    loss: str = "weighted",
    activate: bool = True,
) -> tuple[FocalModel, Any]:
    """Fit the paper's RANSAC line to the samples and store it (active when `activate`).

    Returns the stored model and the geometry.focal_fit.FocalFit (inliers, residuals). Every
    check (names, camera, samples, the fit itself) runs before anything is stored.
    """
    from clinic_app.services import records
    from clinic_app.services.calibration import fit_samples, save_fit

    if loss not in ("weighted", "plain"):
        raise InvalidInput("Unknown loss {loss!r}; use 'weighted' (the paper's) or 'plain'.",
                           loss=loss)
    if not str(name or "").strip():
        raise InvalidInput("Give the focal model a name, e.g. the camera and the date.")
    cam = records.get_camera(db, camera) if camera is not None else None
    clean: list[FocalSample] = [
        s if isinstance(s, FocalSample) else sample_from_mapping(s, label=Sentence("Sample {number}",
                                                                              number=i + 1))
        for i, s in enumerate(samples)
    ]
    for s in clean:
        check_height(s.height_m)
        check_depth(s.depth_m)
    try:
        fit = fit_samples(clean, loss=loss)
    except FittingError as exc:
        raise InvalidInput(exc.template, details=exc.details, **exc.fields) from exc
    model = save_fit(db, fit, name, camera_id=cam.id if cam else None, activate=activate)
    return model, fit


# -- stored models ----------------------------------------------------------------------------


def _model_id(model_id: int | str) -> int:
    from clinic_app.domain.ids import MAX_ID

    try:
        value = int(str(model_id).strip())
    except ValueError:
        raise InvalidInput("A focal model id is a number (see `clinic-app focal list`), not "
                           "{model_id!r}.", model_id=model_id) from None
    if not 1 <= value <= MAX_ID:
        raise NotFound("There is no focal model {value}; see `clinic-app focal list`.",
                       value=value)
    return value


def get_focal_model(db: Database, model_id: int | str) -> FocalModel:
    mid = _model_id(model_id)
    with db.session(write=False) as s:
        model = rec.focal_model_by_id(s, mid)
    if model is None:
        raise NotFound("There is no focal model {mid}; see `clinic-app focal list`.", mid=mid)
    return model


def activate_focal_model(db: Database, model_id: int | str) -> FocalModel:
    """Make a stored model the one CRMH-p uses for its camera (or for every camera)."""
    mid = _model_id(model_id)
    with db.session() as s:
        model = rec.activate_focal_model(s, mid)
        if model is None:
            raise NotFound("There is no focal model {mid}; see `clinic-app focal list`.", mid=mid)
        return model


def list_focal_models(db: Database) -> Sequence[FocalModel]:
    from clinic_app.services import records

    return records.list_focal_models(db)
