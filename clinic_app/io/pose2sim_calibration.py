"""Pose2Sim / Qualisys calibration.toml: each camera's intrinsics, distortion and pose.

Each [cam_xx] table holds `size` [width, height] px, `matrix` K (px), `distortions`
[k1, k2, p1, p2] (OpenCV order), `rotation` (Rodrigues vector) and `translation` (m), world to
camera: X_cam = R X_world + t. Tables without a matrix (e.g. [metadata]) are skipped.
"""

from __future__ import annotations

import math
import os
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.sessions import CameraIntrinsics


@dataclass(frozen=True)
class CalibratedCamera:
    name: str
    intrinsics: CameraIntrinsics
    distortion: tuple[float, ...]
    rotation: np.ndarray  # (3, 3) world -> camera
    translation: np.ndarray  # (3,) metres

    def world_to_camera(self, points_world: np.ndarray) -> np.ndarray:
        """(..., 3) world metres -> (..., 3) camera metres (x right, y down, z forward)."""
        return np.asarray(points_world, dtype=np.float64) @ self.rotation.T + self.translation

    def project(self, points_world: np.ndarray) -> np.ndarray:
        """(..., 3) world metres -> (..., 2) px with the lens distortion (OpenCV model)."""
        import cv2

        pts = np.asarray(points_world, dtype=np.float64)
        flat = pts.reshape(-1, 3)
        ok = np.isfinite(flat).all(axis=1)
        out = np.full((flat.shape[0], 2), np.nan)
        if ok.any():
            k = self.intrinsics
            K = np.array([[k.fx, 0, k.cx], [0, k.fy, k.cy], [0, 0, 1.0]])
            rvec, _ = cv2.Rodrigues(self.rotation)
            proj, _ = cv2.projectPoints(flat[ok], rvec, self.translation, K,
                                        np.asarray(self.distortion, dtype=np.float64))
            out[ok] = proj.reshape(-1, 2)
        return out.reshape(*pts.shape[:-1], 2)


def _rodrigues(vector: np.ndarray) -> np.ndarray:
    theta = float(np.linalg.norm(vector))
    if theta < 1e-12:
        return np.eye(3)
    k = vector / theta
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(theta) * kx + (1 - math.cos(theta)) * (kx @ kx)


#: A calibration.toml is a few kilobytes; anything far larger was chosen by mistake.
MAX_CALIBRATION_BYTES = 4 * 1024 * 1024


def read_pose2sim_calibration(path: str | os.PathLike[str]) -> dict[str, CalibratedCamera]:
    """Cameras by name (e.g. "cam_01"), or InvalidInput naming what is wrong."""
    p = Path(path)
    try:
        if p.is_file() and p.stat().st_size > MAX_CALIBRATION_BYTES:
            raise InvalidInput("{p_name} is far too large for a Pose2Sim calibration.toml (a "
                               "video?); choose the calibration file.",
                               p_name=p.name)
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except OSError as exc:
        raise InvalidInput("The calibration file {p} cannot be read: {strerror}.",
                           p=p, strerror=exc.strerror) from exc
    except UnicodeDecodeError:
        raise InvalidInput("{p_name} is not a text file (a video or a picture?); choose the "
                           "Pose2Sim calibration.toml.", p_name=p.name) from None
    except tomllib.TOMLDecodeError as exc:
        raise InvalidInput("{p_name} is not a valid TOML calibration file: {exc}.",
                           p_name=p.name, exc=exc) from exc
    cameras: dict[str, CalibratedCamera] = {}
    for key, table in data.items():
        if not isinstance(table, dict) or "matrix" not in table:
            continue
        try:
            K = np.asarray(table["matrix"], dtype=np.float64).reshape(3, 3)
            width, height = (int(round(v)) for v in table["size"])
            dist = tuple(float(v) for v in table.get("distortions", ()))
            rvec = np.asarray(table["rotation"], dtype=np.float64).reshape(3)
            tvec = np.asarray(table["translation"], dtype=np.float64).reshape(3)
        except (KeyError, ValueError, TypeError, OverflowError) as exc:
            raise InvalidInput(
                "{p_name}: camera [{key}] lacks a usable size, matrix, rotation or translation.",
                p_name=p.name, key=key
            ) from exc
        if table.get("fisheye"):
            raise InvalidInput("{p_name}: camera [{key}] is a fisheye lens, which is not "
                               "supported.", p_name=p.name, key=key)
        intr = CameraIntrinsics(float(K[0, 0]), float(K[1, 1]), float(K[0, 2]), float(K[1, 2]),
                                width, height)
        cameras[str(table.get("name", key))] = CalibratedCamera(
            str(table.get("name", key)), intr, dist, _rodrigues(rvec), tvec
        )
    if not cameras:
        raise InvalidInput("{p_name} describes no camera (no table with a 'matrix').",
                           p_name=p.name)
    return cameras
