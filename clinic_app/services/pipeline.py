"""The frame loop of a processing run: estimate, track, observe roles, place, commit chunks.

`clinic_app.services.processing` sets a run up (recording, heights, placer, resume) and hands
it to `Pipeline`, which owns the per-run components and their JSON resume state. A chunk is
cut only where no track is in a gap the filter may still fill (so chunked filtering equals
filtering the whole series), at most MAX_CUT_DELAY_FRAMES frames late, and committed only once
the frames of the swap repair's window beyond it have been estimated too (so chunked swap
repair equals repairing the whole series); the resume state is the one taken at the cut.
With ProcessingOptions.estimate_ahead the estimator runs in its own thread a few frames ahead
of this loop (clinic_app.pose.ahead); each frame then brings the estimator's state after it,
which is what a cut stores.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from clinic_app.domain.errors import InvalidInput, RecordingError
from clinic_app.domain.processing import ProcessingRun
from clinic_app.domain.skeleton import BODY_PARAMS, PersonFrame, TrackChunk, TrackRole
from clinic_app.domain.task import TaskContext
from clinic_app.pose.filtering import StreamFilter, gap_may_be_filled
from clinic_app.pose.roles import UNDECIDED, UNKNOWN_ROLE, RoleAssigner
from clinic_app.pose.swaps import SwapRepair
from clinic_app.pose.tracking import Tracker
from clinic_app.pose.video import analysis_step

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database

#: A chunk waits at most this many frames beyond chunk_frames for a short gap to close.
MAX_CUT_DELAY_FRAMES = 120



def _tid(person: PersonFrame) -> int:
    """The track id the tracker gave this person."""
    if person.track_id is None:
        raise ValueError("a person reached role or chunk handling without a track id")
    return int(person.track_id)

@dataclass
class RunContext:
    """What a run needs from the database, read once at the start."""

    recording: Any
    session: Any
    heights: dict[str, float | None]
    manual: dict[int, str]
    placer: Any
    placer_info: dict[str, Any]


def _to_original(person: PersonFrame, scale: float) -> PersonFrame:
    """A copy in pixels of the original frame (the weak-perspective camera is scale-free).

    A silhouette mask, if the backend made one, is dropped: it is not stored, and a chunk of
    full-frame masks would hold hundreds of megabytes.
    """
    changes: dict[str, Any] = {}
    if getattr(person, "segmentation", None) is not None:
        changes["segmentation"] = None
    if scale != 1.0:
        inv = 1.0 / scale
        changes["box_xyxy"] = np.asarray(person.box_xyxy, np.float64) * inv
        changes["keypoints_2d"] = np.asarray(person.keypoints_2d, np.float64) * inv
    return dataclasses.replace(person, **changes)


def _placed_body(person: PersonFrame, placed: np.ndarray) -> np.ndarray | None:
    """The person's body parameters, then the scale and translation that took their body's
    joints to `placed` (placed = scale * joints + translation, geometry.place_joints); None
    where the backend gave no body parameters or the frame was not placed."""
    if person.body_params is None:
        return None
    rel = np.asarray(person.joints_3d, np.float64)
    placed = np.asarray(placed, np.float64)
    out = np.full(BODY_PARAMS + 4, np.nan, dtype=np.float32)
    out[:BODY_PARAMS] = person.body_params
    if np.isfinite(rel).all() and np.isfinite(placed).all():
        rc, pc = rel - rel.mean(axis=0), placed - placed.mean(axis=0)
        scale = float((rc * pc).sum() / max((rc * rc).sum(), 1e-12))
        out[BODY_PARAMS] = scale
        out[BODY_PARAMS + 1:] = placed.mean(axis=0) - scale * rel.mean(axis=0)
    return out


def _body_rows(rows: list[np.ndarray | None]) -> np.ndarray | None:
    """(n, BODY_PARAMS + 4) of a track's frames (NaN where one has none), or None if none has."""
    if all(r is None for r in rows):
        return None
    blank = np.full(BODY_PARAMS + 4, np.nan, dtype=np.float32)
    return np.stack([blank if r is None else r for r in rows])


