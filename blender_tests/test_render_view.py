"""Issue 15, correctness 5: `rig` saves no startup objects, and `render` frames the face itself
or fails with the reason when the face cannot be seen."""

import tempfile
from pathlib import Path

import bpy
import numpy as np

STARTUP = ("Cube", "Camera", "Light")


def _rigged_blend(tmp):
    """The small sample head rigged by the `rig` job from a scene holding the startup objects."""
    from fapmuscle.blender.jobs import rig
    from fapmuscle.samplehead import generate, write_fp_json, write_obj

    head = generate(vertices=1200)
    write_obj(head, str(tmp / "head.obj"))
    write_fp_json(head, str(tmp / "head.json"))
    bpy.ops.mesh.primitive_cube_add(size=2.0)  # what the factory startup scene holds
    bpy.context.object.name = "Cube"
    for name, data in (("Camera", bpy.data.cameras.new("Camera")),
                       ("Light", bpy.data.lights.new("Light", "POINT"))):
        bpy.context.scene.collection.objects.link(bpy.data.objects.new(name, data))
    rig.main(str(tmp / "head.obj"), str(tmp / "rig.blend"), fp_file=str(tmp / "head.json"))
    return tmp / "rig.blend"


def _face():
    from fapmuscle.blender import rig_store

    return next(o for o in bpy.context.scene.objects if rig_store.is_rigged(o))


def test_rig_saves_no_startup_objects():
    with tempfile.TemporaryDirectory() as tmp:
        path = _rigged_blend(Path(tmp))
        bpy.ops.wm.open_mainfile(filepath=str(path))
        names = {o.name for o in bpy.data.objects}
        assert not names & set(STARTUP), names
        assert bpy.context.scene.camera is None


def test_render_frames_the_face_when_the_camera_looks_away():
    from fapmuscle.blender import render_setup
    from fapmuscle.blender.jobs import render

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        path = _rigged_blend(tmp)
        bpy.ops.wm.open_mainfile(filepath=str(path))
        scene = bpy.context.scene
        cam = bpy.data.objects.new("away", bpy.data.cameras.new("away"))
        scene.collection.objects.link(cam)
        cam.location = (0.0, 3.0, 0.0)  # behind the head, looking down -Z: no face in view
        scene.camera = cam
        bpy.ops.wm.save_as_mainfile(filepath=str(path))
        assert "camera" in render_setup.view_problem(scene, _face())
        render.main(str(path), str(tmp), size=48, samples=1, anim=False)
        sheet = bpy.data.images.load(str(tmp / "contact_sheet.png"))
        px = np.empty(sheet.size[0] * sheet.size[1] * 4, np.float32)
        sheet.pixels.foreach_get(px)
        # a blank grey sheet has one colour; the faces give the tiles a spread of them
        assert px.reshape(-1, 4)[:, :3].std(axis=0).max() > 0.05


def test_render_fails_when_an_object_hides_the_face():
    from fapmuscle.blender import render_setup
    from fapmuscle.errors import FapmuscleError

    with tempfile.TemporaryDirectory() as tmp:
        bpy.ops.wm.open_mainfile(filepath=str(_rigged_blend(Path(tmp))))
        scene, face = bpy.context.scene, _face()
        bpy.ops.mesh.primitive_cube_add(size=0.6)  # a box around the head, not the camera
        bpy.context.object.name = "Box"
        try:
            render_setup.ensure_view(scene, face)
        except FapmuscleError as exc:
            assert "'Box' hides" in str(exc), exc
        else:
            raise AssertionError("a face inside a box was rendered")
