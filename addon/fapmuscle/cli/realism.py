"""Score the rig's deformation against captured expression shapes (ICT-FaceKit), beside a
thin-plate warp of the same feature-point motion.

bin/fapmuscle realism [--data DIR] [--identities N] [--coding rig|given] [--json REPORT]

For each captured shape: FAP values from its feature points' motion (along each FAP's axis over
its FAPU; --coding given: only the kit's 24 points, default rig: every point the rig has on a skin
vertex but the lips' sides), the rig (ICT's head, the kit's feature points) posed with them, and the relative RMS
error ||model - capture|| / ||capture|| of the face area's displacement; the baseline is a
thin-plate RBF warp of the FAP-coded point displacements, anchored on the back of the head.
Prints a table per shape and the medians; the report gives the same in JSON. --identities N
also scores N other identities (the kit's neutral warped, realism/identities.py) and prints each
one's median and count of shapes the model is better on; the report lists them under
"identities"."""

import json
from pathlib import Path

from ..errors import FapmuscleError
from . import checkout

DATA = Path("shared") / "data" / "faces" / "ict"  # beside the checkout


def _default_data():
    return checkout.root().parent / DATA


def add_arguments(p):
    p.add_argument("--data", type=Path, default=None,
                   help="the ICT folder (default: ../shared/data/faces/ict beside the checkout)")
    p.add_argument("--identities", type=_count, default=0, metavar="N",
                   help="also score N other identities of the kit's head (warped neutrals)")
    p.add_argument("--coding", default=None, metavar="rig|given",
                   help="code the FAPs from every point the rig has on the skin (rig, the "
                        "default) or from the kit's given points only (given)")
    p.add_argument("--json", type=Path, help="write the per-shape and median figures here")


def _count(text):
    import argparse

    try:
        n = int(text)
    except ValueError:
        n = -1
    if n < 0:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a count, 0 or more")
    return n


def _coding(given):
    from ..realism.benchmark import CODING, CODINGS

    if given is not None and given not in CODINGS:
        raise FapmuscleError(f"--coding {given}: use one of {', '.join(CODINGS)}")
    return given or CODING


def _identities(data, n, coding):
    """Each other identity's medians and count of shapes the model is better on, printed."""
    from ..realism import run_benchmark

    rows = []
    if n:
        print(f"\n{'identity':<16}{'model':>8}{'baseline':>10}{'better':>8}")
    for i in range(1, n + 1):
        rep = run_benchmark(data, identity=i, coding=coding)
        med = rep["median"]
        print(f"{i:<16}{med['model']:>8.3f}{med['baseline']:>10.3f}"
              f"{rep['model_better']:>5} of {len(rep['shapes'])}", flush=True)
        rows.append({k: rep[k] for k in ("identity", "median", "model_better", "shapes")})
    return rows


def run(args):
    from ..realism import run_benchmark

    data = args.data or _default_data()
    coding = _coding(args.coding)
    report = run_benchmark(data, coding=coding)
    print(f"{'shape':<16}{'model':>8}{'baseline':>10}")
    for s in report["shapes"]:
        print(f"{s['name']:<16}{s['model']:>8.3f}{s['baseline']:>10.3f}")
    med = report["median"]
    print(f"{'median':<16}{med['model']:>8.3f}{med['baseline']:>10.3f}")
    print(f"relative RMS error over the face area ({report['face_vertices']} vertices); the model "
          f"is better on {report['model_better']} of {len(report['shapes'])} shapes")
    report["identities"] = _identities(data, args.identities, coding)
    if args.json:
        try:
            args.json.write_text(json.dumps(report, indent=1))
        except OSError as exc:
            raise FapmuscleError(f"{args.json}: cannot be written ({exc.strerror})") from exc
    return 0
