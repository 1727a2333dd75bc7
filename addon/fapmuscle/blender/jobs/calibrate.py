"""`bin/fapmuscle calibrate` inside Blender: open the rig, read the targets (all checked before
the fit starts), fit, write the constants into the rig, save it and the report."""

import time
from pathlib import Path

from ...cli.blender_run import PROGRESS_TAG
from ...errors import FapmuscleError
from . import save_blend, write_report
from .. import calibrate_run, face_import, rig_store

PROGRESS_SECONDS = 5.0  # a progress line at most this often


def _rigged(path):
    obj, _ = face_import.import_face(path)
    if not rig_store.is_rigged(obj):
        raise FapmuscleError(f"{path}: '{obj.name}' has no FAP Muscle rig (rig it first: "
                             "bin/fapmuscle rig FACE --out RIG.blend)")
    return obj


def main(rig, targets, out, json_out=None, ict=None, shapes=None, face_vertices=None,
         regions=None, allow_trade=False):
    obj = _rigged(rig)
    if ict and face_vertices is None:
        from ...realism.capture import FACE_VERTICES

        face_vertices = FACE_VERTICES  # the realism benchmark's face area
    model = calibrate_run.model_of(obj, face_vertices)
    found = calibrate_run.obj_file_targets(obj, model, targets)
    if ict:
        found += calibrate_run.ict_targets(obj, model, ict, shapes)
    from ...calibration import Calibration

    job = Calibration(model, found, regions=regions, guard=not allow_trade)
    shown = time.perf_counter()
    for frac, what in job.run():
        if time.perf_counter() - shown >= PROGRESS_SECONDS:
            shown = time.perf_counter()
            print(f"{PROGRESS_TAG}{100 * frac:3.0f}% {what}", flush=True)
    calibrate_run.apply(obj, job.result["regions"])
    rig_store.reset_preview(obj)
    save_blend(Path(out))
    write_report(json_out, {"rig": str(rig), "out": str(out), "object": obj.name,
                            **job.result})
    for line in calibrate_run.summary_lines(job.result):
        print("FAPMUSCLE-OUT: " + line)
    print(f"FAPMUSCLE-OUT: fitted {len(job.result['fitted'])} constants -> {out}")
