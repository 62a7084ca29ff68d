"""Settings dialog logic: show the stored settings, validate, save (services.settings)."""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING

from PySide6.QtCore import QObject, QPointF, Signal
from PySide6.QtGui import QColor
from PySide6.QtWidgets import QFileDialog

from clinic_app.domain.errors import ClinicError, RecordingError
from clinic_app.domain.processing import PlacementMethod
from clinic_app.gui.errors import show_error
from clinic_app.gui.i18n import N_, core_message, error_text, known, tr
from clinic_app.gui.settings_view import SettingsView, SuitPickerDialog
from clinic_app.services import settings as st

if TYPE_CHECKING:
    from clinic_app.services.clinic import Clinic

log = logging.getLogger(__name__)


#: OpenCV hue (0..180, half degrees) -> the colour's everyday name, by the upper end of its band
_HUE_NAMES = ((8, N_("red")), (20, N_("orange")), (33, N_("yellow")), (78, N_("green")),
              (95, N_("turquoise")), (130, N_("blue")), (150, N_("purple")), (170, N_("pink")),
              (180, N_("red")))


def suit_words(suit: st.SuitColour) -> str:
    """'blue, dark to bright shades' for the suit's HSV box (a therapist reads a colour, not
    three numbers); the hue named is the box's middle."""
    hue = (suit.hsv_low[0] + suit.hsv_high[0]) / 2
    name = next(n for top, n in _HUE_NAMES if hue <= top)
    lo_v, hi_v = suit.hsv_low[2], suit.hsv_high[2]
    shades = (tr("dark to bright shades") if lo_v < 80 and hi_v > 170 else
              tr("dark shades") if hi_v <= 170 else tr("bright shades"))
    pale = "" if suit.hsv_low[1] >= 60 else tr(", pale ones too")
    return f"{tr(name)}, {shades}{pale}"


