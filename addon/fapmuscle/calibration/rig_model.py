"""What a fit needs of a rig: the neutral positions of the vertices the targets give, the face
area the error is measured over, the feature points' vertices (for the FAP coding), the region
constants it has, and a way to build the rig again with other constants."""

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..errors import FapmuscleError
from ..fap_names import zeros


@dataclass
class RigModel:
    rest: np.ndarray  # (n, 3) neutral positions, face axes
    face: np.ndarray  # (F,) indices of the face area in `rest`
    points: dict  # FDP id -> [vertex indices] (a point is their mean)
    regions: dict  # {region: {k_s, k_d, k_b, rest_scale, muscle_gain}} the rig has now
    build: Callable  # build(regions) -> a rig whose evaluate(faps)["skin"] is (n, 3)

    def displacement(self, rig, faps):
        """(F, 3) the face area's motion posed by `faps`, solved from the neutral face (the
        rig warm-starts from its last frame, so every pose starts from the same state)."""
        rig.evaluate(zeros())
        return np.asarray(rig.evaluate(faps)["skin"])[self.face] - self.rest[self.face]

    def target_displacement(self, positions, what):
        """(F, 3) a target's motion over the face area; positions (n, 3) in face axes."""
        p = np.asarray(positions, dtype=np.float64)
        if p.shape != self.rest.shape:
            raise FapmuscleError(f"{what}: {p.shape[0] if p.ndim else 0} vertices, the rigged "
                                 f"mesh has {len(self.rest)}: a target needs the same vertices "
                                 "in the same order")
        if not np.isfinite(p).all():
            raise FapmuscleError(f"{what}: has coordinates that are not finite")
        d = p[self.face] - self.rest[self.face]
        if not np.linalg.norm(d) > 0:
            raise FapmuscleError(f"{what}: does not move the face area: nothing to fit")
        return d

    def point_motion(self, displacement):
        """FDP id -> (3,) motion of each feature point in a face-area displacement."""
        full = np.zeros_like(self.rest)
        full[self.face] = displacement
        return {fdp: full[ids].mean(axis=0) for fdp, ids in self.points.items()}
