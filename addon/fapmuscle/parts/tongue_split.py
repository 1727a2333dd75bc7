"""A tongue modelled in one piece with the gums (ICT-FaceKit's "GumsTongue": gums, palate, floor
of the mouth and tongue as one surface) is cut out of it, so the tongue FAPs move it.

Along the piece's surface, every vertex belongs to the jaw whose gum ridge (the vertices hugging
that jaw's teeth) is nearer: the lower side is the floor of the mouth and the tongue, the upper
side the palate. The tongue is the lower side's part that stands clear of every tooth, within
the lower teeth's arch (seen from above: not the cheeks' lining beside the teeth, nor the throat
behind them). Positions are in face axes (the face's left at +X, looking along -Y, +Z up)."""

import numpy as np

from ..detect import mesh

# In eye separations: a gum ridge vertex lies this close to a tooth, a tongue vertex farther.
RIDGE = 0.03
CLEARANCE = 0.06
# A tongue holds at least this share of the piece (less is a fold of the gums).
MIN_SHARE = 0.08
# A tongue cut out of the gums is less sure than the gums piece was.
CUT_CONFIDENCE = 0.8
# The arch's width at a depth is read off the lower teeth within this depth (eye separations);
# the tongue's root reaches this far behind the last teeth (the throat's wall lies beyond).
ARCH_BAND = 0.05
ROOT = 0.3


def tongue_mask(vertices, polygons, teeth_upper, teeth_lower, es):
    """(n,) bool: the piece's tongue vertices, or None when it holds no tongue."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    from ..core import _core

    V = np.asarray(vertices, dtype=np.float64)
    if not len(teeth_upper) or not len(teeth_lower):
        return None
    _, du = _core.nearest_vertices(np.asarray(teeth_upper, dtype=np.float64), V)
    _, dl = _core.nearest_vertices(np.asarray(teeth_lower, dtype=np.float64), V)
    upper_ridge, lower_ridge = du < RIDGE * es, dl < RIDGE * es
    if not upper_ridge.any() or not lower_ridge.any():
        return None
    edges, _ = mesh.undirected_edges(polygons)
    length = np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1)
    n = len(V)
    graph = coo_matrix((length, (edges[:, 0], edges[:, 1])), shape=(n, n)).tocsr()
    to_upper = dijkstra(graph, directed=False, indices=np.flatnonzero(upper_ridge), min_only=True)
    to_lower = dijkstra(graph, directed=False, indices=np.flatnonzero(lower_ridge), min_only=True)
    tongue = (to_lower < to_upper) & (np.minimum(du, dl) > CLEARANCE * es)
    tongue &= _inside_arch(V, np.asarray(teeth_lower, dtype=np.float64), es)
    if tongue.sum() < MIN_SHARE * n:
        return None
    # the largest connected stretch: stray clear vertices of the floor's folds stay gums; and
    # what the tongue surrounds (its tip resting on the lower teeth) joins it, so the gums are
    # one piece
    tongue = _largest(polygons, tongue)
    tongue |= ~_largest(polygons, ~tongue)
    return tongue if tongue.sum() >= MIN_SHARE * n else None


def _largest(polygons, mask):
    """`mask` cut down to its largest stretch connected through polygons all inside it."""
    return mesh.largest_part(len(mask), [p for p in polygons if mask[p].all()])


def _inside_arch(V, teeth, es):
    """(n,) bool: seen from above, between the left and right lower teeth at the vertex's depth
    (behind the last teeth, as wide as the arch's back, up to ROOT: the root of the tongue)."""
    order = np.argsort(teeth[:, 1])
    ty, tx = teeth[order, 1], teeth[order, 0]
    band = ARCH_BAND * es
    y = np.minimum(V[:, 1], ty[-1] - band)
    lo, hi = np.searchsorted(ty, y - band), np.searchsorted(ty, y + band)
    out = np.zeros(len(V), dtype=bool)
    for k in np.flatnonzero((hi > lo) & (V[:, 1] < ty[-1] + ROOT * es)):
        x = tx[lo[k]:hi[k]]
        out[k] = x.min() < V[k, 0] < x.max()
    return out


def separate(pieces, kinds):
    """(pieces, kinds) with the tongue cut out of each gums piece that holds one (none is cut
    when the face has a tongue of its own, or lacks the eyeballs and teeth that scale the cut)."""
    if any(k == "tongue" for k, _ in kinds):
        return pieces, kinds
    of = {name: [p for p, (k, _) in zip(pieces, kinds) if k == name]
          for name in ("eyeball_l", "eyeball_r", "teeth_upper", "teeth_lower")}
    if not all(of.values()):
        return pieces, kinds
    centre = {s: np.mean([p.shape["centre"] for p in of[s]], axis=0) for s in ("eyeball_l", "eyeball_r")}
    es = float(np.linalg.norm(centre["eyeball_l"] - centre["eyeball_r"]))
    upper = np.vstack([p.vertices for p in of["teeth_upper"]])
    lower = np.vstack([p.vertices for p in of["teeth_lower"]])
    out_p, out_k = [], []
    for p, (k, conf) in zip(pieces, kinds):
        mask = tongue_mask(p.vertices, p.polygons, upper, lower, es) if k == "gums" else None
        halves = p.split_off(mask) if mask is not None else None
        if halves is None:
            out_p.append(p)
            out_k.append((k, conf))
            continue
        out_p += list(halves)
        out_k += [(k, conf), ("tongue", round(conf * CUT_CONFIDENCE, 3))]
    return out_p, out_k
