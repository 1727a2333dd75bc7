"""Shared helpers of the rig tests: sample heads, their rigs, and geometric checks."""

import functools

import numpy as np

from fapmuscle.core import _core

TABLE = _core.fap_table()
# The test faces: two densities, the second with a non-default shape.
HEADS = [(2500, None), (5000, {"face_width": 1.15, "jaw_width": 0.85, "lip_thickness": 1.2})]


@functools.lru_cache(maxsize=None)
def head(n, shape_items=None):
    from fapmuscle.samplehead import generate

    return generate(vertices=n, shape=dict(shape_items) if shape_items else None)


def head_for(spec):
    n, shape = spec
    return head(n, tuple(sorted(shape.items())) if shape else None)


@functools.lru_cache(maxsize=None)
def _rig(n, shape_items):
    h = head(n, shape_items)
    return _core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                         parts=h.parts)


def rig_for(spec):
    n, shape = spec
    return _rig(n, tuple(sorted(shape.items())) if shape else None)


def faps(**values):
    """(68,) array from FAP numbers given as f3=..., f19=..."""
    f = np.zeros(68)
    for k, v in values.items():
        f[int(k[1:]) - 1] = v
    return f


def one(fap, value):
    f = np.zeros(68)
    f[fap - 1] = value
    return f


def commanded(rig, fap, value):
    """The displacement the standard puts the FAP's feature point at, (3,)."""
    row = TABLE[fap - 1]
    d = np.zeros(3)
    d[row["axis"]] = row["sign"] * value * rig.fapu[row["unit"]]
    return d


def point_of(h, fdp):
    """(object name, vertex index) of a feature point on the head."""
    p = h.feature_points[fdp]
    return p["object"], p["vertex"]


def rest_of(h, obj):
    return h.skin_vertices if obj == "skin" else h.parts[obj][0]


def polygon_normals(verts, polys):
    """Newell normals (not normalised), one per polygon."""
    out = np.zeros((len(polys), 3))
    for rows, corners in _by_size(tuple(map(tuple, polys))):
        p = verts[corners]  # (polygons, size, 3)
        out[rows] = np.cross(p, np.roll(p, -1, axis=1)).sum(axis=1)
    return out


@functools.lru_cache(maxsize=8)
def _by_size(polys):
    """[(polygon indices, (k, size) corner array)] per polygon size."""
    sizes = np.array([len(q) for q in polys])
    return [(np.flatnonzero(sizes == n), np.array([q for q in polys if len(q) == n]))
            for n in np.unique(sizes)]


def inverted_polygons(rest, posed, polys):
    """Indices of polygons whose normal turned by more than 90 degrees."""
    a = polygon_normals(rest, polys)
    b = polygon_normals(posed, polys)
    return np.nonzero((a * b).sum(axis=1) < 0)[0]


def mirror_map(verts, midline=0.0):
    """For each vertex, the index of its mirror image across x = midline (nearest), and the
    distance to it."""
    m = verts.copy()
    m[:, 0] = 2 * midline - m[:, 0]
    # Grid hashing would be faster; the test heads are small enough for chunked brute force.
    idx = np.empty(len(verts), dtype=np.int64)
    dist = np.empty(len(verts))
    for s in range(0, len(verts), 512):
        d = ((m[s:s + 512, None, :] - verts[None, :, :]) ** 2).sum(axis=2)
        idx[s:s + 512] = d.argmin(axis=1)
        dist[s:s + 512] = np.sqrt(d.min(axis=1))
    return idx, dist


def translation_faps(rig):
    """Low-level FAPs with a feature point that translate it, supported on this rig."""
    return [r["number"] for r in TABLE[2:]
            if r["kind"] == "translation" and r["fdp"] and r["number"] not in rig.unsupported_faps]
