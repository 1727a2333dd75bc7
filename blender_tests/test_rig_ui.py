"""The sidebar tab and the overlay without a window: every panel's draw() is run against a
recording layout that checks each property and operator it names exists; the overlay's geometry
(cones, marker positions) is checked and no draw handler is installed in background runs."""

import tempfile

import bpy
import numpy as np

from test_rig_samplehead import activate, import_sample_head, ok

from fapmuscle.blender import overlay, panels  # noqa: E402


class Recorder:
    """Stands in for bpy.types.UILayout: sub-layouts are Recorders too."""

    def __init__(self, log):
        self.log = log
        self.alert = self.enabled = self.active = False
        self.operator_context = "INVOKE_DEFAULT"  # read by the draw of panels others append to

    def _sub(self, *a, **k):
        return Recorder(self.log)

    row = column = box = split = column_flow = grid_flow = _sub

    def label(self, **k):
        self.log.append(("label", k.get("text", "")))

    def separator(self, **k):
        pass

    def prop(self, data, name, **k):
        assert name in data.bl_rna.properties.keys(), f"{data} has no property {name!r}"
        self.log.append(("prop", name))

    def operator(self, idname, **k):
        mod, name = idname.split(".")
        assert hasattr(getattr(bpy.ops, mod), name), idname
        getattr(getattr(bpy.ops, mod), name).get_rna_type()  # raises when not registered
        self.log.append(("operator", idname))
        return type("Props", (), {})()

    def operator_menu_enum(self, idname, prop, **k):
        self.operator(idname)

    def menu(self, idname, **k):
        assert hasattr(bpy.types, idname), idname

    def template_list(self, list_type, list_id, data, prop, active_data, active_prop, **k):
        assert hasattr(bpy.types, list_type), list_type
        assert prop in data.bl_rna.properties.keys() and \
            active_prop in active_data.bl_rna.properties.keys()


def _draw_all():
    log = []
    for cls in panels.CLASSES:
        if not issubclass(cls, (bpy.types.Panel, bpy.types.Menu)):
            continue
        if hasattr(cls, "poll") and issubclass(cls, bpy.types.Panel) and \
                not cls.poll(bpy.context):
            continue
        fake = type("FakePanel", (), {"layout": Recorder(log)})()
        cls.draw(fake, bpy.context)
    return log


def test_panels_draw_before_and_after_rigging():
    with tempfile.TemporaryDirectory() as tmp:
        obj, parts, _, head = import_sample_head(2500, tmp)
        activate(obj)
        before = _draw_all()
        assert ("operator", "fapmuscle.detect_points") in before
        assert ("prop", "open_jaw") not in before  # the preview panel needs a rig
        from fapmuscle.blender import workflow

        workflow.store_points(obj, head.feature_points, world=True)
        ok(bpy.ops.fapmuscle.build_rig(), "build_rig")
        obj.fapmuscle.active_muscle = 0
        after = _draw_all()
        drawn = {name for kind, name in after if kind == "prop"}
        from fapmuscle.blender.properties import LOW_LEVEL_FAPS

        missing = [f["name"] for f in LOW_LEVEL_FAPS if f["name"] not in drawn]
        assert not missing, f"no slider for {missing}"
        assert any(kind == "label" and text.startswith("MW0") for kind, text in after), \
            "FAPU is not shown"


def test_overlay_geometry_and_no_handlers_in_background():
    assert bpy.app.background and overlay._handles == []
    v1, v2 = np.array([0.0, 0, 0]), np.array([0.0, 0, 1])
    segs = overlay.cone_lines(v1, v2, phi=np.pi / 2, rf=2.0)
    ends = segs.reshape(-1, 2, 3)
    assert np.allclose(np.linalg.norm(segs - v1, axis=1)[np.linalg.norm(segs - v1, axis=1) > 0],
                       2.0)  # every cone point at distance rf from v1
    angle = np.degrees(np.arccos(ends[-1, 1, 2] / 2.0))
    assert np.isclose(angle, 45.0), angle  # the edge at phi / 2
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, _, head = import_sample_head(2500, tmp)
        from fapmuscle.blender import workflow

        workflow.store_points(obj, head.feature_points, world=True)
        pts = overlay.point_positions(obj)
        exact = head.feature_points["9.3"]["co"]
        assert np.allclose(tuple(pts["9.3"][0]), exact, atol=1e-5)


def test_addon_disables_and_enables_cleanly():
    import addon_utils

    from fapmuscle.blender import preview

    addon_utils.disable("fapmuscle", default_set=True, handle_error=None)
    assert not hasattr(bpy.types.Object, "fapmuscle")
    assert preview._frame_changed not in bpy.app.handlers.frame_change_post
    assert addon_utils.enable("fapmuscle", default_set=True, handle_error=None) is not None
    assert hasattr(bpy.types.Object, "fapmuscle") and hasattr(bpy.ops.fapmuscle, "build_rig")


def test_region_sliders_default_to_the_cores_values():
    from fapmuscle.blender import properties
    from fapmuscle.core import _core

    rna = properties.FAPMUSCLE_PG_region.bl_rna.properties
    core = _core.RegionSettings().to_dict()
    assert list(properties.REGION_KEYS) == list(core)
    for k, v in core.items():  # Blender keeps a FloatProperty's default in float32
        assert abs(rna[k].default - v) < 1e-6, (k, rna[k].default, v)
