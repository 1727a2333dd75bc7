"""Jobs the command line runs inside headless Blender (see cli/blender_run.py), and what they
share: saving the scene and writing a JSON report, with errors that name the file."""

import json
from pathlib import Path

from ...errors import FapmuscleError


def save_blend(out):
    import bpy

    out = Path(out)
    if out.suffix.lower() != ".blend":
        raise FapmuscleError(f"{out}: the scene is saved as a .blend file")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        bpy.ops.wm.save_as_mainfile(filepath=str(out.resolve()))
    except (OSError, RuntimeError) as exc:
        raise FapmuscleError(f"{out}: cannot be saved ({exc})") from exc


def write_report(path, report):
    if not path:
        return
    try:
        Path(path).write_text(json.dumps(report, indent=1, sort_keys=True))
    except OSError as exc:
        raise FapmuscleError(f"{path}: cannot be written ({exc})") from exc
