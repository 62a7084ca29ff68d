"""SMPL meshes seen in 3D through open3d: a window where a display and OpenGL exist, and an
offscreen picture (PNG) for snapshots where open3d can render without a screen.

open3d renders offscreen through Vulkan (Mesa's lavapipe on a computer without a GPU); without
a usable driver it aborts the whole process rather than raising. Both views therefore run in a
child Python process that is handed the meshes in a temporary .npz: a failure is a sentence
here, never a crash of the application. The Qt skeleton views and the matplotlib snapshots
stay the default; these are for the crmh backend's meshes.

Camera frame in, as everywhere (x right, y down, z forward): the view looks along +z with up
-y, as the camera did, from far enough back that everyone fits the picture.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from clinic_app.domain.errors import ClinicError
from clinic_app.domain.palette import role_hex


class MeshViewUnavailable(ClinicError):
    """open3d could not open a window or render here (no display, OpenGL or Vulkan)."""


_CHILD = r"""
import json, sys
import numpy as np
spec = json.loads(sys.argv[1])
data = np.load(spec["meshes"])
import open3d as o3d

def scene_meshes(scene):
    meshes = []
    for key, colour in zip(scene["keys"], scene["colours"]):
        m = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(data[key]),
                                      o3d.utility.Vector3iVector(data["faces"]))
        m.compute_vertex_normals()
        m.paint_uniform_color(colour)
        meshes.append(m)
    return meshes, np.concatenate([data[k] for k in scene["keys"]])

w, h = spec["size"]
if spec["mode"] == "render":
    from open3d.visualization import rendering
    r = rendering.OffscreenRenderer(w, h)
    r.scene.set_background([1.0, 1.0, 1.0, 1.0])
    mat = rendering.MaterialRecord()
    mat.shader = "defaultLit"
    for scene in spec["scenes"]:
        r.scene.clear_geometry()
        meshes, pts = scene_meshes(scene)
        for i, m in enumerate(meshes):
            r.scene.add_geometry(f"body{i}", m, mat)
        # along +z as the camera looked, far enough back for everyone to fit the picture
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        half = 0.5 * max(hi[0] - lo[0], (hi[1] - lo[1]) * w / h) * 1.15
        dist = half / np.tan(np.radians(float(spec["fov_deg"]) / 2.0)) + 0.5 * (hi[2] - lo[2])
        centre = 0.5 * (lo + hi)
        r.setup_camera(float(spec["fov_deg"]), centre, centre - np.array([0.0, 0.0, dist]),
                       [0.0, -1.0, 0.0])
        o3d.io.write_image(scene["out"], r.render_to_image())
else:
    meshes, pts = scene_meshes(spec["scenes"][0])
    vis = o3d.visualization.Visualizer()
    if not vis.create_window(window_name=spec["title"], width=w, height=h,
                             visible=spec["mode"] == "window"):
        sys.exit("open3d could not open a window (no display or OpenGL)")
    for m in meshes:
        vis.add_geometry(m)
    ctl = vis.get_view_control()
    ctl.set_lookat(pts.mean(axis=0))
    ctl.set_front([0.0, 0.0, -1.0])
    ctl.set_up([0.0, -1.0, 0.0])
    out = spec["scenes"][0].get("out")
    if out:  # a picture of the window as drawn, then closed (checks)
        for _ in range(3):
            vis.poll_events()
            vis.update_renderer()
        vis.capture_screen_image(out, do_render=True)
    else:
        vis.run()
    vis.destroy_window()
