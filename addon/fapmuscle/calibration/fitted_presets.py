"""The built-in presets fitted to captured shapes: their numbers live in FILE alone, written by
sample_scenes/fit_captured_preset.py (which fits them again from the captures)."""

import json
from pathlib import Path

from ..errors import FapmuscleError

FILE = Path(__file__).with_name("fitted_presets.json")  # {name: {"regions": {...}, ...}}


def table():
    try:
        return json.loads(FILE.read_text())
    except (OSError, ValueError) as exc:
        raise FapmuscleError(f"{FILE}: cannot be read ({exc})") from exc


def values(name):
    """{region: {key: value}}: every region, the core's defaults where the fit left them."""
    from ..core import _core

    fitted = table().get(name)
    if fitted is None:
        raise FapmuscleError(f"{FILE}: no fitted preset {name!r}")
    out = _core.RigSettings().to_dict()["regions"]
    for region, vals in fitted["regions"].items():
        out[region].update(vals)
    return out
