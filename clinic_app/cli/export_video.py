"""`clinic-app export-video RUN -o session.mp4`: the session's video with skeletons, roles and
the time drawn, faces pixelated, as an H.264 mp4 to show in a meeting."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "export-video", help="a processed run's video with skeletons drawn, as an mp4",
        description="The recording of a processing run (or a stretch of it) with each person's "
                    "skeleton, role and the time drawn over it, faces pixelated unless "
                    "--show-faces is given; H.264 mp4, plays in a browser and in PowerPoint.")
    parser.add_argument("run", metavar="RUN", help="the processing run (see `clinic-app tracks list`)")
    parser.add_argument("-o", "--output", required=True, metavar="PATH", help="the mp4 to write")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing file")
    parser.add_argument("--from", dest="start", metavar="SECONDS", type=float,
                        help="start this many seconds into the recording (default: its start)")
    parser.add_argument("--to", dest="end", metavar="SECONDS", type=float,
                        help="end this many seconds into the recording (default: its end)")
    parser.add_argument("--lang", choices=("en", "pt"), default="en",
                        help="the language of the words drawn (roles, time, date): English or "
                             "European Portuguese")
    parser.add_argument("--smoothed", action="store_true", help="draw the smoothed skeletons")
    parser.add_argument("--show-faces", action="store_true",
                        help="do not pixelate faces (only for people who agreed to be shown)")
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from clinic_app.cli._db import open_db
    from clinic_app.domain.errors import InvalidInput
    from clinic_app.domain.task import TaskContext
    from clinic_app.domain.timecode import clock
    from clinic_app.services.video_export import export_video

    try:
        run_id = int(args.run)
    except ValueError:
        raise InvalidInput(f"{args.run!r} is not a run number; see `clinic-app tracks list`.") from None
    db = open_db(args)
    shown = [-1]

    def progress(fraction: float, _message: str) -> None:
        tenth = int(fraction * 10)
        if tenth > shown[0]:
            shown[0] = tenth
            print(f"  {tenth * 10:3d} %", flush=True)

    done = export_video(db, run_id, args.output, start_s=args.start, end_s=args.end,
                        hide_faces=not args.show_faces, filtered=args.smoothed,
                        overwrite=args.overwrite, task=TaskContext(on_progress=progress),
                        lang=args.lang)
    faces = "faces pixelated" if done.faces_hidden else "faces shown"
    print(f"Wrote {done.frames} frames ({clock(done.start_s)}-{clock(done.end_s)}, "
          f"{done.width}\u00d7{done.height}, {faces}) to {done.path}.")
    return 0
