"""The main job on the project's own sample scene: generate, rig, bake, save, render.

`fapmuscle demo --out out` generates the sample head, rigs it in headless Blender with detected
feature points, imports a sample FAP track, bakes it, saves out/sample.blend and renders
out/contact_sheet.png, out/before_after.png and out/animation.mp4; then the head says a line
(espeak-ng, baked the same way): out/speech.mp4 with its sound, at 25 fps."""

import time
from pathlib import Path

from . import checkout
from .blender_run import run_job, run_script

ROOT = checkout.root()
# Short (1.8 s, 46 frames: the demo stays fast), with closures and open and rounded vowels.
LINE = "Maybe the baby bumped the moped."


def add_arguments(p):
    p.add_argument("--out", default="out", help="output folder (default out/)")
    p.add_argument("--vertices", type=int, default=20000, help="sample head density")
    p.add_argument("--track", default=str(ROOT / "sample_scenes" / "tracks" / "expressions.fap"))
    p.add_argument("--mode", choices=("basis", "exact"), default="exact",
                   help="bake mode (default exact: playback matches the solve)")
    p.add_argument("--step", type=int, default=1, help="render every STEP-th frame (default: all, at the track's rate)")
    p.add_argument("--line", default=LINE, help="what the head says in speech.mp4")
    p.add_argument("--no-render", action="store_true")


def run(args):
    from ..samplehead import generate, write_fp_json, write_obj
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    head = generate(vertices=args.vertices)
    obj_path, fp_path = out / "sample_head.obj", out / "sample_head_fp.json"
    write_obj(head, str(obj_path))
    write_fp_json(head, str(fp_path))
    print(f"sample head: {len(head.skin_vertices)} skin vertices -> {obj_path}")
    blend = out / "sample.blend"
    run_script(ROOT / "sample_scenes" / "build_scene.py", head_obj=str(obj_path),
               fp_json=str(fp_path), track_path=str(Path(args.track).resolve()),
               out_path=str(blend), mode=args.mode)
    if not args.no_render:
        run_job("render", scene_path=str(blend), out_dir=str(out), step=args.step)
        t1 = time.perf_counter()
        run_script(ROOT / "sample_scenes" / "speak_scene.py", scene_path=str(blend),
                   out_dir=str(out), text=args.line, mode=args.mode)
        print(f"spoken line in {time.perf_counter() - t1:.0f} s")
    print(f"demo done in {time.perf_counter() - t0:.0f} s:")
    for name in ("sample.blend", "contact_sheet.png", "before_after.png", "animation.mp4",
                 "speech.mp4"):
        if (out / name).exists():
            print(f"  {out / name}")
    return 0
