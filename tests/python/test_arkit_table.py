"""The ARKit shape table: Apple's 52 names, mirrored pairs, and each shape posed on the sample
head moving its feature points the way ARKit means."""

import numpy as np
import pytest

from fapmuscle.arkit import table
from rig_support import HEADS, head_for, mirror_map, rig_for

APPLE_NAMES = """eyeBlinkLeft eyeLookDownLeft eyeLookInLeft eyeLookOutLeft eyeLookUpLeft
eyeSquintLeft eyeWideLeft eyeBlinkRight eyeLookDownRight eyeLookInRight eyeLookOutRight
eyeLookUpRight
eyeSquintRight eyeWideRight jawForward jawLeft jawRight jawOpen mouthClose mouthFunnel mouthPucker
mouthLeft mouthRight mouthSmileLeft mouthSmileRight mouthFrownLeft mouthFrownRight mouthDimpleLeft
mouthDimpleRight mouthStretchLeft mouthStretchRight mouthRollLower mouthRollUpper mouthShrugLower
mouthShrugUpper mouthPressLeft mouthPressRight mouthLowerDownLeft mouthLowerDownRight
mouthUpperUpLeft mouthUpperUpRight browDownLeft browDownRight browInnerUp browOuterUpLeft
browOuterUpRight cheekPuff cheekSquintLeft cheekSquintRight noseSneerLeft noseSneerRight
tongueOut""".split()
X, Y, Z = 0, 1, 2
# (shape, feature point, axis, sign of its motion): face axes, -Y forward, +Z up, +X face's left
MOTIONS = [
    ("jawOpen", "2.1", Z, -1), ("eyeBlinkLeft", "3.1", Z, -1), ("eyeBlinkRight", "3.2", Z, -1),
    ("eyeWideLeft", "3.1", Z, 1), ("mouthSmileLeft", "8.3", Z, 1), ("mouthSmileLeft", "8.3", X, 1),
    ("mouthSmileRight", "8.4", X, -1), ("mouthFrownLeft", "8.3", Z, -1),
    ("mouthPucker", "8.1", Y, -1), ("mouthLeft", "8.4", X, 1), ("jawLeft", "2.1", X, 1),
    ("jawForward", "2.1", Y, -1), ("browInnerUp", "4.1", Z, 1), ("browDownLeft", "4.3", Z, -1),
    ("browOuterUpLeft", "4.5", Z, 1), ("mouthLowerDownLeft", "8.7", Z, -1),
    ("mouthUpperUpLeft", "8.5", Z, 1), ("cheekPuff", "5.1", X, 1), ("noseSneerLeft", "9.1", X, 1),
]
EYE_MOTIONS = [  # (shape, eyeball, axis its front (the pupil side, -Y) moves along, sign)
    ("eyeLookOutLeft", "eyeball_l", X, 1), ("eyeLookInLeft", "eyeball_l", X, -1),
    ("eyeLookOutRight", "eyeball_r", X, -1), ("eyeLookDownLeft", "eyeball_l", Z, -1),
    ("eyeLookUpRight", "eyeball_r", Z, 1),
]
MIRROR_TOL = 1e-9  # of the head width: the sample head is meshed symmetrically (measured 3e-15)


def test_the_52_names_are_apples():
    assert len(table.NAMES) == 52 and sorted(table.NAMES) == sorted(APPLE_NAMES)
    assert set(table.FAPS) == set(APPLE_NAMES)


def test_right_shapes_are_the_mirror_of_left_ones_and_centre_shapes_are_symmetric():
    for name, faps in table.FAPS.items():
        mirrored = dict(table.mirror_fap(n, v) for n, v in faps.items())
        if name.endswith("Left"):
            assert mirrored == table.FAPS[name[:-4] + "Right"], name
        elif not name.endswith("Right"):
            assert mirrored == faps, name


def test_mirror_of_a_fap():
    assert table.mirror_fap(6, 100) == (7, 100)  # stretch corner: outward stays outward
    assert table.mirror_fap(23, 100) == (24, -100)  # eyeball yaw: to the left becomes right
    assert table.mirror_fap(25, 100) == (26, 100)  # eyeball pitch: down stays down
    assert table.mirror_fap(15, 100) == (15, -100)  # shift jaw (midline) changes side
    assert table.mirror_fap(3, 100) == (3, 100)


@pytest.fixture(scope="module")
def posed():
    rig, h = rig_for(HEADS[0]), head_for(HEADS[0])
    rest = {k: np.array(v) for k, v in rig.evaluate(np.zeros(68)).items()}
    out = {}
    for name in table.NAMES:
        rig.evaluate(np.zeros(68))
        out[name] = {k: np.array(v) - rest[k] for k, v in
                     rig.evaluate(table.fap_vector(name)).items()}
    return h, rest, out


def test_each_shape_moves_its_feature_points_the_expected_way(posed):
    h, rest, shapes = posed
    width = np.ptp(rest["skin"][:, X])
    for name, fdp, axis, sign in MOTIONS:
        p = h.feature_points[fdp]
        d = shapes[name][p["object"]][p["vertex"], axis]
        assert sign * d > 0.002 * width, (name, fdp, d / width)


def test_eye_look_turns_the_eyeball(posed):
    h, rest, shapes = posed
    for name, part, axis, sign in EYE_MOTIONS:
        front = np.argmin(rest[part][:, Y])
        assert sign * shapes[name][part][front, axis] > 0, name
        assert np.abs(shapes[name]["skin"]).max() < np.abs(shapes[name][part]).max(), name


def test_jaw_open_moves_the_lower_teeth_and_tongue(posed):
    _, _, shapes = posed
    for part in ("teeth_lower", "tongue"):
        assert shapes["jawOpen"][part][:, Z].mean() < 0, part


def test_mirrored_pairs_are_mirror_images_on_the_symmetric_head(posed):
    _, rest, shapes = posed
    skin = rest["skin"]
    width = np.ptp(skin[:, X])
    twin, dist = mirror_map(skin)
    paired = dist < 1e-6 * width
    assert paired.mean() > 0.95
    flip = np.array([-1.0, 1.0, 1.0])
    for name in table.NAMES:
        if not name.endswith("Left"):
            continue
        left, right = shapes[name]["skin"], shapes[name[:-4] + "Right"]["skin"]
        err = np.abs(left[paired] * flip - right[twin[paired]]).max()
        assert err < MIRROR_TOL * width, (name, err / width)
        moved = max(np.abs(d).max() for d in shapes[name].values())
        assert moved > 0.002 * width, name
