"""A spoken line onto a rig in two halves: `prepare_say` / `prepare_align` make the viseme track
without touching Blender's data (so they may run on a thread of their own), and `key_speech`
keys it on the rig at the scene's rate and adds the speech as a packed sound strip at the start
frame (saved in the .blend; playback syncs to the audio). `speak_onto` does both for a
synthesised line (the demo's)."""

import os
from typing import NamedTuple, Optional, Tuple

import bpy

from . import fap_import

STRIP_NAME = "FAP speech"
SOUND_CHANNEL = 1


class Speech(NamedTuple):
    track: object  # _core.FapTrack at the scene's rate
    segments: object  # speech.segments.Segments
    duration: float
    audio: Optional[Tuple[object, int]]  # (int16 samples, rate) of a synthesised line
    recording: Optional[str] = None  # the WAV of an aligned one
    failed: tuple = ()  # (start, end) seconds that did not align


def _no_step(fraction):
    pass


def prepare_say(text, voice, rate, fps, step=_no_step):
    from ..core import _core
    from ..speech import say

    spoken = say.speak(text, voice, rate)
    step(0.5)
    track = say.track(_core, spoken, fps, name="speech")
    return Speech(track, spoken.segments, spoken.duration,
                  (spoken.utterance.samples, spoken.utterance.rate))


def prepare_align(path, transcript, voice, stops, fps, step=_no_step):
    from ..core import _core
    from ..speech import align, timeline

    aligned = align.align(path, transcript, voice, step, stops)
    track = timeline.track_from_segments(_core, aligned.segments, aligned.duration, fps,
                                         "speech")
    return Speech(track, aligned.segments, aligned.duration, None, path,
                  tuple((s.start, s.end) for s in aligned.verdict.failed))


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
    scene.use_audio_scrub = True  # and scrubbing plays the sound of the frame it shows
    return strip


def key_speech(obj, scene, speech, start_frame, wav_path=None):
    """Key the track and add the sound: a synthesised line is written to `wav_path` (kept) or to
    a temporary file (removed once packed), a recording is used where it is. Returns the import
    summary plus phonemes, unknown, duration, strip, segments and failed."""
    from ..speech import wav

    summary = fap_import.import_track(obj, speech.track, scene, start_frame, "RESAMPLE",
                                      source="speech")
    keep = speech.recording is not None or wav_path is not None
    wav_path = speech.recording or wav_path or os.path.join(
        bpy.app.tempdir or "/tmp", f"fapmuscle_speech_{obj.name}.wav")
    if speech.recording is None:
        wav.write(wav_path, *speech.audio)
    strip = _replace_sound_strip(scene, wav_path, start_frame)
    if not keep:
        os.remove(wav_path)  # packed: the .blend holds the sound now
    summary.update(phonemes=len(speech.segments.items), unknown=speech.segments.unknown,
                   duration=speech.duration, strip=strip.name, segments=speech.segments,
                   failed=speech.failed)
    return summary


def speak_onto(obj, scene, text, voice="en", rate=None, start_frame=1, wav_path=None):
    """Say `text` and key it on obj from start_frame; the WAV is kept at `wav_path` when given
    (the demo muxes it into its video)."""
    from ..speech import espeak
    from .bake_source import scene_fps

    speech = prepare_say(text, voice, rate or espeak.RATE_DEFAULT, scene_fps(scene))
    return key_speech(obj, scene, speech, start_frame, wav_path)
