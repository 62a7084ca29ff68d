"""Processing a session recording into the therapist's and the child's 3D skeleton series.

    frames (FrameSource, decoded ahead in its own thread)
      -> pose estimator (every person: box, 2D keypoints, root-relative 3D body, camera)
      -> Tracker (persistent ids, left/right swap repair) -> RoleAssigner (suit, geometry)
      -> placement (CRMH-p by default: f from each person's height on the session's date)
      -> raw and filtered TrackChunks committed one transaction at a time

Resumable: every commit stores, with the chunk, the state of the estimator, the tracker, the
role evidence and the filter (plain JSON). Calling again with the same backend, placement and
parameters after a cancel, a failure or a killed process continues from the last committed
frame, and gives the same stored series as a run that was never interrupted. A run records
the backend, the versions (backend, clinic_app, LiteRT) and every parameter in its
`parameters`, so that a result can be reproduced.
"""

from __future__ import annotations

import dataclasses
import logging
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from clinic_app.domain.errors import Cancelled, ClinicError, InvalidInput, RecordingError
from clinic_app.domain.ids import stored_id
from clinic_app.domain.patients import Role
from clinic_app.domain.placement import PlacementSpec, placement_method
from clinic_app.domain.processing import PlacementMethod, ProcessingRun, RunStatus
from clinic_app.domain.task import TaskContext
from clinic_app.io.decoding import DecodeOptions
from clinic_app.pose.factory import DEFAULT_BACKEND
from clinic_app.pose.filtering import FilterParams
from clinic_app.pose.roles import RoleParams
from clinic_app.pose.tracking import TrackerParams
from clinic_app.pose.video import analysis_step
from clinic_app.services.pipeline import Pipeline, RunContext
from clinic_app.services.run_failure import end_failed
from clinic_app.services.run_lock import RunLock, processing_lock

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database
    from clinic_app.pose.factory import BackendDescriptor, BackendRegistry
    from clinic_app.services.settings import AppSettings

log = logging.getLogger(__name__)

#: Frames per committed chunk: at most this much work (plus the swap look-ahead) is redone
#: after a crash. Roles are decided at each commit, so the first chunk's length is how much
#: evidence the first placement has.
DEFAULT_CHUNK_FRAMES = 240
STAGES = ("decode", "detect", "landmarks", "tracking", "placement", "database")
#: CPU seconds per thread of a run, also in `timings`: the frame reader's, the estimating
#: thread's (where the estimator runs ahead; its models' worker threads are not in it) and the
#: loop's (tracking, roles, placement, commits; and estimating where it runs in the loop)
THREAD_CPU = ("cpu decoding thread", "cpu estimating thread", "cpu loop thread")


def _versions(estimator: Any) -> dict[str, str]:
    from importlib.metadata import PackageNotFoundError, version

    from clinic_app import __version__

    out = {"clinic_app": __version__, "backend": str(estimator.version)}
    for dist in ("ai-edge-litert", "numpy", "opencv-python-headless", "av"):
        try:
            out[dist] = version(dist)
        except PackageNotFoundError:
            out[dist] = "absent"
    return out


def _triple(values: Any) -> tuple[int, int, int]:
    a, b, c = (int(v) for v in values)
    return a, b, c


