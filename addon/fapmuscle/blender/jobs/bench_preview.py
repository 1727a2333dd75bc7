"""The live preview's rate inside Blender: evaluations per second of FaceRig.evaluate plus
writing the "FAP Preview" shape keys (skin and parts), on the sample head of a given size.
Run: python3 -c "from fapmuscle.cli.blender_run import run_job; run_job('bench_preview',
vertices=20000)" with addon/ on PYTHONPATH. Prints FAPMUSCLE-OUT lines."""

import time

import bpy
import numpy as np

from ... import fap_names
from .. import preview, rig_store, workflow
from ..properties import LOW_LEVEL_FAPS


def _mesh_object(name, verts, polys):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(np.asarray(verts).tolist(), [], [list(p) for p in polys])
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def sample_rig(vertices):
    from ...samplehead import generate

    head = generate(vertices=vertices)
    obj = _mesh_object("skin", head.skin_vertices, head.skin_polygons)
    for name, (v, p) in head.parts.items():
        setattr(obj.fapmuscle, name, _mesh_object(name, v, p))
    workflow.store_points(obj, head.feature_points, world=True)
    workflow.build(obj)
    return obj


def _rate(fn, seconds):
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        fn(n)
        n += 1
    return n / (time.perf_counter() - t0)


def main(vertices=20000, seconds=5.0):
    obj = sample_rig(int(vertices))
    face = rig_store.face_rig(obj)
    names = [f["name"] for f in LOW_LEVEL_FAPS if f["group"] == 2]  # jaw and lips
    faps = obj.fapmuscle.faps

    def slider(n):  # what a dragged slider does: one property write -> update callback
        setattr(faps, "open_jaw", 200.0 + 300.0 * np.sin(0.1 * n))

    def evaluate_only(n):
        f = fap_names.zeros()
        f[fap_names.index("open_jaw")] = 200.0 + 300.0 * np.sin(0.1 * n)
        face.evaluate(f, None, None)

    def all_faps(n):
        for i, name in enumerate(names):
            obj.fapmuscle.faps[name] = 100.0 * np.sin(0.1 * n + i)  # no callback per FAP
        preview.evaluate(obj)

    print(f"FAPMUSCLE-OUT: sample head: {len(obj.data.vertices)} skin vertices, "
          f"{sum(len(p.data.vertices) for p in rig_store.rig_parts(obj).values())} part "
          f"vertices, {len(face.muscles)} muscle vectors")
    for label, fn in (("evaluate only", evaluate_only), ("slider (evaluate + shape keys)", slider),
                      (f"{len(names)} jaw/lip FAPs (evaluate + shape keys)", all_faps)):
        print(f"FAPMUSCLE-OUT: {label}: {_rate(fn, float(seconds)):.1f} evaluations/s")
