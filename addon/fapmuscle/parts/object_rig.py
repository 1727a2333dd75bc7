"""A FaceRig seen through a Layout: it answers for whole objects, so the add-on writes every
vertex of the face object ('skin') and of each part object, and what the core does not move stays
exactly where it was."""

import numpy as np

from ..core import _core

OTHER_REGION = list(_core.REGIONS).index("other")


def core_inputs(layout, feature_points, regions=None):
    """FaceRig's vertices, polygons, feature points, regions and parts from the face object's:
    feature points {fdp: face-object vertex or (x, y, z)}, regions (n,) per face-object vertex."""
    points = {}
    for fdp, p in feature_points.items():
        sub = layout.skin_map[p] if isinstance(p, (int, np.integer)) else -1
        points[fdp] = int(sub) if sub >= 0 else tuple(
            layout.neutral[layout.face][p] if isinstance(p, (int, np.integer)) else p)
    return dict(vertices=layout.skin_rest, polygons=layout.skin_polygons, feature_points=points,
                regions=None if regions is None else np.asarray(regions)[layout.skin_index],
                parts=layout.core_parts() or None)


class ObjectRig:
    def __init__(self, core, layout):
        self.core, self.layout = core, layout

    def __getattr__(self, name):
        return getattr(self.core, name)

    def evaluate(self, faps, viseme=None, expression=None):
        """{'skin': the face object's (n,3), part output name: that object's (m,3)}, face axes."""
        out = self.core.evaluate(faps, viseme=viseme, expression=expression)
        return {self.layout.names[o]: p for o, p in self.layout.scatter(out).items()}

    def evaluate_track_parts(self, track):
        """{'skin' and part output names: (frames, n, 3)}, like evaluate() frame by frame."""
        parts = self.core.evaluate_track_parts(track)
        names = self.layout.names
        out = {key: np.empty((track.frames,) + self.layout.neutral[o].shape)
               for o, key in names.items()}
        for f in range(track.frames):
            for o, p in self.layout.scatter({k: v[f] for k, v in parts.items()}).items():
                out[names[o]][f] = p
        return out

    def evaluate_track(self, track):
        """(frames, n, 3) positions of the face object's vertices."""
        return self.evaluate_track_parts(track)["skin"]

    @property
    def regions(self):
        """(n,) region ids of the face object's vertices ('other' off the rigged skin)."""
        ids = np.full(len(self.layout.neutral[self.layout.face]), OTHER_REGION, dtype=np.int32)
        ids[self.layout.skin_index] = np.asarray(self.core.regions)
        return ids

    @property
    def vertex_count(self):
        return len(self.layout.neutral[self.layout.face])
