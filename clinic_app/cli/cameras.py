"""`clinic-app cameras add|list|show|self-calibrate`: the cameras that film sessions, their
intrinsics, and a calibration estimated from the people of known height they filmed.

Intrinsics (px) are typed in, read from a Pose2Sim calibration.toml, or computed by OpenCV from
photos of a printed checkerboard. They serve the metric-height placement and give CRMH-p a
focal model for the camera (`clinic-app focal derive`, or automatically while processing).
"""

from __future__ import annotations

import argparse

from clinic_app.cli._db import add_json, open_db
from clinic_app.domain.camera_kinds import CAMERA_KINDS, DEFAULT_CAMERA_KIND
from clinic_app.domain.errors import InvalidInput

COLUMNS = ["id", "name", "kind", "size", "fx", "fy", "cx", "cy", "intrinsics_size",
           "calibration", "distortion"]
HEADERS = ["id", "name", "kind", "image (px)", "fx", "fy", "cx", "cy", "calibrated at",
           "calibration", "distortion"]


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("cameras", help="cameras and their intrinsics")
    csub = parser.add_subparsers(dest="cameras_command", metavar="ACTION", required=True)

    add = csub.add_parser(
        "add", help="register a camera, with intrinsics typed in, from Pose2Sim or a checkerboard")
    add.add_argument("name", help="the camera's name, e.g. 'room 2 webcam'")
    add.add_argument("--size", metavar="WxH", help="image size in px, e.g. 1920x1080")
    for name in ("fx", "fy", "cx", "cy"):
        add.add_argument(f"--{name}", type=float, metavar="PX", help=f"intrinsic {name} in px")
    add.add_argument("--from-pose2sim", metavar="FILE", help="a Pose2Sim calibration.toml")
    add.add_argument("--camera", metavar="CAM", help="which camera of that file, e.g. cam_01")
    add.add_argument("--checkerboard", nargs="+", metavar="IMG",
                     help="three or more photos of a printed checkerboard taken with the camera")
    add.add_argument("--board", default="9x6", metavar="COLSxROWS",
                     help="the board's inner corners (default 9x6)")
    add.add_argument("--square-mm", type=float, default=25.0, help="square size in mm (default 25)")
    add.add_argument("--kind", choices=sorted(CAMERA_KINDS), default=None,
                     help="what kind of camera (its field of view while uncalibrated; "
                     f"default {DEFAULT_CAMERA_KIND})")
    add_json(add)
    add.set_defaults(handler=_add)

    ls = csub.add_parser("list", help="list cameras")
    add_json(ls)
    ls.set_defaults(handler=_list)

    selfcal = csub.add_parser(
        "self-calibrate",
        help="estimate the camera's focal length, height and tilt from the people of known "
        "height in its processed recordings, and place their runs again with it")
    selfcal.add_argument("camera", help="name or id")
    selfcal.add_argument("--no-replace", action="store_true",
                         help="store the calibration only; do not place the runs again")
    selfcal.add_argument("--bootstrap", type=int, default=40, metavar="N",
                         help="bootstrap resamples for the uncertainty (default 40)")
    add_json(selfcal)
    selfcal.set_defaults(handler=_self_calibrate)

    show = csub.add_parser("show", help="a camera with its focal models")
    show.add_argument("camera", help="name or id")
    add_json(show)
    show.set_defaults(handler=_show)


def _pair(text: str, what: str, example: str) -> tuple[int, int]:
    parts = str(text).lower().replace(" ", "").split("x")
    try:
        a, b = (int(p) for p in parts)
    except ValueError:
        raise InvalidInput(f"Write the {what} as two whole numbers like {example}, not {text!r}.") from None
    if a <= 0 or b <= 0:
        raise InvalidInput(f"The {what} must be positive, not {text!r}.")
    return a, b


def _row(camera) -> dict:
    k = camera.intrinsics
    return {
        "id": camera.id,
        "name": camera.name,
        "size": f"{camera.width}x{camera.height}" if camera.width and camera.height else None,
        "fx": k.fx if k else None,
        "fy": k.fy if k else None,
        "cx": k.cx if k else None,
        "cy": k.cy if k else None,
        "intrinsics_size": f"{k.width}x{k.height}" if k else None,
        "kind": camera.kind,
        "calibration": camera.calibration_source,
        "distortion": " ".join(f"{d:.4g}" for d in camera.distortion) if camera.distortion else None,
    }


