"""Skeletons as plain data: what an estimator sees in one frame, and stored series per track.

Coordinates: metres, OpenCV camera frame (x right, y down, z forward); 2D in pixels of the
original video frame. Joint order follows the named convention (see clinic_app.geometry).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np

from clinic_app.domain.errors import InvalidInput

#: SMPL's parameters as a backend hands them on: 24 rotation matrices (9 each) and 10 betas.
BODY_PARAMS = 24 * 9 + 10


class TrackRole(enum.StrEnum):
    """Who a tracked person is in a run: the patients' roles, a bystander, or not yet decided.

    A string enum, so stored values and JSON stay the plain words ("child", ...).
    """

    CHILD = "child"
    THERAPIST = "therapist"
    OTHER = "other"  # someone else in view: a parent, a second adult, a bystander
    NOT_A_PERSON = "not-a-person"  # the detector's mistake: a robot, a chair, a poster
    UNKNOWN = "unknown"  # no cue decided, nobody said

    @classmethod
    def parse(cls, value: object) -> TrackRole:
        """`value` as a role, or InvalidInput naming the roles a person can have."""
        try:
            return cls(str(value).strip().lower())
        except ValueError:
            names = ", ".join(r.value for r in cls)
            raise InvalidInput("A person's role must be one of {names}, not {value!r}.",
                               names=names, value=value) from None


class RoleCue(enum.StrEnum):
    """What decided a track's role."""

    MANUAL = "manual"  # a stored override by the user: wins over everything
    SUIT = "suit"  # the therapist's suit colour was seen
    GEOMETRY = "geometry"  # heights vs. floor plane and placed stature
    STATURE = "stature"  # size beside the others at a common floor, posture told apart
    REGISTERED = "registered"  # only the child is registered: the main long track is the child
    ONLY_PERSON = "only-person"  # one person in view and one role left
    SHORT = "short"  # seen too briefly to be a participant
    UNKNOWN = "unknown"


@dataclass
class PersonFrame:
    """One person in one frame as a pose backend returns it.

    box_xyxy: (4,) px in the frame; keypoints_2d: (J, 2) px; confidences: (J,) 0..1;
    joints_3d: (J, 3) root-relative metres (camera axes); cam: (s, x, y) weak-perspective
    camera relative to the box (CRMH convention: projection of a 3D joint X is
    (s * X_xy + (x, y)) * alpha / 2 + box centre, alpha = max box side).
    """

    box_xyxy: np.ndarray
    keypoints_2d: np.ndarray
    confidences: np.ndarray
    joints_3d: np.ndarray
    cam: np.ndarray
    score: float = 1.0
    convention: str = "blazepose33"
    track_id: int | None = None
    translation: np.ndarray | None = None  # (3,) metres, set by placement
    # The backend's own id for the image region it follows between frames (stable while that
    # region is followed; None where the backend does not follow regions). Not a track id.
    region_id: int | None = None
    # (H, W) float32 0..1: the person's silhouette in frame px, only from a backend asked for
    # it (BlazePose with_segmentation=True); e.g. the person mask of the paper's Dice metric.
    segmentation: np.ndarray | None = None
    #: (BODY_PARAMS,) float32: the body model's own parameters where the backend has one (CRMH:
    #: SMPL's 24 joint rotations as row-major 3x3 matrices, then its 10 shape coefficients), so
    #: that the run can rebuild the mesh; None for backends without a body model.
    body_params: np.ndarray | None = None


@dataclass
class FrameResult:
    frame_index: int
    people: list[PersonFrame] = field(default_factory=list)


@dataclass
class SkeletonSeries:
    """One tracked person's skeleton over a run, indexed by frame.

    All arrays have the frame axis first and length len(frames); `valid[k]` is False where
    the person was not reconstructed in frames[k] (the other arrays hold NaN/0 there).
    joints_3d are placed (camera frame, metres), not root-relative.
    """

    run_id: int | None
    track_id: int
    role: TrackRole
    convention: str
    frames: np.ndarray  # (N,) int32 frame indices
    joints_3d: np.ndarray  # (N, J, 3) float32
    keypoints_2d: np.ndarray  # (N, J, 2) float32
    confidences: np.ndarray  # (N, J) float32
    boxes: np.ndarray  # (N, 4) float32 xyxy px
    valid: np.ndarray  # (N,) bool
    fps: float = 30.0
    filtered: bool = False
    role_cue: str = RoleCue.UNKNOWN
    #: (N,) float32: the factor the backend's root-relative body was multiplied by in each
    #: frame to give the person their recorded height (1: the backend's size); None: all 1.
    body_scale: np.ndarray | None = None
    #: (N,) float64 s from the recording's first frame, as its container stated them (a
    #: variable frame rate is timed as filmed); None: frames / fps (stored before times were).
    frame_times_s: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.frames.shape[0])

    @property
    def times_s(self) -> np.ndarray:
        """Each frame's time in s: the container's where stored, else frame / fps."""
        if self.frame_times_s is not None:
            return np.asarray(self.frame_times_s, dtype=np.float64)
        return self.frames.astype(np.float64) / self.fps


@dataclass
class TrackChunk:
    """One track's frames [frames[0], frames[-1]] of one committed chunk of a run.

    Arrays as in SkeletonSeries; the processing service hands a list of these (one per track
    seen in the chunk) to SkeletonRepository.commit_chunk in one transaction.
    """

    track_id: int
    role: TrackRole
    role_cue: str
    convention: str
    frames: np.ndarray  # (n,) int32
    joints_3d: np.ndarray  # (n, J, 3) float32
    keypoints_2d: np.ndarray  # (n, J, 2) float32
    confidences: np.ndarray  # (n, J) float32
    boxes: np.ndarray  # (n, 4) float32
    valid: np.ndarray  # (n,) bool
    filtered: bool = False
    #: the factor the backend's root-relative body was multiplied by (to the recorded height)
    body_scale: float = 1.0
    role_confidence: float | None = None  # 0..1, how sure the cues were of `role`
    role_reason: str | None = None  # the evidence, in words
    #: (n, BODY_PARAMS + 4) float32 per frame: the body model's parameters, then the scale and
    #: the translation (m) that placed its body as the stored joints (joints = scale * body
    #: joints + translation); NaN rows where a frame has none; None: the backend has no body.
    body: np.ndarray | None = None


@dataclass(frozen=True)
class TrackInfo:
    """A stored track of a run: its role (manual override first) and how much of it exists."""

    run_id: int
    track_id: int
    role: TrackRole
    role_cue: str
    convention: str
    frames_valid: int
    filtered: bool = False
    manual_role: TrackRole | None = None
    #: what the cues suggested (before the user's word), how sure they were (0..1, None for
    #: runs stored before it was kept) and why, in words
    suggested_role: TrackRole = TrackRole.UNKNOWN
    suggested_cue: str = "unknown"
    role_confidence: float | None = None
    role_reason: str | None = None

    @property
    def confirmed(self) -> bool:
        """The user has said who this person is."""
        return self.manual_role is not None
