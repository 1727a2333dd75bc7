"""The one table of part kinds.

PART_NAMES are the parts the core moves itself (FaceRig's `parts`), as the core names them; every
other kind says how a piece of the face moves: it is the skin, it follows the skin it sits on
(bound to the surface), or it stays still."""

from ..core import _core

PART_NAMES = _core.PARTS

SKIN, CORE, BIND, STILL = "skin", "core", "bind", "still"  # how a kind moves

# kind: (label, motion, description); the order is the order of the panel's menu
KINDS = {
    "skin": ("Skin", SKIN, "The face's skin: the rig deforms it"),
    "eyeball_l": ("Eyeball left", CORE, "Rotates about its centre (FAPs 23-30)"),
    "eyeball_r": ("Eyeball right", CORE, "Rotates about its centre (FAPs 23-30)"),
    "teeth_upper": ("Upper teeth", CORE, "Moves with the head"),
    "teeth_lower": ("Lower teeth", CORE, "Follows the jaw"),
    "tongue": ("Tongue", CORE, "Follows the jaw and the tongue FAPs"),
    "gums": ("Gums", BIND, "Follows the mouth socket it sits in"),
    "lashes": ("Lashes", BIND, "Follow the lids they sit on"),
    "shell": ("Eye shell", BIND, "Tear or occlusion shell: follows the lids"),
    "other": ("Other", BIND, "Follows the nearest skin"),
    "still": ("Still", STILL, "Does not move"),
}


def motion(kind):
    return KINDS[kind][1]
