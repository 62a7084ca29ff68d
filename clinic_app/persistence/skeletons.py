"""Tracked people of a run and their skeleton series, chunk by chunk."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from sqlalchemy import delete, select, update
from sqlalchemy.orm import Session

from clinic_app.domain.errors import DatabaseError, InvalidInput, NotFound
from clinic_app.domain.skeleton import RoleCue, SkeletonSeries, TrackChunk, TrackInfo, TrackRole
from clinic_app.persistence import audit, bodies, codec, convert, frame_times
from clinic_app.persistence import models as m
from clinic_app.persistence.runs import resume_state_json, run_row

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database

#: Roles a track can be given, as stored (the domain's TrackRole).
TRACK_ROLES = tuple(r.value for r in TrackRole)


def _validated(chunk: TrackChunk, frame_start: int, frame_stop: int) -> codec.ChunkArrays:
    """The chunk's arrays as stored dtypes, or InvalidInput saying what is wrong with them."""
    arrays = codec.ChunkArrays(
        frames=np.asarray(chunk.frames, dtype=np.int32),
        joints_3d=np.asarray(chunk.joints_3d, dtype=np.float32),
        keypoints_2d=np.asarray(chunk.keypoints_2d, dtype=np.float32),
        confidences=np.asarray(chunk.confidences, dtype=np.float32),
        boxes=np.asarray(chunk.boxes, dtype=np.float32),
        valid=np.asarray(chunk.valid, dtype=bool),
    )
    try:
        n, _ = codec.check_shapes(arrays)
    except ValueError as exc:
        raise InvalidInput(
            "Track {track_id}'s skeleton chunk is malformed: {exc}; nothing was stored.",
            track_id=chunk.track_id, exc=exc
        ) from exc
    f = arrays.frames
    if n and (f[0] < frame_start or f[-1] >= frame_stop or np.any(np.diff(f) <= 0)):
        raise InvalidInput(
            "Track {track_id}'s frames must rise strictly within [{frame_start}, "
            "{frame_stop}); nothing was stored.",
            track_id=chunk.track_id, frame_start=frame_start, frame_stop=frame_stop
        )
    if chunk.role not in TRACK_ROLES:
        raise InvalidInput("Track role must be one of {track_roles}, not {role!r}.",
                           track_roles=', '.join(TRACK_ROLES), role=chunk.role)
    return arrays


