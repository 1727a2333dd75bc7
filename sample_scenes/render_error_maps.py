"""docs/images/error_maps.png: where the model and ICT-FaceKit's captures disagree. One row per
captured shape (the realism benchmark's input: the rig posed by the FAP values coded from the
capture's feature points): the captured displacement, the model's, and the error between them,
each as colour on the face (the first two on the moved face, the error on the neutral one), all
three of a row on the same scale, the capture's largest displacement. Cycles on the CPU.

    bin/fapmuscle's Blender: run_script("sample_scenes/render_error_maps.py", data=..., out=...)
"""

import tempfile
from pathlib import Path

import bpy
import numpy as np
from mathutils import Vector

from fapmuscle.blender import render_setup
from fapmuscle.blender.jobs import render
from fapmuscle.realism.benchmark import model_displacement, rigged_capture
from fapmuscle.realism.capture import FACE_VERTICES
from fapmuscle.realism.coding import fap_values

SHAPES = ("jawOpen", "mouthSmile_L", "mouthPucker", "mouthFunnel", "eyeBlink_L", "browInnerUp_L")
TILE, SAMPLES = 256, 16
# Colour ramp, 0 (still) to 1 (the row's scale): dark blue, teal, yellow, red.
RAMP = np.array([(0.02, 0.03, 0.15), (0.0, 0.45, 0.55), (0.95, 0.85, 0.1), (0.85, 0.05, 0.03)])
# The camera's box: the feature points' box widened by this fraction of its size (the forehead
# and the cheeks move too).
FACE_MARGIN = 0.45


def colours(magnitude, scale):
    """(n, 4) RGBA of the ramp at magnitude / scale, clipped to [0, 1]."""
    t = np.clip(magnitude / scale, 0.0, 1.0) * (len(RAMP) - 1)
    i = np.minimum(t.astype(int), len(RAMP) - 2)
    f = (t - i)[:, None]
    rgb = RAMP[i] * (1 - f) + RAMP[i + 1] * f
    return np.hstack([rgb, np.ones((len(rgb), 1))])


def face_object(capture):
    """The skin as a mesh with a colour attribute the material shows."""
    mesh = bpy.data.meshes.new("fm_error_face")
    mesh.from_pydata(capture.vertices.tolist(), [], capture.polygons)
    mesh.color_attributes.new("error", "FLOAT_COLOR", "POINT")
    obj = bpy.data.objects.new("fm_error_face", mesh)
    bpy.context.scene.collection.objects.link(obj)
    mat = bpy.data.materials.new("fm_error")
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    attr = nodes.new("ShaderNodeVertexColor")
    attr.layer_name = "error"
    bsdf = nodes["Principled BSDF"]
    links.new(attr.outputs["Color"], bsdf.inputs["Base Color"])
    bsdf.inputs["Roughness"].default_value = 0.8
    mesh.materials.append(mat)
    for poly in mesh.polygons:
        poly.use_smooth = True
    return obj


def show(obj, rest, displacement, magnitude, scale):
    """Moves the face to rest + displacement (the face area; the rest stays) and colours it."""
    co = rest.copy()
    co[:FACE_VERTICES] += displacement
    obj.data.vertices.foreach_set("co", co.ravel())
    full = np.zeros(len(rest))
    full[:FACE_VERTICES] = magnitude
    obj.data.color_attributes["error"].data.foreach_set("color", colours(full, scale).ravel())
    obj.data.update()


def main(data, out, shapes=SHAPES):
    capture, rig, faps, fapu = rigged_capture(data)
    scene = bpy.context.scene
    render_setup.cycles_settings(scene, TILE, SAMPLES)
    obj = face_object(capture)
    points = np.array(list(capture.point_positions(capture.vertices).values()))
    lo, hi = points.min(0), points.max(0)
    pad = FACE_MARGIN * (hi - lo)
    cam, center, size = render_setup.frame_camera(
        scene, obj, box=(Vector(lo - pad), Vector(hi + pad)))
    render_setup.lights(scene, center, size)
    index = {n: i for i, n in enumerate(capture.names)}
    rest = capture.vertices
    tiles = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in shapes:
            captured = capture.displacements[index[name]][:FACE_VERTICES]
            values = fap_values(faps, capture.point_positions(capture.displacements[index[name]]),
                                fapu)
            model = model_displacement(rig, capture, values)
            scale = np.linalg.norm(captured, axis=1).max()
            views = [(captured, np.linalg.norm(captured, axis=1)),
                     (model, np.linalg.norm(model, axis=1)),
                     (np.zeros_like(model), np.linalg.norm(model - captured, axis=1))]
            for k, (disp, mag) in enumerate(views):
                show(obj, rest, disp, mag, scale)
                tiles.append(Path(tmp) / f"{name}_{k}.png")
                render.render_to(scene, tiles[-1])
            render.out(f"{name}: rendered (largest captured displacement {scale:.2f} cm)")
        render.stitch(tiles, len(views), Path(out))
    render.out(f"wrote {out}")
