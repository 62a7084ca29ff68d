"""The paper's math in numpy: placement (eq. 1-2), focal calibration, RANSAC, conventions.

placement     eq. 1-2, their inverse, the crmh / crmh-p / metric-height placers (make_placer)
projection    pinhole projection, least-squares root translation (metric-height)
focal_fit     RANSAC for f = slope * height + intercept with the weighted loss (eq. 3-4)
conventions   named joint sets, bones, mirroring, the common set and mappings (to_common)
joint_sets    the joint names and bone lists the conventions are built from (data)
stature       stature from bone lengths (posture-free), per-convention ratio fitting
tilt          linear y correction for the camera's pitch (the paper's alignment step)
floor         floor plane from feet; which recorded height belongs to which person
weak_perspective  the (s, x, y) camera fitted from 3D joints and 2D keypoints

No database, no Qt, no torch here (an import-linter contract says so).
"""
