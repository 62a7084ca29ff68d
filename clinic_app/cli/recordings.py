"""`clinic-app recordings import|list|show`: video files of therapy sessions."""

from __future__ import annotations

import argparse
from pathlib import Path

from clinic_app.cli._db import add_json, open_db

COLUMNS = ["id", "session_id", "fps", "frame_count", "width", "height", "duration_s", "file_path"]
HEADERS = ["id", "session", "fps", "frames", "width", "height", "seconds", "file"]


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("recordings", help="import and list session recordings")
    rsub = parser.add_subparsers(dest="recordings_command", metavar="ACTION", required=True)

    imp = rsub.add_parser("import", help="register a video file of a session")
    imp.add_argument("session_id", type=int)
    imp.add_argument("path", type=Path, help="the video file (.mp4, .avi, ...)")
    imp.add_argument("--camera", metavar="NAME", help="the camera that filmed it")
    add_json(imp)
    imp.set_defaults(handler=_import)

    ls = rsub.add_parser("list", help="recordings, oldest first")
    ls.add_argument("--session", type=int, metavar="ID", help="only this session's")
    add_json(ls)
    ls.set_defaults(handler=_list)

    show = rsub.add_parser("show", help="one recording")
    show.add_argument("recording_id", type=int)
    add_json(show)
    show.set_defaults(handler=_show)


def _print(args: argparse.Namespace, recordings: list) -> None:
    from clinic_app.cli._output import print_json, print_table, to_jsonable

    if args.json:
        print_json(recordings)
    else:
        print_table([to_jsonable(r) for r in recordings], COLUMNS, HEADERS)


def _import(args: argparse.Namespace) -> int:
    from clinic_app.services import records

    rec = records.import_recording(open_db(args), args.session_id, args.path,
                                   camera_name=args.camera)
    if args.json:
        _print(args, [rec])
    else:
        print(f"Imported {Path(rec.file_path).name} as recording {rec.id}: {rec.frame_count} "
              f"frames at {rec.fps:g} fps, {rec.width}x{rec.height}, {rec.duration_s:.1f} s.")
    return 0


def _list(args: argparse.Namespace) -> int:
    from clinic_app.services import records

    _print(args, records.list_recordings(open_db(args), args.session))
    return 0


def _show(args: argparse.Namespace) -> int:
    from clinic_app.services import records

    rec = records.get_recording(open_db(args), args.recording_id)
    if args.json:
        from clinic_app.cli._output import print_json

        print_json(rec)
    else:
        _print(args, [rec])
        print(f"sha256: {rec.sha256}")
    return 0
