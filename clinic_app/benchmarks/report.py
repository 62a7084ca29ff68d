"""`clinic-app bench report`: a child's progress report over 20 processed sessions.

Builds a fresh SQLite clinic database (migrated by Alembic) with one child, one therapist and
20 monthly sessions, each with a recording whose skeleton series (two people, blazepose33, the
synthetic play of bench metrics, the child's range widening over the months, one session with
the child mostly lost) are committed through the SkeletonRepository, then times
services.reports.export_report end to end: loading every series, computing every measure,
fitting the trends and drawing the PDF. Target (issue 4): under 15 s for 20 sessions.

Two figures: cold (nothing stored yet: every run's measures computed from its series and
stored in run_measures) and warm, in a NEW Python process on the same database file, as the
GUI or the next `clinic-app report` would start (measures read from the store; only the last
session's series is loaded, for the skeleton snapshots). Twenty one-hour sessions:
`clinic-app bench report --minutes 60` (set-up about 2.2 s and 160 MB of SQLite per hour
session, not timed).
"""

from __future__ import annotations

import argparse
import datetime as dt
import hashlib
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DESCRIPTION = "PDF progress report over 20 sessions (target < 15 s)"
TARGET_S = 15.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--sessions", type=int, default=20)
    parser.add_argument("--minutes", type=float, default=10.0,
                        help="length of each session's recording (default 10)")
    parser.add_argument("--fps", type=float, default=30.0)
    parser.add_argument("--lang", choices=("en", "pt"), default="en")
    parser.add_argument("-o", "--output", type=Path,
                        help="keep the PDF here (default: a temporary file)")
    parser.add_argument("--no-new-process", action="store_true",
                        help="time the warm report in this process (memory cleared) instead "
                             "of in a new one")


