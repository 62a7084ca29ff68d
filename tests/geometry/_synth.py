"""Synthetic people for geometry tests: a real-proportioned body projected through a real camera."""

from __future__ import annotations

import numpy as np

from clinic_app.domain.sessions import CameraIntrinsics
from clinic_app.domain.skeleton import PersonFrame
from clinic_app.geometry.conventions import get_convention
from clinic_app.geometry.placement import box_centre_px, box_size_px, project_points

#: A standing COCO-17 body, 1.70 m tall, root (hip centre) at the origin; camera axes (y down).
_COCO_STANDING = np.array(
    [
        [0.00, -0.72, -0.08],  # nose
        [-0.03, -0.75, -0.06], [0.03, -0.75, -0.06],  # eyes
        [-0.07, -0.73, 0.0], [0.07, -0.73, 0.0],  # ears (left is +x: facing the camera)
        [-0.19, -0.50, 0.0], [0.19, -0.50, 0.0],  # shoulders
        [-0.22, -0.22, 0.02], [0.22, -0.22, 0.02],  # elbows
        [-0.23, 0.03, -0.05], [0.23, 0.03, -0.05],  # wrists
        [-0.10, 0.0, 0.0], [0.10, 0.0, 0.0],  # hips
        [-0.10, 0.42, 0.01], [0.10, 0.42, 0.01],  # knees
        [-0.10, 0.84, 0.04], [0.10, 0.84, 0.04],  # ankles
    ]
)  # fmt: skip
# swap so that index 1/3/5.. are left joints on the person's left (+x when facing the camera)
_COCO_STANDING[[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]] = _COCO_STANDING[
    [2, 1, 4, 3, 6, 5, 8, 7, 10, 9, 12, 11, 14, 13, 16, 15]
]
COCO_STANDING_1_70 = _COCO_STANDING

K_640 = CameraIntrinsics(fx=525.0, fy=525.0, cx=320.0, cy=240.0, width=640, height=480)


def weak_perspective_person(
    joints_true: np.ndarray,
    translation: np.ndarray,
    k: CameraIntrinsics,
    *,
    joints_model: np.ndarray | None = None,
    noise_px: float = 0.0,
    rng: np.random.Generator | None = None,
    convention: str = "coco17",
) -> PersonFrame:
    """The PersonFrame an ideal regressor would return for a body placed at `translation`.

    2D keypoints are the perspective projection (plus noise); the box is their extent; the cam
    (s, x, y) is the least-squares weak-perspective fit of the model's body (joints_model,
    default the true body) to the keypoints, in the CRMH convention.
    """
    rng = rng or np.random.default_rng(0)
    kp = project_points(joints_true + translation, k)
    if noise_px:
        kp = kp + rng.normal(scale=noise_px, size=kp.shape)
    model = joints_true if joints_model is None else joints_model
    box = np.array([*kp.min(0), *kp.max(0)])
    box = box + np.array([-10, -10, 10, 10])
    alpha, c = box_size_px(box), box_centre_px(box)
    # kp = (s X + xy) alpha/2 + c  ->  (kp - c) 2/alpha = s X + xy : linear in (s, x, y)
    rhs = ((kp - c) * 2 / alpha).reshape(-1)
    A = np.zeros((2 * len(kp), 3))
    A[0::2, 0], A[1::2, 0] = model[:, 0], model[:, 1]
    A[0::2, 1], A[1::2, 2] = 1, 1
    cam = np.linalg.lstsq(A, rhs, rcond=None)[0]
    get_convention(convention)
    return PersonFrame(
        box_xyxy=box,
        keypoints_2d=kp,
        confidences=np.ones(len(kp)),
        joints_3d=model,
        cam=cam,
        convention=convention,
    )
