"""The bake operators: bake the rig's keyed FAP values to shape keys (modal, with a progress bar;
Esc cancels and leaves the scene as it was), and remove a bake. Settings live on the scene
(scene.fapmuscle_bake) so the panel and File > Import share them."""

import time

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty

from . import bake_run, bake_write, modal_work, ops_common, rig_store

REGISTER_ORDER = 60
MODE_ITEMS = [
    ("AUTO", "Auto", "FAP basis when its linear mix stays within the tolerance of the exact "
                     "solve at every frame, else exact: playback matches the preview"),
    ("BASIS", "FAP basis", "One shape key per FAP (and viseme/expression) used, keyed with the "
                           "FAP values: light, editable, mixable; reports how far the linear mix "
                           "departs from the exact solve"),
    ("EXACT", "Exact", "The per-frame solved shapes as a small SVD shape-key basis with keyed "
                       "coefficients, every vertex within the tolerance of the solve"),
]


class FAPMUSCLE_PG_bake_settings(bpy.types.PropertyGroup):
    mode: EnumProperty(name="Mode", items=MODE_ITEMS, default="AUTO")
    tolerance: FloatProperty(
        name="Tolerance", default=bake_run.DEFAULTS["tolerance"], min=1e-7, max=0.1, precision=6, step=0.001,
        description="Largest vertex error allowed against the exact solve, as a fraction of the "
                    "head's bounding-box diagonal (exact and auto modes, and parts; basis mode "
                    "warns past it)")
    max_shapes: IntProperty(name="Max shapes", default=bake_run.DEFAULTS["max_shapes"], min=1,
                            max=bake_run.MAX_SHAPES_LIMIT,
                            description="Exact and auto modes, and parts: at most this many "
                                        "shape keys for the solved frames")
    parts: BoolProperty(name="Parts", default=True,
                        description="Bake the eyeballs, teeth and tongue too (their own keys)")
    use_scene_range: BoolProperty(
        name="Scene range", default=False,
        description="Bake the scene's frame range instead of the range keyed on the FAPs")


def settings_of(scene):
    s = scene.fapmuscle_bake
    kw = dict(mode=s.mode, tolerance=s.tolerance, max_shapes=s.max_shapes, parts=s.parts)
    if s.use_scene_range:
        kw.update(frame_start=scene.frame_start, frame_end=scene.frame_end)
    return kw


def why_not(context):
    """Why the bake operators are greyed out (shown in F3 and on the button), or None."""
    obj = ops_common.face_object(context)
    if obj is None:
        return "Select a face mesh"
    if not rig_store.is_rigged(obj):
        return f"'{obj.name}' has no face rig: build one in the Rig panel first"
    if context.mode != "OBJECT":
        return "Switch to Object Mode to bake"
    return None


def _poll(cls, context):
    why = why_not(context)
    if why:
        cls.poll_message_set(why)
    return why is None


def status_text(done, total, seconds_left):
    """The status bar's line while a bake runs."""
    return bake_run.progress_text(done, total, seconds_left) + " (Esc cancels)"


class FAPMUSCLE_OT_bake(modal_work.ModalWork, bpy.types.Operator):
    """Bake the keyed FAP values of the rig to shape keys and F-curves (Esc cancels)"""
    bl_idname = "fapmuscle.bake"
    bl_label = "Bake FAP Animation"
    bl_options = ops_common.OPTIONS
    UNCHANGED = "the scene is as it was"  # what Esc or a failure leaves

    mode: EnumProperty(name="Mode", items=MODE_ITEMS + [("SCENE", "Scene setting", "")],
                       default="SCENE")
    max_shapes: IntProperty(name="Max shapes", default=0, min=0, max=bake_run.MAX_SHAPES_LIMIT,
                            description="0: the scene's setting; otherwise the scene's Max "
                                        "shapes becomes this (the fix a warning offers)")

    poll = classmethod(_poll)

    def _start(self, context):
        self._obj = ops_common.face_object(context)
        if self.max_shapes:
            context.scene.fapmuscle_bake.max_shapes = self.max_shapes
        kw = settings_of(context.scene)
        if self.mode != "SCENE":
            kw["mode"] = self.mode
        self._t0 = time.perf_counter()
        self._bake = bake_run.Bake(self._obj, context.scene, **kw)

    def _finish(self, context):
        rep = bake_run.finish(self._obj, self._bake.result, self._t0)
        warn = rep["folded_frames"] or rep["saturated_frames"] or rep["warning"]
        self.report({"WARNING"} if warn else {"INFO"}, bake_run.summary(rep))
        return {"FINISHED"}

    def execute(self, context):
        def go():
            self._start(context)
            self._bake.run_all()
            return self._finish(context)
        status, out = ops_common.run(self, go)
        return out if out is not None else status

    def invoke(self, context, event):
        if bpy.app.background:
            return self.execute(context)
        status, _ = ops_common.run(self, self._start, context)
        if "FINISHED" not in status:
            return status
        self._steps = self._bake.run()
        return self.begin_modal(context)


    def _show_progress(self, context, frac):
        self.show_progress(context, frac, status_text(*self._bake.progress()))

    def modal(self, context, event):
        return self.step_modal(context, event, self._steps, self._show_progress, self._finish,
                               "bake")


class FAPMUSCLE_OT_remove_bake(bpy.types.Operator):
    """Remove the baked shape keys and their F-curves (the FAP curves stay, to bake again)"""
    bl_idname = "fapmuscle.remove_bake"
    bl_label = "Remove Bake"
    bl_options = ops_common.OPTIONS

    poll = classmethod(_poll)

    def execute(self, context):
        obj = ops_common.face_object(context)
        n = bake_write.remove(obj)
        self.report({"INFO"}, f"removed {n} baked shape keys")
        return {"FINISHED"}


CLASSES = (FAPMUSCLE_PG_bake_settings, FAPMUSCLE_OT_bake, FAPMUSCLE_OT_remove_bake)


def register_extra():
    bpy.types.Scene.fapmuscle_bake = PointerProperty(type=FAPMUSCLE_PG_bake_settings)


def unregister_extra():
    del bpy.types.Scene.fapmuscle_bake
