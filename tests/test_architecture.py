"""The layering rules, executable: import-linter's contracts and a fast, light `--help`."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from tests.conftest import REPO_ROOT

#: Modules that `clinic-app --help` must not load (seconds to import, or a GUI/GPU stack).
#: numpy and SQLAlchemy are allowed: the domain's dataclasses hold numpy arrays.
HEAVY = ("torch", "open3d", "PySide6", "shiboken6", "cv2", "matplotlib", "reportlab", "scipy",
         "ai_edge_litert")


def test_import_linter_contracts_are_kept():
    """The contracts in pyproject.toml (Qt only in gui, SQL only in persistence, ...).

    In a child process: import-linter configures logging with `logging.config.dictConfig`,
    which disables every logger that exists already (disable_existing_loggers), so run in
    the test process it silenced clinic_app's loggers for every later test (a caplog test
    of a warning then saw nothing)."""
    probe = ("from importlinter.cli import lint_imports\n"
             f"raise SystemExit(lint_imports(config_filename={str(REPO_ROOT / 'pyproject.toml')!r}, "
             "no_cache=True, no_logo=True))\n")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          cwd=REPO_ROOT, timeout=300)
    assert done.returncode == 0, ("an import-linter contract is broken:\n"
                                  + done.stdout[-3000:] + done.stderr[-2000:])


def _modules_loaded_by(argv: list[str]) -> set[str]:
    probe = (
        "import sys, json, contextlib, io\n"
        "from clinic_app.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    try:\n"
        f"        main({argv!r})\n"
        "    except SystemExit:\n"
        "        pass\n"
        "print(json.dumps(sorted(sys.modules)))\n"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         cwd=REPO_ROOT, timeout=120, check=True).stdout
    return set(json.loads(out.strip().splitlines()[-1]))


def test_help_imports_no_heavy_module():
    loaded = _modules_loaded_by(["--help"])
    heavy = sorted(m for m in loaded if m.split(".")[0] in HEAVY)
    assert not heavy, f"`clinic-app --help` imports {heavy[:10]}"
    assert "clinic_app.cli.patients" in loaded  # the probe really built the parser


def test_record_commands_load_no_gui_or_model_stack(tmp_path):
    loaded = _modules_loaded_by(["--db", str(tmp_path / "c.sqlite3"), "patients", "list"])
    assert "sqlalchemy" in loaded  # it did open the database
    heavy = sorted(m for m in loaded if m.split(".")[0] in ("torch", "open3d", "PySide6", "cv2"))
    assert not heavy, f"`clinic-app patients list` imports {heavy[:10]}"


def test_console_script_help_runs():
    exe = REPO_ROOT / ".venv" / "bin" / "clinic-app"
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "clinic_app"]
    result = subprocess.run([*cmd, "--help"], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and "patients" in result.stdout and "db" in result.stdout


def test_every_file_the_application_writes_goes_through_the_atomic_helper():
    """No second copy of write-to-temp-then-rename, no umask changes, no bare file writes."""
    import re

    pattern = re.compile(r"os\.umask\(|os\.replace\(|os\.rename\(|mkstemp\(|NamedTemporaryFile\("
                         r"|\.write_text\(|\.write_bytes\(|shutil\.copy|open\([^)]*['\"][wa]b?['\"]")
    offenders = []
    for path in sorted((REPO_ROOT / "clinic_app").rglob("*.py")):
        rel = path.relative_to(REPO_ROOT).as_posix()
        if rel in ("clinic_app/io/atomic.py", "clinic_app/benchmarks/pose.py"):
            continue  # the helper itself; a benchmark's scratch video in a temporary folder
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if pattern.search(line):
                offenders.append(f"{rel}:{n}: {line.strip()}")
    assert not offenders, "write files with clinic_app.io.atomic:\n" + "\n".join(offenders)


@pytest.mark.parametrize(("module", "line", "contract"), [
    ("clinic_app/gui/app.py", "from clinic_app.persistence import records",
     "The GUI and the command line reach the database only through the services"),
    ("clinic_app/cli/patients.py", "import clinic_app.persistence.repositories",
     "The GUI and the command line reach the database only through the services"),
    ("clinic_app/persistence/migrate.py", "from clinic_app.persistence.database import Database",
     "Migrations know engines, not the Database that runs them (no import circle)"),
    ("clinic_app/services/clinic.py", "import PySide6.QtCore", "Only clinic_app.gui imports Qt"),
    ("clinic_app/domain/patients.py", "from clinic_app.services import records",
     "The domain imports nothing of ours"),
])
def test_a_forbidden_import_breaks_its_contract(tmp_path, module, line, contract):
    """The contracts can fail: a copy of the package with one forbidden import added."""
    import os
    import shutil

    shutil.copytree(REPO_ROOT / "clinic_app", tmp_path / "clinic_app",
                    ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(REPO_ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    target = tmp_path / module
    target.write_text(target.read_text(encoding="utf-8") + f"\n{line}  # noqa\n", encoding="utf-8")
    env = dict(os.environ, PYTHONPATH=str(tmp_path))  # the copy shadows the installed package
    probe = ("import sys\nfrom importlib import import_module\n"
             "assert import_module('clinic_app').__file__.startswith(sys.argv[1])\n"
             "from importlinter.cli import lint_imports\n"
             "sys.exit(lint_imports(config_filename='pyproject.toml', no_cache=True, no_logo=True))\n")
    result = subprocess.run([sys.executable, "-c", probe, str(tmp_path)], cwd=tmp_path, env=env,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 1, result.stdout + result.stderr
    broken = [ln for ln in result.stdout.splitlines() if ln.endswith("BROKEN")]
    assert broken == [f"{contract} BROKEN"], result.stdout
