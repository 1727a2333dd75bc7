"""Time rig frames on the sample head: the native core, and beside it its numpy and scipy peers.

bin/fapmuscle bench --vertices N [--no-numpy] [--repeats K] --json

Prints one JSON object (ms are median wall ms per frame over K frames, `*_cpu_ms` the process CPU
time beside them):
- `vertices`; `solve_kernel`: the skin solve's kernel on this CPU ("wide (AVX2)" or "portable");
  `core_ms`: the full frame, every low-level FAP at 10% then 9% of its range with a
  viseme blend and joy, default settings, warm-started frame to frame; `build_ms`;
- `expression_ms`: joy with viseme 10 at full weight, and surprise, each solved cold from neutral
  (`expression_frames_ms` has each);
- `track_ms`: the median frame of sample_scenes/tracks/expressions.fap played in order;
- `numpy_ms`, `scipy_ms`: the peers (native/bench/peers, in the checkout, not in the add-on) on
  one frame configuration the core computes too, `core_same_ms` (muscle FAPs only, no
  anti-bending, all skin solved); `ratio` = numpy_ms / core_same_ms, `scipy_ratio` likewise,
  `agreement`: how far each peer's skin is from the core's. Null with --no-numpy, or where the
  peers are not available (said on stderr).
"""

import importlib.util
import json
import sys
import time
from pathlib import Path

import numpy as np

from ..errors import FapmuscleError
from . import checkout
from .sample_head import _samplehead

FRACTIONS = (0.1, 0.09)  # of each FAP's range: alternating, as consecutive frames of a track
PEERS = Path("native") / "bench" / "peers"
TRACK = Path("sample_scenes") / "tracks" / "expressions.fap"
FULL_WEIGHT = 63  # of a viseme blend or an expression intensity


def add_arguments(p):
    p.add_argument("--vertices", type=int, required=True, help="sample head density")
    p.add_argument("--no-numpy", action="store_true", help="time the core only")
    p.add_argument("--repeats", type=int, default=7, help="frames timed (median)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def timed(fn, repeats):
    """Median wall and process-CPU ms of fn(i) over repeats calls (process time: all threads)."""
    wall, cpu = [], []
    for i in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        fn(i)
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
    return 1e3 * float(np.median(wall)), 1e3 * float(np.median(cpu))


def all_faps(core, fraction):
    """Every low-level FAP at `fraction` of its range maximum: (NUM_FAPS,)."""
    f = np.zeros(core.NUM_FAPS)
    for row in core.fap_table():
        if row["kind"] != "high_level":
            f[row["number"] - 1] = fraction * row["range"][1]
    return f


def expression_frames(core):
    """name -> (viseme, expression) of the realistic frames, as evaluate takes them."""
    viseme = list(core.VISEMES).index("a")  # viseme 10
    joy, surprise = (list(core.EXPRESSIONS).index(e) for e in ("joy", "surprise"))
    return {"joy_viseme_10": ((viseme, viseme, FULL_WEIGHT), (joy, FULL_WEIGHT, 0, 0)),
            "surprise": (None, (surprise, FULL_WEIGHT, 0, 0))}


def time_core(core, head, repeats):
    out = {"vertices": int(len(head.skin_vertices)), "repeats": int(repeats),
           "solve_kernel": core.SOLVE_KERNEL}
    w0, c0 = time.perf_counter(), time.process_time()
    rig = core.FaceRig(head.skin_vertices, head.skin_polygons, head.feature_points,
                       regions=head.regions, parts=head.parts)
    out["build_ms"] = 1e3 * (time.perf_counter() - w0)
    out["build_cpu_ms"] = 1e3 * (time.process_time() - c0)
    frames = [all_faps(core, f) for f in FRACTIONS]
    viseme, expression = (4, 9, 40), (list(core.EXPRESSIONS).index("joy"), 40, 0, 0)
    rig.evaluate(frames[1], viseme, expression)  # the first frame is a jump from neutral
    out["core_ms"], out["core_cpu_ms"] = timed(
        lambda i: rig.evaluate(frames[i % 2], viseme, expression), repeats)
    out["core_iterations"] = rig.last_report["iterations"]

    per_frame, cold = {}, []
    for name, (vis, expr) in expression_frames(core).items():
        ms = [cold_ms(core, rig, vis, expr) for _ in range(repeats)]
        per_frame[name] = float(np.median(ms))
        cold += ms
    out["expression_ms"] = float(np.median(cold))
    out["expression_frames_ms"] = per_frame
    out["track_ms"] = time_track(core, rig)
    return out


def cold_ms(core, rig, viseme, expression):
    """Wall ms of one high-level frame solved cold: from neutral, untimed."""
    neutral = np.zeros(core.NUM_FAPS)
    rig.evaluate(neutral)  # the skin back at rest: the next frame starts from its targets
    w0 = time.perf_counter()
    rig.evaluate(neutral, viseme, expression)
    return 1e3 * (time.perf_counter() - w0)


def time_track(core, rig):
    """Median ms per frame of the shared expressions track, played in order from neutral."""
    track = core.decode_fap(str(checkout.root() / TRACK))
    rig.evaluate(np.zeros(core.NUM_FAPS))
    ms = []
    for i in range(track.frames):
        vis, expr = track.viseme[i], track.expression[i]
        w0 = time.perf_counter()
        rig.evaluate(track.values[i], vis, expr)
        ms.append(1e3 * (time.perf_counter() - w0))
    return float(np.median(ms))


def load_peers():
    """The checkout's native/bench/peers package, or None with the reason on stderr."""
    init = checkout.root() / PEERS / "__init__.py"
    if not init.is_file():
        print(f"bench: the numpy and scipy peers are not available ({init.parent} not found; "
              "they live in the fapmuscle checkout, not in the add-on): timing the core only",
              file=sys.stderr)
        return None
    spec = importlib.util.spec_from_file_location(
        "fapmuscle_bench_peers", init, submodule_search_locations=[str(init.parent)])
    package = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = package
    spec.loader.exec_module(package)
    compare = importlib.import_module(spec.name + ".compare")
    if compare.scipy_peer_class() is None:
        print("bench: scipy is not installed (python3-scipy): scipy_ms is null", file=sys.stderr)
    return compare


def run(args):
    from ..core import _core

    if args.repeats < 1:
        raise FapmuscleError(f"--repeats must be >= 1, got {args.repeats}")
    try:
        head = _samplehead().generate(vertices=args.vertices)
    except ValueError as exc:
        raise FapmuscleError(str(exc)) from exc
    out = time_core(_core, head, args.repeats)
    out["numpy_ms"] = out["scipy_ms"] = None
    compare = None if args.no_numpy else load_peers()
    if compare is not None:
        out.update(compare.run(head, timed, args.repeats))
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"{out['vertices']} vertices: build {out['build_ms']:.0f} ms, core "
          f"{out['core_ms']:.2f} ms/frame, expressions {out['expression_ms']:.2f} ms, "
          f"track {out['track_ms']:.2f} ms")
    if out["numpy_ms"] is not None:
        scipy = "n/a" if out["scipy_ms"] is None else f"{out['scipy_ms']:.1f} ms"
        print(f"  same frame: core {out['core_same_ms']:.2f} ms, numpy {out['numpy_ms']:.1f} ms "
              f"({out['ratio']:.0f}x), scipy {scipy}; agreement {out['agreement']}")
    return 0