class Pipeline:
    """One invocation over a run: from its frames_done to the end (or max_frames)."""

    def __init__(self, db: Database, run: ProcessingRun, ctx: RunContext, opts: Any,
                 estimator: Any, task: TaskContext | None, timings: dict[str, float],
                 chunk_frames: int) -> None:
        from clinic_app.persistence.repositories import RunRepository, SkeletonRepository

        self.db, self.run, self.ctx, self.opts = db, run, ctx, opts
        assert run.id is not None
        self.run_id: int = run.id
        self.runs, self.skeletons = RunRepository(db), SkeletonRepository(db)
        self.estimator, self.task, self.timings = estimator, task, timings
        self.chunk_frames = chunk_frames
        fps = float(ctx.recording.fps)
        #: every step-th frame is analysed (ProcessingOptions.analysis_fps); frame indices stay
        #: the file's, so the tracker's, filter's and swap window's times are unchanged
        self.step = analysis_step(fps, getattr(opts, "analysis_fps", None))
        self.tracker = Tracker(fps=fps, params=opts.tracker, convention=estimator.convention)
        # the roles count frames observed: at fps / step of them per second
        self.roles = RoleAssigner(heights=ctx.heights, params=opts.roles, manual=ctx.manual,
                                  placer=ctx.placer, convention=estimator.convention,
                                  fps=fps / self.step)
        self.filter = StreamFilter(fps, opts.filter) if opts.filter is not None else None
        self.swaps = SwapRepair(convention=estimator.convention, fps=fps,
                                window_s=float(opts.swap_window_s))
        #: Frames estimated past a cut before it is committed (votes on left/right swaps).
        self.lookahead = self.swaps.window_frames
        self.pending: tuple[int, dict[str, Any]] | None = None  # (cut, loop state at the cut)
        #: the estimator's state after the frame this loop reached, where the estimator runs
        #: ahead of it (None: the estimator is where the loop is)
        self._estimator_state: dict[str, Any] | None = None
        self.stored_tracks: set[int] = set()
        self.buffer: list[tuple[int, list[PersonFrame]]] = []
        #: frame -> its container time (s; NaN where the file states none), until committed
        self.times: dict[int, float] = {}
        self.last_seen: dict[int, int] = {}  # track -> last frame present (buffer or before)
        #: track -> [first frame, statures (m) of its backend body in frames first..first+n):
        #: the body's own size, taken over the track's first `lookahead` frames, which every
        #: run has estimated before it commits the track's first chunk, wherever its chunks
        #: were cut (so a resumed run scales each body exactly as an uninterrupted one)
        self.statures: dict[int, list[Any]] = {}
        self.total = int(ctx.recording.frame_count)
        if opts.max_frames is not None:
            self.total = min(self.total, int(opts.max_frames))

    # -- resume state --------------------------------------------------------------------
    def _loop_state(self) -> dict[str, Any]:
        """What the frame loop has learnt so far (taken at a cut, before the look-ahead)."""
        estimator = self._estimator_state
        return {
            "estimator": self.estimator.get_state() if estimator is None else estimator,
            "tracker": self.tracker.get_state(),
            "roles": self.roles.get_state(),
            "last_seen": {str(k): v for k, v in self.last_seen.items()},
            "statures": {str(k): [v[0], list(v[1])] for k, v in self.statures.items()},
        }

    def state(self, next_frame: int, loop_state: dict[str, Any]) -> dict[str, Any]:
        return loop_state | {
            "version": 2, "next_frame": next_frame, "swaps": self.swaps.get_state(),
            "filter": None if self.filter is None else self.filter.get_state(),
            "stored_tracks": sorted(self.stored_tracks),
        }

    def restore(self, state: dict[str, Any]) -> None:
        if int(state.get("version", -1)) != 2 or int(state["next_frame"]) != self.run.frames_done:
            raise InvalidInput("Run {run_id}'s saved state does not match its stored frames; "
                               "start a new run of this recording.",
                               run_id=self.run.id)
        self.estimator.set_state(state["estimator"])
        self.tracker.set_state(state["tracker"])
        self.roles.set_state(state["roles"])
        self.swaps.set_state(state["swaps"])
        if self.filter is not None and state.get("filter") is not None:
            self.filter.set_state(state["filter"])
        self.stored_tracks = {int(t) for t in state["stored_tracks"]}
        self.last_seen = {int(k): int(v) for k, v in state["last_seen"].items()}
        self.statures = {int(k): [int(v[0]), [float(x) for x in v[1]]]
                         for k, v in state.get("statures", {}).items()}

    # -- the loop ------------------------------------------------------------------------
    def _add(self, stage: str, seconds: float) -> None:
        self.timings[stage] = self.timings.get(stage, 0.0) + seconds

    def _may_cut(self, next_frame: int) -> bool:
        length = next_frame - self.run.frames_done
        if length < self.chunk_frames:
            return False
        if self.filter is None or length >= self.chunk_frames + MAX_CUT_DELAY_FRAMES:
            return True
        gap = self.filter.max_gap_frames
        return not any(gap_may_be_filled(f, next_frame, gap) for f in self.last_seen.values())

    def run_frames(self, source: Any) -> int:
        """Process the source's frames; returns how many were processed in this call.

        With the options' `estimate_ahead` the estimator runs in its own thread a few frames
        ahead of this loop (clinic_app.pose.ahead); the results are the same either way.
        """
        from clinic_app.pose.ahead import EstimatesAhead, estimated_here

        t_est0 = dict(self.estimator.timings)
        timed = getattr(source, "timed", None)
        frames = timed(skipped=True) if timed is not None else ((i, None, f) for i, f in source)
        ahead = None
        if getattr(self.opts, "estimate_ahead", False):
            ahead = EstimatesAhead(frames, self.estimator, stop_at=self.total)
            items = iter(ahead)
        else:
            items = estimated_here(frames, self.estimator, self.total)
        cpu0 = time.thread_time()
        try:
            processed = self._loop(items, float(source.scale), ahead is not None)
        finally:
            if ahead is not None:
                ahead.close()
                self._add("cpu estimating thread", ahead.cpu_s)
            self._add("cpu loop thread", time.thread_time() - cpu0)
        if self.pending is not None:
            self.flush(*self.pending)
            self.pending = None
        if self.buffer:
            self.flush(self.buffer[-1][0] + 1, self._loop_state())
        for key, value in self.estimator.timings.items():
            self._add(key, value - t_est0.get(key, 0.0))
        return processed

    def _loop(self, items: Any, scale: float, ahead: bool) -> int:
        """The frames, estimated, through tracking and roles into chunks; "decode" is the time
        this loop waited for its next frame (for a decoded one, or an estimated one ahead)."""
        full_size = (int(self.ctx.recording.width), int(self.ctx.recording.height))
        processed = 0
        while True:
            if self.task is not None:
                self.task.check_cancelled()
            t0 = time.perf_counter()
            try:
                item = next(items)
            except StopIteration:
                break
            except RecordingError:
                # A damaged file: keep the complete chunk waiting for its look-ahead (the
                # frames after the damage will never come), then report the damage.
                if self.pending is not None:
                    self.flush(*self.pending)
                    self.pending = None
                raise
            index, frame = item.frame_index, item.frame
            # here, the wait includes the estimate, which is counted as its own stage
            self._add("decode", time.perf_counter() - t0 - (0.0 if ahead else item.seconds))
            if index >= self.total:
                break
            if frame is None:  # left out by the analysis step: only its time is kept
                self.times[index] = np.nan if item.time_s is None else float(item.time_s)
                continue
            self._estimator_state = item.state
            t2 = time.perf_counter()
            people = self.tracker.update(index, item.people or [], frame)
            self.roles.observe(people, frame, index)
            for p in people:
                self.last_seen[_tid(p)] = index
            self._observe_statures(index, people)
            originals = [_to_original(p, scale) for p in people]
            self.roles.observe_geometry(index, originals, full_size)
            self._add("tracking", time.perf_counter() - t2)
            self._add("estimate", item.seconds)
            self.buffer.append((index, originals))
            self.times[index] = np.nan if item.time_s is None else float(item.time_s)
            processed += 1
            if self.pending is None and self._may_cut(index + 1):
                self.pending = (index + 1, self._loop_state())
            if self.pending is not None and index + 1 >= self.pending[0] + self.lookahead:
                self.flush(*self.pending)
                self.pending = None
            if self.task is not None and processed % 5 == 0:
                self.task.progress(min(1.0, (index + 1) / self.total),
                                   "Frame {frame} of {total}", frame=index + 1, total=self.total)
        return processed

    def _observe_statures(self, index: int, people: list[PersonFrame]) -> None:
        from clinic_app.geometry.placement import body_statures_m

        n = max(1, int(self.lookahead))
        fresh = [p for p in people
                 if index < self.statures.setdefault(_tid(p), [index, []])[0] + n]
        if not fresh:
            return
        st = body_statures_m(np.stack([np.asarray(p.joints_3d, np.float64) for p in fresh]),
                             self.estimator.convention)
        for p, value in zip(fresh, st, strict=True):
            if np.isfinite(value):
                self.statures[_tid(p)][1].append(float(value))

    def body_stature(self, tid: int) -> float | None:
        """The backend body's own stature (m) of a track: the median over its first frames."""
        values = self.statures.get(tid, [0, []])[1]
        return float(np.median(values)) if values else None

    def flush(self, stop: int, loop_state: dict[str, Any]) -> None:
        """Place the buffered frames before `stop` with the roles known now and commit them as
        one chunk, with `loop_state` (taken when frame stop - 1 was done) as resume state.

        Buffered frames from `stop` on are the look-ahead: they vote on left/right swaps of
        the frames before them and stay buffered for the next chunk.
        """
        from clinic_app.geometry.placement import height_scale_for_stature, place_joints

        t0 = time.perf_counter()
        start = self.run.frames_done
        self.swaps.repair(self.buffer, until=stop)
        decided = self.roles.decide()
        per_track: dict[int, dict[str, list[Any]]] = {}
        size = (int(self.ctx.recording.width), int(self.ctx.recording.height))
        chunk = [(i, people) for i, people in self.buffer if i < stop]
        conv = self.estimator.convention

        def height_of(tid: int) -> float | None:
            role = decided[tid].role if tid in decided else UNKNOWN_ROLE
            return self.ctx.heights.get(role)

        # One factor per track: the person's own size (geometry.placement)
        scale = {tid: height_scale_for_stature(height_of(tid), self.body_stature(tid),
                                               placer=self.ctx.placer)
                 for tid in {_tid(p) for _, people in chunk for p in people}}
        for index, people in chunk:
            if not people:
                continue
            heights = [height_of(_tid(p)) for p in people]
            joints = place_joints(self.ctx.placer, people, heights, size,
                                  body_scale=[scale[_tid(p)] for p in people])
            for p, j in zip(people, joints, strict=True):
                d = per_track.setdefault(_tid(p), {k: [] for k in
                                         ("frames", "joints", "kp", "conf", "boxes", "body")})
                d["body"].append(_placed_body(p, j))
                d["frames"].append(index)
                d["joints"].append(j)
                d["kp"].append(np.asarray(p.keypoints_2d))
                d["conf"].append(np.asarray(p.confidences))
                d["boxes"].append(np.asarray(p.box_xyxy))
        chunks: list[TrackChunk] = []
        for tid in sorted(per_track):
            d = per_track[tid]
            decision = decided.get(tid, UNDECIDED)
            joints = np.stack(d["joints"]).astype(np.float32)
            raw = TrackChunk(
                track_id=tid, role=TrackRole(decision.role), role_cue=decision.cue,
                convention=conv,
                frames=np.asarray(d["frames"], np.int32), joints_3d=joints,
                keypoints_2d=np.stack(d["kp"]).astype(np.float32),
                confidences=np.stack(d["conf"]).astype(np.float32),
                boxes=np.stack(d["boxes"]).astype(np.float32),
                valid=np.isfinite(joints).all(axis=(1, 2)), body_scale=scale[tid],
                role_confidence=decision.confidence, role_reason=decision.reason,
                body=_body_rows(d["body"]),
            )
            chunks.append(raw)
            if self.filter is not None:
                filtered = self.filter.filter_track(raw, first_frame=start)
                if filtered is not None:
                    chunks.append(filtered)
        self._add("placement", time.perf_counter() - t0)
        t1 = time.perf_counter()
        self.stored_tracks |= set(per_track)
        times = np.array([self.times.get(i, np.nan) for i in range(start, stop)])
        self.skeletons.commit_chunk(self.run_id, start, stop, chunks,
                                    self.state(stop, loop_state), times)
        self.times = {i: t for i, t in self.times.items() if i >= stop}
        earlier = {t: decided[t] for t in self.stored_tracks - set(per_track) if t in decided}
        if earlier:  # roles learnt since those tracks were last stored
            self.skeletons.update_track_roles(self.run_id, earlier)
        self.run = dataclasses.replace(self.run, frames_done=stop)
        self.buffer = [(i, people) for i, people in self.buffer if i >= stop]
        self._add("database", time.perf_counter() - t1)
        if self.task is not None:
            # The fraction is of frames estimated (never going back); the message says what is
            # saved, which trails by the look-ahead.
            done = self.buffer[-1][0] + 1 if self.buffer else stop
            self.task.progress(min(1.0, done / self.total), "Saved frames up to {stop}",
                               stop=stop)
