"""python3 -m fapmuscle.samplehead [--bench] [N ...]: time generate() and the writers at N vertices."""

import argparse
import tempfile
import time
from pathlib import Path

from . import generate, write_fp_json, write_obj


def main(argv=None):
    ap = argparse.ArgumentParser(prog="samplehead", description=__doc__)
    ap.add_argument("sizes", nargs="*", type=int, default=[1000, 20000, 200000])
    ap.add_argument("--repeat", type=int, default=3, help="best of this many runs")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.sizes:
            best = [float("inf")] * 3
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                head = generate(n)
                t1 = time.perf_counter()
                write_obj(head, Path(tmp) / "h.obj")
                t2 = time.perf_counter()
                write_fp_json(head, Path(tmp) / "h.json")
                t3 = time.perf_counter()
                best = [min(b, t) for b, t in zip(best, (t1 - t0, t2 - t1, t3 - t2))]
            print(f"{n:>8} vertices -> {len(head.skin_vertices):>8}: generate {best[0]:.3f} s, "
                  f"write_obj {best[1]:.3f} s, write_fp_json {best[2]:.3f} s")


if __name__ == "__main__":
    main()
