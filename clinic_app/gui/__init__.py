"""The PySide6 desktop application; the only package that imports Qt.

Layout: `*_view.py` modules hold widgets and layout only; `*_controller.py` modules hold the
logic and are handed the clinic (services.clinic.Clinic: database, settings, pose backends;
for the calibration wizard also an estimator factory), never the main window. Everything they
do goes through clinic_app.services, never persistence (an import-linter contract). Long work runs on worker threads (`worker.TaskHandle` around the Qt-free
`TaskContext`; `processing_queue.ProcessingQueue` for recordings one after another); video
frames for review are decoded on their own thread (`frame_decoder.FrameDecoder`). Start it
with `clinic-app gui` (clinic_app.gui.app.run_app).
"""