@dataclass
class ProcessingOptions:
    """One processing request: everything that changes a run's result (it all goes into the
    run's parameters), plus where the model files are and where the GUI runs the job (which
    change nothing in the result, so they are not parameters).

    Built by `from_settings(settings, **changes)` and passed whole, from the CLI, the GUI and
    the processing child alike.
    """

    placement: PlacementMethod = PlacementMethod.CRMH_P
    backend: str = DEFAULT_BACKEND
    max_long_side: int | None = None  # px; None: full resolution
    max_frames: int | None = None  # process only frames [0, max_frames)
    #: analyse at most this many frames per second (every n-th frame of a faster recording;
    #: docs/measures.md says what each measure needs); None: every frame
    analysis_fps: float | None = None
    focal_px: float | None = None  # crmh only: the one focal length (default: camera fx)
    #: None/"auto": the best camera model known (services.camera_model); "paper": the paper's
    focal_model: str | None = None
    mu: float = 2.0
    tracker: TrackerParams = field(default_factory=TrackerParams)
    roles: RoleParams = field(default_factory=RoleParams)
    filter: FilterParams | None = field(default_factory=FilterParams)  # None: no filtered series
    #: seconds either side whose orientation votes on a left/right swap (also the look-ahead
    #: estimated past each chunk before it is committed)
    swap_window_s: float = 1.5
    estimator: dict[str, Any] = field(default_factory=dict)  # backend constructor options
    #: frames per committed chunk (roles are decided chunk by chunk, so it is a parameter)
    chunk_frames: int = DEFAULT_CHUNK_FRAMES
    #: how frames are decoded (io.decoding); whether the deblocking filter runs is a parameter
    decode: DecodeOptions = field(default_factory=DecodeOptions)
    #: run the estimator in its own thread, frames ahead of tracking, placement and commits
    #: (clinic_app.pose.ahead); how the work runs, not what it gives, so no run parameter.
    #: Off by default: on two cores the models' two XNNPACK threads and the frame reader keep
    #: both busy already, and ahead measured no faster (`bench pose --compare-ahead`)
    estimate_ahead: bool = False
    model_dir: str | None = None  # the model folder; None: the backend's default
    #: model files chosen one by one (name -> ChosenModelFile); the others from model_dir
    model_files: dict[str, Any] = field(default_factory=dict)
    runner: str = "process"  # GUI only: "process" (a child process) or "thread"

    @classmethod
    def from_settings(cls, settings: AppSettings, **changes: Any) -> ProcessingOptions:
        """The clinic's saved choices (backend, placement, processing size, suit colour, people
        limit, model folder, runner), then `changes`: a field named in `changes` (even as None)
        wins.

        Unknown names are refused (a typo must not silently fall back to the settings).
        """
        st = settings
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(changes) - known)
        if unknown:
            raise InvalidInput("Processing has no option {unknown!r}; known: {known}.",
                               unknown=unknown[0], known=', '.join(sorted(known)))
        base: dict[str, Any] = {
            "backend": st.backend,
            "placement": st.default_placement,
            "max_long_side": st.max_long_side_px or None,
            "roles": RoleParams(suit_hsv_low=_triple(st.suit.hsv_low),
                                suit_hsv_high=_triple(st.suit.hsv_high)),
            "estimator": {"max_people": st.max_people},
            "model_dir": st.model_dir or None,
            "model_files": dict(st.model_files),
            "runner": st.processing_runner,
        }
        opts = cls(**(base | changes))
        opts.placement = _placement(opts.placement)
        return opts


_placement = placement_method


def _heights(db: Database, session: Any) -> dict[str, float | None]:
    """Each role's height (m) on the session's date; the therapist's key only if one is set."""
    from clinic_app.services import records

    def on_date(patient_id: int) -> float | None:
        rec = records.height_on_date(db, patient_id, session.session_date)
        return None if rec is None else float(rec.height_m)

    out: dict[str, float | None] = {Role.CHILD.value: on_date(session.child_id)}
    if session.therapist_id is not None:
        out[Role.THERAPIST.value] = on_date(session.therapist_id)
    return out


def placement_spec(db: Database, recording: Any, opts: ProcessingOptions,
                   backend: BackendDescriptor | None = None) -> PlacementSpec:
    """How this recording's people will be placed: the options' method with the camera model
    and where it came from (services.camera_model: the camera's own model or intrinsics, else
    the people's self-calibration, else a default camera for the frame size)."""
    from clinic_app.services import records
    from clinic_app.services.camera_model import choose_camera_model

    camera = records.get_camera(db, recording.camera_id) if recording.camera_id else None
    choice = choose_camera_model(db, camera, int(recording.width), int(recording.height),
                                 backend=backend or opts.backend, focal_model=opts.focal_model)
    camera_json = choice.as_json()
    method = opts.placement
    if method is PlacementMethod.CRMH_P:
        focal_model, source = choice.focal_model, choice.source
        if focal_model is None:  # a backend of unknown body size: intrinsics imply no model
            from clinic_app.domain.errors import NotFound
            from clinic_app.domain.focal import PAPER_FOCAL_MODEL

            try:
                focal_model = records.active_focal_model(db, None)
            except NotFound:
                focal_model = PAPER_FOCAL_MODEL
            source = "general"
            camera_json["sentence"] += (
                f" The body size of the pose backend {opts.backend!r} is not known, so CRMH-p "
                f"uses the general focal model {focal_model.name!r} instead.")
        return PlacementSpec(method, mu=opts.mu, camera=camera_json, focal_model=focal_model,
                             focal_source=source,
                             calibrated=choice.calibrated and source != "general")
    if method is PlacementMethod.CRMH:
        focal_px = opts.focal_px
        if focal_px is None and choice.intrinsics is not None:
            focal_px = 0.5 * (choice.intrinsics.fx + choice.intrinsics.fy)
        return PlacementSpec(method, mu=opts.mu, camera=camera_json, focal_px=focal_px,
                             calibrated=choice.calibrated)
    return PlacementSpec(method, mu=opts.mu, camera=camera_json, intrinsics=choice.intrinsics,
                         calibrated=choice.calibrated)


