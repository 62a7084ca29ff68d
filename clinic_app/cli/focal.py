"""`clinic-app focal list|show|activate|derive|fit`: CRMH-p's focal models f = slope h + intercept.

`derive` turns a camera's intrinsics into the model for the bundled pose backend's body;
`fit` runs the paper's weighted RANSAC (sec. II-B) on a CSV of calibration samples.
"""

from __future__ import annotations

import argparse

from clinic_app.cli._db import add_json, open_clinic, open_db

COLUMNS = ["id", "name", "camera_id", "slope", "intercept", "r2", "sample_count", "fit_method",
           "active"]
HEADERS = ["id", "name", "camera", "slope (px/m)", "intercept (px)", "R^2", "samples", "method",
           "active"]


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("focal", help="CRMH-p focal models: list, derive, fit, activate")
    fsub = parser.add_subparsers(dest="focal_command", metavar="ACTION", required=True)

    ls = fsub.add_parser("list", help="list focal models")
    add_json(ls)
    ls.set_defaults(handler=_list)

    show = fsub.add_parser("show", help="one focal model")
    show.add_argument("model_id", metavar="ID")
    add_json(show)
    show.set_defaults(handler=_show)

    act = fsub.add_parser("activate", help="use this model for its camera (or for every camera)")
    act.add_argument("model_id", metavar="ID")
    add_json(act)
    act.set_defaults(handler=_activate)

    der = fsub.add_parser("derive", help="the model a camera's intrinsics imply (stored, active)")
    der.add_argument("camera", help="camera name or id")
    der.add_argument("--backend", default=None,
                     help="pose backend (default: the settings', blazepose)")
    der.add_argument("--inactive", action="store_true", help="store it without activating it")
    add_json(der)
    der.set_defaults(handler=_derive)

    fit = fsub.add_parser("fit", help="fit a model to calibration samples (CSV)")
    fit.add_argument("samples", metavar="SAMPLES.csv",
                     help="columns height_m, depth_m, focal_px (or height_m, depth_m, s, box_size_px)")
    fit.add_argument("--name", required=True, help="a name, e.g. the camera and the date")
    fit.add_argument("--camera", metavar="C", help="the camera it is for (default: every camera)")
    fit.add_argument("--loss", choices=["weighted", "plain"], default="weighted",
                     help="RANSAC consensus: the paper's weighted sum of squares (default) or plain")
    fit.add_argument("--inactive", action="store_true", help="store it without activating it")
    add_json(fit)
    fit.set_defaults(handler=_fit)


def _print_models(args: argparse.Namespace, models: list) -> None:
    from clinic_app.cli._output import print_json, print_table, to_jsonable

    if args.json:
        print_json(models)
    else:
        print_table([to_jsonable(m) for m in models], COLUMNS, HEADERS)


def _list(args: argparse.Namespace) -> int:
    from clinic_app.services import focal

    _print_models(args, list(focal.list_focal_models(open_db(args))))
    return 0


def _show(args: argparse.Namespace) -> int:
    from clinic_app.services import focal

    _print_models(args, [focal.get_focal_model(open_db(args), args.model_id)])
    return 0


def _activate(args: argparse.Namespace) -> int:
    from clinic_app.services import focal

    model = focal.activate_focal_model(open_db(args), args.model_id)
    if args.json:
        _print_models(args, [model])
    else:
        scope = f"camera {model.camera_id}" if model.camera_id is not None else "every camera"
        print(f"Focal model {model.id} {model.name!r} is now active for {scope}.")
    return 0


def _derive(args: argparse.Namespace) -> int:
    from clinic_app.services import focal

    clinic = open_clinic(args)
    descriptor = clinic.backends[args.backend or clinic.settings.backend]
    model = focal.derive_focal_model(clinic.db, args.camera, backend=descriptor,
                                     activate=not args.inactive)
    if args.json:
        _print_models(args, [model])
    else:
        print(f"Stored focal model {model.id} {model.name!r}: f = {model.slope:.2f} px/m x height "
              f"+ {model.intercept:.2f} px{' (active)' if model.active else ''}.")
    return 0


def _fit(args: argparse.Namespace) -> int:
    from clinic_app.cli._output import print_json, print_table
    from clinic_app.services import focal

    samples = focal.read_samples_csv(args.samples)
    db = open_db(args)
    model, fit = focal.fit_focal_model_from_samples(
        db, samples, name=args.name, camera=args.camera, loss=args.loss,
        activate=not args.inactive)
    rows = [
        {"sample": s.label, "height_m": s.height_m, "depth_m": s.depth_m, "focal_px": s.focal_px,
         "residual_px": float(r), "inlier": bool(i)}
        for s, r, i in zip(samples, fit.residuals, fit.inliers, strict=True)
    ]
    if args.json:
        print_json({"model": model, "slope": fit.slope, "intercept": fit.intercept, "r2": fit.r2,
                    "inliers": fit.n_inliers, "loss": fit.loss_name, "samples": rows})
        return 0
    print(f"Stored focal model {model.id} {model.name!r}{' (active)' if model.active else ''}:")
    print(f"  f = {fit.slope:.2f} px/m x height + {fit.intercept:.2f} px   R^2 {fit.r2:.4f}   "
          f"inliers {fit.n_inliers} of {fit.n_samples} ({fit.loss_name} loss)")
    print()
    print_table(rows, ["sample", "height_m", "depth_m", "focal_px", "residual_px", "inlier"],
                ["sample", "height (m)", "depth (m)", "f (px)", "residual (px)", "inlier"])
    return 0
