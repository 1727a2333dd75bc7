"""The native rig frame beside its numpy and scipy peers (native/bench/peers), on one frame.

    /usr/bin/python3 native/bench/frame_vs_numpy.py [N ...] [--repeats K]   # default N: 10000

For each sample-head density it prints what `bin/fapmuscle bench --json` prints: the core's full,
expression and track frames, then the core, numpy and scipy on the same frame and settings, their
ratios and how close each peer's skin is to the core's.
"""

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("vertices", type=int, nargs="*", default=[10000])
    p.add_argument("--repeats", type=int, default=7)
    args = p.parse_args(argv)
    for n in args.vertices:
        out = subprocess.run([str(ROOT / "bin" / "fapmuscle"), "bench", "--vertices", str(n),
                              "--repeats", str(args.repeats), "--json"], check=True,
                             capture_output=True, text=True)
        r = json.loads(out.stdout)
        print(f"{r['vertices']} vertices: full frame {r['core_ms']:.2f} ms, expressions "
              f"{r['expression_ms']:.2f} ms, track {r['track_ms']:.2f} ms")
        scipy = "n/a" if r["scipy_ms"] is None else (
            f"{r['scipy_ms']:.2f} ms ({r['scipy_ratio']:.1f}x)")
        print(f"  same frame: core {r['core_same_ms']:.2f} ms, numpy {r['numpy_ms']:.1f} ms "
              f"({r['ratio']:.0f}x), scipy {scipy}")
        print("  " + json.dumps(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
