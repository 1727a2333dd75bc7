#!/usr/bin/env python3
"""Packs the add-on with its built native module into dist/fapmuscle-VERSION.zip, installable with
Blender's Preferences > Add-ons > Install. The module only loads into the Python it was built for."""

import ast
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "addon" / "fapmuscle"


def bl_info():
    """The add-on's bl_info, read from its __init__.py as text (importing it needs no path)."""
    for node in ast.parse((PKG / "__init__.py").read_text()).body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "bl_info":
            return ast.literal_eval(node.value)
    raise SystemExit("make_zip: no bl_info in the add-on's __init__.py")


def main():
    if not list(PKG.glob("_core*.so")):
        print("make_zip: build the native module first (make build)", file=sys.stderr)
        return 1
    version = ".".join(map(str, bl_info()["version"]))
    out = ROOT / "dist" / f"fapmuscle-{version}.zip"
    out.parent.mkdir(exist_ok=True)
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        for f in sorted(PKG.rglob("*")):
            if f.is_file() and "__pycache__" not in f.parts:
                z.write(f, f.relative_to(PKG.parent))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
