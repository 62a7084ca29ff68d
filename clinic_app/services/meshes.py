"""SMPL meshes placed in the camera's frame: those of a stored run (every frame and person, to a
folder, or one frame for a 3D window or an offscreen picture), and those of one video frame
run through the network now.

A run of the crmh backend stores each person's SMPL parameters with their skeleton, and the
scale and translation that placed them, so its meshes are rebuilt without running the network
again and sit exactly where the run's joints are (CRMH-p by default).

For one frame of a video (frame_meshes), the crmh backend regresses an SMPL body per person; placement puts it at the translation of
eq. 1-2 (d = mu f / (s alpha)) with one focal length, `focal_px` (default: the frame's long
side, a 53 degree field of view, where the camera is not known), so the file shows everyone
where the camera saw them. For the meshes of a run placed by CRMH-p, see the run's skeletons.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from clinic_app.domain.errors import InvalidInput, ModelFilesMissing, RecordingError
from clinic_app.domain.skeleton import BODY_PARAMS

if TYPE_CHECKING:
    from clinic_app.domain.task import TaskContext
    from clinic_app.persistence.database import Database


def frame_meshes(video: str | Path, frame_index: int, out: str | Path, *,
                 model_dir: str | Path | None = None, focal_px: float | None = None,
                 estimator_options: dict[str, Any] | None = None,
                 model_files: Mapping[str, Any] | None = None) -> int:
    """Write the placed meshes of frame `frame_index` to `out` (.ply/.obj); returns how many."""
    import cv2

    from clinic_app.geometry.placement import translation_from_weak_perspective
    from clinic_app.io.meshes import check_mesh_path, write_meshes
    from clinic_app.pose.factory import get_backend

    check_mesh_path(out)  # before the network is loaded
    cap = cv2.VideoCapture(str(video))
    cap.set(cv2.CAP_PROP_POS_FRAMES, int(frame_index))
    ok, frame = cap.read()
    cap.release()
    if not ok:
        raise RecordingError("Frame {frame_index} of {video} cannot be read; choose a frame "
                             "the recording has.",
                             frame_index=frame_index, video=video)
    est: Any = get_backend("crmh").create(model_dir, model_files=model_files,
                                          **(estimator_options or {}))
    try:
        people = est.estimate(frame, int(frame_index))
        vertices = est.last_vertices
        faces = est.faces
    finally:
        est.close()
    h, w = frame.shape[:2]
    f = float(focal_px) if focal_px else float(max(h, w))
    bodies = []
    for person, verts in zip(people, vertices, strict=True):
        t = translation_from_weak_perspective(person.cam, person.box_xyxy, (w, h), f)
        bodies.append(np.asarray(verts, dtype=np.float64) + t)
    write_meshes(out, bodies, faces)
    return len(bodies)


@dataclass(frozen=True)
class PlacedBody:
    """One person's SMPL mesh in one frame of a run, placed as the run placed their joints."""

    frame: int
    track_id: int
    role: str
    vertices: np.ndarray  # (6890, 3) m, camera frame


class RunBodies:
    """The SMPL meshes of a stored run, rebuilt from the body parameters stored with its
    skeletons (persistence.bodies) through the SMPL model the model settings name: no network
    runs again. Placement is the run's own (CRMH-p by default): each body is scaled and moved
    as its joints were.
    """

    def __init__(self, db: Database, run_id: int, *, model_dir: str | Path | None = None,
                 model_files: Mapping[str, Any] | None = None) -> None:
        from clinic_app.persistence.repositories import RunRepository, SkeletonRepository
        from clinic_app.pose.crmh import files as crmh_files
        from clinic_app.pose.models import models_dir

        run = RunRepository(db).get_run(run_id)
        repo = SkeletonRepository(db)
        self.stored = repo.bodies(run_id)
        if not self.stored:
            raise InvalidInput("Run {run_id} ({backend}) holds no body meshes: only runs of "
                               "the crmh backend processed by this version store them; process "
                               "the recording with --backend crmh.",
                               run_id=run_id, backend=run.backend)
        self.roles = {t.track_id: str(t.role) for t in repo.tracks(run_id)}
        folder = Path(model_dir) if model_dir else models_dir()
        chosen = crmh_files.parse_chosen(model_files)
        states = [s for s in crmh_files.check_files(folder, need_checkpoint=False, chosen=chosen)
                  if not s.usable]
        if states:
            raise ModelFilesMissing("The meshes need the SMPL model: {crmh_files}.",
                                    crmh_files=crmh_files.describe(states))
        self._model = crmh_files.load_body_model(folder, chosen)
        self._body: Any = None
        self.faces = np.asarray(self._model.faces, dtype=np.int32)

    @property
    def frames(self) -> list[int]:
        """Every frame with at least one placed body, in order."""
        out: set[int] = set()
        for frames, rows in self.stored.values():
            out |= {int(f) for f, r in zip(frames, rows, strict=True) if np.isfinite(r).all()}
        return sorted(out)

    def bodies(self, frames: Iterable[int] | None = None, batch: int = 64) -> Iterator[PlacedBody]:
        """The placed bodies of `frames` (default: all), by track then frame."""
        import torch

        from clinic_app.pose.crmh.smpl import SMPLBody

        if self._body is None:
            self._body = SMPLBody(self._model)
        wanted = None if frames is None else {int(f) for f in frames}
        for tid in sorted(self.stored):
            frames_t, rows = self.stored[tid]
            keep = np.isfinite(rows).all(axis=1)
            if wanted is not None:
                keep &= np.isin(frames_t, list(wanted))
            sel_frames, sel = frames_t[keep], rows[keep]
            for i in range(0, len(sel), batch):
                part = torch.from_numpy(np.ascontiguousarray(sel[i:i + batch]))
                rotmats = part[:, :BODY_PARAMS - 10].reshape(-1, 24, 3, 3)
                with torch.inference_mode():
                    verts = self._body(part[:, BODY_PARAMS - 10:BODY_PARAMS], rotmats)[
                        "vertices"].numpy().astype(np.float64)
                scale = part[:, BODY_PARAMS].numpy().astype(np.float64)
                shift = part[:, BODY_PARAMS + 1:].numpy().astype(np.float64)
                placed = verts * scale[:, None, None] + shift[:, None, :]
                for f, v in zip(sel_frames[i:i + batch], placed, strict=True):
                    yield PlacedBody(int(f), tid, self.roles.get(tid, "unknown"), v)


