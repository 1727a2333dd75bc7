"""Steps 3 and 5 operators: build the rig, reset to neutral, remove the rig, restore a muscle,
key the viseme or expression pickers. Greyed-out operators say why (poll_message_set)."""

import json

import bpy
from bpy.props import BoolProperty, EnumProperty

from ..core import _core
from . import bake_source, compat, ops_common, preview, workflow

FAP_NAMES = {f["number"]: f["name"] for f in _core.fap_table()}
NO_FACE = "Select a face mesh"
NO_RIG = "Build the face rig first (Rig panel)"
OBJECT_MODE = "Switch to Object Mode"


def selected_face(context):
    """The active object when it is a selected mesh: a rig step never acts on an object the
    user did not select."""
    obj = ops_common.face_object(context)
    return obj if obj is not None and obj.select_get() else None


def refuse(cls, why):
    cls.poll_message_set(why)
    return False


def object_mode_face(cls, context):
    """The face object when in Object Mode, else None after saying why (poll_message_set)."""
    obj = ops_common.face_object(context)
    if obj is None:
        return refuse(cls, NO_FACE) or None
    if context.mode != "OBJECT":
        return refuse(cls, OBJECT_MODE) or None
    return obj


def unsupported_reasons(face_rig):
    """{FAP number: why the rig cannot show it}, without the core's 'FAP n (name): ' prefix."""
    table = dict(getattr(face_rig, "unsupported_faps", {}) or {})
    out = {}
    for k, why in sorted((int(k), str(v)) for k, v in table.items()):
        prefix = f"FAP {k} ({FAP_NAMES[k]}): "
        out[k] = why[len(prefix):] if why.startswith(prefix) else why
    return out


def unsupported_lines(face_rig):
    """'FAP 23 yaw_l_eyeball: reason' for each FAP the rig cannot show, by number."""
    return {k: f"FAP {k} {FAP_NAMES[k]}: {why}" for k, why in unsupported_reasons(face_rig).items()}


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
        obj = selected_face(context)
        if obj is None:
            return refuse(cls, NO_FACE)
        if context.mode != "OBJECT":
            return refuse(cls, OBJECT_MODE)
        if not len(obj.fapmuscle.feature_points):
            return refuse(cls, "Detect or import the feature points first (Feature Points panel)")
        return True

    def execute(self, context):
        obj = selected_face(context)
        with ops_common.progress(context) as step:
            status, face = ops_common.run(self, workflow.build, obj, None, self.reset_regions,
                                          step)
        if face is not None:
            preview.update(obj)
            lines = unsupported_lines(face)
            obj.fapmuscle.unsupported_faps = json.dumps(
                {str(k): why for k, why in unsupported_reasons(face).items()})
            self.report({"INFO"}, f"Face rig built: {len(face.muscles)} muscle vectors"
                        + (f"; {len(lines)} FAPs this face cannot show:" if lines else ""))
            for line in lines.values():
                self.report({"INFO"}, line)
            low = workflow.low_confidence(obj)
            if low:
                self.report({"WARNING"}, f"feature points {', '.join(low)} are doubtful (low "
                            "confidence): check them in Feature Points, drag the wrong ones, "
                            "then Re-fit")
        return status


class FAPMUSCLE_OT_reset_neutral(bpy.types.Operator):
    """Set every FAP to 0 and restore the exact original vertex positions"""
    bl_idname = "fapmuscle.reset_neutral"
    bl_label = "Reset to Neutral"
    bl_options = ops_common.OPTIONS

    @classmethod
    def poll(cls, context):
        return _poll_rig(cls, context)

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
        obj = object_mode_face(cls, context)
        if obj is None:
            return False
        if not (obj.fapmuscle.is_rig or len(obj.fapmuscle.feature_points)):
            return refuse(cls, f"'{obj.name}' has no face rig to remove")
        return True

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
        return _poll_rig(cls, context)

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
        if obj is None or not obj.fapmuscle.is_rig:
            return refuse(cls, NO_RIG if obj is not None else NO_FACE)
        if not 0 <= obj.fapmuscle.active_muscle < len(obj.fapmuscle.muscles):
            return refuse(cls, "Pick a muscle in the Rig panel's list")
        return True

    def execute(self, context):
        obj = ops_common.face_object(context)
        muscle = obj.fapmuscle.muscles[obj.fapmuscle.active_muscle]
        muscle.edited = False
        status, _ = ops_common.run(self, workflow.build, obj)
        if status == {"CANCELLED"}:
            muscle.edited = True  # the build failed: keep the edit
        return status


def _poll_rig(cls, context):
    obj = ops_common.face_object(context)
    if obj is None:
        return refuse(cls, NO_FACE)
    return True if obj.fapmuscle.is_rig else refuse(cls, NO_RIG)


HIGH_LEVEL_FIELDS = {"VISEME": bake_source.VISEME_FIELDS,
                     "EXPRESSION": bake_source.EXPRESSION_FIELDS}


class FAPMUSCLE_OT_key_high_level(bpy.types.Operator):
    """Key the viseme (FAP 1) or expression (FAP 2) pickers at the current frame"""
    bl_idname = "fapmuscle.key_high_level"
    bl_label = "Key Viseme or Expression"
    bl_options = ops_common.OPTIONS

    kind: EnumProperty(name="Kind", items=[("VISEME", "Viseme", "FAP 1: both visemes and the "
                                            "blend"), ("EXPRESSION", "Expression", "FAP 2: both "
                                            "expressions and their intensities")])

    @classmethod
    def poll(cls, context):
        return _poll_rig(cls, context)

    def execute(self, context):
        obj = ops_common.face_object(context)
        frame = context.scene.frame_current
        for field in HIGH_LEVEL_FIELDS[self.kind]:
            path = bake_source.PREFIX + field
            obj.keyframe_insert(path, frame=frame, group="FAP high-level")
            if field in bake_source.SELECT_FIELDS:  # a picked number holds until the next key
                fc = compat.action_fcurves(obj.animation_data.action, obj).find(path)
                for kp in fc.keyframe_points:
                    kp.interpolation = "CONSTANT"
        self.report({"INFO"}, f"{self.kind.lower()} keyed at frame {frame}")
        return {"FINISHED"}


CLASSES = (FAPMUSCLE_OT_build_rig, FAPMUSCLE_OT_reset_neutral, FAPMUSCLE_OT_remove_rig,
           FAPMUSCLE_OT_update_preview, FAPMUSCLE_OT_restore_muscle, FAPMUSCLE_OT_key_high_level)
