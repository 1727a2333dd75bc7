"""Write the project's procedural sample head: OBJ (+ .mtl), feature points, optional .blend.

The skin and its parts (eyeballs, teeth, tongue) are separate OBJ objects in the OBJ's usual axes
(Y up, facing +Z), so Blender's importer brings the head in upright."""

import sys
from pathlib import Path

from ..errors import FapmuscleError
from . import checkout



def add_arguments(p):
    p.add_argument("--vertices", type=int, default=20000, metavar="N",
                   help="skin vertex count to aim for (about 1000 to 200000; within 20%%)")
    p.add_argument("--out", required=True, metavar="HEAD.obj", help="OBJ to write (a .mtl goes beside it)")
    p.add_argument("--fp-out", metavar="FP.json", help="feature points, regions and part facts (Blender axes)")
    p.add_argument("--shape", action="append", default=[], metavar="NAME=VALUE",
                   help="shape parameter, 1.0 = default: face_width, jaw_width, nose_length, "
                        "lip_thickness, eye_spacing (repeatable)")
    p.add_argument("--blend", metavar="HEAD.blend", help="also save a .blend with the skin and parts as objects")


def parse_shape(items):
    shape = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep:
            raise FapmuscleError(f"--shape {item!r}: expected NAME=VALUE, e.g. nose_length=1.2")
        try:
            shape[name.strip()] = float(value)
        except ValueError:
            raise FapmuscleError(f"--shape {item!r}: {value!r} is not a number") from None
    return shape


def _samplehead():
    from .. import samplehead

    return samplehead


def run(args):
    sh = _samplehead()
    shape = parse_shape(args.shape)
    try:
        head = sh.generate(vertices=args.vertices, shape=shape)
    except ValueError as exc:
        raise FapmuscleError(str(exc)) from None
    out = Path(args.out)
    if not out.parent.is_dir():
        raise FapmuscleError(f"--out {out}: the folder {out.parent} does not exist")
    sh.write_obj(head, out)
    print(f"wrote {out} ({len(head.skin_vertices)} skin vertices, {len(head.skin_polygons)} polygons)")
    if args.fp_out:
        sh.write_fp_json(head, args.fp_out)
        print(f"wrote {args.fp_out} ({len(head.feature_points)} feature points)")
    if args.blend:
        write_blend(out, Path(args.blend))
    return 0


def write_blend(obj_path, blend_path):
    from .blender_run import run_blender

    script = checkout.root() / "sample_scenes" / "samplehead_blend.py"
    proc = run_blender(["--python", str(script), "--", str(obj_path.resolve()),
                        str(blend_path.resolve())], [script.parent])
    if proc.returncode != 0 or not blend_path.exists():
        sys.stderr.write(proc.stdout)
        raise FapmuscleError(f"Blender could not write {blend_path} (exit status {proc.returncode}); log above")
    print(f"wrote {blend_path}")
