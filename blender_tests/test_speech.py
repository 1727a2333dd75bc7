"""Speak Text keys a spoken line on the rig with its sound as a packed strip at the start frame,
bakes it, and all of it survives a save and reload; from the dialog the line is prepared on a
thread, and Esc cancels it with nothing keyed."""

import tempfile
import time
import types
from pathlib import Path

import bpy

from test_bake import rigged_head

TEXT = "Maybe the baby bumped the moped."


def _speak(obj, **kw):
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    assert bpy.ops.fapmuscle.speak_text(text=TEXT, **kw) == {"FINISHED"}


def test_speak_keys_visemes_adds_the_sound_and_bakes():
    from fapmuscle.blender import bake_run, bake_source

    obj = rigged_head(1200)
    scene = bpy.context.scene
    _speak(obj, start_frame=5, bake="NONE")
    strip = scene.sequence_editor.sequences["FAP speech"]
    assert strip.frame_start == 5 and strip.sound.packed_file is not None
    fps = bake_source.scene_fps(scene)
    curves = {fc.data_path: fc for fc in obj.animation_data.action.fcurves}
    select = curves[bake_source.PREFIX + "viseme_select1"]
    keyed = sorted(int(k.co[0]) for k in select.keyframe_points)
    assert keyed[0] == 5 == scene.frame_start and scene.frame_end == keyed[-1]
    # The track spans the sound: the strip's frames equal the keyed ones, within a frame.
    assert abs(strip.frame_final_duration - len(keyed)) <= 1, (strip.frame_final_duration, keyed)
    assert {int(k.co[1]) for k in select.keyframe_points} >= {1, 10, 11}  # b/m, a, e
    assert scene.sync_mode == "AUDIO_SYNC" and scene.use_audio_scrub and fps == 24
    rep = bake_run.bake(obj, scene)
    assert rep["frames"] == len(keyed) and rep["shape_keys"] > 0, rep

    path = Path(tempfile.mkdtemp()) / "spoken.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.open_mainfile(filepath=str(path))
    scene = bpy.context.scene
    strip = scene.sequence_editor.sequences["FAP speech"]
    assert strip.sound.packed_file is not None and strip.frame_start == 5


def test_speaking_again_replaces_the_strip_and_bad_voices_are_refused():
    obj = rigged_head(1200)
    _speak(obj, bake="NONE")
    _speak(obj, bake="NONE")
    assert [s.name for s in bpy.context.scene.sequence_editor.sequences] == ["FAP speech"]
    assert len(bpy.data.sounds) == 1
    try:
        bpy.ops.fapmuscle.speak_text(text=TEXT, voice="xx-none", bake="NONE")
        raise AssertionError("a missing voice should be refused")
    except RuntimeError as exc:
        assert "no voice 'xx-none'" in str(exc), exc


def test_in_the_panel_and_the_menu():
    from test_rig_ui import Recorder

    from fapmuscle.blender import ops_speech

    assert ops_speech._draw_speak in bpy.types.FAPMUSCLE_PT_animation._dyn_ui_initialize()
    assert ops_speech._menu_item in bpy.types.FAPMUSCLE_MT_rig._dyn_ui_initialize()
    for draw in (ops_speech._draw_speak, ops_speech._menu_item):
        log = []
        draw(type("FakeUI", (), {"layout": Recorder(log)})(), bpy.context)
        assert [e for e in log if e[0] == "operator"] == [
            ("operator", "fapmuscle.speak_text"), ("operator", "fapmuscle.align_recording")]


def test_align_recording_keys_the_recording():
    from fapmuscle.speech import say, wav

    obj = rigged_head(1200)
    spoken = say.speak(TEXT)
    path = Path(tempfile.mkdtemp()) / "line.wav"
    wav.write(path, spoken.utterance.samples, spoken.utterance.rate)
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.fapmuscle.align_recording(filepath=str(path), transcript=TEXT, voice="en-us",
                                             stops="closure", bake="NONE") == {"FINISHED"}
    strip = bpy.context.scene.sequence_editor.sequences["FAP speech"]
    assert strip.sound.packed_file is not None
    select = next(fc for fc in obj.animation_data.action.fcurves
                  if fc.data_path.endswith("viseme_select1"))
    assert {int(k.co[1]) for k in select.keyframe_points} >= {1, 10, 11}
    try:
        bpy.ops.fapmuscle.align_recording(filepath=str(path), transcript="Something else "
                                          "entirely, said by nobody here.", bake="NONE")
        raise AssertionError("a transcript the recording does not hold should be refused")
    except RuntimeError as exc:
        assert "does not match the transcript" in str(exc), exc
    try:
        bpy.ops.fapmuscle.align_recording(filepath=str(path), transcript=TEXT, voice="xx-none",
                                          bake="NONE")
        raise AssertionError("a missing voice should be refused")
    except RuntimeError as exc:
        assert "no voice 'xx-none'" in str(exc), exc


