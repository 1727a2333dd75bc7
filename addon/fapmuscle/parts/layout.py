"""How a face's pieces feed the core, and how the core's output goes back to every object's own
vertices: the skin pieces (cropped to the head) are the core's skin, eyeballs, teeth and tongue
are its parts (pieces of one kind merged), lashes, shells and gums are bound to the skin, and
everything else keeps its neutral position exactly."""

import functools

import numpy as np

from ..errors import FapmuscleError
from . import crop
from .bind import SurfaceBinding
from .kinds import BIND, CORE, PART_NAMES, SKIN, motion


def object_key(object_name):
    """The evaluate() key of a part object that is not one of the core's parts."""
    return "object:" + object_name


def output_name(object_name, kinds):
    """The evaluate() key of a part object whose pieces have `kinds`: the core part's own name
    when all its pieces are that one part, else object_key."""
    kinds = set(kinds)
    if len(kinds) == 1 and next(iter(kinds)) in PART_NAMES:
        return next(iter(kinds))
    return object_key(object_name)


class Layout:
    """face: the face object's name; pieces (pieces.Piece, face axes) of the face and its part
    objects, kinds their kinds; neutral {object name: (n,3) face axes}; points {fdp: (x,y,z)}
    (face axes) crop a skin that goes on below the head."""

    def __init__(self, face, pieces, kinds, neutral, points=None):
        self.face, self.neutral = face, neutral
        skin = [p for p, k in zip(pieces, kinds) if k == SKIN and p.source == face]
        if not skin:
            raise FapmuscleError(f"'{face}' has no part marked as skin: set its skin part's kind "
                                 "to Skin in the Face panel")
        self._skin(skin, points or {})
        self.parts = {}  # core part name -> its pieces
        self.bound = []
        for p, k in zip(pieces, kinds):
            m = BIND if k == SKIN and p.source != face else motion(k)
            if m == CORE:
                self.parts.setdefault(k, []).append(p)
            elif m == BIND:
                self.bound.append(p)
        self.names = {self.face: "skin"}
        by_object = {}
        for p, k in zip(pieces, kinds):
            if p.source != face:
                by_object.setdefault(p.source, []).append(k)
        for name, ks in by_object.items():
            self.names[name] = output_name(name, ks)

    def _skin(self, skin, points):
        index = np.sort(np.concatenate([p.index for p in skin]))
        polys = [p.index[np.asarray(q)] for p in skin for q in p.polygons]
        n = len(self.neutral[self.face])
        self.weight = None
        region = crop.head_region(self.neutral[self.face][index],
                                  [_renumber(q, index) for q in polys], points)
        if region is not None:
            keep, self.weight = region
            index = index[keep]
        self.skin_index = index
        self.skin_map = np.full(n, -1, dtype=np.int64)
        self.skin_map[index] = np.arange(len(index))
        self.skin_polygons = [m.tolist() for m in (self.skin_map[q] for q in polys)
                              if (m >= 0).all()]
        self.skin_rest = self.neutral[self.face][index]

    @functools.cached_property
    def binding(self):
        """(the bound pieces' SurfaceBinding to the skin, their rest positions, what the binding
        gives at rest), or None without bound pieces."""
        if not self.bound:
            return None
        rest = np.concatenate([p.vertices for p in self.bound])
        b = SurfaceBinding(self.skin_rest, self.skin_polygons, rest)
        return b, rest, b.apply(self.skin_rest)

    def core_parts(self):
        """FaceRig's `parts`: {name: (vertices, polygons)}, each name's pieces merged."""
        out = {}
        for name, items in self.parts.items():
            starts = np.cumsum([0] + [len(p) for p in items])
            polys = [(np.asarray(q) + s).tolist() for p, s in zip(items, starts) for q in p.polygons]
            out[name] = (np.concatenate([p.vertices for p in items]), polys)
        return out

    def scatter(self, out):
        """{object name: (n,3) face-axis positions} from FaceRig.evaluate's output."""
        pos = {name: self.neutral[name].copy() for name in self.names}
        skin = np.asarray(out["skin"])
        if self.weight is not None:
            skin = self.skin_rest + self.weight[:, None] * (skin - self.skin_rest)
        pos[self.face][self.skin_index] = skin
        for name, items in self.parts.items():
            _put(pos, items, out[name])
        if self.binding is not None:  # as a change from rest: a still skin leaves them exact
            b, rest, at_rest = self.binding
            _put(pos, self.bound, rest + (b.apply(skin) - at_rest))
        return pos


def _put(pos, pieces, rows):
    """Write consecutive rows of `rows` to the vertices of each piece in turn."""
    start = 0
    for p in pieces:
        pos[p.source][p.index] = rows[start : start + len(p)]
        start += len(p)


def _renumber(q, index):
    return np.searchsorted(index, q).tolist()
