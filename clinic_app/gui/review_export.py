"""The review's "Export video…": the shown run (all of it, or from the current moment on a
chosen length) as an H.264 mp4 with skeletons, roles and time drawn, faces pixelated while
"Hide faces" is on, written off the GUI thread with progress and cancel
(services.video_export)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from PySide6.QtCore import QObject, Signal

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.timecode import clock
from clinic_app.gui.errors import show_error
from clinic_app.gui.i18n import core_message, language, percent, tr
from clinic_app.gui.worker import TaskHandle, run_task

if TYPE_CHECKING:
    from clinic_app.gui.review_controller import ReviewController


class VideoExporter(QObject):
    written = Signal(object)  # services.video_export.VideoExport

    def __init__(self, review: ReviewController) -> None:
        super().__init__(review)
        self.review = review
        self.task: TaskHandle | None = None
        review.view.export_button.clicked.connect(self._clicked)

    def _clicked(self) -> None:
        if self.task is not None:
            self.task.cancel()
        else:
            self.export()

    def export(self, path: str | None = None, *, start_s: float | None = None,
               end_s: float | None = None, overwrite: bool = False) -> TaskHandle | None:
        """Start writing the mp4; returns the running task (None when nothing started)."""
        r, v = self.review, self.review.view
        if r.db is None or r.run_id is None or r.recording is None:
            show_error(v, InvalidInput(tr("Open a processed recording first; the video is of "
                                          "it.")))
            return None
        if path is None:
            from pathlib import Path

            from PySide6.QtWidgets import QFileDialog

            path, _f = QFileDialog.getSaveFileName(
                v, tr("Export video"), f"{Path(r.recording.file_path).stem}_skeletons.mp4",
                tr("MP4 video (*.mp4)"))
            if not path:
                return None
            overwrite = True  # the save dialog has asked before replacing a file
        from clinic_app.services.video_export import export_video

        db, run_id, hide, lang = r.db, r.run_id, v.hide_faces_box.isChecked(), language()
        filtered = v.filtered_box.isChecked()

        def work(task: Any) -> Any:
            return export_video(db, run_id, path, start_s=start_s, end_s=end_s,
                                hide_faces=hide, filtered=filtered, overwrite=overwrite, task=task,
                                lang=lang)

        def progress(fraction: float, message: str) -> None:
            said = core_message(message)
            v.notice.setText(tr("Writing the video: {percent} ({message})",
                                percent=percent(fraction), message=said) if said else
                             tr("Writing the video: {percent}", percent=percent(fraction)))

        def finished(result: Any) -> None:
            self._idle()
            faces = tr("faces pixelated") if result.faces_hidden else tr("faces shown")
            v.notice.setText(tr("Video written ({start}\u2013{end}, {faces}) to {path}",
                                start=clock(result.start_s), end=clock(result.end_s),
                                faces=faces, path=result.path))
            self.written.emit(result)

        def failed(exc: BaseException) -> None:
            self._idle()
            v.notice.setText("")
            show_error(v, exc)

        def cancelled() -> None:
            self._idle()
            v.notice.setText(tr("Video export cancelled; no file was written."))

        v.export_button.setText(tr("Cancel export"))
        v.notice.setText(tr("Writing the video\u2026"))
        self.task = run_task(work, on_success=finished, on_failure=failed, on_progress=progress,
                             on_cancelled=cancelled, name="export video")
        return self.task

    def _idle(self) -> None:
        self.task = None
        self.review.view.export_button.setText(tr("Export video\u2026"))
