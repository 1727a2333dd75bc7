"""The 3D View sidebar tab "FAP Muscle": face and parts, feature points, rig, tuning, preview
(one sub-panel per FAP group, from the FAP table), and the Object > FAP Muscle menu that makes
every operator findable in F3 search."""

import json
import textwrap

import bpy

from ..core import _core as _CORE
from . import preview, workflow
from .properties import LOW_LEVEL_FAPS, PART_NAMES, PIVOT_NAMES

REGISTER_ORDER = 70
CATEGORY = "FAP Muscle"
CHAR_WIDTH = 7.0  # pixels of an average character of the UI font at scale 1
TEXT_MARGIN = 70.0  # pixels of a box's row that are not text (icon, padding) at scale 1
LOW_CONFIDENCE = 0.5


def _face(context):
    obj = context.object
    return obj if obj is not None and obj.type == "MESH" else None


class _Panel:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = CATEGORY

    @classmethod
    def poll(cls, context):
        return _face(context) is not None


class FAPMUSCLE_UL_points(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_prop, index=0):
        row = layout.row(align=True)
        row.label(text=item.fdp)
        row.label(text=f"v {item.vertex}" if item.object == "skin" else item.object)
        sub = row.row()
        sub.alert = item.confidence < 0.5
        sub.label(text=f"{item.confidence:.2f}")


def wrapped(layout, context, text, icon="NONE"):
    """Labels holding `text` wrapped to the panel's width (the first line carries the icon)."""
    scale = context.preferences.view.ui_scale
    chars = max(16, int((context.region.width - TEXT_MARGIN * scale) / (CHAR_WIDTH * scale)))
    col = layout.column(align=True)
    for i, line in enumerate(textwrap.wrap(text, chars) or [""]):
        col.label(text=line, icon=icon if i == 0 else "BLANK1" if icon != "NONE" else "NONE")


class FAPMUSCLE_UL_parts(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_prop, index=0):
        split = layout.split(factor=0.3)
        split.label(text=item.name)  # "#k" for a loose part of the face, else its object
        split = split.split(factor=0.68)
        split.prop(item, "kind", text="")
        split.alert = item.confidence < LOW_CONFIDENCE
        split.label(text=f"{item.confidence:.2f}")


class FAPMUSCLE_UL_regions(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_prop, index=0):
        row = layout.row(align=True)
        row.label(text=item.name)
        row.label(text=f"k_s {item.k_s:.2g}  gain {item.muscle_gain:.2g}")


class FAPMUSCLE_UL_muscles(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_prop, index=0):
        row = layout.row(align=True)
        row.label(text=item.name, icon="MODIFIER" if item.edited else "NONE")
        row.label(text=f"gain {item.gain:.2g}")


class FAPMUSCLE_PT_face(_Panel, bpy.types.Panel):
    bl_label = "Face"

    def draw(self, context):
        obj = _face(context)
        rig = obj.fapmuscle
        col = self.layout.column()
        col.label(text=obj.name, icon="OBJECT_DATA")
        col.prop(rig, "forward")
        col.operator("fapmuscle.check_mesh", icon="CHECKMARK")
        findings = json.loads(rig.report) if rig.report else []
        if findings:
            box = col.box()
            for f in findings:
                wrapped(box, context, f["message"],
                        "INFO" if f["severity"] == "info" else "ERROR")
                if f["fix"]:
                    wrapped(box, context, "Fix: " + f["fix"], "BLANK1")
        if not rig.is_rig:
            col.operator("fapmuscle.cut_mouth", icon="SCULPTMODE_HLT")
        col.separator()
        col.label(text="Parts")
        col.operator("fapmuscle.find_parts", icon="VIEWZOOM")
        if len(rig.parts):
            col.template_list("FAPMUSCLE_UL_parts", "", rig, "parts", rig, "active_part", rows=4)
        sub = col.column(align=True)
        sub.label(text="Part objects the core moves:")
        for name in PART_NAMES:
            sub.prop(rig, name)


class FAPMUSCLE_PT_points(_Panel, bpy.types.Panel):
    bl_label = "Feature Points"

    def draw(self, context):
        obj = _face(context)
        rig = obj.fapmuscle
        col = self.layout.column()
        col.operator("fapmuscle.detect_points", icon="PARTICLE_POINT")
        col.template_list("FAPMUSCLE_UL_points", "", rig, "feature_points", rig, "active_point",
                          rows=5)
        row = col.row(align=True)
        row.operator("fapmuscle.move_point", text="Drag", icon="VIEW_PAN")
        row.operator("fapmuscle.set_point", text="To Selected", icon="VERTEXSEL")
        row = col.row(align=True)
        row.operator("fapmuscle.import_points", text="Import", icon="IMPORT")
        row.operator("fapmuscle.export_points", text="Export", icon="EXPORT")
        fapu = workflow.fapu(obj) if len(rig.feature_points) else {}
        if fapu:
            box = col.box()
            box.label(text="FAPU (mesh units per 1024 units)")
            for k in ("MNS", "MW", "ES", "ENS", "IRISD"):
                if k in fapu:
                    box.label(text=f"{k}0 = {fapu[k] * 1024:.4g}")


