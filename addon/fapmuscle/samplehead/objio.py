"""write_obj (OBJ axes: Y up, facing +Z) and write_fp_json (Blender axes) for a Head."""

import json
from pathlib import Path

import numpy as np

from ..parts.kinds import PART_NAMES
from .materials import COLORS


def to_obj_axes(v):
    """Blender (x, y, z) -> OBJ (x, z, -y): what Blender's importer turns back into (x, y, z)."""
    v = np.asarray(v, float)
    return np.stack([v[:, 0], v[:, 2], -v[:, 1]], axis=1)


def _vertex_lines(v, colors=None):
    """`v x y z`, or `v x y z r g b` with vertex colours (Blender's importer reads them)."""
    v = to_obj_axes(v) + 0.0  # + 0.0 turns -0.0 into 0.0 so the bytes do not depend on signs of zero
    if colors is None:
        return "".join("v %.6f %.6f %.6f\n" % tuple(p) for p in np.round(v, 6) + 0.0)
    rows = np.hstack([np.round(v, 6) + 0.0, np.asarray(colors, float)])
    return "".join("v %.6f %.6f %.6f %.6f %.6f %.6f\n" % tuple(p) for p in rows)


def _face_lines(polys, offset, mats):
    out, current = [], None
    for p, m in zip(polys, mats):
        if m != current:
            out.append(f"usemtl {m}\n")
            current = m
        out.append("f " + " ".join(str(i + offset) for i in p) + "\n")
    return "".join(out)


def write_mtl(path):
    with open(path, "w", newline="\n") as f:
        for name, c in COLORS.items():
            f.write(f"newmtl {name}\nKd {c[0]:.3f} {c[1]:.3f} {c[2]:.3f}\nKs 0.100 0.100 0.100\nNs 30\n\n")


def write_obj(head, path):
    """One OBJ object per piece: `o skin`, then the parts; vertex order as in the Head. The
    materials go to a .mtl beside it (same name)."""
    objects = [("skin", head.skin_vertices, head.skin_polygons)]
    objects += [(n, *head.parts[n]) for n in PART_NAMES if n in head.parts]
    path = Path(path)
    mtl = path.with_suffix(".mtl")
    write_mtl(mtl)
    out = ["# fapmuscle sample head (sample_scenes/samplehead); OBJ axes: Y up, facing +Z\n",
           f"mtllib {mtl.name}\n"]
    offset = 1
    for name, verts, polys in objects:
        out.append(f"o {name}\n")
        out.append(_vertex_lines(verts, head.vertex_colors.get(name)))
        out.append("s 1\n")
        mats = head.face_materials.get(name) or ["skin"] * len(polys)
        out.append(_face_lines(polys, offset, mats))
        offset += len(verts)
    with open(path, "w", newline="\n") as f:
        f.write("".join(out))


def fp_document(head):
    return {"axes": "blender", "feature_points": head.feature_points,
            "region_names": list(head.region_names), "regions": [int(r) for r in head.regions],
            "parts": head.part_info, "shape": head.shape}


def write_fp_json(head, path):
    with open(path, "w", newline="\n") as f:
        json.dump(fp_document(head), f, indent=None, separators=(",", ":"), sort_keys=False)
        f.write("\n")
