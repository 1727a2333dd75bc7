"""The sample head's colours. The skin's hair, brows and lips are smooth masks, one per vertex
colour channel (written as OBJ `v x y z r g b`), which the shader turns into colour borders
inside the polygons; per-polygon materials are left only where the geometry itself has an edge:
the mouth's inside, and the iris and pupil rings of the eyeballs. A viewer without the shader
still gets the .mtl's colours."""

import numpy as np

from .parts import IRIS, PUPIL

# name -> diffuse colour (linear RGB): the .mtl, and the shader's colours
COLORS = {
    "skin": (0.62, 0.37, 0.27), "hair": (0.06, 0.035, 0.02), "lips": (0.45, 0.13, 0.11), "brows": (0.07, 0.04, 0.02),
    "mouth": (0.30, 0.06, 0.06), "sclera": (0.72, 0.68, 0.64), "iris": (0.16, 0.09, 0.04),
    "pupil": (0.01, 0.01, 0.01), "teeth": (0.85, 0.82, 0.72), "tongue": (0.60, 0.22, 0.24),
}
MASKS = ("hair", "brows", "lips")  # the skin's vertex colour channels r, g, b
# A channel holds 0.5 + d / (2 MASK_RANGE) for the signed angular distance d (radians) from the
# mask's edge: linear across the polygons, so the shader's edge at 0.5 cuts them smoothly.
MASK_RANGE = 0.5


def encode(distance):
    return np.clip(0.5 + np.asarray(distance, float) / (2 * MASK_RANGE), 0.0, 1.0)


def skin_colors(hair, brows, lips):
    """(n, 3) vertex colours from the three signed distance fields (radians, > 0 inside)."""
    return np.stack([encode(hair), encode(brows), encode(lips)], axis=1)


def _by_size(polys):
    """Polygons grouped by corner count: yields (indices into polys, (n, k) corner array)."""
    sizes = np.fromiter((len(p) for p in polys), np.int64, len(polys))
    for k in np.unique(sizes):
        idx = np.nonzero(sizes == k)[0]
        yield idx, np.array([polys[i] for i in idx], np.int64).reshape(len(idx), k)


def skin_materials(polys, cavity_vertex):
    """Per skin polygon: mouth inside the cavity, else skin (the masks colour the rest)."""
    names = np.array(["skin", "mouth"])
    code = np.zeros(len(polys), np.int64)
    for idx, a in _by_size(polys):
        code[idx] = cavity_vertex[a].any(axis=1)
    return names[code].tolist()


def eyeball_materials(polys, labels):
    """A face is pupil or iris when all its corners are (the rings are vertex rings)."""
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
