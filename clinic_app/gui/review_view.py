"""The review page's layout: video with skeletons, timeline, transport controls, 3D views."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QCheckBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSlider,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from clinic_app.gui.skeleton3d_view import Skeleton3DView
from clinic_app.gui.video_view import TimelineView, VideoView


class ReviewView(QWidget):
    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.title = QLabel("Open a processed recording from the Sessions page.")
        self.title.setWordWrap(True)
        self.video = VideoView()
        self.timeline = TimelineView()
        self.prev_button = QPushButton("\u25c0 Frame")
        self.prev_button.setToolTip("Previous frame (Left arrow)")
        self.play_button = QPushButton("Play")
        self.play_button.setToolTip("Play or pause (Space)")
        self.next_button = QPushButton("Frame \u25b6")
        self.next_button.setToolTip("Next frame (Right arrow)")
        self.slider = QSlider(Qt.Orientation.Horizontal)
        self.slider.setToolTip("Drag to move through the recording")
        self.frame_label = QLabel("frame - / -")
        self.frame_label.setMinimumWidth(130)
        self.filtered_box = QCheckBox("Smoothed")
        self.filtered_box.setToolTip("Show the temporally smoothed skeletons instead of the raw ones")

        self.who_button = QPushButton("Who is who\u2026")
        self.who_button.setToolTip("Confirm who each tracked person is: child, therapist, "
                                   "other or not a person")
        self.snapshot_button = QPushButton("Save picture\u2026")
        self.snapshot_button.setToolTip("Save the video frame and both 3D views as a PNG picture")

        controls = QHBoxLayout()
        for w in (self.prev_button, self.play_button, self.next_button):
            controls.addWidget(w)
        controls.addWidget(self.slider, 1)
        controls.addWidget(self.frame_label)

        left = QWidget()
        lv = QVBoxLayout(left)
        lv.setContentsMargins(0, 0, 0, 0)
        lv.addWidget(self.video, 1)
        lv.addWidget(self.timeline)
        lv.addLayout(controls)

        self.view3d = Skeleton3DView("free")
        self.top_view = Skeleton3DView("top")
        right = QWidget()
        rv = QVBoxLayout(right)
        rv.setContentsMargins(0, 0, 0, 0)
        rv.addWidget(QLabel("3D (drag to turn)"))
        rv.addWidget(self.view3d, 1)
        rv.addWidget(QLabel("Seen from above"))
        rv.addWidget(self.top_view, 1)
        extras = QHBoxLayout()
        extras.addWidget(self.filtered_box)
        extras.addStretch(1)
        extras.addWidget(self.who_button)
        extras.addWidget(self.snapshot_button)
        rv.addLayout(extras)

        split = QSplitter()
        split.addWidget(left)
        split.addWidget(right)
        split.setStretchFactor(0, 3)
        split.setStretchFactor(1, 2)

        layout = QVBoxLayout(self)
        layout.addWidget(self.title)
        layout.addWidget(split, 1)
