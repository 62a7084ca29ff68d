"""Multi-person BlazePose: detect on a schedule, follow each person's region between frames.

Per frame:
(1) the detector runs on the full frame when nobody is followed, during the `search_frames`
    after someone followed was lost, or when `detect_interval` frames have passed; and on
    overlapping tiles as well when someone followed was lost in the last frame or
    `tile_interval` frames have passed (each tile costs one detector run, so they come less
    often). Each detection that no followed region already covers starts a new region;
(1b) a person lost in the last `search_frames` frames is looked for at once where they were
    last seen (the landmark model on their last region, in turn enlarged and moved), and
    comes back with their own region id (finding.py);
(1c) where people are too small for the face-anchored detector (clinic_app.pose.blazepose.
    search: the frame's size and the smallest person expected), the landmark model also
    sweeps a grid of body-sized regions, all of them on frame 0 and `search_per_frame` of
    them on each later frame; a region with a confident, plausible person that nobody
    followed covers starts a new region; the first frame's near misses are tried again on
    the next frames (finding.py);
(2) the landmark model runs on every region; a region whose pose flag falls below
    `min_pose_score`, or whose skeleton is not plausible as a person (search.plausible), is
    tried once more in a larger region and, where that finds nobody or a neighbour, on its
    anchor (step 3), then dropped (and a search starts; where its skeleton, at a pose flag
    of HOLD_MIN_SCORE, is still plausible as a new person, it is reported in that frame
    all the same: `_held`); the others move to the
    region their own landmarks 33-34 predict (mediapipe's tracking loop); a region larger
    than MAX_REGION_FACTOR x the frame's long side holds no one person;
(3) of two regions on one person, the one that stayed with its person keeps them: a region
    new or taken back in this frame gives way to an established one, and of two established
    ones the one that drifted further from where its person was last clearly seen (its
    anchor: an upright square on the skeleton of the last frame with a pose flag of
    search.MIN_SEARCH_SCORE, ANCHOR_SCALE x its confident joints' extent) has slid
    onto someone else's body and gives way; that region's own person is then lost at its
    anchor and looked for there (1b), unless the region kept is centred there. A region new
    in this frame whose skeleton lies on several older ones' is dropped too (duplicates.py),
    and so is one whose skeleton the landmark model does not find again in the region its
    own landmarks predict (`_reproduces`). An established region whose skeleton the model is
    unsure of and which lies on someone else's joints (duplicates.unsure_on) goes on
    following but reports no person in this frame;
(4) each person's weak-perspective camera is fitted from the 2D and 3D joints.

The followed regions and the schedule counters are the whole state: get_state() writes them
as JSON-exact floats, so a run resumed with set_state() continues bit for bit.

Outputs (PersonFrame): keypoints_2d in frame px (OpenCV convention, pixel centres at
integers); confidences = visibility x presence (both sigmoid outputs of the landmark model,
0..1); joints_3d = BlazePose world landmarks (metres, hip-centred, camera axes); box = the
extent of the 33 keypoints; score = pose flag; region_id = the followed region's id (stable
while it is followed, not a track id); segmentation only with with_segmentation=True.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.skeleton import PersonFrame
from clinic_app.geometry.weak_perspective import fit_weak_perspective
from clinic_app.pose.blazepose.detector import Detection, PoseDetector, Window
from clinic_app.pose.blazepose.duplicates import (  # noqa: F401
    FLIP_INDEX,
    confident_box,
    is_duplicate,
    legs_on,
    made_of_others,
    unsure_on,
    without_legs,
)
from clinic_app.pose.blazepose.finding import Finder
from clinic_app.pose.blazepose.landmarks import (
    LandmarkModel,
    LandmarkResult,
    segmentation_to_frame,
)
from clinic_app.pose.blazepose.lanes import FrameRuns, Lane, Lanes
from clinic_app.pose.blazepose.roi import Region, region_from_keypoints
from clinic_app.pose.blazepose.search import MIN_PERSON_FRACTION, MIN_SEARCH_SCORE, plausible
from clinic_app.pose.blazepose.tiling import TILE_FRACTION, TILE_OVERLAP, detection_windows
from clinic_app.pose.models import WHEEL_VERSION, verify_model_files

STATE_VERSION = 4
#: The people limit: a group of ten (a class, a family with helpers) is followed whole.
DEFAULT_MAX_PEOPLE = 10
#: Whether a frame's model runs are shared out over a lane per thread (lanes.py) unless asked
#: otherwise. Off: on two cores two one-thread invokes at once get through no more than one
#: invoke of two threads does, so lanes only save the waiting threads' CPU, and the hand-overs
#: between threads cost what that saves (`bench pose --compare-lanes`).
DEFAULT_LANES = False
#: A region that lost its person is tried once more this much larger, in the same frame.
LOST_ENLARGE = 1.4

#: A region smaller than this (px) holds no usable person. One larger than this many times
#: the frame's long side holds a skeleton stretched over several people: on the labelled
#: clips every region on one person, near or far, seated or standing, was at most 0.94 of
#: the long side, while skeletons spread over two or three people seated side by side
#: (MMASD sac) came with regions of 1.0-2.0 of it.
MIN_REGION_PX = 8.0
MAX_REGION_FACTOR = 1.1
#: The pose flag at which someone followed who slips under `min_pose_score` is still reported
#: in that frame, where their skeleton is plausible as a new person (see `_held`). Measured on
#: MMASD as: the therapist, his legs behind the table and the robot, drops to flags 0.0-0.49 in
#: his missed frames while his skeleton stays good (mean joint confidence 0.74-0.91); regions on
#: furniture and between people reached 0.37-0.46 too, so the flag alone does not say "person":
#: only someone followed until the frame before, whose skeleton passes the full test of a new
#: person, is reported, and only for that frame.
HOLD_MIN_SCORE = 0.2
#: The side of a person's anchor region (see the module docstring) over their skeleton's extent:
#: an upright square on the body the model saw, not the region its landmarks 33-34 predict,
#: which for an adult whose legs are hidden behind a table lies off the body; the landmark
#: model found such people from upright squares of 1-1.8 x their height
#: (clinic_app.benchmarks.misses).
ANCHOR_SCALE = 1.4



@dataclass
class _Followed:
    region_id: int
    region: Region
    #: where the person was last clearly seen (see the module docstring, step 3)
    anchor: Region | None = None

    def to_dict(self) -> dict[str, Any]:
        return {"id": self.region_id, **self.region.to_dict(),
                "anchor": None if self.anchor is None else self.anchor.to_dict()}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> _Followed:
        anchor = d.get("anchor")
        return cls(int(d["id"]), Region.from_dict(d),
                   None if anchor is None else Region.from_dict(anchor))

    def drift(self, result: LandmarkResult) -> float:
        """How far the skeleton's region lies from the anchor, in anchor sides (0 without one)."""
        if self.anchor is None:
            return 0.0
        nxt = result.next_region
        return float(np.hypot(nxt.cx - self.anchor.cx, nxt.cy - self.anchor.cy)
                     / max(1.0, self.anchor.size))


