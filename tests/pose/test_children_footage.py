"""Children on real therapy footage: the labelled MMASD clips processed by the real model.

Each clip goes through the whole service (import, BlazePose, tracking, roles, placement, a
real SQLite file migrated by Alembic) as `clinic-app bench children` runs it, and the stored
tracks are scored against the by-eye labels (tests/data/people_labels.json). The levels are
those measured (`clinic-app bench children`, see LEVELS), a little below, so that a
regression fails; where a target of the issue is not reached the level says so.
"""

from __future__ import annotations

import pytest

from clinic_app.benchmarks.children import process_clip
from clinic_app.benchmarks.labels import SHARED_DATA, clip_by_name
from clinic_app.benchmarks.people_score import ClipScore, score_clip

pytestmark = pytest.mark.slow

#: clip -> (child found at least, therapist found at least, phantom tracks at most,
#: duplicate person-frames at most). Measured (`clinic-app bench children`): as 100 % /
#: 89.3 % / 0 / 0 (the therapist's legs are behind the table and the robot; a skeleton with
#: his head and the child's legs gives the legs back to the child, one standing on its head
#: between them starts no person; in the frames where his pose flag drops under 0.5 his
#: skeleton, still plausible as a new person, is reported); bs 100 / 100 / 0 / 0; ce
#: 65.8 % / - / 0 / 0 (the child, partly hidden by the kneeling adult; the region sliding off
#: him onto the standing adult reports nobody); mfs 100 / 100 / 0 / 0;
#: ms 98.9 / 100 / 0 / 0; sac 100 / 99.3 / 0 / 0 (three people seated side by side; the left
#: woman, in dark clothes, a near miss of the first frame's sweep, is followed from frame 1; a
#: squeezed second skeleton on the child in frame 0 is not followed); sq 100 / 100 / 0 / 0.
#: The adult kneeling in the foreground of ce is labelled partial (not scored as found).
LEVELS: dict[str, tuple[float, float | None, int, int]] = {
    "as": (0.97, 0.88, 0, 0),
    "bs": (0.97, 0.97, 0, 0),
    "ce": (0.64, None, 0, 0),
    "mfs": (0.97, 0.97, 0, 0),
    "ms": (0.95, 0.97, 0, 0),
    "sac": (0.97, 0.97, 0, 0),
    "sq": (0.97, 0.97, 0, 0),
}
#: Over the seven clips (measured: therapist 98.0 %, 691 of 705 frames; no duplicate
#: person-frame).
THERAPIST_TOTAL = 0.975
DUPLICATES_TOTAL = 0
#: Clips whose roles the run gets right before anyone confirms them (measured: all but ce,
#: where neither the child nor the kneeling adult is found).
ROLES_RIGHT = {"as", "bs", "mfs", "ms", "sac", "sq"}


@pytest.fixture(scope="module")
def scores() -> dict[str, ClipScore]:
    if not SHARED_DATA.is_dir():
        pytest.skip(f"the shared reference data is not at {SHARED_DATA}")
    out = {}
    for name in (*LEVELS, "single_cam02", "multi_cam01"):
        clip = clip_by_name(name)
        tracks, _fps, frames = process_clip(clip)
        out[name] = score_clip(clip, tracks, frames=frames)
    return out


@pytest.mark.parametrize("name", list(LEVELS))
def test_child_and_therapist_found_at_the_measured_levels(scores, name) -> None:
    clip, s = clip_by_name(name), scores[name]
    child, therapist, _, _ = LEVELS[name]
    found = s.share(clip, "child")
    assert found is not None and found >= child, f"{name}: child found in {found:.1%}"
    if therapist is not None:
        got = s.share(clip, "therapist")
        assert got is not None and got >= therapist, f"{name}: therapist found in {got:.1%}"


def test_the_child_is_found_in_90_percent_of_the_frames_in_six_of_seven_clips(scores) -> None:
    reached = [n for n in LEVELS if (scores[n].share(clip_by_name(n), "child") or 0) >= 0.9]
    assert len(reached) >= 6, reached  # measured: all but ce (65.8 %)


def test_the_therapist_is_found_and_nobody_found_twice_over_the_seven_clips(scores) -> None:
    """A person lost by their region is looked for where they were last clearly seen and taken
    back at a lower pose flag; a near miss of the first frame's sweep is tried again on the
    next frames; a region that slid onto a neighbour gives way; two skeletons agreeing on the
    joints both see are one person; a new region whose skeleton the model does not find again
    where its landmarks point is not followed, and a region unsure of its person lying on
    someone else's joints reports nobody."""
    found = visible = 0
    for name in LEVELS:
        clip = clip_by_name(name)
        ids = [p.id for p in clip.with_role("therapist") if not p.partial]
        found += sum(scores[name].found[i] for i in ids)
        visible += sum(scores[name].visible[i] for i in ids)
    assert found / visible >= THERAPIST_TOTAL, f"therapist found in {found / visible:.1%}"
    duplicates = sum(scores[n].duplicate_frames for n in LEVELS)
    assert duplicates <= DUPLICATES_TOTAL, duplicates


@pytest.mark.parametrize("name", list(LEVELS))
def test_no_phantom_and_no_duplicate(scores, name) -> None:
    _, _, phantoms, duplicates = LEVELS[name]
    s = scores[name]
    assert len(s.phantom_tracks) <= phantoms, f"{name}: phantom tracks {s.phantom_tracks}"
    assert s.duplicate_frames <= duplicates, f"{name}: {s.duplicate_frames} duplicate frames"


def test_phantom_free_and_duplicate_free_where_measured_so(scores) -> None:
    """The robot, furniture and screens give no track of half a second in any of the seven
    clips, and in none of them is anybody found twice."""
    phantom_free = [n for n in LEVELS if not scores[n].phantom_tracks]
    assert len(phantom_free) == 7, phantom_free
    duplicate_free = {n for n in LEVELS if scores[n].duplicate_frames == 0}
    assert duplicate_free == set(LEVELS), duplicate_free


def test_roles_are_right_before_confirmation_in_six_of_the_seven_clips(scores) -> None:
    """From the evidence over whole tracks (sizes at a common floor, seated people at their
    seat, the floor geometry where it agrees with the sizes), with nothing confirmed."""
    right = {n for n in LEVELS if scores[n].roles_right}
    assert ROLES_RIGHT <= right, {n: scores[n].role_errors for n in LEVELS}
    assert len(right) >= 6


def test_the_adult_man_of_multi_cam01_is_not_taken_for_the_child(scores) -> None:
    """Two adults and a bystander: the heights fitted to the floor may prefer either way round,
    but the man, no smaller than the woman at the common floor, is never the child."""
    s = scores["multi_cam01"]
    assert s.roles.get("man") != "child", s.roles


def test_the_bystander_at_the_back_is_found(scores) -> None:
    """Pose2Sim single_cam02: the woman at the back right (about 140 px tall at 640 px) is
    followed through most of the clip, besides the man in every frame."""
    s = scores["single_cam02"]
    assert s.found["man"] >= 97
    assert s.found["bystander"] >= 60, s.found
    assert not s.phantom_tracks and s.duplicate_frames == 0
