"""docs/images/real_heads.png: faces the project was not built on, rigged as a user would (`rig`:
detection by fitting, parts by geometry), each in a row: its fitted feature points, then visemes
and expressions posed by the rig. Cycles on the CPU.

    bin/fapmuscle's Blender: run_script("sample_scenes/render_real_heads.py", faces=[...], out=...)
"""

import tempfile
from pathlib import Path

import bmesh
import bpy
import numpy as np
from mathutils import Vector

import scene_look
from fapmuscle.blender import parts_store, render_setup, rig_store
from fapmuscle.blender.jobs import render, rig

# What each row shows after the points: (label, viseme (select1, select2, blend), expression).
SHOTS = [("viseme 10 a", (10, 0, 63), None), ("viseme 14 u", (14, 0, 63), None),
         ("viseme 1 p b m", (1, 0, 63), None), ("joy", None, (1, 63, 0, 0)),
         ("surprise", None, (6, 63, 0, 0))]
TILE, SAMPLES = 256, 16
# The head's box around its feature points, widened by this fraction of their spread.
HEAD_MARGIN = 0.12
MARKER = 0.012  # marker radius, fraction of the head's height
MARKER_COLOUR = (1.0, 0.15, 0.1, 1.0)
# One look per part kind (the files' own materials are the kits' textures, missing here).
KIND_COLOUR = {"skin": scene_look.SKIN, "eyeball_l": scene_look.SCLERA,
               "eyeball_r": scene_look.SCLERA, "teeth_upper": scene_look.TEETH,
               "teeth_lower": scene_look.TEETH, "tongue": scene_look.TONGUE,
               "gums": scene_look.TONGUE, "lashes": scene_look.PUPIL}
HIDDEN_KINDS = {"shell", "other"}  # tear and occlusion shells: see-through in life


def dress(face):
    """Each piece of the face and its part objects in the colour of its kind."""
    pieces, kinds, _ = parts_store.pieces_and_kinds(face)
    for piece, kind in zip(pieces, kinds):
        ob = bpy.data.objects[piece.source]
        mats = ob.data.materials
        if kind in HIDDEN_KINDS:
            colour, name = (0, 0, 0, 0), "fm_hidden"
        else:
            colour, name = KIND_COLOUR.get(kind, scene_look.SKIN), f"fm_{kind}"
        mat = scene_look.material(name, colour)
        if kind in HIDDEN_KINDS:
            mat.blend_method = "CLIP"
            mat.node_tree.nodes["Principled BSDF"].inputs["Alpha"].default_value = 0.0
        if mat.name not in mats:
            mats.append(mat)
        slot = list(mats).index(mat)
        inside = np.zeros(len(ob.data.vertices), dtype=bool)
        inside[piece.index] = True
        for poly in ob.data.polygons:
            if inside[poly.vertices[0]]:
                poly.material_index = slot


def head_box(face):
    pts = np.array([v for k, v in rig_store.feature_points_world(face).items()
                    if k.split(".")[0] in {"2", "3", "4", "5", "8", "9", "10", "11"}])
    lo, hi = pts.min(0), pts.max(0)
    pad = HEAD_MARGIN * (hi - lo)
    return Vector(lo - pad), Vector(hi + pad)


def markers(scene, face, size):
    mat = bpy.data.materials.new("fm_marker")
    mat.use_nodes = True
    mat.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = MARKER_COLOUR
    made = []
    for co in rig_store.feature_points_world(face).values():
        mesh = bpy.data.meshes.new("fm_marker")
        obj = bpy.data.objects.new("fm_marker", mesh)
        scene.collection.objects.link(obj)
        bm = bmesh.new()
        bmesh.ops.create_uvsphere(bm, u_segments=8, v_segments=6, radius=MARKER * size)
        bm.to_mesh(mesh)
        bm.free()
        mesh.materials.append(mat)
        obj.location = Vector(co)
        made.append(obj)
    return made


def head_row(face_path, tmp, k):
    obj, _ = rig.rig_face(face_path)
    dress(obj)
    scene = bpy.context.scene
    render_setup.cycles_settings(scene, TILE, SAMPLES)
    lo, hi = head_box(obj)
    cam, center, size = render_setup.frame_camera(scene, obj, box=(lo, hi))
    render_setup.lights(scene, center, size)
    tiles = []
    render.pose(obj)
    shown = markers(scene, obj, size)
    tiles.append(tmp / f"head{k}_points.png")
    render.render_to(scene, tiles[-1])
    for ob in shown:
        bpy.data.objects.remove(ob)
    for i, (name, vis, expr) in enumerate(SHOTS):
        render.pose(obj, viseme=vis, expression=expr)
        tiles.append(tmp / f"head{k}_{i}.png")
        render.render_to(scene, tiles[-1])
        render.out(f"{Path(face_path).name}: rendered {name}")
    return tiles


def main(faces, out):
    tiles = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, face in enumerate(faces):
            tiles += head_row(face, Path(tmp), k)
        render.stitch(tiles, 1 + len(SHOTS), Path(out))
    render.out(f"wrote {out}")
