"""The sample head's OBJ through Blender's own importer comes in upright with its named objects,
and the .blend script bakes the importer's rotation so vertices are in Blender axes."""

import tempfile
from pathlib import Path

import bpy
import numpy as np
from mathutils import Matrix

from fapmuscle.samplehead import generate, write_obj

NAMES = {"skin", "eyeball_l", "eyeball_r", "teeth_upper", "teeth_lower", "tongue"}


def _world_coords(obj):
    co = np.empty(len(obj.data.vertices) * 3)
    obj.data.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    m = np.array(obj.matrix_world)
    return co @ m[:3, :3].T + m[:3, 3]


def _write(tmp, n=3000):
    head = generate(n)
    path = Path(tmp) / "head.obj"
    write_obj(head, path)
    return head, path


def test_importer_brings_the_head_in_upright_with_named_objects():
    with tempfile.TemporaryDirectory() as tmp:
        head, path = _write(tmp)
        bpy.ops.wm.obj_import(filepath=str(path))
        objs = {o.name: o for o in bpy.context.scene.objects}
        assert NAMES <= set(objs), sorted(objs)
        skin = _world_coords(objs["skin"])
        assert skin.shape == head.skin_vertices.shape
        assert np.allclose(skin, head.skin_vertices, atol=1e-5)
        # upright: the top of the head is the highest point, the nose tip the most forward (-Y)
        assert skin[head.feature_points["11.4"]["vertex"], 2] > skin[:, 2].max() - 1e-4
        assert skin[:, 2].max() - skin[:, 2].min() > 0.3 > np.ptp(skin[:, 0])
        assert int(np.argmin(skin[:, 1])) == head.feature_points["9.3"]["vertex"]
        left = _world_coords(objs["eyeball_l"])
        assert left[:, 0].min() > 0, "eyeball_l is not the face's left (+X) eye"
        assert np.allclose(left, head.parts["eyeball_l"][0], atol=1e-5)
        assert {m.name for m in objs["skin"].data.materials} == {"skin", "mouth"}
        assert "Color" in objs["skin"].data.attributes  # the hair, brow and lip masks


def test_blend_script_saves_separate_objects_in_blender_axes():
    import samplehead_blend

    with tempfile.TemporaryDirectory() as tmp:
        head, path = _write(tmp, 1500)
        blend = Path(tmp) / "head.blend"
        samplehead_blend.main([str(path), str(blend)])
        assert blend.exists()
        bpy.ops.wm.open_mainfile(filepath=str(blend))
        objs = {o.name: o for o in bpy.data.objects}
        assert NAMES <= set(objs)
        for name in NAMES:
            assert objs[name].matrix_world == Matrix.Identity(4), name
        co = np.empty(len(objs["skin"].data.vertices) * 3)
        objs["skin"].data.vertices.foreach_get("co", co)
        assert np.allclose(co.reshape(-1, 3), head.skin_vertices, atol=1e-5)
        assert len(objs["tongue"].data.vertices) == len(head.parts["tongue"][0])
