"""Review logic: which frame, which skeletons, playback, and role corrections.

The controller is handed the database; series come from the skeleton repository, a role
correction is stored as the manual override of that track (it wins over suit and geometry),
and the run's people are then placed again with the heights of their corrected roles in the
background (services.replacement: a new run derived from the shown one), which the review
switches to when it is ready.
"""

from __future__ import annotations

import logging
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np
from PySide6.QtCore import QObject, QPointF, QTimer, Signal, Slot
from PySide6.QtGui import QImage
from PySide6.QtWidgets import QMenu

from clinic_app.domain.errors import InvalidInput, NotFound, RecordingError
from clinic_app.domain.ids import stored_id
from clinic_app.domain.sessions import SessionRecording
from clinic_app.domain.skeleton import SkeletonSeries, TrackRole
from clinic_app.gui.errors import show_error
from clinic_app.gui.frame_decoder import FrameDecoder
from clinic_app.gui.review_view import ReviewView
from clinic_app.gui.skeleton3d_view import PersonPose3D
from clinic_app.gui.skeleton_style import ROLE_LABELS
from clinic_app.gui.video_view import Overlay2D
from clinic_app.io.atomic import atomic_path

if TYPE_CHECKING:
    from clinic_app.services.clinic import Clinic

log = logging.getLogger(__name__)


