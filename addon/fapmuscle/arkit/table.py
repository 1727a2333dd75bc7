"""The one table of the 52 ARKit blendshapes as MPEG-4 FAP values in FAPU, so every shape scales
with the face it is posed on. A "Left" shape is given once; its "Right" twin is its mirror image,
derived from the core's FAP table (each FAP's mirror partner, axis and sign). Lip FAPs are given
for the inner lip and copied to the outer lip, as the core's visemes and expressions do.

Conventions (the core's, native/fap/fap_table.h): lip heights (4, 5, 8-11) in MNS, + toward the
mouth's middle line; corner stretch (6) in MW, + outward; corner raise (12) in MNS, + up; push
(16, 17) in MNS, + forward; eyelids (19-22) in IRISD, + closing (IRISD is the neutral lid gap:
1024 shuts the eye); eyeballs (23, 25) in AU (1e-5 rad), yaw + to the face's left, pitch + down;
brows (31-36) in ENS, + up; squeeze (37) in ES, + toward the midline; cheeks in ES / ENS."""

import math

import numpy as np

from ..core import _core

EYE_LOOK_AU = round(math.radians(30) / 1e-5)  # eyeLook* at 1.0: the eyeball turned 30 degrees
OUTER_LIP_FIRST = 51  # FAPs 51-60 are the outer lip; an inner lip FAP's counterpart is there

# ARKit's 52 names, Apple's spelling, in the order Live Link Face writes them.
NAMES = (
    "eyeBlinkLeft", "eyeLookDownLeft", "eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft",
    "eyeSquintLeft", "eyeWideLeft",
    "eyeBlinkRight", "eyeLookDownRight", "eyeLookInRight", "eyeLookOutRight", "eyeLookUpRight",
    "eyeSquintRight", "eyeWideRight",
    "jawForward", "jawRight", "jawLeft", "jawOpen",
    "mouthClose", "mouthFunnel", "mouthPucker", "mouthRight", "mouthLeft",
    "mouthSmileLeft", "mouthSmileRight", "mouthFrownLeft", "mouthFrownRight",
    "mouthDimpleLeft", "mouthDimpleRight", "mouthStretchLeft", "mouthStretchRight",
    "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper",
    "mouthPressLeft", "mouthPressRight", "mouthLowerDownLeft", "mouthLowerDownRight",
    "mouthUpperUpLeft", "mouthUpperUpRight",
    "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight",
    "cheekPuff", "cheekSquintLeft", "cheekSquintRight",
    "noseSneerLeft", "noseSneerRight", "tongueOut",
)

