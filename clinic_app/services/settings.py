"""Typed application settings, stored as JSON with a schema version (Qt-free).

Where: `$CLINIC_APP_HOME/settings.json` when that variable is set (tests, portable installs),
else the platformdirs user config folder. Older files are upgraded step by step by the small
functions in `_UPGRADES` (napari's `@migrator`): each takes the dict of version N and returns
the dict of version N+1, so a file written by any earlier release still opens.
Window geometry is not here: the GUI keeps it in QSettings.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.model_files import ChosenModelFile
from clinic_app.domain.processing import PlacementMethod
from clinic_app.io.atomic import atomic_write

log = logging.getLogger(__name__)

SCHEMA_VERSION = 4
SETTINGS_FILE = "settings.json"

#: The therapist's blue suit in OpenCV HSV (H 0..180): a saturated blue. The authors'
#: published range, [90, 140, 0] to [150, 255, 174], starts at hue 90 and takes in teal shirts.
DEFAULT_SUIT_HSV_LOW = (100, 140, 30)
DEFAULT_SUIT_HSV_HIGH = (130, 255, 200)
#: The default of settings before version 3 (the authors' range).
_OLD_DEFAULT_SUIT = ([90, 140, 0], [150, 255, 174])


#: The languages the window speaks (gui.i18n holds the words)
GUI_LANGUAGES = ("en", "pt")

#: The most people a recording may ask to follow (each costs one landmark run per frame).
MAX_PEOPLE_LIMIT = 30


@dataclass(frozen=True)
class SuitColour:
    """The HSV box (OpenCV ranges: H 0..180, S and V 0..255) that marks the therapist's suit."""

    hsv_low: tuple[int, int, int] = DEFAULT_SUIT_HSV_LOW
    hsv_high: tuple[int, int, int] = DEFAULT_SUIT_HSV_HIGH

    def __post_init__(self) -> None:
        limits = (180, 255, 255)
        for name, triple in (("lower", self.hsv_low), ("upper", self.hsv_high)):
            if len(triple) != 3 or any(not 0 <= v <= m for v, m in zip(triple, limits, strict=True)):
                raise InvalidInput(
                    "The suit colour's {name} bound {triple} is outside hue 0-180, saturation "
                    "0-255, value 0-255.", name=name, triple=tuple(triple)
                )
        if any(lo > hi for lo, hi in zip(self.hsv_low, self.hsv_high, strict=True)):
            raise InvalidInput("The suit colour's lower bound must not exceed its upper bound.")


@dataclass(frozen=True)
class AppSettings:
    """What the therapist can change in Settings. Empty strings mean "use the default"."""

    schema_version: int = SCHEMA_VERSION
    database_url: str = ""  # "" -> CLINIC_DB_URL or the default SQLite file
    model_dir: str = ""  # "" -> CLINIC_MODELS_DIR or the bundled model folder
    #: model files chosen one by one (file name -> its path and the sha256 it had when chosen);
    #: a backend's file not named here is read from the model folder
    model_files: dict[str, ChosenModelFile] = field(default_factory=dict)
    backend: str = "blazepose"  # the pose backend processing runs (pose.factory's names)
    suit: SuitColour = field(default_factory=SuitColour)
    default_placement: PlacementMethod = PlacementMethod.CRMH_P
    camera_name: str = ""
    max_long_side_px: int = 0  # 0 -> process at full resolution
    #: at most this many people followed in a recording (a group of ten by default)
    max_people: int = 10
    recent_import_dir: str = ""
    #: where the GUI runs processing: "process" (a child process, the window never waits for
    #: the model) or "thread" (a worker thread in the application's own process)
    processing_runner: str = "process"
    #: the window's language: "en" (English) or "pt" (European Portuguese)
    language: str = "en"

    def __post_init__(self) -> None:
        if not str(self.backend).strip():
            raise InvalidInput("The settings name no pose backend; choose one in Settings "
                               "(the bundled one is 'blazepose').")
        if self.processing_runner not in ("process", "thread"):
            raise InvalidInput("Processing runs in a 'process' or a 'thread'; the settings "
                               "file says {processing_runner!r}.",
                               processing_runner=self.processing_runner)
        if self.language not in GUI_LANGUAGES:
            raise InvalidInput("The window's language must be one of {gui_languages}; the "
                               "settings file says {language!r}.",
                               gui_languages=', '.join(GUI_LANGUAGES), language=self.language)
        if not 1 <= self.max_people <= MAX_PEOPLE_LIMIT:
            raise InvalidInput("The people limit must be 1 to {max_people_limit}, not "
                               "{max_people}.",
                               max_people_limit=MAX_PEOPLE_LIMIT, max_people=self.max_people)
        if self.max_long_side_px < 0 or 0 < self.max_long_side_px < 160:
            raise InvalidInput(
                "The processing size must be 0 (full resolution) or at least 160 pixels."
            )

    def replace(self, **changes: Any) -> AppSettings:
        return dataclasses.replace(self, **changes)