def _intrinsics(args: argparse.Namespace):
    """(intrinsics, distortion, image size, a line on where they came from) from the options."""
    from clinic_app.services import calibration

    typed = [getattr(args, n) for n in ("fx", "fy", "cx", "cy")]
    sources = sum([any(v is not None for v in typed), bool(args.from_pose2sim),
                   bool(args.checkerboard)])
    if sources > 1:
        raise InvalidInput(
            "Give the intrinsics one way: --fx/--fy/--cx/--cy, --from-pose2sim or --checkerboard.")
    size = _pair(args.size, "image size", "1920x1080") if args.size else None
    if args.camera and not args.from_pose2sim:
        raise InvalidInput("--camera picks a camera of a --from-pose2sim file; give the file too.")
    if any(v is not None for v in typed):
        if any(v is None for v in typed) or size is None:
            raise InvalidInput("Typed intrinsics need all of --fx, --fy, --cx, --cy and --size WxH.")
        fx, fy, cx, cy = typed
        return calibration.intrinsics_by_hand(fx, fy, cx, cy, *size), None, size, "typed in"
    if args.from_pose2sim:
        from clinic_app.io.pose2sim_calibration import read_pose2sim_calibration

        cams = read_pose2sim_calibration(args.from_pose2sim)
        if args.camera is None and len(cams) > 1:
            raise InvalidInput(
                f"The file describes {len(cams)} cameras ({', '.join(cams)}); choose one with --camera.")
        key = args.camera or next(iter(cams))
        if key not in cams:
            raise InvalidInput(
                f"The file has no camera {key!r}; it has {', '.join(cams)}.")
        cal = cams[key]
        k = cal.intrinsics
        return k, cal.distortion, size or (k.width, k.height), f"{key} of {args.from_pose2sim}"
    if args.checkerboard:
        cols, rows = _pair(args.board, "board's inner corners", "9x6")
        if not args.square_mm > 0:
            raise InvalidInput("The checkerboard's square size must be a positive number of mm.")
        result = calibration.checkerboard_intrinsics(args.checkerboard, (cols, rows),
                                                     args.square_mm / 1000.0)
        k = result.intrinsics
        return (k, result.distortion, size or (k.width, k.height),
                f"checkerboard in {result.images_used} photos, RMS {result.rms_px:.2f} px")
    return None, None, size, None


def _add(args: argparse.Namespace) -> int:
    from clinic_app.services import records

    intrinsics, distortion, size, source = _intrinsics(args)
    camera = records.add_camera(
        open_db(args), args.name,
        width=size[0] if size else None, height=size[1] if size else None,
        intrinsics=intrinsics, distortion=distortion, kind=args.kind,
        calibration_source=("checkerboard" if args.checkerboard
                            else "pose2sim" if args.from_pose2sim else "manual"),
    )
    if args.json:
        from clinic_app.cli._output import print_json

        print_json(camera)
    else:
        how = f" with intrinsics ({source})" if source else " without intrinsics"
        print(f"Added camera {camera.id} {camera.name!r}{how}.")
    return 0


def _self_calibrate(args: argparse.Namespace) -> int:
    from clinic_app.cli._output import print_json
    from clinic_app.services.camera_calibration import calibrate_camera_from_people

    result = calibrate_camera_from_people(open_db(args), args.camera,
                                          replace=not args.no_replace, bootstrap=args.bootstrap)
    if args.json:
        print_json({"camera": result.camera, "runs_used": result.runs_used,
                    "replaced": result.replaced})
        return 0
    p = result.pose
    print(f"Camera {result.camera.name!r} calibrated from the people's heights "
          f"({p.n_observations} standing frames of {len(result.runs_used)} run(s)):")
    print(f"  focal length {p.focal_px:.0f} ± {p.focal_sd_px:.0f} px, camera {p.height_m:.2f} ± "
          f"{p.height_sd_m:.2f} m above the floor, tilted {p.pitch_deg:.1f} ± "
          f"{p.pitch_sd_deg:.1f}° down, rolled {p.roll_deg:.1f} ± {p.roll_sd_deg:.1f}°")
    if p.prior_decided:
        print("  Warning: the people did not narrow the focal length (a nearly level camera, "
              "or people filmed at one distance only), so the default camera's focal length "
              "for its kind is kept. Calibrate it with a checkerboard for better distances.")
    for run in result.replaced:
        print(f"  recording {run.recording_id}: placed again as run {run.id}")
    return 0


def _list(args: argparse.Namespace) -> int:
    from clinic_app.cli._output import print_json, print_table
    from clinic_app.services import records

    cameras = records.list_cameras(open_db(args))
    if args.json:
        print_json(cameras)
    else:
        print_table([_row(c) for c in cameras], COLUMNS, HEADERS)
    return 0


def _show(args: argparse.Namespace) -> int:
    from clinic_app.cli._output import print_json, print_table, to_jsonable
    from clinic_app.cli.focal import COLUMNS as FOCAL_COLUMNS
    from clinic_app.cli.focal import HEADERS as FOCAL_HEADERS
    from clinic_app.services import records

    db = open_db(args)
    camera = records.get_camera(db, args.camera)
    models = [m for m in records.list_focal_models(db) if m.camera_id == camera.id]
    if args.json:
        print_json({"camera": camera, "focal_models": models})
        return 0
    print_table([_row(camera)], COLUMNS, HEADERS)
    print("\nfocal models:")
    print_table([to_jsonable(m) for m in models], FOCAL_COLUMNS, FOCAL_HEADERS,
                empty="(none: CRMH-p uses the model its intrinsics imply, else the general one)")
    return 0
