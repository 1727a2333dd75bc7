#!/usr/bin/env python3
"""Runs every blender_tests/test_*.py inside headless Blender, one Blender per file, and prints
`N passed, N failed`. Exit status 1 when any test fails. Usage: run.py [-k SUBSTRING] [FILES]"""

import argparse
import os
import re
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
# What the tests import: the add-on, their own helpers and the sample-scene scripts.
PYTHONPATH = os.pathsep.join(str(HERE.parent / d) for d in ("addon", "blender_tests",
                                                             "sample_scenes"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("files", nargs="*")
    ap.add_argument("-k", default="", help="run only tests whose name contains this")
    args = ap.parse_args()
    files = [Path(f).resolve() for f in args.files] or sorted(HERE.glob("test_*.py"))
    passed = failed = 0
    for f in files:
        cmd = ["blender", "-b", "--factory-startup", "--python-exit-code", "1",
               "--python", str(HERE / "harness.py"), "--", str(f), args.k]
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              env={**os.environ, "PYTHONPATH": PYTHONPATH})
        out = proc.stdout
        m = re.search(r"^HARNESS (\d+) passed, (\d+) failed$", out, re.M)
        if m:
            p, fl = int(m.group(1)), int(m.group(2))
        else:
            p, fl = 0, 1
        if fl or proc.returncode != 0:
            fl = max(fl, 1)
            sys.stdout.write(out)
        else:
            for line in out.splitlines():
                if line.startswith(("PASS ", "SKIP ")):
                    print(line)
        passed += p
        failed += fl
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
