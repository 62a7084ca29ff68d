"""`clinic-app tracks list|set-role`: the people tracked in a run and who they are.

A role is suggested automatically per track (suit colour, stature at a common floor, the
registered participants, geometry; see clinic_app.pose.roles) with a confidence; `list` shows
the suggestion, its cue, confidence and evidence beside the role in force. `set-role` stores the
user's word, which wins over every cue and is audited (`auto` removes it), and places the run's
people again with their roles' heights as a new run, whose id it prints.
"""

from __future__ import annotations

import argparse

from clinic_app.cli._db import add_json, open_db
from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.skeleton import TrackRole

COLUMNS = ["track_id", "role", "suggested_role", "suggested_cue", "role_confidence",
           "confirmed", "frames_valid", "role_reason"]
HEADERS = ["track", "role", "suggested", "cue", "confidence", "confirmed", "frames", "evidence"]
ROLE_CHOICES = (*(r.value for r in TrackRole), "auto")


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("tracks", help="people tracked in a processing run and their roles")
    tsub = parser.add_subparsers(dest="tracks_command", metavar="ACTION", required=True)

    ls = tsub.add_parser("list", help="the tracks of a run")
    ls.add_argument("run_id", metavar="RUN_ID")
    add_json(ls)
    ls.set_defaults(handler=_list)

    role = tsub.add_parser("set-role", help="say who a tracked person is (auto: let the cues decide)")
    role.add_argument("run_id", metavar="RUN_ID")
    role.add_argument("track_id", metavar="TRACK_ID")
    role.add_argument("role", choices=ROLE_CHOICES)
    role.add_argument("--no-replace", action="store_true",
                      help="only store the role; do not place the run's people again with the "
                      "corrected heights")
    add_json(role)
    role.set_defaults(handler=_set_role)


def _number(text: str, what: str, hint: str) -> int:
    from clinic_app.domain.ids import MAX_ID

    try:
        value = int(str(text).strip())
    except ValueError:
        raise InvalidInput(f"A {what} is a number ({hint}), not {text!r}.") from None
    if not 0 <= value <= MAX_ID:
        raise InvalidInput(f"There is no {what} {value} ({hint}).")
    return value


def _print(args: argparse.Namespace, tracks: list) -> None:
    from clinic_app.cli._output import print_json, print_table, to_jsonable

    rows = [to_jsonable(t) | {"confirmed": t.confirmed} for t in tracks]
    if args.json:
        print_json(rows)
    else:
        print_table(rows, COLUMNS, HEADERS)


def _list(args: argparse.Namespace) -> int:
    from clinic_app.services import runs

    run_id = _number(args.run_id, "run id", "see `clinic-app process` or `recordings list`")
    _print(args, runs.tracks(open_db(args), run_id))
    return 0


def _set_role(args: argparse.Namespace) -> int:
    from clinic_app.services import runs

    run_id = _number(args.run_id, "run id", "see `clinic-app process` or `recordings list`")
    track_id = _number(args.track_id, "track id", f"see `clinic-app tracks list {run_id}`")
    role = None if args.role == "auto" else args.role
    track = runs.set_manual_role(open_db(args), run_id, track_id, role)
    new_run = None if args.no_replace else _replace(args, run_id)
    if args.json:
        from clinic_app.cli._output import print_json, to_jsonable

        print_json([to_jsonable(track) | {"confirmed": track.confirmed, "new_run_id": new_run}])
    else:
        what = f"set to {role} by hand" if role else "back to automatic"
        print(f"Run {run_id}, track {track_id}: role {what} (now {track.role}).")
        if new_run is not None:
            print(f"The people of run {run_id} are placed again with their roles' heights as "
                  f"run {new_run}; reports and review use it.")
    return 0


def _replace(args: argparse.Namespace, run_id: int) -> int | None:
    """A finished run's people placed again with their roles' heights (a new derived run);
    its id, or None for a run that is not finished (the role is used when it resumes)."""
    import sys

    from clinic_app.domain.processing import RunStatus
    from clinic_app.services import runs
    from clinic_app.services.replacement import replace_with_roles

    db = open_db(args)
    if runs.get_run(db, run_id).status is not RunStatus.DONE:
        print(f"Run {run_id} is not finished; the role is used when it is resumed.",
              file=sys.stderr)
        return None
    return replace_with_roles(db, run_id).id
