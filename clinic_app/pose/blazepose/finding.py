"""Looking for the people no followed region holds: the lost where last seen, everyone on a grid.

A person whose region lost them (they turned, bent, passed behind someone) is looked for at
once where they were last seen, for `search_frames` frames: the landmark model on their last
region, in turn enlarged by up to LOST_ENLARGE (they moved while unseen) but never over
another followed person's centre (roi.enlarged_clear_of), and moved a little sideways
(`lost_variant`); found, they come back with their own region id. Where someone was just
seen, a pose flag of LOST_MIN_SCORE is enough to take them back, while no followed region
holds that person (the `accept` test): a person half turned away scores 0.8-0.9 where
furniture scores below 0.1 (MMASD as: the adult found again at 0.85 and, held to
MIN_SEARCH_SCORE, never followed again). This costs one landmark run per lost person per
frame and does not wait for the detector, which on small frames may never see them again.

Where people are too small for the face-anchored detector (search.needs_body_search), the
landmark model also sweeps a grid of body-sized regions (search.body_search_regions),
the whole grid on the first frame (everyone in view is followed from the start), then
`search_per_frame` regions per frame, round and round. A grid region whose pose flag reaches
SEARCH_REFINE_SCORE is looked at again in the region its own landmarks give, and a person is
taken there only at MIN_SEARCH_SCORE.

A near miss of the first frame's whole sweep (a grid region at SEARCH_REFINE_SCORE whose own
region does not confirm the person yet) is tried again, the same two steps at the same bars,
on each of the next frames for one sweep period (the frames the sweep takes to go round the
grid once more), instead of waiting for the sweep to come back to it: a person in view from
the start is then followed from the start. MMASD sac: the seated woman at the left, in dark
clothes, was a near miss on frame 0, taken on frame 1 by the retry, where the sweep took her
only on frame 27. More looks at the same bars would let more phantoms through: the toy robot
of bs was a near miss too and, tried again, passed them on frame 3. So a person taken by the
retry must also be at least the smallest expected person tall (`min_person_fraction` of the
frame's height, 0.4 by default, as the longer side of their confident joints): the robot
came at 0.29, the sac woman at 0.43. Smaller real people do occur (the smallest skeletons
matched to people on the labelled clips: 0.25 for the child of ce, 0.27 for the helper of
as, 0.38-0.41 for the therapist of as and the child and the woman of sac, 0.43 or more for
the others): they are left to the sweep itself, as before. Only the first frame's near
misses are kept: kept from every frame's sweep, they also took up the helper of as, seated
half hidden behind the table, in skeletons stretched over the table that pulled the
therapist's track apart (and left the roles of as undecided).

The state (the lost people, the near misses and the grid position) is plain JSON for
resuming a run.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from clinic_app.pose.blazepose.duplicates import confident_box
from clinic_app.pose.blazepose.landmarks import LandmarkModel, LandmarkResult
from clinic_app.pose.blazepose.roi import Region, enlarged_clear_of
from clinic_app.pose.blazepose.search import (
    MIN_SEARCH_SCORE,
    SEARCH_REFINE_SCORE,
    body_search_regions,
    needs_body_search,
)

#: A lost person's last region is also tried this much larger (they moved while unseen).
LOST_ENLARGE = 1.4
#: The pose flag that takes a lost person back where they were last seen (see the docstring).
LOST_MIN_SCORE = 0.7
#: A lost person's region is also tried moved sideways by this share of its side.
LOST_SHIFT = 0.1

#: accept(result, min_pose_score): a plausible person that no followed region holds yet
Accept = Callable[[LandmarkResult, float], bool]


@dataclass
class NearMiss:
    """A grid region where the first sweep saw someone it could not take yet, tried again on
    each frame before `until` (see the module docstring)."""

    region: Region
    until: int


@dataclass
class Lost:
    """A person no longer followed, looked for where they were last seen until `until`."""

    region_id: int
    region: Region
    until: int


def lost_variant(region: Region, frame_index: int, others: list[Region]) -> Region:
    """Which region a lost person is looked for in on this frame: in turn their last region,
    that region enlarged (clear of the others followed), and moved sideways by LOST_SHIFT of
    its side either way. The landmark model is sensitive to where the body sits in its crop:
    on MMASD as, an adult half hidden by a table scored 0.01 on a region 8 px off his centre
    and above 0.9 on regions on his labelled box."""
    turn = frame_index % 4
    if turn == 1:
        return enlarged_clear_of(region, LOST_ENLARGE, others) or region
    if turn in (2, 3):
        step = (LOST_SHIFT if turn == 2 else -LOST_SHIFT) * region.size
        return Region(region.cx + step * math.cos(region.rotation),
                      region.cy + step * math.sin(region.rotation), region.size, region.rotation)
    return region


class Finder:
    """The lost people and the body-search sweep of one backend (see the module docstring)."""

    def __init__(self, landmarks: LandmarkModel, *, search_frames: int, search_per_frame: int,
                 min_person_fraction: float, body_search: bool | None) -> None:
        self.landmarks = landmarks
        self.search_frames = int(search_frames)
        self.search_per_frame = int(search_per_frame)
        self.min_person_fraction = float(min_person_fraction)
        self.body_search = body_search
        self._grids: dict[tuple[int, int], list[Region]] = {}
        self.reset()

    def reset(self) -> None:
        self.lost: list[Lost] = []
        self.near: list[NearMiss] = []
        self.cursor = 0
        self.runs = 0  # landmark runs made (not state: a count for the benchmarks)
        self.sweep_runs = 0

    def get_state(self) -> dict[str, Any]:
        return {"lost": [{"id": x.region_id, "until": x.until, **x.region.to_dict()}
                         for x in self.lost], "cursor": self.cursor,
                "near": [{"until": x.until, **x.region.to_dict()} for x in self.near]}

    def set_state(self, state: dict[str, Any]) -> None:
        self.lost = [Lost(int(x["id"]), Region.from_dict(x), int(x["until"]))
                     for x in state["lost"]]
        self.cursor = int(state["cursor"])
        self.near = [NearMiss(Region.from_dict(x), int(x["until"])) for x in state["near"]]

    def lose(self, region_id: int, region: Region, frame_index: int) -> None:
        """Someone followed until this frame was lost in `region`."""
        self.lost = [x for x in self.lost if x.region_id != region_id]
        self.lost.append(Lost(region_id, region, frame_index + self.search_frames))

    def sweeps(self, width: int, height: int) -> bool:
        if self.body_search is not None:
            return self.body_search
        return needs_body_search(width, height, self.min_person_fraction)

    def find(self, frame_bgr: np.ndarray, frame_index: int, room: int, accept: Accept,
             others: list[Region] | None = None,
             ) -> list[tuple[int | None, Region, LandmarkResult]]:
        """People found in this frame: (the lost one's region id, or None for someone new,
        the region to follow, this frame's landmarks), at most `room` of them. `accept` is
        asked after each person taken, so it sees them as followed; `others`: the regions
        followed now, which a lost person's enlarged region keeps clear of."""
        found: list[tuple[int | None, Region, LandmarkResult]] = []
        still: list[Lost] = []
        for lost in self.lost:
            if not 0 <= lost.until - frame_index <= self.search_frames:
                continue  # expired, or the video went back
            if len(found) >= room:
                still.append(lost)
                continue
            region = lost_variant(lost.region, frame_index, others or [])
            result = self._run(frame_bgr, region)
            if accept(result, LOST_MIN_SCORE):
                found.append((lost.region_id, region, result))
            else:
                still.append(lost)
        self.lost = still
        height, width = frame_bgr.shape[:2]
        if self.sweeps(width, height):
            # The first frame is swept whole: everyone in view from the start is found at
            # once, not up to a sweep's worth of frames later.
            regions = None if frame_index == 0 else self.search_per_frame
            found += self._near_misses(frame_bgr, frame_index, room - len(found), accept)
            found += self._sweep(frame_bgr, frame_index, room - len(found), accept, regions)
        return found

    def _run(self, frame_bgr: np.ndarray, region: Region) -> LandmarkResult:
        self.runs += 1
        return self.landmarks.run(frame_bgr, region)

    def _grid(self, width: int, height: int) -> list[Region]:
        key = (width, height)
        if key not in self._grids:
            self._grids[key] = body_search_regions(width, height, self.min_person_fraction)
        return self._grids[key]

    def _sweep(self, frame_bgr: np.ndarray, frame_index: int, room: int, accept: Accept,
               regions: int | None) -> list[tuple[int | None, Region, LandmarkResult]]:
        """Try the next `regions` grid regions (None: the whole grid); a near miss among them
        is kept to be tried again on the next frames (module docstring)."""
        height, width = frame_bgr.shape[:2]
        grid = self._grid(width, height)
        found: list[tuple[int | None, Region, LandmarkResult]] = []
        for _ in range(len(grid) if regions is None else min(regions, len(grid))):
            if len(found) >= room:
                break
            region = grid[self.cursor % len(grid)]
            self.cursor = (self.cursor + 1) % len(grid)
            self.sweep_runs += 1
            person, near = self._look(frame_bgr, region, accept)
            if person is not None:
                found.append(person)
            elif near and regions is None:  # the whole grid at once: the first frame
                self.near = [x for x in self.near if x.region != region]
                self.near.append(NearMiss(region, frame_index + self.sweep_period(width, height)))
        return found

    def sweep_period(self, width: int, height: int) -> int:
        """Frames the sweep takes to come back to a grid region."""
        return -(-len(self._grid(width, height)) // self.search_per_frame)

    def _near_misses(self, frame_bgr: np.ndarray, frame_index: int, room: int, accept: Accept
                     ) -> list[tuple[int | None, Region, LandmarkResult]]:
        """Try the first sweep's near misses again (module docstring); a person taken must be
        at least `min_person_fraction` of the frame's height."""
        height, width = frame_bgr.shape[:2]
        period = self.sweep_period(width, height)
        found: list[tuple[int | None, Region, LandmarkResult]] = []
        still: list[NearMiss] = []
        for near in self.near:
            if not 0 < near.until - frame_index < period:
                continue  # the sweep is back there (or the video went back)
            if len(found) >= room:
                still.append(near)
                continue
            person, _ = self._look(frame_bgr, near.region, accept,
                                   min_extent_px=self.min_person_fraction * height)
            if person is None:
                still.append(near)
            else:
                found.append(person)
        self.near = still
        return found

    def _look(self, frame_bgr: np.ndarray, region: Region, accept: Accept,
              min_extent_px: float = 0.0,
              ) -> tuple[tuple[int | None, Region, LandmarkResult] | None, bool]:
        """Someone new in a grid region: ((None, their region, landmarks) where taken, else
        None; whether it is a near miss: a person at SEARCH_REFINE_SCORE whose own region does
        not confirm them, or who is shorter than `min_extent_px`)."""
        result = self._run(frame_bgr, region)
        if not accept(result, SEARCH_REFINE_SCORE):
            return None, False
        # A grid region is seldom centred on the person: look again in the region the
        # landmarks themselves put around the body (detector -> region -> landmarks).
        region = result.next_region
        result = self._run(frame_bgr, region)
        if accept(result, MIN_SEARCH_SCORE) and _extent(result) >= min_extent_px:
            return (None, region, result), False
        return None, True


def _extent(result: LandmarkResult) -> float:
    """The longer side (px) of the box of the skeleton's confident joints."""
    box = confident_box(result)
    return float(max(box[2] - box[0], box[3] - box[1]))
