"""clinic_app.pose: pose backends behind one interface, person tracking, roles, video frames.

base.PoseEstimator is the interface; factory.BackendDescriptor says what each backend is
(convention, body stature, version, model files) and builds it, importing its module only then; models holds the bundled BlazePose files' set-up and checks;
video.FrameSource decodes a recording ahead of the model. Nothing heavy is imported here.
"""
