"""Material names per polygon (written as OBJ `usemtl`, with a matching .mtl), so a viewer shows
lips, brows, the inside of the mouth, iris and pupil without extra files."""

import numpy as np

from .parts import IRIS, PUPIL
from .regions import BROWS, LIPS

# name -> diffuse colour (linear RGB)
COLORS = {
    "skin": (0.80, 0.52, 0.40), "hair": (0.06, 0.035, 0.02), "lips": (0.62, 0.24, 0.22), "brows": (0.07, 0.04, 0.02),
    "mouth": (0.30, 0.06, 0.06), "sclera": (0.72, 0.68, 0.64), "iris": (0.16, 0.09, 0.04),
    "pupil": (0.01, 0.01, 0.01), "teeth": (0.85, 0.82, 0.72), "tongue": (0.60, 0.22, 0.24),
}


def skin_materials(polys, regions, cavity_vertex, hair_vertex):
    """Per skin polygon: mouth inside the cavity, lips, brows or short hair where (nearly) all
    corners are, else skin."""
    out = []
    for p in polys:
        r = regions[p]
        if cavity_vertex[p].any():
            out.append("mouth")
        elif hair_vertex[p].all():
            out.append("hair")
        elif (r == LIPS).all():
            out.append("lips")
        elif (r == BROWS).sum() >= len(p) - 1:
            out.append("brows")
        else:
            out.append("skin")
    return out


def eyeball_materials(polys, labels):
    labels = np.asarray(labels)
    names = {PUPIL: "pupil", IRIS: "iris"}
    return [names.get(int(labels[p].min()), "sclera") for p in polys]


def part_materials(name, polys, info):
    if name.startswith("eyeball"):
        return eyeball_materials(polys, info["labels"])
    return [("teeth" if name.startswith("teeth") else "tongue")] * len(polys)
