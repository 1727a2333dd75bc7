"""Benchmark: bake a synthetic 1,000-frame track onto the 20k-vertex sample head inside Blender,
in both modes, and print where the time goes.
Usage: PYTHONPATH=addon blender -b --factory-startup --python native/bench/bake_in_blender.py --
[VERTICES FRAMES]
The target (issue 6): basis mode under 10 s for 1,000 frames on 20k vertices."""

import math
import sys
import tempfile
import time
from pathlib import Path

import addon_utils
import bpy
import numpy as np

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
VERTICES = int(argv[0]) if len(argv) > 0 else 20000
FRAMES = int(argv[1]) if len(argv) > 1 else 1000
if addon_utils.enable("fapmuscle", default_set=True, handle_error=None) is None:
    raise SystemExit("the fapmuscle add-on could not be enabled (is addon/ on PYTHONPATH?)")

from fapmuscle.blender import bake_run, fap_import, rig_store  # noqa: E402
from fapmuscle.blender.jobs.rig import rig_face  # noqa: E402
from fapmuscle.core import _core  # noqa: E402
from fapmuscle.samplehead import generate, write_fp_json, write_obj  # noqa: E402

# FAPs a talking face moves, each a slow sine at 30% of its range: jaw, lips, corners, brows,
# eyelids, eyeballs, cheeks, head.
MOVING = ["open_jaw", "lower_t_midlip", "raise_b_midlip", "stretch_l_cornerlip",
          "stretch_r_cornerlip", "raise_l_cornerlip", "raise_r_cornerlip", "lower_t_midlip_o",
          "raise_b_midlip_o", "stretch_l_cornerlip_o", "stretch_r_cornerlip_o",
          "raise_l_i_eyebrow", "raise_r_i_eyebrow", "raise_l_m_eyebrow", "raise_r_m_eyebrow",
          "close_t_l_eyelid", "close_t_r_eyelid", "yaw_l_eyeball", "yaw_r_eyeball",
          "lift_l_cheek", "lift_r_cheek", "head_yaw", "head_pitch"]


def synthetic_track(frames, fps=25.0):
    table = {f["name"]: f for f in _core.fap_table()}
    values = np.zeros((frames, 68))
    t = np.arange(frames) / fps
    for k, name in enumerate(MOVING):
        f = table[name]
        lo, hi = f["range"]
        amp = 0.3 * max(abs(lo), abs(hi))
        wave = np.sin(2 * math.pi * t / (1.3 + 0.37 * k) + k)
        values[:, f["number"] - 1] = np.round(amp * (wave if lo < 0 else 0.5 * (1 + wave)))
    return _core.FapTrack(fps, values, name="bench.fap")


def main():
    tmp = Path(tempfile.mkdtemp(prefix="fapmuscle_bench_"))
    head = generate(vertices=VERTICES)
    write_obj(head, str(tmp / "head.obj"))
    write_fp_json(head, str(tmp / "head.json"))
    bpy.ops.wm.read_homefile(use_empty=True)
    t = time.perf_counter()
    obj, _ = rig_face(str(tmp / "head.obj"), fp_file=str(tmp / "head.json"))
    t_rig = time.perf_counter() - t
    obj.fapmuscle.preview = False
    track = synthetic_track(FRAMES)
    _core.write_fap(track, str(tmp / "bench.fap"))
    scene = bpy.context.scene
    t = time.perf_counter()
    fap_import.import_track(obj, fap_import.read_track(tmp / "bench.fap"), scene)
    t_import = time.perf_counter() - t
    rig = rig_store.face_rig(obj)
    rig.evaluate(np.zeros(68))
    t, c = time.perf_counter(), time.process_time()
    rig.evaluate_track(track)
    t_solve, c_solve = time.perf_counter() - t, time.process_time() - c
    print(f"BENCH head {len(obj.data.vertices)} skin vertices, {FRAMES} frames; "
          f"rig + build {t_rig:.2f} s, import {t_import:.2f} s, "
          f"core solve of every frame (evaluate_track) {t_solve:.2f} s wall, {c_solve:.2f} s cpu")
    for mode in ("basis", "exact"):
        t = time.perf_counter()
        rep = bake_run.bake(obj, scene, mode=mode)
        dt = time.perf_counter() - t
        bound = ""
        if rep["bound"]:
            bound = f" (bound {100 * rep['bound']:.3f}%" + \
                (")" if rep["bound_met"] else ", NOT met at max_shapes)")
        cpu = sum(p["cpu"] for p in rep["phases"].values())
        target = f"  [target < 10 s: {'met' if dt < 10 else 'MISSED'} wall" + \
            f", {'met' if cpu < 10 else 'MISSED'} cpu]" if mode == "basis" else ""
        print(f"BENCH bake {mode}: {dt:.2f} s wall, {cpu:.2f} s cpu for {rep['frames']} frames, "
              f"{rep['shape_keys']} shape keys, {rep['keys']} keys; max error "
              f"{100 * rep['max_error']:.4f}% mean {100 * rep['mean_error']:.5f}% of the head "
              f"diagonal{bound}{target}")
        print("BENCH   phases (wall / cpu s): " + ", ".join(
            f"{k} {v['wall']:.2f}/{v['cpu']:.2f}" for k, v in rep["phases"].items()))


main()