def mesh_name(body: PlacedBody, suffix: str) -> str:
    """frame000012_track3_child.ply: sorted by frame, then person."""
    return f"frame{body.frame:06d}_track{body.track_id}_{body.role}{suffix}"


def export_run_meshes(db: Database, run_id: int, folder: str | Path, *, suffix: str = ".ply",
                      model_dir: str | Path | None = None,
                      model_files: Mapping[str, Any] | None = None,
                      frames: Iterable[int] | None = None, overwrite: bool = False,
                      task: TaskContext | None = None) -> list[Path]:
    """One mesh file per frame and person of run `run_id` in `folder` (created), named by
    mesh_name; returns the files. Existing files of those names are refused unless
    `overwrite`, before anything is written; each file is written whole or not at all."""
    from clinic_app.io.meshes import check_mesh_path, write_meshes

    check_mesh_path(f"mesh{suffix}")
    run = RunBodies(db, run_id, model_dir=model_dir, model_files=model_files)
    target = Path(folder)
    if target.exists() and not target.is_dir():
        raise InvalidInput("{target} is a file; the meshes of a run go into a folder.",
                           target=target)
    wanted = run.frames if frames is None else sorted({int(f) for f in frames})
    if not overwrite and target.is_dir():
        taken = sorted(p.name for p in target.glob(f"frame*_track*{suffix}")
                       if _frame_of(p.name) in set(wanted))
        if taken:
            raise InvalidInput("{target} already holds {taken} mesh files of these frames "
                               "(first: {taken2}); add --overwrite or choose another folder.",
                               target=target, taken=len(taken), taken2=taken[0])
    target.mkdir(parents=True, exist_ok=True)
    written = []
    total = max(1, sum(int(np.isin(f, wanted).sum()) for f, _ in run.stored.values()))
    for body in run.bodies(wanted):
        if task is not None:
            task.check_cancelled()
        written.append(write_meshes(target / mesh_name(body, suffix), [body.vertices],
                                    run.faces))
        if task is not None and len(written) % 10 == 0:
            task.progress(len(written) / total, "{count} meshes written", count=len(written))
    return written


def _frame_of(name: str) -> int | None:
    try:
        return int(name[len("frame"):].split("_", 1)[0])
    except ValueError:
        return None


def frame_bodies(db: Database, run_id: int, frame: int, *,
                 model_dir: str | Path | None = None,
                 model_files: Mapping[str, Any] | None = None) -> tuple[list[PlacedBody],
                                                                        np.ndarray]:
    """The placed bodies of one frame of a run and the faces; InvalidInput naming the frames
    that have bodies where this one has none."""
    run = RunBodies(db, run_id, model_dir=model_dir, model_files=model_files)
    found = list(run.bodies([frame]))
    if not found:
        frames = run.frames
        raise InvalidInput("Frame {frame} of run {run_id} has no body; frames {frames} to "
                           "{frames2} have ({frames3} of them).",
                           frame=frame, run_id=run_id, frames=frames[0], frames2=frames[-1], frames3=len(frames))
    return found, run.faces
