"""The rig's data, stored in the .blend on the face object as `obj.fapmuscle` (FAPMUSCLE_PG_rig).

Coordinates stored here are in the face object's LOCAL mesh space (they follow the object when it
moves); muscles are in the rig's face axes: rig_matrix maps local coordinates there, fixed when the
face's orientation is set (see rig_store.face_matrix), so moving the object later changes nothing. `obj.fapmuscle.faps` holds
one animatable FloatProperty per low-level FAP, generated from _core.fap_table() so the table is
read, not retyped: keyframe `fapmuscle.faps.open_jaw` on the object to animate FAP 3."""

import bpy
import numpy as np
from bpy.props import (
    BoolProperty,
    CollectionProperty,
    EnumProperty,
    FloatProperty,
    FloatVectorProperty,
    IntProperty,
    PointerProperty,
    StringProperty,
)

from ..core import _core
from ..parts.kinds import KINDS, PART_NAMES

REGISTER_ORDER = 10

PIVOT_NAMES = ("jaw_pivot", "eye_center_l", "eye_center_r")
FORWARD_ITEMS = [
    ("AUTO", "Auto", "Find the direction the face looks along from the mesh itself"),
    ("-Y", "-Y", "The face looks along -Y (Blender's front view looks at it)"),
    ("+Y", "+Y", "The face looks along +Y"),
    ("-X", "-X", "The face looks along -X"),
    ("+X", "+X", "The face looks along +X"),
    ("-Z", "-Z", "The face looks along -Z (down)"),
    ("+Z", "+Z", "The face looks along +Z (up; a Y-up file imported without axis conversion)"),
]
FAP_TABLE = _core.fap_table()
LOW_LEVEL_FAPS = [f for f in FAP_TABLE if f["kind"] != "high_level"]
FAP_GROUP = {f["number"]: f["group"] for f in FAP_TABLE}
# The core's per-region defaults (RegionSettings), one per setting: the sliders' defaults.
REGION_DEFAULTS = _core.RegionSettings().to_dict()
REGION_KEYS = tuple(REGION_DEFAULTS)
MUSCLE_GROUP_ITEMS = [(str(g), f"{g}: {name}", f"FAP group {g}: {name}") for g, name in
                      sorted({(f["group"], f["group_name"]) for f in LOW_LEVEL_FAPS})]


def _ignore(*args):
    pass


# What an edit of the stored rig sets off (a rebuild, a preview update, a part slot reassigned)
# belongs to the modules that do it: rig_events.py subscribes them here on registration, so that
# this data layer imports none of them (rig_store and preview import it).
ON_EDIT = {"rig": _ignore, "faps": _ignore, "preview": _ignore, "part_kind": _ignore}


def _touch(self, context):
    ON_EDIT["rig"](self.id_data)


_quiet = [0]  # > 0 while the add-on itself writes muscles (not a user edit)


def _muscle_edited(self, context):
    if not _quiet[0]:
        self["edited"] = True  # item access: no update callback
    _touch(self, context)


def _faps_changed(self, context):
    ON_EDIT["faps"](self.id_data)


def _preview_toggled(self, context):
    ON_EDIT["preview"](self.id_data)


def _muscle_group_changed(self, context):
    """The list and the overlay show one FAP group: make one of its muscles the active one."""
    group = int(self.muscle_group)
    self.active_muscle = next((i for i, m in enumerate(self.muscles)
                               if FAP_GROUP.get(m.fap) == group), -1)


def _is_mesh(self, obj):
    return obj.type == "MESH" and obj != self.id_data


def _is_empty(self, obj):
    return obj.type == "EMPTY"


class FAPMUSCLE_PG_feature_point(bpy.types.PropertyGroup):
    # `name` (from PropertyGroup) mirrors fdp so collection["2.1"] works
    fdp: StringProperty(name="FDP", description="MPEG-4 feature point id, e.g. 2.1")
    vertex: IntProperty(name="Vertex", default=-1, min=-1,
                        description="Skin vertex index the point sits on (-1: off the skin)")
    co: FloatVectorProperty(name="Location", size=3, subtype="XYZ", update=_touch,
                            description="Position in the face object's local space")
    confidence: FloatProperty(name="Confidence", min=0.0, max=1.0, default=1.0,
                              description="How sure detection was (1 = given or placed by hand)")
    object: StringProperty(name="Object", default="skin",
                           description="'skin' or the part the point lies on (eyeball_l, ...)")


