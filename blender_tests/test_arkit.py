"""ARKit on the rigged sample head: Bake ARKit Shapes makes the 52 keys (parts included), and a
small Live Link Face CSV is keyed on them and on the head FAPs; a bad CSV changes nothing."""

import tempfile
from pathlib import Path

import bpy
import numpy as np

from test_bake import rigged_head

TMP = Path(tempfile.mkdtemp(prefix="fapmuscle_arkit_test_"))
ROWS = 30  # 0.5 s at 60 fps


def _csv(path, bad_cell=False):
    from fapmuscle.arkit import capture
    from fapmuscle.arkit.table import NAMES

    shapes = [capture.COLUMN_OF_SHAPE[n] for n in NAMES]
    lines = [",".join([capture.TIMECODE, capture.COUNT, *shapes, *capture.ROTATIONS])]
    jaw = NAMES.index("jawOpen")
    for i in range(ROWS):
        w = ["0"] * 52
        w[jaw] = f"{i / (ROWS - 1):.4f}"
        if bad_cell and i == 20:
            w[jaw] = "oops"
        lines.append(",".join([f"01:02:03:{i // 2:02d}.{500 * (i % 2):03d}", "61", *w,
                               "0.1", "0", "0", "0.2", "0", "0", "0.2", "0", "0"]))
    path.write_text("\n".join(lines) + "\n")
    return path


def _baked():
    from fapmuscle.blender import compat

    obj = rigged_head(1200)
    with compat.temp_override(bpy.context, object=obj, active_object=obj,
                              selected_objects=[obj]):
        assert bpy.ops.fapmuscle.bake_arkit_shapes() == {"FINISHED"}
    return obj


def _co(kb):
    co = np.empty(len(kb.data) * 3, dtype=np.float32)
    kb.data.foreach_get("co", co)
    return co.reshape(-1, 3)


def test_bake_makes_the_52_shape_keys_posed_by_the_rig():
    from fapmuscle.arkit.table import NAMES
    from fapmuscle.blender import arkit_bake, rig_store

    obj = _baked()
    blocks = obj.data.shape_keys.key_blocks
    assert all(n in blocks for n in NAMES)
    base = _co(obj.data.shape_keys.reference_key)
    size = np.ptp(base, axis=0).max()
    parts = [ob.data.shape_keys for ob in rig_store.rig_parts(obj).values()
             if ob.data.shape_keys is not None]

    def moved(key, n):
        kb = key.key_blocks.get(n)
        return kb is not None and np.abs(_co(kb) - _co(key.reference_key)).max() > 1e-3 * size

    for n in NAMES:  # eyeLookIn/Out turn only the eyeballs
        assert moved(obj.data.shape_keys, n) or any(moved(k, n) for k in parts), n
    lower = rig_store.rig_parts(obj)["teeth_lower"]
    keys = lower.data.shape_keys.key_blocks
    assert "jawOpen" in keys and "eyeBlinkLeft" not in keys
    down = (_co(keys["jawOpen"]) - _co(lower.data.shape_keys.reference_key)) @ \
        np.array(lower.matrix_world)[:3, :3].T  # in world axes: the head is upright
    assert down[:, 2].mean() < 0
    eye = rig_store.rig_parts(obj)["eyeball_l"].data.shape_keys.key_blocks
    assert {"eyeLookInLeft", "eyeLookOutLeft"} <= set(eye.keys())
    first = _co(blocks["jawOpen"]).copy()
    count = len(blocks)
    arkit_bake.bake_shapes(obj)  # a re-bake rewrites the keys, it does not add
    assert len(obj.data.shape_keys.key_blocks) == count
    np.testing.assert_allclose(_co(obj.data.shape_keys.key_blocks["jawOpen"]), first, atol=1e-6)


def test_import_a_capture_keys_the_shapes_and_head_faps():
    from fapmuscle.blender import bake_fcurves, compat, rig_store

    obj = _baked()
    path = _csv(TMP / "take.csv")
    scene = bpy.context.scene
    with compat.temp_override(bpy.context, object=obj, active_object=obj):
        assert bpy.ops.fapmuscle.import_arkit_capture(filepath=str(path), start_frame=5,
                                                      timecode_fps=30) == {"FINISHED"}
    assert scene.render.fps == 60 and (scene.frame_start, scene.frame_end) == (5, 5 + ROWS - 1)
    key = obj.data.shape_keys
    jaw = bake_fcurves.curves_of(key, 'key_blocks["jawOpen"]')['key_blocks["jawOpen"].value'][0]
    assert len(jaw.keyframe_points) == ROWS
    assert abs(jaw.evaluate(5) - 0.0) < 1e-6 and abs(jaw.evaluate(5 + ROWS - 1) - 1.0) < 1e-4
    assert not bake_fcurves.curves_of(key, 'key_blocks["eyeLookInLeft"]')  # eyes via FAPs
    yaw = bake_fcurves.curves_of(obj, "fapmuscle.faps.head_yaw")["fapmuscle.faps.head_yaw"][0]
    assert abs(yaw.evaluate(10) - 0.1 / 1e-5) < 1
    assert bake_fcurves.curves_of(obj, "fapmuscle.faps.yaw_l_eyeball")
    teeth = rig_store.rig_parts(obj)["teeth_lower"].data.shape_keys
    assert bake_fcurves.curves_of(teeth, 'key_blocks["jawOpen"]')
    scene.frame_set(5 + ROWS - 1)
    assert abs(key.key_blocks["jawOpen"].value - 1.0) < 1e-4


def test_a_bad_capture_is_refused_whole():
    from fapmuscle.blender import compat

    obj = _baked()
    path = _csv(TMP / "bad.csv", bad_cell=True)
    before = obj.data.shape_keys.animation_data
    with compat.temp_override(bpy.context, object=obj, active_object=obj):
        try:
            status = bpy.ops.fapmuscle.import_arkit_capture(filepath=str(path))
        except RuntimeError as exc:  # the operator's ERROR report surfaces as RuntimeError
            assert "line 22, column" in str(exc) and "(JawOpen): 'oops' is not a number" in \
                str(exc), exc
        else:
            raise AssertionError(f"a bad capture was imported: {status}")
    assert obj.data.shape_keys.animation_data is before is None
