"""Score the ARKit shape table against captured shapes (ICT-FaceKit's dev expressions).

bin/fapmuscle arkit-check [--data DIR] [--json REPORT]

ICT's head, rigged with the kit's feature points, is posed by each table shape that the kit
captures (jawOpen, mouthSmileLeft/Right, mouthPucker, mouthFunnel, eyeBlinkLeft/Right and
browInnerUp, the sum of the kit's two halves) and scored with the realism measure: the relative
RMS error ||model - capture|| / ||capture|| of the face area's displacement. Beside it, "coded":
the rig posed by the FAP values read off the capture's feature points (the realism benchmark's
model). Prints a table per shape and the medians; the report gives the same in JSON."""

import json
from ..errors import FapmuscleError
from .realism import _default_data, add_arguments  # noqa: F401 (the same --data, --json)


def run(args):
    from ..arkit.check import check_table

    report = check_table(args.data or _default_data())
    print(f"{'shape':<18}{'table':>8}{'coded':>8}")
    for s in report["shapes"]:
        print(f"{s['name']:<18}{s['table']:>8.3f}{s['coded']:>8.3f}")
    med = report["median"]
    print(f"{'median':<18}{med['table']:>8.3f}{med['coded']:>8.3f}")
    print(f"relative RMS error over the face area ({report['face_vertices']} vertices)")
    if args.json:
        try:
            args.json.write_text(json.dumps(report, indent=1))
        except OSError as exc:
            raise FapmuscleError(f"{args.json}: cannot be written ({exc.strerror})") from exc
    return 0