def _kind_changed(self, context):
    if not _quiet[0]:
        ON_EDIT["part_kind"](self, self.id_data)
    _touch(self, context)


class FAPMUSCLE_PG_part(bpy.types.PropertyGroup):
    """One piece of the face: a loose part of the face object or of a part object."""
    # `name` (from PropertyGroup) is the label shown in the list
    of_face: BoolProperty(name="Of the face", default=False,
                          description="The piece is a loose part of the face object itself")
    object: PointerProperty(type=bpy.types.Object, name="Object",
                            description="The part object the piece belongs to (unless of_face)")
    first: IntProperty(name="First vertex", default=-1,
                       description="The piece's lowest vertex index in its object")
    count: IntProperty(name="Vertices", description="How many vertices the piece has")
    kind: EnumProperty(name="Kind", items=[(k, v[0], v[2]) for k, v in KINDS.items()],
                       default="other", update=_kind_changed,
                       description="What the piece is, which says how it moves")
    confidence: FloatProperty(name="Confidence", min=0.0, max=1.0, default=1.0,
                              description="How sure the geometry was of the kind")


class FAPMUSCLE_PG_region(bpy.types.PropertyGroup):
    # `name` is the region name from _core.REGIONS
    k_s: FloatProperty(name="Stretch k_s", min=0.0, soft_max=10.0, default=REGION_DEFAULTS["k_s"],
                       update=_touch, description="Spring constant of the edge stretch term E_s")
    k_d: FloatProperty(name="Distortion k_d", min=0.0, soft_max=10.0,
                       default=REGION_DEFAULTS["k_d"], update=_touch,
                       description="Spring constant of the anti-distortion term E_d (quad diagonals)")
    k_b: FloatProperty(name="Bending k_b", min=0.0, soft_max=10.0, default=REGION_DEFAULTS["k_b"],
                       update=_touch,
                       description="Spring constant of the anti-bending term E_b (virtual threads)")
    rest_scale: FloatProperty(name="Rest scale", min=0.01, soft_min=0.5, soft_max=1.5,
                              default=REGION_DEFAULTS["rest_scale"], update=_touch,
                              description="Scale of the springs' rest lengths")
    muscle_gain: FloatProperty(name="Muscle gain", min=0.0, soft_max=4.0,
                               default=REGION_DEFAULTS["muscle_gain"], update=_touch,
                               description="Multiplies the pull of the muscles inserted in this region")


class FAPMUSCLE_PG_muscle(bpy.types.PropertyGroup):
    """One muscle vector as built (face axes); `edited` marks the user's override."""
    fap: IntProperty(name="FAP", description="FAP number driving this muscle vector")
    v1: FloatVectorProperty(name="Attachment v1", size=3, subtype="XYZ", update=_muscle_edited)
    v2: FloatVectorProperty(name="Insertion v2", size=3, subtype="XYZ", update=_muscle_edited)
    phi: FloatProperty(name="Zone angle", subtype="ANGLE", min=0.0, max=3.14159, update=_muscle_edited,
                       description="The whole angle of the muscle's cone of influence")
    rs: FloatProperty(name="Falloff start", min=0.0, update=_muscle_edited,
                      description="Distance from v1 where the pull peaks")
    rf: FloatProperty(name="Falloff end", min=0.0, update=_muscle_edited,
                      description="Distance from v1 beyond which the muscle has no effect")
    gain: FloatProperty(name="Gain", min=0.0, soft_max=4.0, default=1.0, update=_muscle_edited,
                        description="Your scale of the muscle's pull")
    k: FloatProperty(name="Elasticity k",
                     description="Displacement per FAP unit at full influence (computed by the "
                                 "core, includes the gain)")
    edited: BoolProperty(name="Edited", default=False,
                         description="Set when the user changed this muscle: kept on rebuild")


# the words of the table's FAP names: "lower_t_lip_lm" reads "Lower top lip, left middle"
NAME_WORDS = {"t": "top", "b": "bottom", "l": "left", "r": "right", "m": "middle", "i": "inner",
              "o": "outer", "lm": "left middle", "rm": "right middle", "midlip": "mid-lip",
              "cornerlip": "lip corner"}
UNIT_WORDS = {"MNS": "mouth-nose separation", "MW": "mouth width", "ES": "eye separation",
              "ENS": "eye-nose separation", "IRISD": "iris diameter", "AU": "angle unit"}
UNIT_SIZES = {"AU": "1e-5 radian"}  # the other units are 1/1024 of the distance they name
INTENSITY_MAX = 63  # FAP 1 blend and FAP 2 intensities run 0..63 in the standard


