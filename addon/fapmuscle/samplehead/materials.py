"""Material names per polygon (written as OBJ `usemtl`, with a matching .mtl), so a viewer shows
lips, brows, the inside of the mouth, iris and pupil without extra files."""

import numpy as np

from .parts import IRIS, PUPIL
from .regions import BROWS, LIPS

# name -> diffuse colour (linear RGB)
COLORS = {
    "skin": (0.62, 0.37, 0.27), "hair": (0.06, 0.035, 0.02), "lips": (0.45, 0.13, 0.11), "brows": (0.07, 0.04, 0.02),
    "mouth": (0.30, 0.06, 0.06), "sclera": (0.72, 0.68, 0.64), "iris": (0.16, 0.09, 0.04),
    "pupil": (0.01, 0.01, 0.01), "teeth": (0.85, 0.82, 0.72), "tongue": (0.60, 0.22, 0.24),
}


def _by_size(polys):
    """Polygons grouped by corner count: yields (indices into polys, (n, k) corner array)."""
    sizes = np.fromiter((len(p) for p in polys), np.int64, len(polys))
    for k in np.unique(sizes):
        idx = np.nonzero(sizes == k)[0]
        yield idx, np.array([polys[i] for i in idx], np.int64).reshape(len(idx), k)


def skin_materials(polys, regions, cavity_vertex, hair_vertex, red_vertex):
    """Per skin polygon: mouth inside the cavity, short hair, lips where all corners are on the
    vermilion (red_vertex) or lip edges, brows where all but one corner are, else skin."""
    names = np.array(["skin", "brows", "lips", "hair", "mouth"])
    code = np.zeros(len(polys), np.int64)
    for idx, a in _by_size(polys):
        r = regions[a]
        c = np.zeros(len(idx), np.int64)
        c[(r == BROWS).sum(axis=1) >= a.shape[1] - 1] = 1
        c[((r == LIPS) & red_vertex[a]).all(axis=1)] = 2
        c[hair_vertex[a].all(axis=1)] = 3
        c[cavity_vertex[a].any(axis=1)] = 4
        code[idx] = c
    return names[code].tolist()


def eyeball_materials(polys, labels):
    """A face is pupil or iris when all its corners are."""
    labels = np.asarray(labels)
    names = np.array(["sclera", "iris", "pupil"])
    out = np.zeros(len(polys), np.int64)
    for idx, a in _by_size(polys):
        low = labels[a].min(axis=1)
        out[idx] = np.where(low == PUPIL, 2, np.where(low == IRIS, 1, 0))
    return names[out].tolist()


def part_materials(name, polys, info):
    if name.startswith("eyeball"):
        return eyeball_materials(polys, info["labels"])
    return [("teeth" if name.startswith("teeth") else "tongue")] * len(polys)
