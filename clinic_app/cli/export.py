"""`clinic-app export RUN_ID -o skeletons.csv`: a run's 3D skeletons as CSV."""

from __future__ import annotations

import argparse
from pathlib import Path

from clinic_app.cli._db import open_db, record_id


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "export", help="write a run's skeletons as CSV (frame, time, role, joint, x, y, z, "
        "confidence)")
    parser.add_argument("run_id", type=record_id)
    parser.add_argument("-o", "--output", type=Path, required=True, metavar="FILE")
    parser.add_argument("--filtered", action="store_true",
                        help="the smoothed, gap-filled series instead of the raw one")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing file")
    parser.set_defaults(handler=_export)


def _export(args: argparse.Namespace) -> int:
    from clinic_app.services.export import export_run_csv

    rows = export_run_csv(open_db(args), args.run_id, args.output, filtered=args.filtered,
                          overwrite=args.overwrite)
    print(f"Wrote {rows} rows to {args.output}.")
    return 0