# Shapes named "...Left" here get their "...Right" twin by mirroring; the others are symmetric
# and are given for the face's left half and the midline (the right half is mirrored in).
# ARKit's Left is the face's own left (+X in the face axes), as the FAPs' "l".
# The shapes ICT-FaceKit captures (arkit/check.py: jawOpen, mouthSmile, mouthPucker, mouthFunnel,
# eyeBlink, browInnerUp) are tuned against those dev captures; docs/arkit.md gives the figures.
SHAPES = {
    "eyeBlinkLeft": {"close_t_l_eyelid": 960, "close_b_l_eyelid": 64},  # 1024: the lids meet
    "eyeLookDownLeft": {"pitch_l_eyeball": EYE_LOOK_AU, "close_t_l_eyelid": 120},
    "eyeLookInLeft": {"yaw_l_eyeball": -EYE_LOOK_AU},
    "eyeLookOutLeft": {"yaw_l_eyeball": EYE_LOOK_AU},
    "eyeLookUpLeft": {"pitch_l_eyeball": -EYE_LOOK_AU, "close_t_l_eyelid": -120},
    "eyeSquintLeft": {"close_b_l_eyelid": 260, "close_t_l_eyelid": 120, "lift_l_cheek": 60},
    "eyeWideLeft": {"close_t_l_eyelid": -300, "close_b_l_eyelid": -60},
    "jawForward": {"thrust_jaw": 300},
    "jawLeft": {"shift_jaw": -200},
    "jawOpen": {"open_jaw": 700, "raise_b_midlip": -2150, "push_b_lip": -480,
                "lower_t_midlip": 400, "raise_l_cornerlip": -530, "stretch_l_cornerlip": -60},
    "mouthClose": {"lower_t_midlip": 160, "raise_b_midlip": 160, "lower_t_lip_lm": 130,
                   "raise_b_lip_lm": 130},
    "mouthFunnel": {"stretch_l_cornerlip": -80, "push_t_lip": 420, "push_b_lip": 640,
                    "lower_t_midlip": -310, "raise_b_midlip": -430, "open_jaw": 90,
                    "thrust_jaw": 40},
    "mouthPucker": {"stretch_l_cornerlip": -110, "push_t_lip": 480, "push_b_lip": 780,
                    "raise_l_cornerlip": 100, "thrust_jaw": 70},
    "mouthLeft": {"stretch_l_cornerlip": 160, "stretch_r_cornerlip": -160},
    "mouthSmileLeft": {"raise_l_cornerlip": 510, "stretch_l_cornerlip": 150, "lift_l_cheek": 50,
                       "push_t_lip": -140, "lower_t_midlip": -60, "raise_b_midlip": 100,
                       "close_b_l_eyelid": 90},
    "mouthFrownLeft": {"raise_l_cornerlip": -220, "stretch_l_cornerlip": 40},
    "mouthDimpleLeft": {"stretch_l_cornerlip": 180, "raise_l_cornerlip": 30, "puff_l_cheek": -60},
    "mouthStretchLeft": {"stretch_l_cornerlip": 200, "raise_l_cornerlip": -120,
                         "raise_b_lip_lm": -80, "depress_chin": -60},
    "mouthRollLower": {"raise_b_midlip": 150, "raise_b_lip_lm": 120, "push_b_lip": -150},
    "mouthRollUpper": {"lower_t_midlip": 150, "lower_t_lip_lm": 120, "push_t_lip": -150},
    "mouthShrugLower": {"raise_b_midlip": 200, "raise_b_lip_lm": 160, "push_b_lip": 100,
                        "depress_chin": 120},
    "mouthShrugUpper": {"lower_t_midlip": -120, "lower_t_lip_lm": -100},
    "mouthPressLeft": {"raise_b_lip_lm": 120, "lower_t_lip_lm": 120, "stretch_l_cornerlip": 40,
                       "push_t_lip": -40, "push_b_lip": -40},
    "mouthLowerDownLeft": {"raise_b_lip_lm": -260},
    "mouthUpperUpLeft": {"lower_t_lip_lm": -260},
    "browDownLeft": {"raise_l_i_eyebrow": -150, "raise_l_m_eyebrow": -120,
                     "raise_l_o_eyebrow": -80, "squeeze_l_eyebrow": 80},
    "browInnerUp": {"raise_l_i_eyebrow": 130, "raise_l_m_eyebrow": 50},
    "browOuterUpLeft": {"raise_l_o_eyebrow": 200, "raise_l_m_eyebrow": 90},
    "cheekPuff": {"puff_l_cheek": 150},
    "cheekSquintLeft": {"lift_l_cheek": 200, "close_b_l_eyelid": 100},
    "noseSneerLeft": {"stretch_l_nose": 120, "raise_nose": 60, "lift_l_cheek": 80,
                      "lower_t_lip_lm": -60},
    "tongueOut": {"thrust_tongue_tip": 500, "open_jaw": 150},
}

LEFT, RIGHT = "Left", "Right"
_INFO = {f["number"]: f for f in _core.fap_table() if f["kind"] != "high_level"}
_NUMBER = {f["name"]: n for n, f in _INFO.items()}


def mirror_fap(number, value):
    """(FAP, value) of the mirror image across the face's midplane (x -> -x): the FAP's mirror
    partner (itself on the midline), the value sign-corrected so the motion is mirrored. A
    translation along x and a rotation about y or z change sense under the mirror."""
    a = _INFO[number]
    partner = a["mirror"] or number
    b = _INFO[partner]
    flips = (a["kind"] == "translation" and a["axis"] == 0) or \
        (a["kind"] == "rotation" and a["axis"] != 0)
    return partner, value * a["sign"] * b["sign"] * (-1 if flips else 1)


def _with_outer_lips(faps):
    out = dict(faps)
    for n, v in faps.items():
        twin = _INFO[n]["counterpart"]
        if twin and n < OUTER_LIP_FIRST:
            out.setdefault(twin, v)
    return out


def _mirrored(faps):
    return dict(mirror_fap(n, v) for n, v in faps.items())


def _numbers(named):
    return {_NUMBER[name]: float(v) for name, v in named.items()}


def _expand():
    shapes = {}
    for name, named in SHAPES.items():
        faps = _with_outer_lips(_numbers(named))
        if name.endswith(LEFT):
            shapes[name] = faps
            shapes[name[:-len(LEFT)] + RIGHT] = _mirrored(faps)
        else:
            shapes[name] = {**_mirrored(faps), **faps}
    return shapes


FAPS = _expand()  # ARKit name -> {FAP number: value in FAPU} for all 52
assert set(FAPS) == set(NAMES), sorted(set(FAPS) ^ set(NAMES))


def fap_vector(name, weight=1.0):
    """(68,) FAP values, FAP i+1 at index i, of ARKit shape `name` at `weight`."""
    v = np.zeros(_core.NUM_FAPS)
    for n, x in FAPS[name].items():
        v[n - 1] = weight * x
    return v
