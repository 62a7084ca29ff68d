"""Reference skeletons: read from a mocap, Kinect or triangulation file, stored beside a
recording (`clinic-app references import`), and handed to `clinic-app validate`.

Formats, by suffix (and content for .csv):
    .trc   Pose2Sim/OpenSim markers (OpenPose BODY_25B names, or any known joint set's names)
    .c3d   motion-capture points (ezc3d) named like one of the known joint sets
    .csv   Kinect v2 body CSV, or an OptiTrack Motive CSV (it starts with 'Format Version')
           whose take has a Motive skeleton (bones Hip, LThigh, LShin, LFoot, ...)
    .json  Azure Kinect Body Tracking JSON
    .bvh   the CMU skeleton (31 joints) or this application's own BVH export (15 joints)
A file is read whole and checked before anything is stored: a malformed one is refused with the
reader's sentence (which names the line or frame) and nothing is kept. A calibration given at
import moves the joints into the recording camera's frame once; without one, validate aligns
the reference to each estimate by a rigid fit.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from clinic_app.domain.errors import DuplicateError, InvalidInput
from clinic_app.domain.reference import ReferenceSeries

if TYPE_CHECKING:
    from clinic_app.persistence.database import Database

#: Joint sets a marker file's names are matched against, most specific first.
_MARKER_CONVENTIONS = ("body25b", "body25b_openpose", "blazepose33", "body25", "coco17",
                       "kinect_v2", "azure_kinect32", "cmu31", "common")
#: A Motive skeleton's bones (the part after 'Skeleton:') -> the common joint they start at.
MOTIVE_BONES = {
    "Hip": "pelvis", "Neck": "neck", "Head": "head",
    "LUArm": "left_shoulder", "RUArm": "right_shoulder", "LFArm": "left_elbow",
    "RFArm": "right_elbow", "LHand": "left_wrist", "RHand": "right_wrist",
    "LThigh": "left_hip", "RThigh": "right_hip", "LShin": "left_knee", "RShin": "right_knee",
    "LFoot": "left_ankle", "RFoot": "right_ankle",
}  # fmt: skip
#: The most frames x joints a reference may hold (4 hours at 120 Hz of 40 joints).
MAX_VALUES = 4 * 3600 * 120 * 40


@dataclass(frozen=True)
class Reference:
    """Reference joints (F, J, 3) metres in the camera frame (or its own, to be fitted)."""

    joints_m: np.ndarray
    convention: str
    times_s: np.ndarray
    in_camera_frame: bool
    source: str
    format: str = ""
    rate_hz: float = float("nan")


def _named_points(name: str, markers: tuple[str, ...], points: np.ndarray
                  ) -> tuple[np.ndarray, str]:
    """The points of the first known joint set all of whose names are among `markers`."""
    from clinic_app.geometry.conventions import get_convention

    for conv_name in _MARKER_CONVENTIONS:
        conv = get_convention(conv_name)
        if all(j in markers for j in conv.joints):
            return points[:, [markers.index(j) for j in conv.joints]], conv_name
    raise InvalidInput(
        "{name}'s markers are not a joint set this application knows (such as OpenPose "
        "BODY_25B as Pose2Sim writes it); its first markers are: {markers}.",
        name=name, markers=', '.join(markers[:6])
    )


def _motive(path: Path) -> tuple[np.ndarray, np.ndarray, float]:
    from clinic_app.geometry.conventions import COMMON_JOINTS
    from clinic_app.io.optitrack import read_motive_csv

    take = read_motive_csv(path)
    bones = {t.name.split(":")[-1]: t for t in take.tracks if t.kind == "Bone"}
    missing = [b for b in MOTIVE_BONES if b not in bones]
    if missing:
        raise InvalidInput(
            "{path_name} holds no Motive skeleton (no bone {missing!r}; it has {tracks} rigid "
            "bodies or markers): export the take with its skeleton's bones to use it as a "
            "reference.",
            path_name=path.name, missing=missing[0], tracks=len(take.tracks))
    by_joint = {joint: bones[b].position_m for b, joint in MOTIVE_BONES.items()}
    pts = np.stack([by_joint[j] for j in COMMON_JOINTS], 1)
    return pts, take.time_s - take.time_s[0], take.frame_rate


def _bvh(path: Path) -> tuple[np.ndarray, str, float]:
    from clinic_app.geometry.conventions import COMMON_JOINTS, get_convention
    from clinic_app.io.bvh import CMU_METRES_PER_UNIT, read_bvh
    from clinic_app.io.bvh_write import CM_PER_M

    motion = read_bvh(path)
    names = set(motion.joint_names)
    for conv_name, per_unit in (("cmu31", CMU_METRES_PER_UNIT), ("common", 1.0 / CM_PER_M)):
        joints = get_convention(conv_name).joints
        if set(joints) <= names:
            pts = motion.forward_kinematics(per_unit)
            order = [motion.joint_names.index(j) for j in joints]
            return pts[:, order], conv_name, motion.fps
    raise InvalidInput(
        "{path_name}'s skeleton is neither the CMU one (31 joints, Hips, LeftUpLeg...) nor "
        "this application's BVH export ({common_joints}...): its joints are {joint_names}...",
        path_name=path.name, common_joints=', '.join(COMMON_JOINTS[:3]), joint_names=', '.join(motion.joint_names[:5]))


def read_reference_file(path: Path, trc_axes: str = "pose2sim") -> Reference:
    """Any supported reference file in its own axes; InvalidInput with a sentence otherwise."""
    path = Path(path)
    suffix = path.suffix.lower()
    if not path.is_file():
        raise InvalidInput("The reference file {path} does not exist (or is a folder).", path=path)
    rate = float("nan")
    if suffix == ".trc":
        from clinic_app.io.trc import read_trc

        trc = read_trc(path)
        pts, convention = _named_points(path.name, trc.markers, trc.points)
        if trc_axes == "pose2sim":  # Pose2Sim writes Y up: X_world = Z, Y_world = X, Z_world = Y
            pts = pts[..., [2, 0, 1]]
        times, fmt, rate = trc.times_s - trc.times_s[0], "trc", trc.rate_hz
    elif suffix == ".c3d":
        from clinic_app.io.c3d import read_c3d

        c3d = read_c3d(path)
        pts, convention = _named_points(path.name, c3d.markers, c3d.points)
        times, fmt, rate = np.arange(len(pts)) / c3d.rate_hz, "c3d", c3d.rate_hz
    elif suffix == ".json":
        from clinic_app.io.azure_kinect import read_azure_kinect_json

        ak = read_azure_kinect_json(path)
        pts, convention, times, fmt = ak.main_body(), "azure_kinect32", ak.times_s, "azure_kinect"
    elif suffix == ".csv" and path.read_bytes()[:32].lstrip(b"\xef\xbb\xbf").startswith(
            b"Format Version"):
        pts, times, rate = _motive(path)
        convention, fmt = "common", "optitrack"
    elif suffix == ".csv":
        from clinic_app.io.kinect_v2 import read_kinect_v2_csv

        rec = read_kinect_v2_csv(path)
        pts, convention, fmt, rate = rec.to_opencv(tracked_only=True), "kinect_v2", "kinect_v2", \
            rec.fps
        times = np.arange(pts.shape[0]) / rec.fps
    elif suffix == ".bvh":
        pts, convention, rate = _bvh(path)
        times, fmt = np.arange(len(pts)) / rate, "bvh"
    else:
        raise InvalidInput(
            "{path_name}: a reference must be a TRC file (.trc), C3D (.c3d), Kinect v2 or "
            "OptiTrack Motive CSV (.csv), Azure Kinect Body Tracking JSON (.json) or BVH "
            "(.bvh).", path_name=path.name)
    pts = np.asarray(pts, dtype=np.float64)
    if pts.ndim != 3 or pts.shape[0] < 2 or not np.isfinite(pts).any():
        raise InvalidInput("{path_name} holds no usable frames (fewer than two, or no joint "
                           "ever seen).", path_name=path.name)
    if pts.shape[0] * pts.shape[1] > MAX_VALUES:
        raise InvalidInput("{path_name} is longer than a reference this application keeps "
                           "({shape} frames); cut it to the recording's length.",
                           path_name=path.name, shape=pts.shape[0])
    return Reference(pts, convention, np.asarray(times, dtype=np.float64), False, path.name,
                     fmt, float(rate) if rate == rate else float(len(pts) / max(times[-1], 1e-9)))


def load_reference(path: Path, *, calibration: Path | None = None, camera: str | None = None,
                   trc_axes: str = "pose2sim") -> Reference:
    """A reference file, moved into `camera`'s frame when a Pose2Sim calibration is given."""
    import dataclasses

    ref = read_reference_file(path, trc_axes)
    if calibration is None:
        return ref
    from clinic_app.io.pose2sim_calibration import read_pose2sim_calibration

    cams = read_pose2sim_calibration(calibration)
    if camera not in cams:
        raise InvalidInput(
            "{calibration_name} has no camera {camera!r}; it has {cams}.",
            calibration_name=Path(calibration).name, camera=camera, cams=', '.join(cams)
        )
    return dataclasses.replace(ref, joints_m=cams[camera].world_to_camera(ref.joints_m),
                               in_camera_frame=True)


