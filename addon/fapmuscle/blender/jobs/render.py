"""`bin/fapmuscle render SCENE.blend --out DIR` inside Blender: Cycles on the CPU renders
  contact_sheet.png  neutral, the six expressions and the fourteen visemes, labelled
  before_after.png   one FAP per group: neutral beside the FAP at a telling value, labelled
  animation.mp4      the baked track (frames/ PNGs kept beside it), when the scene holds a bake
Stills pose the face through the rig's preview key with the baked animation muted, so they show
the core's solve itself. A scene whose camera does not show the face is framed anew; one where
the face still cannot be seen fails with the reason."""

import shutil
import subprocess
from pathlib import Path

import bpy
import numpy as np

from ...core import _core
from ... import fap_names
from ...errors import FapmuscleError
from .. import render_setup, rig_store
from .render_sizes import ANIM_SAMPLES, ANIM_SIZE, STILL_SAMPLES, STILL_SIZE

# One telling FAP per group 2..10, with the value shown (FAPU units): strong but within what real
# tracks send (the shared Xface/Greta files reach about 100-150 for brows, cheeks and nose).
GROUP_SHOTS = [("open_jaw", 500), ("close_t_l_eyelid", 900), ("raise_l_m_eyebrow", 250),
               ("lift_l_cheek", 250), ("raise_tongue_tip", 400), ("head_yaw", 20000),
               ("stretch_l_cornerlip_o", 200), ("stretch_l_nose", 200), ("raise_l_ear", 300)]


def out(msg):
    print("FAPMUSCLE-OUT: " + msg, flush=True)


def find_face(scene):
    for obj in scene.objects:
        if rig_store.is_rigged(obj):
            return obj
    raise FapmuscleError("the scene has no object with a FAP Muscle rig (run `fapmuscle rig` first)")


def render_to(scene, path):
    scene.render.filepath = str(path)
    bpy.ops.render.render(write_still=True)


def label_object(scene, face):
    """A text object below the chin, between face and camera, showing each tile's name."""
    curve = bpy.data.curves.new("fm_label", "FONT")
    curve.align_x = "CENTER"
    obj = bpy.data.objects.new("fm_label", curve)
    scene.collection.objects.link(obj)
    lo, hi = render_setup.bounds(face)
    size = hi[2] - lo[2]
    curve.size = size * 0.075
    obj.location = ((lo[0] + hi[0]) / 2, lo[1] - size * 0.05, lo[2] + size * 0.07)
    obj.rotation_euler = (np.pi / 2, 0.0, 0.0)
    mat = bpy.data.materials.new("fm_label")
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    emit = nodes.new("ShaderNodeEmission")
    emit.inputs["Color"].default_value = (1, 1, 1, 1)
    emit.inputs["Strength"].default_value = 3.0
    outn = nodes.new("ShaderNodeOutputMaterial")
    mat.node_tree.links.new(emit.outputs[0], outn.inputs[0])
    curve.materials.append(mat)
    return obj


def mute_bake(face):
    """Stills show the preview key alone: other keys to 0 and their animation off (in memory)."""
    for ob in [face] + list(rig_store.rig_parts(face).values()):
        keys = ob.data.shape_keys if ob.type == "MESH" else None
        if keys is None:
            continue
        if keys.animation_data:
            keys.animation_data_clear()
        for kb in keys.key_blocks:
            if kb != keys.reference_key and kb.name != rig_store.PREVIEW_KEY:
                kb.value = 0.0
                kb.mute = True


def pose(face, faps=None, viseme=None, expression=None):
    rig = rig_store.face_rig(face)
    values = fap_names.zeros() if faps is None else faps
    rig_store.apply_positions(face, rig.evaluate(values, viseme=viseme, expression=expression))


def stitch(tiles, cols, path):
    """Tiles (PNG paths, row-major from the top-left) into one PNG with Blender's image API."""
    imgs = [bpy.data.images.load(str(t)) for t in tiles]
    w, h = imgs[0].size
    rows = (len(imgs) + cols - 1) // cols
    sheet = np.zeros((rows * h, cols * w, 4), dtype=np.float32)
    sheet[..., 3] = 1.0
    for i, img in enumerate(imgs):
        px = np.empty(w * h * 4, dtype=np.float32)
        img.pixels.foreach_get(px)
        r, c = divmod(i, cols)
        y0 = (rows - 1 - r) * h  # Blender's pixel rows start at the bottom
        sheet[y0:y0 + h, c * w:(c + 1) * w] = px.reshape(h, w, 4)
    out_img = bpy.data.images.new("fm_sheet", cols * w, rows * h, alpha=False)
    out_img.pixels.foreach_set(sheet.ravel())
    out_img.filepath_raw = str(path)
    out_img.file_format = "PNG"
    out_img.save()
    for img in imgs:
        bpy.data.images.remove(img)
    bpy.data.images.remove(out_img)


