"""`clinic-app db upgrade|backup|restore|info`: the clinic database itself."""

from __future__ import annotations

import argparse
from pathlib import Path

from clinic_app.cli._db import add_json, open_clinic, open_db


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("db", help="upgrade, back up or restore the clinic database")
    dsub = parser.add_subparsers(dest="db_command", metavar="ACTION", required=True)

    up = dsub.add_parser("upgrade", help="bring the database to this version's schema")
    add_json(up)
    up.set_defaults(handler=_upgrade)

    bk = dsub.add_parser("backup", help="copy the SQLite database to a file, safely while in use")
    bk.add_argument("path", type=Path, help="the backup file to write")
    bk.add_argument("--overwrite", action="store_true", help="replace an existing file")
    add_json(bk)
    bk.set_defaults(handler=_backup)

    rs = dsub.add_parser("restore", help="replace the SQLite database with a backup")
    rs.add_argument("path", type=Path, help="a file written by `clinic-app db backup`")
    rs.add_argument("--yes", action="store_true", help="confirm: the current contents are replaced")
    add_json(rs)
    rs.set_defaults(handler=_restore)

    info = dsub.add_parser("info", help="where the database is and its schema revision")
    add_json(info)
    info.set_defaults(handler=_info)


def _report(args: argparse.Namespace, data: dict, text: str) -> int:
    if args.json:
        from clinic_app.cli._output import print_json

        print_json(data)
    else:
        print(text)
    return 0


def _upgrade(args: argparse.Namespace) -> int:
    from clinic_app.services import maintenance

    db = open_db(args, upgrade=False)
    before, after = maintenance.upgrade(db)
    text = (f"Database at schema {after[0]} (was {before[0] if before else 'empty'})."
            if before != after else f"Database already at schema {after[0]}.")
    return _report(args, {"url": db.display_url, "before": list(before), "after": list(after)}, text)


def _backup(args: argparse.Namespace) -> int:
    from clinic_app.services import maintenance

    dest = maintenance.backup(open_db(args), args.path, overwrite=args.overwrite)
    size = dest.stat().st_size
    return _report(args, {"backup": str(dest), "bytes": size},
                   f"Backed up to {dest} ({size / 1e6:.1f} MB).")


def _restore(args: argparse.Namespace) -> int:
    from clinic_app.domain.errors import InvalidInput
    from clinic_app.services import maintenance
    from clinic_app.services.clinic import database_url
    from clinic_app.services.settings import load_settings

    maintenance.check_backup(args.path)  # a bad backup is refused before asking for anything
    if not args.yes:
        raise InvalidInput("Restoring replaces everything in the database; add --yes to confirm "
                           "(a copy of the current contents is kept beside it).")
    # the database these settings open (as every other command does), not only --db
    target, safety = maintenance.restore(args.path, database_url(args.db, load_settings()))
    undo = (f" The previous contents are kept in {safety}; to undo, run: clinic-app db "
            f"restore {safety} --yes" if safety else "")
    return _report(args, {"restored": str(target), "from": str(args.path),
                          "previous": str(safety) if safety else None},
                   f"Restored {target} from {args.path}.{undo}")


def _info(args: argparse.Namespace) -> int:
    from clinic_app.services import maintenance

    data = maintenance.info(open_clinic(args, upgrade=False))
    current, head = data["revision"], data["head"]
    text = (f"database: {data['url']}\nschema:   {current[0] if current else 'empty'}"
            f"{'' if data['up_to_date'] else f' (this version expects {head}: run clinic-app db upgrade)'}"
            f"\nmodels:   {data['model_dir']}")
    return _report(args, data, text)
