"""`clinic-app ...`: every service from the command line, for batch work and for tests.

Each command group lives in its own module under clinic_app.cli with a
`register(subparsers)` function; modules import only argparse and the domain at top level,
and load services (and through them numpy, OpenCV, torch, Qt) inside their handlers, so that
`clinic-app --help` starts fast. Exit codes: 0 done, 2 bad input, 1 unexpected failure.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys
from collections.abc import Sequence

from clinic_app import __version__
from clinic_app.domain.errors import Cancelled, ClinicError

#: Command modules, in the order `--help` lists them.
COMMAND_MODULES = (
    "patients",
    "heights",
    "sessions",
    "recordings",
    "cameras",
    "process",
    "tracks",
    "export",
    "metrics",
    "report",
    "focal",
    "models",
    "db",
    "bench",
    "demo",
    "gui",
)

log = logging.getLogger("clinic_app")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="clinic-app",
        description=(
            "Clinical motion assessment for robot-assisted autism therapy: patient records, "
            "CRMH-p 3D skeletons from session recordings, progress reports."
        ),
    )
    parser.add_argument("--version", action="version", version=f"clinic-app {__version__}")
    parser.add_argument(
        "--db",
        metavar="URL",
        help="SQLAlchemy database URL or SQLite file path (default: CLINIC_DB_URL, else the "
        "clinic database in your user data folder)",
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="print technical details")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(f"clinic_app.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"clinic_app.cli.{name}":
                continue
            raise
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.DEBUG if args.verbose else logging.WARNING,
        format="%(levelname)s %(name)s: %(message)s",
    )
    handler = getattr(args, "handler", None)
    if handler is None:
        parser.print_help()
        return 0
    try:
        result = handler(args)
        return int(result or 0)
    except Cancelled:
        print("Stopped. What was finished is saved; run the same command again to resume.",
              file=sys.stderr)
        return 1
    except ClinicError as exc:
        print(f"Error: {exc.user_message}", file=sys.stderr)
        if args.verbose and exc.details:
            print(exc.details, file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("Interrupted.", file=sys.stderr)
        return 1
    except Exception:  # noqa: BLE001 - the last line of defence prints and logs
        log.exception("unexpected failure")
        print(
            "Error: something unexpected went wrong; nothing half-written was kept. "
            "Run again with --verbose and send the output to your support contact.",
            file=sys.stderr,
        )
        return 1