class SettingsController(QObject):
    saved = Signal(object)  # AppSettings

    def __init__(self, view: SettingsView, current: st.AppSettings,
                 clinic: Clinic | None = None) -> None:
        super().__init__(view)
        db = clinic.db if clinic is not None else None
        self.view, self.clinic, self.db = view, clinic, db
        self.settings = current
        self._suit = current.suit
        self.picker: SuitPickerDialog | None = None
        v = view
        v.database_url.setText(current.database_url)
        v.model_dir.setText(current.model_dir)
        from clinic_app.pose.factory import BACKENDS

        for d in (clinic.backends if clinic is not None else BACKENDS).values():
            v.backend.addItem(f"{d.name} \u2014 {known(d.description)}" if d.description
                              else d.name, d.name)
        if v.backend.findData(current.backend) < 0:  # a backend this build does not have
            v.backend.addItem(tr("{backend} (not available)", backend=current.backend),
                              current.backend)
        v.backend.setCurrentIndex(v.backend.findData(current.backend))
        v.placement.setCurrentIndex(max(0, v.placement.findData(current.default_placement.value)))
        if db is not None:
            try:
                from clinic_app.services import records

                for cam in records.list_cameras(db):
                    v.camera.addItem(cam.name)
            except Exception:  # noqa: BLE001 - cameras are optional here
                log.debug("cameras not listed", exc_info=True)
        v.camera.setCurrentText(current.camera_name)
        v.max_long_side.setValue(current.max_long_side_px)
        v.max_people.setValue(current.max_people)
        v.language.setCurrentIndex(max(0, v.language.findData(current.language)))
        self._show_suit()
        self._files_backends = self._add_file_rows()
        v.model_dir.editingFinished.connect(self.refresh_files)
        v.buttons.accepted.connect(self.save)
        v.reset_suit.clicked.connect(lambda: self.set_suit(st.SuitColour()))
        v.browse_db.clicked.connect(self._browse_db)
        v.browse_models.clicked.connect(self._browse_models)
        v.pick_suit.clicked.connect(self._pick_suit_from_recording)

    # --- model files --------------------------------------------------------------------
    def _add_file_rows(self) -> dict[str, object]:
        """A group of file rows for each backend whose files can be chosen one by one (CRMH),
        each with its state as `models check` gives it; returns name -> backend."""
        from clinic_app.pose.factory import BACKENDS
        from clinic_app.services.model_files import choosable_files

        owners: dict[str, object] = {}
        registry = self.clinic.backends if self.clinic is not None else BACKENDS
        for desc in registry.values():
            names = choosable_files(desc)
            if not names:
                continue
            self.view.add_file_group(desc.name, tr("{backend} model files", backend=desc.name),
                                     names)
            for name in names:
                owners[name] = desc
                row = self.view.file_rows[name]
                chosen = self.settings.model_files.get(name)
                row.path.setText(chosen.path if chosen else "")
                row.browse.clicked.connect(lambda _c=False, n=name: self._browse_file(n))
                row.clear.clicked.connect(lambda _c=False, n=name: self.forget_file(n))
                row.path.editingFinished.connect(lambda n=name: self._typed_file(n))
        self._files = dict(self.settings.model_files)
        self._files_backends = owners
        self.refresh_files()
        return owners

    def _draft(self) -> st.AppSettings:
        """The settings the files are checked under: the model folder as typed, the files as
        chosen so far."""
        return self.settings.replace(model_dir=self.view.model_dir.text().strip(),
                                     model_files=dict(self._files))

    def refresh_files(self) -> None:
        """Each file row's state, as `models check` lists the files (a file the backend does
        not need beside the others, e.g. the .pkl where the converted .npz is found, says so)."""
        from clinic_app.services.model_files import file_states

        draft = self._draft()
        for desc in {id(d): d for d in self._files_backends.values()}.values():
            try:
                states = {s.name: s for s in file_states(draft, desc)}  # type: ignore[arg-type]
            except ClinicError as exc:
                for name, owner in self._files_backends.items():
                    if owner is desc:
                        self.view.file_rows[name].show_state("missing", error_text(exc))
                continue
            for name, owner in self._files_backends.items():
                if owner is not desc:
                    continue
                state = states.get(name)
                row = self.view.file_rows[name]
                if state is None:
                    row.show_state("not needed",
                                   tr("not needed: the files found beside it stand for it"))
                    continue
                words = f"{known(state.state)}: {state.path}"
                if state.state == "missing":
                    where = core_message(state.where)  # a core sentence (crmh.files.WHERE)
                    words += (tr(" (obtain it from {where})", where=where) if where else
                              tr(" (`clinic-app models check` says where to obtain it)"))
                elif not state.usable and core_message(state.detail):
                    words += f" ({core_message(state.detail)})"
                row.show_state(state.state, words)

    def choose_file(self, name: str, path: str) -> bool:
        """Use `path` for model file `name` (checked, its sha256 recorded on Save); a file that
        cannot be used is refused with the sentence beside it, and nothing changes."""
        from clinic_app.services.model_files import choose_file

        desc = self._files_backends[name]
        row = self.view.file_rows[name]
        try:
            new = choose_file(self._draft(), desc, name, path)  # type: ignore[arg-type]
        except ClinicError as exc:
            row.show_state("wrong shape", error_text(exc))
            return False
        self._files = dict(new.model_files)
        row.path.setText(self._files[name].path)
        self.refresh_files()
        return True

    def forget_file(self, name: str) -> None:
        self._files.pop(name, None)
        self.view.file_rows[name].path.setText("")
        self.refresh_files()

    def _typed_file(self, name: str) -> None:
        text = self.view.file_rows[name].path.text().strip()
        current = self._files.get(name)
        if not text:
            if current is not None:
                self.forget_file(name)
        elif current is None or text != current.path:
            self.choose_file(name, text)

    def _browse_file(self, name: str) -> None:
        path, _f = QFileDialog.getOpenFileName(self.view, tr("The file to use as {file}",
                                                             file=name), "",
                                               tr("All files (*)"))
        if path:
            self.choose_file(name, path)

    def _show_suit(self) -> None:
        lo, hi = self._suit.hsv_low, self._suit.hsv_high
        mid = QColor.fromHsv(min(359, lo[0] + hi[0]), int((lo[1] + hi[1]) / 2), int((lo[2] + hi[2]) / 2))
        self.view.suit_swatch.setStyleSheet(f"background: {mid.name()}; border: 1px solid #888")
        self.view.suit_label.setText(suit_words(self._suit))
        self.view.suit_label.setToolTip(tr("Hue, saturation, value (OpenCV ranges) from {low} to "
                                           "{high}", low=lo, high=hi))

    def set_suit(self, suit: st.SuitColour) -> None:
        self._suit = suit
        self._show_suit()

    def collect(self) -> st.AppSettings:
        """The settings as entered; raises InvalidInput with a sentence when one is refused."""
        v = self.view
        return self.settings.replace(
            database_url=v.database_url.text().strip(),
            model_dir=v.model_dir.text().strip(),
            backend=str(v.backend.currentData()),
            default_placement=PlacementMethod(v.placement.currentData()),
            camera_name=v.camera.currentText().strip(),
            max_long_side_px=int(v.max_long_side.value()),
            max_people=int(v.max_people.value()),
            suit=self._suit,
            model_files=dict(self._files),
            language=str(v.language.currentData()),
        )

    def save(self) -> st.AppSettings | None:
        try:
            new = self.collect()
            st.save_settings(new)
        except ClinicError as exc:
            self.view.error.setText(error_text(exc))
            return None
        except Exception as exc:  # noqa: BLE001
            show_error(self.view, exc)
            return None
        self.settings = new
        self.saved.emit(new)
        self.view.accept()
        return new

    def _browse_db(self) -> None:
        path, _f = QFileDialog.getSaveFileName(self.view, tr("Database file"), "", tr("SQLite database (*.sqlite *.db)"),
                                               options=QFileDialog.Option.DontConfirmOverwrite)
        if path:
            self.view.database_url.setText(path)

    def _browse_models(self) -> None:
        path = QFileDialog.getExistingDirectory(self.view, tr("Folder with the model files"))
        if path:
            self.view.model_dir.setText(path)
            self.refresh_files()

    # --- suit picker ------------------------------------------------------------------------
    def _pick_suit_from_recording(self) -> None:
        path, _f = QFileDialog.getOpenFileName(self.view, tr("A recording showing the therapist"), "",
                                               tr("Videos (*.mp4 *.avi *.mov *.mkv);;All files (*)"))
        if path:
            self.open_suit_picker(path)

    def open_suit_picker(self, video_path: str, frame_index: int = 0) -> SuitPickerDialog | None:
        from clinic_app.gui.video_frames import VideoFrames

        try:
            frames = VideoFrames(video_path, cache_size=1)
            bgr = frames.bgr(frame_index)
            image = frames.frame(frame_index)
            frames.close()
        except Exception as exc:  # noqa: BLE001
            show_error(self.view, exc)
            return None
        if image is None:
            show_error(self.view, RecordingError(tr("Frame {frame} of {path} cannot be shown.",
                                                    frame=frame_index, path=video_path)))
            return None
        d = SuitPickerDialog(image, self.view)
        d.picker.picked.connect(lambda pt: self._sample(d, bgr, pt))
        d.accepted.connect(lambda: self.set_suit(getattr(d, "suit_value", None) or self._suit))
        self.picker = d
        d.open()
        return d

    def _sample(self, d: SuitPickerDialog, bgr, pt: QPointF, radius: int = 4) -> None:
        x, y = int(pt.x()), int(pt.y())
        h, w = bgr.shape[:2]
        if not (0 <= x < w and 0 <= y < h):
            return
        patch = bgr[max(0, y - radius): y + radius + 1, max(0, x - radius): x + radius + 1]
        try:
            suit = st.suit_from_patch(patch)
        except ClinicError as exc:
            d.result_label.setText(error_text(exc))
            return
        d.suit_value = suit  # type: ignore[attr-defined]
        d.result_label.setText(tr("Suit colour: {colour}", colour=suit_words(suit)))
        d.result_label.setToolTip(tr("Hue, saturation, value (OpenCV ranges) from {low} to "
                                     "{high}", low=suit.hsv_low, high=suit.hsv_high))
