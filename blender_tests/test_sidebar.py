"""Issue 15, the sidebar: named viseme and expression pickers over the animatable integers, FAP
sliders that read as words with tooltips from the FAP table, reasons for what is greyed or
missing, Build Face Rig on a selected mesh only, the unsupported FAPs listed, the overlay and the
muscle list one FAP group at a time, the .fap browser's folder remembered, the FAPU folded."""

import json
import tempfile
from pathlib import Path

import bpy
from support import ROOT
from test_rig_samplehead import activate, import_sample_head, ok
from test_rig_ui import Recorder

from fapmuscle.blender import fap_import, ops_rig, overlay, panels, properties, workflow
from fapmuscle.core import _core

TRACK = ROOT / "sample_scenes" / "tracks" / "expressions.fap"


def _rigged(tmp):
    obj, _, _, head = import_sample_head(2500, tmp)
    activate(obj)
    workflow.store_points(obj, head.feature_points, world=True)
    ok(bpy.ops.fapmuscle.build_rig(), "build_rig")
    return obj


def _draw(panel):
    log = []
    panel.draw(type("FakePanel", (), {"layout": Recorder(log)})(), bpy.context)
    return log


def test_fap_labels_read_as_words_and_tooltips_come_from_the_table():
    rna = properties.FAPMUSCLE_PG_faps.bl_rna.properties
    for f in properties.LOW_LEVEL_FAPS:
        prop = rna[f["name"]]
        words = prop.name.replace(",", "").split()
        assert all(len(w) > 1 for w in words), prop.name  # no "t", "b", "l", "r", "m", "o"
        tip = prop.description
        assert tip.startswith(f"FAP {f['number']} ") and f["unit"] in tip, tip
        assert f["direction"] in tip and f"{f['range'][0]}..{f['range'][1]}" in tip, tip
    assert properties.fap_label("lower_t_lip_lm") == "Lower top lip left middle"
    assert properties.fap_label("stretch_l_cornerlip_o") == "Stretch left lip corner, outer"


def test_viseme_and_expression_are_named_dropdowns_over_the_keyed_integers():
    with tempfile.TemporaryDirectory() as tmp:
        obj = _rigged(tmp)
        faps = obj.fapmuscle.faps
        rna = faps.bl_rna.properties
        names = [item.name for item in rna["viseme1"].enum_items]
        assert names[1] == "1: p, b, m" and len(names) == len(_core.VISEMES), names
        assert [i.name for i in rna["expression1"].enum_items][1:] == \
            [n.capitalize() for n in _core.EXPRESSIONS[1:]]
        faps.expression1 = "1"  # the dropdown sets the integer the bake and the import key
        assert faps.expression_select1 == 1
        faps.viseme_select2 = 10
        assert faps.viseme2 == "10"
        for name in ("viseme_blend", "expression_intensity1", "expression_intensity2"):
            assert rna[name].hard_max == properties.INTENSITY_MAX and rna[name].description
        log = _draw(panels.FAPMUSCLE_PT_preview)
        drawn = {name for kind, name in log if kind == "prop"}
        assert {"viseme1", "viseme2", "expression1", "expression2"} <= drawn
        assert not drawn & {"viseme_select1", "expression_select1"}  # no bare integers
        bpy.context.scene.frame_set(7)
        ok(bpy.ops.fapmuscle.key_high_level(kind="EXPRESSION"), "key_high_level")
        curve = obj.animation_data.action.fcurves.find("fapmuscle.faps.expression_select1")
        assert curve.evaluate(7) == 1 and curve.keyframe_points[0].interpolation == "CONSTANT"


def test_no_selected_mesh_says_so_and_build_needs_a_selected_mesh():
    log = _draw(panels.FAPMUSCLE_PT_face)  # empty scene
    assert any("Select a face mesh" in text for kind, text in log if kind == "label"), log
    with tempfile.TemporaryDirectory() as tmp:
        obj, _, _, head = import_sample_head(2500, tmp)
        activate(obj)
        assert not bpy.ops.fapmuscle.build_rig.poll()  # no feature points yet
        workflow.store_points(obj, head.feature_points, world=True)
        assert bpy.ops.fapmuscle.build_rig.poll()
        obj.select_set(False)  # still active, nothing selected
        assert not bpy.ops.fapmuscle.build_rig.poll()
        assert panels._face(bpy.context) is None


