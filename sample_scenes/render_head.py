"""Inside Blender: render the sample head with Cycles on the CPU to a PNG (Debian's Blender has
no OpenImageDenoise: the add-on's bilateral clean-up stands in).

    PYTHONPATH=addon:sample_scenes blender -b --factory-startup --python-exit-code 1 \
        --python sample_scenes/render_head.py -- HEAD.obj OUT.png \
        [SIZE] [SAMPLES] [VIEW]      # VIEW: front (default), three_quarter, side, eye, mouth, nose

docs/images/sample_head.png is `bin/fapmuscle sample-head --vertices 60000 --out /tmp/head.obj`
rendered with `-- /tmp/head.obj docs/images/sample_head.png 640 64 three_quarter`.
"""

import math
import sys

import bpy
from mathutils import Vector

from fapmuscle.blender.render_setup import clean_noise
from samplehead_blend import import_head

# name -> yaw, pitch (degrees), camera target, distance (metres)
VIEWS = {"front": (0.0, 0.0, (0.0, -0.04, -0.035), 0.62), "three_quarter": (30.0, 4.0, (0.0, -0.035, -0.02), 0.70),
         "side": (90.0, 0.0, (0.0, -0.04, -0.035), 0.62), "eye": (15.0, 0.0, (0.031, -0.08, 0.0), 0.16),
         "mouth": (20.0, -5.0, (0.0, -0.09, -0.065), 0.2), "nose": (35.0, -15.0, (0.0, -0.1, -0.035), 0.22)}


def add_light(name, kind, loc, energy, size=0.3, color=(1, 1, 1)):
    data = bpy.data.lights.new(name, kind)
    data.energy = energy
    data.color = color
    if kind == "AREA":
        data.size = size
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    obj.location = loc
    look_at(obj, Vector((0, -0.05, -0.02)))
    return obj


def look_at(obj, target):
    d = target - obj.location
    obj.rotation_euler = d.to_track_quat("-Z", "Y").to_euler()


def setup(size, samples, view):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = 4
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.film_transparent = False
    scene.render.image_settings.color_mode = "RGB"
    scene.render.image_settings.compression = 90
    scene.view_settings.view_transform = "Filmic"
    clean_noise(scene)
    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.05, 0.055, 0.065, 1)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 1.0
    scene.world = world
    yaw, pitch, target, dist = VIEWS[view]
    yaw, pitch, target = math.radians(yaw), math.radians(pitch), Vector(target)
    cam_data = bpy.data.cameras.new("camera")
    cam_data.lens = 85
    cam = bpy.data.objects.new("camera", cam_data)
    scene.collection.objects.link(cam)
    cam.location = target + dist * Vector((math.sin(yaw) * math.cos(pitch), -math.cos(yaw) * math.cos(pitch),
                                           math.sin(pitch)))
    look_at(cam, target)
    scene.camera = cam
    add_light("key", "AREA", (0.40, -0.45, 0.45), 9, 0.35)
    add_light("fill", "AREA", (-0.6, -0.45, 0.0), 2.5, 0.8, (0.85, 0.9, 1.0))
    add_light("rim", "AREA", (-0.3, 0.5, 0.4), 6, 0.3)


def main(argv):
    if len(argv) < 2:
        raise SystemExit("usage: render_head.py -- HEAD.obj OUT.png [SIZE] [SAMPLES] [VIEW]")
    obj_path, out = argv[0], argv[1]
    size = int(argv[2]) if len(argv) > 2 else 640
    samples = int(argv[3]) if len(argv) > 3 else 48
    view = argv[4] if len(argv) > 4 else "front"
    bpy.ops.wm.read_homefile(use_empty=True)
    import_head(obj_path)
    setup(size, samples, view)
    bpy.context.scene.render.filepath = str(out)
    bpy.ops.render.render(write_still=True)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
