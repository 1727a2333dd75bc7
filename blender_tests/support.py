"""Helpers shared by blender_tests."""

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHARED = Path(os.environ.get("FAPMUSCLE_SHARED", ROOT.parent / "shared"))


class Skip(Exception):
    pass


def shared_file(rel):
    """A file from ../shared/data, or Skip with a clear message when it is absent."""
    p = SHARED / "data" / rel
    if not p.exists():
        raise Skip(f"{p} is absent (tests read ../shared/data beside the checkout)")
    return p
