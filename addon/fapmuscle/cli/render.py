"""Render a rigged, baked scene with Cycles on the CPU: contact sheet, before/after, animation.

`fapmuscle render SCENE.blend --out DIR` writes DIR/contact_sheet.png (neutral, the six
expressions, the fourteen visemes, labelled), DIR/before_after.png (one FAP per group) and
DIR/animation.mp4 (the baked track)."""

from pathlib import Path

from ..blender.jobs.render_sizes import ANIM_SAMPLES, ANIM_SIZE, STILL_SAMPLES, STILL_SIZE
from .blender_run import run_job


def add_arguments(p):
    p.add_argument("scene", help="a .blend holding a rigged face (and a bake for the animation)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--size", type=int, default=STILL_SIZE,
                   help=f"tile size in pixels (default {STILL_SIZE})")
    p.add_argument("--samples", type=int, default=STILL_SAMPLES,
                   help=f"Cycles samples for stills (default {STILL_SAMPLES})")
    p.add_argument("--anim-size", type=int, default=ANIM_SIZE,
                   help=f"animation size in pixels (default {ANIM_SIZE})")
    p.add_argument("--anim-samples", type=int, default=ANIM_SAMPLES,
                   help=f"Cycles samples per animation frame (default {ANIM_SAMPLES})")
    p.add_argument("--step", type=int, default=1, help="render every STEP-th frame of the track")
    p.add_argument("--no-anim", action="store_true", help="stills only")
    p.add_argument("--no-stills", action="store_true", help="animation only")


def run(args):
    return run_job("render", scene_path=str(Path(args.scene).resolve()),
                   out_dir=str(Path(args.out).resolve()), size=args.size, samples=args.samples,
                   anim_size=args.anim_size, anim_samples=args.anim_samples, step=args.step,
                   stills=not args.no_stills, anim=not args.no_anim)
