"""Every package clinic_app imports is declared in pyproject.toml, so that an install from the
declarations alone (pip, installer/wheelhouse.sh's wheelhouse, the PyInstaller build made from
that environment) has it; a package that merely arrives with another one (Pillow with
matplotlib) can leave with it."""

from __future__ import annotations

import ast
import importlib.metadata
import re
import sys
import tomllib

from tests.conftest import REPO_ROOT

PACKAGE = REPO_ROOT / "clinic_app"
#: imported modules that are part of a declared distribution's own release, pinned by it
SHIPPED_WITH = {"shiboken6": "pyside6-essentials"}  # PySide6's binding runtime, same version


def _imported_top_levels() -> dict[str, str]:
    """Top-level module -> a file that imports it (absolute imports, clinic_app's own left out)."""
    out: dict[str, str] = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top != "clinic_app" and top not in sys.stdlib_module_names:
                    out.setdefault(top, str(path.relative_to(REPO_ROOT)))
    return out


def _norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _declared() -> set[str]:
    project = tomllib.loads((REPO_ROOT / "pyproject.toml").read_text())["project"]
    requirements = list(project["dependencies"])
    for extra in project.get("optional-dependencies", {}).values():
        requirements += extra
    return {_norm(re.split(r"[\s<>=!~;\[(]", r, maxsplit=1)[0]) for r in requirements}


def test_every_imported_package_is_declared():
    providers = importlib.metadata.packages_distributions()
    declared = _declared()
    undeclared = []
    for top, where in _imported_top_levels().items():
        dists = {_norm(d) for d in providers.get(top, [])}
        if not dists:
            continue  # not installed here: an optional import the code guards
        if not dists & declared and SHIPPED_WITH.get(top) not in declared:
            undeclared.append(f"{top} ({', '.join(sorted(dists))}), imported in {where}")
    assert not undeclared, "imported but not declared in pyproject.toml:\n" + "\n".join(undeclared)


def test_the_check_sees_pillow_and_the_declarations():
    """The walk finds the imports it judges (PIL, from the video export) and the declared
    names as pip normalises them."""
    assert _imported_top_levels()["PIL"].endswith("video_export.py")
    assert {"pillow", "opencv-python-headless", "pyside6-essentials"} <= _declared()
