"""Speak Text (espeak-ng says a line) and Align Recording (a WAV and its transcript, aligned by
pocketsphinx): the viseme track is keyed on the rig with the speech as a sound strip at the start
frame (speech_keying.py), then they bake like Import .fap. From their dialog they work on a
thread with a progress bar, the UI live, and Esc cancels with nothing keyed; from a script they
run to the end. In the FAP Animation panel and the Object > FAP Muscle menu (so F3 finds them)."""

import bpy
from bpy.props import BoolProperty, EnumProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

from ..speech import job
from . import bake_source, compat, modal_work, ops_bake, ops_common, speech_keying
from .panel_bake import FAPMUSCLE_PT_animation
from .panels import FAPMUSCLE_MT_rig

REGISTER_ORDER = 90  # after the panel and menu it adds to
TICK_SECONDS = 0.1  # how often the dialog's run looks at its thread


def _report(op, summary):
    from . import fap_import

    for line in fap_import.summary_lines(summary):
        op.report({"INFO"}, line)
    if summary["unknown"]:
        named = ", ".join(f"'{s}' as viseme {v}" for s, v in summary["unknown"].items())
        op.report({"WARNING"}, f"phonemes outside the table, shown as the nearest: {named}")
    for start, end in summary["failed"]:
        op.report({"WARNING"}, f"{start:.2f}-{end:.2f} s did not align: the mouth rests there")


def _bake(op, context, obj):
    if op.bake != "NONE":
        with compat.temp_override(context, object=obj, active_object=obj):
            bpy.ops.fapmuscle.bake("INVOKE_DEFAULT", mode=op.bake)


_BAKE_ITEMS = [("NONE", "Don't bake", "Only key the FAP properties (bake later from the panel)")] \
    + ops_bake.MODE_ITEMS


def _poll(cls, context):
    if context.mode != "OBJECT":
        cls.poll_message_set("Switch to Object Mode to speak")
        return False
    if not ops_common.poll_rig(context):
        cls.poll_message_set("Select a face with a FAP Muscle rig")
        return False
    return True


class _Speaking(modal_work.ModalWork):
    """Both operators: `_work(context)` names the preparing function and its arguments."""

    def execute(self, context):
        obj = ops_common.face_object(context)
        fn, args = self._work(context)
        if not self.interactive or bpy.app.background:
            with ops_common.progress(context) as step:
                status, speech = ops_common.run(self, fn, *args, step)
            return self._key(context, obj, speech) if speech else status
        self._obj_name = obj.name
        self._job = job.Job(fn, *args)
        return self.begin_modal(context, TICK_SECONDS)

    def modal(self, context, event):
        if event.type == "ESC":
            self._job.cancel()  # its thread stops at its next step; nothing is keyed
            self.end_modal(context)
            self.report({"WARNING"}, f"{self.bl_label} cancelled: nothing was keyed")
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        if not self._job.done:
            self.show_progress(context, self._job.fraction,
                               f"{self.bl_label}: {self._job.fraction:.0%} (Esc cancels)")
            return {"RUNNING_MODAL"}
        self.end_modal(context)
        status, speech = ops_common.run(self, self._job.result)
        if speech is None:
            return status
        obj = bpy.data.objects.get(self._obj_name)
        if obj is None:
            self.report({"ERROR"}, f"'{self._obj_name}' is gone: nothing was keyed")
            return {"CANCELLED"}
        return self._key(context, obj, speech)

    def _key(self, context, obj, speech):
        status, summary = ops_common.run(self, speech_keying.key_speech, obj, context.scene,
                                         speech, self.start_frame)
        if summary is None:
            return status
        _report(self, summary)
        _bake(self, context, obj)
        return {"FINISHED"}


_INTERACTIVE = {"HIDDEN", "SKIP_SAVE"}


class FAPMUSCLE_OT_speak_text(_Speaking, bpy.types.Operator):
    """Say a line with espeak-ng: key its visemes on the rig, add the speech as a sound strip at
    the start frame, then bake (Esc cancels a long line)"""
    bl_idname = "fapmuscle.speak_text"
    bl_label = "Speak Text"
    bl_options = ops_common.OPTIONS

    text: StringProperty(name="Text", default="Hello, my name is Bob.")
    voice: StringProperty(name="Voice", default="en",
                          description="An espeak-ng voice (espeak-ng --voices lists them)")
    rate: IntProperty(name="Rate", default=175, min=80, max=450,
                      description="Words per minute")
    start_frame: IntProperty(name="Start frame", default=1)
    bake: EnumProperty(name="Then bake", default="AUTO", items=_BAKE_ITEMS)
    interactive: BoolProperty(options=_INTERACTIVE)
    poll = classmethod(_poll)

    def invoke(self, context, event):
        self.start_frame = context.scene.frame_start
        self.interactive = True
        return context.window_manager.invoke_props_dialog(self, width=420)

    def _work(self, context):
        return speech_keying.prepare_say, (self.text, self.voice, self.rate,
                                           bake_source.scene_fps(context.scene))


class FAPMUSCLE_OT_align_recording(_Speaking, bpy.types.Operator, ImportHelper):
    """Align a recorded line (WAV) to its transcript: key its visemes on the rig, add the
    recording as a sound strip at the start frame, then bake (Esc cancels a long line)"""
    bl_idname = "fapmuscle.align_recording"
    bl_label = "Align Recording"
    bl_options = ops_common.OPTIONS

    filter_glob: StringProperty(default="*.wav", options={"HIDDEN"})
    transcript: StringProperty(name="Transcript", description="What the recording says")
    voice: StringProperty(name="Voice", default="en",
                          description="The espeak-ng voice whose phonemes the transcript is "
                                      "aligned as (en, en-us, ...)")
    stops: EnumProperty(name="Stops start", default="release", items=[
        ("release", "At release", "p t k b d g start at their burst, as Speak Text times them"),
        ("closure", "At closure", "p t k b d g start where they close, as recorded speech is "
                                  "labelled: the lips close there")])
    start_frame: IntProperty(name="Start frame", default=1)
    bake: EnumProperty(name="Then bake", default="AUTO", items=_BAKE_ITEMS)
    interactive: BoolProperty(options=_INTERACTIVE)
    poll = classmethod(_poll)

    def invoke(self, context, event):
        self.start_frame = context.scene.frame_start
        self.interactive = True
        return ImportHelper.invoke(self, context, event)

    def _work(self, context):
        return speech_keying.prepare_align, (bpy.path.abspath(self.filepath), self.transcript,
                                             self.voice, self.stops,
                                             bake_source.scene_fps(context.scene))


def _draw_speak(self, context):
    col = self.layout.column()
    col.separator()
    col.label(text="Speak", icon="SPEAKER")
    sub = col.column(align=True)  # one per line: side by side the sidebar cuts the names
    sub.operator(FAPMUSCLE_OT_speak_text.bl_idname, icon="PLAY_SOUND")
    sub.operator(FAPMUSCLE_OT_align_recording.bl_idname, icon="SOUND")


def _menu_item(self, context):
    self.layout.operator(FAPMUSCLE_OT_speak_text.bl_idname)
    self.layout.operator(FAPMUSCLE_OT_align_recording.bl_idname)


CLASSES = (FAPMUSCLE_OT_speak_text, FAPMUSCLE_OT_align_recording)


def register_extra():
    FAPMUSCLE_PT_animation.append(_draw_speak)
    FAPMUSCLE_MT_rig.append(_menu_item)


def unregister_extra():
    FAPMUSCLE_MT_rig.remove(_menu_item)
    FAPMUSCLE_PT_animation.remove(_draw_speak)
