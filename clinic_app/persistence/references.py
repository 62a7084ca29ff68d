"""Reference series rows: stored, listed, loaded (payload checked before it is decoded), deleted.

The payload is plain little-endian arrays, zlib-compressed (models.ReferenceSeriesRow), never
pickle; its decompressed size is known from the row's counts and bounded by it, so a crafted
row cannot make a reader allocate more than the arrays it claims to hold.
"""

from __future__ import annotations

import zlib
from typing import TYPE_CHECKING

import numpy as np
from sqlalchemy import select
from sqlalchemy.orm import Session

from clinic_app.domain.errors import DatabaseError, NotFound
from clinic_app.domain.reference import ReferenceSeries
from clinic_app.persistence import models as m

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database

#: The largest reference payload read back (decompressed bytes): 4 hours at 120 Hz of 40 joints.
MAX_PAYLOAD_BYTES = 4 * 3600 * 120 * (8 + 40 * 12)


def encode(times_s: np.ndarray, joints_m: np.ndarray) -> bytes:
    times = np.ascontiguousarray(times_s, dtype="<f8")
    joints = np.ascontiguousarray(joints_m, dtype="<f4")
    return zlib.compress(times.tobytes() + joints.tobytes(), 6)


def decode(payload: bytes, frames: int, joints: int) -> tuple[np.ndarray, np.ndarray]:
    """(times (F,), joints (F, J, 3)); DatabaseError if the payload is not what the row says."""
    want = frames * 8 + frames * joints * 12
    if frames < 1 or joints < 1 or want > MAX_PAYLOAD_BYTES:
        raise DatabaseError("A stored reference claims {frames} frames of {joints} joints, "
                            "which this application does not read; import it again.",
                            frames=frames, joints=joints)
    try:
        inflater = zlib.decompressobj()
        raw = inflater.decompress(payload, want + 1)
    except zlib.error as exc:
        raise DatabaseError("A stored reference is damaged; delete it and import it again.",
                            details=str(exc)) from exc
    if len(raw) != want or inflater.unconsumed_tail:
        raise DatabaseError("A stored reference is damaged (its size does not match); delete "
                            "it and import it again.")
    times = np.frombuffer(raw, dtype="<f8", count=frames).astype(np.float64)
    pts = np.frombuffer(raw, dtype="<f4", offset=frames * 8).reshape(frames, joints, 3)
    return times, pts.astype(np.float64)


def _info(row: m.ReferenceSeriesRow) -> ReferenceSeries:
    return ReferenceSeries(
        id=row.id, recording_id=row.recording_id, source_name=row.source_name,
        source_sha256=row.source_sha256, format=row.format, convention=row.convention,
        rate_hz=float(row.rate_hz), frame_count=int(row.frame_count),
        joint_count=int(row.joint_count), in_camera_frame=bool(row.in_camera_frame),
        camera_name=row.camera_name, imported_at=row.imported_at)


class ReferenceRepository:
    def __init__(self, db: Database) -> None:
        self.db = db

    def add(self, info: ReferenceSeries, times_s: np.ndarray, joints_m: np.ndarray
            ) -> ReferenceSeries:
        """Store one series in one transaction (all of it, or nothing)."""
        with self.db.session() as s:
            row = m.ReferenceSeriesRow(
                recording_id=info.recording_id, source_name=info.source_name[:255],
                source_sha256=info.source_sha256, format=info.format,
                convention=info.convention, rate_hz=float(info.rate_hz),
                frame_count=int(joints_m.shape[0]), joint_count=int(joints_m.shape[1]),
                in_camera_frame=bool(info.in_camera_frame), camera_name=info.camera_name,
                payload=encode(times_s, joints_m))
            s.add(row)
            s.flush()
            return _info(row)

    def list(self, recording_id: int | None = None) -> list[ReferenceSeries]:
        stmt = select(m.ReferenceSeriesRow).order_by(m.ReferenceSeriesRow.id)
        if recording_id is not None:
            stmt = stmt.where(m.ReferenceSeriesRow.recording_id == recording_id)
        with self.db.session(write=False) as s:
            return [_info(r) for r in s.scalars(stmt)]

    def _row(self, s: Session, reference_id: int) -> m.ReferenceSeriesRow:
        row = s.get(m.ReferenceSeriesRow, int(reference_id))
        if row is None:
            raise NotFound("There is no stored reference {reference_id}; see `clinic-app "
                           "references list`.",
                           reference_id=reference_id)
        return row

    def load(self, reference_id: int) -> tuple[ReferenceSeries, np.ndarray, np.ndarray]:
        """(info, times (F,) s, joints (F, J, 3) m)."""
        with self.db.session(write=False) as s:
            row = self._row(s, reference_id)
            times, joints = decode(row.payload, int(row.frame_count), int(row.joint_count))
            return _info(row), times, joints

    def delete(self, reference_id: int) -> ReferenceSeries:
        with self.db.session() as s:
            row = self._row(s, reference_id)
            info = _info(row)
            s.delete(row)
            return info
