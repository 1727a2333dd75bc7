"""ICT-FaceKit's captured shapes, read as the benchmark needs them: the neutral head in Blender
axes, its skin part, the kit's reference feature points and the per-shape displacements."""

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import FapmuscleError
from ..io.axes import to_blender
from ..io.obj import ObjFile

MESH = "generic_neutral_mesh.obj"
SHAPES = "expressions_dev.npz"
POINTS = "fp_reference.json"
SKIN_VERTICES = 14062  # the skin part comes first in the kit's OBJ
FACE_VERTICES = 9409  # vertices 0-9408: the face area the error is measured over


@dataclass
class Capture:
    vertices: np.ndarray  # (SKIN_VERTICES, 3) neutral skin, Blender axes, cm
    polygons: list  # the skin's polygons
    points: dict  # FDP id -> list of skin vertex indices (a point is their mean)
    names: list  # shape names
    displacements: np.ndarray  # (shapes, SKIN_VERTICES, 3), Blender axes, cm

    def point_positions(self, positions):
        """FDP id -> (3,) mean of the point's vertices in `positions`."""
        return {fdp: positions[ids].mean(axis=0) for fdp, ids in self.points.items()}


def _require(path):
    if not path.exists():
        raise FapmuscleError(f"{path} is absent: the realism benchmark reads ICT-FaceKit's "
                             "captures from ../shared/data/faces/ict (or --data DIR)")
    return path


def _shapes(path, n, R):
    try:
        data = np.load(path)
        names, disp = [str(s) for s in data["names"]], np.asarray(data["displacement"], float)
    except (OSError, ValueError, KeyError) as exc:
        raise FapmuscleError(f"{path}: expected arrays 'names' and 'displacement' ({exc})") from exc
    if disp.ndim != 3 or disp.shape[0] != len(names) or disp.shape[1:] != (n, 3):
        raise FapmuscleError(f"{path}: 'displacement' has shape {disp.shape}, expected "
                             f"({len(names)}, {n}, 3) for the mesh's {n} vertices")
    if not np.isfinite(disp).all():
        raise FapmuscleError(f"{path}: 'displacement' has values that are not finite")
    return names, disp[:, :SKIN_VERTICES] @ R.T


def _points(path):
    try:
        ref = json.loads(path.read_text())["feature_points"]
        points = {fdp: [int(v) for v in p["vertices"]] for fdp, p in ref.items()}
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise FapmuscleError(f"{path}: expected feature_points with 'vertices' ({exc})") from exc
    for fdp, ids in points.items():
        if not ids or not all(0 <= v < FACE_VERTICES for v in ids):
            raise FapmuscleError(f"{path}: feature point {fdp} has vertices {ids}, expected "
                                 f"indices in the face area (0-{FACE_VERTICES - 1})")
    return points


def load_capture(folder):
    folder = Path(folder)
    obj = ObjFile(_require(folder / MESH))
    if len(obj.vertices) < SKIN_VERTICES:
        raise FapmuscleError(f"{folder / MESH}: {len(obj.vertices)} vertices, expected ICT's "
                             f"head (at least {SKIN_VERTICES})")
    R = to_blender("+Z", "+Y")
    V = obj.vertices[:SKIN_VERTICES] @ R.T
    polys = [list(map(int, p)) for ps in obj.objects.values() for p in ps
             if max(p) < SKIN_VERTICES]
    names, disp = _shapes(_require(folder / SHAPES), len(obj.vertices), R)
    return Capture(np.ascontiguousarray(V), polys, _points(_require(folder / POINTS)), names, disp)
