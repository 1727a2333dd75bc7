"""`bin/fapmuscle arkit-shapes` inside Blender: open the rig (or import and rig a raw face first),
bake the 52 ARKit shapes, save, write the report."""

from pathlib import Path

from ...errors import FapmuscleError
from . import save_blend, write_report
from .. import arkit_bake
from .bake import rigged_face


def main(face, out, json_out=None, fp_file=None, forward=None):
    out = Path(out)
    if out.suffix.lower() != ".blend":
        raise FapmuscleError(f"--out {out}: the scene is saved as a .blend file")
    obj, rig_report = rigged_face(face, fp_file, forward)
    rep = arkit_bake.bake_shapes(obj)
    if rig_report is not None:
        rep["rigged"] = {k: rig_report[k] for k in ("vertices", "muscles", "warnings")}
    save_blend(out)
    write_report(json_out, rep)
    print("FAPMUSCLE-OUT: " + arkit_bake.summary(rep) + f" -> {out}")
