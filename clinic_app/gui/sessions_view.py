"""The sessions page: a child's sessions, their recordings, and the import preview."""

from __future__ import annotations

from PySide6.QtCore import QDate, Qt, Signal
from PySide6.QtGui import QDragEnterEvent, QDropEvent, QPixmap
from PySide6.QtWidgets import (
    QAbstractItemView,
    QComboBox,
    QDateEdit,
    QDialog,
    QDialogButtonBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPlainTextEdit,
    QPushButton,
    QTableWidget,
    QVBoxLayout,
    QWidget,
)

from clinic_app.gui.i18n import date_format, name_buttons, tr


def _table(headers: list[str]) -> QTableWidget:
    t = QTableWidget(0, len(headers))
    t.setHorizontalHeaderLabels(headers)
    t.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
    t.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
    t.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
    t.horizontalHeader().setStretchLastSection(True)
    return t


class SessionDialog(QDialog):
    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle(tr("New session"))
        self.date = QDateEdit(QDate.currentDate())
        self.date.setCalendarPopup(True)
        self.date.setDisplayFormat(date_format())
        self.therapist = QComboBox()
        self.activity = QLineEdit()
        self.activity.setPlaceholderText(tr("e.g. imitation game with the robot"))
        self.notes = QPlainTextEdit()
        self.notes.setMaximumHeight(60)
        self.error = QLabel()
        self.error.setStyleSheet("color: #b03a2e")
        self.error.setWordWrap(True)
        form = QFormLayout(self)
        form.addRow(tr("Date"), self.date)
        form.addRow(tr("Therapist"), self.therapist)
        form.addRow(tr("Activity"), self.activity)
        form.addRow(tr("Notes"), self.notes)
        form.addRow(self.error)
        self.buttons = name_buttons(QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                                  | QDialogButtonBox.StandardButton.Cancel))
        self.buttons.rejected.connect(self.reject)
        form.addRow(self.buttons)


class ImportPreviewDialog(QDialog):
    """What the file holds, before anything is stored."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle(tr("Import recording"))
        self.thumbnail = QLabel(tr("(no preview)"))
        self.thumbnail.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.thumbnail.setMinimumSize(240, 180)
        self.path = QLabel()
        self.path.setWordWrap(True)
        self.metadata = QLabel()
        self.camera = QComboBox()
        self.camera.setEditable(True)
        self.camera.setToolTip(tr("The camera that filmed it (its focal model and intrinsics are used)"))
        self.error = QLabel()
        self.error.setStyleSheet("color: #b03a2e")
        self.error.setWordWrap(True)
        form = QFormLayout(self)
        form.addRow(self.thumbnail)
        form.addRow(tr("File"), self.path)
        form.addRow(tr("Video"), self.metadata)
        form.addRow(tr("Camera"), self.camera)
        form.addRow(self.error)
        self.buttons = name_buttons(QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                                  | QDialogButtonBox.StandardButton.Cancel))
        self.buttons.button(QDialogButtonBox.StandardButton.Ok).setText(tr("Import"))
        self.buttons.rejected.connect(self.reject)
        form.addRow(self.buttons)

    def set_thumbnail(self, pixmap: QPixmap | None) -> None:
        if pixmap is None or pixmap.isNull():
            self.thumbnail.setText(tr("(no preview)"))
        else:
            self.thumbnail.setPixmap(pixmap)


class SetCameraDialog(QDialog):
    """Choose the camera that filmed a recording; its finished run is placed again."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle(tr("Camera of the recording"))
        self.recording = QLabel()
        self.recording.setWordWrap(True)
        self.camera = QComboBox()
        self.camera.setToolTip(tr("A known camera (add cameras with their calibration in Settings "
                               "or with `clinic-app cameras add`)"))
        self.explanation = QLabel(
            tr("The recording's finished run is placed again with this camera, from the stored "
            "keypoints: the pose model does not run again, and the old run is kept."))
        self.explanation.setWordWrap(True)
        self.error = QLabel()
        self.error.setStyleSheet("color: #b03a2e")
        self.error.setWordWrap(True)
        form = QFormLayout(self)
        form.addRow(tr("Recording"), self.recording)
        form.addRow(tr("Camera"), self.camera)
        form.addRow(self.explanation)
        form.addRow(self.error)
        self.buttons = name_buttons(QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                                  | QDialogButtonBox.StandardButton.Cancel))
        self.buttons.button(QDialogButtonBox.StandardButton.Ok).setText(tr("Set camera"))
        self.buttons.rejected.connect(self.reject)
        form.addRow(self.buttons)


