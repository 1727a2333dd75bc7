"""Rig a face: import it, detect feature points (or read them), build the rig, save a .blend.

FACE is .obj, .ply, .glb/.gltf, .fbx or .blend, imported with Blender's own importers."""

import re
from pathlib import Path

from ..errors import FapmuscleError
from .blender_run import run_job

FORMATS = (".obj", ".ply", ".glb", ".gltf", ".fbx", ".blend")
AXES = ("-Y", "+Y", "-X", "+X", "-Z", "+Z")


def add_arguments(p):
    # `--forward -Y` as the usage shows it: argparse takes "-Y" for an option unless it looks
    # like a negative number, so let the axis names look like one (the parser has no options
    # that do, so they become values)
    p._negative_number_matcher = re.compile(r"^-(\d+\.?\d*|\.\d+|[XYZxyz])$")
    p.add_argument("face", metavar="FACE", help="the face mesh (" + " ".join(FORMATS) + ")")
    p.add_argument("--out", required=True, metavar="RIG.blend", help="the rigged scene to write")
    p.add_argument("--json", metavar="REPORT", help="write a JSON report: vertices, "
                   "feature_points, confidence, fapu, muscles, warnings")
    p.add_argument("--fp-file", metavar="FP.json", help="feature points to use instead of "
                   "detection (.json as written by sample-head or Export, or Xface .fdp)")
    p.add_argument("--forward", metavar="AXIS", type=_axis,
                   help="the axis the face looks along in the world after import "
                   "(" + " ".join(AXES) + "); default: found from the mesh")


def _axis(s):
    s = s.strip().upper()
    s = "+" + s if len(s) == 1 else s
    if s not in AXES:
        raise ValueError(s)
    return s


def run(args):
    face = Path(args.face)
    if face.suffix.lower() not in FORMATS:
        raise FapmuscleError(f"{face}: unsupported face format '{face.suffix}' "
                             f"(use {', '.join(FORMATS)})")
    if not face.is_file():
        raise FapmuscleError(f"{face}: no such file")
    out = Path(args.out)
    if out.suffix.lower() != ".blend":
        raise FapmuscleError(f"--out {out}: the rig is saved as a .blend file")
    if args.fp_file and not Path(args.fp_file).is_file():
        raise FapmuscleError(f"--fp-file {args.fp_file}: no such file")
    return run_job("rig", face=str(face.resolve()), out=str(out.resolve()),
                   json_out=str(Path(args.json).resolve()) if args.json else None,
                   fp_file=str(Path(args.fp_file).resolve()) if args.fp_file else None,
                   forward=args.forward)
