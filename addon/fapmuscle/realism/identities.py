"""Other faces than the kit's one head, for the realism benchmark: its neutral warped by a smooth,
mirror-symmetric random field, the captured shapes' displacements kept.

ICT-FaceKit's model adds the same expression offsets to every identity, so a warped neutral with
the same displacements is what another identity of it looks like to the rig: other proportions
and feature points, the same motion. The warp is a sum of Gaussian bumps centred on face-area
vertices and their mirror images, and a scale per axis about the head's centre."""

import dataclasses

import numpy as np

from .capture import FACE_VERTICES

BUMPS = 12  # Gaussian bumps per side of the face
BUMP_SIZE = 0.01  # standard deviation of a bump's displacement, of the head's extent per axis
BUMP_WIDTH = 0.35  # a bump's width, of the head's largest extent
SCALE = 0.08  # the scale per axis is drawn from 1 +- this
MIRROR = np.array([-1.0, 1.0, 1.0])  # x is across the face (Blender axes)


def warped(capture, seed):
    """The capture with its neutral warped by identity number `seed` (0: the kit's own head)."""
    if seed == 0:
        return capture
    rng = np.random.default_rng(seed)
    V = capture.vertices
    extent = V.max(axis=0) - V.min(axis=0)
    centres = V[rng.choice(FACE_VERTICES, BUMPS, replace=False)]
    shifts = rng.normal(0.0, BUMP_SIZE, (BUMPS, 3)) * extent
    centres = np.vstack([centres, centres * MIRROR])
    shifts = np.vstack([shifts, shifts * MIRROR])
    scale = 1.0 + rng.uniform(-SCALE, SCALE, 3)
    mid = V.mean(axis=0) * MIRROR.clip(0)  # the centre, on the midline
    width = BUMP_WIDTH * extent.max()
    d2 = ((V[:, None, :] - centres[None]) ** 2).sum(axis=-1) / width**2
    W = mid + (V - mid) * scale + np.exp(-d2) @ shifts
    return dataclasses.replace(capture, vertices=np.ascontiguousarray(W))