def import_reference(db: Database, recording_id: int, path: Path, *,
                     calibration: Path | None = None, camera: str | None = None,
                     trc_axes: str = "pose2sim") -> ReferenceSeries:
    """Read, check and store a reference beside recording `recording_id` (all or nothing)."""
    from clinic_app.persistence.references import ReferenceRepository
    from clinic_app.services import records

    recording = records.get_recording(db, recording_id)
    if calibration is not None and not camera:
        raise InvalidInput("With --calibration, name the recording's camera (--camera cam_01).")
    ref = load_reference(Path(path), calibration=calibration, camera=camera, trc_axes=trc_axes)
    digest = hashlib.sha256(Path(path).read_bytes()).hexdigest()
    repo = ReferenceRepository(db)
    cam = camera if calibration is not None else None
    for other in repo.list(int(recording_id)):
        if other.source_sha256 == digest and other.camera_name == cam:
            raise DuplicateError("{source} is already stored for recording {recording_id} as "
                                 "reference {other_id}.",
                                 source=ref.source, recording_id=recording_id, other_id=other.id)
    info = ReferenceSeries(
        id=None, recording_id=int(recording.id or recording_id), source_name=ref.source,
        source_sha256=digest, format=ref.format, convention=ref.convention,
        rate_hz=ref.rate_hz, frame_count=int(ref.joints_m.shape[0]),
        joint_count=int(ref.joints_m.shape[1]), in_camera_frame=ref.in_camera_frame,
        camera_name=cam)
    return repo.add(info, ref.times_s, ref.joints_m)