def settings_dir() -> Path:
    """The folder holding settings.json (created on first save)."""
    home = os.environ.get("CLINIC_APP_HOME")
    if home:
        return Path(home)
    import platformdirs

    return Path(platformdirs.user_config_dir("clinic_app", appauthor=False))


def settings_path() -> Path:
    return settings_dir() / SETTINGS_FILE


# --- upgrades: each maps the dict of version N to version N+1 --------------------------------


def _v1_to_v2(data: dict[str, Any]) -> dict[str, Any]:
    """Version 1 stored the suit as flat `suit_low`/`suit_high` lists and `placement`."""
    out = dict(data)
    low = out.pop("suit_low", list(DEFAULT_SUIT_HSV_LOW))
    high = out.pop("suit_high", list(DEFAULT_SUIT_HSV_HIGH))
    out["suit"] = {"hsv_low": low, "hsv_high": high}
    if "placement" in out:
        out["default_placement"] = out.pop("placement")
    out["schema_version"] = 2
    return out


def _v2_to_v3(data: dict[str, Any]) -> dict[str, Any]:
    """Version 3's default suit is a saturated blue (hue 100-130): a file that still holds the
    old default (the authors' range, which takes in teal shirts) gets the new one; a colour
    the clinic picked itself is kept."""
    out = dict(data)
    suit = out.get("suit")
    if isinstance(suit, dict) and (list(suit.get("hsv_low", [])),
                                   list(suit.get("hsv_high", []))) == _OLD_DEFAULT_SUIT:
        out["suit"] = {"hsv_low": list(DEFAULT_SUIT_HSV_LOW),
                       "hsv_high": list(DEFAULT_SUIT_HSV_HIGH)}
    out["schema_version"] = 3
    return out


def _v3_to_v4(data: dict[str, Any]) -> dict[str, Any]:
    """Version 4 can name each model file where it is (`model_files`); none chosen yet."""
    out = dict(data)
    out.setdefault("model_files", {})
    out["schema_version"] = 4
    return out


_UPGRADES: dict[int, Callable[[dict[str, Any]], dict[str, Any]]] = {
    1: _v1_to_v2, 2: _v2_to_v3, 3: _v3_to_v4}


def upgrade(data: dict[str, Any]) -> dict[str, Any]:
    """Bring a stored settings dict to SCHEMA_VERSION; a newer file is refused."""
    version = int(data.get("schema_version", 1))
    if version > SCHEMA_VERSION:
        raise InvalidInput(
            "The settings file was written by a newer clinic_app (schema {version}); update "
            "the application or delete the settings file to start afresh.",
            version=version
        )
    while version < SCHEMA_VERSION:
        data = _UPGRADES[version](data)
        version = int(data["schema_version"])
    return data


def _triple(values: Any) -> tuple[int, int, int]:
    try:
        a, b, c = (int(v) for v in values)
    except (TypeError, ValueError):
        raise InvalidInput("The suit colour in the settings file is not three numbers; "
                           "pick the suit colour again in Settings.") from None
    return a, b, c


#: The plain fields of AppSettings and the JSON type each must have in the file.
_PLAIN_TYPES: dict[str, type] = {"database_url": str, "model_dir": str, "camera_name": str,
                                 "recent_import_dir": str, "processing_runner": str, "language": str,
                                 "max_long_side_px": int, "max_people": int}


