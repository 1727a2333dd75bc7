"""Time a full rig frame on the sample head: the native core, and a numpy version beside it.

bin/fapmuscle bench --vertices N [--no-numpy] [--repeats K] --json

Prints one JSON object: `vertices`, `core_ms` (median wall ms per frame: every low-level FAP at
about half its range plus a viseme blend and an expression, default settings; frames alternate
between 50% and 45% like a lively track), `numpy_ms` (median ms of bench_numpy's frame: the same
muscle equations and skin energy in plain numpy; null with --no-numpy), and extras: `build_ms`,
CPU (process) times beside the wall times, `core_same_ms` (the core on exactly the frame and
settings numpy computes: muscle FAPs only, no anti-bending, all skin solved), `ratio`
(numpy_ms / core_same_ms) and `agreement` (how far numpy's result is from the core's).
"""

import json

from ..errors import FapmuscleError
from .sample_head import _samplehead


def add_arguments(p):
    p.add_argument("--vertices", type=int, required=True, help="sample head density")
    p.add_argument("--no-numpy", action="store_true", help="time the core only")
    p.add_argument("--repeats", type=int, default=7, help="frames timed (median)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    from .. import bench_numpy

    if args.repeats < 1:
        raise FapmuscleError(f"--repeats must be >= 1, got {args.repeats}")
    try:
        head = _samplehead().generate(vertices=args.vertices)
    except ValueError as exc:
        raise FapmuscleError(str(exc)) from exc
    out = bench_numpy.run(head, repeats=args.repeats, numpy=not args.no_numpy)
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"{out['vertices']} vertices: build {out['build_ms']:.0f} ms, "
          f"core {out['core_ms']:.2f} ms/frame (cpu {out['core_cpu_ms']:.2f})")
    if out["numpy_ms"] is not None:
        print(f"  same frame: core {out['core_same_ms']:.2f} ms, numpy {out['numpy_ms']:.1f} ms, "
              f"ratio {out['ratio']:.0f}x; agreement {out['agreement']}")
    return 0
