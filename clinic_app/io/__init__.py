"""Importers and exporters: video probing, Kinect v2 CSV, OptiTrack Motive CSV, TRC, BVH, CSV;
`atomic`, through which every file the application writes is written whole or not at all."""