def _placer(db: Database, recording: Any, opts: ProcessingOptions,
            backend: BackendDescriptor | None = None) -> tuple[Any, dict[str, Any]]:
    """The placer and the PlacementSpec's JSON that the run records."""
    from clinic_app.geometry.placement import placer_from_spec

    spec = placement_spec(db, recording, opts, backend)
    return placer_from_spec(spec), spec.to_json()


def run_parameters(opts: ProcessingOptions, estimator: Any, ctx: RunContext) -> dict[str, Any]:
    """The run's parameters: everything its result depends on, as plain JSON."""
    return {
        "versions": _versions(estimator),
        "estimator": dict(getattr(estimator, "parameters", {}) or {}) | dict(opts.estimator),
        "max_long_side": opts.max_long_side,
        "max_frames": opts.max_frames,
        "analysis_step": analysis_step(float(ctx.recording.fps), opts.analysis_fps),
        "placement": ctx.placer_info,
        "heights_m": ctx.heights,
        "tracker": opts.tracker.as_dict(),
        "roles": opts.roles.as_dict(),
        "filter": None if opts.filter is None else opts.filter.as_dict(),
        "swap_window_s": opts.swap_window_s,
        "decoding": _decoding(opts),
    }


def _decoding(opts: ProcessingOptions) -> dict[str, Any]:
    """What of the decoding changes the pixels: the decoder and the deblocking filter."""
    return {"decoder": opts.decode.decoder,
            "skip_loop_filter": bool(opts.decode.skip_loop_filter)}


def process_recording(
    db: Database,
    recording_id: int,
    *,
    options: ProcessingOptions | None = None,
    task: TaskContext | None = None,
    timings: dict[str, float] | None = None,
    again: bool = False,
    backends: BackendRegistry | None = None,
    chunk_frames: int | None = None,
) -> ProcessingRun:
    """Process one recording (or resume its unfinished run) and return the finished run.

    `options` is the whole request (ProcessingOptions.from_settings; without it, the saved
    settings); its backend is looked up in `backends` (the clinic's registry; default the
    process-wide one) and is the one that runs. A finished run with the same backend,
    placement and parameters is returned as it is, unless `again` asks for a new one.
    `chunk_frames`, if given, replaces the options' (roles are decided chunk by chunk, so it is
    one of the parameters).

    Raises Cancelled after marking the run cancelled when `task` is cancelled; RecordingError
    (its sentence also stored as the run's error) for a missing, changed, corrupt, truncated or
    unsupported video, with the chunks committed before it kept; ModelFilesMissing before any
    run is created. `timings` (if given) receives seconds per stage (see STAGES). A second
    processing of the same recording while one runs is refused (services.run_lock), and
    options out of range are refused before any run is created.
    """
    from clinic_app.pose.factory import BACKENDS

    if options is None:
        from clinic_app.services.settings import load_settings

        options = ProcessingOptions.from_settings(load_settings())
    opts = dataclasses.replace(options, placement=_placement(options.placement))
    if chunk_frames is not None:
        opts.chunk_frames = int(chunk_frames)
    chunk_frames = opts.chunk_frames
    backend = (backends if backends is not None else BACKENDS)[opts.backend]
    if chunk_frames < 1:
        raise InvalidInput("A chunk must hold at least one frame.")
    if not opts.swap_window_s > 0:
        raise InvalidInput("The left/right swap window must be longer than 0 seconds.")
    if opts.max_frames is not None and not 1 <= opts.max_frames <= 2**31 - 1:
        raise InvalidInput("The number of frames to process must be at least 1.")
    if opts.analysis_fps is not None and not 0 < opts.analysis_fps <= 1000:
        raise InvalidInput("The analysis rate must be more than 0 and at most 1000 frames per "
                           "second, not {analysis_fps:g}.",
                           analysis_fps=opts.analysis_fps)
    if opts.max_long_side is not None and not 160 <= opts.max_long_side <= 16384:
        raise InvalidInput("The processing size (long side) must be 160 to 16384 pixels, or 0 "
                           "for full resolution.")
    with processing_lock(db, int(recording_id)) as lock:
        return _process_locked(db, recording_id, opts, backend, task, chunk_frames, timings,
                               again, lock)


