"""Builds the sample scene inside headless Blender, the way a user would in the add-on:
import the generated head (OBJ), rig it with detected feature points, dress it (materials, lights,
camera), import a FAP track, bake it, save the .blend.
Usage: blender -b --factory-startup --python build_scene.py -- HEAD.obj FP.json TRACK.fap OUT.blend MODE"""

import json
import sys
import traceback
from pathlib import Path

import addon_utils
import bpy

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "addon"))
sys.path.insert(0, str(ROOT / "sample_scenes"))
if __name__ == "__main__":
    failures = []
    if addon_utils.enable("fapmuscle", default_set=True, handle_error=failures.append) is None:
        cause = f": {failures[-1]}" if failures else ""
        print(f"FAPMUSCLE-ERROR: the fapmuscle add-on could not be enabled from {ROOT / 'addon'}{cause}")
        sys.exit(2)

import numpy as np  # noqa: E402
import scene_look  # noqa: E402
from fapmuscle.blender import bake_run, fap_import, rig_store  # noqa: E402
from fapmuscle.blender.jobs.rig import rig_face  # noqa: E402
from fapmuscle.errors import FapmuscleError  # noqa: E402


def say(msg):
    print("FAPMUSCLE-OUT: " + msg, flush=True)


def detection_error(obj, report, exact):
    """Largest distance of a detected feature point from the generator's exact one, as a share of
    the head's width."""
    width = obj.dimensions.x
    errs = {}
    for fdp, p in report["feature_points"].items():
        e = exact["feature_points"].get(fdp)
        if e is not None and e.get("object", "skin") == "skin":
            errs[fdp] = float(np.linalg.norm(np.subtract(p["co"], e["co"]))) / width
    return errs


def build(head_obj, fp_json, track_path, out_path, mode="basis"):
    """The whole scene from the generator's OBJ and exact points; returns the bake report."""
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    obj, report = rig_face(head_obj)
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
    Path(out_path).parent.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.save_as_mainfile(filepath=str(Path(out_path).resolve()))
    say(f"saved {out_path}")
    return dict(rep, summary=summary)


if __name__ == "__main__":
    try:
        build(*sys.argv[sys.argv.index("--") + 1:][:5])
    except FapmuscleError as exc:
        print(f"FAPMUSCLE-ERROR: {exc}")
        sys.exit(2)
    except Exception:
        traceback.print_exc()
        sys.exit(1)
