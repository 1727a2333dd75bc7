"""Benchmark: bake a long generated take (every low-level FAP moving gently, see
fapmuscle.samplehead.take) onto a dense sample head in exact mode, as `bin/fapmuscle bake` does,
and report wall time, the speed against real time, peak memory and the error.
Usage: blender -b --factory-startup --python native/bench/long_take_in_blender.py -- \
    [VERTICES MINUTES]
Targets (issue 19): peak memory under 2 GB for any length at 100k vertices; at least 2x real time
at 100k and 10x at 20k; the error bound held."""

import sys
import tempfile
import time
from pathlib import Path

import addon_utils
import bpy

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
VERTICES = int(argv[0]) if len(argv) > 0 else 100000
MINUTES = float(argv[1]) if len(argv) > 1 else 10.0
FPS = 25.0
MEMORY_TARGET_MB = 2048
SPEED_TARGET = 2.0 if VERTICES >= 100000 else 10.0  # times real time
if addon_utils.enable("fapmuscle", default_set=True, handle_error=None) is None:
    raise SystemExit("the fapmuscle add-on could not be enabled (is addon/ on PYTHONPATH?)")

from fapmuscle.blender import bake_run, fap_import  # noqa: E402
from fapmuscle.blender.jobs.bake import bake_with_progress  # noqa: E402
from fapmuscle.blender.jobs.rig import rig_face  # noqa: E402
from fapmuscle.core import _core  # noqa: E402
from fapmuscle.samplehead import generate, write_fp_json, write_obj  # noqa: E402
from fapmuscle.samplehead.take import take_track  # noqa: E402


def main():
    tmp = Path(tempfile.mkdtemp(prefix="fapmuscle_long_take_"))
    head = generate(vertices=VERTICES)
    write_obj(head, str(tmp / "head.obj"))
    write_fp_json(head, str(tmp / "head.json"))
    frames = int(round(MINUTES * 60 * FPS))
    _core.write_fap(take_track(frames, FPS), str(tmp / "take.fap"))
    bpy.ops.wm.read_homefile(use_empty=True)
    obj, _ = rig_face(str(tmp / "head.obj"), fp_file=str(tmp / "head.json"))
    obj.fapmuscle.preview = False
    scene = bpy.context.scene
    t = time.perf_counter()
    fap_import.import_track(obj, fap_import.read_track(tmp / "take.fap"), scene)
    t_import = time.perf_counter() - t
    t = time.perf_counter()
    rep = bake_with_progress(obj, scene, {"mode": "exact"})
    wall = time.perf_counter() - t
    speed = frames / FPS / wall
    peak = bake_run.peak_memory_mb()
    print(f"BENCH long take: {len(obj.data.vertices)} vertices, {frames} frames "
          f"({MINUTES:g} min at {FPS:g} fps); import {t_import:.1f} s; bake {wall:.1f} s wall = "
          f"{speed:.2f}x real time [target {SPEED_TARGET:g}x: "
          f"{'met' if speed >= SPEED_TARGET else 'MISSED'}]")
    print(f"BENCH   peak memory {peak:.0f} MB [target < {MEMORY_TARGET_MB} MB: "
          f"{'met' if peak < MEMORY_TARGET_MB else 'MISSED'}]; {rep['shape_keys']} shape keys; "
          f"max error {100 * rep['max_error']:.4f}% of the head (bound "
          f"{100 * rep['tolerance']:.3f}%: {'met' if rep['bound_met'] else 'NOT met'})")
    print("BENCH   phases (wall / cpu s): " + ", ".join(
        f"{k} {v['wall']:.1f}/{v['cpu']:.1f}" for k, v in rep["phases"].items()))


main()