def _process_locked(db: Database, recording_id: int, opts: ProcessingOptions,
                    backend: BackendDescriptor, task: TaskContext | None, chunk_frames: int,
                    timings: dict[str, float] | None, again: bool,
                    lock: RunLock | None = None) -> ProcessingRun:
    """process_recording once the options are checked and the recording's lock is held."""
    from clinic_app.persistence.repositories import RunRepository
    from clinic_app.pose.video import FrameSource
    from clinic_app.services import records

    timings = timings if timings is not None else {}
    recording = records.get_recording(db, recording_id)
    session = records.get_session(db, recording.session_id)
    placer, placer_info = _placer(db, recording, opts, backend)
    # fitted: processed frame by frame as metric-height, then fitted from what was stored
    fit_after = opts.placement is PlacementMethod.FITTED
    if fit_after:
        opts.placement = PlacementMethod.METRIC_HEIGHT
        placer_info["method"] = PlacementMethod.METRIC_HEIGHT.value
    estimator = backend.create(opts.model_dir, model_files=opts.model_files, **opts.estimator)
    try:
        runs = RunRepository(db)
        ctx = RunContext(recording, session, _heights(db, session), {}, placer, placer_info)
        params = run_parameters(opts, estimator, ctx) | {"chunk_frames": int(chunk_frames)}
        if not again:
            finished = _finished_run(runs, recording, opts, params)
            if finished is not None:
                return _fitted(db, finished, task, timings) if fit_after else finished
        rec_id = stored_id(recording.id)
        run = runs.find_resumable_run(rec_id, opts.backend, opts.placement, params)
        if run is None:
            run = runs.create_run(rec_id, opts.backend, str(estimator.version),
                                  opts.placement, params)
        run_id = stored_id(run.id)
        ctx.manual = _manual_roles(db, run_id)
        run = runs.set_status(run_id, RunStatus.RUNNING)
        pipeline = Pipeline(db, run, ctx, opts, estimator, task, timings, chunk_frames)
        t0 = time.perf_counter()
        try:
            if run.frames_done > 0:
                state = runs.get_resume_state(run_id)
                if state is None:
                    raise InvalidInput("Run {run_id} has frames but no saved state; start a "
                                       "new run of this recording.",
                                       run_id=run.id)
                pipeline.restore(state)
            with FrameSource(recording.file_path, start_frame=run.frames_done,
                             max_long_side=opts.max_long_side, decode=opts.decode,
                             step=pipeline.step) as source:
                _check_same_file(recording, source)
                processed = pipeline.run_frames(source)
            timings["cpu decoding thread"] = timings.get("cpu decoding thread", 0.0) + source.cpu_s
        except Cancelled:
            runs.set_status(run_id, RunStatus.CANCELLED)
            raise
        except Exception as exc:
            error = end_failed(runs, run_id, exc, lock)
            if error is exc:
                raise
            raise error from exc
        elapsed = time.perf_counter() - t0
        fps = processed / elapsed if elapsed > 0 and processed else None
        run = runs.set_status(run_id, RunStatus.DONE, fps_measured=fps)
        if task is not None:
            task.progress(1.0, "Done: {frames} frames", frames=run.frames_done)
        return _fitted(db, run, task, timings) if fit_after else run
    finally:
        estimator.close()