class ReviewController(QObject):
    frame_shown = Signal(int)
    role_changed = Signal(int, str)  # track id, role
    placement_updated = Signal(int)  # the run that holds the corrected placement

    def __init__(self, view: ReviewView, clinic: Clinic | None) -> None:
        super().__init__(view)
        self.clinic = clinic
        self.view = view
        self.db = clinic.db if clinic is not None else None
        self.frames: FrameDecoder | None = None
        self.series: list[SkeletonSeries] = []
        self._rows: list[np.ndarray] = []  # per series: frame -> row, -1 where absent
        self.run_id: int | None = None
        self.recording: SessionRecording | None = None
        self.current = 0
        self.frame_count = 0
        self._timer = QTimer(self)
        self._timer.timeout.connect(self._tick)
        v = view
        v.prev_button.clicked.connect(lambda: self.step(-1))
        v.next_button.clicked.connect(lambda: self.step(1))
        v.play_button.clicked.connect(self.toggle_play)
        v.slider.valueChanged.connect(self.show_frame)
        v.timeline.frame_requested.connect(self.show_frame)
        v.video.skeleton_clicked.connect(self._ask_role)
        v.filtered_box.toggled.connect(lambda _on: self.reload())
        v.snapshot_button.clicked.connect(lambda: self.save_picture())
        v.who_button.clicked.connect(lambda: self.confirm_roles())
        self.who_dialog: Any = None

    # --- loading ----------------------------------------------------------------------------
    def open_recording(self, recording: SessionRecording, run_id: int | None = None) -> None:
        """Show the recording's latest finished run (or `run_id`)."""
        from clinic_app.services import runs

        db = self.db
        if db is None:
            raise InvalidInput("Open a clinic database first; recordings are reviewed from it.")
        if run_id is None:
            run = runs.latest_done_run(db, stored_id(recording.id, "recording"))
            if run is None:
                raise NotFound(
                    f"The recording {recording.file_path} has not been processed yet; "
                    "process it on the Processing page first."
                )
            run_id = stored_id(run.id, "run")
        filtered = self.view.filtered_box.isChecked()
        series = runs.load_run_series(db, run_id, filtered=filtered)
        self.show_series(recording, run_id, list(series))

    def reload(self) -> None:
        if self.recording is not None and self.run_id is not None and self.db is not None:
            try:
                self.open_recording(self.recording, self.run_id)
            except Exception as exc:  # noqa: BLE001
                show_error(self.view, exc)

    def show_series(self, recording: SessionRecording, run_id: int | None,
                    series: list[SkeletonSeries]) -> None:
        """Show `series` over the frames of `recording` (also used by tests and the benchmark)."""
        self.stop()
        if self.frames is not None:
            self.frames.close()
        self.frames = FrameDecoder(recording.file_path)
        self.frames.frame_ready.connect(self._on_frame_ready)
        self.recording, self.run_id, self.series = recording, run_id, series
        self.frame_count = max(self.frames.frame_count, recording.frame_count,
                               *(int(s.frames.max()) + 1 for s in series if len(s)), 1)
        self._rows = []
        for s in series:
            rows = np.full(self.frame_count, -1, np.int64)
            rows[s.frames.astype(np.int64)] = np.arange(len(s))
            self._rows.append(rows)
        v = self.view
        v.slider.blockSignals(True)
        v.slider.setRange(0, self.frame_count - 1)
        v.slider.blockSignals(False)
        v.video.set_frame_size(recording.width, recording.height)
        v.video.set_image(None, None)
        v.view3d.reset_view()
        v.top_view.reset_view()
        title = f"{recording.file_path}  \u00b7  run {run_id}  \u00b7  {len(series)} tracked people"
        camera = self._camera_line(run_id)
        v.title.setText(f"{title}\n{camera}" if camera else title)
        self._update_coverage()
        self.show_frame(0)

    def _camera_line(self, run_id: int | None) -> str | None:
        """Where the run's camera model came from, in plain words (services.camera_model)."""
        from clinic_app.domain.errors import ClinicError
        from clinic_app.services import runs
        from clinic_app.services.camera_model import camera_line

        if self.db is None or run_id is None:
            return None
        try:
            return camera_line(runs.get_run(self.db, int(run_id)).parameters)
        except ClinicError:
            return None

    def _update_coverage(self) -> None:
        child = np.zeros(self.frame_count, bool)
        therapist = np.zeros(self.frame_count, bool)
        undecided = np.zeros(self.frame_count, bool)
        for s in self.series:
            frames = s.frames[s.valid].astype(np.int64)
            if s.role == "child":
                child[frames] = True
            elif s.role == "therapist":
                therapist[frames] = True
            else:
                undecided[frames] = True
        self.view.timeline.set_coverage(child, therapist, undecided)

    # --- frames -----------------------------------------------------------------------------
    def people_at(self, frame: int) -> tuple[list[Overlay2D], list[PersonPose3D]]:
        overlays, people = [], []
        for s, rows in zip(self.series, self._rows, strict=True):
            r = rows[frame] if 0 <= frame < len(rows) else -1
            if r < 0 or not s.valid[r]:
                continue
            overlays.append(Overlay2D(s.track_id, s.role, s.convention, s.keypoints_2d[r], s.boxes[r]))
            people.append(PersonPose3D(s.role, s.convention, s.joints_3d[r], s.track_id))
        return overlays, people

    def show_frame(self, frame: int) -> None:
        if self.frames is None:
            return
        frame = int(np.clip(frame, 0, self.frame_count - 1))
        self.current = frame
        overlays, people = self.people_at(frame)
        v = self.view
        v.video.set_overlays(overlays)
        self.frames.request(frame)
        v.view3d.set_people(people)
        v.top_view.set_people(people)
        v.timeline.set_current(frame)
        if v.slider.value() != frame:
            v.slider.blockSignals(True)
            v.slider.setValue(frame)
            v.slider.blockSignals(False)
        v.frame_label.setText(f"frame {frame + 1} / {self.frame_count}")
        self.frame_shown.emit(frame)

    @Slot(int, QImage)
    def _on_frame_ready(self, index: int, image: QImage) -> None:
        """The decoder's picture (queued from its thread); the newest position catches up."""
        if self.frames is None or self.sender() is not self.frames:
            return
        if not self.is_playing():
            self.view.video.set_image(image, index)  # scrubbing: the newest picture so far
        elif index == self.current:
            self.view.video.set_image(image, index)
            if index + 1 < self.frame_count:
                self.frames.request(index + 1)  # decode the next one while this one shows

    def step(self, delta: int) -> None:
        self.stop()
        self.show_frame(self.current + delta)

    # --- playback ---------------------------------------------------------------------------
    def toggle_play(self) -> None:
        if self._timer.isActive():
            self.stop()
        else:
            self.play()

    def play(self) -> None:
        if self.frames is None:
            return
        if self.current >= self.frame_count - 1:
            self.show_frame(0)
        self._timer.start(max(1, int(1000 / (self.frames.fps or 30.0))))
        self.view.play_button.setText("Pause")

    def stop(self) -> None:
        self._timer.stop()
        self.view.play_button.setText("Play")

    def is_playing(self) -> bool:
        return self._timer.isActive()

    def _tick(self) -> None:
        if self.current >= self.frame_count - 1:
            self.stop()
            return
        if self.view.video.image_index != self.current:
            return  # the picture has not caught up: wait, so skeletons and picture agree
        self.show_frame(self.current + 1)

    # --- role correction --------------------------------------------------------------------
    def _ask_role(self, track_id: int, global_pos: QPointF) -> None:
        menu = QMenu(self.view)
        menu.setToolTip("Store who this person is for the whole track")
        for role in (TrackRole.CHILD, TrackRole.THERAPIST):
            act = menu.addAction(f"This is the {ROLE_LABELS[role].lower()}")
            act.triggered.connect(lambda _c=False, r=role: self.set_role(track_id, r))
        menu.popup(global_pos.toPoint())

    def set_role(self, track_id: int, role: str) -> None:
        """Store `role` as the manual override of the track and redraw."""
        try:
            if self.db is not None and self.run_id is not None:
                from clinic_app.services import runs

                runs.set_manual_role(self.db, self.run_id, track_id, role)
        except Exception as exc:  # noqa: BLE001
            show_error(self.view, exc)
            return
        self.series = [replace(s, role=TrackRole.parse(role), role_cue="manual") if s.track_id == track_id else s
                       for s in self.series]
        self._update_coverage()
        self.show_frame(self.current)
        self.role_changed.emit(track_id, role)
        self._replace_in_background()

    def _replace_in_background(self) -> None:
        """Place the run's people again with their corrected roles' heights (off the GUI
        thread); the review then shows the new run."""
        if self.db is None or self.run_id is None:
            return
        from clinic_app.gui.worker import run_task
        from clinic_app.services.replacement import replace_with_roles

        db, run_id = self.db, self.run_id

        def done(run: Any) -> None:
            if self.run_id != run_id:  # the user moved on to another recording meanwhile
                return
            self.run_id = int(run.id)
            self.reload()
            self.placement_updated.emit(int(run.id))

        self._replace_task = run_task(lambda task: replace_with_roles(db, run_id, task=task),
                                      on_success=done,
                                      on_failure=lambda exc: show_error(self.view, exc),
                                      name="re-place after role correction")

    def confirm_roles(self) -> Any:
        """Open the who-is-who step for the shown run; the review switches to the run that
        holds the confirmed roles' placement once it is stored. Returns the dialog's
        controller (tests drive it), None without a run."""
        if self.db is None or self.run_id is None:
            return None
        from clinic_app.gui.who_controller import WhoIsWhoController
        from clinic_app.gui.who_view import WhoIsWhoView

        try:
            view = WhoIsWhoView(self.view)
            controller = WhoIsWhoController(view, self.db, self.run_id)
        except Exception as exc:  # noqa: BLE001
            show_error(self.view, exc)
            return None

        def done(run_id: int) -> None:
            self.run_id = run_id
            self.reload()
            self.placement_updated.emit(run_id)

        controller.confirmed.connect(done)
        self.who_dialog = controller
        view.open()
        return controller

    def save_picture(self, path: str | None = None) -> str | None:
        """The review page as it is now (frame, skeletons, both 3D views) as a PNG file."""
        if path is None:
            from PySide6.QtWidgets import QFileDialog

            path, _f = QFileDialog.getSaveFileName(self.view, "Save picture",
                                                   f"frame_{self.current + 1}.png", "PNG (*.png)")
            if not path:
                return None
        try:
            with atomic_path(path) as tmp:  # whole or not at all, like every file we write
                if not self.view.grab().save(str(tmp), "PNG"):
                    raise OSError("Qt could not write the PNG")
        except OSError:
            show_error(self.view, RecordingError(f"The picture could not be written to {path}; "
                                                 "choose a folder you can write to."))
            return None
        return path

    def close(self) -> None:
        self.stop()
        if self.frames is not None:
            self.frames.close()
            self.frames = None
