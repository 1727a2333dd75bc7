"""`bin/fapmuscle bake` inside Blender: open the rig (or import and rig a raw face first), import
the track (scene rate and range set to the track's), bake, save, write the report."""

import time
from pathlib import Path

import bpy

from ...cli.blender_run import PROGRESS_TAG
from ...errors import FapmuscleError
from . import save_blend, write_report
from .. import bake_run, face_import, fap_import, rig_store

PROGRESS_SECONDS = 5.0  # a progress line at most this often: long takes show time left


def rigged_face(face, fp_file=None, forward=None):
    """(face object, rig report or None): a .blend's rigged object as it is, else rigged now."""
    if Path(face).suffix.lower() == ".blend":
        obj, _ = face_import.import_face(face)
        if rig_store.is_rigged(obj):
            return obj, None
    from .rig import rig_face  # the rig helper's job: import, detect, build

    bpy.ops.wm.read_homefile(use_empty=True)
    return rig_face(face, fp_file, forward)


def bake_with_progress(obj, scene, settings):
    """bake_run.bake, printing frames done and time left as it goes (Ctrl+C stops it; nothing is
    written before the end)."""
    t0 = time.perf_counter()
    job = bake_run.Bake(obj, scene, **settings)
    shown = t0
    for _ in job.run():
        now = time.perf_counter()
        if now - shown >= PROGRESS_SECONDS:
            shown = now
            print(PROGRESS_TAG + bake_run.progress_text(*job.progress()), flush=True)
    return bake_run.finish(obj, job.result, t0)


def main(face, track, out, mode="auto", json_out=None, tolerance=None, max_shapes=None,
         start_frame=1, fps_policy="SET_SCENE", fp_file=None, forward=None):
    out = Path(out)
    if out.suffix.lower() != ".blend":
        raise FapmuscleError(f"--out {out}: the baked scene is saved as a .blend file")
    fap = fap_import.read_track(track)  # a bad track fails before the (slow) rigging
    obj, rig_report = rigged_face(face, fp_file, forward)
    scene = bpy.context.scene
    summary = fap_import.import_track(obj, fap, scene, start_frame=start_frame,
                                      fps_policy=fps_policy, source=track)
    settings = {"mode": mode}
    if tolerance is not None:
        settings["tolerance"] = tolerance
    if max_shapes is not None:
        settings["max_shapes"] = max_shapes
    rep = bake_with_progress(obj, scene, settings)
    rep["track"] = summary["file"]
    rep["faps_used"] = summary["faps_used"]
    if rig_report is not None:
        rep["rigged"] = {k: rig_report[k] for k in ("vertices", "muscles", "warnings")}
    scene.frame_set(scene.frame_start)
    save_blend(out)
    write_report(json_out, rep)
    print("FAPMUSCLE-OUT: " + bake_run.summary(rep) + f" -> {out}")
    if rep["warning"]:
        print(f"FAPMUSCLE-OUT: WARNING: {rep['warning']}")
    for k, why in rep["unsupported_faps"].items():
        print(f"FAPMUSCLE-OUT: FAP {k} cannot be shown on this rig: {why}")
