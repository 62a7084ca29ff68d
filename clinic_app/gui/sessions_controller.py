"""Sessions page logic: a child's sessions, creating one, importing recordings with a preview.

Import reads the file's metadata and a thumbnail first (clinic_app.io.video.probe_video) and
stores nothing until the therapist confirms; the records service recognises a duplicate file
by its sha256 and refuses it with a sentence.
"""

from __future__ import annotations

import datetime as dt
import logging
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QPixmap
from PySide6.QtWidgets import QFileDialog, QTableWidgetItem

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.ids import stored_id
from clinic_app.domain.sessions import SessionRecording, TherapySession
from clinic_app.gui.errors import accept_when_done, show_error
from clinic_app.gui.i18n import N_, date_text, known, number, tr
from clinic_app.gui.sessions_view import (
    ImportPreviewDialog,
    SessionDialog,
    SessionsView,
    SetCameraDialog,
)
from clinic_app.gui.worker import TaskHandle, run_task

if TYPE_CHECKING:
    from clinic_app.services.clinic import Clinic

log = logging.getLogger(__name__)

VIDEO_FILTER = N_("Videos (*.mp4 *.avi *.mov *.mkv *.m4v);;All files (*)")


NO_SESSION = N_("Select or create a session first; a recording belongs to a session.")


def clock_text(seconds: float) -> str:
    """'1:05' (minutes:seconds) for a recording's length."""
    m, sec = divmod(int(round(max(0.0, seconds))), 60)
    return f"{m}:{sec:02d}"


def _session_state(names: list[Any]) -> str:
    """'no recording', 'not processed yet' or '2 of 3 processed'."""
    if not names:
        return tr("no recording")
    done = sum(n.latest_status == "done" for n in names)
    return tr("not processed yet") if done == 0 else tr("{done} of {total} processed", done=done,
                                                        total=len(names))


