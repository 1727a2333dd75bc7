"""Step 1 operators: check the face mesh, find its parts, cut a joined mouth open."""

import json
from collections import Counter

import bpy

from . import mesh_check, mouth_cut, ops_common, workflow


def _poll_face(cls, context):
    if ops_common.poll_face(context):
        return True
    cls.poll_message_set("Select the face mesh")
    return False


class FAPMUSCLE_OT_check_mesh(bpy.types.Operator):
    """Check the face mesh and say what is wrong, with a fix where one is simple"""
    bl_idname = "fapmuscle.check_mesh"
    bl_label = "Check Face Mesh"
    bl_options = ops_common.OPTIONS

    @classmethod
    def poll(cls, context):
        return _poll_face(cls, context)

    def execute(self, context):
        obj = ops_common.face_object(context)
        status, res = ops_common.run(self, mesh_check.check, obj, obj.fapmuscle.forward)
        if res is None:
            return status
        findings, frame = res
        obj.fapmuscle.report = json.dumps(findings)
        problems = [f for f in findings if f["severity"] != "info"]
        for f in findings:
            self.report({"INFO"} if f["severity"] == "info" else {"WARNING"},
                        f["message"] + (f" - fix: {f['fix']}" if f["fix"] else ""))
        if not problems:
            self.report({"INFO"}, f"'{obj.name}' looks fine for rigging")
        return status


class FAPMUSCLE_OT_find_parts(bpy.types.Operator):
    """Tell by their shape and place which loose parts and objects near the head are the skin,
    eyeballs, teeth, gums, tongue, lashes and eye shells (replaces the parts listed)"""
    bl_idname = "fapmuscle.find_parts"
    bl_label = "Find Face Parts"
    bl_options = ops_common.OPTIONS

    @classmethod
    def poll(cls, context):
        return _poll_face(cls, context)

    def execute(self, context):
        obj = ops_common.face_object(context)
        status, found = ops_common.run(self, workflow.find_and_set_parts, obj,
                                       list(context.scene.objects))
        if found is not None:
            counts = Counter(p["label"].lower() for p in found)
            self.report({"INFO"}, f"'{obj.name}': {len(found)} parts: " +
                        ", ".join(f"{n} {label}" for label, n in counts.most_common()))
        return status


class FAPMUSCLE_OT_cut_mouth(bpy.types.Operator):
    """Open joined lips along the detected lip line (an ordinary mesh edit: undo brings it back)"""
    bl_idname = "fapmuscle.cut_mouth"
    bl_label = "Cut Mouth Open"
    bl_options = ops_common.OPTIONS

    @classmethod
    def poll(cls, context):
        obj = ops_common.face_object(context)
        return obj is not None and context.mode == "OBJECT" and not obj.fapmuscle.is_rig

    def execute(self, context):
        obj = ops_common.face_object(context)
        status, n = ops_common.run(self, mouth_cut.cut, obj, obj.fapmuscle.forward)
        if n is not None:
            self.report({"INFO"}, f"the mouth of '{obj.name}' is open: {n} edges split")
        return status


CLASSES = (FAPMUSCLE_OT_check_mesh, FAPMUSCLE_OT_find_parts, FAPMUSCLE_OT_cut_mouth)
