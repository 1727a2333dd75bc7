"""The "FAP Animation" panel in the sidebar tab "FAP Muscle": import a track, bake it (mode,
tolerance, parts, range), the last bake's report, remove the bake, export the FAPs."""

import textwrap

import bpy

from . import bake_source, bake_write, ops_arkit, ops_common
from .panels import CATEGORY

REGISTER_ORDER = 80  # below the rig helper's panels in the tab
CHAR_PIXELS = 7.0  # a character's width in the interface font at UI scale 1
TEXT_MARGIN = 60  # pixels of a box line taken by the panel's margins and an icon
MIN_CHARS = 16
ICON_CHARS = 3  # characters an icon in front of a line takes


class FAPMUSCLE_PT_animation(bpy.types.Panel):
    bl_label = "FAP Animation"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = CATEGORY

    @classmethod
    def poll(cls, context):
        return ops_common.poll_rig(context)

    def draw(self, context):
        obj = ops_common.face_object(context)
        s = context.scene.fapmuscle_bake
        col = self.layout.column()
        row = col.row(align=True)
        row.operator("fapmuscle.import_fap", text="Import .fap", icon="IMPORT")
        row.operator("fapmuscle.export_fap", text="Export .fap", icon="EXPORT")
        ops_arkit.draw_row(col)
        col.prop(obj.fapmuscle, "faps_from_neutral")
        col.separator()
        col.prop(s, "mode", expand=True)
        sub = col.column(align=True)
        sub.active = s.mode != "BASIS"  # basis mode only measures against the tolerance
        sub.prop(s, "tolerance")
        sub.prop(s, "max_shapes")
        row = col.row(align=True)
        row.prop(s, "parts", toggle=True)
        row.prop(s, "use_scene_range", toggle=True)
        row = col.row(align=True)
        row.operator("fapmuscle.bake", icon="REC").mode = "SCENE"
        row.operator("fapmuscle.remove_bake", text="", icon="TRASH")
        rep = bake_write.record(obj)
        if rep and rep.get("keys_stamp") != bake_source.keys_stamp(obj):
            col.label(text="The FAP keys changed since the last bake: bake again", icon="INFO")
        elif rep:
            box = col.box()
            width = line_chars(context)
            _draw_lines(box, f"{rep['mode']}: {rep['frames']} frames, {rep['shape_keys']} shape "
                             f"keys, {rep['keys']} keys, {rep['seconds']:.1f} s", width)
            _draw_lines(box, f"error max {100 * rep['max_error']:.3f}% "
                             f"mean {100 * rep['mean_error']:.4f}% of head", width)
            if rep.get("warning"):
                _draw_warning(box, rep["warning"], rep.get("fix", {}), width)
            for k, why in rep.get("unsupported_faps", {}).items():
                _draw_lines(box, f"FAP {k}: {why}", width, icon="ERROR")
            if obj.fapmuscle.preview:
                box.label(text="Live preview is on: it adds to the bake", icon="ERROR")


def line_chars(context):
    """Characters a line of the sidebar shows whole at its current width and UI scale."""
    scale = context.preferences.system.ui_scale
    return max(MIN_CHARS, int((context.region.width - TEXT_MARGIN) / (CHAR_PIXELS * scale)))


def _draw_lines(layout, text, width, icon="NONE"):
    """`text` wrapped to `width` characters; the icon on the first line, the rest indented."""
    if icon != "NONE":
        width -= ICON_CHARS
    for i, line in enumerate(textwrap.wrap(text, width)):
        layout.label(text=line, icon=icon if i == 0 else ("BLANK1" if icon != "NONE" else icon))


def _draw_warning(layout, text, fix, width):
    """The bake's warning, wrapped to lines the sidebar shows whole, and its fix as a button: an
    exact bake, or one with more shapes."""
    col = layout.column(align=True)
    col.alert = True
    _draw_lines(col, f"WARNING: {text}", width, icon="ERROR")
    if not fix:
        return
    more = fix.get("max_shapes", 0)
    op = layout.operator("fapmuscle.bake", icon="REC",
                         text=f"Bake Exact with {more} Shapes" if more else "Bake Exact")
    op.mode = fix["mode"]
    op.max_shapes = more


CLASSES = (FAPMUSCLE_PT_animation,)