def _fitted(db: Database, run: ProcessingRun, task: TaskContext | None,
            timings: dict[str, float]) -> ProcessingRun:
    """The fitted run derived from `run` (made now unless one is stored already)."""
    from clinic_app.persistence.repositories import RunRepository
    from clinic_app.services.fitting import fit_run

    for other in reversed(RunRepository(db).runs_for_recording(run.recording_id)):
        if other.parameters.get("fitted_from") == run.id and other.status is RunStatus.DONE:
            return other
    t0 = time.perf_counter()
    assert run.id is not None
    fitted = fit_run(db, run.id, task=task)
    timings["fit"] = timings.get("fit", 0.0) + time.perf_counter() - t0
    return fitted


def _finished_run(runs: Any, recording: Any, opts: ProcessingOptions,
                  params: dict[str, Any]) -> ProcessingRun | None:
    """The newest run with these settings that has every frame stored (marked done if it
    was killed between its last commit and being marked done)."""
    from clinic_app.persistence.repositories import parameters_key

    total = recording.frame_count if opts.max_frames is None else min(
        recording.frame_count, int(opts.max_frames))
    key = parameters_key(params)
    for run in reversed(runs.runs_for_recording(recording.id)):
        if (run.backend, run.placement) != (opts.backend, opts.placement):
            continue
        if parameters_key(run.parameters) != key:
            continue
        if run.status is RunStatus.DONE:
            return run
        if run.frames_done >= total and run.status is not RunStatus.FAILED:
            return runs.set_status(run.id, RunStatus.DONE)
    return None


def _check_same_file(recording: Any, source: Any) -> None:
    """The file must still be the one imported: a resumed run must not mix two videos."""
    from clinic_app.io.video import sha256_of

    info = source.info
    if (info.width, info.height) != (recording.width, recording.height) or (
        sha256_of(recording.file_path) != recording.sha256
    ):
        raise RecordingError(
            "{path_name} has changed since it was imported; import the file again as a new "
            "recording.", path_name=source.path.name
        )


def _manual_roles(db: Database, run_id: int) -> dict[int, str]:
    from clinic_app.persistence.repositories import SkeletonRepository

    return {t.track_id: t.manual_role for t in SkeletonRepository(db).tracks(run_id)
            if t.manual_role}


def process_session(
    db: Database,
    session_id: int,
    *,
    task: TaskContext | None = None,
    on_failure: Callable[[int, ClinicError], None] | None = None,
    **kwargs: Any,
) -> list[ProcessingRun]:
    """Process every recording of a session in turn; one bad file does not stop the others.

    Returns the runs (failed ones included). A cancel stops the whole session.
    """
    from clinic_app.persistence.repositories import RunRepository
    from clinic_app.services import records

    out: list[ProcessingRun] = []
    recs = records.list_recordings(db, session_id, include_archived=True)
    if not recs:
        raise InvalidInput("Session {session_id} has no recordings; import one first.",
                           session_id=session_id)
    for k, rec in enumerate(recs):
        rec_id = stored_id(rec.id)
        sub = None
        if task is not None:

            def forward(f: float, m: str, k: int = k, parent: TaskContext = task) -> None:
                parent.progress((k + f) / len(recs), "Recording {number} of {count}: {message}",
                                number=k + 1, count=len(recs), message=m)

            sub = TaskContext(on_progress=forward,
                              _cancel=task._cancel)  # one cancel flag for the whole session
        try:
            out.append(process_recording(db, rec_id, task=sub, **kwargs))
        except RecordingError as exc:
            if on_failure is not None:
                on_failure(rec_id, exc)
            failed = [r for r in RunRepository(db).runs_for_recording(rec_id)
                      if r.status is RunStatus.FAILED]
            if failed:
                out.append(failed[-1])
    return out


def nobody_found_warning(db: Database, run: ProcessingRun) -> str | None:
    """A sentence when a finished run found no person in any frame (a black, tiny or empty
    video): "done" alone would read as success."""
    from clinic_app.persistence.repositories import SkeletonRepository

    if run.id is None or run.status is not RunStatus.DONE:
        return None
    tracks = SkeletonRepository(db).tracks(run.id)
    if any(t.frames_valid > 0 for t in tracks):
        return None
    return (f"nobody was found in recording {run.recording_id} (run {run.id}, "
            f"{run.frames_done} frames): check that the video shows the child and the "
            "therapist in full and is not dark or tiny; there is nothing to measure or report.")

