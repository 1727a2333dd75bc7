"""The 3D View sidebar tab "FAP Muscle": face and parts, feature points, rig, tuning, preview
(one sub-panel per FAP group, from the FAP table), and the Object > FAP Muscle menu that makes
every operator findable in F3 search."""

import json
import textwrap

import bpy

from . import ops_calibrate, preview, workflow
from .properties import (FAP_GROUP, FAP_TABLE, INTENSITY_MAX, LOW_LEVEL_FAPS, PART_NAMES,
                         PIVOT_NAMES, REGION_KEYS, fap_label)

REGISTER_ORDER = 70
CATEGORY = "FAP Muscle"
CHAR_WIDTH = 7.0  # pixels of an average character of the UI font at scale 1
TEXT_MARGIN = 70.0  # pixels of a box's row that are not text (icon, padding) at scale 1
DEFAULT_WIDTH = 200.0  # pixels of the sidebar's rows at its default width, scale 1 (no region: tests)
LOW_CONFIDENCE = 0.5
LABEL_SPLIT = 0.5  # share of a row a property's label gets where labels are drawn apart
FAP_NAMES = {f["number"]: f["name"] for f in FAP_TABLE}
NO_FACE_HINT = "Select a face mesh (click it in the viewport or the Outliner) to rig and animate it"


def _face(context):
    """The face the panels show: the active object when it is a selected mesh."""
    obj = context.object
    return obj if obj is not None and obj.type == "MESH" and obj.select_get() else None


def labelled(layout, data, prop, text):
    """`prop` with its label on the left, apart, so neither is cut at the sidebar's width."""
    split = layout.split(factor=LABEL_SPLIT)
    split.label(text=text)
    split.prop(data, prop, text="")


class _Panel:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = CATEGORY

    @classmethod
    def poll(cls, context):
        return _face(context) is not None


POINT_COLUMNS = (("Point", 0.22), ("Vertex", 0.45))  # header, share of the rest it leaves


def _point_columns(layout):
    """The points list's three columns, split alike in the header and the rows."""
    (_, first), (_, second) = POINT_COLUMNS
    split = layout.split(factor=first)
    point = split.column()
    rest = split.split(factor=second)
    return point, rest.column(), rest.column()


class FAPMUSCLE_UL_points(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_prop, index=0):
        point, where, conf = _point_columns(layout)
        point.label(text=item.fdp)
        where.label(text=str(item.vertex) if item.object == "skin" else item.object)
        conf.alert = item.confidence < LOW_CONFIDENCE
        conf.label(text=f"{item.confidence:.2f}")


def wrapped(layout, context, text, icon="NONE"):
    """Labels holding `text` wrapped to the panel's width (the first line carries the icon)."""
    scale = context.preferences.view.ui_scale
    width = context.region.width if context.region is not None else DEFAULT_WIDTH * scale
    chars = max(16, int((width - TEXT_MARGIN * scale) / (CHAR_WIDTH * scale)))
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


MUSCLE_SPLIT = 0.78  # the muscle list: FAP words and number | gain


class FAPMUSCLE_UL_muscles(bpy.types.UIList):
    """The muscles of the FAP group the overlay shows, each as its FAP in words and its number
    among that FAP's muscles; edited ones are marked."""

    def draw_item(self, context, layout, data, item, icon, active_data, active_prop, index=0):
        first = index
        while first > 0 and data.muscles[first - 1].fap == item.fap:
            first -= 1
        split = layout.split(factor=MUSCLE_SPLIT)
        split.label(text=f"{fap_label(FAP_NAMES[item.fap])} {index - first + 1}",
                    icon="MODIFIER" if item.edited else "NONE")
        split.label(text=f"{item.gain:.2g}")

    def filter_items(self, context, data, propname):
        group = int(data.muscle_group)
        flags = [self.bitflag_filter_item if FAP_GROUP.get(m.fap) == group else 0
                 for m in getattr(data, propname)]
        return flags, []


