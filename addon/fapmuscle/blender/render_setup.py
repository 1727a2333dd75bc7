"""Camera, lights and Cycles settings for rendering a face headless on a small CPU machine
(no GPU, no display; Debian's Blender has no OpenImageDenoise, so denoising stays off)."""

import math

import bpy
from mathutils import Vector


def bounds(obj):
    corners = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
    lo = Vector(min(c[i] for c in corners) for i in range(3))
    hi = Vector(max(c[i] for c in corners) for i in range(3))
    return lo, hi


def frame_camera(scene, face, lens=85.0, margin=0.95):
    """A camera in front of the face (which looks along -Y), framing its bounding box."""
    lo, hi = bounds(face)
    center = (lo + hi) / 2
    height = max(hi.z - lo.z, hi.x - lo.x) * margin
    cam_data = bpy.data.cameras.get("fm_camera") or bpy.data.cameras.new("fm_camera")
    cam_data.lens = lens
    cam = bpy.data.objects.get("fm_camera") or bpy.data.objects.new("fm_camera", cam_data)
    if cam.name not in scene.collection.objects:
        scene.collection.objects.link(cam)
    fov = 2 * math.atan(cam_data.sensor_width / (2 * lens))
    dist = height / (2 * math.tan(fov / 2))
    cam.location = center + Vector((0.0, -dist - (hi.y - lo.y) / 2, 0.0))
    cam.rotation_euler = (math.radians(90), 0.0, 0.0)
    cam_data.clip_start = dist / 100
    cam_data.clip_end = dist * 10
    scene.camera = cam
    return cam, center, height


def lights(scene, center, size):
    """Key, fill and rim area lights scaled to the face, and a dark world."""
    specs = [("fm_key", (1.1, -1.4, 0.9), 260.0, 1.0), ("fm_fill", (-1.2, -1.3, 0.1), 60.0, 2.0),
             ("fm_rim", (-0.4, 1.5, 1.0), 150.0, 1.0)]
    for name, offset, power, spread in specs:
        data = bpy.data.lights.get(name) or bpy.data.lights.new(name, "AREA")
        data.energy = power * size * size
        data.size = size * spread
        obj = bpy.data.objects.get(name) or bpy.data.objects.new(name, data)
        if obj.name not in scene.collection.objects:
            scene.collection.objects.link(obj)
        obj.location = center + Vector(offset) * size * 2
        obj.rotation_euler = (center - obj.location).to_track_quat("-Z", "Y").to_euler()
    world = scene.world or bpy.data.worlds.new("fm_world")
    scene.world = world
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.05, 0.055, 0.065, 1)


def ensure_camera(scene, face):
    """Scenes without a camera get one framing the face, and lights."""
    if scene.camera is None:
        _, center, height = frame_camera(scene, face)
        lights(scene, center, height)


def cycles_settings(scene, size=320, samples=16):
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = 4
    scene.cycles.sample_clamp_indirect = 1.0  # few samples: keep fireflies out
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.render.image_settings.file_format = "PNG"
