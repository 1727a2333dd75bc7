"""Fit a rig's per-region constants (and each target's FAP values) to target shapes.

bin/fapmuscle calibrate RIG.blend TARGET.obj ... --out RIG2.blend [--json REPORT]

RIG.blend is a rigged scene (from `fapmuscle rig`); each TARGET.obj has the rigged mesh's
vertices in the same order and coordinates (an OBJ exported from the rigged mesh, or like the
OBJ it was imported from). For each target the fit finds the FAP values that reproduce it best
(from the standard's coding of its feature points' motion, then least squares within the FAP
ranges), and for all of them the region constants k_s, k_d, k_b, rest_scale, muscle_gain
(within physical bounds) that reproduce them best. --ict [DIR] adds ICT-FaceKit's dev shapes
(../shared/data/faces/ict) as targets, on a rig of the kit's head, measured over the realism
benchmark's face area (the benchmark rigs the skin alone, so its figures differ). Prints each
target's relative RMS error over the face area before (its coded FAPs, the rig's constants) and
after (fitted FAPs and constants); the report also gives the FAP values, the constants and the
error with fitted FAPs alone. Progress goes to stderr; Ctrl+C stops the fit and writes nothing
(exit 130)."""

from pathlib import Path

from ..errors import FapmuscleError
from .blender_run import run_job
from .realism import _default_data

TARGET_FORMATS = (".obj",)


def _regions(text):
    from ..core import _core

    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names or not set(names) <= set(_core.REGIONS):
        raise FapmuscleError(f"--regions {text!r}: use names from {', '.join(_core.REGIONS)}")
    return names


def add_arguments(p):
    p.add_argument("rig", metavar="RIG.blend", help="the rigged scene")
    p.add_argument("targets", metavar="TARGET.obj", nargs="*",
                   help="target shapes with the rigged mesh's vertex order")
    p.add_argument("--out", required=True, metavar="RIG2.blend", help="the fitted rig to write")
    p.add_argument("--json", metavar="REPORT", help="write the report (errors, FAPs, constants)")
    p.add_argument("--ict", nargs="?", const="", metavar="DIR", type=str,
                   help="add ICT-FaceKit's dev shapes as targets (default folder: "
                        "../shared/data/faces/ict beside the checkout)")
    p.add_argument("--shapes", metavar="NAMES", help="with --ict: only these shapes (a,b,...)")
    p.add_argument("--face-vertices", type=int, metavar="N", help="the face area the error is "
                   "measured over: the first N vertices (default all; ICT's 9409 with --ict)")
    p.add_argument("--regions", metavar="NAMES", help="fit only these regions (a,b,...)")
    p.add_argument("--allow-trade", action="store_true",
                   help="let the constants make some targets worse to fit the rest better "
                        "(default: only as far as no target gets worse)")


def run(args):
    rig, out = Path(args.rig), Path(args.out)
    if rig.suffix.lower() != ".blend":
        raise FapmuscleError(f"RIG {rig}: a rigged scene is a .blend file")
    if not rig.is_file():
        raise FapmuscleError(f"RIG {rig}: no such file")
    if out.suffix.lower() != ".blend":
        raise FapmuscleError(f"--out {out}: the fitted rig is saved as a .blend file")
    targets = [Path(t) for t in args.targets]
    for t in targets:
        if t.suffix.lower() not in TARGET_FORMATS:
            raise FapmuscleError(f"TARGET {t}: use an .obj file with the rig's vertex order")
        if not t.is_file():
            raise FapmuscleError(f"TARGET {t}: no such file")
    ict = None
    if args.ict is not None:
        ict = Path(args.ict) if args.ict else _default_data()
        if not ict.is_dir():
            raise FapmuscleError(f"--ict {ict}: no such folder (ICT-FaceKit's captures)")
    elif args.shapes:
        raise FapmuscleError("--shapes picks ICT's dev shapes: give --ict too")
    if not targets and ict is None:
        raise FapmuscleError("no targets: give TARGET.obj files or --ict")
    if args.face_vertices is not None and args.face_vertices < 1:
        raise FapmuscleError(f"--face-vertices {args.face_vertices}: use at least 1")
    return run_job("calibrate", rig=str(rig.resolve()), targets=[str(t.resolve()) for t in targets],
                   out=str(out.resolve()),
                   json_out=str(Path(args.json).resolve()) if args.json else None,
                   ict=str(ict.resolve()) if ict else None,
                   shapes=[s.strip() for s in args.shapes.split(",")] if args.shapes else None,
                   face_vertices=args.face_vertices,
                   regions=_regions(args.regions) if args.regions else None,
                   allow_trade=args.allow_trade)