def test_the_demo_keeps_the_wav_where_it_asks():
    from fapmuscle.blender import speech_keying

    obj = rigged_head(1200)
    path = Path(tempfile.mkdtemp()) / "line.wav"
    summary = speech_keying.speak_onto(obj, bpy.context.scene, TEXT, wav_path=str(path))
    assert path.stat().st_size > 1000 and summary["segments"].items
    strip = bpy.context.scene.sequence_editor.sequences["FAP speech"]
    assert strip.sound.packed_file is not None


class _Event:
    def __init__(self, kind):
        self.type = kind


def _dialog_run(obj, work):
    """The state the dialog's execute leaves for modal(): its thread, and a report log."""
    from fapmuscle.blender import modal_work, ops_speech
    from fapmuscle.speech import job

    log = []
    run = types.SimpleNamespace(
        _job=job.Job(*work), _obj_name=obj.name, bl_label="Speak Text", start_frame=3,
        bake="NONE", end_modal=lambda context: log.append("end"),
        report=lambda kind, text: log.append((set(kind).pop(), text)))
    run.show_progress = lambda *a: modal_work.ModalWork.show_progress(run, *a)
    run._key = lambda context, o, speech: ops_speech._Speaking._key(run, context, o, speech)
    return run, log, lambda kind: ops_speech._Speaking.modal(run, bpy.context, _Event(kind))


def test_the_dialogs_thread_keys_the_line_when_done():
    from fapmuscle.blender import bake_source, speech_keying

    obj = rigged_head(1200)
    fps = bake_source.scene_fps(bpy.context.scene)
    run, log, modal = _dialog_run(obj, (speech_keying.prepare_say, TEXT, "en", 175, fps))
    assert modal("MOUSEMOVE") == {"PASS_THROUGH"}
    run._job.wait(60)
    assert modal("TIMER") == {"FINISHED"} and log[0] == "end", log
    assert bpy.context.scene.sequence_editor.sequences["FAP speech"].frame_start == 3
    assert obj.animation_data.action is not None


def test_esc_cancels_a_long_alignment_with_nothing_keyed():
    from fapmuscle.blender import bake_source, speech_keying
    from fapmuscle.speech import job, say, wav

    obj = rigged_head(1200)
    page = " ".join([TEXT] * 12)
    path = Path(tempfile.mkdtemp()) / "page.wav"
    spoken = say.speak(page)
    wav.write(path, spoken.utterance.samples, spoken.utterance.rate)
    fps = bake_source.scene_fps(bpy.context.scene)
    run, log, modal = _dialog_run(obj, (speech_keying.prepare_align, str(path), page, "en",
                                        "release", fps))
    while run._job.fraction == 0 and not run._job.done:  # until the recogniser's first pass
        assert modal("TIMER") == {"RUNNING_MODAL"}
        time.sleep(0.05)
    assert modal("ESC") == {"CANCELLED"}
    assert log[0] == "end" and "cancelled: nothing was keyed" in log[1][1], log
    assert run._job.wait(120)
    try:
        run._job.result()
        raise AssertionError("a cancelled job should end in Cancelled")
    except job.Cancelled:
        pass
    assert obj.animation_data is None or obj.animation_data.action is None
    editor = bpy.context.scene.sequence_editor
    assert editor is None or "FAP speech" not in editor.sequences


def test_speaking_undoes():
    obj = rigged_head(1200)
    name = obj.name
    bpy.context.view_layer.objects.active = obj
    bpy.ops.ed.undo_push(message="start")
    assert bpy.ops.fapmuscle.speak_text("EXEC_DEFAULT", True, text=TEXT,
                                        bake="NONE") == {"FINISHED"}
    assert bpy.data.objects[name].animation_data.action is not None
    assert bpy.ops.ed.undo() == {"FINISHED"}
    obj = bpy.data.objects[name]
    assert obj.animation_data is None or obj.animation_data.action is None
    editor = bpy.context.scene.sequence_editor
    assert editor is None or "FAP speech" not in editor.sequences
