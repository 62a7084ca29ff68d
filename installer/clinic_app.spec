# PyInstaller spec: a one-folder build of clinic_app (the GUI and every `clinic-app` command).
#
# Build with `python installer/build.py` (it checks the model files first and prints the
# bundle's size). The same spec builds on Windows and macOS with that platform's Python 3.11
# and the same pinned dependencies; see installer/README.md.
#
# What goes in: the application, the two BlazePose model files with their Apache-2.0 notice,
# the Alembic migrations (persistence/migrate.py finds them beside the executable), matplotlib's
# fonts (the PDFs use DejaVu Sans from it, and so do the exported video's words, which Pillow
# draws: PyInstaller's own PIL hook brings its font library) and Qt's plugins. What stays out: packages the
# product never imports (open3d's web-visualiser stack, Jupyter, Tk, test suites).
# ruff: noqa
import sys
from pathlib import Path

from PyInstaller.utils.hooks import collect_data_files, collect_dynamic_libs, collect_submodules

root = Path(SPECPATH).resolve().parent  # noqa: F821 (SPECPATH is set by PyInstaller)
models = root / "resources" / "models"

datas = [
    (str(root / "migrations"), "migrations"),
    (str(root / "README.md"), "."),
]
for name in ("pose_detection.tflite", "pose_landmark_full.tflite", "NOTICE",
             "LICENSE-mediapipe.txt", "MANIFEST.json"):
    datas.append((str(models / name), "resources/models"))
for extra in sorted((root / "resources").glob("icons/*")):
    datas.append((str(extra), "resources/icons"))
for extra in sorted((root / "resources").glob("translations/*.qm")):
    datas.append((str(extra), "resources/translations"))
datas += collect_data_files("ezc3d")

# clinic_app imports most of its modules lazily (command handlers, backends, benchmarks), and
# Alembic's env.py and the migration scripts run from files: name what they need.
hiddenimports = (collect_submodules("clinic_app")
                 + collect_submodules("alembic", filter=lambda n: not n.startswith("alembic.testing"))
                 + ["sqlalchemy.dialects.sqlite", "logging.config"])
binaries = collect_dynamic_libs("ai_edge_litert") + collect_dynamic_libs("ezc3d")

excludes = [
    "tkinter", "_tkinter", "IPython", "jupyter", "notebook", "nbformat", "ipywidgets",
    "dash", "plotly", "flask", "werkzeug", "pandas", "pytest", "hypothesis",
    "torch.utils.tensorboard", "torch.testing._internal", "matplotlib.tests", "numpy.tests",
    "scipy.tests", "PySide6.QtWebEngineCore", "PySide6.QtQml", "PySide6.QtQuick",
]

a = Analysis(  # noqa: F821
    [str(root / "clinic_app" / "__main__.py")],
    pathex=[str(root)],
    binaries=binaries,
    datas=datas,
    hiddenimports=hiddenimports,
    excludes=excludes,
    noarchive=False,
)
# Files the product never loads, dropped after the analysis (measured: about 150 MB): torch's
# own test suite and test binaries, LiteRT's GPU and vendor (NPU) accelerators (clinic_app runs
# the pose models on the CPU).
UNUSED = ("torch/test/", "torch/bin/", "torch/include/", "torch/lib/libtorchbind_test",
          "ai_edge_litert/vendors/", "ai_edge_litert/libLiteRtWebGpuAccelerator")


def _used(entry):
    return not entry[0].replace("\\", "/").startswith(UNUSED)


a.datas = [e for e in a.datas if _used(e)]
a.binaries = [e for e in a.binaries if _used(e)]

pyz = PYZ(a.pure)  # noqa: F821
exe = EXE(  # noqa: F821
    pyz,
    a.scripts,
    [],
    exclude_binaries=True,
    name="clinic-app",
    console=True,  # the command line needs a console; the GUI opens its own window
    icon=str(root / "resources" / "icons" / ("clinic-app.ico" if sys.platform == "win32"
                                              else "clinic-app.png")),
)
coll = COLLECT(exe, a.binaries, a.datas, strip=False, upx=False, name="clinic-app")  # noqa: F821