class FAPMUSCLE_PT_face(_Panel, bpy.types.Panel):
    bl_label = "Face"

    @classmethod
    def poll(cls, context):
        return True  # without a face it says how to get one: the tab never vanishes unexplained

    def draw(self, context):
        obj = _face(context)
        if obj is None:
            wrapped(self.layout, context, NO_FACE_HINT, "INFO")
            return
        rig = obj.fapmuscle
        col = self.layout.column()
        col.label(text=obj.name, icon="OBJECT_DATA")
        labelled(col, rig, "forward", "Looks along")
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
            labelled(sub, rig, name, rig.bl_rna.properties[name].name)


class FAPMUSCLE_PT_points(_Panel, bpy.types.Panel):
    bl_label = "Feature Points"

    def draw(self, context):
        obj = _face(context)
        rig = obj.fapmuscle
        col = self.layout.column()
        col.operator("fapmuscle.detect_points", icon="PARTICLE_POINT")
        if len(rig.feature_points):
            header = col.box().row()
            for column, (name, _) in zip(_point_columns(header), POINT_COLUMNS + (("Confidence", 0),)):
                column.label(text=name)
        col.template_list("FAPMUSCLE_UL_points", "", rig, "feature_points", rig, "active_point",
                          rows=5)
        row = col.row(align=True)
        row.operator("fapmuscle.move_point", text="Drag", icon="VIEW_PAN")
        row.operator("fapmuscle.set_point", text="To Selected", icon="VERTEXSEL")
        col.operator("fapmuscle.refit_points", text="Re-fit", icon="FILE_REFRESH")
        row = col.row(align=True)
        row.operator("fapmuscle.import_points", text="Import", icon="IMPORT")
        row.operator("fapmuscle.export_points", text="Export", icon="EXPORT")


class FAPMUSCLE_PT_fapu(_Panel, bpy.types.Panel):
    """The face's FAP units, folded: they are read, rarely needed, and long."""
    bl_label = "FAPU"
    bl_parent_id = "FAPMUSCLE_PT_points"
    bl_options = {"DEFAULT_CLOSED"}

    @classmethod
    def poll(cls, context):
        obj = _face(context)
        return obj is not None and len(obj.fapmuscle.feature_points) > 0

    def draw(self, context):
        fapu = workflow.fapu(_face(context))
        col = self.layout.column(align=True)
        col.label(text="Mesh units per 1024 FAP units:")
        for k in ("MNS", "MW", "ES", "ENS", "IRISD"):
            if k in fapu:
                col.label(text=f"{k}0 = {fapu[k] * 1024:.4g}")


class FAPMUSCLE_PT_rig(_Panel, bpy.types.Panel):
    bl_label = "Rig"

    def draw(self, context):
        obj = _face(context)
        rig = obj.fapmuscle
        col = self.layout.column()
        col.operator("fapmuscle.build_rig", icon="ARMATURE_DATA",
                     text="Rebuild Face Rig" if rig.is_rig else "Build Face Rig")
        if not rig.is_rig:
            return
        for name in PIVOT_NAMES:
            labelled(col, rig, name, rig.bl_rna.properties[name].name)
        row = col.row(align=True)
        row.prop(rig, "show_points", toggle=True)
        row.prop(rig, "show_muscles", toggle=True)
        labelled(col, rig, "muscle_group", "FAP group")
        header = col.box().split(factor=MUSCLE_SPLIT)
        header.label(text="Muscle of FAP")
        header.label(text="Gain")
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


class FAPMUSCLE_PT_unsupported(_Panel, bpy.types.Panel):
    """The FAPs the last Build Face Rig found this face cannot show, and why (folded: long)."""
    bl_label = "Unsupported FAPs"
    bl_parent_id = "FAPMUSCLE_PT_rig"
    bl_options = {"DEFAULT_CLOSED"}

    @classmethod
    def poll(cls, context):
        obj = _face(context)
        return obj is not None and obj.fapmuscle.is_rig and obj.fapmuscle.unsupported_faps not in ("", "{}")

    def draw_header(self, context):
        self.layout.label(text=str(len(json.loads(_face(context).fapmuscle.unsupported_faps))))

    def draw(self, context):
        col = self.layout.column()
        for number, why in json.loads(_face(context).fapmuscle.unsupported_faps).items():
            wrapped(col, context, f"{number} {fap_label(FAP_NAMES[int(number)])}: {why}")


