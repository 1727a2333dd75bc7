"""Fit to Shapes in Blender: greyed out with a reason on a face without a rig; on a rigged head
with a shape key the rig made with stronger lip muscles it fits the lips' gain back, shows the
error before and after, saves a preset, and undoes in one step."""

import json
import tempfile
from pathlib import Path

import bpy
import numpy as np

from test_bake import rigged_head
from test_rig_samplehead import ok

from fapmuscle.blender import ops_calibrate, presets, rig_store  # noqa: E402
from fapmuscle.fap_names import NUMBER, zeros  # noqa: E402

TRUE_GAIN = 1.5


def _add_target(obj, name):
    """A shape key posed by the rig with the lips' muscle gain at TRUE_GAIN."""
    s = rig_store.rig_settings(obj)
    s.set_region("lips", muscle_gain=TRUE_GAIN)
    faps = zeros()
    for fap in ("raise_l_cornerlip", "raise_r_cornerlip"):
        faps[NUMBER[fap] - 1] = 150
    pos = rig_store.make_rig(obj, settings=s).evaluate(faps)["skin"]
    kb = obj.shape_key_add(name=name, from_mix=False)
    kb.data.foreach_set("co", rig_store.face_to_local(obj, pos).astype(np.float32).ravel())
    return kb


def test_greyed_out_without_a_rig():
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.mesh.primitive_cube_add()
    assert not bpy.ops.fapmuscle.fit_shapes.poll()
    assert "no face rig" in ops_calibrate.why_not(bpy.context)


def test_fits_a_shape_key_shows_before_and_after_and_undoes():
    obj = rigged_head(1200)
    name = obj.name
    _add_target(obj, "smile")
    bpy.context.view_layer.objects.active = obj
    with tempfile.TemporaryDirectory() as tmp:
        presets.user_dir = lambda: Path(tmp) / "presets"
        bpy.ops.ed.undo_push(message="before the fit")
        result = bpy.ops.fapmuscle.fit_shapes("EXEC_DEFAULT", True, source="SHAPE_KEYS",
                                              shape_keys=[{"name": "smile", "use": True}],
                                              preset="smile fit", regions="lips")
        ok(result, "fit_shapes")
        obj = bpy.data.objects[name]
        gain = obj.fapmuscle.regions["lips"].muscle_gain
        assert gain > 1.1, gain  # from 1.0 toward TRUE_GAIN
        rep = ops_calibrate.last_fit(bpy.context, obj)
        (t,) = rep["targets"]
        assert t["name"] == "smile" and t["after"] < 0.5 * t["before"], t
        saved = json.loads((Path(tmp) / "presets" / "smile fit.json").read_text())
        assert saved["lips"]["muscle_gain"] == round(gain, 6)
        ok(bpy.ops.ed.undo(), "undo")
        assert bpy.data.objects[name].fapmuscle.regions["lips"].muscle_gain == 1.0


def test_nothing_picked_is_refused_and_changes_nothing():
    obj = rigged_head(1200)
    _add_target(obj, "smile")
    bpy.context.view_layer.objects.active = obj
    try:
        bpy.ops.fapmuscle.fit_shapes("EXEC_DEFAULT", True, source="SHAPE_KEYS",
                                     shape_keys=[{"name": "smile", "use": False}])
    except RuntimeError as exc:  # the operator's error report
        assert "pick one or more target shape keys" in str(exc)
    else:
        raise AssertionError("a fit with no target ran")
    assert obj.fapmuscle.regions["lips"].muscle_gain == 1.0


def test_the_captured_preset_applies_the_fitted_numbers():
    from fapmuscle.calibration import fitted_presets

    obj = rigged_head(1200)
    bpy.context.view_layer.objects.active = obj
    ok(bpy.ops.fapmuscle.apply_preset(preset="captured"), "apply_preset")
    want = fitted_presets.values("captured")
    for r in obj.fapmuscle.regions:
        for k, v in want[r.name].items():
            assert np.isclose(getattr(r, k), v, rtol=1e-6), (r.name, k)
