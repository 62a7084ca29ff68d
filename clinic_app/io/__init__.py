"""Importers and exporters: video probing, Kinect v2 CSV, OptiTrack Motive CSV, TRC, BVH, CSV."""