class SessionsController(QObject):
    page_read = Signal()  # a background read was shown
    process_requested = Signal(int)  # recording id
    review_requested = Signal(object)  # SessionRecording
    recording_imported = Signal(object)  # SessionRecording

    def __init__(self, view: SessionsView, clinic: Clinic, default_camera: Any = None) -> None:
        super().__init__(view)
        self.view, self.clinic, self.db = view, clinic, clinic.db
        #: () -> the camera name from Settings, preselected when importing
        self._default_camera = default_camera or (lambda: "")
        self._sessions: list[TherapySession] = []
        self._recordings: list[SessionRecording] = []
        self.dialog: SessionDialog | ImportPreviewDialog | SetCameraDialog | None = None
        self._patient_codes: dict[int, str] = {}
        self._page_recordings: list[SessionRecording] = []
        self._page_names: dict[int, Any] = {}
        self._reads = 0
        self._read_task: TaskHandle | None = None
        v = view
        v.child.currentIndexChanged.connect(lambda _i: self.load_sessions())
        v.sessions.itemSelectionChanged.connect(self.load_recordings)
        v.new_session_button.clicked.connect(self.open_new_session_dialog)
        v.import_button.clicked.connect(self.choose_file_to_import)
        v.recordings.files_dropped.connect(lambda paths: [self.open_import_preview(p) for p in paths[:1]])
        v.process_button.clicked.connect(self._process_selected)
        v.review_button.clicked.connect(self._review_selected)
        v.camera_button.clicked.connect(self.open_set_camera_dialog)
        v.recordings.doubleClicked.connect(lambda _i: self._review_selected())
        v.recordings.itemSelectionChanged.connect(self._show_failure)

    # --- children and sessions --------------------------------------------------------------
    def refresh(self) -> None:
        """Read the page again now (after the user's own change: it must show at once)."""
        try:
            page = self._read(self.child_code())
        except Exception as exc:  # noqa: BLE001
            show_error(self.view, exc)
            return
        self._show(page)

    def refresh_in_background(self) -> TaskHandle:
        """Read the page on a worker thread and show it when read (a page shown again, a job
        finished): the window never waits for the database. A newer read wins."""
        code = self.child_code()
        self._reads += 1
        ticket = self._reads

        def show(page: Any) -> None:
            if ticket == self._reads and code == self.child_code():
                self._show(page)
                self.page_read.emit()

        self._read_task = run_task(lambda _task: self._read(code), on_success=show,
                                   on_failure=lambda exc: show_error(self.view, exc),
                                   name="read the sessions page")
        return self._read_task

    def _read(self, code: str | None) -> Any:
        from clinic_app.services import overview

        return overview.sessions_page(self.db, code)

    def _show(self, page: Any) -> None:
        """Fill the child list, the sessions and the selected session's recordings from one
        read (keeping the child and the session selected)."""
        from clinic_app.domain.patients import Role

        v = self.view
        keep = v.child.currentData()
        self._patient_codes = {p.id: p.code for p in page.patients if p.id is not None}
        self._page_recordings = list(page.recordings)
        self._page_names = dict(page.names)
        v.child.blockSignals(True)
        v.child.clear()
        for p in page.patients:
            if p.role == Role.CHILD:
                v.child.addItem(p.code, p.code)
        idx = v.child.findData(keep)
        v.child.setCurrentIndex(idx if idx >= 0 else (0 if v.child.count() else -1))
        v.child.blockSignals(False)
        if v.child.currentData() != page.child_code:  # the child changed: read its sessions
            self.load_sessions()
            return
        self._fill_sessions(list(page.sessions))

    def select_child(self, code: str) -> None:
        idx = self.view.child.findData(code)
        if idx < 0:
            self.refresh()
            idx = self.view.child.findData(code)
        self.view.child.setCurrentIndex(idx)
        self.load_sessions()

    def child_code(self) -> str | None:
        return self.view.child.currentData()

    def load_sessions(self) -> None:
        """The child's sessions, each with how many of its recordings are processed, read now
        (all recordings' states in one query, not one per row)."""
        try:
            page = self._read(self.child_code())
        except Exception as exc:  # noqa: BLE001
            show_error(self.view, exc)
            return
        self._page_recordings = list(page.recordings)
        self._page_names = dict(page.names)
        self._fill_sessions(list(page.sessions))

    def _fill_sessions(self, sessions: list[TherapySession]) -> None:
        v = self.view
        selected = self.selected_session()
        keep = selected.id if selected else None
        self._sessions = sessions
        names = self._page_names
        v.sessions.blockSignals(True)
        v.sessions.setRowCount(len(self._sessions))
        for row, s in enumerate(self._sessions):
            recs = [n for n in names.values() if n.session_id == s.id]
            state = _session_state(recs)
            therapist = self._patient_codes.get(s.therapist_id, "") if s.therapist_id is not None else ""
            cells = (date_text(s.session_date), therapist, s.activity, state)
            for col, text in enumerate(cells):
                v.sessions.setItem(row, col, QTableWidgetItem(text))
            if s.id == keep:
                v.sessions.selectRow(row)
        v.sessions.blockSignals(False)
        if self._sessions and v.sessions.currentRow() < 0:
            v.sessions.selectRow(0)
        self._fill_recordings()

    def recording_state(self, recording_id: int) -> str:
        """The latest run's state in words ('not processed yet', 'processed', ...)."""
        from clinic_app.gui.words import state_text
        from clinic_app.services import overview

        name = overview.recording_name(self.db, recording_id)
        return state_text(name.latest_status if name else None)

    def selected_session(self) -> TherapySession | None:
        row = self.view.sessions.currentRow()
        return self._sessions[row] if 0 <= row < len(self._sessions) else None

    def sessions(self) -> list[TherapySession]:
        return list(self._sessions)

    def create_session(self, therapist_code: str | None, session_date: dt.date,
                       activity: str = "", notes: str = "") -> TherapySession:
        from clinic_app.services import records

        code = self.child_code()
        if not code:
            raise InvalidInput(tr("Choose a child first; sessions belong to a child."))
        session = records.create_session(self.db, code, therapist_code, session_date,
                                         activity=activity, notes=notes)
        self.load_sessions()
        for row, s in enumerate(self._sessions):
            if s.id == session.id:
                self.view.sessions.selectRow(row)
        return session

    def open_new_session_dialog(self) -> SessionDialog:
        from clinic_app.domain.patients import Role
        from clinic_app.services import records

        d = SessionDialog(self.view)
        d.therapist.addItem(tr("(none)"), None)
        for p in records.list_patients(self.db, role=Role.THERAPIST):
            d.therapist.addItem(p.code, p.code)
        d.buttons.accepted.connect(lambda: self._accept_session(d))
        self.dialog = d
        d.open()
        return d

    def _accept_session(self, d: SessionDialog) -> None:
        accept_when_done(d, lambda: self.create_session(
            d.therapist.currentData(), cast(dt.date, d.date.date().toPython()),
            d.activity.text().strip(), d.notes.toPlainText()))

    # --- recordings -------------------------------------------------------------------------
    def load_recordings(self) -> None:
        """The selected session's recordings, from the page's last read."""
        self._fill_recordings()

    def _fill_recordings(self) -> None:
        """File, length, size and state in words; the ids and the full path in the tooltip."""
        from clinic_app.gui.words import failure_text, recording_details, state_text

        v = self.view
        s = self.selected_session()
        keep = self.selected_recording()
        self._recordings = [r for r in self._page_recordings if s is not None and r.session_id == s.id]
        names = self._page_names
        v.recordings.setRowCount(len(self._recordings))
        for row, r in enumerate(self._recordings):
            name = names.get(stored_id(r.id, "recording"))
            cells = (Path(r.file_path).name, clock_text(r.duration_s), number(r.fps, 1),
                     f"{r.width}\u00d7{r.height}", state_text(name.latest_status) if name else "")
            tip = r.file_path + (f"\n{recording_details(name)}" if name else "")
            if failure_text(name):
                tip += "\n" + failure_text(name)
            for col, text in enumerate(cells):
                item = QTableWidgetItem(text)
                item.setToolTip(tip)
                v.recordings.setItem(row, col, item)
        v.recordings.resizeColumnToContents(0)
        if self._recordings:
            ids = [r.id for r in self._recordings]
            v.recordings.selectRow(ids.index(keep.id) if keep is not None and keep.id in ids else 0)
        self._show_failure()

    def recordings(self) -> list[SessionRecording]:
        return list(self._recordings)

    def _show_failure(self) -> None:
        """Why the selected recording's latest run failed, under the table (hidden otherwise)."""
        from clinic_app.gui.words import failure_text

        r = self.selected_recording()
        text = failure_text(self._page_names.get(stored_id(r.id, "recording"))) if r else ""
        self.view.failure.setText(text)
        self.view.failure.setVisible(bool(text))

    def selected_recording(self) -> SessionRecording | None:
        row = self.view.recordings.currentRow()
        return self._recordings[row] if 0 <= row < len(self._recordings) else None

    def choose_file_to_import(self) -> None:
        path, _f = QFileDialog.getOpenFileName(self.view, tr("Import recording"), "", tr(VIDEO_FILTER))
        if path:
            self.open_import_preview(path)

    def open_import_preview(self, path: str) -> ImportPreviewDialog | None:
        """Probe the file and show its metadata and first frame; nothing is stored yet."""
        from clinic_app.gui.video_frames import thumbnail
        from clinic_app.io.video import probe_video

        if self.selected_session() is None:
            show_error(self.view, InvalidInput(tr(NO_SESSION)))
            return None
        try:
            info = probe_video(path)
        except Exception as exc:  # noqa: BLE001
            show_error(self.view, exc)
            return None
        d = ImportPreviewDialog(self.view)
        d.path.setText(str(path))
        d.metadata.setText(tr("{width}\u00d7{height} px, {fps} fps, {frames} frames ({seconds} s)",
                              width=info.width, height=info.height, fps=number(info.fps, 2),
                              frames=info.frame_count, seconds=number(info.duration_s, 1)))
        image = thumbnail(path)
        d.set_thumbnail(QPixmap.fromImage(image) if image is not None else None)
        d.camera.addItem("", None)
        try:
            from clinic_app.services import records

            for cam in records.list_cameras(self.db):
                d.camera.addItem(cam.name, cam.name)
        except Exception:  # noqa: BLE001 - no cameras yet is fine
            log.debug("cameras not listed", exc_info=True)
        d.camera.setCurrentText(self._default_camera() or "")
        d.buttons.accepted.connect(lambda: self._accept_import(d, path))
        self.dialog = d
        d.open()
        return d

    def _accept_import(self, d: ImportPreviewDialog, path: str) -> None:
        accept_when_done(
            d, lambda: self.import_recording(path, d.camera.currentText().strip() or None))

    def import_recording(self, path: str, camera_name: str | None = None) -> SessionRecording:
        from clinic_app.services import records

        s = self.selected_session()
        if s is None:
            raise InvalidInput(tr(NO_SESSION))
        rec = records.import_recording(self.db, stored_id(s.id, "session"), path,
                                       camera_name=camera_name)
        self.load_sessions()
        self.recording_imported.emit(rec)
        return rec

    def open_set_camera_dialog(self) -> SetCameraDialog | None:
        """Choose a known camera for the selected recording (names typed nowhere: only known
        cameras are offered)."""
        from clinic_app.services import records

        rec = self.selected_recording()
        if rec is None:
            show_error(self.view, InvalidInput(tr("Select a recording to set its camera.")))
            return None
        cameras = records.list_cameras(self.db)
        if not cameras:
            show_error(self.view, InvalidInput(tr(
                "No camera is known yet; add one in Settings or with `clinic-app cameras add`.")))
            return None
        d = SetCameraDialog(self.view)
        d.recording.setText(f"{rec.file_path} ({rec.width}\u00d7{rec.height} px)")
        for cam in cameras:
            how = known(cam.calibration_source) if cam.calibration_source else tr("not calibrated")
            d.camera.addItem(f"{cam.name} ({how})", cam.name)
            if cam.id == rec.camera_id:
                d.camera.setCurrentIndex(d.camera.count() - 1)
        d.buttons.accepted.connect(
            lambda: accept_when_done(
                d, lambda: self.set_camera(stored_id(rec.id, "recording"), d.camera.currentData())))
        self.dialog = d
        d.open()
        return d

    def set_camera(self, recording_id: int, camera_name: str) -> list:
        """Attach the camera and place the recording's finished run again; the new runs."""
        from clinic_app.services.camera_calibration import set_recording_camera

        _rec, _note, runs = set_recording_camera(self.db, int(recording_id), camera_name)
        self.load_sessions()
        return runs

    def _process_selected(self) -> None:
        rec = self.selected_recording()
        if rec is None:
            show_error(self.view, InvalidInput(tr("Select a recording to process.")))
            return
        self.process_requested.emit(rec.id)

    def _review_selected(self) -> None:
        rec = self.selected_recording()
        if rec is None:
            show_error(self.view, InvalidInput(tr("Select a recording to review.")))
            return
        self.review_requested.emit(rec)
