"""Speak Text (espeak-ng says a line) and Align Recording (a WAV and its transcript, aligned by
pocketsphinx): the viseme track is keyed on the rig at the scene's rate, and the speech becomes a
packed sound strip at the start frame (saved in the .blend; playback syncs to the audio). Then
they bake like Import .fap. In the FAP Animation panel and the Object > FAP Muscle menu (so F3
finds them)."""

import os

import bpy
from bpy.props import EnumProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

from . import bake_source, compat, fap_import, ops_bake, ops_common
from .panel_bake import FAPMUSCLE_PT_animation
from .panels import FAPMUSCLE_MT_rig

REGISTER_ORDER = 90  # after the panel and menu it adds to
STRIP_NAME = "FAP speech"
SOUND_CHANNEL = 1


def _replace_sound_strip(scene, wav_path, start_frame):
    """One speech strip per scene: the previous one goes, the new sound is packed."""
    editor = scene.sequence_editor or scene.sequence_editor_create()
    old = editor.sequences.get(STRIP_NAME)
    if old is not None:
        sound = old.sound
        editor.sequences.remove(old)
        if sound is not None and sound.users == 0:
            bpy.data.sounds.remove(sound)
    strip = editor.sequences.new_sound(STRIP_NAME, wav_path, SOUND_CHANNEL, start_frame)
    strip.sound.pack()
    scene.sync_mode = "AUDIO_SYNC"  # playback drops frames rather than drift from the sound
    return strip


def _key_speech(obj, scene, track, wav_path, segments, duration, start_frame):
    """Key the track, add the sound: the import summary plus the speech's phoneme count,
    unknown phonemes and duration."""
    summary = fap_import.import_track(obj, track, scene, start_frame, "RESAMPLE",
                                      source="speech")
    strip = _replace_sound_strip(scene, wav_path, start_frame)
    summary.update(phonemes=len(segments.items), unknown=segments.unknown, duration=duration,
                   strip=strip.name, segments=segments)
    return summary


def speak_onto(obj, scene, text, voice="en", rate=None, start_frame=1, progress=None,
               wav_path=None):
    """Say `text`, key its track on obj from start_frame and add the speech's sound; the WAV is
    kept at `wav_path` when given (the demo muxes it into its video)."""
    from ..core import _core
    from ..speech import espeak, say, wav

    step = progress or (lambda f: None)
    spoken = say.speak(text, voice, rate or espeak.RATE_DEFAULT)
    step(0.4)
    track = say.track(_core, spoken, bake_source.scene_fps(scene), name="speech")
    keep = wav_path is not None
    if not keep:
        wav_path = os.path.join(bpy.app.tempdir or "/tmp", f"fapmuscle_speech_{obj.name}.wav")
    wav.write(wav_path, spoken.utterance.samples, spoken.utterance.rate)
    step(0.6)
    summary = _key_speech(obj, scene, track, wav_path, spoken.segments, spoken.duration,
                          start_frame)
    if not keep:
        os.remove(wav_path)  # packed: the .blend holds the sound now
    step(1.0)
    return summary


def align_onto(obj, scene, wav_path, transcript, start_frame=1, progress=None):
    """Align the recording to its transcript, key the track and add the recording's sound;
    the summary also names the stretches that failed to align."""
    from ..core import _core
    from ..speech import align, timeline

    step = progress or (lambda f: None)
    path = bpy.path.abspath(wav_path)
    aligned = align.align(path, transcript)
    step(0.7)
    track = timeline.track_from_segments(_core, aligned.segments, aligned.duration,
                                         bake_source.scene_fps(scene), "speech")
    summary = _key_speech(obj, scene, track, path, aligned.segments, aligned.duration,
                          start_frame)
    step(1.0)
    summary["failed"] = [(s.start, s.end) for s in aligned.verdict.failed]
    return summary


def _report(op, summary):
    for line in fap_import.summary_lines(summary):
        op.report({"INFO"}, line)
    if summary["unknown"]:
        named = ", ".join(f"'{s}' as viseme {v}" for s, v in summary["unknown"].items())
        op.report({"WARNING"}, f"phonemes outside the table, shown as the nearest: {named}")
    for start, end in summary.get("failed", ()):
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


class FAPMUSCLE_OT_speak_text(bpy.types.Operator):
    """Say a line with espeak-ng: key its visemes on the rig, add the speech as a sound strip at
    the start frame, then bake"""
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
    poll = classmethod(_poll)

    def invoke(self, context, event):
        self.start_frame = context.scene.frame_start
        return context.window_manager.invoke_props_dialog(self, width=420)

    def execute(self, context):
        obj = ops_common.face_object(context)
        with ops_common.progress(context) as step:
            status, summary = ops_common.run(self, speak_onto, obj, context.scene, self.text,
                                             self.voice, self.rate, self.start_frame, step)
        if summary is None:
            return status
        _report(self, summary)
        _bake(self, context, obj)
        return {"FINISHED"}


class FAPMUSCLE_OT_align_recording(bpy.types.Operator, ImportHelper):
    """Align a recorded line (WAV) to its transcript: key its visemes on the rig, add the
    recording as a sound strip at the start frame, then bake"""
    bl_idname = "fapmuscle.align_recording"
    bl_label = "Align Recording"
    bl_options = ops_common.OPTIONS

    filter_glob: StringProperty(default="*.wav", options={"HIDDEN"})
    transcript: StringProperty(name="Transcript", description="What the recording says")
    start_frame: IntProperty(name="Start frame", default=1)
    bake: EnumProperty(name="Then bake", default="AUTO", items=_BAKE_ITEMS)
    poll = classmethod(_poll)

    def invoke(self, context, event):
        self.start_frame = context.scene.frame_start
        return ImportHelper.invoke(self, context, event)

    def execute(self, context):
        obj = ops_common.face_object(context)
        with ops_common.progress(context) as step:
            status, summary = ops_common.run(self, align_onto, obj, context.scene,
                                             self.filepath, self.transcript, self.start_frame,
                                             step)
        if summary is None:
            return status
        _report(self, summary)
        _bake(self, context, obj)
        return {"FINISHED"}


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
