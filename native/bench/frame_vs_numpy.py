"""The native rig frame beside a straightforward numpy version of the same muscles and skin solve.

    /usr/bin/python3 native/bench/frame_vs_numpy.py [N ...] [--repeats K]   # default N: 10000

For each sample-head density it prints the median wall and CPU (thread) ms per frame of the core
(default settings, all low-level FAPs plus a viseme and an expression; and on exactly the frame
and settings the numpy version computes) and of numpy (addon/fapmuscle/bench_numpy.py: eq. 1-3
from rig.muscles over each FAP's reach, then local/global with Jacobi-preconditioned CG and
np.add.at, the core's stopping rule), their ratio, and how close numpy's result is to the core's.
"""

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path[:0] = [str(ROOT / "addon"), str(ROOT / "sample_scenes")]

from fapmuscle import bench_numpy  # noqa: E402
from fapmuscle.samplehead import generate  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("vertices", type=int, nargs="*", default=[10000])
    p.add_argument("--repeats", type=int, default=7)
    args = p.parse_args(argv)
    for n in args.vertices:
        r = bench_numpy.run(generate(vertices=n), repeats=args.repeats)
        a = r["agreement"]
        print(f"{r['vertices']} vertices: build {r['build_ms']:.0f} ms (cpu {r['build_cpu_ms']:.0f});"
              f" full frame {r['core_ms']:.2f} ms (cpu {r['core_cpu_ms']:.2f})")
        print(f"  same frame: core {r['core_same_ms']:.2f} ms (cpu {r['core_same_cpu_ms']:.2f}),"
              f" numpy {r['numpy_ms']:.1f} ms (cpu {r['numpy_cpu_ms']:.1f}):"
              f" {r['ratio']:.0f}x (cpu {r['ratio_cpu']:.0f}x)")
        print(f"  agreement (max displacement {a['max_displacement']:.4g}): targets "
              f"{a['target_max_diff']:.2g}, eq. 1-3 zone-factor residual "
              f"{a['zone_factor_residual']:.2g}, pinned {a['pinned_max_diff']:.2g}, solved skin max "
              f"{a['skin_max_diff']:.3g} / rms {a['skin_rms_diff']:.3g}")
        print("  " + json.dumps(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
