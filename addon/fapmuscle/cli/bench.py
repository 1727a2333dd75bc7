"""Time a full FAP frame (every FAP active) on the sample head, against a plain numpy version.

`fapmuscle bench --vertices N [--no-numpy] [--repeat K] --json`
Prints one JSON object: vertices, core_ms and numpy_ms (median ms per frame; numpy_ms is null
with --no-numpy). The numpy implementation is native/bench/rig_vs_numpy.py."""

import importlib.util
import json
from pathlib import Path

from ..errors import FapmuscleError

SCRIPT = Path(__file__).resolve().parents[3] / "native" / "bench" / "rig_vs_numpy.py"


def add_arguments(p):
    p.add_argument("--vertices", type=int, required=True, help="sample head density (vertices)")
    p.add_argument("--no-numpy", action="store_true", help="skip the (slow) numpy reference")
    p.add_argument("--repeat", type=int, default=7, help="frames timed (median)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def _load():
    if not SCRIPT.exists():
        raise FapmuscleError(f"{SCRIPT} is missing: bench runs from a fapmuscle checkout")
    spec = importlib.util.spec_from_file_location("rig_vs_numpy", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def run(args):
    if args.vertices < 500 or args.vertices > 2_000_000:
        raise FapmuscleError(f"--vertices {args.vertices}: use 500 .. 2000000")
    if args.repeat < 1:
        raise FapmuscleError(f"--repeat {args.repeat}: must be at least 1")
    result = _load().measure(args.vertices, args.repeat, numpy=not args.no_numpy)
    if args.json:
        print(json.dumps(result))
    else:
        ratio = (f", numpy {result['numpy_ms']:.1f} ms ({result['numpy_ms'] / result['core_ms']:.0f}x)"
                 if result["numpy_ms"] else "")
        print(f"{result['vertices']} vertices: {result['core_ms']:.2f} ms per frame{ratio}")
    return 0
