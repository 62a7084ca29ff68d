"""The bundled multi-person BlazePose backend (pose detector + full landmark model, Apache-2.0).

Modules follow the model's own stages: anchors and detector (SSD decoding, weighted NMS),
roi (detections and landmarks to rotated square regions), tiling (full frame + overlapping
windows so that small, far people reach the 224 px detector), landmarks (rotated crop, landmark
model, back to the image) and backend (following regions between frames, the re-detect schedule).
Constants come from mediapipe 0.10.14's pose graphs; the code is ours.
"""

#: The stature (metres, geometry.stature with blazepose33's ratio) of BlazePose's world-landmark
#: body: the model's own scale, before any rescaling, about the same for everyone. Measured on
#: pose2sim/single_cam01.mp4 at 640 px long side: the man 1.66 m (median bone chain 1.420 m),
#: the bystander woman in the background 1.66 m too (chain 1.416 m) although she is visibly
#: shorter, so the body is an adult's whatever the person. CRMH-p's focal model derived from
#: camera intrinsics divides by it (geometry.focal_fit.focal_model_from_intrinsics);
#: tests/services/test_focal.py measures it again.
BODY_STATURE_M = 1.66
