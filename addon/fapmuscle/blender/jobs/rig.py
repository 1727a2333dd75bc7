"""`bin/fapmuscle rig` inside Blender: import the face, check it (cutting a joined mouth open),
detect feature points (or read them), build the rig, save the .blend, write the report."""

import json
from pathlib import Path

import bpy

from ...errors import FapmuscleError
from . import save_blend, write_report
from .. import face_import, fp_files, mesh_check, mouth_cut, parts_store, rig_store, workflow


def rig_face(face, fp_file=None, forward=None):
    """Import and rig; returns (face object, report dict)."""
    forward = forward or "AUTO"
    # an empty scene first: Blender's startup Cube, Camera and Light would be saved with the face
    bpy.ops.wm.read_homefile(use_empty=True)
    obj, others = face_import.import_face(face)
    warnings = []
    keep_parts = obj.fapmuscle.is_rig and len(obj.fapmuscle.parts)  # a rigged .blend's own
    if not keep_parts:
        workflow.find_and_set_parts(obj, others)
    findings, _ = mesh_check.check(obj, forward)
    if fp_file is None and mesh_check.needs_mouth_cut(findings) and not obj.fapmuscle.is_rig:
        try:
            n = mouth_cut.cut(obj, forward)
        except FapmuscleError as exc:  # e.g. lips that touch but run on into a mouth socket
            warnings.append(f"the mouth was not cut open: {exc}")
            findings = [f for f in findings if f["code"] != "no_mouth_opening"]
        else:
            warnings.append(f"the lips were joined: the mouth was cut open along the lip line "
                            f"({n} edges split)")
            findings, _ = mesh_check.check(obj, forward)
    warnings += [f["message"] + (f" (fix: {f['fix']})" if f["fix"] else "")
                 for f in findings if f["severity"] != "info"]
    if fp_file:
        fp_files.import_points(obj, fp_file)
        rig_store.set_face_rotation(obj, workflow.face_rotation_for(obj, forward))
        obj.fapmuscle.forward = forward
        if _missing_points(obj):  # some points given: they stay, the fit places the rest
            res = workflow.refit(obj)
            warnings += [str(w) for w in res.get("warnings", [])]
    elif obj.fapmuscle.is_rig and len(obj.fapmuscle.feature_points):
        pass  # a rigged .blend: keep its (possibly hand-placed) points and rebuild
    else:
        res = workflow.detect(obj, forward)
        warnings += [str(w) for w in res.get("warnings", [])]
    if not keep_parts:  # again, now that the feature points say where the eyes and mouth are
        workflow.find_and_set_parts(obj, others)
    face_rig = workflow.build(obj)
    low = workflow.low_confidence(obj)
    if low:
        warnings.append(f"doubtful feature points (low confidence): {', '.join(low)}; check them "
                        "and give the wrong ones with --fp-file (the rest are fitted around them)")
    return obj, report(obj, face_rig, warnings)


def _missing_points(obj):
    """The template's skin points the stored set lacks (the FAPs' points beyond a few given)."""
    from ...detect.template import template

    tpl = template()
    have = {fp.fdp for fp in obj.fapmuscle.feature_points}
    return sorted(k for k in tpl.points if tpl.vertex(k) >= 0 and k not in have)


def report(obj, face_rig, warnings):
    table = fp_files.points_table(obj)
    parts = {p["name"]: {k: p[k] for k in ("object", "loose_part", "kind", "confidence",
                                          "vertices")} for p in parts_store.summary(obj)}
    return {
        "object": obj.name,
        "vertices": len(obj.data.vertices),
        "forward": _forward_name(obj),
        "feature_points": {k: {"co": p["co"], "vertex": p["vertex"], "object": p["object"]}
                           for k, p in table.items()},
        "confidence": {k: p["confidence"] for k, p in table.items()},
        "fapu": dict(face_rig.fapu),
        "muscles": len(face_rig.muscles),
        "parts": parts,
        "unsupported_faps": {str(k): v for k, v in dict(face_rig.unsupported_faps).items()},
        "low_confidence": workflow.low_confidence(obj),
        "fit": json.loads(obj.fapmuscle.fit_report) if obj.fapmuscle.fit_report else None,
        "warnings": warnings,
    }


def _forward_name(obj):
    """The world axis the face looks along (nearest), e.g. '-Y'."""
    from ...detect.frame import axis_name

    return axis_name(-rig_store.face_rotation(obj)[1])


def main(face, out, json_out=None, fp_file=None, forward=None):
    obj, rep = rig_face(face, fp_file, forward)
    out = Path(out)
    if out.suffix.lower() != ".blend":
        raise FapmuscleError(f"{out}: the rig is saved as a .blend file")
    rig_store.reset_preview(obj)
    save_blend(out)
    write_report(json_out, rep)
    print(f"FAPMUSCLE-OUT: rigged '{rep['object']}': {rep['vertices']} vertices, "
          f"{len(rep['feature_points'])} feature points, {rep['muscles']} muscle vectors -> {out}")
    for w in rep["warnings"]:
        print(f"FAPMUSCLE-OUT: warning: {w}")
