"""Bake a FAP track onto a face: shape keys and F-curves in a .blend, with a report.

FACE_OR_RIG is a rigged .blend (from `fapmuscle rig`) or a raw face (.obj, .ply, .glb/.gltf,
.fbx, .blend), which is rigged first with detected feature points. The scene's frame rate and
range are set to the track's. Mode "auto" (default): "basis" when its mix stays within
--tolerance of the solve, else "exact". "basis": one shape key per FAP used; "exact": an SVD
basis of the per-frame solve to --tolerance. The JSON report gives frames, fps, shape_keys, fcurves,
seconds, max_error and mean_error (relative to the head's bounding-box diagonal) and
unsupported_faps, folded_frames (frames that keep folded polygons after fold relaxation) and
saturated_frames (frames where FAPs past half their range stopped short, as more would fold the
skin), peak_memory_mb (Blender's peak resident memory) and fix (the settings a re-bake should
change when the playback departs from the solve). Progress and the time left go to stderr;
Ctrl+C stops the bake and writes nothing (exit 130)."""

from pathlib import Path

from ..errors import FapmuscleError
from .blender_run import run_job
from .rig import FORMATS, _axis


def add_arguments(p):
    p.add_argument("face", metavar="FACE_OR_RIG", help="rigged .blend or a raw face mesh")
    p.add_argument("track", metavar="TRACK.fap", help="the MPEG-4 FAP track")
    p.add_argument("--out", required=True, metavar="OUT.blend", help="the baked scene to write")
    p.add_argument("--mode", choices=("auto", "basis", "exact"), default="auto",
                   help="auto (default): basis when its mix stays within --tolerance, else exact")
    p.add_argument("--json", metavar="REPORT", help="write the bake report as JSON")
    p.add_argument("--tolerance", type=float, metavar="T", help="exact mode and parts: largest "
                   "vertex error as a fraction of the head diagonal (default 2e-4)")
    p.add_argument("--max-shapes", type=int, metavar="K",
                   help="exact mode: at most K shapes (default 128)")
    p.add_argument("--start-frame", type=int, default=1, help="scene frame of the first frame")
    p.add_argument("--fp-file", metavar="FP.json", help="raw face: feature points to use")
    p.add_argument("--forward", metavar="AXIS", type=_axis,
                   help="raw face: the axis it looks along")


def run(args):
    face, track, out = Path(args.face), Path(args.track), Path(args.out)
    if face.suffix.lower() not in FORMATS:
        raise FapmuscleError(f"{face}: unsupported face format '{face.suffix}' "
                             f"(use {', '.join(FORMATS)})")
    for p, what in ((face, "FACE_OR_RIG"), (track, "TRACK")):
        if not p.is_file():
            raise FapmuscleError(f"{what} {p}: no such file")
    if out.suffix.lower() != ".blend":
        raise FapmuscleError(f"--out {out}: the baked scene is saved as a .blend file")
    if args.tolerance is not None and not 0 < args.tolerance < 1:
        raise FapmuscleError(f"--tolerance {args.tolerance}: use a fraction between 0 and 1")
    if args.max_shapes is not None and args.max_shapes < 1:
        raise FapmuscleError(f"--max-shapes {args.max_shapes}: use at least 1")
    return run_job("bake", face=str(face.resolve()), track=str(track.resolve()),
                   out=str(out.resolve()), mode=args.mode,
                   json_out=str(Path(args.json).resolve()) if args.json else None,
                   tolerance=args.tolerance, max_shapes=args.max_shapes,
                   start_frame=args.start_frame,
                   fp_file=str(Path(args.fp_file).resolve()) if args.fp_file else None,
                   forward=args.forward)
