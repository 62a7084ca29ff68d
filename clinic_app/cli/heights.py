"""`clinic-app heights add|list|correct|delete`: heights in metres over time."""

from __future__ import annotations

import argparse
import datetime as dt

from clinic_app.cli._db import add_json, open_db, record_id

COLUMNS = ["id", "measured_on", "height_m", "source"]
HEADERS = ["id", "date", "height (m)", "source"]


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("heights", help="record and list patients' heights")
    hsub = parser.add_subparsers(dest="heights_command", metavar="ACTION", required=True)

    add = hsub.add_parser("add", help="record a height in metres")
    add.add_argument("code", help="patient code")
    add.add_argument("height_m", help="height in metres, e.g. 1.12")
    add.add_argument("--date", metavar="YYYY-MM-DD", help="date measured (default: today)")
    add.add_argument("--reported", action="store_true",
                     help="told by a parent rather than measured")
    add_json(add)
    add.set_defaults(handler=_add)

    ls = hsub.add_parser("list", help="a patient's heights, oldest first")
    ls.add_argument("code")
    add_json(ls)
    ls.set_defaults(handler=_list)

    cor = hsub.add_parser("correct", help="fix a mistyped height or date")
    cor.add_argument("height_id", type=record_id)
    cor.add_argument("--height", dest="height_m", metavar="M")
    cor.add_argument("--date", metavar="YYYY-MM-DD")
    add_json(cor)
    cor.set_defaults(handler=_correct)

    rm = hsub.add_parser("delete", help="remove a height entered by mistake")
    rm.add_argument("height_id", type=record_id)
    add_json(rm)
    rm.set_defaults(handler=_delete)


def _print(args: argparse.Namespace, heights: list) -> None:
    from clinic_app.cli._output import print_json, print_table, to_jsonable

    if args.json:
        print_json(heights)
    else:
        print_table([to_jsonable(h) for h in heights], COLUMNS, HEADERS)


def _add(args: argparse.Namespace) -> int:
    from clinic_app.services import records

    rec = records.add_height(open_db(args), args.code, args.date or dt.date.today(),
                             args.height_m, "reported" if args.reported else "measured")
    if args.json:
        _print(args, [rec])
    else:
        print(f"Recorded {rec.height_m:.2f} m for {args.code} on {rec.measured_on.isoformat()} "
              f"(height {rec.id}).")
    return 0


def _list(args: argparse.Namespace) -> int:
    from clinic_app.services import records

    _print(args, records.list_heights(open_db(args), args.code))
    return 0


def _correct(args: argparse.Namespace) -> int:
    from clinic_app.services import records

    _print(args, [records.correct_height(open_db(args), args.height_id,
                                         height_m=args.height_m, measured_on=args.date)])
    return 0


def _delete(args: argparse.Namespace) -> int:
    from clinic_app.services import records

    gone = records.delete_height(open_db(args), args.height_id)
    if args.json:
        _print(args, [gone])
    else:
        print(f"Deleted height {gone.id} ({gone.height_m:.2f} m on {gone.measured_on}).")
    return 0
