"""Writes the sample heads frame_bench reads (C++ cannot run the Python generator).

    PYTHONPATH=addon /usr/bin/python3 native/bench/frame_bench_heads.py DIR [N ...]   # N: 10000 100000
    FAPMUSCLE_BENCH_HEADS=DIR build/frame_bench

One file per density, DIR/head_N.rig: a plain text dump in Blender axes (not OBJ axes, so the
bench needs no axis conversion), one record a line:
    v X Y Z              skin vertex
    f I J K [L ...]      skin polygon, 0-based indices
    r ID                 region id of the next skin vertex in order (one per vertex)
    p NAME               starts a part; its own v / f lines follow
    fp FDP vertex I      feature point on the skin
    fp FDP co X Y Z      feature point off the skin
"""

import sys
from pathlib import Path

from fapmuscle.samplehead import generate


def write_head(head, path):
    out = []
    for p in head.skin_vertices:
        out.append("v %.17g %.17g %.17g\n" % tuple(p))
    for poly in head.skin_polygons:
        out.append("f " + " ".join(str(int(i)) for i in poly) + "\n")
    for r in head.regions:
        out.append(f"r {int(r)}\n")
    for fdp, e in head.feature_points.items():
        if e.get("object", "skin") == "skin" and e.get("vertex") is not None and e["vertex"] >= 0:
            out.append(f"fp {fdp} vertex {int(e['vertex'])}\n")
        else:
            out.append("fp %s co %.17g %.17g %.17g\n" % (fdp, *e["co"]))
    for name, (verts, polys) in head.parts.items():
        out.append(f"p {name}\n")
        out.extend("v %.17g %.17g %.17g\n" % tuple(p) for p in verts)
        out.extend("f " + " ".join(str(int(i)) for i in poly) + "\n" for poly in polys)
    Path(path).write_text("".join(out))


def main(argv):
    if not argv:
        print(__doc__, file=sys.stderr)
        return 2
    out = Path(argv[0])
    out.mkdir(parents=True, exist_ok=True)
    for n in [int(a) for a in argv[1:]] or [10000, 100000]:
        write_head(generate(vertices=n), out / f"head_{n}.rig")
        print(out / f"head_{n}.rig")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