class RecordingsTable(QTableWidget):
    """Recordings of the selected session; video files may be dropped on it to import them."""

    files_dropped = Signal(list)

    def __init__(self) -> None:
        super().__init__(0, 5)
        self.setHorizontalHeaderLabels([tr("File"), tr("Length"), tr("fps"), tr("Size"), tr("Processing")])
        # two clips of one session often differ only at the end of their names
        self.setTextElideMode(Qt.TextElideMode.ElideMiddle)
        self.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.horizontalHeader().setStretchLastSection(True)
        self.setAcceptDrops(True)
        self.setToolTip(tr("Drop video files here to import them into the selected session"))

    def dragEnterEvent(self, event: QDragEnterEvent) -> None:  # noqa: N802
        if event.mimeData().hasUrls():
            event.acceptProposedAction()

    def dragMoveEvent(self, event) -> None:  # noqa: N802
        if event.mimeData().hasUrls():
            event.acceptProposedAction()

    def dropEvent(self, event: QDropEvent) -> None:  # noqa: N802
        paths = [u.toLocalFile() for u in event.mimeData().urls() if u.isLocalFile()]
        if paths:
            event.acceptProposedAction()
            self.files_dropped.emit(paths)


class SessionsView(QWidget):
    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.child = QComboBox()
        self.child.setToolTip(tr("The child whose sessions are shown"))
        self.new_session_button = QPushButton(tr("New session\u2026"))
        self.sessions = _table([tr("Date"), tr("Therapist"), tr("Activity"), tr("Processing")])
        self.recordings = RecordingsTable()
        #: why the selected recording's latest run failed (hidden where it did not)
        self.failure = QLabel()
        self.failure.setStyleSheet("color: #b03a2e")
        self.failure.setWordWrap(True)
        self.failure.hide()
        self.import_button = QPushButton(tr("Import recording\u2026"))
        self.import_button.setToolTip(tr("Add a video of this session (Ctrl+I), or drop files on the list"))
        self.process_button = QPushButton(tr("Process"))
        self.process_button.setToolTip(tr("Reconstruct both people in 3D; runs in the background (Ctrl+P)"))
        self.review_button = QPushButton(tr("Review"))
        self.review_button.setToolTip(tr("Watch the recording with the skeletons drawn over it (Ctrl+R)"))
        self.camera_button = QPushButton(tr("Set camera\u2026"))
        self.camera_button.setToolTip(tr("Attach or replace the camera that filmed the recording; "
                                      "its run is placed again without running the model"))

        top = QHBoxLayout()
        top.addWidget(QLabel(tr("Child")))
        top.addWidget(self.child, 1)
        top.addWidget(self.new_session_button)
        sbox = QGroupBox(tr("Sessions"))
        QVBoxLayout(sbox).addWidget(self.sessions)
        rbox = QGroupBox(tr("Recordings of the selected session"))
        rv = QVBoxLayout(rbox)
        rv.addWidget(self.recordings)
        rv.addWidget(self.failure)
        rb = QHBoxLayout()
        for b in (self.import_button, self.process_button, self.review_button, self.camera_button):
            rb.addWidget(b)
        rb.addStretch(1)
        rv.addLayout(rb)
        layout = QVBoxLayout(self)
        layout.addLayout(top)
        layout.addWidget(sbox, 1)
        layout.addWidget(rbox, 1)
