"""Step 2 operators: detect feature points, place one by hand (drag on the surface, or the
selected vertex), import and export them as Xface .fdp XML or JSON."""

import bpy
import numpy as np
from bpy.props import IntProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper

from . import fp_files, ops_common, rig_store, workflow
from .ops_rig import NO_FACE, OBJECT_MODE, object_mode_face, refuse

NO_POINTS = "Detect or import the feature points first"


def _poll_points(cls, context):
    obj = ops_common.face_object(context)
    if obj is None:
        return refuse(cls, NO_FACE)
    return True if len(obj.fapmuscle.feature_points) else refuse(cls, NO_POINTS)


class FAPMUSCLE_OT_detect_points(bpy.types.Operator):
    """Place the MPEG-4 feature points on the face mesh automatically, each with a confidence"""
    bl_idname = "fapmuscle.detect_points"
    bl_label = "Detect Feature Points"
    bl_options = ops_common.OPTIONS

    @classmethod
    def poll(cls, context):
        if not ops_common.poll_face(context):
            return refuse(cls, NO_FACE)
        return context.mode == "OBJECT" or refuse(cls, OBJECT_MODE)

    def execute(self, context):
        obj = ops_common.face_object(context)
        with ops_common.progress(context) as step:
            status, res = ops_common.run(self, workflow.detect, obj, obj.fapmuscle.forward, step)
        if res is not None:
            for w in res.get("warnings", []):
                self.report({"WARNING"}, str(w))
            _report_placed(self, obj, res)
        return status


def _report_placed(op, obj, res):
    low = workflow.low_confidence(obj)
    op.report({"WARNING"} if low else {"INFO"}, f"{len(res['points'])} feature points placed"
              + (f"; check {', '.join(low)} (low confidence: drag the wrong ones, then "
                 "Re-fit)" if low else ""))


class FAPMUSCLE_OT_refit_points(bpy.types.Operator):
    """Fit the feature points again: the points you dragged or snapped stay, all the others move
    to match them"""
    bl_idname = "fapmuscle.refit_points"
    bl_label = "Re-fit Feature Points"
    bl_options = ops_common.OPTIONS

    @classmethod
    def poll(cls, context):
        obj = object_mode_face(cls, context)
        if obj is None:
            return False
        if not workflow.placed_points(obj):
            return refuse(cls, "Drag or snap the wrong feature points first (Drag, To Selected)")
        return True

    def execute(self, context):
        obj = ops_common.face_object(context)
        with ops_common.progress(context) as step:
            status, res = ops_common.run(self, workflow.refit, obj, step)
        if res is not None:
            _report_placed(self, obj, res)
        return status


class FAPMUSCLE_OT_set_point(bpy.types.Operator):
    """Put a feature point on a vertex (in Edit Mode: on the active selected vertex)"""
    bl_idname = "fapmuscle.set_point"
    bl_label = "Set Feature Point"
    bl_options = ops_common.OPTIONS

    fdp: StringProperty(name="FDP", description="Feature point id, e.g. 8.3")
    vertex: IntProperty(name="Vertex", default=-1, min=-1,
                        description="Vertex index (-1: the selected vertex in Edit Mode)")

    @classmethod
    def poll(cls, context):
        return ops_common.poll_face(context) or refuse(cls, NO_FACE)

    def execute(self, context):
        obj = ops_common.face_object(context)
        fdp = self.fdp or _active_fdp(obj)
        if not fdp:
            self.report({"ERROR"}, "no feature point named: give fdp or pick one in the list")
            return {"CANCELLED"}
        vertex = self.vertex
        if vertex < 0:
            vertex = _selected_vertex(obj)
            if vertex is None:
                self.report({"ERROR"}, "select one vertex in Edit Mode, or give a vertex index")
                return {"CANCELLED"}
        status, _ = ops_common.run(self, workflow.set_point, obj, fdp, vertex)
        return status


def _active_fdp(obj):
    fps = obj.fapmuscle.feature_points
    i = obj.fapmuscle.active_point
    return fps[i].fdp if 0 <= i < len(fps) else ""


def _selected_vertex(obj):
    if obj.mode == "EDIT":
        import bmesh

        bm = bmesh.from_edit_mesh(obj.data)
        active = bm.select_history.active
        if isinstance(active, bmesh.types.BMVert):
            return active.index
        sel = [v.index for v in bm.verts if v.select]
        return sel[0] if len(sel) == 1 else None
    sel = np.zeros(len(obj.data.vertices), dtype=bool)
    obj.data.vertices.foreach_get("select", sel)
    idx = np.nonzero(sel)[0]
    return int(idx[0]) if len(idx) == 1 else None


