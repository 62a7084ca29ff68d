"""`clinic-app models install|check`: set up and check the bundled pose model files."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("models", help="set up or check the bundled pose model files")
    models_sub = parser.add_subparsers(dest="models_command", metavar="ACTION", required=True)
    install = models_sub.add_parser(
        "install",
        help="extract the BlazePose files from the mediapipe 0.10.14 wheel (downloaded by pip "
        "unless --wheel is given) and check their sha256",
    )
    install.add_argument("--wheel", type=Path, metavar="PATH",
                         help="a mediapipe-0.10.14 wheel already on this computer")
    install.add_argument("--dir", type=Path, metavar="FOLDER",
                         help="install into this folder instead of the settings' model folder")
    install.set_defaults(handler=_install)
    check = models_sub.add_parser("check", help="say whether each model file is present and intact")
    check.add_argument("--dir", type=Path, metavar="FOLDER", help="check this folder instead")
    check.add_argument("--json", action="store_true", help="print JSON")
    check.set_defaults(handler=_check)


def _folder() -> Path:
    """The model folder the settings name (the same one processing and the GUI use)."""
    from clinic_app.services.clinic import model_folder
    from clinic_app.services.settings import load_settings

    return model_folder(load_settings())


def _install(args: argparse.Namespace) -> int:
    from clinic_app.pose.models import install_model_files

    installed = install_model_files(wheel=args.wheel, directory=args.dir or _folder())
    for name, path in installed.items():
        print(f"installed {name} -> {path}")
    return 0


def _check(args: argparse.Namespace) -> int:
    from clinic_app.cli._output import print_json, print_table
    from clinic_app.pose.models import INSTALL_COMMAND, check_model_files

    folder = args.dir or _folder()
    states = check_model_files(folder)
    if args.json:
        print_json({"folder": str(folder), "files": states})
    else:
        print_table([{"file": n, "state": s} for n, s in states.items()], ["file", "state"])
        print(f"folder: {folder}")
    if any(state != "ok" for state in states.values()):
        if not args.json:
            print(f"Some model files are missing or altered; run `{INSTALL_COMMAND}`.")
        return 2
    return 0