def list_references(db: Database, recording_id: int | None = None) -> list[ReferenceSeries]:
    from clinic_app.persistence.references import ReferenceRepository
    from clinic_app.services import records

    if recording_id is not None:
        records.get_recording(db, recording_id)  # NotFound for an unknown recording
    return ReferenceRepository(db).list(recording_id)


def delete_reference(db: Database, reference_id: int) -> ReferenceSeries:
    from clinic_app.persistence.references import ReferenceRepository

    return ReferenceRepository(db).delete(reference_id)


def stored_reference(db: Database, recording_id: int, reference_id: int | None = None
                     ) -> Reference:
    """The stored reference `reference_id` of the recording, or its only one if not named."""
    from clinic_app.persistence.references import ReferenceRepository

    repo = ReferenceRepository(db)
    if reference_id is None:
        stored = list_references(db, recording_id)
        if not stored:
            raise InvalidInput(
                "Recording {recording_id} has no stored reference: give one with --reference "
                "FILE, or store one with `clinic-app references import`.",
                recording_id=recording_id)
        if len(stored) > 1:
            raise InvalidInput(
                "Recording {recording_id} has {stored} stored references ({stored2}); choose "
                "one with --reference-id.",
                recording_id=recording_id, stored=len(stored), stored2=', '.join(str(r.id) for r in stored))
        reference_id = stored[0].id
    info, times, joints = repo.load(int(reference_id or 0))
    if info.recording_id != int(recording_id):
        raise InvalidInput("Reference {info_id} belongs to recording {recording_id}, not to "
                           "recording {recording_id2}.",
                           info_id=info.id, recording_id=info.recording_id, recording_id2=recording_id)
    return Reference(joints, info.convention, times, info.in_camera_frame,
                     f"{info.source_name} (stored reference {info.id})", info.format,
                     info.rate_hz)