class SkeletonRepository:
    """Tracked people of a run and their skeleton series, stored in chunks of frames."""

    def __init__(self, db: Database, *, codec_name: str = codec.CODEC_RAW) -> None:
        self.db = db
        self.codec_name = codec_name

    def commit_chunk(
        self,
        run_id: int,
        frame_start: int,
        frame_stop: int,
        tracks: Sequence[TrackChunk],
        resume_state: Mapping[str, Any] | None,
        frame_times_s: np.ndarray | None = None,
    ) -> None:
        """Store frames [frame_start, frame_stop) of every track and the run's progress, at once.

        `frame_times_s` (frame_stop - frame_start values, s, NaN where unknown), if given, are
        the container's times of those frames, stored in the same transaction.

        Refuses (DatabaseError, nothing stored) unless the run's frames_done == frame_start, so
        no frame is stored twice and none is skipped; a malformed track gives InvalidInput and
        nothing of the chunk is kept.
        """
        if frame_stop <= frame_start:
            raise InvalidInput("A chunk must cover at least one frame "
                               "({frame_start}..{frame_stop}).",
                               frame_start=frame_start, frame_stop=frame_stop)
        state = resume_state_json(resume_state)
        if frame_times_s is not None and np.asarray(frame_times_s).size != frame_stop - frame_start:
            raise InvalidInput("A chunk of frames {frame_start}..{frame_stop} needs "
                               "{frame_stop2} frame times, not {size}.",
                               frame_start=frame_start, frame_stop=frame_stop, frame_stop2=frame_stop - frame_start, size=np.asarray(frame_times_s).size)
        encoded = []
        for chunk in tracks:
            arrays = _validated(chunk, frame_start, frame_stop)
            body = None if chunk.filtered else bodies.check(chunk.body, arrays.n_frames,
                                                            chunk.track_id)
            encoded.append((chunk, arrays, codec.encode(arrays, self.codec_name),
                            None if body is None else bodies.encode(arrays.frames, body)))
        with self.db.session() as s:
            run = run_row(s, run_id, lock=True)
            if run.frames_done != frame_start:
                raise DatabaseError(
                    "Run {run_id} has {frames_done} frames stored, so the next chunk must "
                    "start there, not at frame {frame_start}; nothing was stored.",
                    run_id=run_id, frames_done=run.frames_done, frame_start=frame_start
                )
            existing = {
                t.track_id: t for t in s.scalars(select(m.TrackRow).where(m.TrackRow.run_id == run_id))
            }
            for chunk, arrays, payload, body_payload in encoded:
                row = existing.get(chunk.track_id)
                if row is None:
                    row = m.TrackRow(
                        run_id=run_id,
                        track_id=chunk.track_id,
                        convention=chunk.convention,
                        joint_count=arrays.n_joints,
                        frames_valid=0,
                        has_filtered=False,
                    )
                    s.add(row)
                    existing[chunk.track_id] = row
                elif row.joint_count != arrays.n_joints or row.convention != chunk.convention:
                    raise InvalidInput(
                        "Track {track_id} was stored as {convention} with {joint_count} "
                        "joints; this chunk has {convention2} with {n_joints}. Nothing was "
                        "stored.",
                        track_id=chunk.track_id, convention=row.convention, joint_count=row.joint_count, convention2=chunk.convention, n_joints=arrays.n_joints
                    )
                row.role = chunk.role
                row.role_cue = str(chunk.role_cue)
                if chunk.role_confidence is not None:
                    row.role_confidence = float(chunk.role_confidence)
                    row.role_reason = chunk.role_reason
                if chunk.filtered:
                    row.has_filtered = True
                else:
                    row.frames_valid = int(row.frames_valid or 0) + int(arrays.valid.sum())
                s.flush()
                s.add(
                    m.SkeletonChunkRow(
                        track_pk=row.id,
                        filtered=bool(chunk.filtered),
                        frame_start=frame_start,
                        n_frames=arrays.n_frames,
                        n_joints=arrays.n_joints,
                        dtype="float32",
                        codec=self.codec_name,
                        payload=payload,
                        body_scale=float(chunk.body_scale),
                        body_payload=body_payload,
                    )
                )
            if frame_times_s is not None:
                frame_times.add(s, run_id, frame_start, frame_times_s)
            run.frames_done = frame_stop
            run.resume_state = state

    def update_track_roles(self, run_id: int, roles: Mapping[int, tuple[Any, ...]]) -> None:
        """The automatic roles (track_id -> (role, cue) or (role, cue, confidence 0..1,
        reason)); a manual override still wins on read."""
        with self.db.session() as s:
            rows = {
                t.track_id: t for t in s.scalars(select(m.TrackRow).where(m.TrackRow.run_id == run_id))
            }
            for track_id, decision in roles.items():
                role, cue = decision[0], decision[1]
                if track_id not in rows:
                    raise NotFound("Run {run_id} has no track {track_id}.",
                                   run_id=run_id, track_id=track_id)
                if role not in TRACK_ROLES:
                    raise InvalidInput("Track role must be one of {track_roles}.",
                                       track_roles=', '.join(TRACK_ROLES))
                rows[track_id].role = role
                rows[track_id].role_cue = str(RoleCue(cue))
                if len(decision) >= 4 and decision[2] is not None:
                    rows[track_id].role_confidence = float(decision[2])
                    rows[track_id].role_reason = decision[3]

    def set_manual_role(self, run_id: int, track_id: int, role: str | None) -> TrackInfo:
        """The user's role for a track (None removes the override); audited for the child."""
        if role is not None and role not in TRACK_ROLES:
            raise InvalidInput("A person's role must be one of {track_roles}.",
                               track_roles=', '.join(TRACK_ROLES))
        with self.db.session() as s:
            row = self._track_row(s, run_id, track_id)
            before = convert.track(row)
            row.manual_role = role
            s.flush()
            after = convert.track(row)
            child_code = s.scalar(
                select(m.PatientRow.code)
                .join(m.SessionRow, m.SessionRow.child_id == m.PatientRow.id)
                .join(m.RecordingRow, m.RecordingRow.session_id == m.SessionRow.id)
                .join(m.RunRow, m.RunRow.recording_id == m.RecordingRow.id)
                .where(m.RunRow.id == run_id)
            )
            audit.record(
                s, entity="track_role", entity_id=row.id, action="update",
                patient_code=child_code, before=before, after=after,
            )
            return after

    def tracks(self, run_id: int) -> list[TrackInfo]:
        with self.db.session(write=False) as s:
            run_row(s, run_id)
            rows = s.scalars(
                select(m.TrackRow).where(m.TrackRow.run_id == run_id).order_by(m.TrackRow.track_id)
            )
            return [convert.track(r) for r in rows]

    def load_series(self, run_id: int, track_id: int, *, filtered: bool = False) -> SkeletonSeries:
        """One track's whole series, chunks concatenated in frame order."""
        with self.db.session(write=False) as s:
            row = self._track_row(s, run_id, track_id)
            return self._series(s, row, filtered)

    def load_run_series(self, run_id: int, *, filtered: bool = False) -> list[SkeletonSeries]:
        """Every track of a run (with filtered=True, those that have a filtered series)."""
        with self.db.session(write=False) as s:
            run_row(s, run_id)
            rows = s.scalars(
                select(m.TrackRow).where(m.TrackRow.run_id == run_id).order_by(m.TrackRow.track_id)
            ).all()
            return [self._series(s, r, filtered) for r in rows if r.has_filtered or not filtered]

    def bodies(self, run_id: int) -> dict[int, tuple[np.ndarray, np.ndarray]]:
        """track_id -> (frames (n,), rows (n, BODY_PARAMS + 4)) of every raw chunk that holds
        body parameters (persistence.bodies), frames in order; {} for a run without them."""
        out: dict[int, list[tuple[np.ndarray, np.ndarray]]] = {}
        with self.db.session() as s:
            rows = s.execute(
                select(m.TrackRow.track_id, m.SkeletonChunkRow.n_frames,
                       m.SkeletonChunkRow.body_payload)
                .join(m.SkeletonChunkRow, m.SkeletonChunkRow.track_pk == m.TrackRow.id)
                .where(m.TrackRow.run_id == run_id, m.SkeletonChunkRow.filtered.is_(False),
                       m.SkeletonChunkRow.body_payload.is_not(None))
                .order_by(m.TrackRow.track_id, m.SkeletonChunkRow.frame_start))
            for track_id, n, payload in rows:
                if payload is None:
                    continue
                out.setdefault(int(track_id), []).append(bodies.decode(payload, int(n)))
        return {tid: (np.concatenate([f for f, _ in parts]), np.concatenate([b for _, b in parts]))
                for tid, parts in out.items()}

    def frame_times(self, run_id: int) -> np.ndarray | None:
        """The container's time (s) of each stored frame of a run, indexed by frame (NaN where
        the file stated none); None for a run stored before times were kept."""
        with self.db.session(write=False) as s:
            return frame_times.load(s, run_id)

    def frame_times_missing(self, run_id: int) -> tuple[int, int]:
        """(frames whose container stated no time, frames with times stored) of a run."""
        with self.db.session(write=False) as s:
            return frame_times.missing(s, run_id)

    def delete_run(self, run_id: int) -> None:
        """A run, its tracks and all their chunks."""
        with self.db.session() as s:
            run_row(s, run_id)
            track_pks = select(m.TrackRow.id).where(m.TrackRow.run_id == run_id)
            s.execute(delete(m.SkeletonChunkRow).where(m.SkeletonChunkRow.track_pk.in_(track_pks)))
            s.execute(delete(m.TrackRow).where(m.TrackRow.run_id == run_id))
            frame_times.delete_for_runs(s, [run_id])
            s.execute(update(m.RecordingClaimRow).where(m.RecordingClaimRow.run_id == run_id)
                      .values(run_id=None))
            s.execute(delete(m.RunRow).where(m.RunRow.id == run_id))

    @staticmethod
    def _track_row(s: Session, run_id: int, track_id: int) -> m.TrackRow:
        row = s.scalars(
            select(m.TrackRow).where(m.TrackRow.run_id == run_id, m.TrackRow.track_id == track_id)
        ).one_or_none()
        if row is None:
            raise NotFound("Run {run_id} has no tracked person {track_id}.",
                           run_id=run_id, track_id=track_id)
        return row

    @staticmethod
    def _series(s: Session, row: m.TrackRow, filtered: bool) -> SkeletonSeries:
        fps = s.scalar(
            select(m.RecordingRow.fps)
            .join(m.RunRow, m.RunRow.recording_id == m.RecordingRow.id)
            .where(m.RunRow.id == row.run_id)
        )
        chunks = s.execute(
            select(
                m.SkeletonChunkRow.payload,
                m.SkeletonChunkRow.codec,
                m.SkeletonChunkRow.n_frames,
                m.SkeletonChunkRow.n_joints,
                m.SkeletonChunkRow.body_scale,
            )
            .where(m.SkeletonChunkRow.track_pk == row.id, m.SkeletonChunkRow.filtered == filtered)
            .order_by(m.SkeletonChunkRow.frame_start)
        ).all()
        try:
            if any(j != row.joint_count for _, _, _, j, _ in chunks):
                raise ValueError(f"a chunk's joint count differs from the track's "
                                 f"{row.joint_count}")
            arrays = codec.concatenate(
                [codec.decode(p, c, n, j) for p, c, n, j, _ in chunks], int(row.joint_count)
            )
            scale = np.concatenate(
                [np.full(n, 1.0 if k is None else k, np.float32) for _, _, n, _, k in chunks]
                or [np.zeros(0, np.float32)]
            )
            info = convert.track(row)
            times = frame_times.series_times(frame_times.load(s, row.run_id), arrays.frames,
                                             float(fps) if fps else 30.0)
        except (ValueError, TypeError, OverflowError) as exc:
            raise DatabaseError(
                "The stored skeletons of run {run_id}, person {track_id} are damaged and "
                "cannot be read; process the recording again to replace them (the video itself "
                "is untouched).", run_id=row.run_id, track_id=row.track_id, details=str(exc)) from None
        return SkeletonSeries(
            run_id=row.run_id,
            track_id=row.track_id,
            role=info.role,
            convention=row.convention,
            frames=arrays.frames.astype(np.int32, copy=False),
            joints_3d=arrays.joints_3d,
            keypoints_2d=arrays.keypoints_2d,
            confidences=arrays.confidences,
            boxes=arrays.boxes,
            valid=arrays.valid,
            fps=float(fps) if fps else 30.0,
            filtered=filtered,
            role_cue=info.role_cue,
            body_scale=scale,
            frame_times_s=times,
        )