class FAPMUSCLE_PT_rig(_Panel, bpy.types.Panel):
    bl_label = "Rig"

    def draw(self, context):
        obj = _face(context)
        rig = obj.fapmuscle
        col = self.layout.column()
        col.operator("fapmuscle.build_rig", icon="ARMATURE_DATA",
                     text="Rebuild Rig" if rig.is_rig else "Build Rig")
        if not rig.is_rig:
            return
        for name in PIVOT_NAMES:
            col.prop(rig, name)
        row = col.row(align=True)
        row.prop(rig, "show_points", toggle=True)
        row.prop(rig, "show_muscles", toggle=True)
        col.template_list("FAPMUSCLE_UL_muscles", "", rig, "muscles", rig, "active_muscle", rows=4)
        if 0 <= rig.active_muscle < len(rig.muscles):
            m = rig.muscles[rig.active_muscle]
            box = col.box()
            for p in ("phi", "rs", "rf", "gain"):
                box.prop(m, p)
            box.label(text=f"k = {m.k:.3g} per FAP unit")
            if m.edited:
                box.operator("fapmuscle.restore_muscle", icon="LOOP_BACK")
        col.operator("fapmuscle.remove_rig", icon="TRASH")


class FAPMUSCLE_PT_tune(_Panel, bpy.types.Panel):
    bl_label = "Regions"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        rig = _face(context).fapmuscle
        col = self.layout.column()
        row = col.row(align=True)
        row.operator_menu_enum("fapmuscle.apply_preset", "preset", text="Presets")
        row.operator("fapmuscle.save_preset", text="", icon="ADD")
        col.template_list("FAPMUSCLE_UL_regions", "", rig, "regions", rig, "active_region", rows=4)
        if 0 <= rig.active_region < len(rig.regions):
            r = rig.regions[rig.active_region]
            for p in ("k_s", "k_d", "k_b", "rest_scale", "muscle_gain"):
                col.prop(r, p)
            col.label(text=f"Paint vertex group 'FAP {r.name}', then Rebuild Rig")


class FAPMUSCLE_PT_preview(_Panel, bpy.types.Panel):
    bl_label = "FAP Preview"

    @classmethod
    def poll(cls, context):
        obj = _face(context)
        return obj is not None and obj.fapmuscle.is_rig

    def draw(self, context):
        rig = _face(context).fapmuscle
        col = self.layout.column()
        row = col.row(align=True)
        row.prop(rig, "preview", toggle=True)
        row.operator("fapmuscle.reset_neutral", icon="LOOP_BACK")
        error = preview.last_error(_face(context))
        if error:
            box = col.box()
            box.alert = True
            box.label(text=error, icon="ERROR")
        faps = rig.faps
        box = col.box()
        box.label(text="Viseme")
        row = box.row(align=True)
        for i in (1, 2):
            sel = getattr(faps, f"viseme_select{i}")
            row.prop(faps, f"viseme_select{i}", text=_CORE.VISEMES[sel] if sel < 15 else "")
        box.prop(faps, "viseme_blend")
        box = col.box()
        box.label(text="Expression")
        for i in (1, 2):
            row = box.row(align=True)
            sel = getattr(faps, f"expression_select{i}")
            row.prop(faps, f"expression_select{i}", text=_CORE.EXPRESSIONS[sel] if sel < 7 else "")
            row.prop(faps, f"expression_intensity{i}", text="Intensity")


def _group_panel(group, title):
    names = [f["name"] for f in LOW_LEVEL_FAPS if f["group"] == group]

    def draw(self, context):
        col = self.layout.column(align=True)
        faps = _face(context).fapmuscle.faps
        for n in names:
            col.prop(faps, n, slider=True)

    return type(f"FAPMUSCLE_PT_faps_{group}", (_Panel, bpy.types.Panel), {
        "bl_label": title.capitalize(), "bl_parent_id": "FAPMUSCLE_PT_preview",
        "bl_options": {"DEFAULT_CLOSED"}, "draw": draw,
        "poll": FAPMUSCLE_PT_preview.poll})


_GROUPS = sorted({(f["group"], f["group_name"]) for f in LOW_LEVEL_FAPS})
GROUP_PANELS = tuple(_group_panel(g, t) for g, t in _GROUPS)


class FAPMUSCLE_MT_rig(bpy.types.Menu):
    bl_label = "FAP Muscle"
    bl_idname = "FAPMUSCLE_MT_rig"

    def draw(self, context):
        lay = self.layout
        for op in ("check_mesh", "find_parts", "cut_mouth", "detect_points", "set_point",
                   "import_points", "export_points", "build_rig", "update_preview",
                   "reset_neutral", "save_preset", "remove_rig"):
            lay.operator(f"fapmuscle.{op}")
        lay.operator_menu_enum("fapmuscle.apply_preset", "preset")


def _menu(self, context):
    self.layout.menu(FAPMUSCLE_MT_rig.bl_idname)


CLASSES = (FAPMUSCLE_UL_points, FAPMUSCLE_UL_parts, FAPMUSCLE_UL_regions, FAPMUSCLE_UL_muscles,
           FAPMUSCLE_PT_face, FAPMUSCLE_PT_points, FAPMUSCLE_PT_rig, FAPMUSCLE_PT_tune, FAPMUSCLE_PT_preview) + \
    GROUP_PANELS + (FAPMUSCLE_MT_rig,)


def register_extra():
    bpy.types.VIEW3D_MT_object.append(_menu)


def unregister_extra():
    bpy.types.VIEW3D_MT_object.remove(_menu)
