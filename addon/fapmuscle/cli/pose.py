"""Pose a face with one FAP frame, without Blender: rig FACE.obj, apply the FAPs, write the mesh.

`fapmuscle pose FACE.obj [--fap N=VALUE ...] [--viseme V[:BLEND]] [--expression E[:INTENSITY]]
[--fp-file FP.json] --out POSED.obj [--json REPORT] [--repeat K]`
The OBJ is read in its usual axes (Y up, the face looking toward +Z); --forward/--up override.
POSED.obj is the input file with the vertex positions replaced (same order, same axes).
FP.json maps an FDP id to a vertex index (0-based, in the file's vertex order) or to [x, y, z]
in the file's axes; feature points it does not give are detected. No FAPs: the neutral face."""

import json
import statistics
import time
from pathlib import Path

import numpy as np

from .. import fap_names
from ..errors import FapmuscleError
from ..io.axes import to_blender
from ..io.fp_files import read_points
from ..io.obj import ObjFile
from ..parts.kinds import PART_NAMES
from ..rigging import build_rig


def add_arguments(p):
    p.add_argument("face", help="the face, a Wavefront .obj")
    p.add_argument("--fap", action="append", default=[], metavar="N=VALUE",
                   help="a low-level FAP by number or name, value in FAPU units (repeatable)")
    p.add_argument("--viseme", metavar="V[:BLEND]",
                   help="viseme 0..14 (number or name), blend 0..63 = its weight (default 63)")
    p.add_argument("--expression", metavar="E[:INTENSITY]",
                   help="expression 1..6 (number or name), intensity 0..63 (default 63)")
    p.add_argument("--fp-file", help="feature points: FDP id -> vertex index or [x, y, z]")
    p.add_argument("--out", required=True, help="the posed .obj")
    p.add_argument("--json", help="write a report (fapu, feature points, solver, timing)")
    p.add_argument("--repeat", type=int, default=1, help="evaluate K times, report the median")
    p.add_argument("--forward", default="+Z", help="axis the face looks along in the file (+Z)")
    p.add_argument("--up", default="+Y", help="up axis in the file (+Y)")


def parse_faps(items, table):
    names = {f["name"]: f["number"] for f in table}
    faps = fap_names.zeros()
    for item in items:
        key, sep, value = item.partition("=")
        if not sep:
            raise FapmuscleError(f"--fap {item}: write N=VALUE, e.g. --fap 3=400 or open_jaw=400")
        number = int(key) if key.isdigit() else names.get(key)
        low = f"{fap_names.FIRST_LOW_LEVEL}..{fap_names.NUM_FAPS}"
        if number is None or not fap_names.FIRST_LOW_LEVEL <= number <= fap_names.NUM_FAPS:
            raise FapmuscleError(f"--fap {item}: {key} is not a low-level FAP ({low} or a name "
                                 "from docs/fap_table.md); use --viseme/--expression for 1 and 2")
        try:
            faps[number - 1] += float(value)
        except ValueError:
            raise FapmuscleError(f"--fap {item}: {value!r} is not a number") from None
    return faps


def parse_high(text, names, what, lo):
    if text is None:
        return None
    sel, _, weight = text.partition(":")
    number = int(sel) if sel.isdigit() else (names.index(sel) if sel in names else None)
    if number is None or not lo <= number < len(names):
        raise FapmuscleError(f"--{what} {text}: choose {lo}..{len(names) - 1} or one of "
                             f"{', '.join(names[lo:])}")
    try:
        w = float(weight) if weight else 63.0
    except ValueError:
        raise FapmuscleError(f"--{what} {text}: {weight!r} is not a number") from None
    if not 0 <= w <= 63:
        raise FapmuscleError(f"--{what} {text}: the weight is on a 0..63 scale")
    return number, w


def split_parts(obj):
    """(skin name, {part name: object name}): the object with most vertices is the skin."""
    sizes = {n: len(obj.submesh(n)[0]) for n in obj.objects}
    skin = max(sizes, key=sizes.get)
    parts = {n: n for n in obj.objects if n in PART_NAMES and n != skin}
    return skin, parts