print("MESH_VIEW_DONE")
"""

#: One scene: the bodies ((V, 3) m each) and their roles (colours), and where its picture goes.
Scene = tuple[Sequence[np.ndarray], Sequence[str] | None, Path | None]


def _hex_rgb(colour: str) -> list[float]:
    c = colour.lstrip("#")
    return [int(c[i:i + 2], 16) / 255.0 for i in (0, 2, 4)]


def _run_child(mode: str, scenes: Sequence[Scene], faces: np.ndarray, size: tuple[int, int],
               title: str, timeout_s: float | None, fov_deg: float = 60.0) -> None:
    if not scenes or any(not bodies for bodies, _r, _o in scenes):
        raise MeshViewUnavailable("There is no body to show in that frame.")
    with tempfile.TemporaryDirectory(prefix="clinic_meshview_") as tmp:
        data = Path(tmp) / "meshes.npz"
        arrays: dict[str, np.ndarray] = {}
        specs = []
        for k, (bodies, roles, out) in enumerate(scenes):
            names = list(roles) if roles is not None else ["unknown"] * len(bodies)
            keys = [f"s{k}b{i}" for i in range(len(bodies))]
            arrays |= {key: np.asarray(b, np.float64) for key, b in zip(keys, bodies,
                                                                         strict=True)}
            specs.append({"keys": keys, "colours": [_hex_rgb(role_hex(r)) for r in names],
                          "out": None if out is None else str(out)})
        np.savez(data, faces=np.asarray(faces, np.int32), **arrays)  # type: ignore[arg-type]
        spec = {"meshes": str(data), "mode": mode, "size": list(size), "title": title,
                "scenes": specs, "fov_deg": fov_deg}
        try:
            proc = subprocess.run([sys.executable, "-c", _CHILD, json.dumps(spec)],
                                  capture_output=True, text=True, timeout=timeout_s,
                                  env=dict(os.environ))
        except subprocess.TimeoutExpired:
            raise MeshViewUnavailable("open3d gave no {mode} within {timeout_s:g} s.",
                                      mode=mode, timeout_s=timeout_s) from None
    if proc.returncode != 0 or "MESH_VIEW_DONE" not in proc.stdout:
        lines = [x for x in (proc.stderr or proc.stdout).strip().splitlines() if x.strip()]
        tail = " | ".join(lines[-3:])[:400]
        what = "render offscreen" if mode == "render" else "open a 3D window"
        raise MeshViewUnavailable(
            "open3d cannot {what} on this computer (exit {returncode}); the skeleton views "
            "still show the run.", what=what, returncode=proc.returncode, details=tail)


def render_pngs(scenes: Sequence[tuple[Sequence[np.ndarray], Sequence[str] | None]],
                faces: np.ndarray, folder: str | Path, *, size: tuple[int, int] = (800, 600),
                fov_deg: float = 60.0, timeout_s: float | None = None) -> list[Path]:
    """One picture per scene (its bodies from the camera, coloured by role), each drawn by an
    offscreen renderer in a child process of its own, as scene0.png, scene1.png... in
    `folder`; MeshViewUnavailable where open3d cannot render here. timeout_s: per picture,
    None for 120 s (a CPU renderer on a busy computer takes many seconds a picture)."""
    outs = [Path(folder) / f"scene{k}.png" for k in range(len(scenes))]
    limit = timeout_s if timeout_s is not None else 120.0
    # one child process per picture: open3d's offscreen renderer (Filament on Mesa's Vulkan)
    # draws a second scene in the same process never (measured: one scene in 1.8 s, three
    # not within 200 s), and a fresh renderer costs well under a second
    for (bodies, roles), out in zip(scenes, outs, strict=True):
        _run_child("render", [(bodies, roles, out)], faces, size, "meshes", limit, fov_deg)
    if not all(o.is_file() for o in outs):
        raise MeshViewUnavailable("open3d rendered no picture.")
    return outs


def render_png(bodies: Sequence[np.ndarray], faces: np.ndarray, out: str | Path, *,
               roles: Sequence[str] | None = None, size: tuple[int, int] = (800, 600),
               fov_deg: float = 60.0, timeout_s: float | None = None) -> Path:
    """A picture of the meshes from the camera, offscreen, coloured by role, to `out` (PNG);
    MeshViewUnavailable where open3d cannot render here (no file is left then)."""
    from clinic_app.io.atomic import write_bytes

    with tempfile.TemporaryDirectory(prefix="clinic_meshpng_") as tmp:
        (png,) = render_pngs([(bodies, roles)], faces, tmp, size=size, fov_deg=fov_deg,
                             timeout_s=timeout_s)
        return write_bytes(Path(out), png.read_bytes())


def show_window(bodies: Sequence[np.ndarray], faces: np.ndarray, *,
                roles: Sequence[str] | None = None, title: str = "clinic_app meshes",
                size: tuple[int, int] = (1024, 768), capture: str | Path | None = None,
                timeout_s: float | None = None) -> None:
    """An open3d window with the meshes (turn with the mouse; close it to go on). With
    `capture`, the window is drawn, pictured to that PNG and closed (for checks)."""
    _run_child("window", [(bodies, roles, None if capture is None else Path(capture))], faces,
               size, title, timeout_s)
