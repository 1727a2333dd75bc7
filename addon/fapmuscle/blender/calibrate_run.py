"""Fit to Shapes on a rigged object: its rig as a calibration.RigModel, targets from its shape
keys, OBJ files with its vertex order, or ICT-FaceKit's dev shapes, and the fitted constants
written back to its region settings. The operator and the `calibrate` job share it."""

import numpy as np

from ..calibration import RigModel
from ..core import _core
from ..errors import FapmuscleError
from ..fap_names import zeros
from . import compat, rig_store
from .properties import REGION_KEYS

OWN_KEYS = (rig_store.BASIS_KEY, rig_store.PREVIEW_KEY)  # never targets
BAKED_PREFIX = "fap:"  # the bake's own keys


def model_of(obj, face_vertices=None):
    """The RigModel of a rigged object: every vertex of it (its first `face_vertices` with that
    given) is the face area the error is measured over."""
    if not rig_store.is_rigged(obj):
        raise FapmuscleError(f"'{obj.name}' has no FAP Muscle rig: build one first")
    rig = rig_store.face_rig(obj)
    rest = np.array(rig.evaluate(zeros())["skin"], dtype=np.float64)
    n = len(rest)
    if face_vertices is not None and not 0 < face_vertices <= n:
        raise FapmuscleError(f"face area of {face_vertices} vertices: '{obj.name}' has {n}")
    face = np.arange(face_vertices or n)
    points = {}
    for fp in obj.fapmuscle.feature_points:
        if fp.object != "skin":  # on a part (a pupil): the targets give no part
            continue
        if 0 <= fp.vertex < len(face):
            points[fp.fdp] = [int(fp.vertex)]
        elif fp.vertex < 0:  # between vertices (the mean of two lid landmarks): the nearest
            co = rig_store.local_to_face(obj, [tuple(fp.co)])[0]
            points[fp.fdp] = [int(np.argmin(np.linalg.norm(rest[face] - co, axis=1)))]
    settings = rig_store.rig_settings(obj)
    inputs = rig_store.build_inputs(obj)  # the face's pieces and regions: read once

    def build(regions):
        s = rig_store.rig_settings(obj)
        for name, values in regions.items():
            s.set_region(name, **values)
        return rig_store.make_rig(obj, inputs, settings=s)

    return RigModel(rest=rest, face=face, points=points,
                    regions=settings.to_dict()["regions"], build=build)


def candidate_keys(obj):
    """The shape keys of `obj` that can be targets: not Basis, the preview or a bake's."""
    keys = obj.data.shape_keys
    if keys is None:
        return []
    return [kb.name for kb in keys.key_blocks
            if kb.name not in OWN_KEYS and not kb.name.startswith(BAKED_PREFIX)
            and kb != keys.reference_key]


def shape_key_targets(obj, model, names):
    """[(name, (F, 3) displacement)] of the shape keys `names` of `obj`."""
    keys = obj.data.shape_keys
    out = []
    for name in names:
        kb = keys.key_blocks.get(name) if keys is not None else None
        if kb is None:
            raise FapmuscleError(f"'{obj.name}' has no shape key {name!r}")
        co = np.empty(len(kb.data) * 3, dtype=np.float32)
        compat.shape_key_get_co(kb, co)
        local = co.reshape(-1, 3).astype(np.float64)
        out.append((name, model.target_displacement(rig_store.local_to_face(obj, local),
                                                    f"shape key '{name}'")))
    return out


def obj_file_targets(obj, model, paths):
    """[(file stem, displacement)] of OBJ files with the rigged mesh's vertex order, their
    coordinates the mesh's own: Blender's OBJ importer keeps a file's coordinates as the mesh's
    and turns its axes by the object's transform, and its exporter undoes both."""
    from ..io.obj import ObjFile

    out = []
    for path in paths:
        local = ObjFile(path).vertices
        out.append((_stem(path, out), model.target_displacement(
            rig_store.local_to_face(obj, local), f"target {path}")))
    return out


def ict_targets(obj, model, data_dir, shapes=None):
    """[(shape, displacement)] of ICT-FaceKit's dev shapes on a rig of the kit's head (the OBJ
    imported as it ships: its vertex order, and its coordinates as the mesh's, so the shapes'
    displacements in the OBJ's axes are the mesh's own)."""
    from ..realism.capture import SHAPES

    path = f"{data_dir}/{SHAPES}"
    try:
        data = np.load(path)
        names, disp = [str(s) for s in data["names"]], np.asarray(data["displacement"], float)
    except (OSError, ValueError, KeyError) as exc:
        raise FapmuscleError(f"{path}: expected arrays 'names' and 'displacement' ({exc})") from exc
    unknown = sorted(set(shapes or ()) - set(names))
    if unknown:
        raise FapmuscleError(f"{path}: no shape {', '.join(unknown)} (it has {', '.join(names)})")
    local = rig_store.neutral_positions(obj)
    if disp.shape[1] != len(local):
        raise FapmuscleError(f"{path}: shapes of {disp.shape[1]} vertices, '{obj.name}' has "
                             f"{len(local)}: rig ICT's generic_neutral_mesh.obj as it ships")
    return [(n, model.target_displacement(rig_store.local_to_face(obj, local + d),
                                          f"{path}: {n}"))
            for n, d in zip(names, disp) if not shapes or n in shapes]


def _stem(path, taken):
    from pathlib import Path

    stem, names = Path(path).stem, {n for n, _ in taken}
    return stem if stem not in names else str(path)


def region_names(text):
    """The regions named in 'lips, cheeks' (None for all: an empty text)."""
    names = [n.strip() for n in text.split(",") if n.strip()]
    bad = [n for n in names if n not in _core.REGIONS]
    if bad:
        raise FapmuscleError(f"regions {', '.join(bad)}: use names from "
                             f"{', '.join(_core.REGIONS)}")
    return names or None


def apply(obj, regions):
    """Write fitted {region: {key: value}} into the object's region settings (one rebuild)."""
    if not obj.fapmuscle.regions:
        rig_store.store_settings(obj, _core.RigSettings())
    for r in obj.fapmuscle.regions:
        for k, v in regions.get(r.name, {}).items():
            if k in REGION_KEYS:
                setattr(r, k, float(v))
    rig_store.touch(obj)


def summary_lines(report):
    """One line per target, 'name: before -> after', and the time taken."""
    lines = [f"{t['name']}: {t['before']:.3f} -> {t['after']:.3f}" for t in report["targets"]]
    lines.append(f"relative RMS error over the face area, before -> after "
                 f"({report['seconds']:.0f} s)")
    if report.get("guard") and not report["fitted"]:
        lines.append("no change of the constants made every target better: they stay (allow "
                     "trade-offs to fit the total instead)")
    return lines