def feature_points(args, obj, skin_ids, skin_verts, skin_polys, R, parts_bl):
    """FDP id -> skin-local vertex index or (x, y, z) Blender axes; given first, then detected."""
    local = {int(g): i for i, g in enumerate(skin_ids)}
    points, source = {}, {}
    if args.fp_file:
        for fdp, p in read_points(args.fp_file).items():
            off_skin = p.get("object", "skin") != "skin"
            if p["co"] is not None and (p["vertex"] < 0 or off_skin or not p.get("local", True)):
                co = np.asarray(p["co"], dtype=np.float64)
                points[fdp] = tuple(R @ co) if p.get("local", True) else tuple(co)
            elif p["vertex"] in local:
                points[fdp] = local[p["vertex"]]
            else:
                raise FapmuscleError(f"{args.fp_file}: feature point {fdp}: vertex {p['vertex']} "
                                     f"is not on the face mesh ({len(obj.vertices)} vertices)")
            source[fdp] = "file"
    try:
        from ..detect import detect_feature_points
    except ImportError:
        return points, source
    found = detect_feature_points(skin_verts, skin_polys, forward="-Y", parts=parts_bl or None)
    for fdp, p in found["points"].items():
        if fdp in points:
            continue
        on_skin = p.get("object", "skin") == "skin" and p["vertex"] >= 0
        points[fdp] = int(p["vertex"]) if on_skin else tuple(p["co"])
        source[fdp] = "detected"
    return points, source


def run(args):
    from ..core import _core

    if args.repeat < 1:
        raise FapmuscleError("--repeat must be at least 1")
    table = _core.fap_table()
    faps = parse_faps(args.fap, table)
    viseme = parse_high(args.viseme, list(_core.VISEMES), "viseme", 0)
    expression = parse_high(args.expression, list(_core.EXPRESSIONS), "expression", 1)
    obj = ObjFile(args.face)
    R = to_blender(args.forward, args.up)
    bl = obj.vertices @ R.T
    skin, part_objs = split_parts(obj)
    skin_ids, skin_polys = obj.submesh(skin)
    parts = {}
    for name, objname in part_objs.items():
        ids, polys = obj.submesh(objname)
        parts[name] = (ids, polys)
    parts_bl = {n: (bl[ids], polys) for n, (ids, polys) in parts.items()}
    points, source = feature_points(args, obj, skin_ids, bl[skin_ids], skin_polys, R, parts_bl)
    try:
        rig = build_rig(bl[skin_ids], skin_polys, points, parts=parts_bl or None)
    except FapmuscleError as exc:
        raise FapmuscleError(f"{args.face}: the face cannot be rigged: {exc}") from exc
    vis = None if viseme is None else (viseme[0], viseme[0], viseme[1])
    expr = None if expression is None else (expression[0], expression[1], 0, 0)
    times = []
    for _ in range(args.repeat):
        rig.evaluate(fap_names.zeros())  # untimed: every timed solve starts from the neutral face
        t0 = time.perf_counter()
        out = rig.evaluate(faps, viseme=vis, expression=expr)
        times.append((time.perf_counter() - t0) * 1000)
    posed_bl = bl.copy()
    posed_bl[skin_ids] = out["skin"]
    for name, (ids, _) in parts.items():
        if name in out:
            posed_bl[ids] = out[name]
    posed = posed_bl @ R  # back to the file's axes (R is a rotation)
    obj.write(args.out, posed)
    asked = [i + 1 for i in np.nonzero(faps)[0]]
    unsupported = {str(k): v for k, v in dict(rig.unsupported_faps).items() if k in asked}
    report = {
        "vertices": int(len(skin_ids)),
        "fapu": dict(rig.fapu),
        "feature_points_before": _points_file_axes(points, bl[skin_ids], R),
        "feature_points_after": _points_file_axes(points, out["skin"], R),
        "feature_point_source": source,
        "iterations": rig.last_report["iterations"],
        "energy": rig.last_report["energy"],
        "folded_polygons": rig.last_report["folds_left"],
        "folded_polygons_relaxed": rig.last_report["folds_found"] - rig.last_report["folds_left"],
        "saturation": rig.last_report["saturation"],
        "saturated_faps": rig.last_report["saturated_faps"],
        "evaluate_ms": statistics.median(times),
        "repeat": args.repeat,
        "unsupported_faps": unsupported,
    }
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1))
    print(f"posed {args.face} -> {args.out}: {report['vertices']} vertices, "
          f"{report['iterations']} solver iterations, {report['evaluate_ms']:.2f} ms per frame")
    if report["saturated_faps"]:
        print(f"  FAPs {', '.join(map(str, report['saturated_faps']))} saturated at "
              f"{report['saturation']:.3f} of their values: more would fold the skin")
    for k, why in unsupported.items():
        print(f"  FAP {k} not shown: {why}")
    return 0


def _points_file_axes(points, positions, R):
    """FDP id -> [x, y, z] in the file's axes, for the points on the skin."""
    return {fdp: (positions[v] @ R).tolist() for fdp, v in points.items() if isinstance(v, int)}