def fap_label(name):
    """The table's FAP name as words: 'stretch_l_cornerlip_o' -> 'Stretch left lip corner, outer'
    (the trailing _o marks the outer lip contour)."""
    words = [NAME_WORDS.get(w, w) for w in name.split("_")]
    outer = name.endswith("_o") and len(words) > 2
    text = " ".join(words[:-1] if outer else words)
    return text[0].upper() + text[1:] + (", outer" if outer else "")


def fap_tooltip(f):
    """A slider's tooltip from its FAP table row: number, what a positive value does, the unit."""
    lo, hi = f["range"]
    unit = f["unit"]
    size = UNIT_SIZES.get(unit, f"1/1024 of the {UNIT_WORDS[unit]}")
    if f["kind"] == "scale":
        does = f"a positive value makes it {f['direction']}"
    elif f["kind"] == "rotation":
        does = f"a positive value turns it {f['direction']}"
    else:
        does = f"a positive value moves feature point {f['fdp']} {f['direction']}"
    return (f"FAP {f['number']} ({f['name']}, {f['group_name']}): {does}. "
            f"Unit {unit} = {size}; range {lo}..{hi}")


VISEME_ITEMS = [(str(i), f"{i}: {', '.join(n.split('_'))}" if i else "None",
                 f"Viseme {i}, the mouth shape of the phonemes {', '.join(n.split('_'))}" if i
                 else "No viseme", i) for i, n in enumerate(_core.VISEMES)]
EXPRESSION_ITEMS = [(str(i), n.capitalize(), f"Expression {i}: {n}", i)
                    for i, n in enumerate(_core.EXPRESSIONS)]


def _picker(field, items, name, description):
    """A named dropdown over the animatable integer `field` (the value the bake and the .fap
    import key): the dropdown shows the names, the integer keeps the animation."""
    return EnumProperty(name=name, items=items, description=description, options=set(),
                        get=lambda self: int(getattr(self, field)),
                        set=lambda self, value: setattr(self, field, value))


def _faps_annotations():
    ann = {}
    for f in LOW_LEVEL_FAPS:
        lo, hi = f["range"]
        ann[f["name"]] = FloatProperty(
            name=fap_label(f["name"]), default=0.0, soft_min=float(lo), soft_max=float(hi),
            update=_faps_changed, options={"ANIMATABLE"}, description=fap_tooltip(f))
    n_vis, n_expr = len(_core.VISEMES) - 1, len(_core.EXPRESSIONS) - 1
    for i, weight in ((1, f"{INTENSITY_MAX} = viseme 1 only"), (2, "0 = viseme 2 only")):
        ann[f"viseme_select{i}"] = IntProperty(
            name=f"Viseme {i}", min=0, max=n_vis, update=_faps_changed,
            description=f"FAP 1: viseme {i} by number (0 none; the dropdown names them)")
        ann[f"viseme{i}"] = _picker(f"viseme_select{i}", VISEME_ITEMS, f"Viseme {i}",
                                    f"The mouth shape of a phoneme group, blended by Blend "
                                    f"({weight})")
    ann["viseme_blend"] = FloatProperty(
        name="Blend", min=0.0, max=float(INTENSITY_MAX), update=_faps_changed,
        description=f"FAP 1 blend: the weight of viseme 1 from 0 to {INTENSITY_MAX}: "
                    f"{INTENSITY_MAX} = viseme 1 only, 0 = viseme 2 only")
    for i in (1, 2):
        ann[f"expression_select{i}"] = IntProperty(
            name=f"Expression {i}", min=0, max=n_expr, update=_faps_changed,
            description=f"FAP 2: expression {i} by number (0 neutral; the dropdown names them)")
        ann[f"expression{i}"] = _picker(f"expression_select{i}", EXPRESSION_ITEMS,
                                        f"Expression {i}",
                                        f"Expression {i} of FAP 2, at its own intensity")
        ann[f"expression_intensity{i}"] = FloatProperty(
            name=f"Intensity {i}", min=0.0, max=float(INTENSITY_MAX), update=_faps_changed,
            description=f"How strong expression {i} is: 0 none to {INTENSITY_MAX} full "
                        f"(FAP 2 intensity{i})")
    return ann


