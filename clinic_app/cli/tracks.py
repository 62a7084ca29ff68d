"""`clinic-app tracks list|set-role`: the people tracked in a run and who they are.

A role is decided automatically per track (suit colour, then geometry, see clinic_app.pose.roles);
`set-role` stores the user's override, which wins over every cue and is audited; `auto` removes it.
"""

from __future__ import annotations

import argparse

from clinic_app.cli._db import add_json, open_db
from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.skeleton import TrackRole

COLUMNS = ["track_id", "role", "role_cue", "frames_valid", "manual_role", "convention"]
HEADERS = ["track", "role", "cue", "frames", "manual", "skeleton"]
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
    try:
        return int(str(text).strip())
    except ValueError:
        raise InvalidInput(f"A {what} is a number ({hint}), not {text!r}.") from None


def _print(args: argparse.Namespace, tracks: list) -> None:
    from clinic_app.cli._output import print_json, print_table, to_jsonable

    if args.json:
        print_json(tracks)
    else:
        print_table([to_jsonable(t) for t in tracks], COLUMNS, HEADERS)


def _list(args: argparse.Namespace) -> int:
    from clinic_app.persistence.skeletons import SkeletonRepository

    run_id = _number(args.run_id, "run id", "see `clinic-app process` or `recordings list`")
    _print(args, SkeletonRepository(open_db(args)).tracks(run_id))
    return 0


def _set_role(args: argparse.Namespace) -> int:
    from clinic_app.persistence.skeletons import SkeletonRepository

    run_id = _number(args.run_id, "run id", "see `clinic-app process` or `recordings list`")
    track_id = _number(args.track_id, "track id", f"see `clinic-app tracks list {run_id}`")
    role = None if args.role == "auto" else args.role
    repo = SkeletonRepository(open_db(args))
    repo.tracks(run_id)  # "There is no processing run N" before "run N has no track M"
    track = repo.set_manual_role(run_id, track_id, role)
    if args.json:
        _print(args, [track])
    else:
        what = f"set to {role} by hand" if role else "back to automatic"
        print(f"Run {run_id}, track {track_id}: role {what} (now {track.role}).")
    if not args.no_replace:
        _replace(args, run_id)
    return 0


def _replace(args: argparse.Namespace, run_id: int) -> None:
    """A finished run's people placed again with their roles' heights (a new derived run)."""
    import sys

    from clinic_app.domain.processing import RunStatus
    from clinic_app.persistence.runs import RunRepository
    from clinic_app.services.replacement import replace_with_roles

    db = open_db(args)
    if RunRepository(db).get_run(run_id).status is not RunStatus.DONE:
        print(f"Run {run_id} is not finished; the role is used when it is resumed.",
              file=sys.stderr)
        return
    new = replace_with_roles(db, run_id)
    print(f"The people of run {run_id} are placed again with their roles' heights as run "
          f"{new.id}; reports and review use it.", file=sys.stderr)
