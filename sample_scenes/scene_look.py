"""The sample scene's look, inside Blender (add-on enabled): materials for skin, eyes, teeth and
tongue (the sample head's skin by its vertex-colour masks), then the add-on's camera, lights and
Cycles settings."""

import bpy
import head_shading
from fapmuscle.blender import render_setup
from mathutils import Vector

SKIN = (0.72, 0.45, 0.34, 1.0)
LIP = (0.62, 0.30, 0.28, 1.0)
TEETH = (0.92, 0.90, 0.84, 1.0)
TONGUE = (0.65, 0.25, 0.25, 1.0)
SCLERA = (0.93, 0.92, 0.90, 1.0)
IRIS = (0.25, 0.38, 0.55, 1.0)
PUPIL = (0.02, 0.02, 0.02, 1.0)


def material(name, color, roughness=0.55):
    mat = bpy.data.materials.get(name) or bpy.data.materials.new(name)
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes.get("Principled BSDF")
    bsdf.inputs["Base Color"].default_value = color
    bsdf.inputs["Roughness"].default_value = roughness
    mat.diffuse_color = color
    no_subsurface(mat)
    return mat


def no_subsurface(mat):
    """Subsurface at a few samples is only noise (the input is "Subsurface Weight" from 4.0)."""
    bsdf = mat.node_tree.nodes.get("Principled BSDF") if mat.use_nodes else None
    for name in ("Subsurface", "Subsurface Weight"):
        if bsdf is not None and name in bsdf.inputs:
            bsdf.inputs[name].default_value = 0.0


def assign(obj, mat):
    obj.data.materials.clear()
    obj.data.materials.append(mat)


def eye_materials(obj, info):
    """Sclera, iris and pupil as three material slots from the eyeball's own geometry: the angle of
    each face's centre from the gaze axis against the iris and pupil radii."""
    mats = [material("fm_sclera", SCLERA, 0.3), material("fm_iris", IRIS, 0.3),
            material("fm_pupil", PUPIL, 0.2)]
    obj.data.materials.clear()
    for m in mats:
        obj.data.materials.append(m)
    c = Vector(info["center"])
    gaze = Vector(info.get("gaze", (0.0, -1.0, 0.0))).normalized()
    r = info["radius"]
    for poly in obj.data.polygons:
        d = (obj.matrix_world @ poly.center) - c
        off_axis = (d - d.dot(gaze) * gaze).length
        front = d.dot(gaze) > 0
        if front and off_axis < info["pupil_radius"]:
            poly.material_index = 2
        elif front and off_axis < info["iris_radius"]:
            poly.material_index = 1
        else:
            poly.material_index = 0
    for poly in obj.data.polygons:
        poly.use_smooth = True
    return r


def dress(objects, part_info):
    """objects: name -> Object (skin, eyeball_l, ...). Materials the generator's .mtl brought in
    (hair, brows, lips, iris) are kept; objects without any get the defaults above."""
    for name, obj in objects.items():
        if obj is None or obj.type != "MESH":
            continue
        for p in obj.data.polygons:
            p.use_smooth = True
        for mat in obj.data.materials:
            if mat is not None:
                no_subsurface(mat)
                if mat.name.split(".")[0] == "skin" and head_shading.has_masks(obj):
                    head_shading.shade_skin(mat)
        if len(obj.data.materials):
            continue
        if name.startswith("eyeball") and name in part_info:
            eye_materials(obj, part_info[name])
        elif name.startswith("teeth"):
            assign(obj, material("fm_teeth", TEETH, 0.35))
        elif name == "tongue":
            assign(obj, material("fm_tongue", TONGUE, 0.45))
        else:
            assign(obj, material("fm_skin", SKIN, 0.5))


def setup(scene, objects, part_info):
    dress(objects, part_info)
    _, center, height = render_setup.frame_camera(scene, objects["skin"])
    render_setup.lights(scene, center, height)
    render_setup.cycles_settings(scene)
