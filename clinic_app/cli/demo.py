"""`clinic-app demo`: the main job end to end on a real recording.

Registers a child and a therapist with heights, creates a session, imports a recording,
reconstructs both people in 3D with CRMH-p into the clinic database, and writes the child's
progress report as a PDF. Running it again reuses what is already stored (the same recording
is recognised by its sha256; a finished run is not repeated). Where there is a screen, the
desktop application opens on the result unless --no-gui is given.
"""

from __future__ import annotations

import argparse
import datetime as dt
import os
import sys
from pathlib import Path

DEFAULT_VIDEO = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "pose2sim" / "multi_cam01.mp4"
CHILD_CODE = "DEMO-C01"
THERAPIST_CODE = "DEMO-T01"


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "demo",
        help="process a session recording into 3D skeletons and a PDF report (the main job)",
        description=__doc__,
    )
    p.add_argument("--video", type=Path, default=None,
                   help=f"recording to process (default: {DEFAULT_VIDEO})")
    p.add_argument("-o", "--output", type=Path, default=Path("clinic_demo_report.pdf"),
                   help="where to write the PDF report (default: ./clinic_demo_report.pdf)")
    p.add_argument("--child-height", type=float, default=1.12, help="child's height in metres")
    p.add_argument("--therapist-height", type=float, default=1.72, help="therapist's height in metres")
    p.add_argument("--lang", choices=("en", "pt"), default="en")
    p.add_argument("--no-gui", action="store_true", help="do not open the desktop application")
    p.set_defaults(handler=run)


def _has_screen() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")) and \
        os.environ.get("QT_QPA_PLATFORM", "") != "offscreen"


def run(args: argparse.Namespace) -> int:
    from clinic_app.domain.errors import DuplicateError, NotFound, RecordingError
    from clinic_app.domain.patients import Role
    from clinic_app.domain.task import TaskContext
    from clinic_app.io.video import sha256_of
    from clinic_app.persistence.database import open_database
    from clinic_app.services import records
    from clinic_app.services.processing import process_recording
    from clinic_app.services.reports import export_report

    video = args.video or DEFAULT_VIDEO
    if not video.is_file():
        raise RecordingError(
            f"The demo recording {video} was not found; pass one with --video PATH."
        )
    db = open_database(args.db)
    print(f"Clinic database: {db.url}")
    today = dt.date.today()
    for code, role, height in (
        (CHILD_CODE, Role.CHILD, args.child_height),
        (THERAPIST_CODE, Role.THERAPIST, args.therapist_height),
    ):
        try:
            records.get_patient(db, code)
        except NotFound:
            records.register_patient(db, code, role, notes="Demonstration record")
            records.add_height(db, code, today, height)
            print(f"Registered {role.value} {code}, {height:.2f} m")

    digest = sha256_of(video)
    recording = next((r for r in records.list_recordings(db) if r.sha256 == digest), None)
    if recording is None:
        session = records.create_session(db, CHILD_CODE, THERAPIST_CODE, today,
                                         activity="imitation game (demo)")
        try:
            recording = records.import_recording(db, session.id, video)
        except DuplicateError:  # imported meanwhile by another process
            recording = next(r for r in records.list_recordings(db) if r.sha256 == digest)
        print(f"Imported {video.name}: {recording.frame_count} frames, "
              f"{recording.width}x{recording.height} at {recording.fps:g} fps")

    last = [-1]

    def show(fraction: float, message: str) -> None:
        pct = int(fraction * 100)
        if pct != last[0]:
            last[0] = pct
            print(f"\r  processing {pct:3d}%  {message}", end="", file=sys.stderr, flush=True)

    run_ = process_recording(db, recording.id, task=TaskContext(on_progress=show))
    print(file=sys.stderr)
    print(f"Run {run_.id}: {run_.status.value}, {run_.frames_done} frames, "
          f"{(run_.fps_measured or 0):.1f} fps, placement {run_.placement.value}")

    out = export_report(db, CHILD_CODE, args.output, lang=args.lang)
    print(f"Report written: {Path(out).resolve()}")
    if not args.no_gui and _has_screen():
        from clinic_app.gui.app import run_app

        return run_app(args.db)
    return 0
