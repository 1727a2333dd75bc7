"""Score the rig's deformation against captured expression shapes (ICT-FaceKit), beside a
thin-plate warp of the same feature-point motion.

bin/fapmuscle realism [--data DIR] [--json REPORT]

For each captured shape: FAP values from its feature points' motion (along each FAP's axis over
its FAPU), the rig (ICT's head, the kit's feature points) posed with them, and the relative RMS
error ||model - capture|| / ||capture|| of the face area's displacement; the baseline is a
thin-plate RBF warp of the FAP-coded point displacements, anchored on the back of the head.
Prints a table per shape and the medians; the report gives the same in JSON."""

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
    p.add_argument("--json", type=Path, help="write the per-shape and median figures here")


def run(args):
    from ..realism import run_benchmark

    report = run_benchmark(args.data or _default_data())
    print(f"{'shape':<16}{'model':>8}{'baseline':>10}")
    for s in report["shapes"]:
        print(f"{s['name']:<16}{s['model']:>8.3f}{s['baseline']:>10.3f}")
    med = report["median"]
    print(f"{'median':<16}{med['model']:>8.3f}{med['baseline']:>10.3f}")
    print(f"relative RMS error over the face area ({report['face_vertices']} vertices); the model "
          f"is better on {report['model_better']} of {len(report['shapes'])} shapes")
    if args.json:
        try:
            args.json.write_text(json.dumps(report, indent=1))
        except OSError as exc:
            raise FapmuscleError(f"{args.json}: cannot be written ({exc.strerror})") from exc
    return 0
