"""Camera, lights and Cycles settings for rendering a face headless on a small CPU machine
(no GPU, no display). Debian's Blender has no OpenImageDenoise, so the few samples are cleaned
by the compositor's bilateral blur, guided by Cycles' noise-free albedo and normal passes."""

import math

import bpy
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Vector

from ..errors import FapmuscleError

MIN_VIEW_SHARE = 0.05  # the face must fill at least this much of the frame's height
# One area key light: Cycles samples one light per path, so every extra light is noise at a few
# samples. The dim world fills the shadows; the bilateral blur cleans what noise that leaves.
KEY_OFFSET, KEY_POWER, KEY_SPREAD = (1.1, -1.4, 0.9), 300.0, 1.0  # per face height
WORLD_COLOR, WORLD_STRENGTH = (0.05, 0.055, 0.065, 1), 2.5
CLEAN_SIGMA_COLOR = 0.3  # how different two pixels' albedo+normal may be and still be averaged
CLEAN_SIGMA_SPACE = 2.0  # pixels


def bounds(obj):
    corners = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
    lo = Vector(min(c[i] for c in corners) for i in range(3))
    hi = Vector(max(c[i] for c in corners) for i in range(3))
    return lo, hi


def frame_camera(scene, face, lens=85.0, margin=0.95, box=None):
    """A camera in front of the face (which looks along -Y), framing its bounding box, or `box`
    (lo, hi world Vectors: the head of a full body, say)."""
    lo, hi = box or bounds(face)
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
    """The key light scaled to the face, and a dim world that fills the shadows."""
    data = bpy.data.lights.get("fm_key") or bpy.data.lights.new("fm_key", "AREA")
    data.energy = KEY_POWER * size * size
    data.size = size * KEY_SPREAD
    obj = bpy.data.objects.get("fm_key") or bpy.data.objects.new("fm_key", data)
    if obj.name not in scene.collection.objects:
        scene.collection.objects.link(obj)
    obj.location = center + Vector(KEY_OFFSET) * size * 2
    obj.rotation_euler = (center - obj.location).to_track_quat("-Z", "Y").to_euler()
    world = scene.world or bpy.data.worlds.new("fm_world")
    scene.world = world
    world.use_nodes = True
    background = world.node_tree.nodes["Background"]
    background.inputs["Color"].default_value = WORLD_COLOR
    background.inputs["Strength"].default_value = WORLD_STRENGTH


def view_problem(scene, face, parts=()):
    """Why the scene's camera does not show the face (None when it does): no camera, the face's
    centre outside the frame, the face too small in it, or hidden behind another object."""
    cam = scene.camera
    if cam is None:
        return "the scene has no camera"
    lo, hi = bounds(face)
    centre = world_to_camera_view(scene, cam, (lo + hi) / 2)
    if centre.z <= 0:
        return f"'{face.name}' is behind the camera '{cam.name}'"
    if not (0 <= centre.x <= 1 and 0 <= centre.y <= 1):
        return f"'{face.name}' is outside the view of the camera '{cam.name}'"
    corners = [Vector((x, y, z)) for x in (lo.x, hi.x) for y in (lo.y, hi.y) for z in (lo.z, hi.z)]
    view = [world_to_camera_view(scene, cam, c) for c in corners]
    if any(v.z <= 0 for v in view) or \
            max(v.y for v in view) - min(v.y for v in view) < MIN_VIEW_SHARE:
        return f"'{face.name}' is a speck in the view of the camera '{cam.name}' (or reaches " \
               f"behind it)"
    blocker = occluder(scene, cam, face, parts)
    if blocker is not None:
        return f"'{blocker.name}' hides '{face.name}' from the camera '{cam.name}'"
    return None


def occluder(scene, cam, face, parts=()):
    """The first object a ray from the camera to the face's centre hits, unless it is the face
    (or one of its parts)."""
    lo, hi = bounds(face)
    origin = cam.matrix_world.translation
    direction = ((lo + hi) / 2 - origin).normalized()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    hit, _, _, _, obj, _ = scene.ray_cast(depsgraph, origin, direction)
    if not hit:
        return None
    obj = obj.original
    return None if obj == face or obj in parts else obj


def ensure_view(scene, face, parts=()):
    """A camera that shows the face: the scene's own when it does, else one framing the face
    (with the key light). Raises FapmuscleError when the face still cannot be seen. Returns
    None, or what was wrong with the scene's camera."""
    problem = view_problem(scene, face, parts)
    if problem is None:
        return None
    _, center, height = frame_camera(scene, face)
    lights(scene, center, height)
    bpy.context.view_layer.update()  # the new camera's matrix, for the check below
    still = view_problem(scene, face, parts)
    if still is not None:
        raise FapmuscleError(f"the face cannot be rendered: {still} (hide it from the render "
                             f"or move it)")
    return problem


def clean_noise(scene):
    """Composite the render through a bilateral blur guided by the albedo and normal passes:
    it averages noise away inside surfaces and keeps their edges (the colour borders, the lips'
    line, the silhouette)."""
    scene.view_layers[0].cycles.denoising_store_passes = True
    scene.use_nodes = True
    tree = scene.node_tree
    tree.nodes.clear()
    layers = tree.nodes.new("CompositorNodeRLayers")
    guide = tree.nodes.new("CompositorNodeMixRGB")
    guide.blend_type = "ADD"
    blur = tree.nodes.new("CompositorNodeBilateralblur")
    blur.sigma_color = CLEAN_SIGMA_COLOR
    blur.sigma_space = CLEAN_SIGMA_SPACE
    composite = tree.nodes.new("CompositorNodeComposite")
    tree.links.new(layers.outputs["Denoising Albedo"], guide.inputs[1])
    tree.links.new(layers.outputs["Denoising Normal"], guide.inputs[2])
    tree.links.new(layers.outputs["Image"], blur.inputs["Image"])
    tree.links.new(guide.outputs[0], blur.inputs["Determinator"])
    tree.links.new(blur.outputs[0], composite.inputs["Image"])


def cycles_settings(scene, size=320, samples=16, bounces=1):
    """Cycles on the CPU at `samples`, cleaned by clean_noise (no OpenImageDenoise here)."""
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_adaptive_sampling = False  # a few samples: the threshold would not matter
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = bounces
    scene.cycles.sample_clamp_indirect = 1.0  # few samples: keep fireflies out
    scene.render.use_persistent_data = True  # frames of an animation share shaders and lights
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.render.image_settings.file_format = "PNG"
    clean_noise(scene)
