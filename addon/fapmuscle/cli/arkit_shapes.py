"""Bake the 52 ARKit blendshapes as shape keys posed by the muscle rig, into a .blend.

FACE_OR_RIG is a rigged .blend (from `fapmuscle rig`) or a raw face (.obj, .ply, .glb/.gltf,
.fbx, .blend), which is rigged first with detected feature points. The keys are named as Apple
names them (eyeBlinkLeft ... tongueOut); part objects (eyeballs, teeth, tongue) get keys of the
same names for the shapes that move them. The JSON report gives objects (shape keys per object),
seconds, skin_motion (each shape's largest skin motion relative to the head's bounding-box
diagonal), still (shapes this rig cannot show) and saturated (shapes whose FAPs stopped short,
as more would fold the skin)."""

from pathlib import Path

from ..errors import FapmuscleError
from .blender_run import run_job
from .rig import FORMATS, _axis


def add_arguments(p):
    p.add_argument("face", metavar="FACE_OR_RIG", help="rigged .blend or a raw face mesh")
    p.add_argument("--out", required=True, metavar="OUT.blend", help="the scene to write")
    p.add_argument("--json", metavar="REPORT", help="write the report as JSON")
    p.add_argument("--fp-file", metavar="FP.json", help="raw face: feature points to use")
    p.add_argument("--forward", metavar="AXIS", type=_axis,
                   help="raw face: the axis it looks along")


def run(args):
    face, out = Path(args.face), Path(args.out)
    if face.suffix.lower() not in FORMATS:
        raise FapmuscleError(f"{face}: unsupported face format '{face.suffix}' "
                             f"(use {', '.join(FORMATS)})")
    if not face.is_file():
        raise FapmuscleError(f"FACE_OR_RIG {face}: no such file")
    if out.suffix.lower() != ".blend":
        raise FapmuscleError(f"--out {out}: the scene is saved as a .blend file")
    return run_job("arkit_shapes", face=str(face.resolve()), out=str(out.resolve()),
                   json_out=str(Path(args.json).resolve()) if args.json else None,
                   fp_file=str(Path(args.fp_file).resolve()) if args.fp_file else None,
                   forward=args.forward)
