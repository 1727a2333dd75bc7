"""The live preview on a dense head: a slider dragged (the jaw opening with a smile, a step each
update), each update solved warm from the last, as the FAP Preview panel does.

    PYTHONPATH=addon /usr/bin/python3 native/bench/preview_drag.py [N ...]   # default N: 200000

Prints the median and 90th-percentile update time and the updates per second.
"""

import argparse
import time

import numpy as np

from fapmuscle.core import _core
from fapmuscle.fap_names import NUMBER, zeros
from fapmuscle.samplehead import generate

STEPS = 30
# Per update: the jaw opens and both lip corners rise (FAPU units), as a dragged slider does.
DRAG = {"open_jaw": 20.0, "raise_l_cornerlip": 10.0, "raise_r_cornerlip": 10.0}


def drag_times(rig):
    rig.evaluate(zeros())
    out = []
    for k in range(1, STEPS + 1):
        f = zeros()
        for name, step in DRAG.items():
            f[NUMBER[name] - 1] = step * k
        t = time.perf_counter()
        rig.evaluate(f)
        out.append(time.perf_counter() - t)
    return 1000 * np.asarray(out)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("vertices", type=int, nargs="*", default=[200000])
    args = p.parse_args(argv)
    for n in args.vertices:
        h = generate(vertices=n)
        rig = _core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                            parts=h.parts)
        ms = drag_times(rig)
        print(f"preview drag, {len(h.skin_vertices)} vertices: median {np.median(ms):.0f} ms, "
              f"p90 {np.percentile(ms, 90):.0f} ms, {1000 / np.median(ms):.0f} updates/s")


if __name__ == "__main__":
    main()