def contact_sheet(scene, face, label, tmp, path):
    tiles = []
    shots = [("neutral", None, None)]
    shots += [(_core.EXPRESSIONS[e], None, (e, 63, 0, 0)) for e in range(1, 7)]
    shots += [(f"viseme {v} {_core.VISEMES[v]}", (v, 0, 63), None) for v in range(1, 15)]
    for i, (name, vis, expr) in enumerate(shots):
        pose(face, viseme=vis, expression=expr)
        label.data.body = name
        tiles.append(tmp / f"sheet_{i:02d}.png")
        render_to(scene, tiles[-1])
        out(f"rendered {name}")
    stitch(tiles, 7, path)


def before_after(scene, face, label, tmp, path):
    pose(face)
    label.data.body = "neutral"
    neutral = tmp / "ba_neutral.png"
    render_to(scene, neutral)
    tiles = []
    for name, value in GROUP_SHOTS:
        faps = fap_names.zeros()
        faps[fap_names.index(name)] = value
        pose(face, faps=faps)
        label.data.body = f"{name} {value}"
        tile = tmp / f"ba_{name}.png"
        render_to(scene, tile)
        tiles += [neutral, tile]
        out(f"rendered {name}")
    stitch(tiles, 6, path)


def animation(scene, face, out_dir, step, name="animation", sound=None):
    """NAME.mp4 from the baked frames (NAME_frames/ PNGs kept beside it; the main animation's are
    frames/), with `sound` (a WAV starting at the first frame) as its audio when given."""
    keys = face.data.shape_keys
    if keys is None or keys.animation_data is None or keys.animation_data.action is None:
        out("no baked animation in the scene: animation skipped")
        return None
    frames_dir = out_dir / ("frames" if name == "animation" else f"{name}_frames")
    if frames_dir.exists():
        shutil.rmtree(frames_dir)
    frames_dir.mkdir(parents=True)
    for ob in [face] + list(rig_store.rig_parts(face).values()):
        kb = ob.data.shape_keys.key_blocks.get(rig_store.PREVIEW_KEY) if ob.data.shape_keys else None
        if kb is not None:
            kb.value = 0.0  # the bake alone drives the face
    n = 0
    for f in range(scene.frame_start, scene.frame_end + 1, step):
        scene.frame_set(f)
        render_to(scene, frames_dir / f"{n:05d}.png")
        n += 1
    fps = scene.render.fps / scene.render.fps_base / step
    mp4 = out_dir / f"{name}.mp4"
    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg is None:
        raise FapmuscleError(f"ffmpeg is not installed (apt-get install ffmpeg) to make {mp4.name}")
    audio = ["-i", str(sound), "-c:a", "aac"] if sound else []
    cmd = [ffmpeg, "-y", "-loglevel", "error", "-framerate", f"{fps:.4f}", "-i",
           str(frames_dir / "%05d.png"), *audio, "-c:v", "libx264", "-pix_fmt", "yuv420p",
           "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", str(mp4)]
    subprocess.run(cmd, check=True)
    out(f"{name}: {mp4} ({n} frames at {fps:g} fps{', with sound' if sound else ''})")
    return mp4


def open_scene(scene_path, size, samples):
    """The scene fresh from its file, with a camera that shows the face and the render settings."""
    bpy.ops.wm.open_mainfile(filepath=str(scene_path))
    scene = bpy.context.scene
    face = find_face(scene)
    problem = render_setup.ensure_view(scene, face, set(rig_store.rig_parts(face).values()))
    if problem:
        out(f"{problem}: the face is framed by a camera of its own")
    render_setup.cycles_settings(scene, size, samples)
    return scene, face


def main(scene_path, out_dir, size=STILL_SIZE, samples=STILL_SAMPLES, anim_size=ANIM_SIZE,
         anim_samples=ANIM_SAMPLES, step=1, stills=True, anim=True):
    scene_path, out_dir = Path(scene_path), Path(out_dir)
    if not scene_path.exists():
        raise FapmuscleError(f"{scene_path}: no such .blend file")
    out_dir.mkdir(parents=True, exist_ok=True)
    tmp = out_dir / "tiles"
    tmp.mkdir(exist_ok=True)
    if anim:
        scene, face = open_scene(scene_path, anim_size, anim_samples)
        animation(scene, face, out_dir, step)
    if stills:  # opened afresh: the animation pass changed keys
        scene, face = open_scene(scene_path, size, samples)
        mute_bake(face)
        label = label_object(scene, face)
        contact_sheet(scene, face, label, tmp, out_dir / "contact_sheet.png")
        out(f"contact sheet: {out_dir / 'contact_sheet.png'}")
        before_after(scene, face, label, tmp, out_dir / "before_after.png")
        out(f"before/after: {out_dir / 'before_after.png'}")
    shutil.rmtree(tmp, ignore_errors=True)
