"""The demo's spoken line: the sample scene's head says a line as Speak Text does (espeak-ng,
keyed at 25 fps from frame 1 with the sound as a strip), the line is baked, rendered at the
animation's size with fewer samples (the line must stay cheap) and muxed with its sound:
speech.mp4 (frames in speech_frames/), speech.wav and speech.json (the line and its phonemes,
read by speech_strip.py).
Run by `bin/fapmuscle demo` after build_scene.py (cli/blender_run.run_script calls main())."""

import json
from pathlib import Path

import bpy
from fapmuscle.blender import bake_run, fap_import, render_setup, rig_store, speech_keying
from fapmuscle.blender.jobs import render
from fapmuscle.blender.jobs.render_sizes import ANIM_SIZE
from fapmuscle.speech import segments as segs

FPS = 25
# 2 samples: 1.4 s a frame at 512 px on two shared cores (4: 2.1 s), the grain cleaned as the
# animation's is.
SAMPLES = 2


def main(scene_path, out_dir, text, mode="exact"):
    out_dir = Path(out_dir)
    bpy.ops.wm.open_mainfile(filepath=str(scene_path))
    scene = bpy.context.scene
    face = render.find_face(scene)
    fap_import.set_scene_rate(scene, FPS)
    wav = out_dir / "speech.wav"
    summary = speech_keying.speak_onto(face, scene, text, start_frame=1, wav_path=str(wav))
    render.out(f"said \"{text}\": {summary['phonemes']} phonemes, {summary['duration']:.2f} s")
    render.out(bake_run.summary(bake_run.bake(face, scene, mode=mode)))
    rig_store.reset_preview(face)
    problem = render_setup.ensure_view(scene, face, set(rig_store.rig_parts(face).values()))
    if problem:
        render.out(f"{problem}: the face is framed by a camera of its own")
    render_setup.cycles_settings(scene, ANIM_SIZE, SAMPLES)
    render.animation(scene, face, out_dir, 1, name="speech", sound=wav)
    (out_dir / "speech.json").write_text(json.dumps(
        {"text": text, "fps": FPS, "phonemes": segs.as_report(summary["segments"])},
        indent=1, ensure_ascii=False))
