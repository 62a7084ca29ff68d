"""The Linux desktop entry: clinic_app in the applications menu, with its icon.

`clinic-app desktop install` writes a freedesktop.org .desktop file and the icon into the
user's XDG data folder (~/.local/share by default: applications/ and icons/hicolor/), so the
application starts from the menu without a terminal. The entry runs the executable it was
installed from: the bundle's `clinic-app` in an installed build, else the `clinic-app` script of
the virtual environment. Nothing is written outside the user's own data folder; `uninstall`
removes exactly the files `install` wrote.
"""

from __future__ import annotations

import os
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

from clinic_app import __version__
from clinic_app.domain.errors import InvalidInput
from clinic_app.io.atomic import write_bytes, write_text

APP_ID = "clinic-app"


def resources_dir() -> Path:
    """resources/ of the installed bundle or of the source checkout."""
    bundle = getattr(sys, "_MEIPASS", None)
    if getattr(sys, "frozen", False) and bundle:
        return Path(bundle) / "resources"
    return Path(__file__).resolve().parents[2] / "resources"


def icon_file(kind: str = "svg") -> Path:
    """The application's icon (svg or png) as shipped; InvalidInput if this copy lacks it."""
    path = resources_dir() / "icons" / f"{APP_ID}.{kind}"
    if not path.is_file():
        raise InvalidInput("The application icon {path} is missing from this installation; "
                           "reinstall clinic_app.", path=path)
    return path


def xdg_data_home() -> Path:
    """$XDG_DATA_HOME, else ~/.local/share (the freedesktop.org default)."""
    env = os.environ.get("XDG_DATA_HOME")
    return Path(env) if env else Path.home() / ".local" / "share"


def launcher() -> Path:
    """The executable the menu entry runs: this bundle's, else this environment's script."""
    if getattr(sys, "frozen", False):
        return Path(sys.executable).resolve()
    script = Path(sys.executable).parent / APP_ID
    if script.is_file():
        return script
    found = shutil.which(APP_ID)
    if found is None:
        raise InvalidInput("No `clinic-app` command was found to start from the menu; "
                           "install clinic_app (bash installer/setup.sh) first.")
    return Path(found).resolve()


def exec_quote(path: Path) -> str:
    """A path as the Exec key wants it (Desktop Entry Specification, "The Exec key"): quoted
    where it holds a reserved character, with \\ " ` $ escaped inside the quotes, and then every
    backslash doubled by the string-value escape rule that applies first."""
    text = str(path)
    if not any(c in text for c in ' \t\n"\'\\><~|&;$*?#()`'):
        return text
    for c in ('\\', '"', '`', '$'):
        text = text.replace(c, '\\' + c)
    return f'"{text}"'.replace('\\', '\\\\')


def entry_text(executable: Path, icon: Path) -> str:
    """The .desktop file's content (Desktop Entry Specification 1.5)."""
    return "\n".join([
        "[Desktop Entry]",
        "Type=Application",
        "Version=1.5",
        "Name=clinic_app",
        "GenericName=Clinical motion assessment",
        "GenericName[pt]=Avaliação clínica do movimento",
        "Comment=Follow how a child moves across therapy sessions: 3D skeletons and progress "
        "reports",
        "Comment[pt]=Acompanhar o movimento da criança ao longo das sessões de terapia",
        f"Exec={exec_quote(executable)} gui",
        f"TryExec={executable}",
        f"Icon={icon}",
        "Terminal=false",
        "Categories=Education;Science;MedicalSoftware;",
        "Keywords=therapy;autism;motion;skeleton;report;",
        "StartupNotify=true",
        f"X-clinic-app-version={__version__}",
        "",
    ])


@dataclass(frozen=True)
class DesktopEntry:
    entry: Path
    icon: Path


def entry_paths(data_home: Path | None = None) -> DesktopEntry:
    home = data_home or xdg_data_home()
    return DesktopEntry(entry=home / "applications" / f"{APP_ID}.desktop",
                        icon=home / "icons" / "hicolor" / "scalable" / "apps" / f"{APP_ID}.svg")


def install_entry(data_home: Path | None = None, executable: Path | None = None) -> DesktopEntry:
    """Write the icon, then the entry that names it (so the menu never shows a missing icon)."""
    paths = entry_paths(data_home)
    exe = executable or launcher()
    for folder in (paths.icon.parent, paths.entry.parent):
        folder.mkdir(parents=True, exist_ok=True)
    write_bytes(paths.icon, icon_file("svg").read_bytes())
    write_text(paths.entry, entry_text(exe, paths.icon))
    os.chmod(paths.entry, 0o755)  # some desktops only trust executable launchers
    return paths


def uninstall_entry(data_home: Path | None = None) -> list[Path]:
    """Remove what install_entry wrote; the removed paths (none if it was not installed)."""
    removed = []
    for path in (entry_paths(data_home).entry, entry_paths(data_home).icon):
        if path.is_file():
            path.unlink()
            removed.append(path)
    return removed
