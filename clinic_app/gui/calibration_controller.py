"""Calibration wizard logic: find people in a frame, collect (height, f) samples, fit, save.

The estimator runs on a worker thread (loading the model takes a moment); the math is the
calibration service's and the geometry core's.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from PySide6.QtCore import QObject, Signal
from PySide6.QtWidgets import QFileDialog, QTableWidgetItem

from clinic_app.domain.errors import ClinicError, InvalidInput
from clinic_app.domain.focal import FocalModel
from clinic_app.domain.skeleton import PersonFrame
from clinic_app.gui.calibration_view import CalibrationView
from clinic_app.gui.errors import show_error
from clinic_app.gui.i18n import error_text, number, tr
from clinic_app.gui.video_frames import VideoFrames
from clinic_app.gui.video_view import Overlay2D
from clinic_app.gui.worker import TaskHandle, run_task
from clinic_app.services import calibration as cal

if TYPE_CHECKING:
    from clinic_app.services.clinic import Clinic

log = logging.getLogger(__name__)


def _face(person: PersonFrame) -> np.ndarray | None:
    from clinic_app.services.who_is_who import face_region

    box = face_region(person.keypoints_2d, person.confidences, person.convention)
    return None if box is None else np.asarray(box, float)


class CalibrationController(QObject):
    people_found = Signal(int)  # how many
    fitted = Signal(object)  # FocalFit
    saved = Signal(object)  # FocalModel

    def __init__(self, view: CalibrationView, clinic: Clinic,
                 estimator_factory: Any | None = None) -> None:
        super().__init__(view)
        self.view, self.clinic, self.db = view, clinic, clinic.db
        self._estimator_factory = estimator_factory
        self._estimator: Any | None = None
        self.samples: list[cal.FocalSample] = []
        self.people: list[PersonFrame] = []
        self.fit: Any | None = None
        self.video_path: str | None = None
        self.recording_id: int | None = None
        self.frame_index = 0
        self.intrinsics: cal.IntrinsicsResult | None = None
        self._detect: TaskHandle | None = None
        v = view
        v.detect_button.clicked.connect(lambda: self.detect(self._chosen_path(), v.frame.value()))
        v.browse_video.clicked.connect(self._browse_video)
        v.add_sample_button.clicked.connect(self._add_from_form)
        v.remove_sample_button.clicked.connect(self._remove_selected)
        v.patient.currentIndexChanged.connect(self._fill_height)
        v.fit_button.clicked.connect(lambda: self.run_fit())
        v.save_button.clicked.connect(lambda: self.save(v.model_name.text(), v.camera.currentText()))
        v.add_images_button.clicked.connect(self._browse_images)
        v.calibrate_button.clicked.connect(lambda: self.calibrate_from_images(
            [v.board_images.item(i).text() for i in range(v.board_images.count())]))
        v.save_intrinsics_button.clicked.connect(lambda: self.save_intrinsics())

    # --- lists ------------------------------------------------------------------------------
    def refresh(self) -> None:
        from clinic_app.services import records

        v = self.view
        try:
            recs = records.list_recordings(self.db)
            people = records.list_patients(self.db)
            cams = records.list_cameras(self.db)
        except Exception as exc:  # noqa: BLE001
            show_error(v, exc)
            return
        v.recording.clear()
        for r in recs:
            v.recording.addItem(tr("{file} (session {session})", file=Path(r.file_path).name,
                                   session=r.session_id), (r.id, r.file_path))
        v.patient.blockSignals(True)
        v.patient.clear()
        v.patient.addItem(tr("(type the height)"), None)
        for p in people:
            v.patient.addItem(p.code, p.code)
        v.patient.blockSignals(False)
        v.camera.clear()
        v.camera.addItem("")
        for c in cams:
            v.camera.addItem(c.name)

    def _chosen_path(self) -> str | None:
        data = self.view.recording.currentData()
        if data is None:
            return self.video_path
        self.recording_id = int(data[0])
        return data[1]

    def _browse_video(self) -> None:
        path, _f = QFileDialog.getOpenFileName(self.view, tr("A video with people at known distances"), "",
                                               tr("Videos (*.mp4 *.avi *.mov *.mkv);;All files (*)"))
        if path:
            self.view.recording.addItem(Path(path).name, (-1, path))
            self.view.recording.setCurrentIndex(self.view.recording.count() - 1)

    def _fill_height(self) -> None:
        from clinic_app.services import records

        code = self.view.patient.currentData()
        if not code:
            return
        try:
            heights = records.list_heights(self.db, code)
        except Exception:  # noqa: BLE001
            return
        if heights:
            self.view.height_m.setValue(max(heights, key=lambda h: h.measured_on).height_m)

    # --- detection --------------------------------------------------------------------------
    def detect(self, video_path: str | None, frame_index: int) -> TaskHandle | None:
        """Find the people in one frame on a worker thread; `people_found` when done."""
        if not video_path:
            show_error(self.view, InvalidInput(tr("Choose a recording first.")))
            return None
        self.video_path, self.frame_index = video_path, int(frame_index)
        self.view.sample_status.setText(tr("Finding people\u2026"))
        self.view.detect_button.setEnabled(False)

        def work(task):
            if self._estimator is None:
                factory = self._estimator_factory or self.clinic.estimator
                self._estimator = factory()
            return cal.detect_people(video_path, frame_index, self._estimator)

        self._detect = run_task(work, on_success=self._on_people, on_failure=self._on_detect_failed,
                                name="calibration-detect")
        return self._detect

    def _on_people(self, result: tuple[np.ndarray, list[PersonFrame]]) -> None:
        _frame, people = result
        self.view.detect_button.setEnabled(True)
        self.people = people
        v = self.view
        v.person.clear()
        for i, p in enumerate(people):
            x0, y0, x1, y1 = (float(a) for a in p.box_xyxy)
            v.person.addItem(tr("person {n}: box {width}\u00d7{height} px", n=i + 1,
                                width=f"{x1 - x0:.0f}", height=f"{y1 - y0:.0f}"), i)
        image = None
        if self.video_path is not None:
            try:
                frames = VideoFrames(self.video_path)
                image = frames.frame(self.frame_index)
                frames.close()
            except ClinicError:
                image = None
        # numbered as in the list ("person 1" is the first), faces pixelated as in the review
        v.picture.set_frame(image, [Overlay2D(i + 1, "unknown", p.convention, p.keypoints_2d,
                                              np.asarray(p.box_xyxy), _face(p))
                                    for i, p in enumerate(people)])
        v.sample_status.setText(tr("{n} people found in frame {frame}.", n=len(people),
                                   frame=self.frame_index) if people
                                else tr("No one was found in this frame; try another frame."))
        self.people_found.emit(len(people))

    def _on_detect_failed(self, exc: BaseException) -> None:
        self.view.detect_button.setEnabled(True)
        self.view.sample_status.setText("")
        show_error(self.view, exc)

    # --- samples ----------------------------------------------------------------------------
    def add_sample(self, person_index: int, height_m: float, depth_m: float, label: str = "") -> cal.FocalSample:
        if not 0 <= person_index < len(self.people):
            raise InvalidInput(tr("Find the people in a frame first, then choose one of them."))
        sample = cal.sample_from_person(self.people[person_index], height_m, depth_m, label=label,
                                        frame_index=self.frame_index, recording_id=self.recording_id)
        self.add_samples([sample])
        return sample

    def add_samples(self, samples: list[cal.FocalSample]) -> None:
        self.samples.extend(samples)
        self._show_samples()

    def _add_from_form(self) -> None:
        v = self.view
        label = v.patient.currentData() or f"{number(v.height_m.value(), 2)} m"
        try:
            s = self.add_sample(v.person.currentIndex(), v.height_m.value(), v.depth_m.value(), label)
        except ClinicError as exc:
            v.sample_status.setText(error_text(exc))
            return
        v.sample_status.setText(tr("Sample added: f = {focal} px for {height} m at {depth} m.",
                                   focal=number(s.focal_px, 1), height=number(s.height_m, 2),
                                   depth=number(s.depth_m, 2)))

    def _remove_selected(self) -> None:
        row = self.view.samples.currentRow()
        if 0 <= row < len(self.samples):
            del self.samples[row]
            self._show_samples()

    def _show_samples(self) -> None:
        t = self.view.samples
        t.setRowCount(len(self.samples))
        for row, s in enumerate(self.samples):
            for col, text in enumerate((s.label, number(s.height_m, 3), number(s.depth_m, 2),
                                        number(s.focal_px, 1), str(s.frame_index))):
                t.setItem(row, col, QTableWidgetItem(text))

    # --- fit and save -----------------------------------------------------------------------
    def run_fit(self) -> Any | None:
        v = self.view
        try:
            fit = cal.fit_samples(self.samples, loss=v.loss.currentData())
        except ClinicError as exc:
            v.fit_result.setText(error_text(exc))
            v.save_button.setEnabled(False)
            return None
        self.fit = fit
        v.fit_result.setText(tr(
            "f(height) = {slope} \u00d7 height + {intercept} px   \u00b7   R\u00b2 = {r2}   \u00b7   "
            "{inliers} of {samples} samples are inliers   (paper: {paper_slope} \u00d7 height + "
            "{paper_intercept}, R\u00b2 {paper_r2})", slope=number(fit.slope, 2),
            intercept=number(fit.intercept, 2), r2=number(fit.r2, 4), inliers=fit.n_inliers,
            samples=fit.n_samples, paper_slope=number(164.47, 2),
            paper_intercept=number(135.23, 2), paper_r2=number(0.9959, 4)))
        v.residuals.set_data(np.array([s.height_m for s in self.samples]), fit.residuals, fit.inliers)
        v.save_button.setEnabled(True)
        self.fitted.emit(fit)
        return fit

    def save(self, name: str, camera_name: str | None = None) -> FocalModel | None:
        from clinic_app.services import records

        if self.fit is None:
            show_error(self.view, InvalidInput(tr("Fit the focal model before saving it.")))
            return None
        try:
            camera_id = None
            if camera_name and camera_name.strip():
                camera_id = records.get_camera(self.db, camera_name.strip()).id
            model = cal.save_fit(self.db, self.fit, name, camera_id=camera_id, activate=True)
        except Exception as exc:  # noqa: BLE001
            show_error(self.view, exc)
            return None
        self.view.fit_result.setText(self.view.fit_result.text()
                                     + tr("\nSaved as \u201c{name}\u201d and active.",
                                          name=model.name))
        self.saved.emit(model)
        return model

    # --- intrinsics -------------------------------------------------------------------------
    def _browse_images(self) -> None:
        paths, _f = QFileDialog.getOpenFileNames(self.view, tr("Checkerboard photos"), "",
                                                 tr("Images (*.png *.jpg *.jpeg *.bmp *.tif)"))
        for p in paths:
            self.view.board_images.addItem(p)

    def calibrate_from_images(self, images: list[Any]) -> cal.IntrinsicsResult | None:
        v = self.view
        try:
            res = cal.checkerboard_intrinsics(images, (v.board_cols.value(), v.board_rows.value()),
                                              v.square_mm.value() / 1000.0)
        except ClinicError as exc:
            v.intrinsics_status.setText(error_text(exc))
            return None
        self.intrinsics = res
        k = res.intrinsics
        for sb, val in ((v.fx, k.fx), (v.fy, k.fy), (v.cx, k.cx), (v.cy, k.cy)):
            sb.setValue(val)
        v.img_w.setValue(k.width)
        v.img_h.setValue(k.height)
        v.intrinsics_status.setText(tr("Calibrated from {n} photos; reprojection error {rms} px.",
                                       n=res.images_used, rms=number(res.rms_px, 2)))
        return res

    def save_intrinsics(self) -> Any | None:
        from clinic_app.services import records

        v = self.view
        try:
            k = cal.intrinsics_by_hand(v.fx.value(), v.fy.value(), v.cx.value(), v.cy.value(),
                                       v.img_w.value(), v.img_h.value())
            dist = self.intrinsics.distortion if self.intrinsics else None
            cam = records.add_camera(self.db, v.cam_name.text(), width=k.width, height=k.height,
                                     intrinsics=k, distortion=dist)
        except ClinicError as exc:
            v.intrinsics_status.setText(error_text(exc))
            return None
        except Exception as exc:  # noqa: BLE001
            show_error(v, exc)
            return None
        v.intrinsics_status.setText(tr("Camera \u201c{name}\u201d saved with its intrinsics.",
                                       name=cam.name))
        return cam

    def close(self) -> None:
        if self._estimator is not None:
            try:
                self._estimator.close()
            except Exception:  # noqa: BLE001
                log.debug("estimator close failed", exc_info=True)
            self._estimator = None
