"""The rig's frame next to a straightforward numpy implementation of the same muscles and skin.

    /usr/bin/python3 native/bench/rig_vs_numpy.py [--vertices N] [--repeat K]

numpy version, per frame: every muscle vector of every active FAP evaluated on every skin vertex
with eq. 1-3 (no precomputed sparse fields), then the same skin energy minimised the plain way:
local/global iterations whose global step is Jacobi sweeps over the edge springs, with the
feature points pinned. The core's frame: FaceRig.evaluate (sparse fields + prefactored solve).
Prints the median ms of each and their ratio."""

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "addon"))
sys.path.insert(0, str(ROOT / "sample_scenes"))


def all_faps(core, rig, fraction=0.3):
    """Every supported low-level FAP at `fraction` of its range's top (bottom for 0-top)."""
    f = np.zeros(68)
    for row in core.fap_table()[2:]:
        if row["number"] in rig.unsupported_faps:
            continue
        lo, hi = row["range"]
        f[row["number"] - 1] = fraction * (hi if hi else lo)
    return f


class NumpyRig:
    """Muscles (eq. 1-3) and skin springs (eq. 4) written directly in numpy."""

    def __init__(self, rig, verts, polys, pinned):
        self.rest = np.asarray(verts, dtype=np.float64)
        self.muscles = rig.muscles
        edges = set()
        for p in polys:
            for a, b in zip(p, p[1:] + p[:1]):
                edges.add((min(a, b), max(a, b)))
        self.edges = np.array(sorted(edges), dtype=np.int64)
        self.rest_len = np.linalg.norm(self.rest[self.edges[:, 0]] - self.rest[self.edges[:, 1]],
                                       axis=1)
        self.degree = np.bincount(self.edges.ravel(), minlength=len(self.rest)).astype(np.float64)
        self.pinned = np.asarray(sorted(set(pinned)), dtype=np.int64)
        self.data_weight = 100.0

    def muscle_targets(self, faps):
        t = self.rest.copy()
        for m in self.muscles:
            value = faps[m["fap"] - 1]
            if value == 0:
                continue
            v1, v2 = np.array(m["v1"]), np.array(m["v2"])
            q = self.rest - v1
            d = np.linalg.norm(q, axis=1)
            axis = (v2 - v1) / np.linalg.norm(v2 - v1)
            theta = np.arccos(np.clip((q @ axis) / np.maximum(d, 1e-300), -1, 1))
            h = np.where(d <= m["rs"], 1 - d / m["rs"], (d - m["rs"]) / (m["rf"] - m["rs"]))
            r = np.where(d < m["rf"], np.cos(0.5 * np.pi * np.clip(h, 0, 1)), 0.0)
            a = np.where(theta < 0.5 * m["phi"], np.cos(np.pi * theta / m["phi"]), 0.0)
            s = value * m["k"] * r * a
            t += (s / np.maximum(d, 1e-300))[:, None] * (-q)
        return t

    def solve(self, target, iterations=10, sweeps=10):
        x = target.copy()
        e0, e1 = self.edges[:, 0], self.edges[:, 1]
        w = self.data_weight
        for _ in range(iterations):
            d = x[e0] - x[e1]  # local step: each spring's nearest rest-length vector
            q = d * (self.rest_len / np.maximum(np.linalg.norm(d, axis=1), 1e-300))[:, None]
            for _ in range(sweeps):  # global step by Jacobi sweeps
                acc = np.zeros_like(x)
                np.add.at(acc, e0, x[e1] + q)
                np.add.at(acc, e1, x[e0] - q)
                x = (acc + w * target) / (self.degree + w)[:, None]
                x[self.pinned] = target[self.pinned]
        return x

    def evaluate(self, faps):
        return self.solve(self.muscle_targets(faps))


def median_ms(fn, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(1000 * (time.perf_counter() - t))
    return statistics.median(times)


def measure(vertices, repeat=5, numpy=True):
    """{'vertices', 'core_ms', 'numpy_ms'} on the sample head of that density."""
    from fapmuscle.core import _core
    from samplehead import generate

    h = generate(vertices=vertices)
    rig = _core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                        parts=h.parts)
    f = all_faps(_core, rig)
    # Alternate two nearby frames, as a track does, so the warm start is exercised.
    frames = [f, 1.02 * f]
    rig.evaluate(frames[1])
    k = [0]

    def core_frame():
        k[0] ^= 1
        rig.evaluate(frames[k[0]])

    out = {"vertices": int(rig.vertex_count), "core_ms": median_ms(core_frame, repeat),
           "numpy_ms": None}
    if numpy:
        pinned = [p["vertex"] for p in h.feature_points.values()
                  if p["object"] == "skin" and p["vertex"] >= 0]
        ref = NumpyRig(rig, h.skin_vertices, h.skin_polygons, pinned)
        out["numpy_ms"] = median_ms(lambda: ref.evaluate(f), max(1, min(repeat, 3)))
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--vertices", type=int, action="append")
    p.add_argument("--repeat", type=int, default=7)
    args = p.parse_args(argv)
    for n in args.vertices or [10000]:
        r = measure(n, args.repeat)
        print(f"{r['vertices']:>7} vertices: core {r['core_ms']:8.2f} ms/frame, numpy "
              f"{r['numpy_ms']:9.1f} ms/frame, ratio {r['numpy_ms'] / r['core_ms']:6.1f}x")


if __name__ == "__main__":
    main()
