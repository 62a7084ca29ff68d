"""Default cameras: intrinsics from the frame size and a field-of-view prior for the kind.

Most clinics never calibrate. A camera of a known kind has a field of view within a known range,
and its principal point is near the image centre, so the frame size alone gives usable
intrinsics: f = (L / 2) / tan(FOV / 2) px, with L the image's long side in px and FOV the
horizontal field of view across that side. The range turns into an uncertainty of f, hence of
every depth (Z is proportional to f for a body of known size, eq. 2).

Fields of view (across the long side, video mode):
- phone: main cameras of 24-28 mm equivalent focal length span 65-74 degrees across the
  sensor (26 mm: 69 degrees), and video modes crop 5-15 % of that for stabilisation: 65 degrees,
  55-78; the default, because most clinics film with a phone or a tablet;
- webcam: 60-90 degrees (a common 1080p webcam: 70 degrees);
- kinect: Kinect v2's colour camera 84.1 degrees, Kinect v1 and Azure Kinect's 16:9 modes 62-90;
- action: action cameras in their wide modes, 100-130 degrees (strong fisheye distortion:
  calibrate one rather than rely on this).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.sessions import CameraIntrinsics


@dataclass(frozen=True)
class CameraKind:
    name: str
    description: str
    fov_deg: float  # horizontal field of view across the image's long side
    fov_range_deg: tuple[float, float]

    def focal_px(self, width: int, height: int, fov_deg: float | None = None) -> float:
        """f (px) for frames of width x height px."""
        half = math.radians(self.fov_deg if fov_deg is None else fov_deg) / 2
        return (max(width, height) / 2) / math.tan(half)

    def intrinsics(self, width: int, height: int) -> CameraIntrinsics:
        f = self.focal_px(width, height)
        return CameraIntrinsics(f, f, width / 2, height / 2, int(width), int(height))

    @property
    def focal_sd_log(self) -> float:
        """The prior's width as a standard deviation of ln f (half the range's log-width)."""
        lo, hi = self.fov_range_deg
        return 0.5 * math.log(math.tan(math.radians(hi) / 2) / math.tan(math.radians(lo) / 2))

    @property
    def depth_uncertainty(self) -> float:
        """Relative depth error (fraction) at either end of the field-of-view range."""
        lo, hi = self.fov_range_deg
        mid = math.tan(math.radians(self.fov_deg) / 2)
        return max(abs(mid / math.tan(math.radians(a) / 2) - 1) for a in (lo, hi))


CAMERA_KINDS: dict[str, CameraKind] = {
    k.name: k for k in (
        CameraKind("phone", "phone or tablet camera", 65.0, (55.0, 78.0)),
        CameraKind("webcam", "webcam", 70.0, (60.0, 90.0)),
        CameraKind("kinect", "Kinect colour camera", 84.1, (62.0, 90.0)),
        CameraKind("action", "action camera (wide mode)", 118.0, (100.0, 130.0)),
    )
}
DEFAULT_CAMERA_KIND = "phone"


def camera_kind(name: str | None) -> CameraKind:
    """The kind by name (None: the default kind); InvalidInput listing the kinds otherwise."""
    key = (name or DEFAULT_CAMERA_KIND).strip().lower()
    if key not in CAMERA_KINDS:
        raise InvalidInput("Unknown camera kind {name!r}; choose one of {camera_kinds}.",
                           name=name, camera_kinds=', '.join(CAMERA_KINDS))
    return CAMERA_KINDS[key]
