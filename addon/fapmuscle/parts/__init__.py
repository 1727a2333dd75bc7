"""The pieces of a face (no bpy): split meshes into their loose parts, tell by geometry which is
the skin, the eyeballs, teeth, gums, tongue, lashes and eye shells (`classify`; a tongue modelled
in one piece with the gums is cut out of them, `tongue_split`), and map a rig of the skin and the
core's parts back to every object's vertices (`layout`, `object_rig`)."""

from . import tongue_split
from .anchors import anchors
from .classify import classify
from .kinds import KINDS, PART_NAMES
from .pieces import Piece, split


def find(objects, points=None):
    """(pieces, [(kind, confidence)]) of {object name: (vertices (n,3) face axes, polygons)};
    points {fdp: (x, y, z)} face axes place the eyes and the mouth when given."""
    pieces = [p for name, (v, polys) in objects.items() for p in split(name, v, polys)]
    return tongue_split.separate(pieces, classify(pieces, anchors(points or {})))


__all__ = ["KINDS", "PART_NAMES", "Piece", "classify", "find", "split"]
