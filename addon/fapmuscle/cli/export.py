"""Export a rig's keyed FAP values as an MPEG-4 FAP track (.fap, 68-token masks, integers).

RIG.blend is a scene with one rigged face (or choose it with --object); the track covers the
frames keyed on its FAP properties, at the scene's frame rate unless --fps is given."""

from pathlib import Path

from ..errors import FapmuscleError
from .blender_run import run_job


def add_arguments(p):
    p.add_argument("rig", metavar="RIG.blend", help="the rigged, animated scene")
    p.add_argument("--out", required=True, metavar="TRACK.fap", help="the track to write")
    p.add_argument("--fps", type=float, help="frame rate of the track (default: the scene's)")
    p.add_argument("--object", help="the rigged face's object name, when the scene has several")


def run(args):
    rig, out = Path(args.rig), Path(args.out)
    if rig.suffix.lower() != ".blend" or not rig.is_file():
        raise FapmuscleError(f"RIG {rig}: not a .blend file")
    if args.fps is not None and not args.fps > 0:
        raise FapmuscleError(f"--fps {args.fps}: must be > 0")
    if not out.parent.resolve().is_dir():
        raise FapmuscleError(f"--out {out}: the folder {out.parent} does not exist")
    return run_job("export", rig=str(rig.resolve()), out=str(out.resolve()), fps=args.fps,
                   object_name=args.object)