class FAPMUSCLE_PT_tune(_Panel, bpy.types.Panel):
    bl_label = "Regions"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        rig = _face(context).fapmuscle
        col = self.layout.column()
        row = col.row(align=True)
        row.operator_menu_enum("fapmuscle.apply_preset", "preset", text="Presets")
        row.operator("fapmuscle.save_preset", text="", icon="ADD")
        row = col.row(align=True)
        row.operator("fapmuscle.fit_shapes", icon="SHAPEKEY_DATA").source = "SHAPE_KEYS"
        row.operator("fapmuscle.fit_shapes", text="", icon="FILEBROWSER").source = "FILES"
        _draw_last_fit(col, context)
        col.template_list("FAPMUSCLE_UL_regions", "", rig, "regions", rig, "active_region", rows=4)
        if 0 <= rig.active_region < len(rig.regions):
            r = rig.regions[rig.active_region]
            for p in REGION_KEYS:
                col.prop(r, p)
            wrapped(col, context, f"Paint vertex group 'FAP {r.name}', then Rebuild Face Rig")


def _draw_last_fit(layout, context):
    """Each target's error before -> after the last Fit to Shapes of this face."""
    rep = ops_calibrate.last_fit(context, _face(context))
    if rep is None:
        return
    box = layout.box().column(align=True)
    box.label(text="Last fit: error before -> after", icon="CHECKMARK")
    for t in rep["targets"]:
        box.label(text=f"{t['name']}: {t['before']:.3f} -> {t['after']:.3f}")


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
        row = box.row()
        row.label(text="Viseme (FAP 1)")
        row.operator("fapmuscle.key_high_level", text="", icon="KEY_HLT").kind = "VISEME"
        for i in (1, 2):
            labelled(box, faps, f"viseme{i}", f"Viseme {i}")
        box.prop(faps, "viseme_blend", slider=True, text=f"Blend (0-{INTENSITY_MAX})")
        box = col.box()
        row = box.row()
        row.label(text="Expression (FAP 2)")
        row.operator("fapmuscle.key_high_level", text="", icon="KEY_HLT").kind = "EXPRESSION"
        for i in (1, 2):
            labelled(box, faps, f"expression{i}", f"Expression {i}")
            box.prop(faps, f"expression_intensity{i}", slider=True,
                     text=f"Intensity (0-{INTENSITY_MAX})")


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
        for op in ("check_mesh", "find_parts", "cut_mouth", "detect_points", "refit_points",
                   "set_point", "import_points", "export_points", "build_rig", "update_preview",
                   "reset_neutral", "save_preset", "fit_shapes", "remove_rig"):
            lay.operator(f"fapmuscle.{op}")
        lay.operator_menu_enum("fapmuscle.apply_preset", "preset")


def _menu(self, context):
    self.layout.menu(FAPMUSCLE_MT_rig.bl_idname)


CLASSES = (FAPMUSCLE_UL_points, FAPMUSCLE_UL_parts, FAPMUSCLE_UL_regions, FAPMUSCLE_UL_muscles,
           FAPMUSCLE_PT_face, FAPMUSCLE_PT_points, FAPMUSCLE_PT_fapu, FAPMUSCLE_PT_rig,
           FAPMUSCLE_PT_unsupported, FAPMUSCLE_PT_tune, FAPMUSCLE_PT_preview) + \
    GROUP_PANELS + (FAPMUSCLE_MT_rig,)


def register_extra():
    bpy.types.VIEW3D_MT_object.append(_menu)


def unregister_extra():
    bpy.types.VIEW3D_MT_object.remove(_menu)
