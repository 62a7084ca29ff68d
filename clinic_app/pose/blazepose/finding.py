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

The state (the lost people and the grid position) is plain JSON for resuming a run.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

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
        self.cursor = 0
        self.runs = 0  # landmark runs made (not state: a count for the benchmarks)
        self.sweep_runs = 0

    def get_state(self) -> dict[str, Any]:
        return {"lost": [{"id": x.region_id, "until": x.until, **x.region.to_dict()}
                         for x in self.lost], "cursor": self.cursor}

    def set_state(self, state: dict[str, Any]) -> None:
        self.lost = [Lost(int(x["id"]), Region.from_dict(x), int(x["until"]))
                     for x in state["lost"]]
        self.cursor = int(state["cursor"])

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
            found += self._sweep(frame_bgr, room - len(found), accept, regions)
        return found

    def _run(self, frame_bgr: np.ndarray, region: Region) -> LandmarkResult:
        self.runs += 1
        return self.landmarks.run(frame_bgr, region)

    def _sweep(self, frame_bgr: np.ndarray, room: int, accept: Accept, regions: int | None
               ) -> list[tuple[int | None, Region, LandmarkResult]]:
        """Try the next `regions` grid regions (None: the whole grid)."""
        height, width = frame_bgr.shape[:2]
        key = (width, height)
        if key not in self._grids:
            self._grids[key] = body_search_regions(width, height, self.min_person_fraction)
        grid = self._grids[key]
        found: list[tuple[int | None, Region, LandmarkResult]] = []
        for _ in range(len(grid) if regions is None else min(regions, len(grid))):
            if len(found) >= room:
                break
            region = grid[self.cursor % len(grid)]
            self.cursor = (self.cursor + 1) % len(grid)
            self.sweep_runs += 1
            result = self._run(frame_bgr, region)
            if not accept(result, SEARCH_REFINE_SCORE):
                continue
            # A grid region is seldom centred on the person: look again in the region the
            # landmarks themselves put around the body (detector -> region -> landmarks).
            region = result.next_region
            result = self._run(frame_bgr, region)
            if accept(result, MIN_SEARCH_SCORE):
                found.append((None, region, result))
        return found
