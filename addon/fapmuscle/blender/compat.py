"""The differences between Blender 3.4 and 4.x/5.x behind one small module."""

import bpy

VERSION = bpy.app.version


def temp_override(context, **kwargs):
    """context.temp_override exists from 3.2; dict overrides are gone in 4.0."""
    return context.temp_override(**kwargs)


def action_fcurves(action, id_data=None):
    """The F-curve collection of `action` for `id_data`: slotted actions (4.4+) keep them on a
    channelbag, older ones on Action.fcurves (removed in 5.0)."""
    if hasattr(action, "fcurves") and VERSION < (5, 0, 0):
        return action.fcurves
    slot = None
    if id_data is not None and id_data.animation_data is not None:
        slot = getattr(id_data.animation_data, "action_slot", None)
    if slot is None:
        slot = action.slots[0] if len(action.slots) else action.slots.new(id_type="KEY", name="Key")
    layer = action.layers[0] if len(action.layers) else action.layers.new("Layer")
    strip = layer.strips[0] if len(layer.strips) else layer.strips.new(type="KEYFRAME")
    bag = strip.channelbag(slot, ensure=True)
    return bag.fcurves


def import_obj(filepath, **kwargs):
    """OBJ import: the C++ importer (wm.obj_import) from 3.3, the Python one before."""
    if hasattr(bpy.ops.wm, "obj_import"):
        return bpy.ops.wm.obj_import(filepath=filepath, **kwargs)
    return bpy.ops.import_scene.obj(filepath=filepath, **kwargs)


def import_ply(filepath):
    if VERSION >= (4, 0, 0) and hasattr(bpy.ops.wm, "ply_import"):
        return bpy.ops.wm.ply_import(filepath=filepath)
    return bpy.ops.import_mesh.ply(filepath=filepath)


def uniform_color_shader():
    """The flat-colour GPU shader: 'UNIFORM_COLOR' (4.x, 3D and 2D), '3D_UNIFORM_COLOR' before."""
    import gpu

    for name in ("UNIFORM_COLOR", "3D_UNIFORM_COLOR"):
        try:
            return gpu.shader.from_builtin(name)
        except (ValueError, TypeError):
            continue
    raise RuntimeError("no uniform-colour GPU shader in this Blender")


def assign_action(id_data, action):
    """Assign an action; from 4.4 an action also needs a slot for this ID."""
    ad = id_data.animation_data or id_data.animation_data_create()
    ad.action = action
    if action is not None and hasattr(ad, "action_slot") and ad.action_slot is None:
        slots = getattr(action, "slots", None)
        if slots is not None and len(slots):
            ad.action_slot = slots[0]


def blf_size(font, size):
    """blf.size lost its dpi argument in 4.0."""
    import blf

    if VERSION < (4, 0, 0):
        blf.size(font, size, 72)
    else:
        blf.size(font, size)


def import_gltf(filepath):
    """glTF import. Blender 3.4's importer uses np.bool, which numpy 1.24 removed (Debian 12
    pairs the two): give numpy the alias for the import only."""
    import numpy as np

    patched = "bool" not in np.__dict__
    if patched:
        np.bool = bool
    try:
        return bpy.ops.import_scene.gltf(filepath=filepath)
    finally:
        if patched:
            del np.bool


def import_fbx(filepath):
    return bpy.ops.import_scene.fbx(filepath=filepath)


def shape_key_set_co(key_block, flat):
    """Write a shape key's positions from a flat float32 array: ShapeKey.points (4.1+) is a raw
    array; before it, ShapeKey.data is the only way."""
    points = getattr(key_block, "points", None)
    (points if points is not None else key_block.data).foreach_set("co", flat)


def shape_key_get_co(key_block, flat):
    points = getattr(key_block, "points", None)
    (points if points is not None else key_block.data).foreach_get("co", flat)
