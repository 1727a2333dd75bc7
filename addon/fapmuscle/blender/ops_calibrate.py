"""Fit to Shapes: the region constants (and each target's FAP values) fitted to target shapes,
shape keys of the rigged mesh or OBJ files with its vertex order. Modal with a progress bar, Esc
cancels (nothing changes); at the end the constants go into the region settings (one undo step)
and into a user preset, and the panel shows each target's error before and after."""

import json
from pathlib import Path

import bpy
from bpy.props import BoolProperty, CollectionProperty, EnumProperty, StringProperty

from ..calibration import Calibration
from ..errors import FapmuscleError
from . import calibrate_run, modal_work, ops_common, presets, rig_store

REGISTER_ORDER = 60
SOURCES = [("SHAPE_KEYS", "Shape keys", "Shape keys of the rigged mesh"),
           ("FILES", "OBJ files", "OBJ files with the rigged mesh's vertices in the same order")]


class FAPMUSCLE_PG_fit_target(bpy.types.PropertyGroup):
    name: StringProperty(name="Shape key")
    use: BoolProperty(name="Use", default=True, description="Fit to this shape key")


def why_not(context):
    """Why Fit to Shapes is greyed out (shown in F3 and on the button), or None."""
    obj = ops_common.face_object(context)
    if obj is None:
        return "Select a face mesh"
    if not rig_store.is_rigged(obj):
        return f"'{obj.name}' has no face rig: build one in the Rig panel first"
    if context.mode != "OBJECT":
        return "Switch to Object Mode to fit"
    return None


def last_fit(context, obj):
    """The report of the last fit of `obj` in this session, or None."""
    text = context.window_manager.fapmuscle_fit_report
    rep = json.loads(text) if text else None
    return rep if rep and rep.get("object") == obj.name else None


class FAPMUSCLE_OT_fit_shapes(modal_work.ModalWork, bpy.types.Operator):
    """Fit the region constants (and each target's FAP values) to target shapes: shape keys of
    this mesh, or OBJ files with its vertex order. Esc cancels"""
    bl_idname = "fapmuscle.fit_shapes"
    bl_label = "Fit to Shapes"
    bl_options = ops_common.OPTIONS
    UNCHANGED = "the region settings are as they were"  # what Esc or a failure leaves

    source: EnumProperty(name="Targets", items=SOURCES, default="SHAPE_KEYS")
    shape_keys: CollectionProperty(type=FAPMUSCLE_PG_fit_target)
    files: CollectionProperty(type=bpy.types.OperatorFileListElement,
                              options={"HIDDEN", "SKIP_SAVE"})
    directory: StringProperty(subtype="DIR_PATH", options={"HIDDEN", "SKIP_SAVE"})
    filter_glob: StringProperty(default="*.obj", options={"HIDDEN"})
    preset: StringProperty(name="Save as preset", default="fitted",
                           description="The fitted constants are saved as this user preset")
    regions: StringProperty(name="Regions", default="",
                            description="Fit only these regions, comma separated (empty: all)")
    allow_trade: BoolProperty(name="Allow Trade-offs", default=False,
                              description="Let the constants make some targets worse to fit the "
                                          "rest better (off: only as far as no target gets "
                                          "worse)")

    @classmethod
    def poll(cls, context):
        why = why_not(context)
        if why:
            cls.poll_message_set(why)
        return why is None

    def invoke(self, context, event):
        obj = ops_common.face_object(context)
        if self.source == "FILES":
            context.window_manager.fileselect_add(self)
            return {"RUNNING_MODAL"}
        names = calibrate_run.candidate_keys(obj)
        if not names:
            self.report({"ERROR"}, f"'{obj.name}' has no shape keys to fit to: add or import "
                                   "some, or pick OBJ files")
            return {"CANCELLED"}
        self.shape_keys.clear()
        for n in names:
            self.shape_keys.add().name = n
        return context.window_manager.invoke_props_dialog(self)

    def draw(self, context):
        col = self.layout.column()
        if self.source == "SHAPE_KEYS":
            col.label(text="Targets:")
            for item in self.shape_keys:
                col.prop(item, "use", text=item.name)
        col.prop(self, "regions")
        col.prop(self, "allow_trade")
        col.prop(self, "preset")

    # ------------------------------------------------------------ the fit
    def _targets(self, obj):
        if self.source == "FILES":
            paths = [str(Path(self.directory) / f.name) for f in self.files if f.name]
            if not paths:
                raise FapmuscleError("pick one or more OBJ files with the mesh's vertex order")
            return lambda model: calibrate_run.obj_file_targets(obj, model, paths)
        names = [t.name for t in self.shape_keys if t.use]
        if not names:
            raise FapmuscleError("pick one or more target shape keys")
        return lambda model: calibrate_run.shape_key_targets(obj, model, names)

    def _start(self, context):
        self._obj = ops_common.face_object(context)
        if not self.preset.strip() or self.preset.strip() in presets.BUILT_IN_NAMES:
            raise FapmuscleError(f"preset name {self.preset!r}: use a plain name that is not "
                                 "built in")
        model = calibrate_run.model_of(self._obj)
        self._job = Calibration(model, self._targets(self._obj)(model),
                                regions=calibrate_run.region_names(self.regions),
                                guard=not self.allow_trade)
        self._steps = self._job.run()

    def _finish(self, context):
        obj, rep = self._obj, self._job.result
        calibrate_run.apply(obj, rep["regions"])
        rig_store.reset_preview(obj)
        path = presets.save_preset(obj, self.preset)
        context.window_manager.fapmuscle_fit_report = json.dumps({"object": obj.name, **rep})
        self.report({"INFO"}, "; ".join(calibrate_run.summary_lines(rep)) +
                    f"; saved as preset '{self.preset.strip()}' ({path})")
        return {"FINISHED"}

    def execute(self, context):
        status, _ = ops_common.run(self, self._start, context)
        if "FINISHED" not in status:
            return status
        if bpy.app.background:
            def go():
                for _ in self._steps:
                    pass
                return self._finish(context)
            status, out = ops_common.run(self, go)
            return out if out is not None else status
        return self.begin_modal(context)


    def _show_progress(self, context, item):
        frac, what = item
        self.show_progress(context, frac, f"Fit to Shapes: {100 * frac:.0f}%, {what} (Esc cancels)")

    def modal(self, context, event):
        return self.step_modal(context, event, self._steps, self._show_progress, self._finish,
                               "fit")


CLASSES = (FAPMUSCLE_PG_fit_target, FAPMUSCLE_OT_fit_shapes)


def register_extra():
    bpy.types.WindowManager.fapmuscle_fit_report = StringProperty(
        name="Last fit", description="The last Fit to Shapes report (JSON)",
        options={"SKIP_SAVE"})


def unregister_extra():
    del bpy.types.WindowManager.fapmuscle_fit_report
