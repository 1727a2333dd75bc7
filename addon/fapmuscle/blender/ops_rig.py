"""Steps 3 and 5 operators: build the rig, reset to neutral, remove the rig, restore a muscle."""

import bpy
from bpy.props import BoolProperty

from . import ops_common, preview, workflow


class FAPMUSCLE_OT_build_rig(bpy.types.Operator):
    """Build the muscle rig from the feature points: muscles, region vertex groups, jaw pivot and
    eye centres (again after moving points, painting regions or editing the mesh)"""
    bl_idname = "fapmuscle.build_rig"
    bl_label = "Build Face Rig"
    bl_options = ops_common.OPTIONS

    reset_regions: BoolProperty(name="Reset regions", default=False,
                                description="Derive the region vertex groups from the feature "
                                            "points again, dropping painted weights")

    @classmethod
    def poll(cls, context):
        obj = ops_common.face_object(context)
        return obj is not None and context.mode == "OBJECT" and len(obj.fapmuscle.feature_points)

    def execute(self, context):
        obj = ops_common.face_object(context)
        with ops_common.progress(context) as step:
            status, face = ops_common.run(self, workflow.build, obj, None, self.reset_regions,
                                          step)
        if face is not None:
            preview.update(obj)
            unsupported = getattr(face, "unsupported_faps", {}) or {}
            self.report({"INFO"}, f"rig built: {len(face.muscles)} muscle vectors"
                        + (f", {len(unsupported)} FAPs unsupported on this face" if unsupported
                           else ""))
        return status


class FAPMUSCLE_OT_reset_neutral(bpy.types.Operator):
    """Set every FAP to 0 and restore the exact original vertex positions"""
    bl_idname = "fapmuscle.reset_neutral"
    bl_label = "Reset to Neutral"
    bl_options = ops_common.OPTIONS

    @classmethod
    def poll(cls, context):
        return ops_common.poll_rig(context)

    def execute(self, context):
        status, _ = ops_common.run(self, workflow.reset, ops_common.face_object(context))
        return status


class FAPMUSCLE_OT_remove_rig(bpy.types.Operator):
    """Remove the rig: the mesh returns exactly as it was before rigging"""
    bl_idname = "fapmuscle.remove_rig"
    bl_label = "Remove Face Rig"
    bl_options = ops_common.OPTIONS

    @classmethod
    def poll(cls, context):
        obj = ops_common.face_object(context)
        return obj is not None and context.mode == "OBJECT" and \
            (obj.fapmuscle.is_rig or len(obj.fapmuscle.feature_points))

    def invoke(self, context, event):
        return context.window_manager.invoke_confirm(self, event)

    def execute(self, context):
        status, _ = ops_common.run(self, workflow.remove, ops_common.face_object(context))
        return status


class FAPMUSCLE_OT_update_preview(bpy.types.Operator):
    """Evaluate the rig at the current FAP values (rebuilding it if its settings changed)"""
    bl_idname = "fapmuscle.update_preview"
    bl_label = "Update FAP Preview"
    bl_options = ops_common.OPTIONS

    @classmethod
    def poll(cls, context):
        return ops_common.poll_rig(context)

    def execute(self, context):
        status, _ = ops_common.run(self, preview.evaluate, ops_common.face_object(context))
        return status


class FAPMUSCLE_OT_restore_muscle(bpy.types.Operator):
    """Drop your edits of the active muscle: the next build gives it the computed values"""
    bl_idname = "fapmuscle.restore_muscle"
    bl_label = "Restore Muscle"
    bl_options = ops_common.OPTIONS

    @classmethod
    def poll(cls, context):
        obj = ops_common.face_object(context)
        return obj is not None and 0 <= obj.fapmuscle.active_muscle < len(obj.fapmuscle.muscles)

    def execute(self, context):
        obj = ops_common.face_object(context)
        muscle = obj.fapmuscle.muscles[obj.fapmuscle.active_muscle]
        muscle.edited = False
        status, _ = ops_common.run(self, workflow.build, obj)
        if status == {"CANCELLED"}:
            muscle.edited = True  # the build failed: keep the edit
        return status


CLASSES = (FAPMUSCLE_OT_build_rig, FAPMUSCLE_OT_reset_neutral, FAPMUSCLE_OT_remove_rig,
           FAPMUSCLE_OT_update_preview, FAPMUSCLE_OT_restore_muscle)
