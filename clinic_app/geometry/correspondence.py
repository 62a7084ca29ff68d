"""Like with like: which point of one skeleton convention compares with which point of another.

The common joint set (geometry.conventions) forms each joint by one rule per convention, which
is what stature and role assignment need; a comparison against a reference needs more: the SAME
anatomical point on both sides, or the error is the naming's, not the system's. Examples:
- "head": BlazePose's and COCO's is the midpoint of the ears, the Pose2Sim TRC's (BODY_25B) the
  midpoint of nose and head top, Kinect's the centre of the skull. Where both skeletons mark
  the nose, the nose is compared instead (a point both define alike); otherwise the common head.
- hips: 2D pose models (BlazePose, OpenPose BODY_25/25B, COCO) are trained on clicks at the
  hip's surface landmark, near the greater trochanter; Kinect's and SMPL's hips are joint centres
  inside the pelvis, a few centimetres higher and more medial. Hip joint centres can be
  regressed from pelvic landmarks (Bell et al. 1990; Harrington et al. 2007: from the pelvis
  width and depth between the ASIS and PSIS), but no colour-video skeleton marks those, so a
  hip of one kind is compared with a hip of the other as it is and the per-joint table says so
  (`HIP_KIND`).
"""

from __future__ import annotations

import numpy as np

from clinic_app.geometry.conventions import (
    COMMON_JOINTS,
    JointConvention,
    get_convention,
    to_common,
)

#: What a convention's hip joints mark: "surface" (a 2D annotator's hip landmark) or
#: "centre" (a joint centre inside the pelvis).
HIP_KIND: dict[str, str] = {
    "blazepose33": "surface", "coco17": "surface", "body25": "surface", "body25b": "surface",
    "body25b_openpose": "surface", "kinect_v2": "centre", "azure_kinect32": "centre",
    "smpl24": "centre", "crmh": "centre", "cmu31": "centre", "common": "surface",
}  # fmt: skip


def like_with_like(
    estimate_m: np.ndarray,
    estimate_convention: str | JointConvention,
    reference_m: np.ndarray,
    reference_convention: str | JointConvention,
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """Both skeletons as (F, 15, 3) common joints with the head compared like with like.

    Returns (estimate, reference, names): names are COMMON_JOINTS with "head" replaced by
    "nose" where both conventions mark a nose (module docstring).
    """
    e_conv, r_conv = get_convention(estimate_convention), get_convention(reference_convention)
    est = to_common(np.asarray(estimate_m, np.float64), e_conv)
    ref = to_common(np.asarray(reference_m, np.float64), r_conv)
    names = list(COMMON_JOINTS)
    if e_conv.has("nose") and r_conv.has("nose"):
        head = COMMON_JOINTS.index("head")
        est[..., head, :] = np.asarray(estimate_m, np.float64)[..., e_conv.index("nose"), :]
        ref[..., head, :] = np.asarray(reference_m, np.float64)[..., r_conv.index("nose"), :]
        names[head] = "nose"
    return est, ref, tuple(names)


def hips_alike(estimate_convention: str, reference_convention: str) -> bool:
    """Whether both conventions' hips mark the same kind of point (see HIP_KIND)."""
    a = HIP_KIND.get(get_convention(estimate_convention).name, "surface")
    b = HIP_KIND.get(get_convention(reference_convention).name, "surface")
    return a == b
