"""ARKit operators: Bake ARKit Shapes (the 52 shape keys from the muscle rig) and File > Import >
ARKit face capture (.csv), also in the FAP Animation panel (draw_row) and F3."""

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

from ..arkit import capture
from . import arkit_bake, arkit_import, fap_import, ops_bake, ops_common

REGISTER_ORDER = 66  # after fap_import: File > Import lists the .csv entry below the .fap one


class FAPMUSCLE_OT_bake_arkit_shapes(bpy.types.Operator):
    """Make the 52 ARKit blendshapes (eyeBlinkLeft ... tongueOut) as shape keys posed by the
    muscle rig, on the face and its eyeball, teeth and tongue objects"""
    bl_idname = "fapmuscle.bake_arkit_shapes"
    bl_label = "Bake ARKit Shapes"
    bl_options = ops_common.OPTIONS

    @classmethod
    def poll(cls, context):
        why = ops_bake.why_not(context)
        if why:
            cls.poll_message_set(why)
        return why is None

    def execute(self, context):
        obj = ops_common.face_object(context)
        with ops_common.progress(context) as progress:
            status, rep = ops_common.run(self, arkit_bake.bake_shapes, obj, progress)
        if rep is None:
            return status
        self.report({"WARNING"} if rep["still"] else {"INFO"}, arkit_bake.summary(rep))
        return {"FINISHED"}


class FAPMUSCLE_OT_import_arkit_capture(bpy.types.Operator, ImportHelper):
    """Import a Live Link Face / Face Cap recording (.csv): key the 52 ARKit shape weights, and
    the head and eye rotation on the rig's FAPs"""
    bl_idname = "fapmuscle.import_arkit_capture"
    bl_label = "Import ARKit Capture"
    bl_options = ops_common.OPTIONS

    filename_ext = ".csv"
    filter_glob: StringProperty(default="*.csv", options={"HIDDEN"})
    start_frame: IntProperty(name="Start frame", default=1,
                             description="Scene frame of the recording's first row")
    fps_policy: EnumProperty(name="Frame rate", items=fap_import.FPS_ITEMS, default="SET_SCENE")
    timecode_fps: FloatProperty(name="Timecode rate", default=0.0, min=0.0, soft_max=60.0,
                                description="Frames a second the timecodes count (0: the "
                                            "lowest usual rate their frame numbers fit)")
    smoothing: FloatProperty(name="Smoothing", default=0.0, min=0.0, soft_max=5.0,
                             description="Gaussian smoothing, sigma in captured frames "
                                         "(0: none)")
    eye_rotation: BoolProperty(name="Eye rotation to FAPs", default=True,
                               description="Key the eye rotation columns on the eyeball FAPs "
                                           "(the eyeLook* weights are then not keyed)")
    fit_range: BoolProperty(name="Fit scene range", default=True,
                            description="Set the scene's frame range to the imported frames")

    @classmethod
    def poll(cls, context):
        if context.mode != "OBJECT":
            cls.poll_message_set("Switch to Object Mode to import a capture")
            return False
        if not ops_common.poll_face(context):
            cls.poll_message_set("Select the face that has the ARKit shape keys")
            return False
        return True

    def invoke(self, context, event):
        self.start_frame = context.scene.frame_start
        return ImportHelper.invoke(self, context, event)

    def execute(self, context):
        obj = ops_common.face_object(context)

        def go():
            cap = capture.read(self.filepath, self.timecode_fps or None)
            return arkit_import.import_capture(
                obj, cap, context.scene, self.start_frame, self.fps_policy, self.smoothing,
                self.eye_rotation, self.fit_range, source=self.filepath)

        status, summary = ops_common.run(self, go)
        if summary is None:
            return status
        for line in arkit_import.summary_lines(summary):
            self.report({"INFO"}, line)
        return {"FINISHED"}


def draw_row(layout):
    """The FAP Animation panel's ARKit row."""
    row = layout.row(align=True)
    row.operator(FAPMUSCLE_OT_bake_arkit_shapes.bl_idname, text="ARKit Shapes",
                 icon="SHAPEKEY_DATA")
    row.operator(FAPMUSCLE_OT_import_arkit_capture.bl_idname, text="Import .csv", icon="IMPORT")


def _menu(self, context):
    self.layout.operator(FAPMUSCLE_OT_import_arkit_capture.bl_idname,
                         text="ARKit face capture (.csv)")


CLASSES = (FAPMUSCLE_OT_bake_arkit_shapes, FAPMUSCLE_OT_import_arkit_capture)


def register_extra():
    bpy.types.TOPBAR_MT_file_import.append(_menu)


def unregister_extra():
    bpy.types.TOPBAR_MT_file_import.remove(_menu)