class BlazePoseEstimator:
    """The bundled default backend (see the module docstring for the per-frame steps).

    detect_interval: frames between scheduled full-frame detections (1 = every frame).
    tiles: also detect on tiles (finds small, far people; costs one detector run per tile).
    tile_interval: frames between scheduled tile detections (default 3 x detect_interval);
        a lost person triggers one at once.
    search_frames: after someone followed is lost, the full frame is searched on every frame
        for this many frames (a person briefly hidden behind another comes back at once).
    min_pose_score: pose-flag threshold below which a region counts as lost (mediapipe: 0.5).
    max_people: at most this many regions are followed (the highest detection scores win);
        the default covers a group of ten.
    body_search: sweep the frame with the landmark model (search.py); None: where the frame
        is too small for the detector to see its smallest expected person.
    min_person_fraction: that smallest person's height as a share of the frame's height.
    search_per_frame: grid regions the landmark model tries per frame while sweeping.
    with_segmentation: also return each person's silhouette (PersonFrame.segmentation, frame
        px, 0..1) from the landmark model's mask output; off by default (memory).
    num_threads: the model threads (cores) this estimator uses.
    lanes: share each frame's model runs out over a lane per thread instead of running them
        one after another on interpreters of all the threads (lanes.py; same results).
    """

    name = "blazepose"
    version = f"blazepose-full/mediapipe-{WHEEL_VERSION}"
    convention = "blazepose33"

    def __init__(
        self,
        *,
        models_dir: str | Path | None = None,
        detect_interval: int = 10,
        tile_interval: int | None = None,
        search_frames: int = 30,
        tiles: bool = True,
        tile_fraction: float = TILE_FRACTION,
        tile_overlap: float = TILE_OVERLAP,
        min_detection_score: float = 0.5,
        min_pose_score: float = 0.5,
        max_people: int = DEFAULT_MAX_PEOPLE,
        body_search: bool | None = None,
        min_person_fraction: float = MIN_PERSON_FRACTION,
        search_per_frame: int = 4,
        same_person_distance: float = 0.1,
        duplicate_fraction: float = 0.5,
        refine_with_heatmap: bool = True,
        with_segmentation: bool = False,
        num_threads: int = 2,
        lanes: bool = DEFAULT_LANES,
    ) -> None:
        if detect_interval < 1:
            raise InvalidInput("detect_interval must be 1 or more frames, not "
                               "{detect_interval}.",
                               detect_interval=detect_interval)
        if max_people < 1:
            raise InvalidInput("max_people must be 1 or more, not {max_people}.",
                               max_people=max_people)
        files = verify_model_files(Path(models_dir) if models_dir is not None else None)
        # With lanes, each of `num_threads` lanes (this thread and helpers) makes whole model
        # runs on one-thread interpreters (lanes.py); a landmark run left alone may use
        # them all (`solo`).
        helpers = max(0, int(num_threads) - 1) if lanes else 0
        threads = 1 if helpers else int(num_threads)

        def landmark_model(threads: int = threads) -> LandmarkModel:
            return LandmarkModel(
                files["pose_landmark_full.tflite"], num_threads=threads,
                refine=refine_with_heatmap, segmentation=with_segmentation,
            )

        def detector() -> PoseDetector:
            return PoseDetector(files["pose_detection.tflite"], num_threads=threads,
                                min_score=min_detection_score)

        self.detector = detector()
        self.landmarks = landmark_model()
        self._lane = Lane(self.landmarks, self.detector,
                          landmark_model(int(num_threads)) if helpers else None)
        self._lanes = (Lanes([Lane(landmark_model(), detector()) for _ in range(helpers)])
                       if helpers else None)
        self.detect_interval = int(detect_interval)
        self.tile_interval = int(tile_interval or 3 * detect_interval)
        self.search_frames = int(search_frames)
        if self.tile_interval < 1:
            raise InvalidInput("tile_interval must be 1 or more frames, not {tile_interval}.",
                               tile_interval=tile_interval)
        self.tiles = bool(tiles)
        self.tile_fraction = float(tile_fraction)
        self.tile_overlap = float(tile_overlap)
        self.min_pose_score = float(min_pose_score)
        self.max_people = int(max_people)
        self.body_search = None if body_search is None else bool(body_search)
        self.min_person_fraction = float(min_person_fraction)
        if not 0.0 < self.min_person_fraction <= 1.0:
            raise InvalidInput("The smallest expected person must be a share of the frame's "
                               "height between 0 and 1, not {min_person_fraction}.",
                               min_person_fraction=min_person_fraction)
        self.search_per_frame = max(1, int(search_per_frame))
        self.finder = Finder(self.landmarks, search_frames=self.search_frames,
                             search_per_frame=self.search_per_frame,
                             min_person_fraction=self.min_person_fraction,
                             body_search=self.body_search)
        self.with_segmentation = bool(with_segmentation)
        self.same_person_distance = float(same_person_distance)
        self.duplicate_fraction = float(duplicate_fraction)
        self._windows: dict[tuple[int, int], list] = {}
        self.timings: dict[str, float] = {}
        self.counts: dict[str, int] = {}
        self.reset()

    # -- parameters a run records ----------------------------------------------------------
    @property
    def parameters(self) -> dict[str, Any]:
        return {
            "detect_interval": self.detect_interval,
            "tile_interval": self.tile_interval,
            "search_frames": self.search_frames,
            "tiles": self.tiles,
            "tile_fraction": self.tile_fraction,
            "tile_overlap": self.tile_overlap,
            "min_detection_score": self.detector.min_score,
            "min_pose_score": self.min_pose_score,
            "max_people": self.max_people,
            "body_search": self.body_search,
            "min_person_fraction": self.min_person_fraction,
            "search_per_frame": self.search_per_frame,
            "same_person_distance": self.same_person_distance,
            "duplicate_fraction": self.duplicate_fraction,
            "refine_with_heatmap": self.landmarks.refine,
            "with_segmentation": self.with_segmentation,
        }

    # -- state -------------------------------------------------------------------------------
    def reset(self) -> None:
        self._followed: list[_Followed] = []
        self._next_id = 0
        self._last_full: int | None = None
        self._last_tiles: int | None = None
        self._redetect = True
        self._search_until: int | None = None
        self.finder.reset()
        self.timings = {"detect": 0.0, "landmarks": 0.0, "postprocess": 0.0}
        self.counts = {"frames": 0, "detector_runs": 0, "landmark_runs": 0}

    def get_state(self) -> dict[str, Any]:
        return {
            "version": STATE_VERSION,
            "regions": [f.to_dict() for f in self._followed],
            "next_id": self._next_id,
            "last_full": self._last_full,
            "last_tiles": self._last_tiles,
            "redetect": self._redetect,
            "search_until": self._search_until,
            "finder": self.finder.get_state(),
        }

    def set_state(self, state: dict[str, Any]) -> None:
        if state.get("version") != STATE_VERSION:
            raise InvalidInput(
                "The saved pose-tracking state comes from another version of the BlazePose "
                "backend; process the recording again from the start."
            )
        self._followed = [_Followed.from_dict(r) for r in state["regions"]]
        self._next_id = int(state["next_id"])
        self._last_full = None if state["last_full"] is None else int(state["last_full"])
        self._last_tiles = None if state["last_tiles"] is None else int(state["last_tiles"])
        self._redetect = bool(state["redetect"])
        until = state["search_until"]
        self._search_until = None if until is None else int(until)
        self.finder.set_state(state["finder"])

    # -- per frame ---------------------------------------------------------------------------
    def _windows_for(self, width: int, height: int) -> list[Window]:
        key = (width, height)
        if key not in self._windows:
            self._windows[key] = detection_windows(
                width, height, tiles=self.tiles, fraction=self.tile_fraction,
                overlap=self.tile_overlap,
            )
        return self._windows[key]

    @staticmethod
    def _elapsed(last: int | None, frame_index: int, interval: int) -> bool:
        # going back in the video (frame_index < last) counts as due
        return last is None or not 0 <= frame_index - last < interval

    def _windows_due(self, frame_index: int, width: int, height: int) -> list[Window]:
        """Which detector windows to run on this frame (none when following is enough)."""
        windows = self._windows_for(width, height)
        searching = self._search_until is not None and frame_index <= self._search_until
        full = (
            self._redetect
            or searching
            or not self._followed
            or self._elapsed(self._last_full, frame_index, self.detect_interval)
        )
        tiles = self.tiles and (
            self._redetect or self._elapsed(self._last_tiles, frame_index, self.tile_interval)
        )
        if tiles:
            self._last_tiles = frame_index
        if full or tiles:
            self._last_full = frame_index
        self._redetect = False
        if tiles:
            return windows
        return windows[:1] if full else []

    def _add_new(self, detections: list[Detection]) -> None:
        """Start a region for each detection that no followed region already covers.

        The same person: the detection's hip centre lies within `same_person_distance` of a
        followed region's side from that region's centre (the region is centred on the hips).
        Boxes are not compared, because a child beside or behind an adult overlaps the adult's
        box heavily while being someone else.
        """
        for det in sorted(detections, key=lambda d: -d.score):
            if len(self._followed) >= self.max_people:
                break
            region = region_from_keypoints(det.keypoints[0], det.keypoints[1])
            if self._covered(region):
                continue
            self._followed.append(_Followed(self._next_id, region))
            self._next_id += 1

    def _covered(self, region: Region, others: list[Region] | None = None) -> bool:
        """Whether a followed region (or one of `others`) is already centred on this region's
        person (see _add_new)."""
        regions = [f.region for f in self._followed] if others is None else others
        if not regions:
            return False
        centres = np.array([[r.cx, r.cy] for r in regions])
        sizes = np.array([r.size for r in regions])
        dist = np.hypot(*(centres - [region.cx, region.cy]).T)
        return bool((dist < self.same_person_distance * np.minimum(sizes, region.size)).any())

    def _person_found(self, result: LandmarkResult, width: int, height: int,
                      min_score: float, followed: bool = False) -> bool:
        nxt = result.next_region
        return bool(
            result.pose_score >= min_score
            and np.isfinite([nxt.cx, nxt.cy, nxt.size, nxt.rotation]).all()
            and MIN_REGION_PX <= nxt.size <= MAX_REGION_FACTOR * max(width, height)
            and plausible(result.keypoints_2d, result.visibility * result.presence, width, height,
                          followed=followed)
        )

    def _held(self, result: LandmarkResult, width: int, height: int) -> bool:
        """Whether a followed person whose pose flag fell under `min_pose_score` is reported in
        this frame all the same: a flag of HOLD_MIN_SCORE and a skeleton plausible as a new
        person (all torso joints, MIN_NEW_CONFIDENCE, not upside down). They are lost all the
        same (the finder looks for them where they were last seen, as for anyone lost), so a
        doubtful skeleton never moves their region: only this frame's report is added. The
        role evidence leaves such frames out (pose.roles, evidence_min_pose_flag).
        """
        return self._person_found(result, width, height, HOLD_MIN_SCORE, followed=False)

    def _accept(self, result: LandmarkResult, width: int, height: int,
                min_score: float) -> bool:
        return (self._person_found(result, width, height, min_score)
                and not self._covered(result.next_region))

    def _take(self, region_id: int | None, region: Region, result: LandmarkResult,
              ready: dict[int, LandmarkResult]) -> None:
        """Follow a person the finder found (a lost one keeps their id), at once: `accept`
        must see them as followed for the next one."""
        if region_id is None:
            region_id = self._next_id
            self._next_id += 1
        self._followed.append(_Followed(region_id, region))
        ready[region_id] = result

    def estimate(self, frame_bgr: np.ndarray, frame_index: int) -> list[PersonFrame]:
        if frame_bgr.ndim != 3 or frame_bgr.shape[2] != 3 or frame_bgr.dtype != np.uint8:
            raise InvalidInput("A video frame must be an 8-bit colour image (H x W x 3).")
        self.counts["frames"] += 1
        t0 = time.perf_counter()
        lane_runs = None if self._lanes is None else self._lanes.frame(frame_bgr,
                                                                       self.with_segmentation)
        try:
            return self._estimate(frame_bgr, frame_index, lane_runs, t0)
        finally:
            if lane_runs is not None:
                lane_runs.close()

    def _estimate(self, frame_bgr: np.ndarray, frame_index: int, lane_runs: FrameRuns | None,
                  t0: float) -> list[PersonFrame]:
        height, width = frame_bgr.shape[:2]
        first_new = self._next_id
        # Each followed region's first landmark run depends on nothing else in this frame:
        # the helper lanes start on them at once, during the detector and the finder.
        queued: dict[int, int] = {}  # region id -> its run in `lane_runs`
        self._queue(lane_runs, queued, self._followed)
        windows = self._windows_due(frame_index, width, height)
        if windows:
            before = len(self._followed)
            self._add_new(self._detect(frame_bgr, windows, lane_runs))
            self.counts["detector_runs"] += len(windows)
            self._queue(lane_runs, queued, self._followed[before:])
        ready: dict[int, LandmarkResult] = {}  # this frame's landmarks, already computed
        room = self.max_people - len(self._followed)
        runs = self.finder.runs
        fresh: set[int] = set()  # lost people taken back in this frame
        for rid, region, result in self.finder.find(
            frame_bgr, frame_index, room,
            lambda r, score: self._accept(r, width, height, score),
            [f.region for f in self._followed],
        ):
            if rid is not None:
                fresh.add(rid)
            self._take(rid, region, result, ready)
        self.counts["landmark_runs"] += self.finder.runs - runs
        t1 = time.perf_counter()
        results: list[tuple[_Followed, LandmarkResult]] = []
        kept: list[_Followed] = []
        held: set[int] = set()  # reported in this frame, not followed on
        for followed in self._followed:
            cached = ready.pop(followed.region_id, None)
            if cached is not None and not (self.with_segmentation and cached.segmentation is None):
                result = cached
            elif lane_runs is not None and followed.region_id in queued:
                result = lane_runs.landmarks(queued.pop(followed.region_id), self._lane)
                self.counts["landmark_runs"] += 1
            else:
                result = self.landmarks.run(
                    frame_bgr, followed.region, with_segmentation=self.with_segmentation
                )
                self.counts["landmark_runs"] += 1
            established = followed.region_id < first_new
            first = result
            if (not self._person_found(result, width, height, self.min_pose_score, established)
                    and established):
                result = self._retry(frame_bgr, followed, width, height)
            if not self._person_found(result, width, height, self.min_pose_score, established):
                # Someone followed until now is lost: look again next frame, where they were
                # last seen first. A detection that the landmark model rejects at once was a
                # false alarm and asks for nothing.
                if not established:
                    continue
                self._redetect = True
                self._search_until = frame_index + self.search_frames
                self.finder.lose(followed.region_id, followed.region, frame_index)
                sure = [r for r in (first, result) if self._held(r, width, height)]
                if not sure:
                    continue
                # ... but where the model still draws them a skeleton plausible as a new
                # person, they are reported in this frame (see _held)
                result = max(sure, key=lambda r: r.pose_score)
                held.add(followed.region_id)
            results.append((followed, result))
        t2 = time.perf_counter()
        people, unreported = self._merge_duplicates(results, first_new, fresh, frame_index,
                                                    frame_bgr)
        for followed, result in people:
            if followed.region_id in held:
                continue  # lost all the same: the finder takes them back (see _held)
            clear = result.pose_score >= MIN_SEARCH_SCORE or followed.anchor is None
            kept.append(_Followed(followed.region_id, result.next_region,
                                  upright_around(result) if clear else followed.anchor))
        self._followed = kept
        people = [(f, r) for f, r in people if f.region_id not in unreported]
        out = [self._person(f.region_id, r) for f, r in people]
        if self.with_segmentation:
            for person, (followed, result) in zip(out, people, strict=True):
                if result.segmentation is not None:
                    person.segmentation = segmentation_to_frame(
                        result.segmentation, followed.region, width, height
                    )
        self.timings["detect"] += t1 - t0
        self.timings["landmarks"] += t2 - t1
        self.timings["postprocess"] += time.perf_counter() - t2
        return out

    def _detect(self, frame_bgr: np.ndarray, windows: list[Window],
                lane_runs: FrameRuns | None) -> list[Detection]:
        if lane_runs is None or len(windows) < 2:
            return self.detector.detect(frame_bgr, windows)
        return self.detector.merge([lane_runs.result(i, self._lane)
                                    for i in lane_runs.add(windows)])

    @staticmethod
    def _queue(runs: FrameRuns | None, queued: dict[int, int],
               followed: list[_Followed]) -> None:
        if runs is not None and followed:
            for f, index in zip(followed, runs.add([f.region for f in followed]), strict=True):
                queued[f.region_id] = index

    def _retry(self, frame_bgr: np.ndarray, followed: _Followed,
               width: int, height: int) -> LandmarkResult:
        """Someone followed until now slipped out of their region: look once more in a larger
        region around it, and, where that finds nobody or a neighbour (a skeleton nearer
        another followed region's centre than its own region's: the larger region took in the
        neighbour, MMASD as), on their anchor, where they were last clearly seen, before
        calling them lost."""
        others = [f.region for f in self._followed if f is not followed]
        wider = Region(followed.region.cx, followed.region.cy,
                       followed.region.size * LOST_ENLARGE, followed.region.rotation)
        result = self.landmarks.run(frame_bgr, wider, with_segmentation=self.with_segmentation)
        self.counts["landmark_runs"] += 1
        if (self._person_found(result, width, height, self.min_pose_score, True)
                and not _nearer_another(result.next_region, followed.region, others)):
            return result
        anchor = followed.anchor
        if anchor is None or anchor == followed.region:
            return result
        self.counts["landmark_runs"] += 1
        return self.landmarks.run(frame_bgr, anchor, with_segmentation=self.with_segmentation)

    def _merge_duplicates(
        self, results: list[tuple[_Followed, LandmarkResult]], first_new: int,
        fresh: set[int] | None = None, frame_index: int = 0,
        frame_bgr: np.ndarray | None = None,
    ) -> tuple[list[tuple[_Followed, LandmarkResult]], set[int]]:
        """Of two regions whose skeletons lie on one person keep the one that stayed with its
        person (module docstring, step 3; the rules in clinic_app.pose.blazepose.duplicates);
        `fresh`: the region ids of lost people taken back in this frame. A region started in
        this frame (not a lost person taken back: the finder has looked at them already) that
        no older one holds is kept only where its skeleton `_reproduces` in `frame_bgr`.
        Returns the regions followed on, and the ids of those among them not reported as a
        person in this frame (duplicates.unsure_on)."""
        fresh = fresh or set()

        def new(i: int) -> bool:
            rid = results[i][0].region_id
            return rid >= first_new or rid in fresh

        order = sorted(range(len(results)), key=lambda i: (
            new(i), 0.0 if new(i) else results[i][0].drift(results[i][1]),
            results[i][0].region_id))
        keep: list[int] = []
        dropped: list[int] = []
        unsure: list[int] = []  # followed on, not reported in this frame (duplicates.unsure_on)
        for i in order:
            is_new = new(i)
            if any(
                is_duplicate(results[i][1], results[j][1], is_new=is_new,
                             same_person_distance=self.same_person_distance,
                             duplicate_fraction=self.duplicate_fraction)
                for j in keep
            ) or (is_new and made_of_others(
                    results[i][1], [results[j][1] for j in keep],
                    same_person_distance=self.same_person_distance,
                    duplicate_fraction=self.duplicate_fraction)):
                if not is_new:
                    dropped.append(i)
            elif not is_new and any(
                    unsure_on(results[i][1], results[j][1],
                              same_person_distance=self.same_person_distance,
                              duplicate_fraction=self.duplicate_fraction) for j in keep):
                unsure.append(i)
            elif (frame_bgr is None or results[i][0].region_id in fresh
                  or results[i][0].region_id < first_new
                  or self._reproduces(frame_bgr, results[i][1])):
                keep.append(i)
        for n, i in enumerate(keep):
            # A skeleton reaching from one person's head to another's legs: the legs go back
            # to the person who stayed with them (duplicates.legs_on).
            if any(legs_on(results[i][1], results[j][1],
                           duplicate_fraction=self.duplicate_fraction) for j in keep[:n]):
                results[i] = (results[i][0], without_legs(results[i][1]))
        kept_regions = [results[j][1].next_region for j in keep]
        for i in dropped:
            # An established region that slid onto someone else's body: its own person is
            # looked for where they were last clearly seen.
            anchor = results[i][0].anchor
            if anchor is not None and not self._covered(anchor, kept_regions):
                self.finder.lose(results[i][0].region_id, anchor, frame_index)
        followed = sorted(keep + unsure, key=lambda i: results[i][0].region_id)
        return [results[i] for i in followed], {results[i][0].region_id for i in unsure}

    def _reproduces(self, frame_bgr: np.ndarray, result: LandmarkResult) -> bool:
        """Whether the landmark model, run again on the region `result`'s own landmarks
        predict, still finds a person there (pose flag >= min_pose_score), as the body search
        looks at a grid region's person again before following them. A detection that takes
        part of a body for a whole person gives a squeezed skeleton that does not: MMASD sac,
        frame 0, a second region on the seated child whose skeleton reached from her head to
        her chest (pose flag 0.93) gave 0.004 there, the child's own regions 0.999."""
        self.counts["landmark_runs"] += 1
        again = self.landmarks.run(frame_bgr, result.next_region)
        return bool(again.pose_score >= self.min_pose_score)

    @staticmethod
    def _person(region_id: int, result: LandmarkResult) -> PersonFrame:
        box = _extent(result.keypoints_2d)
        conf = result.visibility * result.presence
        cam = fit_weak_perspective(result.world, result.keypoints_2d, conf, box)
        return PersonFrame(
            box_xyxy=box.astype(np.float32),
            keypoints_2d=result.keypoints_2d.astype(np.float32),
            confidences=conf.astype(np.float32),
            joints_3d=result.world.astype(np.float32),
            cam=cam.astype(np.float32),
            score=float(result.pose_score),
            convention="blazepose33",
            region_id=region_id,
        )

    def close(self) -> None:
        if self._lanes is not None:
            self._lanes.close()
        self._lane.close()


def _nearer_another(found: Region, own: Region, others: list[Region]) -> bool:
    """Whether `found`'s centre lies nearer one of `others`' centres than `own`'s."""
    mine = math.hypot(found.cx - own.cx, found.cy - own.cy)
    return any(math.hypot(found.cx - o.cx, found.cy - o.cy) < mine for o in others)


def upright_around(result: LandmarkResult) -> Region:
    """An upright square of ANCHOR_SCALE x the extent of the skeleton's confident joints,
    on their centre (frame px)."""
    box = confident_box(result)
    side = ANCHOR_SCALE * max(1.0, float(np.max(box[2:] - box[:2])))
    return Region(float(box[0] + box[2]) / 2, float(box[1] + box[3]) / 2, side, 0.0)


def _extent(points: np.ndarray) -> np.ndarray:
    return np.concatenate([points.min(axis=0), points.max(axis=0)])
