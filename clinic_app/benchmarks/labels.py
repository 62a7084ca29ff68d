"""Who is where in the reference clips: labels made by eye, and the rules that score a run.

The labels live in tests/data/people_labels.json (no image data: boxes, roles and frame
ranges only), shared by `clinic-app bench children` and the tests. Format (version 1):

    {"format": 1, "clips": [{
        "name": "as",                       short name used in tables and on the command line
        "file": "mmasd/as_...gif",          path under the shared reference data (../shared/data)
        "frames": 121, "width": 200, "height": 115, "fps": 30.0,
        "scene": "...",                     one sentence for the reader
        "people": [{
            "id": "child",                  unique in the clip
            "role": "child",                child | therapist | other (an adult who is neither:
                                            a parent, an operator, a helper, a bystander)
            "accept": ["child"],            roles a run may give this person and be right
                                            (more than one where the labeller could not tell
                                            by eye which adult is the therapist)
            "visible": [[0, 120]],          inclusive frame ranges where the person is in view
            "boxes": [[frame, x0, y0, x1, y1], ...],
                                            key frames of the visible extent, arms included, in
                                            the recording's pixels; linear in between, held
                                            before the first and after the last key frame
            "partial": false,               mostly hidden or cut by the frame's edge: found or
                                            not, this person is not scored for being found
            "note": "..."}],
        "not_people": [{"what": "NAO robot", "box": [x0, y0, x1, y1]}],
                                            things a detector may take for a person
        "ambiguous": [{"what": "...", "box": [...]}]}]}
                                            regions the labeller could not call: a track there
                                            is neither a person found nor a phantom

Frames are numbered as OpenCV decodes the file (0 first). The rules that turn a run's tracks
into figures (found, phantom, duplicate, roles right) are in clinic_app.benchmarks.people_score.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from clinic_app.domain.errors import InvalidInput

LABELS_FORMAT = 1
REPO_ROOT = Path(__file__).resolve().parents[2]
#: Where the labels are kept (in the repository, beside the tests that use them).
LABELS_PATH = REPO_ROOT / "tests" / "data" / "people_labels.json"
#: The shared reference data (../shared/data from the repository root).
SHARED_DATA = REPO_ROOT.parent / "shared" / "data"

ROLES = ("child", "therapist", "other")


@dataclass(frozen=True)
class LabelledThing:
    """Something in view that is not a person, or a region the labeller could not call."""

    what: str
    box: tuple[float, float, float, float]


@dataclass(frozen=True)
class LabelledPerson:
    """One person of a clip as labelled by eye (see the module docstring)."""

    id: str
    role: str
    accept: tuple[str, ...]
    visible: tuple[tuple[int, int], ...]
    keys: np.ndarray  # (K, 5): frame, x0, y0, x1, y1 (px), sorted by frame
    partial: bool = False
    note: str = ""

    def visible_at(self, frame: int) -> bool:
        return any(a <= frame <= b for a, b in self.visible)

    def visible_frames(self, n_frames: int) -> np.ndarray:
        """Frame indices (int) in 0..n_frames-1 where the person is in view."""
        return np.array([f for f in range(n_frames) if self.visible_at(f)], np.int64)

    def box_at(self, frame: int) -> np.ndarray:
        """(4,) xyxy px at `frame`, interpolated between key frames (held outside them)."""
        k = self.keys
        return np.array([np.interp(frame, k[:, 0], k[:, c]) for c in range(1, 5)])


@dataclass(frozen=True)
class LabelledClip:
    name: str
    file: str
    frames: int
    width: int
    height: int
    fps: float
    scene: str
    people: tuple[LabelledPerson, ...]
    not_people: tuple[LabelledThing, ...] = ()
    ambiguous: tuple[LabelledThing, ...] = ()

    def path(self, data_dir: Path | None = None) -> Path:
        return (data_dir or SHARED_DATA) / self.file

    def with_role(self, role: str) -> list[LabelledPerson]:
        return [p for p in self.people if p.role == role]

    @property
    def is_therapy(self) -> bool:
        """A real therapy clip (with a labelled child), as opposed to an adults-only one."""
        return bool(self.with_role("child"))


def _box(values: Sequence[Any], where: str) -> tuple[float, float, float, float]:
    if len(values) != 4:
        raise InvalidInput(f"{where}: a box is [x0, y0, x1, y1], not {list(values)}.")
    x0, y0, x1, y1 = (float(v) for v in values)
    if not (x1 > x0 and y1 > y0):
        raise InvalidInput(f"{where}: the box {list(values)} is empty.")
    return x0, y0, x1, y1


def _person(d: dict[str, Any], clip: str) -> LabelledPerson:
    where = f"{clip}/{d.get('id')}"
    role = str(d["role"])
    accept = tuple(str(r) for r in d.get("accept", [role]))
    if role not in ROLES or any(r not in ROLES for r in accept) or role not in accept:
        raise InvalidInput(f"{where}: roles must be among {ROLES} and include its own role.")
    keys = []
    for row in d["boxes"]:
        if len(row) != 5:
            raise InvalidInput(f"{where}: a key box is [frame, x0, y0, x1, y1], not {row}.")
        keys.append([float(row[0]), *_box(row[1:], where)])
    if not keys:
        raise InvalidInput(f"{where}: at least one key box is needed.")
    visible = tuple((int(a), int(b)) for a, b in d["visible"])
    return LabelledPerson(
        id=str(d["id"]), role=role, accept=accept, visible=visible,
        keys=np.array(sorted(keys), np.float64), partial=bool(d.get("partial", False)),
        note=str(d.get("note", "")),
    )


def load_labels(path: Path | None = None) -> list[LabelledClip]:
    """Every labelled clip, in the file's order; InvalidInput for a malformed file."""
    path = path or LABELS_PATH
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    if data.get("format") != LABELS_FORMAT:
        raise InvalidInput(f"{path}: label format {data.get('format')} is not {LABELS_FORMAT}.")
    clips = []
    for c in data["clips"]:
        people = tuple(_person(p, c["name"]) for p in c["people"])
        if len({p.id for p in people}) != len(people):
            raise InvalidInput(f"{path}: person ids repeat in clip {c['name']}.")
        clips.append(LabelledClip(
            name=str(c["name"]), file=str(c["file"]), frames=int(c["frames"]),
            width=int(c["width"]), height=int(c["height"]), fps=float(c["fps"]),
            scene=str(c.get("scene", "")), people=people,
            not_people=tuple(LabelledThing(str(t["what"]), _box(t["box"], c["name"]))
                             for t in c.get("not_people", [])),
            ambiguous=tuple(LabelledThing(str(t["what"]), _box(t["box"], c["name"]))
                            for t in c.get("ambiguous", [])),
        ))
    return clips


def clip_by_name(name: str, path: Path | None = None) -> LabelledClip:
    for clip in load_labels(path):
        if clip.name == name:
            return clip
    raise InvalidInput(f"No labelled clip is called {name!r}.")
