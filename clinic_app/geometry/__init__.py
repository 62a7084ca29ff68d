"""The paper's math in numpy: placement (eq. 1-2), focal calibration, RANSAC, conventions."""
