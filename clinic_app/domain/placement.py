"""How a run placed its people in 3D, as one value: written by processing, read by re-placement
and reports.

A `PlacementSpec` is stored in the run's parameters under "placement" (`to_json`) and read back
(`from_json`), so a run's result can be reproduced and its people placed again with corrected
heights; `describe()` says it in plain words for the report and the review. The JSON keeps the
keys runs have always stored, so runs made before this type existed read the same and a
finished run is still recognised as the same request.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.focal import FocalModel
from clinic_app.domain.processing import PlacementMethod
from clinic_app.domain.sessions import CameraIntrinsics

#: Where the camera model came from (services.camera_model): the camera's own fitted model,
#: its intrinsics, the people's self-calibration, the general model, a default camera for the
#: frame size, or the paper's set-up.
FOCAL_SOURCES = ("camera", "intrinsics", "people", "general", "default", "paper")


def placement_method(value: object) -> PlacementMethod:
    """`value` as a placement method, or InvalidInput naming the methods."""
    try:
        return PlacementMethod(str(value))
    except ValueError:
        raise InvalidInput("Unknown placement method {value!r}; choose one of "
                           "{placementmethod}.",
                           value=value, placementmethod=', '.join(m.value for m in PlacementMethod)) from None


@dataclass(frozen=True)
class PlacementSpec:
    """One placement configuration (geometry.placement.make_placer takes exactly these).

    mu: eq. 2's depth factor. focal_model/focal_source: CRMH-p's f(height) and where it came
    from. focal_px: CRMH's one focal length (px). intrinsics: metric-height's camera (px).
    camera: the camera model's provenance as services.camera_model records it (source,
    calibrated, a sentence for the user). calibrated: False where the depths rest on an
    uncalibrated camera (the report warns). stature_ratio, lateral_focal_px: optional
    refinements of metric-height and CRMH-p.
    """

    method: PlacementMethod  # a string is read as the method it names
    mu: float = 2.0
    focal_model: FocalModel | None = None
    focal_source: str | None = None
    focal_px: float | None = None
    intrinsics: CameraIntrinsics | None = None
    stature_ratio: float | None = None
    lateral_focal_px: float | None = None
    camera: dict[str, Any] | None = None
    calibrated: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "method", placement_method(self.method))
        if self.focal_source is not None and self.focal_source not in FOCAL_SOURCES:
            raise InvalidInput("A focal model comes from {focal_sources}, not {focal_source!r}.",
                               focal_sources=', '.join(FOCAL_SOURCES), focal_source=self.focal_source)

    @property
    def camera_calibrated(self) -> bool:
        """False where the depths rest on an uncalibrated camera (the report says so)."""
        return self.calibrated

    # --- JSON -------------------------------------------------------------------------------
    def to_json(self) -> dict[str, Any]:
        """Plain JSON, the keys runs store under parameters["placement"]."""
        out: dict[str, Any] = {"method": self.method.value, "mu": self.mu}
        if self.camera is not None:
            out["camera"] = dict(self.camera)
        if self.focal_model is not None:
            fm = self.focal_model
            out["focal_model"] = {"id": fm.id, "name": fm.name, "slope": fm.slope,
                                  "intercept": fm.intercept, "fit_method": fm.fit_method,
                                  "source": self.focal_source}
            if not self.camera_calibrated:
                out["focal_model"]["camera_calibrated"] = False
        if self.method is PlacementMethod.CRMH:
            out["focal_px"] = self.focal_px
        elif self.focal_px is not None:
            out["focal_px"] = self.focal_px
        if self.intrinsics is not None:
            out["intrinsics"] = dataclasses.asdict(self.intrinsics)
        for key in ("stature_ratio", "lateral_focal_px"):
            if getattr(self, key) is not None:
                out[key] = getattr(self, key)
        return out

    @classmethod
    def from_json(cls, data: dict[str, Any] | None, *,
                  default_method: PlacementMethod | str | None = None) -> PlacementSpec:
        """The spec a run stored; `default_method` for a run that recorded no placement."""
        info = dict(data or {})
        method = info.get("method") or default_method
        if method is None:
            raise InvalidInput("The run recorded no placement method; process the recording again.")
        fm = info.get("focal_model") or None
        focal_model = None
        if isinstance(fm, dict):
            focal_model = FocalModel(id=fm.get("id"), name=str(fm.get("name", "")),
                                     slope=float(fm["slope"]), intercept=float(fm["intercept"]),
                                     fit_method=str(fm.get("fit_method") or "ransac-weighted"))
        k = info.get("intrinsics") or None
        intrinsics = None
        if isinstance(k, dict):
            intrinsics = CameraIntrinsics(float(k["fx"]), float(k["fy"]), float(k["cx"]),
                                          float(k["cy"]), int(k["width"]), int(k["height"]))

        camera = info.get("camera") if isinstance(info.get("camera"), dict) else None
        if isinstance(fm, dict):
            calibrated = fm.get("camera_calibrated", True) is not False
        else:
            calibrated = bool((camera or {}).get("calibrated", True))

        def number(key: str) -> float | None:
            value = info.get(key)
            return None if value is None else float(value)

        return cls(method=placement_method(method), mu=float(info.get("mu", 2.0)),
                   focal_model=focal_model,
                   focal_source=(fm.get("source") if isinstance(fm, dict) else None),
                   focal_px=number("focal_px"), intrinsics=intrinsics,
                   stature_ratio=number("stature_ratio"),
                   lateral_focal_px=number("lateral_focal_px"), camera=camera,
                   calibrated=calibrated)

    # --- words ------------------------------------------------------------------------------
    def focal_text(self) -> str:
        """The depth model in a few words (the report's "Focal model" column)."""
        if self.focal_model is not None:
            fm = self.focal_model
            name = f" ({fm.name})" if fm.name else ""
            return f"f = {fm.slope:.2f} h + {fm.intercept:.2f} px{name}"
        if self.focal_px is not None and math.isfinite(self.focal_px):
            return f"f = {self.focal_px:.1f} px (one focal length)"
        if self.intrinsics is not None:
            return f"intrinsics fx {self.intrinsics.fx:.1f} px, body scaled to height"
        if self.method in (PlacementMethod.METRIC_HEIGHT, PlacementMethod.FITTED):
            return "camera intrinsics"
        return "not recorded"

    def describe(self) -> str:
        """The whole placement in one plain sentence, for a therapist or a reviewer."""
        how = {
            PlacementMethod.CRMH: "CRMH: one focal length for everyone",
            PlacementMethod.CRMH_P: "CRMH-p: the focal length follows each person's height",
            PlacementMethod.METRIC_HEIGHT: "metric height: each body scaled to the person's "
                                           "recorded height, placed by least squares",
            PlacementMethod.FITTED: "fitted: each person's own skeleton fitted to the 2D joints",
        }.get(self.method, self.method.value)
        text = f"{how} ({self.focal_text()})"
        if self.focal_source == "intrinsics":
            text += ", derived from the camera's intrinsics"
        elif not self.camera_calibrated:
            text += "; the camera is uncalibrated, so depths are approximate"
        text += "."
        if self.camera and self.camera.get("sentence"):
            text += f" {self.camera['sentence']}"
        return text
