"""A Capture laid on a timeline (no bpy): smoothed, placed from a start frame at a frame rate
(the capture's own, or resampled to another), with the head and eye rotations as FAP values.

Rotations: ARKit's face axes have +x at the face's left, +y up, +z out of the face, so a positive
yaw turns the face to its own left, a positive pitch tips it down and a positive roll tilts it to
its right: the senses of FAPs 48-50 and of the eyeball FAPs. Eye roll has no FAP."""

import numpy as np

from .capture import HEAD, LEFT_EYE, RIGHT_EYE

AU = 1e-5  # radians in one angle unit (FAPU AU)
ROTATION_FAPS = {  # capture column -> FAP number
    HEAD[0]: 49, HEAD[1]: 48, HEAD[2]: 50,  # head_yaw, head_pitch, head_roll
    LEFT_EYE[0]: 23, LEFT_EYE[1]: 25,  # yaw_l_eyeball, pitch_l_eyeball
    RIGHT_EYE[0]: 24, RIGHT_EYE[1]: 26,  # yaw_r_eyeball, pitch_r_eyeball
}
EYE_FAPS = {23, 24, 25, 26}
GAUSS_REACH = 3.0  # the smoothing kernel is cut off at 3 sigma


class Keys:
    """frames (K,) float scene frames; weights (K, 52) in NAMES order; faps {FAP number: (K,)}
    in FAPU."""

    def __init__(self, frames, weights, faps):
        self.frames, self.weights, self.faps = frames, weights, faps


def smooth(values, sigma):
    """Gaussian smoothing along axis 0 with sigma in samples (0: unchanged), ends held."""
    values = np.asarray(values, dtype=np.float64)
    if sigma <= 0 or len(values) < 2:
        return values.copy()
    reach = max(1, int(np.ceil(GAUSS_REACH * sigma)))
    x = np.arange(-reach, reach + 1)
    kernel = np.exp(-0.5 * (x / sigma) ** 2)
    kernel /= kernel.sum()
    pad = [(reach, reach)] + [(0, 0)] * (values.ndim - 1)
    padded = np.pad(values, pad, mode="edge")
    return np.apply_along_axis(lambda c: np.convolve(c, kernel, mode="valid"), 0, padded)


def lay_out(capture, fps, start_frame=1, resample=False, smoothing=0.0):
    """Keys of the capture from start_frame at `fps`: resample=False keys each captured row at
    its own time (fps should be the capture's rate); resample=True keys every whole frame of
    `fps` across the recording, interpolated. smoothing: sigma in captured frames."""
    weights = smooth(capture.weights, smoothing)
    rot = {c: smooth(v, smoothing) for c, v in capture.rotations.items()}
    t = capture.times
    if resample:
        times = np.arange(int(np.floor(t[-1] * fps + 1e-9)) + 1) / fps
        weights = np.stack([np.interp(times, t, weights[:, j])
                            for j in range(weights.shape[1])], axis=1)
        rot = {c: np.interp(times, t, v) for c, v in rot.items()}
    else:
        times = t
    faps = {ROTATION_FAPS[c]: v / AU for c, v in rot.items() if c in ROTATION_FAPS}
    return Keys(start_frame + times * fps, np.clip(weights, 0.0, 1.0), faps)