def _check_types(kwargs: dict[str, Any]) -> None:
    """InvalidInput naming the first value of the wrong JSON type (a hand-edited file)."""
    for key, kind in _PLAIN_TYPES.items():
        if key not in kwargs:
            continue
        value = kwargs[key]
        if not isinstance(value, kind) or isinstance(value, bool):
            words = "a whole number" if kind is int else "text in quotes"
            raise InvalidInput(
                "The settings file says {key} is {json}, which is not {words}; correct it in "
                "Settings (or in {settings_path}), or delete the file to start from the "
                "defaults.",
                key=key, json=json.dumps(value)[:40], words=words, settings_path=settings_path())
    files = kwargs.get("model_files")
    if files is not None and not (isinstance(files, dict) and all(
            isinstance(v, dict) and isinstance(v.get("path", ""), str)
            and isinstance(v.get("sha256", ""), str) for v in files.values())):
        raise InvalidInput("The model files in the settings file are not a list of paths; "
                           "choose them again in Settings (or delete model_files from "
                           "{settings_path}).",
                           settings_path=settings_path())
    suit = kwargs.get("suit")
    if suit is not None and not isinstance(suit, dict):
        raise InvalidInput("The suit colour in the settings file is not a pair of HSV bounds; "
                           "pick the suit colour again in Settings.")


def from_dict(data: dict[str, Any]) -> AppSettings:
    version = data.get("schema_version", 1)
    if not isinstance(version, int) or isinstance(version, bool):
        raise InvalidInput("The settings file's schema_version {json} is not a whole number; "
                           "delete the file to start from the defaults.",
                           json=json.dumps(version)[:40])
    data = upgrade(dict(data))
    known = {f.name for f in dataclasses.fields(AppSettings)}
    kwargs = {k: v for k, v in data.items() if k in known}
    _check_types(kwargs)
    suit = kwargs.pop("suit", None)
    if isinstance(suit, dict):
        kwargs["suit"] = SuitColour(
            hsv_low=_triple(suit.get("hsv_low", DEFAULT_SUIT_HSV_LOW)),
            hsv_high=_triple(suit.get("hsv_high", DEFAULT_SUIT_HSV_HIGH)),
        )
    if "model_files" in kwargs:
        kwargs["model_files"] = {str(name): ChosenModelFile(str(v.get("path", "")),
                                                            str(v.get("sha256", "")))
                                 for name, v in kwargs["model_files"].items()}
    if "default_placement" in kwargs:
        try:
            kwargs["default_placement"] = PlacementMethod(kwargs["default_placement"])
        except (ValueError, TypeError):
            log.warning("unknown placement %r in settings; using the default", kwargs["default_placement"])
            del kwargs["default_placement"]
    kwargs["schema_version"] = SCHEMA_VERSION
    return AppSettings(**kwargs)


def to_dict(settings: AppSettings) -> dict[str, Any]:
    data = dataclasses.asdict(settings)
    data["default_placement"] = settings.default_placement.value
    data["suit"] = {"hsv_low": list(settings.suit.hsv_low), "hsv_high": list(settings.suit.hsv_high)}
    return data


def load_settings(path: Path | None = None) -> AppSettings:
    """The stored settings, or the defaults when there is no file yet.

    A corrupt file is set aside (renamed *.broken) rather than silently overwritten later.
    """
    path = path or settings_path()
    if not path.is_file():
        return AppSettings()
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        if not isinstance(data, dict):
            raise ValueError("not a JSON object")
    except (OSError, ValueError) as exc:
        broken = path.with_suffix(".json.broken")
        log.warning("settings file %s unreadable (%s); moved to %s", path, exc, broken)
        try:
            path.replace(broken)
        except OSError:
            pass
        return AppSettings()
    return from_dict(data)


def save_settings(settings: AppSettings, path: Path | None = None) -> Path:
    """Write atomically (temporary file + rename): a crash never leaves half a settings file."""
    path = path or settings_path()
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_write(path, "w") as fh:
        json.dump(to_dict(settings), fh, indent=2)
    return path


def suit_from_patch(bgr_patch, hue_margin: int = 12, sat_margin: int = 60,
                    val_margin: int = 70) -> SuitColour:
    """An HSV box around the suit pixels the therapist clicked (a small BGR patch, uint8).

    The median of the patch is the suit's colour; the margins (OpenCV units) leave room for
    shading and folds, as the authors' fixed range [90,140,0]-[150,255,174] does for their suit.
    """
    import cv2
    import numpy as np

    patch = np.asarray(bgr_patch, dtype=np.uint8).reshape(-1, 1, 3)
    if patch.size == 0:
        raise InvalidInput("Click on the suit itself to sample its colour.")
    hsv = cv2.cvtColor(patch, cv2.COLOR_BGR2HSV).reshape(-1, 3).astype(int)
    h, s, v = (int(x) for x in np.median(hsv, axis=0))
    low = (max(0, h - hue_margin), max(0, s - sat_margin), max(0, v - val_margin))
    high = (min(180, h + hue_margin), 255, min(255, v + val_margin))
    return SuitColour(low, high)