FAPMUSCLE_PG_faps = type("FAPMUSCLE_PG_faps", (bpy.types.PropertyGroup,), {
    "__annotations__": _faps_annotations(),
    "__doc__": "One animatable value per MPEG-4 FAP (low-level FAPs by their table name) plus "
               "the viseme and expression pickers.",
})


def _rig_annotations():
    ann = {
        "is_rig": BoolProperty(name="Is rig", default=False),
        "forward": EnumProperty(name="Face looks along", items=FORWARD_ITEMS, default="AUTO",
                                update=_touch,
                                description="Which world axis the face looks along"),
        # world -> face axes rotation (row-major 3x3) found at detection or build time
        "face_rotation": FloatVectorProperty(size=9, default=(1, 0, 0, 0, 1, 0, 0, 0, 1),
                                             update=_touch),
        # object local -> face axes (row-major 4x4), fixed when the face rotation is set
        "rig_matrix": FloatVectorProperty(size=16, default=tuple(np.eye(4).ravel()),
                                          update=_touch),
        "rig_matrix_set": BoolProperty(default=False),
        "feature_points": CollectionProperty(type=FAPMUSCLE_PG_feature_point),
        "active_point": IntProperty(default=0),
        "parts": CollectionProperty(type=FAPMUSCLE_PG_part),
        "active_part": IntProperty(default=0),
        "regions": CollectionProperty(type=FAPMUSCLE_PG_region),
        "active_region": IntProperty(default=0),
        "solver_json": StringProperty(default="", update=_touch,
                                      description="RigSettings.to_dict() without the regions"),
        "faps_from_neutral": BoolProperty(
            name="Lips from Neutral", default=_core.RigSettings().faps_from_neutral,
            update=_touch,
            description="A lip FAP sent with the jaw gives the lip's displacement from the neutral "
                        "face, as the standard defines FAP values (off: lip FAPs add to the jaw's "
                        "motion, as Xface's player does)"),
        "muscles": CollectionProperty(type=FAPMUSCLE_PG_muscle),
        "active_muscle": IntProperty(default=-1, min=-1),
        "faps": PointerProperty(type=FAPMUSCLE_PG_faps),
        "preview": BoolProperty(name="Live preview", default=True, update=_preview_toggled,
                                description="Deform the mesh through the core as FAPs change"),
        "show_points": BoolProperty(name="Feature points", default=True,
                                    description="Draw the feature points, low confidence in red"),
        "show_muscles": BoolProperty(name="Muscles", default=True,
                                     description="Draw the muscles of the chosen FAP group, the "
                                                 "active muscle's FAP highlighted"),
        "muscle_group": EnumProperty(name="FAP group", items=MUSCLE_GROUP_ITEMS,
                                     update=_muscle_group_changed,
                                     description="The FAP group whose muscles the list and the "
                                                 "overlay show"),
        "unsupported_faps": StringProperty(
            default="", description="FAPs the last build cannot show, with the reason (JSON)"),
        "had_shape_keys": BoolProperty(default=False),
        "owned_objects": StringProperty(default="",
                                        description="Names of the empties the rig created"),
        "rig_token": StringProperty(default="", description="Changes whenever the rig changes"),
        "vertex_count": IntProperty(default=0, description="Skin vertices when the rig was built"),
        "report": StringProperty(default="", description="The last check's findings (JSON)"),
        "fit_report": StringProperty(default="", description="The last feature-point fit's "
                                     "residual, iterations and fixed points (JSON)"),
    }
    for name in PART_NAMES:
        ann[name] = PointerProperty(type=bpy.types.Object, poll=_is_mesh, update=_touch,
                                    name=name.replace("_", " ").title())
    for name in PIVOT_NAMES:
        ann[name] = PointerProperty(type=bpy.types.Object, poll=_is_empty, update=_touch,
                                    name=name.replace("_", " ").title())
    return ann


FAPMUSCLE_PG_rig = type("FAPMUSCLE_PG_rig", (bpy.types.PropertyGroup,), {
    "__annotations__": _rig_annotations(),
    "__doc__": "Everything the rig needs, saved in the .blend with the face object.",
})

CLASSES = (
    FAPMUSCLE_PG_feature_point,
    FAPMUSCLE_PG_part,
    FAPMUSCLE_PG_region,
    FAPMUSCLE_PG_muscle,
    FAPMUSCLE_PG_faps,
    FAPMUSCLE_PG_rig,
)


def register_extra():
    bpy.types.Object.fapmuscle = PointerProperty(type=FAPMUSCLE_PG_rig)


def unregister_extra():
    del bpy.types.Object.fapmuscle
