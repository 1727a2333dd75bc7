"""Builds the sample scene inside headless Blender, the way a user would in the add-on:
import the generated head (OBJ), rig it with detected feature points, dress it (materials, lights,
camera), import a FAP track, bake it, save the .blend.
Run by `bin/fapmuscle demo` (cli/blender_run.run_script calls main(), with this folder and the
add-on on PYTHONPATH), or from a blender_test."""

import json
from pathlib import Path

import bpy
import numpy as np
from fapmuscle.blender import bake_run, fap_import, rig_store
from fapmuscle.blender.jobs import save_blend
from fapmuscle.blender.jobs.rig import rig_face

import scene_look


def say(msg):
    print("FAPMUSCLE-OUT: " + msg, flush=True)


def detection_error(obj, report, exact):
    """Distance of each detected feature point that a FAP or FAPU needs from the generator's
    exact one, as a share of the head's width."""
    from fapmuscle.core import _core

    needed = {f["fdp"] for f in _core.fap_table() if f["fdp"]} | {"3.5", "3.6", "9.15", "8.3", "8.4"}
    width = obj.dimensions.x
    errs = {}
    for fdp, p in report["feature_points"].items():
        e = exact["feature_points"].get(fdp)
        if fdp in needed and e is not None and e.get("object", "skin") == "skin":
            errs[fdp] = float(np.linalg.norm(np.subtract(p["co"], e["co"]))) / width
    return errs


def build(head_obj, fp_json, track_path, out_path, mode="basis"):
    """The whole scene from the generator's OBJ and exact points; returns the bake report."""
    obj, report = rig_face(head_obj)  # in a scene of its own, emptied first
    scene = bpy.context.scene
    exact = json.loads(Path(fp_json).read_text())
    errs = detection_error(obj, report, exact)
    worst = max(errs, key=errs.get) if errs else None
    say(f"rigged {report['vertices']} vertices: {len(report['feature_points'])} feature points "
        f"detected, {report['muscles']} muscle vectors" +
        (f"; detection error vs the generator's exact points: median "
         f"{100 * float(np.median(list(errs.values()))):.2f}%, worst {worst} "
         f"{100 * errs[worst]:.2f}% of head width" if worst else ""))
    objects = {"skin": obj, **rig_store.rig_parts(obj)}
    scene_look.setup(scene, objects, exact.get("parts", {}))
    track = fap_import.read_track(track_path)
    summary = fap_import.import_track(obj, track, scene, start_frame=1, fps_policy="SET_SCENE",
                                      source=track_path)
    say(f"imported {Path(track_path).name}: {track.frames} frames at {track.fps:g} fps")
    rep = bake_run.bake(obj, scene, mode=mode)
    say(bake_run.summary(rep))
    rig_store.reset_preview(obj)
    scene.frame_set(scene.frame_start)
    save_blend(out_path)
    say(f"saved {out_path}")
    return dict(rep, summary=summary)



def main(head_obj, fp_json, track_path, out_path, mode="basis"):
    build(head_obj, fp_json, track_path, out_path, mode)
