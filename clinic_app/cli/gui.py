"""`clinic-app gui`: open the desktop application."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("gui", help="open the desktop application")
    p.add_argument("--quit-after", type=float, metavar="SECONDS", default=None,
                   help="close the window after SECONDS (a smoke test of an installed build)")
    p.set_defaults(handler=_run)


def _run(args: argparse.Namespace) -> int:
    from clinic_app.gui.app import run_app

    return run_app(args.db, quit_after_s=args.quit_after)