def _populate(db, sessions: int, minutes: float, fps: float) -> None:
    import numpy as np

    from clinic_app.benchmarks.metrics import synthetic_session
    from clinic_app.domain.skeleton import RoleCue, TrackChunk
    from clinic_app.persistence import records as stored
    from clinic_app.persistence.repositories import RunRepository, SkeletonRepository
    from clinic_app.services import records

    records.register_patient(db, "C001", "child", birth_year_month="2020-05")
    records.add_height(db, "C001", "2025-01-15", 1.05)
    records.register_patient(db, "T01", "therapist")
    runs, skeletons = RunRepository(db), SkeletonRepository(db)
    first = dt.date(2025, 1, 20)
    for k in range(sessions):
        session = records.create_session(db, "C001", "T01", first + dt.timedelta(days=30 * k),
                                         activity="imitation game")
        series, n = synthetic_session(minutes, fps, seed=k,
                                      progress=k / max(1, sessions - 1))
        if k == sessions // 3:  # one poorly reconstructed session: the child mostly lost
            series[0].valid[n // 4:] = False
        with db.session() as s:  # a recording row as import_recording would write it
            rec = stored.insert_recording(
                s, session_id=session.id, file_path=f"/bench/session{k:02d}.mp4",
                sha256=hashlib.sha256(f"bench-{k}".encode()).hexdigest(), fps=fps,
                frame_count=n, width=1280, height=720, duration_s=n / fps)
        assert rec.id is not None
        run = runs.create_run(rec.id, "blazepose", "0.10.14", "crmh-p", {"placement": {
            "method": "crmh-p", "mu": 2.0, "focal_model": {
                "id": None, "name": "Santos et al. (paper)", "slope": 164.47,
                "intercept": 135.23}}})
        assert run.id is not None
        runs.set_status(run.id, "running")
        chunks = []
        for person in series:
            keep = np.flatnonzero(person.valid)
            chunks.append(TrackChunk(
                track_id=person.track_id, role=person.role, role_cue=RoleCue.SUIT,
                convention=person.convention, frames=keep.astype(np.int32),
                joints_3d=person.joints_3d[keep], keypoints_2d=person.keypoints_2d[keep],
                confidences=person.confidences[keep], boxes=person.boxes[keep],
                valid=np.ones(keep.size, bool)))
        skeletons.commit_chunk(run.id, 0, n, chunks, None)
        runs.set_status(run.id, "done")


def _timed_report(db_path: Path, out: Path, lang: str) -> dict[str, float]:
    """Build and draw the report once, with nothing kept in this process's memory."""
    from clinic_app.persistence.database import open_database
    from clinic_app.reports.pdf import write_report_pdf
    from clinic_app.services.measures import clear_cache
    from clinic_app.services.reports import build_report_data

    db = open_database(db_path)
    try:
        write_report_pdf  # noqa: B018 - imported before timing, as the GUI has it loaded
        clear_cache()
        t0, c0 = time.perf_counter(), time.process_time()
        data = build_report_data(db, "C001", lang=lang)
        t1, c1 = time.perf_counter(), time.process_time()
        write_report_pdf(data, out)
        t2, c2 = time.perf_counter(), time.process_time()
    finally:
        db.dispose()
    return {"data_s": t1 - t0, "data_cpu_s": c1 - c0, "pdf_s": t2 - t1, "pdf_cpu_s": c2 - c1,
            "total_s": t2 - t0, "total_cpu_s": c2 - c0}


def _warm_in_new_process(db_path: Path, out: Path, lang: str) -> dict[str, float]:
    """_timed_report in a fresh interpreter (python -m clinic_app.benchmarks.report)."""
    done = subprocess.run(
        [sys.executable, "-m", "clinic_app.benchmarks.report", str(db_path), str(out), lang],
        capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"the warm report process failed:\n{done.stderr}")
    return dict(json.loads(done.stdout.strip().splitlines()[-1]))


def _print_figures(label: str, f: dict[str, float]) -> None:
    print(f"{label}: measures + trends {f['data_s']:.2f} s wall ({f['data_cpu_s']:.2f} s CPU), "
          f"PDF {f['pdf_s']:.2f} s; total {f['total_s']:.2f} s wall, "
          f"{f['total_cpu_s']:.2f} s CPU")


def run(args: argparse.Namespace) -> int:
    from clinic_app.persistence.database import open_database
    from clinic_app.persistence.repositories import MeasuresRepository
    from clinic_app.services.measures import clear_cache

    with tempfile.TemporaryDirectory() as tmp:
        db_path = Path(tmp) / "bench.sqlite3"
        db = open_database(db_path)
        t0 = time.perf_counter()
        _populate(db, args.sessions, args.minutes, args.fps)
        setup = time.perf_counter() - t0
        db.dispose()
        size_mb = db_path.stat().st_size / 1e6
        out = args.output or Path(tmp) / "report.pdf"
        cold = _timed_report(db_path, out, args.lang)  # computes and stores every measure
        db = open_database(db_path)
        stored = MeasuresRepository(db).count()
        db.dispose()
        if args.no_new_process:
            clear_cache()
            warm = _timed_report(db_path, out, args.lang)
        else:
            warm = _warm_in_new_process(db_path, out, args.lang)
        from pypdf import PdfReader

        pages = len(PdfReader(str(out)).pages)
        size_kb = out.stat().st_size / 1024
    frames = int(round(args.minutes * 60 * args.fps))
    print(f"history: {args.sessions} sessions x {args.minutes:g} min at {args.fps:g} fps "
          f"({frames} frames x 2 people each); set-up {setup:.1f} s, {size_mb:.0f} MB of "
          "SQLite (not timed)")
    _print_figures("cold (measures computed from the series and stored)", cold)
    where = "this process, memory cleared" if args.no_new_process else "a new process"
    _print_figures(f"warm ({where}: {stored} stored measures read)", warm)
    print(f"PDF: {pages} pages, {size_kb:.0f} KB; target < {TARGET_S:g} s for 20 sessions")
    return 0


if __name__ == "__main__":  # the warm report of run(), in its own process
    print(json.dumps(_timed_report(Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3])))
