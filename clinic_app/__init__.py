"""clinic_app: clinical motion assessment for robot-assisted autism therapy.

Reconstructs a therapist's and a child's 3D skeletons from session recordings with CRMH-p
(per-person focal length regressed on height), keeps them per child over months, and turns
them into motor-skill progress reports. Nothing here imports Qt, torch, open3d or OpenCV at
import time; those load inside the modules that use them.
"""

from __future__ import annotations

__version__ = "0.1.0"
