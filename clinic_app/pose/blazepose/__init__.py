"""The bundled multi-person BlazePose backend (pose detector + full landmark model, Apache-2.0).

Modules follow the model's own stages: anchors and detector (SSD decoding, weighted NMS),
roi (detections and landmarks to rotated square regions), tiling (full frame + overlapping
windows so that small, far people reach the 224 px detector), landmarks (rotated crop, landmark
model, back to the image) and backend (following regions between frames, the re-detect schedule).
Constants come from mediapipe 0.10.14's pose graphs; the code is ours.
"""