class FAPMUSCLE_OT_move_point(bpy.types.Operator):
    """Drag feature points over the face: press on a marker, drag, release; the point snaps to
    the surface's vertices. Esc or right-click ends (right-click during a drag puts it back)"""
    bl_idname = "fapmuscle.move_point"
    bl_label = "Drag Feature Points"
    bl_options = ops_common.OPTIONS

    @classmethod
    def poll(cls, context):
        if not _poll_points(cls, context):
            return False
        in_view = context.area is not None and context.area.type == "VIEW_3D"
        return in_view or refuse(cls, "Start it from the 3D View")

    def invoke(self, context, event):
        # started from the sidebar button or from the viewport: work in the viewport's region
        self._region = next(r for r in context.area.regions if r.type == "WINDOW")
        self._rv3d = context.area.spaces.active.region_3d
        self._fdp = None
        context.window_manager.modal_handler_add(self)
        context.area.header_text_set("Drag a feature point onto the face; Esc when done")
        if self._inside(event):  # from the viewport (F3, a key): grab the marker under the mouse
            self._pick(context, event)
        return {"RUNNING_MODAL"}

    def _xy(self, event):
        return event.mouse_x - self._region.x, event.mouse_y - self._region.y

    def _inside(self, event):
        x, y = self._xy(event)
        return 0 <= x < self._region.width and 0 <= y < self._region.height

    def _pick(self, context, event):
        """Start dragging the marker within 30 pixels of the mouse, if any."""
        from bpy_extras.view3d_utils import location_3d_to_region_2d

        obj = ops_common.face_object(context)
        mouse = np.array(self._xy(event), dtype=float)
        best, best_d = None, 30.0
        for fdp, co in rig_store.feature_points_world(obj).items():
            p = location_3d_to_region_2d(self._region, self._rv3d, co)
            if p is not None and np.hypot(*(np.array(p) - mouse)) < best_d:
                best, best_d = fdp, float(np.hypot(*(np.array(p) - mouse)))
        if best is None:
            return False
        fp = obj.fapmuscle.feature_points[best]
        self._fdp, self._saved = best, (fp.vertex, tuple(fp.co), fp.confidence, fp.object)
        obj.fapmuscle.active_point = list(obj.fapmuscle.feature_points.keys()).index(best)
        return True

    def _finish(self, context):
        context.area.header_text_set(None)
        context.area.tag_redraw()

    def modal(self, context, event):
        obj = ops_common.face_object(context)
        if obj is None:
            self._finish(context)
            return {"CANCELLED"}
        if event.type == "MOUSEMOVE" and self._fdp is not None:
            v = _vertex_under_mouse(self._region, self._rv3d, obj, self._xy(event))
            if v is not None:
                workflow.set_point(obj, self._fdp, v)
                context.area.tag_redraw()
            return {"RUNNING_MODAL"}
        if event.type == "LEFTMOUSE" and event.value == "PRESS" and self._inside(event):
            self._pick(context, event)
            return {"RUNNING_MODAL"}
        if event.type == "LEFTMOUSE" and event.value == "RELEASE" and self._fdp is not None:
            self._fdp = None  # dropped: press on another marker to go on
            return {"RUNNING_MODAL"}
        if event.type == "RIGHTMOUSE" and self._fdp is not None:
            fp = obj.fapmuscle.feature_points[self._fdp]
            fp.vertex, fp.co, fp.confidence, fp.object = self._saved
            self._fdp = None
            context.area.tag_redraw()
            return {"RUNNING_MODAL"}
        if event.type in {"ESC", "RIGHTMOUSE", "RET"} and event.value == "PRESS":
            self._finish(context)
            return {"FINISHED"}
        return {"PASS_THROUGH"} if event.type in {"MIDDLEMOUSE", "WHEELUPMOUSE",
                                                  "WHEELDOWNMOUSE"} else {"RUNNING_MODAL"}


def _vertex_under_mouse(region, rv3d, obj, xy):
    """The vertex of the face under the region position `xy` nearest the hit point, or None."""
    from bpy_extras.view3d_utils import region_2d_to_origin_3d, region_2d_to_vector_3d

    origin = region_2d_to_origin_3d(region, rv3d, xy)
    direction = region_2d_to_vector_3d(region, rv3d, xy)
    inv = obj.matrix_world.inverted()
    o_local = inv @ origin
    d_local = (inv.to_3x3() @ direction).normalized()
    hit, loc, _, face = obj.ray_cast(o_local, d_local)
    if not hit or face < 0:
        return None
    verts = list(obj.data.polygons[face].vertices)
    co = rig_store.neutral_positions(obj)[verts]
    return verts[int(np.argmin(np.linalg.norm(co - np.array(loc), axis=1)))]


class FAPMUSCLE_OT_import_points(bpy.types.Operator, ImportHelper):
    """Read feature points from an Xface .fdp XML file or a feature-point JSON file"""
    bl_idname = "fapmuscle.import_points"
    bl_label = "Import Feature Points"
    bl_options = ops_common.OPTIONS

    filter_glob: StringProperty(default="*.fdp;*.json", options={"HIDDEN"})

    @classmethod
    def poll(cls, context):
        return ops_common.poll_face(context) or refuse(cls, NO_FACE)

    def execute(self, context):
        obj = ops_common.face_object(context)
        status, n = ops_common.run(self, fp_files.import_points, obj, self.filepath)
        if n is not None:
            self.report({"INFO"}, f"{n} feature points read from {self.filepath}")
        return status


class FAPMUSCLE_OT_export_points(bpy.types.Operator, ExportHelper):
    """Write the feature points as Xface .fdp XML or JSON (by the file's extension)"""
    bl_idname = "fapmuscle.export_points"
    bl_label = "Export Feature Points"
    bl_options = ops_common.OPTIONS

    filename_ext = ".json"
    filter_glob: StringProperty(default="*.fdp;*.json", options={"HIDDEN"})
    check_extension = None  # keep .fdp when the user types it

    @classmethod
    def poll(cls, context):
        return _poll_points(cls, context)

    def execute(self, context):
        obj = ops_common.face_object(context)
        status, n = ops_common.run(self, fp_files.export_points, obj, self.filepath)
        if n is not None:
            self.report({"INFO"}, f"{n} feature points written to {self.filepath}")
        return status


CLASSES = (FAPMUSCLE_OT_detect_points, FAPMUSCLE_OT_refit_points, FAPMUSCLE_OT_set_point,
           FAPMUSCLE_OT_move_point, FAPMUSCLE_OT_import_points, FAPMUSCLE_OT_export_points)