def test_greyed_operators_say_why():
    """Every FAP Muscle operator whose poll fails in an empty scene gives a reason."""
    import re

    from fapmuscle.blender import registration

    silent = []
    for mod in registration._modules():
        if not mod.__name__.split(".")[-1] in ("ops_rig", "ops_points", "fap_import"):
            continue
        source = Path(mod.__file__).read_text()
        for cls in mod.CLASSES:
            if not issubclass(cls, bpy.types.Operator) or "poll" not in cls.__dict__:
                continue
            body = source[source.index(f"class {cls.__name__}"):]
            body = body[:body.index("def execute")] if "def execute" in body else body
            poll = body[body.index("def poll"):]
            poll = re.split(r"\n    def |\n\nclass ", poll)[0]
            if not re.search(r"refuse|poll_message_set|_poll_\w+\(cls", poll):
                silent.append(cls.__name__)
    assert not silent, f"greyed out without a reason: {silent}"
    assert not bpy.ops.fapmuscle.build_rig.poll()
    assert not bpy.ops.fapmuscle.reset_neutral.poll()


def test_build_lists_the_unsupported_faps_with_reasons():
    with tempfile.TemporaryDirectory() as tmp:
        obj = _rigged(tmp)
        from fapmuscle.blender import rig_store

        expected = ops_rig.unsupported_lines(rig_store.face_rig(obj))
        stored = json.loads(obj.fapmuscle.unsupported_faps)
        assert set(map(int, stored)) == set(expected)
        if expected:  # the sample head lacks ears that move, for one
            assert panels.FAPMUSCLE_PT_unsupported.poll(bpy.context)
            log = _draw(panels.FAPMUSCLE_PT_unsupported)
            labels = [text for kind, text in log if kind == "label"]
            number, why = next(iter(stored.items()))
            assert any(text.startswith(f"{number} ") for text in labels), labels
        labels = [text for kind, text in _draw(panels.FAPMUSCLE_PT_rig) if kind == "label"]
        assert "Muscle of FAP" in labels and "Gain" in labels  # the list's header


def test_overlay_shows_one_group_and_highlights_the_active_fap():
    with tempfile.TemporaryDirectory() as tmp:
        obj = _rigged(tmp)
        rig = obj.fapmuscle
        by_group = {}
        for m in rig.muscles:
            by_group.setdefault(properties.FAP_GROUP[m.fap], []).append(m.fap)
        group = max(by_group, key=lambda g: len(set(by_group[g])))  # a group of several FAPs
        rig.muscle_group = str(group)
        active = rig.muscles[rig.active_muscle]
        assert properties.FAP_GROUP[active.fap] == group  # the group change picked one of it
        others, lit, cone = overlay.muscle_segments(obj)
        n_lit = sum(1 for f in by_group[group] if f == active.fap)
        assert len(lit) == 2 * n_lit and len(others) == 2 * (len(by_group[group]) - n_lit)
        assert len(others) + len(lit) < 2 * len(rig.muscles) and len(cone)
        ul = type("List", (), {"bitflag_filter_item": 1 << 30})()  # UILists come from Blender
        flags, _ = panels.FAPMUSCLE_UL_muscles.filter_items(ul, bpy.context, rig, "muscles")
        assert sum(1 for f in flags if f) == len(by_group[group])


def test_fap_browser_remembers_its_folder():
    with tempfile.TemporaryDirectory() as tmp:
        obj = _rigged(tmp)
        scene = bpy.context.scene
        ok(bpy.ops.fapmuscle.import_fap(filepath=str(TRACK), rig=obj.name), "import_fap")
        assert getattr(scene, fap_import.FOLDER_PROP) == str(TRACK.parent)


def test_fapu_is_folded_in_its_own_subpanel():
    panel = panels.FAPMUSCLE_PT_fapu
    assert panel.bl_parent_id == "FAPMUSCLE_PT_points" and "DEFAULT_CLOSED" in panel.bl_options
    with tempfile.TemporaryDirectory() as tmp:
        _rigged(tmp)
        labels = [text for kind, text in _draw(panels.FAPMUSCLE_PT_points) if kind == "label"]
        assert not any(text.startswith("MW0") for text in labels)
        assert ["Point", "Vertex", "Confidence"] == [t for t in labels if t in
                                                     ("Point", "Vertex", "Confidence")]


def test_split_labels_fit_the_default_sidebar_width():
    rna = properties.FAPMUSCLE_PG_rig.bl_rna.properties
    room = panels.LABEL_SPLIT * panels.DEFAULT_WIDTH / panels.CHAR_WIDTH - 2  # padding
    names = [rna[n].name for n in properties.PART_NAMES + properties.PIVOT_NAMES] + \
        ["Looks along", "FAP group", "Viseme 1", "Expression 2"]
    long = [n for n in names if len(n) > room]
    assert not long, f"cut at the default width: {long}"
